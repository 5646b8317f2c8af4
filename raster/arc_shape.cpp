#include "raster/arc_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/douglas_peucker.h"
#include "core/segment_geometry.h"

namespace citymorph::raster {

std::vector<std::size_t> kept_points(const std::vector<Point>& pts, double tolerance, bool fewest) {
  return fewest ? fewest_points(pts, tolerance) : douglas_peucker(pts, tolerance);
}

void drop_collinear(std::vector<Point>& pts, std::vector<long>& ids) {
  constexpr double kOnLine = 1e-6;  // metres
  std::vector<Point> p;
  std::vector<long> q;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (k > 0 && k + 1 < pts.size()) {
      if (pts[k] == p.back()) continue;
      if (distance_to_segment(pts[k], p.back(), pts[k + 1]) < kOnLine) continue;
    }
    p.push_back(pts[k]);
    q.push_back(ids[k]);
  }
  pts = std::move(p);
  ids = std::move(q);
}

void fit_walls(const std::vector<Point>& raw, const std::vector<std::size_t>& kept, std::vector<Point>& pts,
               double tolerance) {
  constexpr double kClearSine = 0.26;  // about 15 degrees
  const std::size_t walls = kept.size() - 1;
  if (walls < 2) return;
  struct Line {
    double px, py, dx, dy;  // a point on it and its unit direction
  };
  std::vector<Line> lines(walls);
  for (std::size_t w = 0; w < walls; ++w) {
    const std::size_t a = kept[w], b = kept[w + 1];
    // The centre: the points' mean, or the node for a wall at an end (its line must pass through the node).
    double cx = 0, cy = 0;
    if (w == 0) {
      cx = raw[a].x(), cy = raw[a].y();
    } else if (w + 1 == walls) {
      cx = raw[b].x(), cy = raw[b].y();
    } else {
      for (std::size_t k = a; k <= b; ++k) cx += raw[k].x(), cy += raw[k].y();
      cx /= static_cast<double>(b - a + 1), cy /= static_cast<double>(b - a + 1);
    }
    double sxx = 0, syy = 0, sxy = 0;
    for (std::size_t k = a; k <= b; ++k) {
      const double x = raw[k].x() - cx, y = raw[k].y() - cy;
      sxx += x * x, syy += y * y, sxy += x * y;
    }
    // The principal direction of the scatter, turned to run from a to b.
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    double dx = std::cos(angle), dy = std::sin(angle);
    if (dx * (raw[b].x() - raw[a].x()) + dy * (raw[b].y() - raw[a].y()) < 0) dx = -dx, dy = -dy;
    lines[w] = {cx, cy, dx, dy};
  }
  for (std::size_t v = 1; v < walls; ++v) {
    const Line& l = lines[v - 1];
    const Line& m = lines[v];
    const double den = l.dx * m.dy - l.dy * m.dx;
    if (std::abs(den) < kClearSine) continue;
    const double t = ((m.px - l.px) * m.dy - (m.py - l.py) * m.dx) / den;
    const Point meet(l.px + t * l.dx, l.py + t * l.dy);
    if (length(meet, raw[kept[v]]) <= tolerance) pts[v] = meet;
  }
}

