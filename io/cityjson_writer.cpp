#include "io/cityjson_writer.h"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "core/solids/extrude.h"
#include "io/cad_format.h"
#include "io/gdal_util.h"
#include "io/ogr_layers.h"

namespace citymorph::io {
namespace {

using Json = nlohmann::json;
using solids::PlanarFace;
using solids::Solid;

constexpr double kScale = 0.001;  // metres per vertex unit: the model's 1 mm grid

// Integer vertices, each once (per document or per feature).
class VertexPool {
 public:
  std::size_t id(const std::array<double, 3>& p) {
    const std::array<long long, 3> q{std::llround(p[0] / kScale), std::llround(p[1] / kScale), std::llround(p[2] / kScale)};
    auto [it, fresh] = index_.try_emplace(q, vertices_.size());
    if (fresh) vertices_.push_back(q);
    return it->second;
  }
  Json take() {
    Json out = Json::array();
    for (const auto& v : vertices_) out.push_back({v[0], v[1], v[2]});
    vertices_.clear();
    index_.clear();
    return out;
  }

 private:
  std::map<std::array<long long, 3>, std::size_t> index_;
  std::vector<std::array<long long, 3>> vertices_;
};

// The referenceSystem URL of the model's projected CRS, or empty (geographic input, a CRS without an EPSG code, or
// one not in metres: the file is then in the metric frame, described by frame_wkt).
std::string reference_system(const Frame& frame) {
  if (frame.source_crs_wkt.empty() || frame.geographic || frame.unit_to_metre != 1) return "";
  ensure_gdal();
  OGRSpatialReference srs;
  if (srs.importFromWkt(frame.source_crs_wkt.c_str()) != OGRERR_NONE) return "";
  const char* code = srs.GetAuthorityCode(nullptr);
  const char* authority = srs.GetAuthorityName(nullptr);
  if (!code && srs.AutoIdentifyEPSG() == OGRERR_NONE) code = srs.GetAuthorityCode(nullptr), authority = "EPSG";
  if (!code || !authority || std::string(authority) != "EPSG") return "";
  return std::string("https://www.opengis.net/def/crs/EPSG/0/") + code;
}

// The metric frame the vertices are in as WKT 2, when no referenceSystem URL names it: lon/lat input's transverse
// Mercator, or a projected CRS in feet turned to metres (false easting and northing with it). Empty: no CRS known.
std::string frame_wkt(const Frame& frame) {
  if (frame.source_crs_wkt.empty()) return "";
  ensure_gdal();
  OGRSpatialReference srs;
  const OGRErr read = frame.geographic ? srs.importFromProj4(frame.projected_crs.c_str())
                                       : srs.importFromWkt(frame.source_crs_wkt.c_str());
  if (read != OGRERR_NONE) return "";
  if (!frame.geographic && frame.unit_to_metre != 1 &&
      srs.SetLinearUnitsAndUpdateParameters(SRS_UL_METER, 1.0) != OGRERR_NONE)
    return "";
  const char* options[] = {"FORMAT=WKT2_2019", nullptr};
  char* text = nullptr;
  if (srs.exportToWkt(&text, options) != OGRERR_NONE) return "";
  std::string wkt = text;
  CPLFree(text);
  return wkt;
}

// What the report says of each output building: its sources' height sources, and the parts merged into it that it
// does not hold (their ground went to it: absorbed by the opening or by the repair).
class SourceFacts {
 public:
  explicit SourceFacts(const Report* report) : report_(report) {
    if (!report) return;
    for (const SourceRecord& s : report->sources())
      for (std::size_t k = 0; k < s.parts.size(); ++k)
        if (s.parts[k].kind == FateKind::merged && s.parts[k].building) merged_into_[*s.parts[k].building].emplace_back(s.id, k);
  }

