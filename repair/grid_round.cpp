#include "repair/grid_round.h"

#include "repair/cell_grid.h"

#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <CGAL/intersections.h>

namespace citymorph::repair {
namespace {

using Int = long long;
using Wide = __int128;
constexpr Int kUnitsPerMetre = 1000;  // 1 / kGrid
constexpr double kCell = 1000;        // grid units per cell of the hot points' index (1 m)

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

Point as_point(const GridPoint& p) { return Point(static_cast<double>(p.x), static_cast<double>(p.y)); }

// The rounded vertices (hot points), found by cell. A segment, in grid units, passes a hot point when it meets the
// square of half-size one grid step around it: then it is within a grid step of it in x and y, so farther than a
// step (the validator's 1 mm) from every hot point it does not pass.
class HotPoints {
 public:
  // The rounded vertices; those within one grid step in x and y of a smaller one become that one (each the first
  // unclaimed point in order claims its unclaimed neighbours), so no two hot points are that close.
  explicit HotPoints(const std::set<GridPoint>& rounded) {
    for (const GridPoint& p : rounded) {
      if (claimed_.count(p)) continue;
      claimed_[p] = p;
      for (Int dx = -1; dx <= 1; ++dx)
        for (Int dy = -1; dy <= 1; ++dy) {
          const GridPoint q{p.x + dx, p.y + dy};
          if (rounded.count(q) && !claimed_.count(q)) claimed_[q] = p;
        }
      cells_.add(as_point(p), static_cast<std::uint32_t>(points_.size()));
      points_.push_back(p);
    }
    cells_.sort();
  }
  // The hot point a rounded vertex became.
  GridPoint of(const GridPoint& rounded) const { return claimed_.at(rounded); }
  // The hot points segment ab passes, other than `ends`, in order from a to b.
  std::vector<GridPoint> passed(const Point& a, const Point& b, const GridPoint& end_a, const GridPoint& end_b) const {
    std::vector<std::pair<double, GridPoint>> found;
    const Segment s(a, b);
    cells_.visit(s.bbox(), 2, [&](std::uint32_t id) {
      const GridPoint& p = points_[id];
      if (p == end_a || p == end_b) return;
      const double px = static_cast<double>(p.x), py = static_cast<double>(p.y);
      if (!CGAL::do_intersect(s, Kernel::Iso_rectangle_2(px - 1, py - 1, px + 1, py + 1))) return;
      found.emplace_back((px - a.x()) * (b.x() - a.x()) + (py - a.y()) * (b.y() - a.y()), p);
    });
    std::sort(found.begin(), found.end());
    std::vector<GridPoint> out;
    for (const auto& [t, p] : found)
      if (out.empty() || out.back() != p) out.push_back(p);
    return out;
  }

 private:
  std::map<GridPoint, GridPoint> claimed_;
  std::vector<GridPoint> points_;  // the hot points, by id in cells_
  Grid cells_{kCell};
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

// A ring rounded by iterated snap rounding: each edge becomes the hot points it passes (its ends rounded, the
// others in order along it), and each piece of that path is checked again, until no piece passes a hot point.
// `scaled` is the ring in grid units before rounding.
GridRing snap_round(const std::vector<Point>& scaled, const HotPoints& hot, std::size_t& inserted) {
  GridRing path;
  const std::size_t n = scaled.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Point &a = scaled[k], &b = scaled[(k + 1) % n];
    const GridPoint ga = hot.of({std::llround(a.x()), std::llround(a.y())});
    const GridPoint gb = hot.of({std::llround(b.x()), std::llround(b.y())});
    path.push_back(ga);
    if (ga == gb) continue;
    for (const GridPoint& p : hot.passed(a, b, ga, gb)) path.push_back(p), ++inserted;
  }
  for (int pass = 0; pass < 8; ++pass) {
    GridRing out;
    std::size_t added = 0;
    for (std::size_t k = 0; k < path.size(); ++k) {
      const GridPoint &a = path[k], &b = path[(k + 1) % path.size()];
      out.push_back(a);
      if (a == b) continue;
      for (const GridPoint& p : hot.passed(as_point(a), as_point(b), a, b)) out.push_back(p), ++added;
    }
    path = std::move(out);
    inserted += added;
    if (added == 0) break;
  }
  return path;
}

}  // namespace

GridCounts round_to_grid(std::vector<Building>& buildings, unsigned threads) {
  GridCounts n;
  auto scale = [](const Ring& ring) {
    std::vector<Point> out;
    for (const Point& p : ring) out.push_back(Point(p.x() * kUnitsPerMetre, p.y() * kUnitsPerMetre));
    return out;
  };
  std::set<GridPoint> rounded;
  auto add = [&](const Ring& ring) {
    for (const Point& p : ring) rounded.insert(to_grid(p)), n.vertices_moved += from_grid(to_grid(p)) != p;
  };
  for (const Building& b : buildings) {
    if (b.footprint.outer_boundary().is_empty()) continue;
    for_each_ring(b.footprint, add);
  }
  const HotPoints hot(rounded);
  // Each building alone against the hot points, its counts in its own slot.
  std::vector<GridCounts> counts(buildings.size());
  parallel_for_or_throw(buildings.size(), threads, [&](std::size_t k) {
    Building& b = buildings[k];
    if (b.footprint.outer_boundary().is_empty()) return;
    std::vector<Ring> rings;
    auto round_ring = [&](const Ring& ring) {
      GridRing g = snap_round(scale(ring), hot, counts[k].vertices_inserted);
      remove_degeneracies(g);
      Ring r;
      for (const GridPoint& p : g) r.push_back(from_grid(p));
      if (r.is_empty()) ++counts[k].rings_collapsed;
      rings.push_back(std::move(r));
    };
    for_each_ring(b.footprint, round_ring);
    if (rings.front().is_empty()) {
      b.footprint = Footprint();
      return;
    }
    std::vector<Ring> holes;
    for (std::size_t h = 1; h < rings.size(); ++h)
      if (!rings[h].is_empty()) holes.push_back(std::move(rings[h]));
    b.footprint = Footprint(std::move(rings.front()), holes.begin(), holes.end());
  });
  for (const GridCounts& c : counts) n.vertices_inserted += c.vertices_inserted, n.rings_collapsed += c.rings_collapsed;
  return n;
}

}  // namespace citymorph::repair
