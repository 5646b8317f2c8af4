// Closed loops from the directed boundary edges of a planar region, and the faces they bound: how the group solids'
// floors and roofs, and the fluid solid's ground, are made from footprint edges.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/kernel.h"

namespace citymorph::solids {

using Edge = std::pair<Point, Point>;  // directed

// Calls fn(p, q) with every directed edge of the footprint, its outer ring and then its holes (interior on the left).
template <typename F>
void for_each_edge(const Footprint& f, F fn) {
  auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) fn(r[i], r[(i + 1) % r.size()]);
  };
  for_each_ring(f, ring);
}

// Directed edges with the interior on their left, chained into closed loops. Where parts of the region meet at a
// vertex, the next edge is the first clockwise from the way back, so each part gets a loop of its own. A boundary
// that does not close sets `problem` (when given).
std::vector<std::vector<Point>> boundary_loops(std::vector<Edge> edges, std::string* problem);

// Loops (interior on the left) as faces: each counter-clockwise loop an outer bound, each clockwise one a hole of the
// smallest outer bound around it. A loop that is neither sets `problem`.
std::vector<std::vector<std::vector<Point>>> faces_of(const std::vector<std::vector<Point>>& loops,
                                                      std::string* problem);

// The faces of a region given as pieces (each by its directed edges, interior on the left): an edge whose reverse
// another piece has is inside the region and cancels; the rest make the loops and faces, as faces_of does.
std::vector<std::vector<std::vector<Point>>> union_faces(const std::vector<Edge>& edges, std::string* problem);

}  // namespace citymorph::solids