  // The attributes the report adds to building b.
  void add_to(const Building& b, Json& attributes) const {
    if (!report_) return;
    std::vector<std::string> height_sources, merged, absorbed;
    auto add_once = [](std::vector<std::string>& list, const std::string& v) {
      if (!v.empty() && std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
    };
    for (const SourceRef& ref : b.sources) {
      if (!report_->has_source(ref.feature)) continue;
      const SourceRecord& s = report_->source(ref.feature);
      const auto part = static_cast<std::size_t>(ref.part);
      if (part < s.heights.size()) add_once(height_sources, s.heights[part].source);
      if (part < s.parts.size() && s.parts[part].kind == FateKind::merged) add_once(merged, ref.feature);
    }
    if (const auto it = merged_into_.find(b.id); it != merged_into_.end())
      for (const auto& held : it->second)  // not a structured binding: clang 14 cannot capture one
        if (std::none_of(b.sources.begin(), b.sources.end(), [&](const SourceRef& r) {
              return r.feature == held.first && static_cast<std::size_t>(r.part) == held.second;
            }))
          add_once(absorbed, held.first);
    std::string joined;
    for (const std::string& h : height_sources) joined += (joined.empty() ? "" : ",") + h;
    if (!joined.empty()) attributes["heightSource"] = joined;
    if (!merged.empty()) attributes["mergedSources"] = merged;
    if (!absorbed.empty()) attributes["absorbedSources"] = absorbed;
  }

 private:
  const Report* report_;
  std::map<int, std::vector<std::pair<std::string, std::size_t>>> merged_into_;
};

// The solid's faces as one shell, each surface [outer, holes...], with its semantic index: 0 ground (facing down),
// 1 wall (vertical), 2 roof (facing up).
Json solid_geometry(const Solid& s, VertexPool& pool) {
  Json shell = Json::array(), values = Json::array();
  for (const PlanarFace& f : s.faces) {
    Json surface = Json::array();
    for (const auto& loop : f.loops) {
      Json ring = Json::array();
      for (std::size_t v : loop) ring.push_back(pool.id(s.vertices[v]));
      surface.push_back(std::move(ring));
    }
    shell.push_back(std::move(surface));
    values.push_back(f.normal[2] < 0 ? 0 : f.normal[2] == 0 ? 1 : 2);
  }
  return {{"type", "Solid"},
          {"lod", "1.2"},
          {"boundaries", Json::array({shell})},
          {"semantics",
           {{"surfaces", {{{"type", "GroundSurface"}}, {{"type", "WallSurface"}}, {{"type", "RoofSurface"}}}},
            {"values", Json::array({values})}}}};
}

Json building_object(const Building& b, const Solid& s, VertexPool& pool, const SourceFacts& facts) {
  Json attributes{{"measuredHeight", b.height}, {"citymorph_id", b.id}, {"sources", b.source_ids()}};
  attributes["groundElevation"] = b.ground.value_or(b.base);
  if (b.sources.size() > 1) attributes["merged"] = true;
  facts.add_to(b, attributes);
  return {{"type", "Building"}, {"attributes", attributes}, {"geometry", Json::array({solid_geometry(s, pool)})}};
}

Json terrain_object(const Terrain& t, VertexPool& pool) {
  Json surfaces = Json::array();
  for (const auto& tri : t.triangles)
    surfaces.push_back(Json::array({Json::array({pool.id(t.vertices[tri[0]]), pool.id(t.vertices[tri[1]]),
                                                 pool.id(t.vertices[tri[2]])})}));
  return {{"type", "TINRelief"},
          {"attributes", {{"tolerance", t.tolerance}, {"buffer", t.buffer}, {"boundaryElevation", t.boundary_z}}},
          {"geometry", Json::array({{{"type", "CompositeSurface"}, {"lod", "1"}, {"boundaries", surfaces}}})}};
}

// The document's head: version, transform (translate: the frame's origin) and metadata.
Json header(const CityModel& model) {
  Json doc{{"type", "CityJSON"},
           {"version", "2.0"},
           {"transform", {{"scale", {kScale, kScale, kScale}}, {"translate", {model.frame.origin_x, model.frame.origin_y, 0.0}}}}};
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Building& b : model.buildings)
    for (const Point& p : b.footprint.outer_boundary()) {
      lo[0] = std::min(lo[0], p.x()), lo[1] = std::min(lo[1], p.y()), lo[2] = std::min(lo[2], b.base);
      hi[0] = std::max(hi[0], p.x()), hi[1] = std::max(hi[1], p.y()), hi[2] = std::max(hi[2], b.top());
    }
  Json metadata{{"geographicalExtent", {lo[0] + model.frame.origin_x, lo[1] + model.frame.origin_y, lo[2],
                                        hi[0] + model.frame.origin_x, hi[1] + model.frame.origin_y, hi[2]}}};
  if (const std::string crs = reference_system(model.frame); !crs.empty()) metadata["referenceSystem"] = crs;
  else if (const std::string wkt = frame_wkt(model.frame); !wkt.empty()) metadata["+crsWkt"] = wkt;
  doc["metadata"] = metadata;
  return doc;
}

}  // namespace

bool is_cityjson_output(const std::string& path) {
  const std::string low = ogr::lower(path);
  return low.ends_with(".city.json") || low.ends_with(".city.jsonl");
}

void write_cityjson(const CityModel& model, const std::string& path, bool grouped, const Report* report) {
  const SourceFacts facts(report);
  const bool sequence = ogr::lower(path).ends_with(".jsonl");
  const solids::WallSplits splits(model);
  // Each unit of the plan one feature: a building alone, or (grouped) a Building whose BuildingParts are its
  // buildings, each with its own solid (conforming walls: the parts meet face to face).
  const std::vector<SolidUnit> plan = grouped && !model.solids.empty() ? model.solids : solids::plan_solids(model, false);
  Output out(path);
  Json doc = header(model);
  VertexPool pool;
  auto name_of = [](const Building& b) { return "building_" + std::to_string(b.id); };
  auto unit_objects = [&](const SolidUnit& unit, Json& objects) {
    if (!unit.grouped) {
      for (std::size_t i : unit.buildings) {
        const Building& b = model.buildings[i];
        objects[name_of(b)] = building_object(b, solids::extrude(b, &splits, solids::ground_of(model)), pool, facts);
      }
      return name_of(model.buildings[unit.buildings.front()]);
    }
    const std::string group = "group_" + std::to_string(model.buildings[unit.buildings.front()].id);
    Json parent{{"type", "Building"}, {"children", Json::array()}};
    std::vector<std::string> sources;
    for (std::size_t i : unit.buildings) {
      const Building& b = model.buildings[i];
      Json part = building_object(b, solids::extrude(b, &splits, solids::ground_of(model)), pool, facts);
      part["type"] = "BuildingPart";
      part["parents"] = {group};
      parent["children"].push_back(name_of(b));
      for (const std::string& id : b.source_ids()) sources.push_back(id);
      objects[name_of(b)] = std::move(part);
    }
    parent["attributes"] = {{"sources", sources}};
    objects[group] = std::move(parent);
    return group;
  };
  if (sequence) {
    doc["CityObjects"] = Json::object();
    doc["vertices"] = Json::array();
    out.stream() << doc.dump() << '\n';
    auto feature = [&](const std::string& id, Json objects) {
      Json f{{"type", "CityJSONFeature"}, {"id", id}, {"CityObjects", std::move(objects)}};
      f["vertices"] = pool.take();
      out.stream() << f.dump() << '\n';
    };
    for (const SolidUnit& unit : plan) {
      if (!unit.grouped) {  // one feature per building
        for (std::size_t i : unit.buildings) {
          Json objects = Json::object();
          const std::string id = unit_objects(SolidUnit{{i}, false}, objects);
          feature(id, std::move(objects));
        }
        continue;
      }
      Json objects = Json::object();
      const std::string id = unit_objects(unit, objects);
      feature(id, std::move(objects));
    }
    if (model.terrain) feature("terrain", {{"terrain", terrain_object(*model.terrain, pool)}});
  } else {
    Json objects = Json::object();
    for (const SolidUnit& unit : plan) unit_objects(unit, objects);
    if (model.terrain) objects["terrain"] = terrain_object(*model.terrain, pool);
    doc["CityObjects"] = std::move(objects);
    doc["vertices"] = pool.take();
    out.stream() << doc.dump() << '\n';
  }
  out.close();
}

}  // namespace citymorph::io
