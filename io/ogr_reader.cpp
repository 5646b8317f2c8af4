#include "io/ogr_reader.h"

#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <unistd.h>

#include "io/frame.h"
#include "io/gdal_util.h"
#include "io/osm_tags.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;

using XY = std::array<double, 2>;
using RawRing = std::vector<XY>;
using RawPolygon = std::vector<RawRing>;  // outer ring first, then holes

// What an OpenStreetMap feature is: a building's outline, a building:part (parts replace their outline), or
// neither (an input that is not OSM).
enum class OsmRole { none, outline, part };

struct RawFeature {
  std::string id;
  std::vector<RawPolygon> parts;
  double height = std::numeric_limits<double>::quiet_NaN();
  OsmRole osm = OsmRole::none;
  std::unique_ptr<OGRGeometry> outline;   // an OSM outline's geometry, to find its parts
  std::optional<OGRPoint> part_point;     // a point inside an OSM part
};

struct RawInput {
  std::string path;
  std::unique_ptr<OGRSpatialReference> srs;  // null when the source has none
  std::vector<RawFeature> features;
  Bounds bounds;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// A layer declared as polygons.
bool is_polygon_layer(OGRwkbGeometryType t) {
  switch (wkbFlatten(t)) {
    case wkbPolygon: case wkbMultiPolygon: case wkbCurvePolygon: case wkbMultiSurface:
    case wkbPolyhedralSurface: case wkbTIN:
      return true;
    default:
      return false;
  }
}

// A layer whose features may be polygons (mixed layers are checked feature by feature).
bool may_hold_polygons(OGRwkbGeometryType t) {
  const auto flat = wkbFlatten(t);
  return is_polygon_layer(t) || flat == wkbUnknown || flat == wkbGeometryCollection;
}

// Whether the file exists, also inside GDAL's virtual file systems (/vsizip/, /vsimem/, ...).
bool file_exists(const fs::path& path) {
  VSIStatBufL st;
  return VSIStatL(path.string().c_str(), &st) == 0;
}

// A shapefile needs its index (.shx) and attribute table (.dbf) beside it.
void check_shapefile_sidecars(const fs::path& shp) {
  auto has = [&](const char* lower_ext, const char* upper_ext) {
    fs::path a = shp, b = shp;
    return file_exists(a.replace_extension(lower_ext)) || file_exists(b.replace_extension(upper_ext));
  };
  if (!has(".shx", ".SHX"))
    throw InputError(shp.string(), "the shape index " + shp.stem().string() +
                                       ".shx is missing (restore it with ogr2ogr and SHAPE_RESTORE_SHX=YES)");
  if (!has(".dbf", ".DBF"))
    throw InputError(shp.string(), "the attribute table " + shp.stem().string() +
                                       ".dbf is missing, so no building has a height or an id field");
}

OGRLayer* choose_layer(GDALDataset& ds, const std::string& path, const std::string& wanted) {
  std::ostringstream names;
  std::vector<OGRLayer*> polygonal, buildings;
  for (OGRLayer* l : ds.GetLayers()) {
    names << (names.tellp() > 0 ? ", " : "") << l->GetName() << " (" << OGRGeometryTypeToName(l->GetGeomType())
          << ")";
    if (is_polygon_layer(l->GetGeomType())) {
      polygonal.push_back(l);
      if (lower(l->GetName()).find("building") != std::string::npos) buildings.push_back(l);
    }
  }
  if (!wanted.empty()) {
    if (OGRLayer* l = ds.GetLayerByName(wanted.c_str())) return l;
    throw InputError(path, "no layer named '" + wanted + "'; layers: " + names.str());
  }
  if (ds.GetLayerCount() == 0) throw InputError(path, "holds no vector layer");
  if (ds.GetLayerCount() == 1) return ds.GetLayer(0);
  if (polygonal.size() == 1) return polygonal.front();
  if (buildings.size() == 1) return buildings.front();
  throw InputError(path, "has several layers, choose one with --layer: " + names.str());
}

int find_field(OGRLayer& layer, const std::string& path, const std::string& name, const char* option) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  const int i = defn->GetFieldIndex(name.c_str());
  if (i >= 0) return i;
  std::ostringstream fields;
  for (int k = 0; k < defn->GetFieldCount(); ++k) fields << (k ? ", " : "") << defn->GetFieldDefn(k)->GetNameRef();
  throw InputError(path, std::string(option) + ": layer '" + layer.GetName() + "' has no field '" + name +
                             "'; its fields are: " + (defn->GetFieldCount() ? fields.str() : "(none)"));
}

