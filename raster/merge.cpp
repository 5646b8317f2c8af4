#include "raster/merge.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <set>
#include <tuple>

namespace citymorph::raster {
namespace {

struct Group {
  std::vector<int> members;
  double area = 0, area_height = 0, lowest = 0, highest = 0;
  int min_id = 0;
  std::set<int> neighbours;  // group indices
  bool alive = true;
  double height() const { return area > 0 ? area_height / area : lowest; }
};

}  // namespace

std::vector<MergeGroup> merge_by_height(const std::vector<MergeItem>& items, const std::vector<Contact>& contacts,
                                        double tolerance, MergeLimit limit,
                                        const std::vector<std::pair<int, int>>& apart) {
  std::vector<Group> groups(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    Group& g = groups[i];
    g.members = {static_cast<int>(i)};
    g.area = items[i].area;
    g.area_height = items[i].area * items[i].height;
    g.lowest = g.highest = items[i].height;
    g.min_id = items[i].id;
  }
  for (const Contact& c : contacts) {
    groups[c.a - 1].neighbours.insert(c.b - 1);
    groups[c.b - 1].neighbours.insert(c.a - 1);
  }
  // (height difference, smaller min id, larger min id, group a, group b): a total order, so ties are decided
  // by building ids.
  using Entry = std::tuple<double, int, int, int, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const std::set<std::pair<int, int>> kept_apart(apart.begin(), apart.end());
  auto apart_from = [&](const Group& ga, const Group& gb) {
    for (int x : ga.members)
      for (int y : gb.members)
        if (kept_apart.count({x, y}) || kept_apart.count({y, x})) return true;
    return false;
  };
  auto push = [&](int a, int b) {
    const Group &ga = groups[a], &gb = groups[b];
    if (!kept_apart.empty() && apart_from(ga, gb)) return;
    const double lowest = std::min(ga.lowest, gb.lowest), highest = std::max(ga.highest, gb.highest);
    if (limit == MergeLimit::span && highest - lowest > tolerance) return;
    if (limit == MergeLimit::change) {
      const double area = ga.area + gb.area;
      const double merged = area > 0 ? (ga.area_height + gb.area_height) / area : lowest;  // as Group::height()
      if (highest - merged > tolerance || merged - lowest > tolerance) return;
    }
    const double diff = std::abs(ga.height() - gb.height());
    if (diff > tolerance) return;
    queue.emplace(diff, std::min(ga.min_id, gb.min_id), std::max(ga.min_id, gb.min_id), a, b);
  };
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (int b : groups[a].neighbours)
      if (static_cast<int>(a) < b) push(static_cast<int>(a), b);

  while (!queue.empty()) {
    const auto [diff, id_a, id_b, a, b] = queue.top();
    queue.pop();
    if (!groups[a].alive || !groups[b].alive) continue;
    Group merged;
    merged.members = groups[a].members;
    merged.members.insert(merged.members.end(), groups[b].members.begin(), groups[b].members.end());
    std::sort(merged.members.begin(), merged.members.end());
    merged.area = groups[a].area + groups[b].area;
    merged.area_height = groups[a].area_height + groups[b].area_height;
    merged.lowest = std::min(groups[a].lowest, groups[b].lowest);
    merged.highest = std::max(groups[a].highest, groups[b].highest);
    merged.min_id = std::min(groups[a].min_id, groups[b].min_id);
    merged.neighbours = groups[a].neighbours;
    merged.neighbours.insert(groups[b].neighbours.begin(), groups[b].neighbours.end());
    merged.neighbours.erase(a);
    merged.neighbours.erase(b);
    groups[a].alive = groups[b].alive = false;
    const int m = static_cast<int>(groups.size());
    for (int n : merged.neighbours) {
      groups[n].neighbours.erase(a);
      groups[n].neighbours.erase(b);
      groups[n].neighbours.insert(m);
    }
    groups.push_back(std::move(merged));
    for (int n : groups[m].neighbours) push(m, n);
  }

  std::vector<MergeGroup> out;
  for (const Group& g : groups)
    if (g.alive) out.push_back({g.members, g.height()});
  std::sort(out.begin(), out.end(), [](const MergeGroup& x, const MergeGroup& y) { return x.members < y.members; });
  return out;
}

}  // namespace citymorph::raster
