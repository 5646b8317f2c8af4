#include "core/extrude.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace citymorph {
namespace {

std::pair<Point, Point> undirected(const Point& a, const Point& b) { return a < b ? std::pair{a, b} : std::pair{b, a}; }

template <typename F>
void for_each_edge(const Footprint& f, F fn) {
  auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) fn(r[i], r[(i + 1) % r.size()]);
  };
  ring(f.outer_boundary());
  for (const Ring& h : f.holes()) ring(h);
}

}  // namespace

WallSplits::WallSplits(const CityModel& model) {
  for (const Building& b : model.buildings)
    for_each_edge(b.footprint, [&](const Point& p, const Point& q) {
      tops_[undirected(p, q)].emplace_back(b.id, b.base + b.height);
    });
}

std::vector<double> WallSplits::at(const Point& a, const Point& b, const Building& building) const {
  std::vector<double> out;
  auto it = tops_.find(undirected(a, b));
  if (it == tops_.end()) return out;
  const double z0 = building.base, z1 = building.base + building.height;
  for (auto [id, top] : it->second)
    if (id != building.id && top > z0 && top < z1) out.push_back(top);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Solid extrude(const Building& building, const WallSplits* splits) {
  Solid s;
  s.building = building.id;
  s.name = "building_" + std::to_string(building.id);
  const double z0 = building.base, z1 = building.base + building.height;
  std::vector<const Ring*> rings{&building.footprint.outer_boundary()};
  for (const Ring& h : building.footprint.holes()) rings.push_back(&h);

  // Each footprint vertex carries a column of heights: base, the splits of its two walls, top.
  std::vector<std::vector<std::vector<double>>> edge_splits(rings.size());   // [ring][edge i->i+1]
  std::vector<std::vector<std::map<double, std::size_t>>> column(rings.size());  // [ring][vertex] z -> index
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    const std::size_t n = ring.size();
    edge_splits[r].resize(n);
    if (splits)
      for (std::size_t i = 0; i < n; ++i) edge_splits[r][i] = splits->at(ring[i], ring[(i + 1) % n], building);
    column[r].resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::set<double> zs{z0, z1};
      zs.insert(edge_splits[r][i].begin(), edge_splits[r][i].end());
      zs.insert(edge_splits[r][(i + n - 1) % n].begin(), edge_splits[r][(i + n - 1) % n].end());
      for (double z : zs) {
        column[r][i][z] = s.vertices.size();
        s.vertices.push_back({ring[i].x(), ring[i].y(), z});
      }
    }
  }
  PlanarFace bottom{{}, {0, 0, -1}}, top{{}, {0, 0, 1}};
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::size_t n = rings[r]->size();
    std::vector<std::size_t> up, down;
    for (std::size_t i = 0; i < n; ++i) up.push_back(column[r][i].at(z1));             // as the ring runs
    for (std::size_t i = n; i-- > 0;) down.push_back(column[r][i].at(z0));             // reversed: seen from below
    top.loops.push_back(std::move(up));
    bottom.loops.push_back(std::move(down));
  }
  s.faces.push_back(std::move(bottom));
  s.faces.push_back(std::move(top));
  // Walls: the shell runs counter-clockwise and holes clockwise, so the outside is to the right of each edge.
  // A wall split at the neighbours' tops becomes one face per level; every face takes the column vertices
  // inside its height range, so the vertical edges are split the same way on both faces sharing them.
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const double dx = ring[j].x() - ring[i].x(), dy = ring[j].y() - ring[i].y(), len = std::hypot(dx, dy);
      std::vector<double> levels{z0};
      levels.insert(levels.end(), edge_splits[r][i].begin(), edge_splits[r][i].end());
      levels.push_back(z1);
      for (std::size_t k = 0; k + 1 < levels.size(); ++k) {
        const double lo = levels[k], hi = levels[k + 1];
        std::vector<std::size_t> loop{column[r][i].at(lo), column[r][j].at(lo)};
        for (auto it = column[r][j].upper_bound(lo); it != column[r][j].end() && it->first <= hi; ++it)
          loop.push_back(it->second);  // up the b side, ending at b@hi
        for (auto it = column[r][i].lower_bound(hi); ; --it) {  // down the a side, from a@hi, above lo
          if (it->first <= lo) break;
          loop.push_back(it->second);
          if (it == column[r][i].begin()) break;
        }
        s.faces.push_back(PlanarFace{{std::move(loop)}, {dy / len, -dx / len, 0}});
      }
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