// A field named like a height, used when no height or floors field is given.
int guess_height_field(OGRLayer& layer) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  for (const char* name : {"height", "height_m"})
    for (int k = 0; k < defn->GetFieldCount(); ++k)
      if (lower(defn->GetFieldDefn(k)->GetNameRef()) == name) return k;
  return -1;
}

struct HeightFields {
  int height = -1;
  int floors = -1;
  // OSM (a layer with an `other_tags` column): heights and levels read from these tags, in order, where the
  // columns above are not set.
  int tags = -1;
  std::vector<std::string> height_tags, level_tags;
};

// The layer's tag column when it is one of GDAL's OSM layers.
int osm_tags_field(OGRLayer& layer) { return layer.GetLayerDefn()->GetFieldIndex("other_tags"); }

struct HeightResult {
  std::optional<double> metres;
  Code code = Code::input_no_height;
  std::string reason;
};

// Reads one attribute as a finite positive number; strings are parsed strictly.
std::optional<double> positive_attribute(OGRFeature& f, int field, std::string& reason, Code& code) {
  const char* name = f.GetFieldDefnRef(field)->GetNameRef();
  if (!f.IsFieldSetAndNotNull(field)) {
    reason += std::string(reason.empty() ? "" : "; ") + "'" + name + "' is empty";
    return std::nullopt;
  }
  const std::string raw = f.GetFieldAsString(field);
  const OGRFieldType type = f.GetFieldDefnRef(field)->GetType();
  std::optional<double> v;
  if (type == OFTReal || type == OFTInteger || type == OFTInteger64)
    v = f.GetFieldAsDouble(field);
  else
    v = parse_number(raw);
  if (v && std::isfinite(*v) && *v > 0) return v;
  code = Code::input_bad_height;
  reason += std::string(reason.empty() ? "" : "; ") + "'" + name + "' = '" + raw +
            "' is not a finite positive number";
  return std::nullopt;
}

// The feature's OSM tags (empty when it has none, or they are not an hstore).
std::map<std::string, std::string> osm_tags(OGRFeature& f, int field) {
  if (field < 0 || !f.IsFieldSetAndNotNull(field)) return {};
  return parse_hstore(f.GetFieldAsString(field)).value_or(std::map<std::string, std::string>{});
}

// A height from the OSM tags: the first height tag that parses, else the first level tag x the floor height.
// A tag that is present but not a height is quoted in the reason.
void read_tag_height(const std::map<std::string, std::string>& tags, const HeightFields& fields,
                     const Params& params, HeightResult& r) {
  auto note = [&](const std::string& key, const std::string& value, const char* what) {
    r.code = Code::input_bad_height;
    r.reason += std::string(r.reason.empty() ? "" : "; ") + "tag '" + key + "' = '" + value + "' is not " + what;
  };
  for (const std::string& key : fields.height_tags)
    if (auto it = tags.find(key); it != tags.end()) {
      if (auto m = parse_osm_length(it->second)) return void(r.metres = *m);
      note(key, it->second, "a height (a number with an optional unit: m, ft)");
    }
  for (const std::string& key : fields.level_tags)
    if (auto it = tags.find(key); it != tags.end()) {
      if (auto levels = parse_osm_levels(it->second); levels && *levels > 0)
        return void(r.metres = *levels * params.floor_height);
      note(key, it->second, "a positive number of levels");
    }
  if (r.reason.empty()) {
    std::string names;
    for (const auto* list : {&fields.height_tags, &fields.level_tags})
      for (const std::string& key : *list) names += (names.empty() ? "'" : ", '") + key + "'";
    r.reason = "no tag " + names;
  }
}

// `tags`: the feature's OSM tags (empty for other inputs).
HeightResult read_height(OGRFeature& f, const std::map<std::string, std::string>& tags, const HeightFields& fields,
                         const Params& params) {
  HeightResult r;
  const bool from_tags = fields.tags >= 0 && (!fields.height_tags.empty() || !fields.level_tags.empty());
  if (fields.height < 0 && fields.floors < 0 && from_tags) {
    read_tag_height(tags, fields, params, r);
    return r;
  }
  if (fields.height < 0 && fields.floors < 0) {
    r.reason = "no height field (give --height-field, --floors-field or --default-height)";
    return r;
  }
  if (fields.height >= 0) {
    r.metres = positive_attribute(f, fields.height, r.reason, r.code);
    if (r.metres) return r;
  }
  if (fields.floors >= 0) {
    if (auto floors = positive_attribute(f, fields.floors, r.reason, r.code)) r.metres = *floors * params.floor_height;
  }
  return r;
}

