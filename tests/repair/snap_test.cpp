// The paper's snapping between buildings: close vertices of different buildings become one, a vertex near another
// building's wall moves onto it and into it, and a snap that would break a ring is refused.
#include "repair/snap.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/support/test_support.h"

namespace citymorph::repair {
namespace {

bool has(const std::vector<Point>& ring, const Point& p) { return std::find(ring.begin(), ring.end(), p) != ring.end(); }

TEST(Snap, CloseCornersOfTwoBuildingsMeetAtTheirMidpoint) {
  // Two houses whose party wall is 0.4 m apart at the bottom corner, 0.2 m at the top.
  std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10.4, 0, 20, 10, 10)};
  b[1].footprint.outer_boundary()[3] = Point(10.2, 10);
  Rings r = unpack(b);
  RepairCounts n;
  snap_vertices(r, 1.5, n);
  EXPECT_EQ(n.vertex_clusters, 2u);
  EXPECT_EQ(n.vertices_moved, 4u);
  EXPECT_TRUE(has(r.pts[0], Point(10.2, 0)) && has(r.pts[1], Point(10.2, 0)));
  EXPECT_TRUE(has(r.pts[0], Point(10.1, 10)) && has(r.pts[1], Point(10.1, 10)));
  // Corners farther apart than the tolerance stay.
  Rings apart = unpack({test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 12, 0, 20, 10, 10)});
  RepairCounts m;
  snap_vertices(apart, 1.5, m);
  EXPECT_EQ(m.vertices_moved, 0u);
}

TEST(Snap, AVertexNearAWallMovesOntoItAndIntoIt) {
  // A small annex whose corner (10.3, 5) lies 0.3 m off the house's east wall, which has no vertex there.
  std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10.3, 5, 15, 8, 4)};
  b[1].footprint.outer_boundary()[3] = Point(10.3, 8);
  Rings r = unpack(b);
  RepairCounts n;
  snap_to_edges(r, 1.5, n);
  EXPECT_EQ(n.edge_snaps, 2u);
  for (const Point& p : {Point(10, 5), Point(10, 8)}) {
    EXPECT_TRUE(has(r.pts[0], p)) << "the wall has no vertex at " << p;
    EXPECT_TRUE(has(r.pts[1], p)) << "the annex's corner did not move to " << p;
  }
}

}  // namespace
}  // namespace citymorph::repair
