#include "io/cityjson_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "core/solids/loops.h"
#include "io/ogr_layers.h"
#include "io/ogr_raw.h"

namespace citymorph::io {
namespace {

using Json = nlohmann::json;
using P3 = std::array<double, 3>;
using Polygon3 = std::vector<std::vector<P3>>;  // outer ring, then holes

constexpr double kLod2Percentile = 70;  // 3DBAG's LoD 1.2 block height from its LoD 2.2 roofs

// Where a geometry's surfaces are, each with its semantic type ("" when none).
struct Surface {
  Polygon3 rings;
  std::string type;
};

// The ground's outline (its surfaces' edges seen from above, interior on the left), its lowest point, the top and
// the roofs (projected area, mean height) of a geometry's surfaces.
struct Outline {
  std::vector<solids::Edge> edges;
  double ground = 1e300, top = -1e300;
  std::vector<std::pair<double, double>> roofs;
};

P3 newell(const std::vector<P3>& r) {
  P3 n{0, 0, 0};
  for (std::size_t i = 0; i < r.size(); ++i) {
    const P3 &a = r[i], &b = r[(i + 1) % r.size()];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

Outline outline_of(const std::vector<Surface>& surfaces) {
  Outline out;
  auto& [edges, ground, top, roofs] = out;
  bool any_semantic = false;
  for (const Surface& s : surfaces) any_semantic = any_semantic || s.type == "GroundSurface";
  // The ground: its surfaces projected, seen from above (interior on the left), shared edges cancelled.
  for (const Surface& s : surfaces) {
    if (s.rings.empty() || s.rings[0].size() < 3) continue;
    const P3 n = newell(s.rings[0]);
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (const auto& r : s.rings)
      for (const P3& p : r) top = std::max(top, p[2]);
    const bool is_ground = any_semantic ? s.type == "GroundSurface" : len > 0 && n[2] < -0.5 * len;
    const bool is_roof = s.type == "RoofSurface" || (s.type.empty() && len > 0 && n[2] > 0.1 * len);
    if (is_roof) {
      double z = 0;
      for (const P3& p : s.rings[0]) z += p[2];
      roofs.emplace_back(std::abs(n[2]) / 2, z / static_cast<double>(s.rings[0].size()));
    }
    if (!is_ground) continue;
    for (const auto& r : s.rings) {
      for (const P3& p : r) ground = std::min(ground, p[2]);
      for (std::size_t i = 0; i < r.size(); ++i) {  // reversed: a ground faces down
        const P3 &a = r[(i + 1) % r.size()], &b = r[i];
        if (a[0] != b[0] || a[1] != b[1]) edges.push_back({Point(a[0], a[1]), Point(b[0], b[1])});
      }
    }
  }
  if (edges.empty()) {
    // No ground at all (LoD 2 walls and roofs): the roofs seen from above, the ground the lowest point.
    for (const Surface& s : surfaces) {
      if (s.rings.empty() || s.rings[0].size() < 3) continue;
      const P3 n = newell(s.rings[0]);
      if (!(n[2] > 1e-9 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]))) continue;
      for (const auto& r : s.rings)
        for (std::size_t i = 0; i < r.size(); ++i) {
          const P3 &a = r[i], &b = r[(i + 1) % r.size()];
          if (a[0] != b[0] || a[1] != b[1]) edges.push_back({Point(a[0], a[1]), Point(b[0], b[1])});
        }
    }
    for (const Surface& s : surfaces)
      for (const auto& r : s.rings)
        for (const P3& p : r) ground = std::min(ground, p[2]);
  }
  return out;
}

// What is wrong with a solid given by its faces (outer shell): (code, why) for each problem found.
std::vector<std::pair<Code, std::string>> solid_problems(const std::vector<Surface>& faces, double& volume) {
  std::vector<std::pair<Code, std::string>> out;
  std::map<std::pair<P3, P3>, int> uses;  // directed edge -> faces using it
  double worst_off_plane = 0;
  volume = 0;
  for (const Surface& f : faces) {
    if (f.rings.empty() || f.rings[0].size() < 3) continue;
    const P3 n = newell(f.rings[0]);
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    const P3& o = f.rings[0][0];
    for (const auto& r : f.rings)
      for (std::size_t i = 0; i < r.size(); ++i) {
        const P3 &a = r[i], &b = r[(i + 1) % r.size()];
        ++uses[{a, b}];
        if (len > 0)
          worst_off_plane = std::max(worst_off_plane,
                                     std::abs((a[0] - o[0]) * n[0] + (a[1] - o[1]) * n[1] + (a[2] - o[2]) * n[2]) / len);
        // The divergence theorem, each ring fanned from its first vertex (a hole, reversed, subtracts).
        const P3& c = r[0];
        volume += (c[0] * (a[1] * b[2] - a[2] * b[1]) - c[1] * (a[0] * b[2] - a[2] * b[0]) + c[2] * (a[0] * b[1] - a[1] * b[0])) / 6;
      }
  }
  std::size_t open = 0, twice = 0;
  for (const auto& [e, n] : uses) {
    const auto back = uses.find({e.second, e.first});
    if (n > 1) ++twice;
    else if (back == uses.end()) ++open;
  }
  if (open) out.emplace_back(Code::solid_not_closed, std::to_string(open) + " edges used by one face only (a gap, or a T-junction: one face's "
                                                      "edge split where its neighbour's is not): the shell is open");
  if (twice) out.emplace_back(Code::solid_non_manifold_edge, std::to_string(twice) + " edges used twice in one direction "
                                                             "(faces turned the wrong way, or more than two faces)");
  if (!open && !twice && volume < 0) out.emplace_back(Code::solid_inside_out, "its volume is negative: the faces point inwards");
  if (worst_off_plane > 1e-3)
    out.emplace_back(Code::solid_invalid, "a face is not planar: a vertex " + std::to_string(worst_off_plane) +
                                              " m off its plane");
  return out;
}

class Reader {
 public:
  Reader(std::string path, const Params& params, Report& report) : path_(std::move(path)), params_(params), report_(report) {
    stem_ = std::filesystem::path(path_).filename().string();
    stem_ = stem_.substr(0, stem_.find('.'));
  }

