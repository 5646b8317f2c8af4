#include "core/extrude.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace citymorph {

Solid extrude(const Building& building) {
  Solid s;
  s.building = building.id;
  s.name = "building_" + std::to_string(building.id);
  const double z0 = building.base, z1 = building.base + building.height;
  std::vector<const Ring*> rings{&building.footprint.outer_boundary()};
  for (const Ring& h : building.footprint.holes()) rings.push_back(&h);

  // Bottom vertex of ring r, vertex i is at first[r] + i; the top one n_r further.
  std::vector<std::size_t> first;
  for (const Ring* r : rings) {
    first.push_back(s.vertices.size());
    for (const Point& p : *r) s.vertices.push_back({p.x(), p.y(), z0});
    for (const Point& p : *r) s.vertices.push_back({p.x(), p.y(), z1});
  }
  PlanarFace bottom{{}, {0, 0, -1}}, top{{}, {0, 0, 1}};
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t n = rings[r]->size();
    std::vector<std::size_t> up, down;
    for (std::size_t i = 0; i < n; ++i) up.push_back(first[r] + n + i);           // as the ring runs
    for (std::size_t i = n; i-- > 0;) down.push_back(first[r] + i);               // reversed: seen from below
    top.loops.push_back(std::move(up));
    bottom.loops.push_back(std::move(down));
  }
  s.faces.push_back(std::move(bottom));
  s.faces.push_back(std::move(top));
  // Walls: the shell runs counter-clockwise and holes clockwise, so the outside is to the right of each edge.
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t n = rings[r]->size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const Point &a = (*rings[r])[i], &b = (*rings[r])[j];
      const double dx = b.x() - a.x(), dy = b.y() - a.y(), len = std::hypot(dx, dy);
      s.faces.push_back(PlanarFace{{{first[r] + i, first[r] + j, first[r] + n + j, first[r] + n + i}},
                                   {dy / len, -dx / len, 0}});
    }
  }
  return s;
}

std::vector<SolidEdge> solid_edges(const Solid& solid) {
  std::set<std::pair<std::size_t, std::size_t>> seen;
  std::vector<SolidEdge> out;
  for (const PlanarFace& f : solid.faces)
    for (const auto& loop : f.loops)
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const std::size_t a = std::min(loop[i], loop[(i + 1) % loop.size()]);
        const std::size_t b = std::max(loop[i], loop[(i + 1) % loop.size()]);
        if (seen.emplace(a, b).second) out.push_back({a, b});
      }
  return out;
}

}  // namespace citymorph