struct GeometryResult {
  std::vector<RawPolygon> parts;
  std::optional<Code> error;
  std::string reason;
};

void add_polygon(const OGRPolygon& poly, GeometryResult& out) {
  RawPolygon rings;
  for (const OGRLinearRing* ring : poly) {
    if (ring->IsEmpty()) continue;  // OGC: an empty ring does not count
    RawRing r;
    const int n = ring->getNumPoints();
    r.reserve(n);
    for (int i = 0; i < n; ++i) {
      const double x = ring->getX(i), y = ring->getY(i);
      if (!std::isfinite(x) || !std::isfinite(y)) {
        out.error = Code::input_non_finite_coordinate;
        std::ostringstream os;
        os << "ring " << rings.size() << " of part " << out.parts.size() << ", vertex " << i << " is (" << x << ", "
           << y << ")";
        out.reason = os.str();
        return;
      }
      r.push_back({x, y});
    }
    if (r.size() > 1 && r.front() == r.back()) r.pop_back();  // closing vertex
    rings.push_back(std::move(r));
  }
  if (!rings.empty()) out.parts.push_back(std::move(rings));
}

void collect_polygons(const OGRGeometry& g, GeometryResult& out) {
  if (out.error) return;
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPolygon:
      add_polygon(*g.toPolygon(), out);
      return;
    case wkbMultiPolygon:
    case wkbGeometryCollection:
    case wkbMultiSurface:
      for (const OGRGeometry* member : *g.toGeometryCollection()) collect_polygons(*member, out);
      return;
    case wkbCurvePolygon:
    case wkbPolyhedralSurface:
    case wkbTIN: {
      std::unique_ptr<OGRGeometry> linear(g.getLinearGeometry());
      if (linear && wkbFlatten(linear->getGeometryType()) != wkbFlatten(g.getGeometryType()))
        collect_polygons(*linear, out);
      return;
    }
    default:
      out.error = Code::input_unsupported_geometry;
      out.reason = std::string("geometry is ") + OGRGeometryTypeToName(g.getGeometryType()) +
                   ", not a polygon or multipolygon";
  }
}

GeometryResult read_geometry(const OGRGeometry* g) {
  GeometryResult out;
  if (!g || g->IsEmpty()) {
    out.error = Code::input_empty_geometry;
    out.reason = "feature has no geometry";
    return out;
  }
  collect_polygons(*g, out);
  if (!out.error && out.parts.empty()) {
    out.error = Code::input_unsupported_geometry;
    out.reason = std::string("geometry ") + OGRGeometryTypeToName(g->getGeometryType()) + " holds no polygon";
  }
  return out;
}

// No building is wider than this, or larger (m, m2): a footprint beyond them is a damaged coordinate, and
// processing it would only cost memory and time (a raster kilometres across).
constexpr double kMaxBuildingExtent = 5000, kMaxBuildingArea = 1e6;

// How a layer's coordinates convert to metres for the plausibility check: degrees (geographic, or no CRS and
// every coordinate of the feature in lon/lat range), or a linear unit.
struct Units {
  bool degrees = false;
  double metres_per_unit = 1;
};

