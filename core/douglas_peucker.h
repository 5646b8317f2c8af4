// Douglas-Peucker line simplification, shared by the raster stage (per arc) and the vector baseline.
#pragma once

#include <vector>

#include "core/kernel.h"

namespace citymorph {

// Where p projects onto the segment ab, as the parameter t of a + t (b - a), clamped to [0, 1] (0 when a = b).
double projection_parameter(const Point& p, const Point& a, const Point& b);

// Distance from p to the segment ab.
double distance_to_segment(const Point& p, const Point& a, const Point& b);

// Indices of the points kept (always the first and the last): every dropped point lies within `tolerance`
// of the segment between the kept points around it.
std::vector<std::size_t> douglas_peucker(const std::vector<Point>& points, double tolerance);

// The same guarantee with as few points kept as any choice of them allows (Imai and Iri's shortest path over the
// valid shortcuts); of the choices with that many, the one whose dropped points lie closest (least squares) to
// the walls kept.
std::vector<std::size_t> fewest_points(const std::vector<Point>& points, double tolerance);

}  // namespace citymorph
