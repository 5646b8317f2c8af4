// Small constructions on segments shared by the stages that measure distances between walls and shape them.
#pragma once

#include <cmath>

#include "core/kernel.h"

namespace citymorph {

// The point of segment s nearest to p.
inline Point nearest_on(const Segment& s, const Point& p) {
  if (CGAL::squared_distance(p, s) == CGAL::squared_distance(p, s.source())) return s.source();
  if (CGAL::squared_distance(p, s) == CGAL::squared_distance(p, s.target())) return s.target();
  return s.supporting_line().projection(p);
}

// The distance from a to b: the length of the wall between them.
inline double length(const Point& a, const Point& b) { return std::hypot(b.x() - a.x(), b.y() - a.y()); }

}  // namespace citymorph
