// The rings of a set of buildings as plain vertex lists: unpacked and packed back, points inserted into edges in
// order, and the index of which buildings use each point.
#include "repair/ring_set.h"

#include <gtest/gtest.h>

#include "tests/support/geometry.h"
#include "tests/support/test_support.h"

namespace citymorph::repair {
namespace {

using test::ring;

std::vector<Building> two_buildings() {
  Footprint court(ring({{0, 0}, {20, 0}, {20, 10}, {0, 10}}));
  court.add_hole(ring({{8, 3}, {8, 7}, {12, 7}, {12, 3}}));
  return {Building{1, {}, court, 10}, test::rect_building(2, 20, 0, 30, 10, 12)};
}

TEST(RingSet, UnpackGivesEveryRingItsOwnerAndPackRestoresTheBuildings) {
  std::vector<Building> buildings = two_buildings();
  const Rings r = unpack(buildings);
  ASSERT_EQ(r.pts.size(), 3u);  // the first one's outer ring and court, the second one's ring
  EXPECT_EQ(r.owner, (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(r.pts[1].size(), 4u);
  std::vector<Building> back = two_buildings();
  for (Building& b : back) b.footprint = Footprint();
  pack(r, back);
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    EXPECT_EQ(back[b].footprint.outer_boundary(), buildings[b].footprint.outer_boundary());
    EXPECT_EQ(back[b].footprint.number_of_holes(), buildings[b].footprint.number_of_holes());
  }
}

TEST(RingSet, InsertsGoIntoTheirEdgeInOrderFromItsStartWithoutARepeatedVertex) {
  std::vector<Building> buildings = two_buildings();
  Rings r = unpack(buildings);
  // Edge 1 of the second building's ring runs from (30, 0) to (30, 10).
  EdgeInserts inserts;
  inserts[{2, 1}] = {Point(30, 7), Point(30, 3), Point(30, 10)};
  apply_inserts(r, inserts);
  EXPECT_EQ(r.pts[2], (std::vector<Point>{{20, 0}, {30, 0}, {30, 3}, {30, 7}, {30, 10}, {20, 10}}));
}

TEST(RingSet, PointUsesNameTheBuildingsThatShareAPoint) {
  const Rings r = unpack(two_buildings());
  const auto uses = point_uses(r);
  EXPECT_EQ(uses.size(), 4u + 4u + 2u);  // the shared wall's two corners once each
  const PointUse& shared = uses.at(Point(20, 10));
  EXPECT_EQ(shared.buildings, (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(shared.has(1));
  EXPECT_FALSE(uses.at(Point(8, 3)).has(1));
  const PointIndex index(r);
  EXPECT_EQ(index.points.size(), uses.size());
}

TEST(RingSet, AChangedRingThatCrossesItselfIsNotValid) {
  EXPECT_TRUE(rings_stay_valid({{0, {{0, 0}, {10, 0}, {10, 10}, {0, 10}}}}));
  EXPECT_FALSE(rings_stay_valid({{0, {{0, 0}, {10, 10}, {10, 0}, {0, 10}}}}));  // a bowtie
}

}  // namespace
}  // namespace citymorph::repair
