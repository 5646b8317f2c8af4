// Stable finding codes, grouped by level: 1xx ring, 2xx polygon, 3xx partition, 4xx solid, 5xx flow domain and
// mesh, 6xx a part of a stage that failed and fell back, 9xx input.
// Numbers never change meaning; new codes get new numbers.
#pragma once

#include <span>
#include <string_view>

namespace citymorph {

enum class Severity { error, warning, info };

enum class Code : int {
  // 1xx ring
  ring_too_few_points = 101,     // fewer than 3 distinct vertices
  ring_repeated_vertex = 102,    // consecutive duplicate vertices (zero-length edges)
  ring_self_intersection = 103,  // edges of one ring cross or touch
  ring_zero_area = 104,          // all vertices collinear
  ring_spike = 105,              // the ring goes out and straight back along itself
  // 2xx polygon
  polygon_hole_outside = 201,    // a hole lies (partly) outside its shell
  polygon_nested_holes = 202,    // a hole lies inside, or overlaps, another hole
  polygon_rings_cross = 203,     // two rings cross or share a segment
  polygon_disconnected_interior = 204,  // rings touch so that the interior falls apart
  polygon_rings_touch = 205,     // two rings touch at a point: the solid's walls would pinch there
  // 3xx partition between buildings
  partition_overlap = 301,       // the interiors of two buildings overlap
  partition_narrow_gap = 302,    // two buildings closer than T_gap without touching
  partition_t_joint = 303,       // a vertex of one building on an edge of another that has no vertex there
  partition_corner_contact = 304,  // two buildings touch at points only (non-manifold in 3D)
  partition_duplicate = 305,     // two buildings with the same footprint
  partition_pinch = 306,         // two buildings that share a wall also touch at a point apart from it
  // 4xx solid (STEP/IGES read back with OpenCASCADE)
  solid_invalid = 401,           // OpenCASCADE's BRepCheck_Analyzer rejects the solid
  solid_not_closed = 402,        // a shell of the solid is open
  solid_non_manifold_edge = 403,  // an edge not shared by exactly two faces of the solid
  solid_inside_out = 404,        // the solid's volume is negative: faces oriented inwards
  solid_group_split = 405,       // --solids group: a group cannot be one manifold solid; one per building
  solid_non_conforming = 406,    // a vertex of one solid lies in a face of another without a corner there
  solid_gap = 407,               // a vertex or edge of the solid is off its edges or faces by more than 1 mm
  // 5xx flow domain and mesh (the CFD case, the fluid volume)
  domain_blockage = 501,          // blockage above --max-blockage: the cross-section enlarged (info), or kept (--domain)
  mesh_feature_below_cell = 502,  // a wall, gap or roof step smaller than the wall cell size (warning)
  mesh_shared_faces = 503,        // STL/OBJ with one solid per building: touching solids share faces (warning)
  fluid_contact_opened = 504,     // the fluid: a vertical edge contact opened by lowering a corner (warning)
  terrain_filled = 520,           // no-data in the terrain's elevation data filled by interpolation (warning)
  terrain_padded = 521,           // domain ground beyond the elevation data made flat (--terrain-pad, warning)
  terrain_steep = 522,            // terrain under a building steeper than --max-slope (warning)
  terrain_roof_raised = 523,      // a roof at or below the terrain along its outline, raised above it (warning)
  // 9xx input
  simplify_fallback = 601,      // a cluster could not be simplified: its buildings kept their shape before the stage
  repair_fallback = 602,        // a touching group could not be repaired: its buildings rejected
  solid_fallback = 603,         // a building's solid could not be made: the building rejected

  input_unreadable = 901,        // file or layer cannot be opened or read
  input_unsupported_geometry = 902,
  input_no_height = 903,         // height attribute empty or missing
  input_bad_height = 904,        // height attribute not a finite positive number
  input_non_finite_coordinate = 905,
  input_empty_geometry = 906,
  input_crs_assumed = 907,       // no CRS in the source: one was assumed
  input_height_defaulted = 908,  // --default-height used
  input_reader_message = 909,    // the GDAL driver reported a problem with a feature
  input_min_height_ignored = 910,  // an OSM part's min_height / building:min_level: extruded from the ground
  input_duplicate_id = 911,        // two features of one source share an id (FID): the later one renamed
  input_implausible_geometry = 912,  // a footprint larger than any building, or outside the CRS's range
  input_survey_unusable = 913,     // the elevation survey gives no height for a footprint: the next source used
  input_height_disagrees = 914,    // an attribute height and the survey's differ by more than --height-check
  input_survey_not_covered = 915,  // the elevation survey does not cover the footprint: the next source used
  input_implausible_height = 916,  // a height above --max-height: the next source used, or the building rejected
  input_objects_ignored = 917,     // CityJSON input: city objects that are not buildings, not read (info)
  input_edit_source_missing = 918,  // a manual edit names a source id the input does not have: not applied
  input_edit_not_applied = 919,     // a manual edit that cannot be applied (a vertex that is not there, ...)
};

struct CodeInfo {
  Code code;
  std::string_view name;
  Severity severity;
  std::string_view description;
};

std::span<const CodeInfo> all_codes();
const CodeInfo& code_info(Code code);
std::string_view severity_name(Severity s);

}  // namespace citymorph
