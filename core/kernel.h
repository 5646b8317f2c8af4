// Kernel typedefs for the whole project: one place to choose them.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

namespace citymorph {

// Exact predicates, double coordinates: storage and every test of geometry.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Exact constructions: where new points are built (snapping, intersections).
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;

using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;
using Ring = CGAL::Polygon_2<Kernel>;
using Footprint = CGAL::Polygon_with_holes_2<Kernel>;

// Calls fn with the footprint's outer ring, then with each of its holes in order.
template <typename FootprintType, typename Fn>
void for_each_ring(FootprintType& footprint, Fn&& fn) {
  fn(footprint.outer_boundary());
  for (auto& hole : footprint.holes()) fn(hole);
}

// A stored point in the exact kernel: the same coordinates, nothing rounded.
inline ExactKernel::Point_2 to_exact(const Point& p) { return ExactKernel::Point_2(p.x(), p.y()); }
// An exact point stored: each coordinate rounded to the nearest double.
inline Point from_exact(const ExactKernel::Point_2& p) { return Point(CGAL::to_double(p.x()), CGAL::to_double(p.y())); }

}  // namespace citymorph