// Why a footprint cannot be a building (empty `why` when it can): a vertex outside lon/lat range in degrees, or a
// part wider than 5 km or larger than 1 km2.
struct Implausible {
  std::string why;
  bool outside_lonlat = false;
};
Implausible implausible(const std::vector<RawPolygon>& parts, Units units, bool known_crs) {
  if (!known_crs) {  // no CRS: degrees when every coordinate fits, as read_footprints will assume
    units.degrees = true;
    for (const RawPolygon& p : parts)
      for (const RawRing& r : p)
        for (const XY& xy : r) units.degrees = units.degrees && std::abs(xy[0]) <= 180 && std::abs(xy[1]) <= 90;
  }
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const RawRing& outer = parts[k].front();
    if (outer.empty()) continue;
    // In degrees, longitudes are taken within half a turn of the first vertex: a building across the antimeridian
    // is as wide as it is, not 360 degrees.
    auto lon = [&](double x) { return units.degrees && std::abs(x - outer[0][0]) > 180 ? x - std::copysign(360, x) : x; };
    double x0 = outer[0][0], x1 = x0, y0 = outer[0][1], y1 = y0;  // over every ring: a hole far away is damage too
    for (const RawRing& ring : parts[k])
      for (const XY& xy : ring) {
        if (units.degrees && (std::abs(xy[0]) > 180 || std::abs(xy[1]) > 90)) {
          std::ostringstream os;
          os << "vertex (" << xy[0] << ", " << xy[1] << ") is outside lon/lat range";
          return {os.str(), true};
        }
        x0 = std::min(x0, lon(xy[0])), x1 = std::max(x1, lon(xy[0])), y0 = std::min(y0, xy[1]), y1 = std::max(y1, xy[1]);
      }
    // Metres per unit along x and y (degrees: at the part's middle latitude).
    double sx = units.metres_per_unit, sy = units.metres_per_unit;
    if (units.degrees) {
      sy = 110574;
      sx = 111320 * std::cos((y0 + y1) / 2 * M_PI / 180);
    }
    double twice_area = 0;
    for (std::size_t i = 0; i < outer.size(); ++i) {
      const XY& a = outer[i];
      const XY& b = outer[(i + 1) % outer.size()];
      twice_area += ((lon(a[0]) - x0) * sx) * ((b[1] - y0) * sy) - ((lon(b[0]) - x0) * sx) * ((a[1] - y0) * sy);
    }
    const double width = (x1 - x0) * sx, depth = (y1 - y0) * sy, area = std::abs(twice_area) / 2;
    if (width > kMaxBuildingExtent || depth > kMaxBuildingExtent || area > kMaxBuildingArea) {
      std::ostringstream os;
      os.precision(4);
      os << "part " << k << " is " << width << " m by " << depth << " m, " << area
         << " m2: no building is wider than 5 km or larger than 1 km2 (a damaged coordinate?)";
      return {os.str()};
    }
  }
  return {};
}

Finding input_finding(Code code, const std::string& path, const std::string& message) {
  return Finding{code, code_info(code).severity, path, {}, {}, {}, {}, {}, message};
}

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

// The open options of the file's driver: the OSM driver gets the configuration above.
std::vector<std::string> open_options(const std::string& path) {
  GDALDriverH driver = GDALIdentifyDriverEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr);
  if (!driver || std::string(GDALGetDriverShortName(driver)) != "OSM") return {};
  static const OsmConfig config;
  if (config.path().empty()) return {};
  return {"CONFIG_FILE=" + config.path()};
}

// The dataset at `path`, opened for reading vector data; a missing file or shapefile sidecar is an input error.
std::unique_ptr<GDALDataset> open_input(const std::string& path, GdalMessages& messages) {
  if (!file_exists(path)) throw InputError(path, "no such file or directory");
  if (lower(fs::path(path).extension().string()) == ".shp") check_shapefile_sidecars(path);
  const std::vector<std::string> options = open_options(path);
  std::vector<const char*> option_list;
  for (const std::string& o : options) option_list.push_back(o.c_str());
  option_list.push_back(nullptr);
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR,
                                                    nullptr, option_list.data()));
  if (!ds) {
    std::string why = messages.take();
    throw InputError(path, "cannot be opened as vector data" + (why.empty() ? "" : ": " + why));
  }
  return ds;
}

// OSM's multipolygons hold landuse, parks and more: without --where only buildings and building parts are read.
void select_osm_buildings(OGRLayer& layer, const std::string& path, const Params& params, GdalMessages& messages) {
  if (!params.where.empty() || osm_tags_field(layer) < 0 || layer.GetLayerDefn()->GetFieldIndex("building") < 0)
    return;
  const char* filter = "(building IS NOT NULL AND building <> 'no') OR other_tags LIKE '%\"building:part\"=>%'";
  if (layer.SetAttributeFilter(filter) != OGRERR_NONE)
    throw InputError(path, std::string("cannot select the OSM buildings: ") + messages.take());
}

// The layer to read (--layer, or the one that holds buildings), checked to hold polygons, with --where applied.
OGRLayer& building_layer(GDALDataset& ds, const std::string& path, const Params& params, GdalMessages& messages) {
  OGRLayer* layer = choose_layer(ds, path, params.layer);
  if (!may_hold_polygons(layer->GetGeomType()))
    throw InputError(path, std::string("layer '") + layer->GetName() + "' holds " +
                               OGRGeometryTypeToName(layer->GetGeomType()) +
                               " geometries; building footprints must be polygons");
  if (!params.where.empty() && layer->SetAttributeFilter(params.where.c_str()) != OGRERR_NONE)
    throw InputError(path, "--where \"" + params.where + "\" is not a valid filter: " + messages.take());
  select_osm_buildings(*layer, path, params, messages);
  return *layer;
}

