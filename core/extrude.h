// Extrusion: each footprint (with holes) becomes a closed planar B-rep solid of its height.
#pragma once

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/city_model.h"

namespace citymorph {

struct PlanarFace {
  std::vector<std::vector<std::size_t>> loops;  // vertex indices; loop 0 the outer bound, then holes
  std::array<double, 3> normal;                  // outward unit normal
};

// A closed shell of planar faces. Loops run counter-clockwise seen from outside, so every edge is used
// once in each direction by the two faces that share it.
struct Solid {
  int building = 0;
  std::string name;                             // "building_<id>"
  std::vector<std::array<double, 3>> vertices;  // local metric coordinates
  std::vector<PlanarFace> faces;                // bottom, top, then the walls
};

// Conforming walls: for every footprint edge shared by two buildings (the same two points), the top of the
// lower building. A taller building's wall over that edge is split there, so that the two solids meet face to
// face and edge to edge.
class WallSplits {
 public:
  explicit WallSplits(const CityModel& model);
  // Heights strictly between the building's base and top at which its wall a-b is split.
  std::vector<double> at(const Point& a, const Point& b, const Building& building) const;

 private:
  std::map<std::pair<Point, Point>, std::vector<std::pair<int, double>>> tops_;  // edge -> (building id, top)
};

Solid extrude(const Building& building, const WallSplits* splits = nullptr);

// Faces and shared edges of a solid, for writers that need each edge once.
struct SolidEdge {
  std::size_t a, b;  // vertex indices, a < b
};
std::vector<SolidEdge> solid_edges(const Solid& solid);

}  // namespace citymorph
