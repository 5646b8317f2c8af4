// Exact polygon operations on a CGAL Arrangement_2 (EPECK): even-odd repair (as CGAL's Polygon_repair
// defines it; CGAL 5.5 does not ship that package), difference, intersection and growing by a distance.
// Results are valid polygons (OGC rules); new intersection points are rounded to doubles.
#pragma once

#include <vector>

#include "core/kernel.h"

namespace citymorph::repair {

// Valid polygons (holes may touch the shell or each other at single points) covering exactly the points
// inside an odd number of the rings of `input`. Empty when that interior is empty (collapsed input).
std::vector<Footprint> repair_even_odd(const Footprint& input);
// The same over the rings of several polygons together (a MultiPolygon).
std::vector<Footprint> repair_even_odd(const std::vector<Footprint>& inputs);

// The axis-parallel square of half side `half` around c, counter-clockwise.
Footprint square_around(const Point& c, double half);
// The rectangle `box` grown by `margin` on every side, counter-clockwise.
Footprint box_around(const CGAL::Bbox_2& box, double margin);

// A footprint whose rings touch at points (valid for OGC; a pinch in its solid) made one whose rings do not: a hole
// smaller than kFillHoleArea that touches another ring is filled, a larger one loses what lies within kPinchFill of
// the touch (filled with the building's material), and after eight such cuts the hole is filled whole.
constexpr double kFillHoleArea = 10;  // m2: the paper's smallest building (B_a); a smaller courtyard is no flow
constexpr double kPinchFill = 0.5;    // m: half the side of the square filled around a touch
Footprint close_pinches(Footprint footprint);

// The even-odd repair with its pinches closed: footprints that validate clean and make manifold solids.
std::vector<Footprint> repair_for_solids(const Footprint& input);

// The parts of valid `a` outside valid `b`.
std::vector<Footprint> subtract(const Footprint& a, const Footprint& b);

// The parts two valid footprints share.
std::vector<Footprint> intersect(const Footprint& a, const Footprint& b);

// Valid `f` grown by `distance`: its Minkowski sum with a regular 16-gon whose inscribed circle has that radius,
// so it holds every point within `distance` of `f` (and some up to 2% farther, near convex corners).
Footprint grow(const Footprint& f, double distance);

}  // namespace citymorph::repair
