#include "repair/sanitize_stage.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "repair/validate/footprint.h"
#include "tests/repair/repair_fixtures.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

using test::Fixture;
using test::rect;

Footprint ring_of(std::initializer_list<std::pair<double, double>> pts) {
  Ring r;
  for (auto [x, y] : pts) r.push_back(Point(x, y));
  return Footprint(r);
}

TEST(Sanitize, RepairsSplitsRejectsAndMergesDuplicates) {
  Fixture f;
  f.add(ring_of({{0, 0}, {10, 10}, {10, 0}, {0, 10}}), 12);                // bowtie: two triangles
  f.add(ring_of({{20, 0}, {30, 0}, {30, 0}, {30, 10}, {20, 10}}), 12);    // repeated vertex
  f.add(ring_of({{40, 0}, {50, 0}, {45, 0}}), 12);                        // collapsed
  f.add(rect(60, 0, 70, 10), 9);
  f.add(rect(60, 0, 70, 10), 14);                                          // its duplicate, taller
  const SanitizeCounts n = sanitize(f.model, f.report);
  EXPECT_EQ(n.repaired, 1u);
  EXPECT_EQ(n.split, 1u);
  EXPECT_EQ(n.collapsed, 1u);
  EXPECT_EQ(n.duplicates, 1u);
  EXPECT_EQ(n.repeated_vertices, 1u);
  ASSERT_EQ(f.model.buildings.size(), 4u);  // two triangles, the square, one of the duplicates
  for (const Building& b : f.model.buildings) EXPECT_TRUE(is_valid(validate_footprint(b.footprint)));
  EXPECT_EQ(f.report.source("t:2").overall(), FateKind::rejected);
  EXPECT_EQ(f.report.source("t:4").overall(), FateKind::merged);
  EXPECT_EQ(f.report.source("t:4").parts[0].building, 4);
  const auto kept = std::find_if(f.model.buildings.begin(), f.model.buildings.end(),
                                 [](const Building& b) { return b.id == 4; });
  ASSERT_NE(kept, f.model.buildings.end());
  EXPECT_EQ(kept->height, 14.0);  // the duplicates merged keep the greater height
  // The bowtie's fix is a warning that names the original problem.
  bool bowtie = false;
  for (const Finding& x : f.report.findings)
    bowtie |= x.code == Code::ring_self_intersection && x.severity == Severity::warning;
  EXPECT_TRUE(bowtie);
}

}  // namespace
}  // namespace citymorph::repair
