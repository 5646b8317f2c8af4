// Manual edits (citymorph edit, --edits): operations on source ids, in the order made, each applied where the stage
// it concerns runs. Parameters and the region before the pipeline is built (apply_edit_params), deletions, heights
// and vertices after sanitizing (core/edit_stage.h), buildings kept as drawn and merges after simplifying
// (repair/as_drawn_stage.h). The file format is io/edits_json.h's; docs/editor.md documents both.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/city_model.h"
#include "core/params.h"

namespace citymorph {

enum class EditOp {
  remove,         // "delete": the source's buildings leave the model (suppressed, rule "edit")
  restore,        // cancels the source's deletion by an earlier edit
  set_height,     // "height": the source's buildings get this height
  keep_as_drawn,  // "keep": the source's footprints pass simplification untouched; neighbours give way to them
  merge,          // two sources' buildings become one after simplifying (they must touch)
  apart,          // two sources' buildings are never joined by the height merge
  move_vertex,    // "move-vertex"
  insert_vertex,  // "insert-vertex": a new vertex before `vertex`
  delete_vertex,  // "delete-vertex"
  region,         // the influence region: a circle (--region-center, --region-radius)
  domain,         // the flow domain: a box (--domain)
  param,          // any parameter, by its flag name
};
inline constexpr EditOp kEditOps[] = {EditOp::remove,        EditOp::restore,       EditOp::set_height,
                                      EditOp::keep_as_drawn, EditOp::merge,         EditOp::apart,
                                      EditOp::move_vertex,
                                      EditOp::insert_vertex, EditOp::delete_vertex, EditOp::region,
                                      EditOp::domain,        EditOp::param};
std::string_view edit_op_name(EditOp op);
std::optional<EditOp> edit_op_named(std::string_view name);

struct Edit {
  EditOp op = EditOp::remove;
  std::vector<std::string> sources;  // source ids ("<layer>:<fid>"); merge, apart: two; region, domain, param: none
  int part = 0;                      // vertex edits: the polygon part of the source
  int ring = 0;                      // vertex edits: 0 the outer ring, 1... its holes
  int vertex = 0;                    // vertex edits: the vertex's index in the ring as read (no closing repeat)
  double height = 0;                 // height: metres
  double x = 0, y = 0;               // move and insert: the vertex; region: its centre; domain: its lower left
  double x1 = 0, y1 = 0;             // domain: its upper right (all in the input's CRS)
  double radius = 0;                 // region: metres
  std::string name, value;           // param: the flag name (no dashes) and its value as text
};

// The pairs of source ids kept apart, in the order of the edits.
std::vector<std::pair<std::string, std::string>> apart_pairs(const std::vector<Edit>& edits);

// Whether one of the building's source parts belongs to the source feature `id` (edits name features, not parts).
bool holds_source(const Building& building, const std::string& id);

// How many source ids each operation takes.
std::size_t edit_source_count(EditOp op);

// Parameter and region edits applied to `params` in order. Throws ParamError naming the edit (from 1).
void apply_edit_params(Params& params, const std::vector<Edit>& edits);

// One line for a person: "delete osm:12", "height osm:12 = 24.5 m", "param cluster-gap = 3".
std::string describe(const Edit& edit);

}  // namespace citymorph
