#include "repair/validate/open_air.h"

#include "core/geometry_stats.h"
#include "core/open_air.h"
#include "repair/validate/partition.h"

namespace citymorph::validate {
namespace {

// Whether footprint f holds p: inside, on a wall or within kOnEdge of one.
bool holds(const Footprint& f, const Point& p) {
  if (footprint_side(f, p) != CGAL::ON_UNBOUNDED_SIDE) return true;
  bool near = false;
  for_each_ring(f, [&](const Ring& r) {
    for (auto e = r.edges_begin(); e != r.edges_end() && !near; ++e)
      near = CGAL::to_double(CGAL::squared_distance(p, *e)) <= kOnEdge * kOnEdge;
  });
  return near;
}

}  // namespace

bool open_air(const std::vector<Building>& buildings, const std::vector<std::vector<std::size_t>>& neighbours,
              std::size_t i, std::size_t j, const Segment& way) {
  auto inside_either = [&](const Point& middle) {
    return footprint_side(buildings[i].footprint, middle) == CGAL::ON_BOUNDED_SIDE ||
           footprint_side(buildings[j].footprint, middle) == CGAL::ON_BOUNDED_SIDE;
  };
  auto held_by_another = [&](const Point& middle) {
    for (std::size_t side : {i, j})
      for (std::size_t k : neighbours[side])
        if (k != i && k != j && holds(buildings[k].footprint, middle)) return true;
    return false;
  };
  return citymorph::open_air(way, inside_either, held_by_another);
}

}  // namespace citymorph::validate
