// The planar partition: touching buildings noded in one exact arrangement, an overlap given to the taller one, and
// a wall shared with the same vertices on both sides.
#include "repair/partition.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/geometry_stats.h"
#include "repair/validate/partition.h"
#include "tests/support/test_support.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

bool has(const Ring& ring, const Point& p) { return std::find(ring.vertices_begin(), ring.vertices_end(), p) != ring.vertices_end(); }

TEST(Partition, AnOverlapGoesToTheTallerBuilding) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 8), test::rect_building(2, 8, 0, 18, 10, 20)};
  Report report;
  const PartitionCounts c = build_partition(m, report);
  EXPECT_EQ(c.overlaps, 1u);
  EXPECT_NEAR(c.overlap_area, 20.0, 1e-9);  // 2 m x 10 m
  ASSERT_EQ(m.buildings.size(), 2u);
  EXPECT_NEAR(footprint_area(m.buildings[0].footprint), 80.0, 1e-9);   // the lower one loses the strip
  EXPECT_NEAR(footprint_area(m.buildings[1].footprint), 100.0, 1e-9);  // the taller one keeps all of it
  EXPECT_TRUE(validate_partition(m, 1.5).empty());
}

TEST(Partition, AWallSharedWithTwoNeighboursGetsTheirCornerOnBothSides) {
  // A house whose east wall x = 10 two annexes share, meeting at (10, 5), where the house has no vertex.
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10, 0, 20, 5, 6),
                 test::rect_building(3, 10, 5, 20, 10, 7)};
  Report report;
  build_partition(m, report);
  EXPECT_TRUE(has(m.buildings[0].footprint.outer_boundary(), Point(10, 5)));
  EXPECT_TRUE(validate_partition(m, 1.5).empty()) << "a T-joint or an overlap is left";
  double total = 0;
  for (const Building& b : m.buildings) total += footprint_area(b.footprint);
  EXPECT_NEAR(total, 200.0, 1e-9);
}

TEST(Partition, BuildingsApartAreLeftAsTheyAre) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 30, 0, 40, 10, 10)};
  const CityModel before = m;
  Report report;
  const PartitionCounts c = build_partition(m, report);
  EXPECT_EQ(c.overlaps, 0u);
  for (std::size_t k = 0; k < m.buildings.size(); ++k)
    EXPECT_EQ(footprint_area(m.buildings[k].footprint), footprint_area(before.buildings[k].footprint));
}

}  // namespace
}  // namespace citymorph::repair