// The height columns; on an OSM layer a name given that is not a column is a tag, and without any the tags
// `height`, `building:height`, then `building:levels` are read (roof:levels are not counted: a roof storey is
// not a full one).
HeightFields height_fields(OGRLayer& layer, const std::string& path, const Params& params) {
  HeightFields fields;
  fields.tags = osm_tags_field(layer);
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  const bool osm = fields.tags >= 0;
  if (!params.height_field.empty()) {
    if (osm && defn->GetFieldIndex(params.height_field.c_str()) < 0) fields.height_tags = {params.height_field};
    else fields.height = find_field(layer, path, params.height_field, "--height-field");
  }
  if (!params.floors_field.empty()) {
    if (osm && defn->GetFieldIndex(params.floors_field.c_str()) < 0) fields.level_tags = {params.floors_field};
    else fields.floors = find_field(layer, path, params.floors_field, "--floors-field");
  }
  if (fields.height < 0 && fields.floors < 0 && fields.height_tags.empty() && fields.level_tags.empty()) {
    fields.height = guess_height_field(layer);
    if (fields.height < 0 && osm) {
      fields.height_tags = {"height", "building:height"};
      fields.level_tags = {"building:levels"};
    }
  }
  return fields;
}

bool tag_is_set(const std::map<std::string, std::string>& tags, const char* key) {
  const auto it = tags.find(key);
  return it != tags.end() && it->second != "no";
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

// Source ids are "<layer>:<fid>"; a layer name met twice gets "#<n>" so ids stay unique.
std::string source_prefix(OGRLayer& layer, std::set<std::string>& layer_names) {
  const std::string name = layer.GetName();
  std::string prefix = name;
  for (int n = 2; layer_names.count(prefix); ++n) prefix = name + "#" + std::to_string(n);
  layer_names.insert(prefix);
  return prefix;
}

// How one input's features are read: its file, the height fields, and what the features said.
struct FeatureReader {
  const std::string& path;
  const Params& params;
  HeightPolicy heights;
  HeightFields fields;
  std::string prefix;
  long long defaulted = 0;  // features given --default-height when the input has no height field at all
  Units units;              // of the layer's coordinates, for the plausibility check
  bool known_crs = false;
  long long out_of_range = 0;  // features rejected for a vertex outside lon/lat range
  long long unreadable = 0;    // features whose geometry the driver could not read

  // "<prefix>:<fid>", or with "#2", "#3"... when a feature with that FID was read before (GeoJSON features that
  // share an "id"), with a warning: every feature stays accounted for.
  std::string source_id(GIntBig fid, Report& report) const {
    const std::string base = prefix + ":" + std::to_string(fid);
    if (!report.has_source(base)) return base;
    std::string id;
    for (int n = 2; report.has_source(id = base + "#" + std::to_string(n)); ++n) {
    }
    Finding& w = report.add(Code::input_duplicate_id, "a feature with id " + std::to_string(fid) +
                                                          " was read before; this one is " + id);
    w.file = path;
    w.sources = {base, id};
    return id;
  }

  // Records the feature in the report and returns it, or nullopt when it is rejected (its finding recorded).
  std::optional<RawFeature> read(OGRFeature& f, Report& report, GdalMessages& messages) {
    RawFeature raw;
    raw.id = source_id(f.GetFID(), report);
    report.add_source(raw.id, path, f.GetFID());
    GeometryResult g = read_geometry(f.GetGeometryRef());
    const std::string driver_said = messages.take();
    if (g.error) {
      // A geometry the driver failed to read is unreadable, not empty.
      const Code code = *g.error == Code::input_empty_geometry && !driver_said.empty() ? Code::input_unreadable : *g.error;
      const std::string why = code == Code::input_unreadable ? "geometry cannot be read" : g.reason;
      unreadable += code == Code::input_unreadable;
      report.reject_feature(raw.id, input_finding(code, path, why + (driver_said.empty() ? "" : ": " + driver_said)));
      return std::nullopt;
    }
    if (!driver_said.empty()) {
      // Drivers may read ahead (GeoJSON parses the next features in chunks): the message came while this feature was
      // read, but it can be about a later one.
      Finding& w = report.add(Code::input_reader_message, "GDAL, reading feature " + raw.id +
                                                              " (drivers may read ahead, so it may concern a later "
                                                              "one): " + driver_said);
      w.file = path;
      w.sources = {raw.id};
    }
    const std::map<std::string, std::string> tags = osm_tags(f, fields.tags);  // empty unless OSM
    HeightResult h = read_height(f, tags, fields, params);
    if (h.metres) {
      raw.height = *h.metres;
      if (h.code == Code::input_bad_height) {  // a height that is there but not a number: the floors were taken
        Finding& w = report.add(h.code, h.reason + "; the floors were used instead");
        w.severity = Severity::warning;
        w.file = path;
        w.sources = {raw.id};
        w.measured = raw.height;
      }
    } else if (params.default_height) {
      raw.height = *params.default_height;
      const bool has_source = fields.height >= 0 || fields.floors >= 0 || !fields.height_tags.empty() ||
                              !fields.level_tags.empty();
      if (has_source) {  // without any height field or tag, one finding for the file says it all
        Finding& w = report.add(Code::input_height_defaulted, h.reason + "; --default-height used");
        w.file = path;
        w.sources = {raw.id};
        w.measured = raw.height;
      } else {
        ++defaulted;
      }
    } else if (heights == HeightPolicy::required) {
      report.reject_feature(raw.id, input_finding(h.code, path, h.reason));
      return std::nullopt;
    }
    if (const Implausible bad = implausible(g.parts, units, known_crs); !bad.why.empty()) {
      out_of_range += bad.outside_lonlat;
      report.reject_feature(raw.id, input_finding(Code::input_implausible_geometry, path, bad.why));
      return std::nullopt;
    }
    report.source(raw.id).parts.resize(g.parts.size());
    raw.parts = std::move(g.parts);
    if (fields.tags >= 0) {
      classify_osm(f, tags, raw);
      note_min_height(tags, raw, path, report);
    }
    return raw;
  }
};

// One input: its layer's features (those rejected recorded in the report) and its CRS. A file that cannot be
// used, or that GDAL stops reading part way, is an InputError.
RawInput read_input(const std::string& path, const Params& params, Report& report, HeightPolicy heights,
                    std::set<std::string>& layer_names, const Ticker& tick) {
  GdalMessages messages;
  const std::unique_ptr<GDALDataset> ds = open_input(path, messages);
  OGRLayer& layer = building_layer(*ds, path, params, messages);
  FeatureReader reader{path, params, heights, height_fields(layer, path, params), source_prefix(layer, layer_names)};

  RawInput in;
  in.path = path;
  if (const OGRSpatialReference* srs = layer.GetSpatialRef()) {
    in.srs.reset(srs->Clone());
    in.srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    reader.known_crs = true;
    reader.units.degrees = in.srs->IsGeographic();
    if (!reader.units.degrees) reader.units.metres_per_unit = in.srs->GetLinearUnits();
  }
  messages.take();
  layer.ResetReading();
  long long count = 0;
  const GIntBig total = tick ? layer.GetFeatureCount(FALSE) : 0;  // -1 where counting means reading
  for (OGRFeatureUniquePtr f(layer.GetNextFeature()); f; f.reset(layer.GetNextFeature())) {
    ++count;
    if (tick && count % 256 == 0) tick(count, total > 0 ? total : 0);
    if (std::optional<RawFeature> raw = reader.read(*f, report, messages)) in.features.push_back(std::move(*raw));
  }
  const std::string driver_said = messages.take();
  if (!driver_said.empty())
    throw InputError(path, "reading stopped after " + std::to_string(count) + " features: " + driver_said);
  if (reader.unreadable && params.skip_failures != "on")
    throw InputError(path, std::to_string(reader.unreadable) + " of " + std::to_string(count) +
                               " features cannot be read (901; the file is damaged or cut short): nothing is "
                               "converted; --skip-failures converts the others and reports these");
  replace_outlines_by_parts(in, report);
  if (reader.out_of_range == count && count > 0 && reader.units.degrees)
    throw InputError(path, std::string("its CRS is geographic (") + in.srs->GetName() +
                               ") but its coordinates are not lon/lat degrees; the file has lost its projected CRS");
  if (count == 0)
    throw InputError(path, std::string("layer '") + layer.GetName() + "' has no features" +
                               (params.where.empty() ? "" : " matching --where \"" + params.where + "\""));
  if (reader.defaulted) {
    Finding& w = report.add(Code::input_height_defaulted, "no height field; --default-height used for all " +
                                                              std::to_string(reader.defaulted) + " features");
    w.file = path;
    w.measured = *params.default_height;
  }
  report.inputs.push_back(InputRecord{path, layer.GetName(), ds->GetDriver()->GetDescription(), count,
                                      in.srs ? in.srs->GetName() : ""});
  return in;
}

Bounds bounds_of(const RawInput& in) {
  Bounds b;
  for (const RawFeature& f : in.features)
    for (const RawPolygon& p : f.parts)
      for (const RawRing& r : p)
        for (const XY& xy : r) b.add(xy[0], xy[1]);
  return b;
}

bool inside_lonlat(const Bounds& b) {
  return !b.empty() && b.min_x >= -180 && b.max_x <= 180 && b.min_y >= -90 && b.max_y <= 90;
}

// Gives an input without a CRS one: --assume-crs, or lon/lat when every coordinate fits.
void assume_crs(RawInput& in, const Params& params, Report& report) {
  auto srs = std::make_unique<OGRSpatialReference>();
  std::string how;
  if (!params.assume_crs.empty()) {
    if (srs->SetFromUserInput(params.assume_crs.c_str()) != OGRERR_NONE)
      throw InputError(in.path, "--assume-crs '" + params.assume_crs + "' is not a CRS GDAL knows");
    how = "has no CRS; --assume-crs " + params.assume_crs + " used";
  } else if (inside_lonlat(bounds_of(in))) {
    srs->SetWellKnownGeogCS("WGS84");
    how = "has no CRS; its coordinates fit lon/lat bounds, so they are taken as WGS84 lon/lat degrees "
          "(give --assume-crs to override)";
  } else {
    throw InputError(in.path, "has no CRS and its coordinates are not lon/lat degrees; give --assume-crs");
  }
  srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  in.srs = std::move(srs);
  Finding& w = report.add(Code::input_crs_assumed, how);
  w.file = in.path;
}

// Moves an input's coordinates into the CRS of the first input.
void transform_to(RawInput& in, const OGRSpatialReference& target) {
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(in.srs.get(), &target));
  if (!ct) throw InputError(in.path, std::string("cannot transform its CRS to that of the first input (") +
                                         target.GetName() + ")");
  for (RawFeature& f : in.features)
    for (RawPolygon& p : f.parts)
      for (RawRing& r : p)
        for (XY& xy : r)
          if (!ct->Transform(1, &xy[0], &xy[1]))
            throw InputError(in.path, "feature " + f.id + ": coordinate transformation failed");
}

