// Extrusion: each footprint (with holes) becomes a closed planar B-rep solid of its height.
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/city_model.h"

namespace citymorph::solids {

struct PlanarFace {
  std::vector<std::vector<std::size_t>> loops;  // vertex indices; loop 0 the outer bound, then holes
  std::array<double, 3> normal;                  // outward unit normal
  std::string name = {};                         // the boundary it belongs to (the fluid's faces); empty otherwise
};

// The unit normal of the triangle a, b, c (counter-clockwise seen from the side it points to).
inline std::array<double, 3> unit_normal(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                         const std::array<double, 3>& c) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
  return {nx / len, ny / len, nz / len};
}

// A closed shell of planar faces. Loops run counter-clockwise seen from outside, so every edge is used
// once in each direction by the two faces that share it.
struct Solid {
  int building = 0;                             // the building's id; of a group, its first building's
  bool group = false;                           // one solid of several buildings (--solids group)
  std::string name;                             // "building_<id>", "group_<id>"
  std::vector<std::array<double, 3>> vertices;  // local metric coordinates
  std::vector<PlanarFace> faces;                // bottom, top, then the walls
};

// Conforming walls: for every footprint edge shared by two buildings (the same two points), the top of the
// lower building. A taller building's wall over that edge is split there, so that the two solids meet face to
// face and edge to edge. Likewise at every footprint vertex shared by two buildings (also where they share no
// wall there), the taller one's vertical edge gets a vertex at the lower one's top.
class WallSplits {
 public:
  explicit WallSplits(const CityModel& model);
  // Heights strictly between the building's base and top at which its wall a-b is split.
  std::vector<double> at(const Point& a, const Point& b, const Building& building) const;
  // Heights strictly between the building's base and top at which its vertical edge at p is split.
  std::vector<double> at(const Point& p, const Building& building) const;

 private:
  struct EdgeHash {
    std::size_t operator()(const std::pair<Point, Point>& e) const;
  };
  // undirected edge (a vertex: both ends the same) -> (building id, top); hashed: looked up for every wall and
  // vertex of every solid written
  std::unordered_map<std::pair<Point, Point>, std::vector<std::pair<int, double>>, EdgeHash> tops_;
};

// The terrain the walls end on: the model's, unless there is none or the bases are flat (--flat-bases).
inline const Terrain* ground_of(const CityModel& model) {
  return model.terrain && !model.flat_bases ? &*model.terrain : nullptr;
}

// With `ground`, the walls end on the terrain along the outline and the floor is the terrain's triangles under the
// building; without, the floor is flat at the building's base.
Solid extrude(const Building& building, const WallSplits* splits = nullptr, const Terrain* ground = nullptr);

// --solids group: buildings that share wall edges (and stand on the same base) become one solid. Its floor is
// their union, each roof level one face per connected part, and the walls between them only where the
// heights differ (the step from the lower roof up to the taller one). The units are core/city_model.h's SolidUnit.
// Groups of buildings connected by shared edges with the same base (any base on a terrain), in the order of their
// first building.
std::vector<std::vector<std::size_t>> wall_groups(const CityModel& model);

// The solid of a group (two or more buildings). Not checked: see solid_problem.
Solid extrude_group(const CityModel& model, const std::vector<std::size_t>& members);

// Why the faces are not one closed 2-manifold shell (an edge not used once in each direction, a vertex twice
// on one face, a loop of fewer than three vertices); nullopt when they are.
std::optional<std::string> solid_problem(const Solid& solid);

// One unit per building, or (grouped) one per wall group; a group whose solid has a problem (taller buildings
// meeting only along a vertical edge over lower ones) stays one solid per building, its problem in `split`.
struct SplitGroup {
  std::vector<std::size_t> buildings;
  std::string problem;
};
std::vector<SolidUnit> plan_solids(const CityModel& model, bool grouped, std::vector<SplitGroup>* split = nullptr);

// Calls fn with every solid of the plan, in order (building units extruded with the wall splits).
template <typename F>
void for_each_solid(const CityModel& model, const std::vector<SolidUnit>& plan, const WallSplits* splits, F fn) {
  for (const SolidUnit& unit : plan) {
    if (unit.grouped) {
      fn(extrude_group(model, unit.buildings));
    } else {
      for (std::size_t i : unit.buildings) fn(extrude(model.buildings[i], splits, ground_of(model)));
    }
  }
}

// Faces and shared edges of a solid, for writers that need each edge once.
struct SolidEdge {
  std::size_t a, b;  // vertex indices, a < b
};
std::vector<SolidEdge> solid_edges(const Solid& solid);

}  // namespace citymorph::solids