  // The header: version, transform, CRS.
  void header(const Json& doc, ogr::RawInput& in) {
    if (!doc.is_object() || doc.value("type", "") != "CityJSON")
      throw InputError(path_, "not CityJSON (no \"type\": \"CityJSON\")");
    const std::string version = doc.value("version", "");
    if (version.rfind("1.1", 0) != 0 && version.rfind("2.0", 0) != 0)
      throw InputError(path_, "CityJSON version '" + version + "' is not read here (1.1 and 2.0 are)");
    if (!doc.contains("transform") || !doc["transform"].contains("scale") || !doc["transform"].contains("translate"))
      throw InputError(path_, "CityJSON without a transform (scale and translate), which 1.1 and 2.0 require");
    for (int k = 0; k < 3; ++k) {
      scale_[k] = doc["transform"]["scale"].at(k).get<double>();
      translate_[k] = doc["transform"]["translate"].at(k).get<double>();
    }
    if (doc.contains("metadata") && doc["metadata"].contains("referenceSystem")) {
      const std::string crs = doc["metadata"]["referenceSystem"].get<std::string>();
      const std::size_t at = crs.find_last_not_of("0123456789");
      auto srs = std::make_unique<OGRSpatialReference>();
      if (at == std::string::npos || at + 1 == crs.size() || crs.size() - at > 10 || ogr::lower(crs).find("epsg") == std::string::npos ||
          srs->importFromEPSG(std::stoi(crs.substr(at + 1))) != OGRERR_NONE)
        throw InputError(path_, "metadata.referenceSystem '" + crs + "' is not an EPSG CRS GDAL knows");
      srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      in.srs = std::move(srs);
    } else if (doc.contains("metadata") && doc["metadata"].contains("+crsWkt")) {  // citymorph's own, no EPSG code
      auto srs = std::make_unique<OGRSpatialReference>();
      const Json& wkt = doc["metadata"]["+crsWkt"];
      if (!wkt.is_string() || srs->importFromWkt(wkt.get<std::string>().c_str()) != OGRERR_NONE)
        throw InputError(path_, "metadata.+crsWkt is not a CRS GDAL reads");
      srs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      in.srs = std::move(srs);
    }
  }

