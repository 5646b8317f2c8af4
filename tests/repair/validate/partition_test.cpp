// One fixture per partition code: each triggers exactly that code.
#include "repair/validate/partition.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/repair/repair_fixtures.h"
#include "tests/support/geometry.h"

namespace citymorph::validate {
namespace {

using repair::test::polygon;
using repair::test::rect;

std::vector<Code> partition_codes(std::vector<Footprint> footprints, double gap = 1.5) {
  CityModel m;
  int id = 1;
  for (Footprint& f : footprints) {
    Building b;
    b.id = id++;
    b.footprint = std::move(f);
    m.buildings.push_back(std::move(b));
  }
  std::vector<Code> out;
  for (const Finding& f : validate_partition(m, gap)) out.push_back(f.code);
  return out;
}

TEST(ValidatePartition, ConformingWallIsClean) {
  EXPECT_TRUE(partition_codes({rect(0, 0, 10, 10), rect(10, 0, 20, 10)}).empty());
  EXPECT_TRUE(partition_codes({rect(0, 0, 10, 10), rect(20, 0, 30, 10)}).empty());  // 10 m apart
}

// Two buildings 1 m apart are a narrow gap only when the space between them is empty: a 1 m strip of a third
// building between them (a row of three) is not, a strip covering half the slot still leaves one (and its two
// upper corners are T-joints on the walls beside it).
TEST(ValidatePartition, AGapFilledByAnotherBuildingIsNoGap) {
  EXPECT_TRUE(partition_codes({rect(0, 0, 10, 10), rect(11, 0, 20, 10), rect(10, 0, 11, 10)}).empty());
  EXPECT_EQ(partition_codes({rect(0, 0, 10, 10), rect(11, 0, 20, 10), rect(10, 0, 11, 5)}),
            (std::vector<Code>{Code::partition_narrow_gap, Code::partition_t_joint, Code::partition_t_joint}));
}

// A 1 m strip between a lower and an upper building, closed by a building at each end, at a 4 m gap tolerance:
// the way from the lower one's corner to the upper one's sloping roof line runs through the upper one, not across
// empty space, so it is no gap (it was: nyc-osm turned 29 degrees, sized to 4 m cells).
TEST(ValidatePartition, AWayThroughOneOfThePairIsNoGap) {
  const Footprint lower = rect(0, -2, 10, 0), strip = rect(0, 0, 10, 1);
  const Footprint upper = polygon({{0, 1}, {10, 1}, {10, 2.9}, {0, 3}});
  const Footprint left = polygon({{-3, -2}, {0, -2}, {0, 0}, {0, 1}, {0, 3}, {0, 4}, {-3, 4}});
  const Footprint right = polygon({{10, -2}, {13, -2}, {13, 4}, {10, 4}, {10, 2.9}, {10, 1}, {10, 0}});
  EXPECT_TRUE(partition_codes({lower, strip, upper, left, right}, 4.0).empty());
  // Without the strip the 1 m between them is a gap, though the ways from the corners run along the end buildings.
  EXPECT_EQ(partition_codes({lower, upper, left, right}, 4.0), std::vector<Code>{Code::partition_narrow_gap});
}

TEST(ValidatePartition, EachCode) {
  EXPECT_EQ(partition_codes({rect(0, 0, 10, 10), rect(9, 0, 20, 10)}), std::vector<Code>{Code::partition_overlap});
  EXPECT_EQ(partition_codes({rect(0, 0, 10, 10), rect(10.5, 0, 20, 10)}),
            std::vector<Code>{Code::partition_narrow_gap});
  // The small building's corners lie on the long wall, which has no vertices there.
  EXPECT_EQ(partition_codes({rect(0, 0, 30, 10), rect(10, 10, 20, 20)}),
            (std::vector<Code>{Code::partition_t_joint, Code::partition_t_joint}));
  EXPECT_EQ(partition_codes({rect(0, 0, 10, 10), rect(10, 10, 20, 20)}),
            std::vector<Code>{Code::partition_corner_contact});
  EXPECT_EQ(partition_codes({rect(0, 0, 10, 10), rect(0, 0, 10, 10)}), std::vector<Code>{Code::partition_duplicate});
}

// A pocket of air between two buildings that share a wall, closed by a point contact: B wraps round A's right
// wall, shares its lower 4 m and comes back to A's upper corner. Without the point contact it is clean.
const Footprint kA = polygon({{0, 0}, {10, 0}, {10, 4}, {10, 10}, {0, 10}});

TEST(ValidatePartition, APointContactBesideASharedWallIsAPinch) {
  const Footprint b = polygon({{10, 0}, {20, 0}, {20, 20}, {10, 20}, {10, 10}, {14, 7}, {10, 4}});
  EXPECT_EQ(partition_codes({kA, b}), std::vector<Code>{Code::partition_pinch});
  const PairContact c = pair_contact(kA, b, 1.5);
  ASSERT_EQ(c.pinches.size(), 1u);
  EXPECT_EQ(c.pinches[0], Point(10, 10));
  EXPECT_NEAR(c.shared_length, 4.0, 1e-12);
  // B's end 1 m above A's corner: the pocket is open (and a pair sharing a wall is not checked for gaps).
  EXPECT_TRUE(
      partition_codes({kA, polygon({{10, 0}, {20, 0}, {20, 20}, {10, 20}, {10, 11}, {14, 7}, {10, 4}})}).empty());
  // Two walls and no point contact (a closed courtyard between them) are not a pinch.
  EXPECT_TRUE(partition_codes({kA, polygon({{10, 0}, {20, 0}, {20, 20}, {0, 20}, {0, 10}, {10, 10}, {14, 7},
                                            {10, 4}})})
                  .empty());
}

// A corner that pokes a nanometre into its neighbour overlaps by less than the rounding sliver: the two meet at a
// point, a corner contact (it was once reported as a narrow gap of 0 m).
TEST(ValidatePartition, ACornerPokingANanometreInIsACornerContact) {
  EXPECT_EQ(partition_codes({rect(0, 0, 10, 10), rect(10 - 1e-9, 10 - 1e-9, 20, 20)}),
            std::vector<Code>{Code::partition_corner_contact});
}

TEST(ValidatePartition, OverlapAreaIsMeasured) {
  CityModel m;
  for (int i = 0; i < 2; ++i) m.buildings.push_back(Building{i + 1, {}, rect(i * 9.0, 0, i * 9.0 + 10, 10), 10});
  const auto findings = validate_partition(m, 1.5);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_DOUBLE_EQ(*findings[0].measured, 10.0);  // 1 m x 10 m
  EXPECT_EQ(findings[0].buildings, (std::vector<int>{1, 2}));
}

using ::citymorph::test::model_of;

std::vector<std::string> messages(const std::vector<Finding>& findings) {
  std::vector<std::string> out;
  for (const Finding& f : findings) out.push_back(f.message);
  return out;
}

// The checks kept from one call are reused only for a pair whose two footprints are unchanged: moving one building
// of an overlapping pair clears the overlap, and the row of buildings beside it keeps its findings.
TEST(ValidatePartition, KeptPairChecksAreReusedOnlyForUnchangedFootprints) {
  CityModel m = model_of({rect(0, 0, 10, 10), rect(9, 0, 20, 10), rect(30, 0, 40, 10), rect(40.5, 0, 50, 10)});
  PairChecks checks;
  const std::vector<Finding> first = validate_partition(m, 1.5, 1, &checks);
  EXPECT_EQ(messages(first), messages(validate_partition(m, 1.5)));
  ASSERT_EQ(first.size(), 2u);  // the overlap and the narrow gap
  const Building &c = m.buildings[2], &d = m.buildings[3];
  EXPECT_NE(checks.find(c.id, c.footprint, d.id, d.footprint, 1.5), nullptr);
  EXPECT_EQ(checks.find(c.id, c.footprint, d.id, d.footprint, 1.0), nullptr);  // another tolerance
  EXPECT_EQ(checks.find(d.id, d.footprint, c.id, c.footprint, 1.5), nullptr);  // the pair the other way round

  m.buildings[1].footprint = rect(10, 0, 20, 10);
  const std::vector<Finding> second = validate_partition(m, 1.5, 2, &checks);
  EXPECT_EQ(messages(second), messages(validate_partition(m, 1.5)));
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].code, Code::partition_narrow_gap);

