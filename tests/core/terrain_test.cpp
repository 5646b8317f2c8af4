// The terrain's TIN: it holds every footprint edge, stays within the tolerance of the grid off the buildings, is
// flat at the boundary height along the sides, owns each building's floor, and fills no-data.
#include "core/terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tests/support/geometry.h"

namespace citymorph {
namespace {

// A grid of `f` over [0, size] x [0, size] at `step`.
template <typename F>
HeightGrid grid_of(double size, double step, F f) {
  HeightGrid g;
  g.step = step;
  g.nx = g.ny = static_cast<int>(size / step) + 1;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.z.push_back(f(i * step, j * step));
  g.covered.assign(g.z.size(), 1);
  return g;
}

TerrainOptions options(double size, double tolerance, double buffer) {
  TerrainOptions o;
  o.corners = {Point(0, 0), Point(size, 0), Point(size, size), Point(0, size)};
  o.tolerance = tolerance;
  o.buffer = buffer;
  return o;
}

double hill(double x, double y) { return 20 + 8 * std::exp(-((x - 120) * (x - 120) + (y - 90) * (y - 90)) / 2000.0); }

// The TIN's elevation at (x, y), from the triangle holding it.
std::optional<double> tin_at(const Terrain& t, double x, double y) {
  for (const auto& tri : t.triangles) {
    const auto &a = t.vertices[tri[0]], &b = t.vertices[tri[1]], &c = t.vertices[tri[2]];
    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    const double u = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    const double v = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
    if (u >= -1e-12 && v >= -1e-12 && u + v <= 1 + 1e-12) return a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]);
  }
  return std::nullopt;
}

TEST(Terrain, AHillWithinTheToleranceOffTheBuildingsAndEveryFootprintEdgeKept) {
  const HeightGrid g = grid_of(200, 2, hill);
  const Footprint a(test::ring({{60, 60}, {90, 60}, {90, 80}, {60, 80}}));
  const Footprint b(test::ring({{90, 60}, {110, 60}, {110, 80}, {90, 80}}));  // shares a wall with a
  const Terrain t = build_terrain(g, {{1, &a}, {2, &b}}, options(200, 0.1, 0));
  EXPECT_LE(t.max_error, 0.1);
  EXPECT_GT(t.triangles.size(), 20u);
  EXPECT_LT(t.triangles.size(), g.z.size() / 4);  // simplified
  // Every node off the buildings within the tolerance (and a millimetre of rounding).
  double worst = 0;
  for (int j = 1; j + 1 < g.ny; ++j)
    for (int i = 1; i + 1 < g.nx; ++i) {
      const double x = i * g.step, y = j * g.step;
      if (x >= 59 && x <= 111 && y >= 59 && y <= 81) continue;
      worst = std::max(worst, std::abs(*tin_at(t, x, y) - g.at(i, j)));
    }
  EXPECT_LE(worst, 0.1 + 0.001);
  // Each footprint vertex is a vertex at the grid's elevation there; the floors are the footprints' areas.
  for (const Footprint* f : {&a, &b})
    for (const Point& p : f->outer_boundary()) EXPECT_NEAR(t.z_at(p), hill(p.x(), p.y()), 0.05);
  for (int id : {1, 2}) {
    double area = 0;
    for (std::size_t k : t.floors.at(id)) {
      const auto &p = t.vertices[t.triangles[k][0]], &q = t.vertices[t.triangles[k][1]], &r = t.vertices[t.triangles[k][2]];
      area += ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1])) / 2;
    }
    EXPECT_NEAR(area, id == 1 ? 600 : 400, 1e-9) << id;
  }
  // Counter-clockwise triangles covering the rectangle.
  double total = 0;
  for (const auto& tri : t.triangles) {
    const auto &p = t.vertices[tri[0]], &q = t.vertices[tri[1]], &r = t.vertices[tri[2]];
    const double area = ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1])) / 2;
    EXPECT_GT(area, 0);
    total += area;
  }
  EXPECT_NEAR(total, 200.0 * 200.0, 1e-6);
}

