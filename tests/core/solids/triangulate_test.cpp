// Triangles of a footprint for the mesh formats: they cover it exactly, holes left out, corners kept.
#include "core/solids/triangulate.h"

#include <gtest/gtest.h>

#include <set>

#include "core/geometry_stats.h"
#include "tests/support/geometry.h"

namespace citymorph::solids {
namespace {

using test::ring;

double area_of(const std::vector<std::array<Point, 3>>& triangles) {
  double a = 0;
  for (const auto& t : triangles) a += CGAL::to_double(CGAL::area(t[0], t[1], t[2]));
  return a;
}

TEST(Triangulate, AConcaveFootprintIsCoveredExactlyByCounterClockwiseTriangles) {
  const Footprint l(ring({{0, 0}, {10, 0}, {10, 2}, {2, 2}, {2, 10}, {0, 10}}));
  const auto triangles = triangulate(l);
  EXPECT_EQ(triangles.size(), 4u);  // n - 2 for a simple polygon of 6 corners
  for (const auto& t : triangles) {
    EXPECT_GT(CGAL::area(t[0], t[1], t[2]), 0) << "a triangle turns clockwise or is flat";
    const Point c = CGAL::centroid(t[0], t[1], t[2]);
    EXPECT_EQ(footprint_side(l, c), CGAL::ON_BOUNDED_SIDE) << "a triangle lies outside the L";
  }
  EXPECT_DOUBLE_EQ(area_of(triangles), footprint_area(l));
}

TEST(Triangulate, AHoleIsLeftOutAndEveryCornerIsAVertex) {
  Footprint f(ring({{0, 0}, {20, 0}, {20, 10}, {0, 10}}));
  f.add_hole(ring({{8, 3}, {8, 7}, {12, 7}, {12, 3}}));
  const auto triangles = triangulate(f);
  EXPECT_NEAR(area_of(triangles), 184.0, 1e-9);
  std::set<Point> used;
  for (const auto& t : triangles) {
    used.insert(t.begin(), t.end());
    EXPECT_NE(footprint_side(f, CGAL::centroid(t[0], t[1], t[2])), CGAL::ON_UNBOUNDED_SIDE) << "in the court";
  }
  for (const Point& p : {Point(0, 0), Point(20, 10), Point(8, 3), Point(12, 7)}) EXPECT_TRUE(used.count(p));
  EXPECT_EQ(used.size(), 8u);  // no point added
}

}  // namespace
}  // namespace citymorph::solids