  // A vertex at -0 instead of 0 is another footprint for the checks.
  Footprint negative_zero = rect(0, 0, 10, 10);
  negative_zero.outer_boundary().set(negative_zero.outer_boundary().vertices_begin(), Point(-0.0, -0.0));
  const Building& a = m.buildings[0];
  const Building& b = m.buildings[1];
  EXPECT_NE(checks.find(a.id, a.footprint, b.id, b.footprint, 1.5), nullptr);
  EXPECT_EQ(checks.find(a.id, negative_zero, b.id, b.footprint, 1.5), nullptr);
}

// Two houses turned by any angle that share a wall exactly (the same two vertices) meet along it and do not
// overlap: the midpoint of the shared wall, rounded to doubles, can land a hair inside the neighbour, so it is
// checked exactly before it counts.
TEST(ValidatePartition, AnExactlySharedTurnedWallIsNoOverlap) {
  int turned = 0;
  for (int degrees = 1; degrees < 90; ++degrees) {
    const double t = degrees * M_PI / 180, c = std::cos(t), s = std::sin(t);
    auto at = [&](double x, double y) { return Point(1000 + c * x - s * y, 2000 + s * x + c * y); };
    const Footprint a = polygon({at(0, 0), at(20, 0), at(20, 10), at(0, 10)});
    const Footprint b = polygon({at(0, 10), at(20, 10), at(20, 20), at(0, 20)});
    const PairContact contact = pair_contact(a, b, 1.5);
    EXPECT_FALSE(contact.overlap) << degrees << " degrees";
    EXPECT_NEAR(contact.shared_length, 20.0, 1e-9) << degrees << " degrees";
    turned += contact.overlap ? 0 : 1;
  }
  EXPECT_EQ(turned, 89);
}

}  // namespace
}  // namespace citymorph::validate
