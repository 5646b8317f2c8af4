#include "io/edits_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace citymorph::io {
namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& origin, const std::string& where, const std::string& why) {
  throw InputError(origin, where + why);
}

double number(const Json& j, const char* key, const std::string& origin, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) fail(origin, where, std::string("needs the number \"") + key + "\"");
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) fail(origin, where, std::string("\"") + key + "\" is not finite");
  return v;
}

int index(const Json& j, const char* key, const std::string& origin, const std::string& where) {
  if (!j.contains(key)) return 0;
  if (!j[key].is_number_integer()) fail(origin, where, std::string("\"") + key + "\" must be a whole number");
  const long long v = j[key].get<long long>();
  if (v < 0 || v > 1'000'000) fail(origin, where, std::string("\"") + key + "\" is out of range");
  return static_cast<int>(v);
}

std::string text(const Json& j, const char* key, const std::string& origin, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string()) fail(origin, where, std::string("needs the text \"") + key + "\"");
  return j[key].get<std::string>();
}

Edit from_json(const Json& j, const std::string& origin, const std::string& where) {
  if (!j.is_object()) fail(origin, where, "is not a JSON object");
  const std::string op_name = text(j, "op", origin, where);
  const std::optional<EditOp> op = edit_op_named(op_name);
  if (!op) fail(origin, where, "unknown op \"" + op_name + "\"");
  Edit e;
  e.op = *op;
  const std::size_t n = edit_source_count(e.op);
  if (n == 1) e.sources = {text(j, "source", origin, where)};
  if (n == 2) {
    if (!j.contains("sources") || !j["sources"].is_array() || j["sources"].size() != 2 || !j["sources"][0].is_string() ||
        !j["sources"][1].is_string())
      fail(origin, where, "needs \"sources\": two source ids");
    e.sources = {j["sources"][0].get<std::string>(), j["sources"][1].get<std::string>()};
    if (e.sources[0] == e.sources[1]) fail(origin, where, "names one source twice");
  }
  switch (e.op) {
    case EditOp::set_height: e.height = number(j, "height", origin, where); break;
    case EditOp::move_vertex:
    case EditOp::insert_vertex:
      e.x = number(j, "x", origin, where);
      e.y = number(j, "y", origin, where);
      [[fallthrough]];
    case EditOp::delete_vertex:
      e.part = index(j, "part", origin, where);
      e.ring = index(j, "ring", origin, where);
      e.vertex = index(j, "vertex", origin, where);
      break;
    case EditOp::region:
      if (!j.contains("center") || !j["center"].is_array() || j["center"].size() != 2 || !j["center"][0].is_number() ||
          !j["center"][1].is_number())
        fail(origin, where, "needs \"center\": [x, y] in the input's CRS");
      e.x = j["center"][0].get<double>();
      e.y = j["center"][1].get<double>();
      e.radius = number(j, "radius", origin, where);
      if (!std::isfinite(e.x) || !std::isfinite(e.y) || !(e.radius > 0)) fail(origin, where, "needs a finite centre and a positive radius");
      break;
    case EditOp::domain: {
      const char* need = "needs \"box\": [x0, y0, x1, y1] in the input's CRS, x0 < x1 and y0 < y1";
      if (!j.contains("box") || !j["box"].is_array() || j["box"].size() != 4) fail(origin, where, need);
      double v[4];
      for (int k = 0; k < 4; ++k) {
        if (!j["box"][k].is_number() || !std::isfinite(v[k] = j["box"][k].get<double>())) fail(origin, where, need);
      }
      if (!(v[0] < v[2] && v[1] < v[3])) fail(origin, where, need);
      e.x = v[0], e.y = v[1], e.x1 = v[2], e.y1 = v[3];
      break;
    }
    case EditOp::param:
      e.name = text(j, "name", origin, where);
      if (j.contains("value") && j["value"].is_number()) {
        std::ostringstream os;
        os.precision(17);
        os << j["value"].get<double>();
        e.value = os.str();
      } else {
        e.value = text(j, "value", origin, where);
      }
      break;
    default: break;
  }
  return e;
}

Json to_json(const Edit& e) {
  Json j;
  j["op"] = std::string(edit_op_name(e.op));
  if (e.sources.size() == 1) j["source"] = e.sources[0];
  if (e.sources.size() == 2) j["sources"] = e.sources;
  switch (e.op) {
    case EditOp::set_height: j["height"] = e.height; break;
    case EditOp::move_vertex:
    case EditOp::insert_vertex:
    case EditOp::delete_vertex:
      j["part"] = e.part;
      j["ring"] = e.ring;
      j["vertex"] = e.vertex;
      if (e.op != EditOp::delete_vertex) j["x"] = e.x, j["y"] = e.y;
      break;
    case EditOp::region:
      j["center"] = {e.x, e.y};
      j["radius"] = e.radius;
      break;
    case EditOp::domain: j["box"] = {e.x, e.y, e.x1, e.y1}; break;
    case EditOp::param:
      j["name"] = e.name;
      j["value"] = e.value;
      break;
    default: break;
  }
  return j;
}

Json parse(const std::string& text, const std::string& origin) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError(origin, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

std::vector<Edit> parse_edits(const std::string& text, const std::string& origin) {
  const Json j = parse(text, origin);
  if (!j.is_object() || !j.contains("citymorph_edits") || !j["citymorph_edits"].is_number_integer())
    throw InputError(origin, "not an edits file (no \"citymorph_edits\" version)");
  if (j["citymorph_edits"].get<long long>() != kEditsVersion)
    throw InputError(origin, "edits version " + j["citymorph_edits"].dump() + " (this citymorph reads version " +
                                 std::to_string(kEditsVersion) + ")");
  if (!j.contains("edits") || !j["edits"].is_array()) throw InputError(origin, "no \"edits\" list");
  std::vector<Edit> edits;
  for (std::size_t i = 0; i < j["edits"].size(); ++i)
    edits.push_back(from_json(j["edits"][i], origin, "edit " + std::to_string(i + 1) + ": "));
  return edits;
}

std::string edit_json(const Edit& edit) { return to_json(edit).dump(); }

Edit parse_edit(const std::string& text, const std::string& origin) { return from_json(parse(text, origin), origin, "edit: "); }

std::string edits_json(const std::vector<Edit>& edits) {
  // One edit per line: a diff of two sessions reads edit by edit.
  std::string out = "{\n  \"citymorph_edits\": " + std::to_string(kEditsVersion) + ",\n  \"edits\": [";
  for (std::size_t i = 0; i < edits.size(); ++i) out += (i ? ",\n    " : "\n    ") + to_json(edits[i]).dump();
  out += edits.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

std::vector<Edit> read_edits(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the edits file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_edits(text.str(), path);
}

void write_edits(const std::vector<Edit>& edits, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << edits_json(edits);
    if (!out.flush()) throw std::runtime_error(path + ": cannot write the edits file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot write the edits file: " + ec.message());
}

}  // namespace citymorph::io
