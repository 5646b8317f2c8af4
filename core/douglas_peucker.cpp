#include "core/douglas_peucker.h"

#include <algorithm>
#include <cmath>

namespace citymorph {

double projection_parameter(const Point& p, const Point& a, const Point& b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double len2 = dx * dx + dy * dy;
  return len2 > 0 ? std::clamp(((p.x() - a.x()) * dx + (p.y() - a.y()) * dy) / len2, 0.0, 1.0) : 0;
}

double distance_to_segment(const Point& p, const Point& a, const Point& b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double t = projection_parameter(p, a, b);
  const double ex = a.x() + t * dx - p.x(), ey = a.y() + t * dy - p.y();
  return std::sqrt(ex * ex + ey * ey);
}

std::vector<std::size_t> douglas_peucker(const std::vector<Point>& points, double tolerance) {
  const std::size_t n = points.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, n - 1}};
  while (!todo.empty()) {
    auto [a, b] = todo.back();
    todo.pop_back();
    std::size_t far = a;
    double far_d = tolerance;
    for (std::size_t k = a + 1; k < b; ++k)
      if (double d = distance_to_segment(points[k], points[a], points[b]); d > far_d) far = k, far_d = d;
    if (far == a) continue;
    keep[far] = true;
    todo.emplace_back(a, far);
    todo.emplace_back(far, b);
  }
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) out.push_back(k);
  return out;
}

namespace {

// Directions from a point: a cone given by its two boundaries (clockwise first), never wider than half a turn,
// so that holding a direction is two cross products.
struct Cone {
  double rx, ry, lx, ly;
  bool holds(double x, double y) const { return rx * y - ry * x >= 0 && x * ly - y * lx >= 0; }
};

// row(i)[m]: whether the shortcut from point i to its (m + 1)-th next point in sweep order keeps every point
// between within the tolerance of it.
struct Shortcuts {
  std::vector<std::size_t> start;  // of each point's row, by index, and the end of the last
  std::vector<char> ok;
  std::size_t size(std::size_t i) const { return start[i + 1] - start[i]; }
  const char* row(std::size_t i) const { return ok.data() + start[i]; }
};

// Which shortcuts from each point are valid, by the cone of directions from it whose rays pass within
// `tolerance` of every point on the way; the same sweep from the far end makes the ray a segment.
Shortcuts valid_shortcuts(const std::vector<double>& x, const std::vector<double>& y, const std::vector<char>& bends,
                          double tolerance, bool backward) {
  const long n = static_cast<long>(x.size());
  Shortcuts reach;
  std::vector<std::size_t> length(static_cast<std::size_t>(n), 0);
  std::vector<char>& out = reach.ok;
  const long step = backward ? -1 : 1;
  const double tol2 = tolerance * tolerance;
  for (long s = 0; s < n; ++s) {
    const long i = backward ? n - 1 - s : s;
    const std::size_t before = out.size();
    bool constrained = false;
    Cone cone{0, 0, 0, 0};
    double farthest2 = 0;
    for (long j = i + step; j >= 0 && j < n; j += step) {
      const double dx = x[j] - x[i], dy = y[j] - y[i], d2 = dx * dx + dy * dy;
      bool ok;
      if (j == i + step || (!constrained && d2 > 1e-18))
        ok = true;
      else if (d2 <= 1e-18)
        ok = farthest2 <= tol2;
      else
        ok = cone.holds(dx, dy);
      out.push_back(ok);
      farthest2 = std::max(farthest2, d2);
      // A point inside a straight run constrains nothing its run's ends do not: the distance to a segment is
      // convex along the run.
      if (!bends[static_cast<std::size_t>(j)]) continue;
      if (d2 <= tol2) continue;  // every ray from i passes within the tolerance of this point
      // The rays that do: within the angle whose sine is tolerance / distance either side of it (the boundaries
      // scaled by the distance: only their directions count).
      const double cs = std::sqrt(d2 - tol2);
      const Cone next{dx * cs + dy * tolerance, dy * cs - dx * tolerance, dx * cs - dy * tolerance,
                      dy * cs + dx * tolerance};
      if (!constrained) {
        constrained = true, cone = next;
        continue;
      }
      // Two cones narrower than half a turn meet in one cone (or none), bounded by one of the boundaries each.
      Cone both{0, 0, 0, 0};
      bool right = false, left = false;
      if (next.holds(cone.rx, cone.ry)) both.rx = cone.rx, both.ry = cone.ry, right = true;
      else if (cone.holds(next.rx, next.ry)) both.rx = next.rx, both.ry = next.ry, right = true;
      if (next.holds(cone.lx, cone.ly)) both.lx = cone.lx, both.ly = cone.ly, left = true;
      else if (cone.holds(next.lx, next.ly)) both.lx = next.lx, both.ly = next.ly, left = true;
      if (!right || !left) break;
      cone = both;
    }
    length[static_cast<std::size_t>(i)] = out.size() - before;
  }
  // Rows were written in sweep order; index them by point.
  reach.start.assign(static_cast<std::size_t>(n) + 1, 0);
  if (!backward) {
    for (std::size_t i = 0; i < length.size(); ++i) reach.start[i + 1] = reach.start[i] + length[i];
  } else {
    std::vector<char> by_index(out.size());
    std::size_t from = out.size();
    for (std::size_t i = 0; i < length.size(); ++i) reach.start[i + 1] = reach.start[i] + length[i];
    for (std::size_t i = 0; i < length.size(); ++i) {  // row i was written at sweep position n - 1 - i
      from -= length[i];
      std::copy_n(out.begin() + static_cast<long>(from), length[i],
                  by_index.begin() + static_cast<long>(reach.start[i]));
    }
    out.swap(by_index);
  }
  return reach;
}

}  // namespace