Ring to_ring(const RawRing& raw, const FrameTransform& tf, bool outer) {
  Ring r;
  for (const XY& xy : raw) r.push_back(tf.to_local(xy[0], xy[1]));
  const double signed_area = CGAL::to_double(r.area());  // the shoelace sum: valid for any ring
  if ((outer && signed_area < 0) || (!outer && signed_area > 0)) r.reverse_orientation();
  return r;
}

}  // namespace

CityModel read_footprints(const std::vector<std::string>& paths, const Params& params, Report& report,
                          HeightPolicy heights, const Ticker& tick) {
  ensure_gdal();
  if (paths.empty()) throw InputError("(no input)", "give at least one input file");
  std::vector<RawInput> inputs;
  std::set<std::string> layer_names;
  bool assumed = false;
  for (const std::string& p : paths) {
    inputs.push_back(read_input(p, params, report, heights, layer_names, tick));
    if (!inputs.back().srs) {
      assume_crs(inputs.back(), params, report);
      assumed = true;
    } else if (inputs.back().srs->IsGeographic()) {
      // A GeoJSON file without a "crs" member is lon/lat by definition, whatever its numbers are.
      if (const Bounds b = bounds_of(inputs.back()); !b.empty() && !inside_lonlat(b)) {
        std::ostringstream os;
        os << "its CRS is geographic (" << inputs.back().srs->GetName() << ") but its coordinates, x " << b.min_x
           << ".." << b.max_x << " and y " << b.min_y << ".." << b.max_y
           << ", are not lon/lat degrees; the file has lost its projected CRS";
        throw InputError(p, os.str());
      }
    }
    if (inputs.size() > 1 && !inputs.back().srs->IsSame(inputs.front().srs.get()))
      transform_to(inputs.back(), *inputs.front().srs);
  }

  const OGRSpatialReference& srs = *inputs.front().srs;
  Bounds all;
  for (const RawInput& in : inputs) {
    Bounds b = bounds_of(in);
    if (!b.empty()) {
      all.add(b.min_x, b.min_y);
      all.add(b.max_x, b.max_y);
    }
  }
  if (all.empty()) all.add(0, 0);

  CityModel model;
  if (srs.IsGeographic()) {
    model.frame = geographic_frame(all, srs.GetSemiMajor(), srs.GetInvFlattening());
  } else {
    model.frame = projected_frame(all, srs.GetLinearUnits());
    model.frame.projected_crs = srs.GetName();
  }
  char* wkt = nullptr;
  const char* wkt_options[] = {"FORMAT=WKT2_2018", nullptr};
  srs.exportToWkt(&wkt, wkt_options);
  model.frame.source_crs_wkt = wkt ? wkt : "";
  CPLFree(wkt);
  model.frame.source_crs_name = srs.GetName();
  model.frame.crs_assumed = assumed;

  const FrameTransform tf(model.frame);
  int next_id = 1;
  for (const RawInput& in : inputs) {
    for (const RawFeature& f : in.features) {
      for (std::size_t part = 0; part < f.parts.size(); ++part) {
        const RawPolygon& rings = f.parts[part];
        Building b;
        b.id = next_id++;
        b.sources = {SourceRef{f.id, static_cast<int>(part)}};
        Ring outer = to_ring(rings.front(), tf, true);
        std::vector<Ring> holes;
        for (std::size_t h = 1; h < rings.size(); ++h) holes.push_back(to_ring(rings[h], tf, false));
        b.footprint = Footprint(std::move(outer), holes.begin(), holes.end());
        b.height = round_height(f.height);
        PartFate& fate = report.fate(b.sources.front());
        fate.kind = FateKind::kept;
        fate.building = b.id;
        model.buildings.push_back(std::move(b));
      }
    }
  }
  report.frame = model.frame;
  return model;
}

