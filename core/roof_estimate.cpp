#include "core/roof_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

namespace citymorph {
namespace {

constexpr double kFlatSlope = 0.1;  // rise per run below which a roof plane is flat
constexpr int kRansacTrials = 300;

// z = a x + b y + c
struct Plane {
  double a = 0, b = 0, c = 0;
  double at(double x, double y) const { return a * x + b * y + c; }
  double slope() const { return std::hypot(a, b); }
};

// A fixed sequence (SplitMix64): the same samples give the same planes on every run and machine.
class Sequence {
 public:
  explicit Sequence(std::uint64_t seed) : state_(seed) {}
  std::size_t below(std::size_t n) {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<std::size_t>((z ^ (z >> 31)) % n);
  }

 private:
  std::uint64_t state_;
};

std::optional<Plane> through(const ElevationSample& p, const ElevationSample& q, const ElevationSample& r) {
  const double ux = q.x - p.x, uy = q.y - p.y, uz = q.z - p.z;
  const double vx = r.x - p.x, vy = r.y - p.y, vz = r.z - p.z;
  const double nz = ux * vy - uy * vx;
  if (std::abs(nz) < 1e-9 * (std::abs(ux * vy) + std::abs(uy * vx) + 1e-12)) return std::nullopt;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz;
  Plane plane{-nx / nz, -ny / nz, 0};
  plane.c = p.z - plane.a * p.x - plane.b * p.y;
  return plane;
}

// Least squares through `points` (centred, so large coordinates lose nothing); a level plane at their mean when
// they are collinear.
Plane fitted(std::span<const ElevationSample> samples, const std::vector<std::size_t>& points) {
  double mx = 0, my = 0, mz = 0;
  for (std::size_t i : points) mx += samples[i].x, my += samples[i].y, mz += samples[i].z;
  const double n = static_cast<double>(points.size());
  mx /= n, my /= n, mz /= n;
  double sxx = 0, sxy = 0, syy = 0, sxz = 0, syz = 0;
  for (std::size_t i : points) {
    const double dx = samples[i].x - mx, dy = samples[i].y - my, dz = samples[i].z - mz;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy, sxz += dx * dz, syz += dy * dz;
  }
  Plane plane;
  const double det = sxx * syy - sxy * sxy;
  if (det > 1e-9 * (sxx * syy + 1e-12)) {
    plane.a = (sxz * syy - syz * sxy) / det;
    plane.b = (syz * sxx - sxz * sxy) / det;
  }
  plane.c = mz - plane.a * mx - plane.b * my;
  return plane;
}

std::vector<std::size_t> on_plane(std::span<const ElevationSample> samples, const std::vector<std::size_t>& candidates,
                                  const Plane& plane, double tolerance) {
  std::vector<std::size_t> on;
  for (std::size_t i : candidates)
    if (std::abs(samples[i].z - plane.at(samples[i].x, samples[i].y)) <= tolerance) on.push_back(i);
  return on;
}

struct FoundPlane {
  Plane plane;
  std::vector<std::size_t> samples;
};

// The plane through three of `candidates` that most of them lie on, refitted twice to those; empty when fewer
// than 3 candidates or all trials are degenerate.
std::optional<FoundPlane> best_plane(std::span<const ElevationSample> samples,
                                     const std::vector<std::size_t>& candidates, double tolerance,
                                     Sequence& sequence) {
  if (candidates.size() < 3) return std::nullopt;
  std::optional<FoundPlane> best;
  std::size_t best_count = 0;
  for (int trial = 0; trial < kRansacTrials; ++trial) {
    const std::size_t i = candidates[sequence.below(candidates.size())];
    const std::size_t j = candidates[sequence.below(candidates.size())];
    const std::size_t k = candidates[sequence.below(candidates.size())];
    if (i == j || j == k || i == k) continue;
    const std::optional<Plane> plane = through(samples[i], samples[j], samples[k]);
    if (!plane || plane->slope() > 3) continue;  // steeper than 72 degrees: a wall or a tree's flank, not a roof
    std::size_t count = 0;
    for (std::size_t c : candidates)
      count += std::abs(samples[c].z - plane->at(samples[c].x, samples[c].y)) <= tolerance;
    if (count > best_count) best_count = count, best = FoundPlane{*plane, {}};
  }
  if (!best) return std::nullopt;
  for (int refit = 0; refit < 2; ++refit) {
    best->samples = on_plane(samples, candidates, best->plane, tolerance);
    if (best->samples.size() < 3) return std::nullopt;
    best->plane = fitted(samples, best->samples);
  }
  best->samples = on_plane(samples, candidates, best->plane, tolerance);
  return best;
}

// Planes one after another, each from the samples the earlier ones left, while one holds `min_count`.
std::vector<FoundPlane> roof_planes(std::span<const ElevationSample> samples, double tolerance, std::size_t min_count,
                                    std::size_t max_planes) {
  std::vector<std::size_t> left(samples.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = i;
  Sequence sequence(0x5EEDull + samples.size());
  std::vector<FoundPlane> planes;
  while (planes.size() < max_planes) {
    std::optional<FoundPlane> p = best_plane(samples, left, tolerance, sequence);
    if (!p || p->samples.size() < min_count) break;
    std::vector<std::size_t> rest;
    std::set_difference(left.begin(), left.end(), p->samples.begin(), p->samples.end(), std::back_inserter(rest));
    left = std::move(rest);
    planes.push_back(std::move(*p));
  }
  return planes;
}

// The height on the line where sloped planes `p` and `q` meet, at the samples of either within 1.5 pixels of it;
// nullopt when none is that close (the planes do not meet on this roof) or they are parallel.
std::optional<double> ridge_between(std::span<const ElevationSample> samples, const FoundPlane& p,
                                    const FoundPlane& q, double pixel_size) {
  const double nx = p.plane.a - q.plane.a, ny = p.plane.b - q.plane.b, c = p.plane.c - q.plane.c;
  const double norm = std::hypot(nx, ny);
  if (norm < 0.05) return std::nullopt;
  std::optional<double> top;
  for (const FoundPlane* side : {&p, &q})
    for (std::size_t i : side->samples) {
      const double d = (nx * samples[i].x + ny * samples[i].y + c) / norm;
      if (std::abs(d) > 1.5 * pixel_size) continue;
      const double x = samples[i].x - d * nx / norm, y = samples[i].y - d * ny / norm;
      const double z = p.plane.at(x, y);
      if (!top || z > *top) top = z;
    }
  return top;
}

// The convex hull of the points (Andrew's monotone chain), counter-clockwise.
std::vector<std::pair<double, double>> hull(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Whether a plane's samples fill the region they span: of the samples inside their convex hull, most (60%) are
// the plane's. A roof face is planar all over; a crown's cap meets a plane only along a curved band, whose hull
// holds the rest of the crown.
bool fills_its_outline(std::span<const ElevationSample> samples, const std::vector<std::size_t>& points) {
  std::vector<std::pair<double, double>> xy;
  for (std::size_t i : points) xy.emplace_back(samples[i].x, samples[i].y);
  const std::vector<std::pair<double, double>> h = hull(std::move(xy));
  if (h.size() < 3) return false;
  std::size_t in_hull = 0;
  for (const ElevationSample& s : samples) {
    bool inside = true;
    for (std::size_t i = 0; i < h.size() && inside; ++i) {
      const auto& a = h[i];
      const auto& b = h[(i + 1) % h.size()];
      inside = (b.first - a.first) * (s.y - a.second) - (b.second - a.second) * (s.x - a.first) >= -1e-9;
    }
    in_hull += inside;
  }
  return static_cast<double>(points.size()) >= 0.6 * static_cast<double>(in_hull);
}

// Whether the samples are higher the farther they lie inside the footprint (elevation and inset covary), as a
// roof face rising from its eaves is; a crown leaning over a wall falls inward.
bool rises_inward(std::span<const ElevationSample> samples, const std::vector<std::size_t>& points) {
  double mi = 0, mz = 0;
  for (std::size_t i : points) mi += samples[i].inset, mz += samples[i].z;
  mi /= static_cast<double>(points.size()), mz /= static_cast<double>(points.size());
  double cov = 0;
  for (std::size_t i : points) cov += (samples[i].inset - mi) * (samples[i].z - mz);
  return cov > 0;
}

double median_z(std::span<const ElevationSample> samples, const std::vector<std::size_t>& points) {
  std::vector<double> z;
  for (std::size_t i : points) z.push_back(samples[i].z);
  return percentile_of(z, 50);
}

// A pitched roof's ridge from its sloped planes (see estimate_roof).
double ridge(std::span<const ElevationSample> samples, const std::vector<const FoundPlane*>& sloped, double pixel_size) {
  std::optional<double> meet;
  double highest = -1e300, highest_with_rise = -1e300;
  for (std::size_t i = 0; i < sloped.size(); ++i) {
    for (std::size_t j = i + 1; j < sloped.size(); ++j)
      if (auto z = ridge_between(samples, *sloped[i], *sloped[j], pixel_size); z && (!meet || *z > *meet)) meet = z;
    for (std::size_t s : sloped[i]->samples) {
      const double z = sloped[i]->plane.at(samples[s].x, samples[s].y);
      highest = std::max(highest, z);
      highest_with_rise = std::max(highest_with_rise, z + 0.25 * pixel_size * sloped[i]->plane.slope());
    }
  }
  return meet ? std::max(*meet, highest) : highest_with_rise;
}

// The samples of the continuous surface that meets the outline (rule 0 of estimate_roof).
std::vector<ElevationSample> roof_surface(std::span<const ElevationSample> samples, double step, double pixel_size) {
  std::map<std::pair<int, int>, std::size_t> at;
  for (std::size_t i = 0; i < samples.size(); ++i) at[{samples[i].col, samples[i].row}] = i;
  std::vector<int> part(samples.size(), -1);
  int parts = 0;
  for (std::size_t seed = 0; seed < samples.size(); ++seed) {
    if (part[seed] >= 0) continue;
    std::vector<std::size_t> todo{seed};
    part[seed] = parts;
    while (!todo.empty()) {
      const std::size_t i = todo.back();
      todo.pop_back();
      for (auto [dc, dr] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const auto it = at.find({samples[i].col + dc, samples[i].row + dr});
        if (it == at.end() || part[it->second] >= 0 || std::abs(samples[it->second].z - samples[i].z) > step)
          continue;
        part[it->second] = parts;
        todo.push_back(it->second);
      }
    }
    ++parts;
  }
  double outermost = 1e300;
  for (const ElevationSample& s : samples) outermost = std::min(outermost, s.inset);
  std::vector<std::size_t> edge(parts), size(parts);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    ++size[part[i]];
    edge[part[i]] += samples[i].inset <= outermost + 1.5 * pixel_size;
  }
  // Of the parts that hold a fifth of the samples next to the outline, the lowest: plant and crowns stand higher.
  std::vector<std::vector<double>> heights(parts);
  std::size_t edge_total = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) heights[part[i]].push_back(samples[i].z);
  for (std::size_t e : edge) edge_total += e;
  int best = -1;
  double best_z = 0;
  for (int p = 0; p < parts; ++p) {
    if (edge[p] < std::max<std::size_t>(2, (edge_total + 4) / 5) || size[p] < 4) continue;
    const double z = percentile_of(heights[p], 50);
    if (best < 0 || z < best_z) best = p, best_z = z;
  }
  if (best < 0)
    for (int p = 0; p < parts; ++p)
      if (best < 0 || edge[p] > edge[best] || (edge[p] == edge[best] && size[p] > size[best])) best = p;
  std::vector<ElevationSample> out;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (part[i] == best) out.push_back(samples[i]);
  return out;
}

}  // namespace

std::string_view roof_kind_name(RoofKind kind) { return kind == RoofKind::flat ? "flat" : "pitched"; }

double percentile_of(std::span<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100 * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::optional<RoofEstimate> estimate_roof(std::span<const ElevationSample> all, const RoofOptions& options) {
  if (all.size() < 4) return std::nullopt;
  const double step = options.step ? *options.step : std::max(0.75, 1.73 * options.pixel_size);
  const std::vector<ElevationSample> surface = roof_surface(all, step, options.pixel_size);
  const std::span<const ElevationSample> samples = surface.size() >= 4 ? std::span(surface) : all;
  const double n = static_cast<double>(samples.size());
  const std::size_t min_face = std::max<std::size_t>(6, static_cast<std::size_t>(std::ceil(options.min_face_share * n)));
  const std::size_t min_level =
      std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(options.min_level_share * n)));
  const std::vector<FoundPlane> planes =
      roof_planes(samples, options.plane_tolerance, std::min(min_face, min_level), 8);
  if (planes.empty()) return std::nullopt;

