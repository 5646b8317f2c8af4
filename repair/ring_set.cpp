#include "repair/ring_set.h"

#include "repair/validate/footprint.h"

namespace citymorph::repair {

using validate::validate_ring;

Rings unpack(const std::vector<Building>& buildings) {
  Rings r;
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    const Footprint& f = buildings[b].footprint;
    r.pts.emplace_back(f.outer_boundary().vertices_begin(), f.outer_boundary().vertices_end());
    r.owner.push_back(b);
    for (const Ring& h : f.holes()) {
      r.pts.emplace_back(h.vertices_begin(), h.vertices_end());
      r.owner.push_back(b);
    }
  }
  return r;
}

void pack(const Rings& r, std::vector<Building>& buildings) {
  std::size_t k = 0;
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    Ring outer(r.pts[k].begin(), r.pts[k].end());
    ++k;
    std::vector<Ring> holes;
    while (k < r.pts.size() && r.owner[k] == b) {
      holes.emplace_back(r.pts[k].begin(), r.pts[k].end());
      ++k;
    }
    buildings[b].footprint = Footprint(std::move(outer), holes.begin(), holes.end());
  }
}

bool rings_stay_valid(const std::map<std::uint32_t, std::vector<Point>>& rings) {
  for (const auto& [ring, pts] : rings)
    if (validate_ring(Ring(pts.begin(), pts.end()))) return false;
  return true;
}

void apply_inserts(Rings& r, EdgeInserts& inserts) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_ring;
  for (auto& [edge, pts] : inserts) by_ring[edge.first].push_back(edge.second);
  for (auto& [ring, edges] : by_ring) {
    const std::vector<Point>& old = r.pts[ring];
    std::vector<Point> fresh;
    for (std::uint32_t k = 0; k < old.size(); ++k) {
      fresh.push_back(old[k]);
      auto it = inserts.find({ring, k});
      if (it == inserts.end()) continue;
      std::vector<Point>& pts = it->second;
      const Point& a = old[k];
      std::sort(pts.begin(), pts.end(), [&](const Point& p, const Point& q) {
        return CGAL::compare_distance_to_point(a, p, q) == CGAL::SMALLER;
      });
      pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
      for (const Point& p : pts)
        if (p != fresh.back() && p != old[(k + 1) % old.size()]) fresh.push_back(p);
    }
    r.pts[ring] = std::move(fresh);
  }
}

std::map<Point, PointUse> point_uses(const Rings& r) {
  std::map<Point, PointUse> uses;
  for (std::uint32_t i = 0; i < r.pts.size(); ++i)
    for (const Point& p : r.pts[i]) {
      PointUse& u = uses[p];
      if (!u.has(r.owner[i])) u.buildings.insert(std::upper_bound(u.buildings.begin(), u.buildings.end(), r.owner[i]), r.owner[i]);
      if (u.rings.empty() || u.rings.back() != i) u.rings.push_back(i);
    }
  return uses;
}

PointIndex::PointIndex(const Rings& r) : uses(point_uses(r)) {
  for (const auto& entry : uses) {
    grid.add(entry.first, static_cast<std::uint32_t>(points.size()));
    points.push_back(&entry);
  }
}

}  // namespace citymorph::repair