std::size_t remove_jogs(std::vector<Point>& pts, std::vector<long>& ids, double tolerance, long& fresh_id) {
  constexpr double kSinParallel = 0.26;  // about 15 degrees
  std::size_t removed = 0;
  auto line_meet = [&](const Point& a, const Point& b, const Point& c, const Point& d) -> std::optional<Point> {
    const double rx = b.x() - a.x(), ry = b.y() - a.y(), sx = d.x() - c.x(), sy = d.y() - c.y();
    const double den = rx * sy - ry * sx;
    const double lr = std::hypot(rx, ry), ls = std::hypot(sx, sy);
    if (std::abs(den) < kSinParallel * lr * ls) return std::nullopt;  // not meeting at a clear angle
    const double t = ((c.x() - a.x()) * sy - (c.y() - a.y()) * sx) / den;
    return Point(a.x() + t * rx, a.y() + t * ry);
  };
  // Replaces pts[first, first + count) by p.
  auto replace = [&](std::size_t first, std::size_t count, const Point& p) {
    pts.erase(pts.begin() + static_cast<long>(first), pts.begin() + static_cast<long>(first + count));
    ids.erase(ids.begin() + static_cast<long>(first), ids.begin() + static_cast<long>(first + count));
    pts.insert(pts.begin() + static_cast<long>(first), p);
    ids.insert(ids.begin() + static_cast<long>(first), fresh_id--);
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 1; i + 2 < pts.size() && !changed; ++i) {
      const double s = length(pts[i], pts[i + 1]);
      if (s > 2 * tolerance) continue;
      const double ax = pts[i].x() - pts[i - 1].x(), ay = pts[i].y() - pts[i - 1].y();
      const double bx = pts[i + 2].x() - pts[i + 1].x(), by = pts[i + 2].y() - pts[i + 1].y();
      const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
      if (la <= s || lb <= s) continue;
      const bool parallel = std::abs(ax * by - ay * bx) <= kSinParallel * la * lb;
      if (!parallel) {  // chamfer
        if (auto x = line_meet(pts[i - 1], pts[i], pts[i + 1], pts[i + 2]);
            x && distance_to_segment(*x, pts[i], pts[i + 1]) <= tolerance) {
          replace(i, 2, *x);
          ++removed, changed = true;
        }
        continue;
      }
      if (ax * bx + ay * by <= 0) continue;  // a notch or a bump, not a jog
      if (s > tolerance) continue;
      std::optional<Point> moved;
      if (la >= lb && i + 3 < pts.size()) {
        moved = line_meet(pts[i - 1], pts[i], pts[i + 2], pts[i + 3]);
        if (moved && length(*moved, pts[i + 2]) <= 2 * tolerance) {
          replace(i, 3, *moved);
          ++removed, changed = true;
          continue;
        }
      } else if (lb > la && i >= 2) {
        moved = line_meet(pts[i + 1], pts[i + 2], pts[i - 2], pts[i - 1]);
        if (moved && length(*moved, pts[i - 1]) <= 2 * tolerance) {
          replace(i - 1, 3, *moved);
          ++removed, changed = true;
          continue;
        }
      }
      // Next to an arc end, where no wall can move: one slanted piece, when it stays within the tolerance.
      const bool at_end = i == 1 || i + 3 == pts.size();
      if (at_end && distance_to_segment(pts[i], pts[i - 1], pts[i + 2]) <= tolerance &&
          distance_to_segment(pts[i + 1], pts[i - 1], pts[i + 2]) <= tolerance) {
        pts.erase(pts.begin() + static_cast<long>(i), pts.begin() + static_cast<long>(i) + 2);
        ids.erase(ids.begin() + static_cast<long>(i), ids.begin() + static_cast<long>(i) + 2);
        ++removed, changed = true;
      }
    }
  }
  return removed;
}

