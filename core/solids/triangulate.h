// Triangles of a footprint (with holes) by a constrained Delaunay triangulation: for mesh formats (STL, OBJ).
#pragma once

#include <array>
#include <vector>

#include "core/kernel.h"

namespace citymorph::solids {

// Counter-clockwise triangles covering exactly the footprint; vertices are the footprint's own.
std::vector<std::array<Point, 3>> triangulate(const Footprint& footprint);

}  // namespace citymorph::solids
