// Open air between two buildings (core/open_air.h) asked of their footprints: where the partition is validated (302,
// repair/validate/partition.h) and where the mesh's narrowest gap is measured (502, repair/validate/mesh_features.h).
#pragma once

#include <cstddef>
#include <vector>

#include "core/city_model.h"

namespace citymorph::validate {

// Whether `way`, a segment from the boundary of building i to the boundary of building j, runs through open air:
// its midpoint lies inside neither of them, and no other building among their neighbours (`neighbours[i]` and
// `neighbours[j]`, indices into `buildings`) holds it (inside, on a wall or within kOnEdge of one).
bool open_air(const std::vector<Building>& buildings, const std::vector<std::vector<std::size_t>>& neighbours,
              std::size_t i, std::size_t j, const Segment& way);

}  // namespace citymorph::validate
