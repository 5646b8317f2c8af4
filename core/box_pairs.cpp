#include "core/box_pairs.h"

#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace citymorph {

std::vector<std::pair<std::size_t, std::size_t>> box_pairs(const std::vector<Building>& buildings, double margin) {
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t,
                                                           CGAL::Box_intersection_d::ID_EXPLICIT>;
  std::vector<Box> boxes;
  boxes.reserve(buildings.size());
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    const auto b = buildings[i].footprint.outer_boundary().bbox();
    double lo[2] = {b.xmin() - margin, b.ymin() - margin}, hi[2] = {b.xmax() + margin, b.ymax() + margin};
    boxes.emplace_back(lo, hi, i);
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    pairs.emplace_back(std::min(x.handle(), y.handle()), std::max(x.handle(), y.handle()));
  });
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::vector<std::size_t>> linked_groups(std::size_t n,
                                                    const std::vector<std::pair<std::size_t, std::size_t>>& links) {
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (auto [i, j] : links) {
    const std::size_t a = root(i), b = root(j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  // Roots are the smallest index of their group, so groups come out ordered by first index.
  std::map<std::size_t, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < n; ++i) groups[root(i)].push_back(i);
  std::vector<std::vector<std::size_t>> out;
  out.reserve(groups.size());
  for (auto& [r, members] : groups) out.push_back(std::move(members));
  return out;
}

std::vector<std::vector<std::size_t>> box_groups(const std::vector<Building>& buildings, double margin) {
  return linked_groups(buildings.size(), box_pairs(buildings, margin));
}

}  // namespace citymorph
