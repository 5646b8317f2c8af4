// Counts the paper's tables use: buildings, edges, edges shorter than a length, area; where a point lies.
#pragma once

#include <cstddef>

#include "core/city_model.h"

namespace citymorph {

inline constexpr double kShortEdge = 5.0;  // metres: the paper's "edges < 5 m"

struct ModelStats {
  std::size_t buildings = 0;
  std::size_t edges = 0;
  std::size_t short_edges = 0;  // shorter than kShortEdge
  double area = 0;              // m²
};

double footprint_area(const Footprint& f);  // outer minus holes
Point footprint_centroid(const Footprint& f);  // the area centroid (holes taken out)
// Where p lies: inside the footprint, on its boundary (outer ring or a hole's), or outside (a hole's inside too).
CGAL::Bounded_side footprint_side(const Footprint& f, const Point& p);
// The same for a point built exactly (a midpoint), whose rounding to doubles could move it across a wall.
CGAL::Bounded_side footprint_side(const Footprint& f, const ExactKernel::Point_2& p);
std::size_t edge_count(const Footprint& f);
std::size_t short_edge_count(const Footprint& f, double shorter_than = kShortEdge);
ModelStats model_stats(const CityModel& model);

}  // namespace citymorph
