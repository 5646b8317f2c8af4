#include "raster/clusters.h"

#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace citymorph::raster {

std::vector<std::vector<std::size_t>> reach_clusters(const std::vector<Building>& buildings, double reach) {
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t,
                                                           CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  boxes.reserve(buildings.size());
  const double half = reach / 2;
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    const auto b = buildings[i].footprint.outer_boundary().bbox();
    double lo[2] = {b.xmin() - half, b.ymin() - half}, hi[2] = {b.xmax() + half, b.ymax() + half};
    boxes.emplace_back(Box(lo, hi, i));
  }
  std::vector<std::size_t> parent(buildings.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    std::size_t a = find(x.handle()), b = find(y.handle());
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  });
  // Roots are the smallest index of their cluster, so clusters come out ordered by first index.
  std::map<std::size_t, std::size_t> slot;
  std::vector<std::vector<std::size_t>> clusters;
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    auto [it, fresh] = slot.try_emplace(find(i), clusters.size());
    if (fresh) clusters.emplace_back();
    clusters[it->second].push_back(i);
  }
  return clusters;
}

}  // namespace citymorph::raster
