// The paper's snapping between buildings, on their rings: vertex-to-vertex snapping to the exact centroid of each
// group of close vertices (the midpoint for two), then vertex-to-edge snapping by exact projection with the vertex
// inserted into the edge. A snap that would make a ring invalid is refused (counted).
#pragma once

#include "repair/repair_counts.h"
#include "repair/ring_set.h"

namespace citymorph::repair {

// Vertex-to-vertex: each vertex gathers the nearest vertex within `tol` of every other building; the group moves
// to its exact centroid.
void snap_vertices(Rings& r, double tol, RepairCounts& n);

// Vertex-to-edge: a vertex within `tol` of another building's edge moves to its projection, which is inserted into
// that edge; up to three rounds, until nothing moves.
void snap_to_edges(Rings& r, double tol, RepairCounts& n);

}  // namespace citymorph::repair
