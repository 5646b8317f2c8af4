// Areas, centroids, sides and edge counts of footprints, and a model's statistics.
#include "core/geometry_stats.h"

#include <gtest/gtest.h>

#include "tests/support/geometry.h"

namespace citymorph {
namespace {

using test::ring;

// A 20 x 10 m footprint with a 4 x 4 m court at its centre (the hole runs clockwise).
Footprint with_court() {
  Footprint f(ring({{0, 0}, {20, 0}, {20, 10}, {0, 10}}));
  f.add_hole(ring({{8, 3}, {8, 7}, {12, 7}, {12, 3}}));
  return f;
}

TEST(GeometryStats, AreaTakesTheHolesOut) {
  EXPECT_DOUBLE_EQ(footprint_area(with_court()), 200.0 - 16.0);
  // The orientation of a ring does not change its area.
  EXPECT_DOUBLE_EQ(footprint_area(Footprint(ring({{0, 0}, {0, 5}, {5, 5}, {5, 0}}))), 25.0);
}

TEST(GeometryStats, CentroidIsTheAreaCentroidWithTheHolesTakenOut) {
  const Point c = footprint_centroid(with_court());
  EXPECT_NEAR(c.x(), 10, 1e-12);  // symmetric
  EXPECT_NEAR(c.y(), 5, 1e-12);
  // An L: two rectangles 10 x 2 (centroid 5, 1) and 2 x 8 (1, 6), weighted by their areas 20 and 16.
  const Point l = footprint_centroid(Footprint(ring({{0, 0}, {10, 0}, {10, 2}, {2, 2}, {2, 10}, {0, 10}})));
  EXPECT_NEAR(l.x(), (20 * 5 + 16 * 1) / 36.0, 1e-12);
  EXPECT_NEAR(l.y(), (20 * 1 + 16 * 6) / 36.0, 1e-12);
}

TEST(GeometryStats, APointInTheCourtIsOutside) {
  const Footprint f = with_court();
  EXPECT_EQ(footprint_side(f, Point(2, 2)), CGAL::ON_BOUNDED_SIDE);
  EXPECT_EQ(footprint_side(f, Point(10, 5)), CGAL::ON_UNBOUNDED_SIDE);  // in the court
  EXPECT_EQ(footprint_side(f, Point(8, 5)), CGAL::ON_BOUNDARY);         // on the court's wall
  EXPECT_EQ(footprint_side(f, Point(20, 5)), CGAL::ON_BOUNDARY);
  EXPECT_EQ(footprint_side(f, Point(25, 5)), CGAL::ON_UNBOUNDED_SIDE);
  EXPECT_EQ(footprint_side(f, ExactKernel::Point_2(10, 5)), CGAL::ON_UNBOUNDED_SIDE);
}

TEST(GeometryStats, EdgesAreCountedInEveryRingAndShortOnesBelowFiveMetres) {
  const Footprint f = with_court();
  EXPECT_EQ(edge_count(f), 8u);
  EXPECT_EQ(short_edge_count(f), 4u);       // the court's 4 m walls
  EXPECT_EQ(short_edge_count(f, 3.0), 0u);  // none shorter than 3 m
  EXPECT_EQ(short_edge_count(f, 15.0), 6u);  // and the two 10 m walls
}

TEST(GeometryStats, ModelStatsAddUpTheBuildings) {
  CityModel m = test::model_of({with_court(), Footprint(ring({{30, 0}, {33, 0}, {33, 3}, {30, 3}}))});
  const ModelStats s = model_stats(m);
  EXPECT_EQ(s.buildings, 2u);
  EXPECT_EQ(s.edges, 12u);
  EXPECT_EQ(s.short_edges, 8u);
  EXPECT_DOUBLE_EQ(s.area, 184.0 + 9.0);
}

}  // namespace
}  // namespace citymorph