std::vector<std::size_t> fewest_points(const std::vector<Point>& points, double tolerance) {
  const std::size_t n = points.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  // Local coordinates, and prefix sums for the squared distances of the points between to a shortcut's line.
  std::vector<double> x(n), y(n), sx(n + 1, 0), sy(n + 1, 0), sxx(n + 1, 0), syy(n + 1, 0), sxy(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = points[k].x() - points[0].x(), y[k] = points[k].y() - points[0].y();
    sx[k + 1] = sx[k] + x[k], sy[k + 1] = sy[k] + y[k];
    sxx[k + 1] = sxx[k] + x[k] * x[k], syy[k + 1] = syy[k] + y[k] * y[k], sxy[k + 1] = sxy[k] + x[k] * y[k];
  }
  auto spread = [&](std::size_t i, std::size_t j) {  // of the points strictly between i and j
    const double m = static_cast<double>(j - i - 1);
    const double Sx = sx[j] - sx[i + 1], Sy = sy[j] - sy[i + 1];
    const double Sxx = sxx[j] - sxx[i + 1], Syy = syy[j] - syy[i + 1], Sxy = sxy[j] - sxy[i + 1];
    double nx = y[i] - y[j], ny = x[j] - x[i];
    const double len = std::sqrt(nx * nx + ny * ny);
    if (len <= 1e-9)  // to the point itself
      return Sxx - 2 * x[i] * Sx + m * x[i] * x[i] + Syy - 2 * y[i] * Sy + m * y[i] * y[i];
    nx /= len, ny /= len;
    const double c = -(nx * x[i] + ny * y[i]);
    return nx * nx * Sxx + ny * ny * Syy + 2 * nx * ny * Sxy + 2 * c * (nx * Sx + ny * Sy) + m * c * c;
  };
  std::vector<char> bends(n, 1);
  for (std::size_t k = 1; k + 1 < n; ++k)
    bends[k] = !CGAL::collinear(points[k - 1], points[k], points[k + 1]) ||
               !CGAL::collinear_are_ordered_along_line(points[k - 1], points[k], points[k + 1]);
  const auto forward = valid_shortcuts(x, y, bends, tolerance, false);
  const auto backward = valid_shortcuts(x, y, bends, tolerance, true);
  std::vector<std::size_t> count(n, n + 1), from(n, 0);
  std::vector<double> cost(n, 0);
  count[0] = 0;
  for (std::size_t j = 1; j < n; ++j) {
    const char* back = backward.row(j);
    for (std::size_t m = 0, w = backward.size(j); m < w; ++m) {
      if (!back[m]) continue;
      const std::size_t i = j - 1 - m;
      if (m >= forward.size(i) || !forward.row(i)[m]) continue;
      const std::size_t c = count[i] + 1;
      if (c > count[j]) continue;
      const double e = cost[i] + spread(i, j);
      if (c < count[j] || (c == count[j] && e < cost[j])) count[j] = c, cost[j] = e, from[j] = i;
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t k = n - 1; k > 0; k = from[k]) out.push_back(k);
  out.push_back(0);
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace citymorph