  // The buildings of one set of CityObjects with their vertices.
  void objects(const Json& objects, const Json& vertices, ogr::RawInput& in) {
    if (!objects.is_object()) return;
    for (const auto& [id, o] : objects.items()) {
      const std::string type = o.value("type", "");
      if (type != "Building" && type != "BuildingPart") {
        ++ignored_[type];
        continue;
      }
      // A building whose parts carry geometry is read as its parts.
      if (type == "Building" && o.contains("children")) {
        bool parts = false;
        for (const Json& c : o["children"])
          if (objects.contains(c.get<std::string>()) && !objects[c.get<std::string>()].value("geometry", Json::array()).empty())
            parts = true;
        if (parts) continue;
      }
      read_object(id, o, vertices, in);
    }
  }

  // The 4xx checks of every building's solid (the chosen LoD, when it is a solid): each edge used once in each
  // direction (402 open, 403 an edge not shared by two faces), positive volume (404), planar faces within 1 mm
  // (401). Returns how many solids were checked.
  std::size_t check_solids(const Json& objects, const Json& vertices) {
    std::size_t checked = 0;
    if (!objects.is_object()) return 0;
    for (const auto& [object_id, o] : objects.items()) {
      const std::string type = o.value("type", "");
      if (type != "Building" && type != "BuildingPart") continue;
      const Json* g = chosen(o);
      if (!g || g->value("type", "").find("Solid") == std::string::npos) continue;
      std::vector<Surface> surfaces;
      const std::string id = stem_ + ":" + object_id;
      if (!surfaces_of(*g, vertices, surfaces)) continue;  // the reader rejects it (901)
      ++checked;
      double volume = 0;
      for (const auto& [code, why] : solid_problems(surfaces, volume)) {
        Finding f{code, code_info(code).severity, path_, {id}, {}, std::nullopt, std::nullopt, std::nullopt, why};
        report_.findings.push_back(std::move(f));
      }
      volume_ += volume;
    }
    return checked;
  }
  double volume_checked() const { return volume_; }

  void finish() {
    if (ignored_.empty()) return;
    std::string what;
    std::size_t total = 0;
    for (const auto& [type, n] : ignored_) {
      what += (what.empty() ? "" : ", ") + std::to_string(n) + " " + type;
      total += n;
    }
    Finding& f = report_.add(Code::input_objects_ignored, std::to_string(total) + " city objects that are not buildings "
                                                          "were not read: " + what);
    f.file = path_;
    f.measured = static_cast<double>(total);
  }

 private:
  void reject(const std::string& id, Code code, const std::string& why) {
    Finding f{code, code_info(code).severity, path_, {id}, {}, std::nullopt, std::nullopt, std::nullopt, why};
    report_.reject_feature(id, std::move(f));
  }

  // The geometry of the chosen LoD: --lod's, or the best 1.x, or the best of any.
  const Json* chosen(const Json& o) const {
    const Json* best = nullptr;
    double best_lod = -1;
    if (!o.contains("geometry") || !o["geometry"].is_array()) return nullptr;
    for (const Json& g : o["geometry"]) {
      const std::string lod = g.contains("lod") ? (g["lod"].is_string() ? g["lod"].get<std::string>() : g["lod"].dump()) : "";
      if (params_.lod != "auto") {
        if (lod == params_.lod) return &g;
        continue;
      }
      const double v = std::strtod(lod.c_str(), nullptr);
      const double rank = v < 2 ? 10 + v : v;  // LoD 1.x first
      if (rank > best_lod) best_lod = rank, best = &g;
    }
    return best;
  }

  // The surfaces of a geometry (the outer shell of each solid), with their semantics; false when a vertex index is
  // out of range.
  // A geometry whose members are not of the form the specification gives (a missing or short array, an object
  // for a list) is refused here too: every access is checked.
  bool surfaces_of(const Json& g, const Json& vertices, std::vector<Surface>& out) const {
    try {
      return surfaces_unchecked(g, vertices, out);
    } catch (const Json::exception&) {
      return false;
    }
  }

