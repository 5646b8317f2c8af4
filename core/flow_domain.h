// The flow domain as data: the wind frame, the box around the buildings, and the mesh sized for it
// (io/cfd/domain_stage.h sizes them).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/kernel.h"

namespace citymorph {

// The wind frame: x along the flow (from the inlet to the outlet), y to its left, z up; the same origin as the local
// frame. `wind_direction` is where the wind comes from, degrees clockwise from north (270: from the west, flowing east).
struct WindFrame {
  double wind_direction = 270;
  double ux = 1, uy = 0;  // the flow direction in the local frame (east, north)

  explicit WindFrame(double wind_direction_deg = 270);
  Point to_wind(const Point& local) const;     // (along the flow, to its left)
  Point to_local(const Point& wind) const;
};

struct MeshSizes {
  double cell = 0;          // background cell edge (blockMesh), metres
  double wall_cell = 0;     // cell edge at the building walls, after refinement
  int wall_level = 0;       // refinement level of the walls: cell / 2^level = wall_cell
  std::array<int, 3> cells{};  // background cells along x, y, z
  std::array<double, 6> refinement_box{};  // xmin, ymin, zmin, xmax, ymax, zmax in the wind frame (level wall_level - 1)
  double estimated_cells = 0;
  std::array<double, 3> location_in_mesh{};  // a point in the air, inside a background cell and off every cell face
};

// The geometry's smallest features, against which the wall cell size is judged: a mesh cannot resolve a wall, a gap
// or a roof step smaller than its cells.
struct Feature {
  double size = 0;        // metres; 0 when there is none
  Point where{0, 0};      // local frame
  std::size_t below = 0;  // how many are smaller than the wall cell
};
struct MeshFeatures {
  Feature shortest_wall;   // a footprint edge
  Feature narrowest_gap;   // between two buildings that do not touch
  Feature smallest_step;   // between the roofs of two touching buildings of different heights
};

// One wind direction of a study over a round or polygonal domain (--wind-directions).
struct RoseDirection {
  double direction = 0;       // degrees clockwise from north, where the wind comes from
  double frontal_area = 0;    // the buildings' projection on the plane normal to this flow, m2
  double blockage = 0;        // over the domain's cross-section in this direction: diameter x height
  std::vector<int> inlets;    // the sectors that are inlets (core/wind_rose.h: sector_is_inlet)
};

// A round or polygonal domain: a prism around the buildings whose lateral boundary is `sectors` sectors of
// `facets` flat faces each (polygon: 1), the first sector centred on north. The domain's box is then the
// background mesh's, in the local frame (its wind frame is the local frame: wind from the west).
struct Rose {
  bool round = true;
  int sectors = 12;
  int facets = 1;
  Point centre{0, 0};         // local frame
  double radius = 0;          // of the inscribed circle: every direction's inlet and outlet at least this far out
  std::vector<RoseDirection> directions;
  // The lateral boundary's corners, counter-clockwise seen from above, sectors x facets of them: facet j of sector k
  // runs from corner k * facets + j to the next.
  std::vector<Point> corners() const;
};

struct Domain {
  WindFrame frame;
  std::optional<Rose> rose;          // a study of several directions; none: a box aligned with `frame`
  double h_max = 0;                  // the tallest building's top above the ground
  std::array<double, 4> buildings{};  // their extent in the wind frame: xmin, ymin, xmax, ymax
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0, z0 = 0, z1 = 0;  // the box, wind frame
  double frontal_area = 0;           // the union of the buildings' projections on the plane normal to the flow, m2
  double blockage = 0;               // frontal area over the cross-section (y1 - y0) x (z1 - z0)
  std::vector<std::pair<std::string, std::string>> rules;  // (size, the rule that set it): inlet, sides, outlet, top
  MeshSizes mesh;
  MeshFeatures features;
  double volume() const { return (x1 - x0) * (y1 - y0) * (z1 - z0); }
};

// The domain's rectangle in the local frame, counter-clockwise from (x0, y0): computed once here, so that every
// face and the terrain that share a corner share it exactly.
std::array<Point, 4> domain_corners(const Domain& d);

}  // namespace citymorph
