#include "repair/t_joints.h"

#include "repair/ring_set.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"

namespace citymorph::repair {

using validate::kOnEdge;
using validate::validate_ring;

std::set<int> insert_near_t_joints(std::vector<Building>& buildings, RepairCounts& n) {
  Rings r = unpack(buildings);
  PointIndex index(r);
  const auto& points = index.points;
  Grid& grid = index.grid;
  const double eps2 = kOnEdge * kOnEdge;
  EdgeInserts inserts;
  for (std::uint32_t i = 0; i < r.pts.size(); ++i)
    for (std::uint32_t k = 0; k < r.pts[i].size(); ++k) {
      const Point &a = r.pts[i][k], &b = r.pts[i][(k + 1) % r.pts[i].size()];
      const Segment edge(a, b);
      std::set<Point> found;
      grid.visit(edge.bbox(), kOnEdge, [&](std::uint32_t id) {
        const auto& [p, use] = *points[id];
        if (use.has(r.owner[i]) || p == a || p == b) return;
        if (CGAL::to_double(CGAL::squared_distance(p, edge)) > eps2) return;
        if (CGAL::to_double(CGAL::squared_distance(p, a)) <= eps2 ||
            CGAL::to_double(CGAL::squared_distance(p, b)) <= eps2)
          return;
        found.insert(p);
      });
      if (!found.empty()) inserts[{i, k}].assign(found.begin(), found.end());
    }
  // Keep only the insertions whose ring stays valid.
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_ring;
  for (auto& [edge, pts] : inserts) by_ring[edge.first].push_back(edge.second);
  std::set<int> changed;
  for (auto& [ring, edges] : by_ring) {
    Rings one;
    one.pts = {r.pts[ring]};
    one.owner = {0};
    EdgeInserts mine;
    for (std::uint32_t k : edges) mine[{0, k}] = inserts[{ring, k}];
    apply_inserts(one, mine);
    if (validate_ring(Ring(one.pts[0].begin(), one.pts[0].end()))) {
      ++n.refused;
      continue;
    }
    for (auto& [e, pts] : mine) n.t_joints += pts.size();
    r.pts[ring] = std::move(one.pts[0]);
    changed.insert(buildings[r.owner[ring]].id);
  }
  pack(r, buildings);
  return changed;
}

void merge_near_vertices(std::vector<Building>& buildings, double tol, RepairCounts& n) {
  Rings r = unpack(buildings);
  PointIndex index(r);
  const auto& points = index.points;
  Grid& grid = index.grid;
  auto better = [](const std::pair<const Point, PointUse>* a, const std::pair<const Point, PointUse>* b) {
    if (a->second.buildings.size() != b->second.buildings.size())
      return a->second.buildings.size() > b->second.buildings.size();
    return a->first < b->first;
  };
  std::map<Point, Point> target;
  for (const auto* entry : points) {
    const auto* best = entry;
    grid.visit(CGAL::Bbox_2(entry->first.bbox()), tol, [&](std::uint32_t id) {
      const auto* other = points[id];
      if (other == entry || CGAL::to_double(CGAL::squared_distance(other->first, entry->first)) >= tol * tol) return;
      bool shared = false;  // of the same building only: not a mismatch between neighbours
      for (std::size_t b : other->second.buildings) shared = shared || entry->second.has(b);
      if (!shared && better(other, best)) best = other;
    });
    if (best != entry && better(best, entry)) target.emplace(entry->first, best->first);
  }
  if (target.empty()) return;
  auto final_target = [&](Point p) {  // follow a chain of moves (each strictly to a better point) to its end
    for (auto it = target.find(p); it != target.end(); it = target.find(p)) p = it->second;
    return p;
  };
  for (std::uint32_t i = 0; i < r.pts.size(); ++i) {
    std::vector<Point> moved;
    for (const Point& p : r.pts[i]) {
      const Point q = final_target(p);
      if (moved.empty() || moved.back() != q) moved.push_back(q);
    }
    while (moved.size() > 1 && moved.front() == moved.back()) moved.pop_back();
    if (moved == r.pts[i] || validate_ring(Ring(moved.begin(), moved.end()))) continue;
    for (const Point& p : r.pts[i]) n.micro_merged += target.count(p);
    r.pts[i] = std::move(moved);
  }
  pack(r, buildings);
}

}  // namespace citymorph::repair
