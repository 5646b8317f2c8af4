#include "repair/grid_round.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

namespace citymorph::repair {
namespace {

using Int = long long;
using Wide = __int128;
constexpr Int kUnitsPerMetre = 1000;  // 1 / kGrid
constexpr Int kCell = 1000;           // grid units per cell of the point index (1 m)

struct GridPoint {
  Int x, y;
  auto operator<=>(const GridPoint&) const = default;
};

GridPoint to_grid(const Point& p) {
  return {std::llround(p.x() * kUnitsPerMetre), std::llround(p.y() * kUnitsPerMetre)};
}
// Division is correctly rounded: the double nearest to the grid point.
Point from_grid(const GridPoint& q) {
  return Point(static_cast<double>(q.x) / kUnitsPerMetre, static_cast<double>(q.y) / kUnitsPerMetre);
}

Wide cross(const GridPoint& a, const GridPoint& b, const GridPoint& c) {
  return Wide(b.x - a.x) * (c.y - a.y) - Wide(b.y - a.y) * (c.x - a.x);
}
Wide dot(const GridPoint& a, const GridPoint& b, const GridPoint& c) {  // (b - a) . (c - a)
  return Wide(b.x - a.x) * (c.x - a.x) + Wide(b.y - a.y) * (c.y - a.y);
}

// Whether p lies within one grid step (and a hair more, so that the validator's 1 mm test in doubles can never
// see a vertex this rule left out) of the inside of edge ab.
bool near_inside(const GridPoint& a, const GridPoint& b, const GridPoint& p) {
  const Wide len2 = dot(a, b, b), t = dot(a, b, p);
  if (t <= 0 || t >= len2) return false;
  const Wide c = cross(a, b, p);
  return Wide(100) * c * c <= Wide(101) * len2;  // distance² <= 1.01 grid steps²
}

struct Cell {
  Int x, y;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  std::size_t operator()(const Cell& c) const { return std::hash<Int>()(c.x * 1000003 + c.y); }
};
Int cell_of(Int v) { return v >= 0 ? v / kCell : -((-v + kCell - 1) / kCell); }

// Every distinct rounded point, found by cell.
class PointIndex {
 public:
  void add(const GridPoint& p) {
    if (points_.insert(p).second) cells_[{cell_of(p.x), cell_of(p.y)}].push_back(p);
  }
  // Points near the inside of edge ab, in order from a to b. The ring's own vertices count too: one within a
  // grid step of its own edge makes the ring touch itself (repaired by the caller) or, next to it, a spike.
  std::vector<GridPoint> near_edge(const GridPoint& a, const GridPoint& b) const {
    std::vector<std::pair<Wide, GridPoint>> found;
    const Int x0 = cell_of(std::min(a.x, b.x) - 2), x1 = cell_of(std::max(a.x, b.x) + 2);
    const Int y0 = cell_of(std::min(a.y, b.y) - 2), y1 = cell_of(std::max(a.y, b.y) + 2);
    for (Int i = x0; i <= x1; ++i)
      for (Int j = y0; j <= y1; ++j) {
        auto it = cells_.find({i, j});
        if (it == cells_.end()) continue;
        for (const GridPoint& p : it->second)
          if (near_inside(a, b, p)) found.emplace_back(dot(a, b, p), p);
      }
    std::sort(found.begin(), found.end());
    std::vector<GridPoint> out;
    for (const auto& [t, p] : found)
      if (out.empty() || out.back() != p) out.push_back(p);
    return out;
  }

 private:
  std::set<GridPoint> points_;
  std::unordered_map<Cell, std::vector<GridPoint>, CellHash> cells_;
};

using GridRing = std::vector<GridPoint>;

// Drops repeated vertices and spikes (a vertex where the ring turns straight back) until none is left.
void remove_degeneracies(GridRing& r) {
  bool changed = true;
  while (changed && r.size() >= 3) {
    changed = false;
    GridRing out;
    for (const GridPoint& p : r) {
      if (!out.empty() && out.back() == p) continue;
      out.push_back(p);
    }
    while (out.size() > 1 && out.front() == out.back()) out.pop_back();
    for (std::size_t i = 0; out.size() >= 3 && i < out.size(); ++i) {
      const std::size_t n = out.size();
      const GridPoint &a = out[(i + n - 1) % n], &b = out[i], &c = out[(i + 1) % n];
      if (cross(a, b, c) == 0 && dot(b, a, c) > 0) {  // a and c on the same side of b: a spike
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
    changed = changed || out.size() != r.size();
    r = std::move(out);
  }
  if (r.size() < 3) r.clear();
}

// Inserts the near points into the ring's edges, and into the pieces that makes, until none is near.
std::size_t insert_near_points(GridRing& r, const PointIndex& index) {
  std::size_t inserted = 0;
  for (int pass = 0; pass < 8; ++pass) {
    GridRing out;
    std::size_t added = 0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const GridPoint &a = r[k], &b = r[(k + 1) % r.size()];
      out.push_back(a);
      for (const GridPoint& p : index.near_edge(a, b)) out.push_back(p), ++added;
    }
    r = std::move(out);
    inserted += added;
    if (added == 0) break;
  }
  return inserted;
}

}  // namespace

GridCounts round_to_grid(std::vector<Building>& buildings) {
  GridCounts n;
  std::vector<std::vector<GridRing>> rings(buildings.size());
  PointIndex index;
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    const Footprint& f = buildings[b].footprint;
    if (f.outer_boundary().is_empty()) continue;
    auto add = [&](const Ring& ring) {
      GridRing g;
      for (const Point& p : ring) {
        g.push_back(to_grid(p));
        n.vertices_moved += from_grid(g.back()) != p;
      }
      remove_degeneracies(g);
      for (const GridPoint& p : g) index.add(p);
      rings[b].push_back(std::move(g));
    };
    add(f.outer_boundary());
    for (const Ring& h : f.holes()) add(h);
  }
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    if (rings[b].empty()) continue;
    std::vector<Ring> out;
    for (GridRing& g : rings[b]) {
      n.vertices_inserted += insert_near_points(g, index);
      remove_degeneracies(g);
      Ring r;
      for (const GridPoint& p : g) r.push_back(from_grid(p));
      if (r.is_empty()) ++n.rings_collapsed;
      out.push_back(std::move(r));
    }
    if (out.front().is_empty()) {
      buildings[b].footprint = Footprint();
      continue;
    }
    std::vector<Ring> holes;
    for (std::size_t h = 1; h < out.size(); ++h)
      if (!out[h].is_empty()) holes.push_back(std::move(out[h]));
    buildings[b].footprint = Footprint(std::move(out.front()), holes.begin(), holes.end());
  }
  return n;
}

}  // namespace citymorph::repair