TEST(Terrain, TheBufferEasesToOneFlatHeightAlongTheSides) {
  const HeightGrid g = grid_of(200, 2, [](double x, double y) { return 0.1 * x + 0.05 * y; });  // a tilted plane
  const Terrain t = build_terrain(g, {}, options(200, 0.05, 40));
  // The boundary height: the mean of the nodes within the buffer (the plane's mean, by symmetry).
  EXPECT_NEAR(t.boundary_z, 15.0, 0.01);
  for (const auto& v : t.vertices) {
    const double d = std::min({v[0], v[1], 200 - v[0], 200 - v[1]});
    if (d < 1e-9) {
      EXPECT_EQ(v[2], t.boundary_z) << v[0] << " " << v[1];  // the sides flat
    }
  }
  // Beyond the buffer the plane itself.
  EXPECT_NEAR(*tin_at(t, 100, 100), 0.1 * 100 + 0.05 * 100, 0.06);
  // Within it, between the two.
  const double eased = *tin_at(t, 10, 100);
  EXPECT_GT(eased, 0.1 * 10 + 0.05 * 100);
  EXPECT_LT(eased, t.boundary_z);
}

TEST(Terrain, NodesTheDataDoesNotCoverAreFlatAtTheBoundaryHeight) {
  HeightGrid g = grid_of(100, 1, [](double x, double) { return 5 + 0.2 * x; });
  for (int j = 0; j < g.ny; ++j)
    for (int i = 70; i < g.nx; ++i) g.covered[static_cast<std::size_t>(j) * g.nx + i] = 0;  // east of x = 70
  double zb = 0;
  const HeightGrid eased = eased_grid(g, options(100, 0.1, 10).corners, 10, &zb);
  EXPECT_EQ(eased.at(90, 50), zb);
  EXPECT_NEAR(eased.at(40, 50), 5 + 0.2 * 40, 1e-9);  // 30 m from anything uncovered or a side
}

TEST(Terrain, FillMissingFillsHolesFromTheirEdges) {
  std::vector<double> z(25, 3.0);
  std::vector<char> missing(25, 0);
  for (int k : {6, 7, 8, 11, 12, 13, 16, 17, 18}) z[k] = std::nan(""), missing[k] = 1;
  EXPECT_EQ(fill_missing(z, missing, 5, 5), 9u);
  for (double v : z) EXPECT_DOUBLE_EQ(v, 3.0);
  std::vector<char> none(4, 1);
  std::vector<double> nothing(4, std::nan(""));
  EXPECT_EQ(fill_missing(nothing, none, 2, 2), 0u);  // nothing known: nothing filled
}

TEST(Terrain, AFootprintBeyondTheDomainIsRefused) {
  const HeightGrid g = grid_of(100, 2, [](double, double) { return 0.0; });
  const Footprint out(test::ring({{90, 90}, {120, 90}, {120, 95}, {90, 95}}));
  EXPECT_THROW(build_terrain(g, {{7, &out}}, options(100, 0.1, 0)), std::invalid_argument);
}

TEST(Terrain, TheSameInputGivesTheSameTin) {
  const HeightGrid g = grid_of(200, 2, hill);
  const Footprint a(test::ring({{60, 60}, {90, 60}, {90, 80}, {60, 80}}));
  const Terrain t1 = build_terrain(g, {{1, &a}}, options(200, 0.05, 20));
  const Terrain t2 = build_terrain(g, {{1, &a}}, options(200, 0.05, 20));
  EXPECT_EQ(t1.vertices, t2.vertices);
  EXPECT_EQ(t1.triangles, t2.triangles);
}

TEST(Terrain, SteepestSlopeUnderABuilding) {
  const HeightGrid g = grid_of(100, 1, [](double x, double) { return 0.2 * x; });  // 20%
  const Footprint a(test::ring({{40, 40}, {60, 40}, {60, 60}, {40, 60}}));
  const Terrain t = build_terrain(g, {{3, &a}}, options(100, 0.01, 0));
  EXPECT_NEAR(steepest_slope_under(t, 3), 0.2, 1e-3);
  EXPECT_EQ(steepest_slope_under(t, 4), 0);
}

}  // namespace
}  // namespace citymorph
