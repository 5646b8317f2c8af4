// What the noding cannot see: a vertex a hair off another building's wall goes into the wall, and vertices of
// neighbours a millimetre or two apart become one.
#include "repair/t_joints.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/support/test_support.h"

namespace citymorph::repair {
namespace {

bool has(const Ring& ring, const Point& p) { return std::find(ring.vertices_begin(), ring.vertices_end(), p) != ring.vertices_end(); }

TEST(TJoints, AVertexWithinAMillimetreOfAWallIsInsertedIntoIt) {
  // The annex's corner (10.0005, 5) lies half a millimetre east of the house's wall x = 10.
  std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10.0005, 5, 15, 8, 4)};
  RepairCounts n;
  const std::set<int> changed = insert_near_t_joints(b, n);
  EXPECT_EQ(changed, (std::set<int>{1}));
  EXPECT_EQ(n.t_joints, 2u);
  EXPECT_EQ(b[0].footprint.outer_boundary().size(), 6u);
  EXPECT_TRUE(has(b[0].footprint.outer_boundary(), Point(10.0005, 5)));
  // A vertex 0.1 m off is a gap, not a T-joint.
  std::vector<Building> apart = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10.1, 5, 15, 8, 4)};
  RepairCounts m;
  EXPECT_TRUE(insert_near_t_joints(apart, m).empty());
  EXPECT_EQ(apart[0].footprint.outer_boundary().size(), 4u);
}

TEST(TJoints, NeighboursVerticesAMillimetreApartBecomeOne) {
  std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10.002, 0, 20, 10, 10)};
  RepairCounts n;
  merge_near_vertices(b, kNearVertex, n);
  EXPECT_GE(n.micro_merged, 2u);
  const Ring& left = b[0].footprint.outer_boundary();
  const Ring& right = b[1].footprint.outer_boundary();
  for (const Point& p : {left[1], left[2]}) EXPECT_TRUE(has(right, p)) << p << " is not shared";
  // 5 cm apart: each keeps its own.
  std::vector<Building> apart = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10.05, 0, 20, 10, 10)};
  RepairCounts m;
  merge_near_vertices(apart, kNearVertex, m);
  EXPECT_EQ(m.micro_merged, 0u);
}

}  // namespace
}  // namespace citymorph::repair
