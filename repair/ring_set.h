// The rings of a set of buildings as plain vertex lists, for the repair steps that move and insert vertices
// (snapping, T-joint insertion), and the index of their distinct points.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "core/city_model.h"
#include "repair/cell_grid.h"

namespace citymorph::repair {

// Every ring of every building as a plain vertex list.
struct Rings {
  std::vector<std::vector<Point>> pts;
  std::vector<std::size_t> owner;  // building index of each ring
};

Rings unpack(const std::vector<Building>& buildings);
// The rings back into the buildings they came from (the same buildings, in the same order).
void pack(const Rings& r, std::vector<Building>& buildings);

// Whether every changed ring (ring index -> its new vertices) is still a valid ring.
bool rings_stay_valid(const std::map<std::uint32_t, std::vector<Point>>& rings);

// Points to insert into ring edges: (ring, edge index) -> points on that edge.
using EdgeInserts = std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<Point>>;
// Inserts them, each edge's points in order from its start, without repeating a vertex.
void apply_inserts(Rings& r, EdgeInserts& inserts);

// The buildings, and the rings, with a vertex at each distinct point.
struct PointUse {
  std::vector<std::size_t> buildings;  // sorted
  std::vector<std::uint32_t> rings;
  bool has(std::size_t b) const { return std::binary_search(buildings.begin(), buildings.end(), b); }
};

std::map<Point, PointUse> point_uses(const Rings& r);

// Every distinct point of the rings with its uses, in a grid of 1 m cells.
struct PointIndex {
  std::map<Point, PointUse> uses;
  std::vector<const std::pair<const Point, PointUse>*> points;
  Grid grid{1.0};
  explicit PointIndex(const Rings& r);
};

}  // namespace citymorph::repair
