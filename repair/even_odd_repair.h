// Polygon repair with even-odd semantics (as CGAL's Polygon_repair defines it; CGAL 5.5 does not ship
// that package): the result covers exactly the points inside an odd number of the input's rings.
#pragma once

#include <vector>

#include "core/kernel.h"

namespace citymorph::repair {

// Valid polygons (OGC rules: holes may touch the shell or each other at single points) whose union is the
// even-odd interior of all rings of `input`. Empty when that interior is empty (collapsed input).
// Built on an exact Arrangement_2 of the ring edges; new intersection points are rounded to doubles.
std::vector<Footprint> repair_even_odd(const Footprint& input);
// The same over the rings of several polygons together (a MultiPolygon).
std::vector<Footprint> repair_even_odd(const std::vector<Footprint>& inputs);

// The area two valid footprints share, computed exactly on the same arrangement machinery.
double intersection_area(const Footprint& a, const Footprint& b);

}  // namespace citymorph::repair
