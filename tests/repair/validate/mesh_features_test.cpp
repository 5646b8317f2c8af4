// What the mesh must resolve (502): the shortest wall, the narrowest gap of open air, the smallest roof step.
#include "repair/validate/mesh_features.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace citymorph::validate {
namespace {

TEST(MeshFeatures, TheShortestWallTheNarrowestGapAndTheSmallestStep) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 12), test::rect_building(2, 10, 0, 20, 10, 13),
                 test::rect_building(3, 21, 0, 31, 10, 12), test::rect_building(4, 50, 0, 51.5, 10, 12)};
  const MeshFeatures f = mesh_features(m, 2.0);
  EXPECT_DOUBLE_EQ(f.shortest_wall.size, 1.5);
  EXPECT_EQ(f.shortest_wall.below, 2u);  // the two short ends of building 4
  EXPECT_DOUBLE_EQ(f.narrowest_gap.size, 1.0);  // between 2 and 3
  EXPECT_DOUBLE_EQ(f.narrowest_gap.where.x(), 20.5);
  EXPECT_DOUBLE_EQ(f.smallest_step.size, 1.0);  // 12 m next to 13 m
  EXPECT_EQ(f.smallest_step.below, 1u);
}

// Buildings facing each other across a third one have no gap of air between them, so no warning: 2 and 3, on two
// walls of 1, 2.24 m apart through its corner; 6 and 7, on either side of 5, 3 m apart through it and along its walls.
// The gaps beside building 4, 2 m and 3 m of open ground, are warned of.
TEST(MeshFeatures, AGapAcrossAThirdBuildingIsNoGap) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 12), test::rect_building(2, -5, 2, 0, 8, 20),
                 test::rect_building(3, 1, 10, 9, 15, 20), test::rect_building(4, 12, 0, 20, 10, 12),
                 test::rect_building(5, 30, 0, 33, 5, 12), test::rect_building(6, 26, 0, 30, 5, 20),
                 test::rect_building(7, 33, 0, 37, 5, 20)};
  const MeshFeatures f = mesh_features(m, 4.0);
  EXPECT_DOUBLE_EQ(f.narrowest_gap.size, 2.0);  // between 1 and 4
  EXPECT_DOUBLE_EQ(f.narrowest_gap.where.x(), 11);
  EXPECT_EQ(f.narrowest_gap.below, 2u);  // 1-4 and 3-4
}

}  // namespace
}  // namespace citymorph::validate
