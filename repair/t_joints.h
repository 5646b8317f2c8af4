// T-joints the noding cannot see (a vertex within 1 mm of another building's wall without touching it) and vertices
// of neighbours left a millimetre or two apart: the vertex is inserted into the wall, or the two vertices become one.
#pragma once

#include <set>
#include <vector>

#include "core/city_model.h"
#include "repair/repair_counts.h"

namespace citymorph::repair {

inline constexpr double kNearVertex = 0.01;  // metres: vertices of two buildings this close after noding become one

// A vertex within kOnEdge of another building's edge (a near T-joint the noding cannot see, since the two do
// not touch) is inserted into that edge, when the edge's ring stays valid. Returns the ids of the buildings
// whose edges received vertices.
std::set<int> insert_near_t_joints(std::vector<Building>& buildings, RepairCounts& n);

// Vertices of different buildings closer than `tol` (noding and rounding leave them a millimetre or two apart:
// a wall then ends 1 mm short of the junction it belongs to) become one: each moves to the nearby point used by
// the most buildings (then the smallest). A ring this would make invalid keeps its vertices.
void merge_near_vertices(std::vector<Building>& buildings, double tol, RepairCounts& n);

}  // namespace citymorph::repair