  bool surfaces_unchecked(const Json& g, const Json& vertices, std::vector<Surface>& out) const {
    const std::string type = g.value("type", "");
    const Json& b = g.at("boundaries");
    const Json* sem = g.contains("semantics") ? &g["semantics"] : nullptr;
    auto semantic = [&](const Json* values) -> std::string {
      if (!sem || !values || !values->is_number_integer()) return "";
      const auto k = values->get<std::size_t>();
      return k < sem->at("surfaces").size() ? sem->at("surfaces").at(k).value("type", "") : "";
    };
    auto add = [&](const Json& surface, const Json* value) {
      Surface s{{}, semantic(value)};
      for (const Json& ring : surface) {
        std::vector<P3> pts;
        for (const Json& i : ring) {
          if (!i.is_number_integer()) return false;
          const auto k = i.get<long long>();
          if (k < 0 || k >= static_cast<long long>(vertices.size())) return false;
          const Json& v = vertices[static_cast<std::size_t>(k)];
          if (!v.is_array() || v.size() < 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) return false;
          const P3 p{v[0].get<double>() * scale_[0] + translate_[0], v[1].get<double>() * scale_[1] + translate_[1],
                     v[2].get<double>() * scale_[2] + translate_[2]};
          // Finite and below 1e9 (a thousand km, any CRS in metres; beyond, rounding to the 1 mm grid overflows).
          if (!(std::abs(p[0]) < 1e9 && std::abs(p[1]) < 1e9 && std::abs(p[2]) < 1e9)) return false;
          pts.push_back(p);
        }
        s.rings.push_back(std::move(pts));
      }
      out.push_back(std::move(s));
      return true;
    };
    auto values_at = [&](std::initializer_list<std::size_t> path) -> const Json* {
      if (!sem || !sem->contains("values")) return nullptr;
      const Json* v = &(*sem)["values"];
      for (std::size_t k : path) {
        if (!v->is_array() || k >= v->size()) return nullptr;
        v = &(*v)[k];
      }
      return v;
    };
    if (type == "MultiSurface" || type == "CompositeSurface") {
      for (std::size_t s = 0; s < b.size(); ++s)
        if (!add(b.at(s), values_at({s}))) return false;
    } else if (type == "Solid") {
      for (std::size_t s = 0; s < b.at(0).size(); ++s)
        if (!add(b.at(0).at(s), values_at({0, s}))) return false;
    } else if (type == "MultiSolid" || type == "CompositeSolid") {
      for (std::size_t k = 0; k < b.size(); ++k)
        for (std::size_t s = 0; s < b.at(k).at(0).size(); ++s)
          if (!add(b.at(k).at(0).at(s), values_at({k, 0, s}))) return false;
    }
    return true;
  }

  void read_object(const std::string& object_id, const Json& o, const Json& vertices, ogr::RawInput& in) {
    const std::string id = stem_ + ":" + object_id;
    report_.add_source(id, path_, static_cast<long long>(fid_++));
    const Json* g = chosen(o);
    if (!g) {
      reject(id, Code::input_empty_geometry,
             params_.lod == "auto" ? "no geometry" : "no geometry of LoD " + params_.lod + " (--lod)");
      return;
    }
    std::vector<Surface> surfaces;
    if (!surfaces_of(*g, vertices, surfaces)) {
      reject(id, Code::input_unreadable, "a vertex index is not one of the vertices, or a vertex is not three numbers below 1e9");
      return;
    }
    auto [edges, ground, top, roofs] = outline_of(surfaces);
    std::string problem;
    const auto faces = solids::union_faces(edges, &problem);
    if (faces.empty() || !problem.empty()) {
      reject(id, Code::input_empty_geometry, faces.empty() ? "no ground surface (nor a face facing down)"
                                                           : "its ground surfaces do not make polygons: " + problem);
      return;
    }
    const std::string lod = g->contains("lod") ? (*g)["lod"].is_string() ? (*g)["lod"].get<std::string>() : (*g)["lod"].dump() : "";
    if (std::strtod(lod.c_str(), nullptr) >= 2 && !roofs.empty()) top = weighted_percentile(roofs);
    ogr::RawFeature f;
    f.id = id;
    for (const auto& face : faces) {
      ogr::RawPolygon poly;
      for (const auto& loop : face) {
        ogr::RawRing ring;
        for (const Point& p : loop) ring.push_back({p.x(), p.y()});
        poly.push_back(std::move(ring));
      }
      f.parts.push_back(std::move(poly));
      f.part_grounds.push_back(ground);
    }
    f.height = top - ground;
    if (!(f.height > 0)) {
      reject(id, Code::input_bad_height, "its top is not above its ground");
      return;
    }
    HeightRecord record;
    record.source = "cityjson LoD " + lod;
    record.metres = f.height;
    record.ground = ground;
    report_.source(id).parts.resize(f.parts.size());
    report_.source(id).heights.assign(f.parts.size(), record);
    in.features.push_back(std::move(f));
  }

