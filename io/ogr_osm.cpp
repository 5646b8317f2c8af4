#include "io/ogr_osm.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "io/osm_tags.h"

namespace citymorph::io::ogr {
namespace {

namespace fs = std::filesystem;

// GDAL's OSM configuration with one change: closed ways tagged `building:part` are polygons (GDAL's own file
// lists `building` but not `building:part`, so parts drawn as closed ways would be lines). Written once per
// process to a temporary file, removed at exit; empty when GDAL's file cannot be found.
class OsmConfig {
 public:
  OsmConfig() {
    const char* found = CPLFindFile("gdal", "osmconf.ini");
    if (!found) return;
    std::ifstream in(found);
    std::ostringstream out;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("closed_ways_are_polygons=", 0) == 0 && line.find("building:part") == std::string::npos)
        line += ",building:part";
      out << line << '\n';
    }
    path_ = (fs::temp_directory_path() / ("citymorph-osmconf-" + std::to_string(::getpid()) + ".ini")).string();
    std::ofstream(path_) << out.str();
  }
  ~OsmConfig() {
    std::error_code ignored;
    if (!path_.empty()) fs::remove(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

bool tag_is_set(const std::map<std::string, std::string>& tags, const char* key) {
  const auto it = tags.find(key);
  return it != tags.end() && it->second != "no";
}

}  // namespace

// The open options of the file's driver: the OSM driver gets the configuration above.
std::vector<std::string> open_options(const std::string& path) {
  GDALDriverH driver = GDALIdentifyDriverEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr);
  if (!driver || std::string(GDALGetDriverShortName(driver)) != "OSM") return {};
  static const OsmConfig config;
  if (config.path().empty()) return {};
  return {"CONFIG_FILE=" + config.path()};
}

// The layer's tag column when it is one of GDAL's OSM layers.
int osm_tags_field(OGRLayer& layer) { return layer.GetLayerDefn()->GetFieldIndex("other_tags"); }

// The feature's OSM tags (empty when it has none, or they are not an hstore).
std::map<std::string, std::string> osm_tags(OGRFeature& f, int field) {
  if (field < 0 || !f.IsFieldSetAndNotNull(field)) return {};
  return parse_hstore(f.GetFieldAsString(field)).value_or(std::map<std::string, std::string>{});
}

// OSM's multipolygons hold landuse, parks and more: without --where only buildings and building parts are read.
void select_osm_buildings(OGRLayer& layer, const std::string& path, const Params& params, GdalMessages& messages) {
  if (!params.where.empty() || osm_tags_field(layer) < 0 || layer.GetLayerDefn()->GetFieldIndex("building") < 0)
    return;
  const char* filter = "(building IS NOT NULL AND building <> 'no') OR other_tags LIKE '%\"building:part\"=>%'";
  if (layer.SetAttributeFilter(filter) != OGRERR_NONE)
    throw InputError(path, std::string("cannot select the OSM buildings: ") + messages.take());
}

// Whether the OSM feature is an outline or a part, and what it needs to find one in the other.
void classify_osm(OGRFeature& f, const std::map<std::string, std::string>& tags, RawFeature& raw) {
  const int building = f.GetFieldIndex("building");
  const bool is_building = building >= 0 && f.IsFieldSetAndNotNull(building) &&
                           std::string(f.GetFieldAsString(building)) != "no";
  const OGRGeometry* g = f.GetGeometryRef();
  if (tag_is_set(tags, "building:part")) {
    raw.osm = OsmRole::part;
    if (g) {
      std::unique_ptr<OGRGeometry> p(
          OGRGeometry::FromHandle(OGR_G_PointOnSurface(OGRGeometry::ToHandle(const_cast<OGRGeometry*>(g)))));
      if (p && wkbFlatten(p->getGeometryType()) == wkbPoint) raw.part_point = *p->toPoint();
    }
  } else if (is_building) {
    raw.osm = OsmRole::outline;
    if (g) raw.outline.reset(g->clone());
  }
}

// A building:part's min_height or building:min_level is not modelled: every solid stands on the ground.
void note_min_height(const std::map<std::string, std::string>& tags, const RawFeature& raw, const std::string& path,
                     Report& report) {
  for (const char* key : {"min_height", "building:min_level"})
    if (auto it = tags.find(key); it != tags.end() && it->second != "0") {
      Finding& w = report.add(Code::input_min_height_ignored,
                              std::string("tag '") + key + "' = '" + it->second +
                                  "' is not modelled: the building is extruded from the ground");
      w.file = path;
      w.sources = {raw.id};
    }
}

// Outlines with building:part features inside are replaced by their parts (OSM's simple 3D buildings): the
// outline is suppressed (rule `building:part`), naming its parts.
void replace_outlines_by_parts(RawInput& in, Report& report) {
  std::vector<const RawFeature*> parts;
  for (const RawFeature& f : in.features)
    if (f.osm == OsmRole::part && f.part_point) parts.push_back(&f);
  if (parts.empty()) return;
  std::vector<RawFeature> kept;
  for (RawFeature& f : in.features) {
    std::vector<std::string> inside;
    if (f.osm == OsmRole::outline && f.outline) {
      OGREnvelope env;
      f.outline->getEnvelope(&env);
      for (const RawFeature* p : parts) {
        const double x = p->part_point->getX(), y = p->part_point->getY();
        if (x >= env.MinX && x <= env.MaxX && y >= env.MinY && y <= env.MaxY && f.outline->Contains(&*p->part_point))
          inside.push_back(p->id);
      }
    }
    if (inside.empty()) {
      kept.push_back(std::move(f));
      continue;
    }
    std::string names;
    for (const std::string& id : inside) names += (names.empty() ? "" : ", ") + id;
    for (PartFate& fate : report.source(f.id).parts) {
      fate.kind = FateKind::suppressed;
      fate.rule = "building:part";
      fate.value = static_cast<double>(inside.size());
      fate.reason = "replaced by its building:part feature" + std::string(inside.size() > 1 ? "s " : " ") + names;
    }
  }
  in.features = std::move(kept);
}

}  // namespace citymorph::io::ogr
