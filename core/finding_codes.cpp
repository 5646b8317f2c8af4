#include "core/finding_codes.h"

#include <array>
#include <stdexcept>

namespace citymorph {
namespace {

using enum Severity;
constexpr std::array kCodes = {
    CodeInfo{Code::ring_too_few_points, "ring_too_few_points", error, "ring has fewer than 3 distinct vertices"},
    CodeInfo{Code::ring_repeated_vertex, "ring_repeated_vertex", warning,
             "consecutive duplicate vertices (zero-length edges); removed"},
    CodeInfo{Code::ring_self_intersection, "ring_self_intersection", error, "edges of a ring cross or touch"},
    CodeInfo{Code::ring_zero_area, "ring_zero_area", error, "ring vertices are collinear: no interior"},
    CodeInfo{Code::ring_spike, "ring_spike", error, "the ring goes out and straight back along itself"},
    CodeInfo{Code::polygon_hole_outside, "polygon_hole_outside", error, "a hole lies (partly) outside its shell"},
    CodeInfo{Code::polygon_nested_holes, "polygon_nested_holes", error, "a hole lies inside, or overlaps, another hole"},
    CodeInfo{Code::polygon_rings_cross, "polygon_rings_cross", error, "two rings of a polygon cross or share a segment"},
    CodeInfo{Code::polygon_disconnected_interior, "polygon_disconnected_interior", error,
             "rings touch so that the interior is not connected"},
    CodeInfo{Code::polygon_rings_touch, "polygon_rings_touch", error,
             "two rings of the footprint touch at a point (valid for OGC): its solid's walls would pinch there"},
    CodeInfo{Code::partition_overlap, "partition_overlap", error, "the interiors of two buildings overlap"},
    CodeInfo{Code::partition_narrow_gap, "partition_narrow_gap", error,
             "two buildings are closer than T_gap without touching"},
    CodeInfo{Code::partition_t_joint, "partition_t_joint", error,
             "a vertex of one building lies on an edge of another that has no vertex there"},
    CodeInfo{Code::partition_corner_contact, "partition_corner_contact", error,
             "two buildings touch at points only (non-manifold in 3D)"},
    CodeInfo{Code::partition_duplicate, "partition_duplicate", error, "two buildings have the same footprint"},
    CodeInfo{Code::partition_pinch, "partition_pinch", error,
             "two buildings that share a wall also touch at a point apart from it: the space between them is "
             "pinched to a line (non-manifold in 3D)"},
    CodeInfo{Code::solid_invalid, "solid_invalid", error, "OpenCASCADE's BRepCheck_Analyzer rejects the solid"},
    CodeInfo{Code::solid_not_closed, "solid_not_closed", error, "a shell of the solid is open"},
    CodeInfo{Code::solid_non_manifold_edge, "solid_non_manifold_edge", error,
             "an edge is not shared by exactly two faces of the solid"},
    CodeInfo{Code::solid_inside_out, "solid_inside_out", error, "the solid's faces are oriented inwards"},
    CodeInfo{Code::solid_group_split, "solid_group_split", warning,
             "buildings sharing walls cannot be one manifold solid (--solids group); written one solid per building"},
    CodeInfo{Code::solid_non_conforming, "solid_non_conforming", error,
             "a vertex of one solid lies in a face of a touching solid that has no corner there (not face to face)"},
    CodeInfo{Code::solid_gap, "solid_gap", error,
             "a vertex or edge of the solid lies off its edges or faces by more than 1 mm: the solid does not close"},
    CodeInfo{Code::domain_blockage, "domain_blockage", info,
             "the buildings block more than --max-blockage of the domain's cross-section: it was enlarged (info), or "
             "kept as --domain gives it (warning)"},
    CodeInfo{Code::mesh_feature_below_cell, "mesh_feature_below_cell", warning,
             "a wall, a gap or a roof step is smaller than the wall cell size: the mesh cannot resolve it"},
    CodeInfo{Code::mesh_shared_faces, "mesh_shared_faces", warning,
             "a mesh (STL, OBJ) with one solid per building: touching solids share faces, not a closed surface"},
    CodeInfo{Code::fluid_contact_opened, "fluid_contact_opened", warning,
             "two taller buildings meet only along a vertical edge: for the fluid volume, a corner of the lower side "
             "was lowered to the roof between them, so that the air is manifold there"},
    CodeInfo{Code::terrain_filled, "terrain_filled", warning,
             "the terrain's elevation data has no value at some nodes inside the domain: filled from their neighbours "
             "(the area is given)"},
    CodeInfo{Code::terrain_padded, "terrain_padded", warning,
             "the terrain's elevation data does not cover all of the domain (--terrain-pad): the ground beyond it is "
             "flat at the boundary height (the area is given)"},
    CodeInfo{Code::terrain_steep, "terrain_steep", warning,
             "the terrain under a building is steeper than --max-slope: its walls end far apart in height"},
    CodeInfo{Code::terrain_roof_raised, "terrain_roof_raised", warning,
             "a roof (ground + height) is not above the terrain all along the building's outline: raised to 1 m "
             "above its highest point"},
    CodeInfo{Code::simplify_fallback, "simplify_fallback", warning,
             "a cluster could not be simplified (the reason is given): its buildings keep their footprints from before "
             "the stage, and the repair stage repairs them"},
    CodeInfo{Code::repair_fallback, "repair_fallback", error,
             "a group of touching buildings could not be repaired (the reason is given): its buildings are rejected, "
             "the rest is written"},
    CodeInfo{Code::solid_fallback, "solid_fallback", error,
             "a building's solid could not be made (the reason is given): the building is rejected, the rest is "
             "written"},
    CodeInfo{Code::input_unreadable, "input_unreadable", error, "file, layer or feature cannot be read"},
    CodeInfo{Code::input_unsupported_geometry, "input_unsupported_geometry", error,
             "feature geometry is not a polygon or multipolygon"},
    CodeInfo{Code::input_no_height, "input_no_height", error, "no height value for the building"},
    CodeInfo{Code::input_bad_height, "input_bad_height", error, "height value is not a finite positive number"},
    CodeInfo{Code::input_non_finite_coordinate, "input_non_finite_coordinate", error,
             "a coordinate is NaN or infinite"},
    CodeInfo{Code::input_empty_geometry, "input_empty_geometry", error, "feature has no geometry"},
    CodeInfo{Code::input_crs_assumed, "input_crs_assumed", warning, "source has no CRS; one was assumed"},
    CodeInfo{Code::input_height_defaulted, "input_height_defaulted", warning,
             "no usable height; --default-height used"},
    CodeInfo{Code::input_reader_message, "input_reader_message", warning, "the GDAL driver reported a problem"},
    CodeInfo{Code::input_min_height_ignored, "input_min_height_ignored", warning,
             "an OSM min_height or building:min_level is not modelled: extruded from the ground"},
    CodeInfo{Code::input_duplicate_id, "input_duplicate_id", warning,
             "two features of one source share an id (FID): the later one's source id gets a #n suffix"},
    CodeInfo{Code::input_implausible_geometry, "input_implausible_geometry", error,
             "a footprint wider than 5 km or larger than 1 km2, or with coordinates outside lon/lat range: not a "
             "building (a damaged coordinate?)"},
    CodeInfo{Code::input_survey_unusable, "input_survey_unusable", warning,
             "the elevation survey gives no height for the footprint (too few valid samples, no roof plane, no "
             "ground): the next height source was used"},
    CodeInfo{Code::input_height_disagrees, "input_height_disagrees", warning,
             "the attribute height and the elevation survey's differ by more than --height-check (a data-quality "
             "warning; the height of the first source is kept)"},
    CodeInfo{Code::input_survey_not_covered, "input_survey_not_covered", warning,
             "the elevation survey does not cover the footprint: the next height source was used"},
    CodeInfo{Code::input_implausible_height, "input_implausible_height", error,
             "a height above --max-height (a unit mix-up or a typo): the next height source was used (warning), or "
             "the building is rejected"},
    CodeInfo{Code::input_objects_ignored, "input_objects_ignored", info,
             "a CityJSON input holds city objects that are not buildings (terrain, roads, water, ...): not read, "
             "counted by type"},
    CodeInfo{Code::input_edit_source_missing, "input_edit_source_missing", warning,
             "a manual edit (--edits) names a source id the input does not hold (the data changed since the edit was "
             "made): the edit is not applied"},
    CodeInfo{Code::input_edit_not_applied, "input_edit_not_applied", warning,
             "a manual edit (--edits) that cannot be applied as given (a vertex index the footprint does not have, "
             "a move that makes the ring invalid, a merge of buildings that do not touch): not applied"},
};

}  // namespace

std::span<const CodeInfo> all_codes() { return kCodes; }

const CodeInfo& code_info(Code code) {
  for (const CodeInfo& c : kCodes)
    if (c.code == code) return c;
  throw std::logic_error("unknown finding code " + std::to_string(static_cast<int>(code)));
}

std::string_view severity_name(Severity s) {
  switch (s) {
    case error: return "error";
    case warning: return "warning";
    case info: return "info";
  }
  return "?";
}

}  // namespace citymorph
