#include "core/douglas_peucker.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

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
  double right_of(double x, double y) const { return rx * y - ry * x; }  // >= 0: not clockwise of the cone
  double left_of(double x, double y) const { return x * ly - y * lx; }   // >= 0: not anticlockwise of it
  bool holds(double x, double y) const { return right_of(x, y) >= 0 && left_of(x, y) >= 0; }
};

// The points of one arc and where its straight runs end: between two bends the points are collinear and in order.
struct Polyline {
  std::vector<double> x, y;
  std::vector<char> bends;
  std::vector<long> next_bend, previous_bend;  // by point: the nearest bend after it, before it
};

// A shortcut's entry in its row: not valid; valid; valid as a ray, but a point on the way lies farther from the
// start than the shortcut's end, so it may lie past the end: the sweep the other way decides.
constexpr char kInvalid = 0, kValid = 1, kPastTheEnd = 2;

// Valid shortcuts from point i, one way (step +1 or -1): row[m] for the point m + 1 away, not kInvalid when the ray
// from i towards it passes within `tolerance` of every point on the way (by the cone of directions from i whose
// rays do). Ends at its last valid shortcut: where the cone is empty none follows.
void sweep(const Polyline& line, long i, long step, double tolerance, std::vector<char>& row) {
  const std::vector<double>&x = line.x, &y = line.y;
  const long n = static_cast<long>(x.size());
  const double tol2 = tolerance * tolerance;
  const std::size_t begin = row.size();
  std::size_t length = 0;  // of the row up to its last valid shortcut so far
  bool constrained = false;
  Cone cone{0, 0, 0, 0};
  double farthest2 = 0;
  auto emit = [&](long j, bool ok, double d2) {
    if (!ok) return;
    const std::size_t m = static_cast<std::size_t>(std::labs(j - i)) - 1;
    row.resize(begin + m, 0);
    row.push_back(farthest2 > d2 ? kPastTheEnd : kValid);
    length = m + 1;
  };
  for (long j = i + step; j >= 0 && j < n; j += step) {
    const double dx = x[j] - x[i], dy = y[j] - y[i], d2 = dx * dx + dy * dy;
    const bool bend = line.bends[static_cast<std::size_t>(j)];
    if (constrained && !bend && d2 > 1e-18) {
      // Inside a straight run: the run's points lie between j and its end, so a boundary both are outside of
      // has every point between outside it too; skip to the end.
      const long end = step > 0 ? line.next_bend[static_cast<std::size_t>(j)] : line.previous_bend[static_cast<std::size_t>(j)];
      const double ex = x[end] - x[i], ey = y[end] - y[i];
      if ((cone.right_of(dx, dy) < 0 && cone.right_of(ex, ey) < 0) ||
          (cone.left_of(dx, dy) < 0 && cone.left_of(ex, ey) < 0)) {
        const long before = end - step;  // the run's last point: the farthest of the skipped from i
        const double bx = x[before] - x[i], by = y[before] - y[i];
        farthest2 = std::max({farthest2, d2, bx * bx + by * by});
        j = before;
        continue;
      }
    }
    bool ok;
    if (j == i + step || (!constrained && d2 > 1e-18))
      ok = true;
    else if (d2 <= 1e-18)
      ok = farthest2 <= tol2;
    else
      ok = cone.holds(dx, dy);
    emit(j, ok, d2);
    farthest2 = std::max(farthest2, d2);
    // A point inside a straight run constrains nothing its run's ends do not: the distance to a segment is
    // convex along the run.
    if (!bend) continue;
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
  row.resize(begin + length);
}

// Each point's row of valid shortcuts one way, indexed by point; only for the points `wanted` (all if empty).
struct Shortcuts {
  std::vector<std::size_t> start;  // of each point's row, and the end of the last
  std::vector<char> ok;
  Shortcuts(const Polyline& line, long step, double tolerance, const std::vector<char>& wanted = {})
      : start(line.x.size() + 1, 0) {
    for (std::size_t i = 0; i < line.x.size(); ++i) {
      if (wanted.empty() || wanted[i]) sweep(line, static_cast<long>(i), step, tolerance, ok);
      start[i + 1] = ok.size();
    }
  }
  // Whether the shortcut from point i to the point m + 1 away (the sweep's way) is valid.
  bool valid(std::size_t i, std::size_t m) const { return m < start[i + 1] - start[i] && ok[start[i] + m]; }
};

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
  Polyline line{x, y, std::vector<char>(n, 1), std::vector<long>(n), std::vector<long>(n)};
  for (std::size_t k = 1; k + 1 < n; ++k)
    line.bends[k] = !CGAL::collinear(points[k - 1], points[k], points[k + 1]) ||
                    !CGAL::collinear_are_ordered_along_line(points[k - 1], points[k], points[k + 1]);
  for (std::size_t k = n; k-- > 0;)
    line.next_bend[k] = k + 1 < n && !line.bends[k + 1] ? line.next_bend[k + 1] : static_cast<long>(std::min(k + 1, n - 1));
  for (std::size_t k = 0; k < n; ++k)
    line.previous_bend[k] = k > 0 && !line.bends[k - 1] ? line.previous_bend[k - 1] : static_cast<long>(k > 0 ? k - 1 : 0);
  // A shortcut keeps the points between within the tolerance of it when the ray from each end does: the
  // forward sweep from i and the backward sweep from j. Where no point on the way lies farther from i than j,
  // none lies past j, and the ray from i is enough: the backward sweep runs only from the ends of the others.
  const Shortcuts forward(line, 1, tolerance);
  std::vector<char> past_the_end(n, 0);
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (std::size_t m = 0, w = forward.start[i + 1] - forward.start[i]; m < w; ++m)
      if (forward.ok[forward.start[i] + m] == kPastTheEnd) past_the_end[i + 1 + m] = 1;
  const Shortcuts backward(line, -1, tolerance, past_the_end);
  // Shortest path by count, then least spread; of equal ones the last point before j wins.
  std::vector<std::size_t> count(n, n + 1), from(n, 0);
  std::vector<double> cost(n, 0);
  count[0] = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const std::size_t c = count[i] + 1;
    for (std::size_t m = 0, w = forward.start[i + 1] - forward.start[i]; m < w; ++m) {
      const std::size_t j = i + 1 + m;
      const char entry = forward.ok[forward.start[i] + m];
      if (entry == kInvalid || (entry == kPastTheEnd && !backward.valid(j, m))) continue;
      if (c > count[j] || (c == count[j] && cost[i] > cost[j])) continue;  // the spread is not negative
      const double e = cost[i] + spread(i, j);
      if (c < count[j] || e <= cost[j]) count[j] = c, cost[j] = e, from[j] = i;
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t k = n - 1; k > 0; k = from[k]) out.push_back(k);
  out.push_back(0);
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace citymorph
