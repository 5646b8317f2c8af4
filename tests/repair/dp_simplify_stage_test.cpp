// The Douglas-Peucker baseline (--simplify dp): each ring on its own, kept as it was when simplifying would make it
// invalid.
#include "repair/dp_simplify_stage.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "repair/validate/footprint.h"
#include "tests/support/geometry.h"

namespace citymorph::repair {
namespace {

using test::ring;

TEST(DpSimplify, StaircaseWithinTheToleranceBecomesOneWall) {
  // A 20 m wall with 0.4 m steps, then the rest of a rectangle.
  const Ring r = ring({{0, 0}, {5, 0}, {5, 0.4}, {10, 0.4}, {10, 0}, {15, 0}, {15, 0.4}, {20, 0.4}, {20, 10}, {0, 10}});
  const auto s = simplify_ring(r, 1.0);
  ASSERT_TRUE(s);
  EXPECT_LT(s->size(), r.size());
  EXPECT_FALSE(validate::validate_ring(*s));
  EXPECT_EQ(s->orientation(), r.orientation());
}

TEST(DpSimplify, TheStageKeepsAFootprintThatSimplifyingWouldBreak) {
  // A 1 m bump on the roof line holds a small courtyard; at 1.5 m the outline loses the bump, which would leave the
  // courtyard outside the building: the footprint stays as it was.
  const Ring outer = ring({{0, 0}, {20, 0}, {20, 10}, {12, 10}, {12, 11}, {8, 11}, {8, 10}, {0, 10}});
  const Ring court = ring({{9, 10.2}, {10, 10.8}, {11, 10.2}});  // clockwise
  CityModel m;
  m.buildings.push_back(Building{1, {}, Footprint(outer, &court, &court + 1), 10});
  m.buildings.push_back(Building{2, {}, Footprint(ring({{30, 0}, {40, 0}, {40, 0.5}, {45, 0.5}, {45, 10}, {30, 10}})), 10});
  const Footprint before = m.buildings[0].footprint;
  Report report;
  StageRecord record;
  DpStage(1.5).run(m, report, record);
  EXPECT_EQ(record.counts.at("left_as_they_were"), 1);
  EXPECT_EQ(record.counts.at("simplified"), 1);
  EXPECT_EQ(m.buildings[0].footprint.outer_boundary(), before.outer_boundary());
  EXPECT_EQ(m.buildings[1].footprint.outer_boundary().size(), 4u);  // the 0.5 m step is gone
  for (const Building& b : m.buildings) EXPECT_TRUE(validate::is_valid(validate::validate_footprint(b.footprint)));
}

}  // namespace
}  // namespace citymorph::repair
