#include "repair/snap.h"

#include <algorithm>
#include <set>

#include "repair/validate/partition.h"

namespace citymorph::repair {

using validate::kOnEdge;

namespace {

using EPoint = ExactKernel::Point_2;

struct Occurrence {
  std::uint32_t ring, index;
};

}  // namespace

void snap_vertices(Rings& r, double tol, RepairCounts& n) {
  std::vector<Occurrence> occ;
  for (std::uint32_t i = 0; i < r.pts.size(); ++i)
    for (std::uint32_t k = 0; k < r.pts[i].size(); ++k) occ.push_back({i, k});
  auto pos = [&](std::uint32_t o) -> const Point& { return r.pts[occ[o].ring][occ[o].index]; };
  auto owner = [&](std::uint32_t o) { return r.owner[occ[o].ring]; };
  Grid grid(tol);
  for (std::uint32_t o = 0; o < occ.size(); ++o) grid.add(pos(o), o);

  const double tol2 = tol * tol;
  std::vector<char> assigned(occ.size(), 0);
  for (std::uint32_t o = 0; o < occ.size(); ++o) {
    if (assigned[o]) continue;
    assigned[o] = 1;
    const Point seed = pos(o);
    std::map<std::size_t, std::pair<double, std::uint32_t>> nearest;  // building -> (d2, occurrence)
    grid.visit(CGAL::Bbox_2(seed.x(), seed.y(), seed.x(), seed.y()), tol, [&](std::uint32_t w) {
      if (assigned[w] || owner(w) == owner(o)) return;
      const double d2 = CGAL::to_double(CGAL::squared_distance(seed, pos(w)));
      if (d2 >= tol2) return;
      auto [it, fresh] = nearest.try_emplace(owner(w), d2, w);
      if (!fresh && (d2 < it->second.first || (d2 == it->second.first && w < it->second.second)))
        it->second = {d2, w};
    });
    if (nearest.empty()) continue;
    std::vector<std::uint32_t> members{o};
    for (auto& [b, e] : nearest) members.push_back(e.second);
    ExactKernel::FT sx = 0, sy = 0;
    for (std::uint32_t m : members) sx += pos(m).x(), sy += pos(m).y();
    const Point t = from_exact(EPoint(sx / static_cast<int>(members.size()), sy / static_cast<int>(members.size())));
    // The move is made only when every ring it touches stays valid.
    std::map<std::uint32_t, std::vector<Point>> changed;
    for (std::uint32_t m : members) {
      auto [it, fresh] = changed.try_emplace(occ[m].ring, r.pts[occ[m].ring]);
      it->second[occ[m].index] = t;
    }
    if (!rings_stay_valid(changed)) {
      ++n.refused;
      continue;
    }
    ++n.vertex_clusters;
    for (std::uint32_t m : members) {
      assigned[m] = 1;
      if (pos(m) != t) ++n.vertices_moved;
    }
    for (auto& [ring, pts] : changed) r.pts[ring] = std::move(pts);
  }
}

void snap_to_edges(Rings& r, double tol, RepairCounts& n) {
  const double tol2 = tol * tol;
  for (int round = 0; round < 3; ++round) {
    const auto uses = point_uses(r);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    Grid grid(tol);
    for (std::uint32_t i = 0; i < r.pts.size(); ++i)
      for (std::uint32_t k = 0; k < r.pts[i].size(); ++k) {
        const Point &a = r.pts[i][k], &b = r.pts[i][(k + 1) % r.pts[i].size()];
        grid.add(Segment(a, b).bbox(), tol, static_cast<std::uint32_t>(edges.size()));
        edges.emplace_back(i, k);
      }
    std::set<Point> moved, locked;
    std::map<Point, Point> moves;
    EdgeInserts inserts;
    for (const auto& entry : uses) {
      const Point& p = entry.first;  // named, not a structured binding: clang 14 cannot capture those
      const auto& use = entry.second;
      if (locked.count(p)) continue;
      std::optional<std::uint32_t> best;
      double best_d2 = tol2;
      grid.visit(CGAL::Bbox_2(p.x(), p.y(), p.x(), p.y()), 0, [&](std::uint32_t e) {
        const auto [ring, k] = edges[e];
        if (use.has(r.owner[ring])) return;
        const Point &a = r.pts[ring][k], &b = r.pts[ring][(k + 1) % r.pts[ring].size()];
        if (moved.count(a) || moved.count(b)) return;
        const double d2 = CGAL::to_double(CGAL::squared_distance(p, Segment(a, b)));
        if (d2 < best_d2 || (d2 == best_d2 && best && e < *best)) best_d2 = d2, best = e;
      });
      if (!best) continue;
      const auto [ring, k] = edges[*best];
      const Point &a = r.pts[ring][k], &b = r.pts[ring][(k + 1) % r.pts[ring].size()];
      // Exact projection onto the line through a and b, kept only when it falls inside the edge.
      const EPoint ea = to_exact(a), eb = to_exact(b), ep = to_exact(p);
      const auto ab = eb - ea;
      const auto t = ((ep - ea) * ab) / ab.squared_length();
      if (t <= 0 || t >= 1) continue;
      const Point q = from_exact(ea + t * ab);
      if (CGAL::to_double(CGAL::squared_distance(q, a)) <= kOnEdge * kOnEdge ||
          CGAL::to_double(CGAL::squared_distance(q, b)) <= kOnEdge * kOnEdge || moved.count(q))
        continue;
      // The move is made only when the rings it touches stay valid (the receiving ring with q inserted).
      std::map<std::uint32_t, std::vector<Point>> changed;
      for (std::uint32_t i : use.rings) {
        std::vector<Point> pts = r.pts[i];
        std::replace(pts.begin(), pts.end(), p, q);
        changed.emplace(i, std::move(pts));
      }
      {
        std::vector<Point> pts = r.pts[ring];
        pts.insert(pts.begin() + k + 1, q);
        changed.emplace(ring, std::move(pts));
      }
      if (!rings_stay_valid(changed)) {
        ++n.refused;
        continue;
      }
      moves[p] = q;
      moved.insert(p);
      moved.insert(q);
      locked.insert(a);
      locked.insert(b);
      inserts[{ring, k}].push_back(q);
      ++n.edge_snaps;
    }
    if (moves.empty()) return;
    for (auto& ring : r.pts)
      for (Point& v : ring)
        if (auto it = moves.find(v); it != moves.end()) v = it->second;
    apply_inserts(r, inserts);
  }
}

}  // namespace citymorph::repair