namespace {
std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

std::vector<LayerInfo> describe_layers(const std::string& path, const Params& params) {
  ensure_gdal();
  GdalMessages messages;
  const std::unique_ptr<GDALDataset> ds = open_input(path, messages);
  OGRLayer* chosen = nullptr;
  try {
    chosen = choose_layer(*ds, path, params.layer);
  } catch (const InputError&) {  // several layers and none chosen: info lists them all
  }
  std::vector<LayerInfo> out;
  for (OGRLayer* layer : ds->GetLayers()) {
    LayerInfo info;
    info.name = layer->GetName();
    info.geometry = OGRGeometryTypeToName(layer->GetGeomType());
    info.features = layer->GetFeatureCount(FALSE);
    info.read = layer == chosen;
    OGRFeatureDefn* defn = layer->GetLayerDefn();
    for (int k = 0; k < defn->GetFieldCount(); ++k)
      info.fields.push_back({defn->GetFieldDefn(k)->GetNameRef(), OGRFieldDefn::GetFieldTypeName(defn->GetFieldDefn(k)->GetType()), {}});
    // Examples from the first features (at most 200 read).
    layer->ResetReading();
    int seen = 0;
    for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f && seen < 200; f.reset(layer->GetNextFeature()), ++seen)
      for (int k = 0; k < defn->GetFieldCount(); ++k) {
        std::vector<std::string>& ex = info.fields[k].examples;
        if (ex.size() >= 3 || !f->IsFieldSetAndNotNull(k)) continue;
        std::string v = f->GetFieldAsString(k);
        if (v.size() > 60) v = v.substr(0, 57) + "...";
        if (!v.empty() && std::find(ex.begin(), ex.end(), v) == ex.end()) ex.push_back(v);
      }
    layer->ResetReading();
    try {
      const HeightFields h = height_fields(*layer, path, params);
      auto column = [&](int i) { return std::string("'") + defn->GetFieldDefn(i)->GetNameRef() + "'"; };
      auto tags = [](const std::vector<std::string>& keys) {
        std::string s;
        for (const std::string& k : keys) s += (s.empty() ? "'" : ", '") + k + "'";
        return s;
      };
      if (h.height >= 0) info.heights = "column " + column(h.height);
      if (h.floors >= 0)
        info.heights += (info.heights.empty() ? "" : ", else ") + std::string("floors column ") + column(h.floors) +
                        " x " + number_text(params.floor_height) + " m";
      if (!h.height_tags.empty()) info.heights = "OSM tags " + tags(h.height_tags);
      if (!h.level_tags.empty())
        info.heights += (info.heights.empty() ? "" : ", else ") + std::string("levels from tags ") +
                        tags(h.level_tags) + " x " + number_text(params.floor_height) + " m";
      if (info.heights.empty())
        info.heights = "none found (give --height-field, --floors-field or --default-height)";
    } catch (const InputError& e) {
      info.heights = e.what();
    }
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace citymorph::io