  double weighted_percentile(std::vector<std::pair<double, double>> roofs) const {
    std::sort(roofs.begin(), roofs.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    double total = 0;
    for (const auto& r : roofs) total += r.first;
    const double want = params_.height_percentile.value_or(kLod2Percentile) / 100 * total;
    double sum = 0;
    for (const auto& r : roofs)
      if ((sum += r.first) >= want) return r.second;
    return roofs.back().second;
  }

  std::string path_, stem_;
  const Params& params_;
  Report& report_;
  double scale_[3] = {1, 1, 1}, translate_[3] = {0, 0, 0};
  std::size_t fid_ = 0;
  std::map<std::string, std::size_t> ignored_;
  double volume_ = 0;  // of the solids checked, m3
};

}  // namespace

bool is_cityjson_input(const std::string& path) {
  const std::string low = ogr::lower(path);
  if (low.ends_with(".city.json") || low.ends_with(".city.jsonl")) return true;
  if (!low.ends_with(".json") && !low.ends_with(".jsonl")) return false;
  // The file's first and last 4 kB: "type" may come after "CityObjects" (keys sorted) or before it.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  std::string head(4096, '\0'), tail(4096, '\0');
  in.seekg(0);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  in.clear();
  in.seekg(std::max<std::streamoff>(0, size - 4096));
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  tail.resize(static_cast<std::size_t>(in.gcount()));
  const std::string both = head + tail;
  return both.find("\"CityJSON\"") != std::string::npos || both.find("\"CityObjects\"") != std::string::npos;
}

namespace {

// Reads the file's header into `reader` (and `header`), then calls objects(CityObjects, vertices) with the
// document's, or (CityJSONSeq) with each feature's; a JSON error is an InputError naming the file.
template <typename Objects>
void read_documents(const std::string& path, Reader& reader, ogr::RawInput& header, Objects&& objects) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, "cannot be opened");
  try {
    if (ogr::lower(path).ends_with(".jsonl")) {
      bool first = true;
      for (std::string line; std::getline(file, line);) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const Json doc = Json::parse(line);
        if (first) {
          reader.header(doc, header);
          first = false;
        } else if (doc.value("type", "") == "CityJSONFeature") {
          objects(doc.value("CityObjects", Json::object()), doc.value("vertices", Json::array()));
        }
      }
      if (first) throw InputError(path, "empty: no CityJSON header line");
    } else {
      const Json doc = Json::parse(file);
      reader.header(doc, header);
      objects(doc.value("CityObjects", Json::object()), doc.value("vertices", Json::array()));
    }
  } catch (const Json::exception& e) {
    throw InputError(path, std::string("not valid CityJSON: ") + e.what());
  }
}

}  // namespace

void read_cityjson(const std::string& path, const Params& params, Report& report, ogr::RawInput& in) {
  in.path = path;
  Reader reader(path, params, report);
  read_documents(path, reader, in, [&](const Json& objects, const Json& vertices) { reader.objects(objects, vertices, in); });
  reader.finish();
}

SolidsChecked check_cityjson_solids(const std::string& path, const Params& params, Report& report) {
  ogr::RawInput header;
  Reader reader(path, params, report);
  std::size_t checked = 0;
  read_documents(path, reader, header,
                 [&](const Json& objects, const Json& vertices) { checked += reader.check_solids(objects, vertices); });
  return {checked, reader.volume_checked()};
}

}  // namespace citymorph::io