  RoofEstimate roof;
  std::vector<double> z;
  for (const ElevationSample& s : all) z.push_back(s.z);

  const FoundPlane* level = nullptr;
  double level_z = 0;
  for (const FoundPlane& p : planes)
    if (p.plane.slope() < kFlatSlope && p.samples.size() >= min_level) {
      const double m = median_z(samples, p.samples);
      if (!level || m < level_z) level = &p, level_z = m;
    }
  std::vector<const FoundPlane*> faces;
  for (const FoundPlane& p : planes)
    if (p.plane.slope() >= kFlatSlope && p.samples.size() >= min_face && fills_its_outline(samples, p.samples) &&
        (&p == &planes.front() || rises_inward(samples, p.samples)))
      faces.push_back(&p);
  if (!level && faces.empty()) level = &planes.front(), level_z = median_z(samples, planes.front().samples);

  const double ridge_z = faces.empty() ? -1e300 : ridge(samples, faces, options.pixel_size);
  if (!faces.empty() && (!level || ridge_z > level_z + options.plane_tolerance)) {
    roof.kind = RoofKind::pitched;
    roof.top = ridge_z;
  } else {
    roof.kind = RoofKind::flat;
    roof.top = level_z;
  }
  for (const FoundPlane* p : faces) roof.on_roof += static_cast<int>(p->samples.size());
  if (level) roof.on_roof += static_cast<int>(level->samples.size());
  if (options.percentile) roof.top = percentile_of(z, *options.percentile);
  return roof;
}

std::optional<double> ground_at(std::span<const ElevationSample> samples, double x, double y, double tolerance) {
  if (samples.size() < 4) return std::nullopt;
  const std::vector<FoundPlane> planes = roof_planes(samples, tolerance, 4, 1);
  if (planes.empty()) return std::nullopt;
  return planes.front().plane.at(x, y);
}

}  // namespace citymorph
