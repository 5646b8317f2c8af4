// The output grid: every footprint vertex is rounded to the nearest multiple of kGrid (1 mm); then, as in iterated
// snap rounding, every rounded vertex within one grid step of the inside of an edge (of any ring, its own
// included) is inserted into that edge, and the new pieces of edge are checked again, until none is left. Rounding
// therefore leaves no vertex near a wall without the same vertex on both sides of the wall (plain rounding leaves
// T-joints and hairline slivers). The arithmetic is on integer grid coordinates, so every test is exact. Repeated
// vertices and spikes rounding makes are removed; a ring that collapses is left empty, and a ring rounding makes
// touch itself is left for the caller to repair.
#pragma once

#include <vector>

#include "core/city_model.h"

namespace citymorph::repair {

inline constexpr double kGrid = 1e-3;  // metres

struct GridCounts {
  std::size_t vertices_moved = 0;     // vertices not on the grid before
  std::size_t vertices_inserted = 0;  // rounded vertices inserted into an edge
  std::size_t rings_collapsed = 0;    // rings with fewer than 3 vertices left
};

GridCounts round_to_grid(std::vector<Building>& buildings);

}  // namespace citymorph::repair
