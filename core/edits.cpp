#include "core/edits.h"

#include <algorithm>
#include <sstream>

namespace citymorph {

std::string_view edit_op_name(EditOp op) {
  switch (op) {
    case EditOp::remove: return "delete";
    case EditOp::restore: return "restore";
    case EditOp::set_height: return "height";
    case EditOp::keep_as_drawn: return "keep";
    case EditOp::merge: return "merge";
    case EditOp::apart: return "apart";
    case EditOp::move_vertex: return "move-vertex";
    case EditOp::insert_vertex: return "insert-vertex";
    case EditOp::delete_vertex: return "delete-vertex";
    case EditOp::region: return "region";
    case EditOp::domain: return "domain";
    case EditOp::param: return "param";
  }
  return "?";
}

std::optional<EditOp> edit_op_named(std::string_view name) {
  for (EditOp op : kEditOps)
    if (edit_op_name(op) == name) return op;
  return std::nullopt;
}

std::size_t edit_source_count(EditOp op) {
  switch (op) {
    case EditOp::merge:
    case EditOp::apart: return 2;
    case EditOp::region:
    case EditOp::domain:
    case EditOp::param: return 0;
    default: return 1;
  }
}

bool holds_source(const Building& building, const std::string& id) {
  return std::any_of(building.sources.begin(), building.sources.end(), [&](const SourceRef& s) { return s.feature == id; });
}

std::vector<std::pair<std::string, std::string>> apart_pairs(const std::vector<Edit>& edits) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Edit& e : edits)
    if (e.op == EditOp::apart) out.emplace_back(e.sources[0], e.sources[1]);
  return out;
}

void apply_edit_params(Params& params, const std::vector<Edit>& edits) {
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const Edit& e = edits[i];
    try {
      if (e.op == EditOp::param) {
        if (e.name == "edits") throw ParamError("--edits cannot be set by an edit");
        const ParamSpec* spec = find_param(e.name);
        if (!spec) throw ParamError("unknown parameter '" + e.name + "'");
        set_param(params, *spec, e.value);
      } else if (e.op == EditOp::region) {
        std::ostringstream centre;
        centre.precision(17);
        centre << e.x << ',' << e.y;
        std::ostringstream radius;
        radius.precision(17);
        radius << e.radius;
        set_param(params, *find_param("region-center"), centre.str());
        set_param(params, *find_param("region-radius"), radius.str());
      } else if (e.op == EditOp::domain) {
        std::ostringstream box;
        box.precision(17);
        box << e.x << ',' << e.y << ',' << e.x1 << ',' << e.y1;
        set_param(params, *find_param("domain"), box.str());
      }
    } catch (const ParamError& err) {
      throw ParamError("edit " + std::to_string(i + 1) + " (" + describe(e) + "): " + err.what());
    }
  }
}

std::string describe(const Edit& e) {
  std::ostringstream os;
  os.precision(10);
  os << edit_op_name(e.op);
  for (const std::string& s : e.sources) os << ' ' << s;
  switch (e.op) {
    case EditOp::set_height: os << " = " << e.height << " m"; break;
    case EditOp::move_vertex:
    case EditOp::insert_vertex: os << " part " << e.part << " ring " << e.ring << " vertex " << e.vertex << " to (" << e.x << ", " << e.y << ')'; break;
    case EditOp::delete_vertex: os << " part " << e.part << " ring " << e.ring << " vertex " << e.vertex; break;
    case EditOp::region: os << " centre (" << e.x << ", " << e.y << ") radius " << e.radius << " m"; break;
    case EditOp::domain: os << " (" << e.x << ", " << e.y << ") to (" << e.x1 << ", " << e.y1 << ')'; break;
    case EditOp::param: os << ' ' << e.name << " = " << e.value; break;
    default: break;
  }
  return os.str();
}

}  // namespace citymorph
