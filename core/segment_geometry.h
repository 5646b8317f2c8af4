// Small constructions on segments shared by the stages that measure distances between walls and shape them.
#pragma once

#include <cmath>
#include <utility>

#include "core/kernel.h"

namespace citymorph {

// The point of segment s nearest to p.
inline Point nearest_on(const Segment& s, const Point& p) {
  if (CGAL::squared_distance(p, s) == CGAL::squared_distance(p, s.source())) return s.source();
  if (CGAL::squared_distance(p, s) == CGAL::squared_distance(p, s.target())) return s.target();
  return s.supporting_line().projection(p);
}

// The closest points of two segments that do not cross (an end point of one and its nearest point on the other).
inline std::pair<Point, Point> closest_points(const Segment& s, const Segment& t) {
  std::pair<Point, Point> best{s.source(), nearest_on(t, s.source())};
  double best2 = CGAL::to_double(CGAL::squared_distance(best.first, best.second));
  auto consider = [&](const Point& p, const Point& q) {
    const double d2 = CGAL::to_double(CGAL::squared_distance(p, q));
    if (d2 < best2) best2 = d2, best = {p, q};
  };
  consider(s.target(), nearest_on(t, s.target()));
  consider(nearest_on(s, t.source()), t.source());
  consider(nearest_on(s, t.target()), t.target());
  return best;
}

// The distance from a to b: the length of the wall between them.
inline double length(const Point& a, const Point& b) { return std::hypot(b.x() - a.x(), b.y() - a.y()); }

}  // namespace citymorph
