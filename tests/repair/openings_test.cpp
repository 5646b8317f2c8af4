// Openings (open_between, the repair's planned step after its snapping): a gap is widened all along the pair, an
// overlap goes to the higher building, and the result validates clean without a second step.
#include "repair/openings.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "repair/validate/partition.h"
#include "repair/validate/validate_stage.h"
#include "tests/repair/repair_fixtures.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

using test::Fixture;
using test::rect;

constexpr double kTol = 1.5;

std::size_t errors_in(const Fixture& f) {
  Report check;
  for (const SourceRecord& s : f.report.sources()) check.add_source(s.id, s.file, s.fid);
  return validate_model(f.model, check, kTol);
}

bool open(Fixture& f, Point where, Code code) {
  int next_id = 3;
  RepairCounts n;
  return !open_between(f.model, f.report, {{0, 1, where, code}}, kTol, next_id, n).empty();
}

// Two 30 m blocks 1 m apart, the gap reported at its middle: one cut widens it to T_gap from end to end (a cut
// near the point only would leave the gap narrow beyond 4.5 m of it).
TEST(Openings, NarrowGapIsWidenedAllAlongTheWall) {
  Fixture f;
  f.add(rect(0, 0, 30, 10), 10);
  f.add(rect(0, 11, 30, 21), 20);
  ASSERT_GT(errors_in(f), 0u);
  EXPECT_TRUE(open(f, Point(15, 10.5), Code::partition_narrow_gap));
  ASSERT_EQ(f.model.buildings.size(), 2u);
  EXPECT_EQ(errors_in(f), 0u);
  const PairContact c = pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, kTol);
  EXPECT_GE(c.distance, kTol);
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 30 * 9.5, 30 * 0.01);  // the lower one, cut back
  EXPECT_EQ(footprint_area(f.model.buildings[1].footprint), 300.0);               // the higher one, untouched
}

// An overlap of 2 m: the lower building loses it, and the two share the wall where the higher one's edge runs.
TEST(Openings, OverlapGoesToTheHigherBuilding) {
  Fixture f;
  f.add(rect(0, 0, 10, 10), 10);
  f.add(rect(8, 0, 18, 10), 20);
  EXPECT_TRUE(open(f, Point(9, 5), Code::partition_overlap));
  ASSERT_EQ(f.model.buildings.size(), 2u);
  EXPECT_EQ(errors_in(f), 0u);
  EXPECT_EQ(footprint_area(f.model.buildings[0].footprint), 80.0);
  const PairContact c = pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, kTol);
  EXPECT_EQ(c.shared_length, 10.0);
}

// A low building wholly inside a higher one: nothing of it is left, and its source is merged into the higher one.
TEST(Openings, BuildingInsideAHigherOneIsMergedIntoIt) {
  Fixture f;
  f.add(rect(0, 0, 10, 10), 20);
  f.add(rect(2, 2, 5, 5), 6);
  EXPECT_TRUE(open(f, Point(3, 3), Code::partition_overlap));
  ASSERT_EQ(f.model.buildings.size(), 1u);
  EXPECT_EQ(errors_in(f), 0u);
  const PartFate& fate = f.report.fate({"t:1", 0});
  EXPECT_EQ(fate.kind, FateKind::merged);
  EXPECT_EQ(fate.building, 1);
  EXPECT_EQ(fate.rule, "overlap");
  EXPECT_EQ(f.model.buildings[0].sources.size(), 2u);
}

}  // namespace
}  // namespace citymorph::repair