// One function: the walls' runs, their new lines and the corners where those meet are one plan, checked as a whole
// before any point moves (all of it or nothing).
std::size_t regularise(std::vector<Point>& pts, std::vector<long>& ids, const std::vector<double>& directions,
                       double max_angle, double max_shift, double max_move, long& fresh_id) {
  constexpr double kQuarter = M_PI / 2;
  constexpr double kSinGlancing = 0.26;  // about 15 degrees
  const std::size_t segs = pts.size() - 1;
  if (segs < 2 || directions.empty()) return 0;
  std::vector<double> target(segs, std::numeric_limits<double>::quiet_NaN());
  std::vector<bool> off_by(segs, false);  // not yet exactly in its direction
  for (std::size_t k = 0; k < segs; ++k) {
    const double a = std::atan2(pts[k + 1].y() - pts[k].y(), pts[k + 1].x() - pts[k].x());
    const double half = length(pts[k], pts[k + 1]) / 2;
    double best = max_angle, best_off = 0;
    for (double d : directions) {
      const double off = std::remainder(a - d, kQuarter);  // the wall is this far from d, d + 90, d + 180 or d - 90
      if (std::abs(off) <= best && half * std::sin(std::abs(off)) <= max_shift)
        best = std::abs(off), best_off = off, target[k] = a - off;
    }
    off_by[k] = !std::isnan(target[k]) && best_off != 0;
  }
  if (std::find(off_by.begin(), off_by.end(), true) == off_by.end()) return 0;
  struct Run {
    std::size_t first, last;  // walls first..last
    bool turned;
    Point through;
    double ux, uy;
  };
  std::vector<Run> runs;
  for (std::size_t k = 0; k < segs;) {
    std::size_t last = k;
    if (!std::isnan(target[k]))
      while (last + 1 < segs && !std::isnan(target[last + 1]) &&
             std::abs(std::remainder(target[last + 1] - target[k], 2 * M_PI)) < 1e-12)
        ++last;
    Run run{k, last, !std::isnan(target[k]), pts[k], 0, 0};
    if (run.turned) {
      run.ux = std::cos(target[k]), run.uy = std::sin(target[k]);
      if (k == 0 && last + 1 == segs) run.turned = false;
      else if (k == 0) run.through = pts.front();
      else if (last + 1 == segs) run.through = pts.back();
      else {
        double sx = 0, sy = 0, total = 0;
        for (std::size_t j = k; j <= last; ++j) {
          const double len = length(pts[j], pts[j + 1]);
          sx += len * (pts[j].x() + pts[j + 1].x()) / 2, sy += len * (pts[j].y() + pts[j + 1].y()) / 2, total += len;
        }
        run.through = Point(sx / total, sy / total);
      }
    }
    if (!run.turned) {  // as it is: one wall
      run.last = k;
      const double len = length(pts[k], pts[k + 1]);
      run.ux = (pts[k + 1].x() - pts[k].x()) / len, run.uy = (pts[k + 1].y() - pts[k].y()) / len;
      run.through = pts[k];
    }
    runs.push_back(run);
    k = run.last + 1;
  }
  std::size_t turned = 0;
  for (const Run& r : runs)
    for (std::size_t k = r.first; r.turned && k <= r.last; ++k) turned += off_by[k];
  if (!turned) return 0;
  std::vector<Point> p{pts.front()};
  std::vector<long> q{ids.front()};
  for (std::size_t r = 0; r + 1 < runs.size(); ++r) {
    const Run &a = runs[r], &b = runs[r + 1];
    const std::size_t corner = a.last + 1;
    if (!a.turned && !b.turned) {
      p.push_back(pts[corner]), q.push_back(ids[corner]);
      continue;
    }
    const double den = a.ux * b.uy - a.uy * b.ux;
    if (std::abs(den) < kSinGlancing) return 0;
    const double t = ((b.through.x() - a.through.x()) * b.uy - (b.through.y() - a.through.y()) * b.ux) / den;
    const Point x(a.through.x() + t * a.ux, a.through.y() + t * a.uy);
    if (length(x, pts[corner]) > max_move) return 0;
    p.push_back(x), q.push_back(fresh_id--);
  }
  p.push_back(pts.back()), q.push_back(ids.back());
  for (std::size_t r = 0; r < runs.size(); ++r) {  // no wall turned round or shrunk to nothing
    const double dx = p[r + 1].x() - p[r].x(), dy = p[r + 1].y() - p[r].y();
    if (dx * runs[r].ux + dy * runs[r].uy <= 1e-6) return 0;
  }
  pts = std::move(p);
  ids = std::move(q);
  return turned;
}

}  // namespace citymorph::raster
