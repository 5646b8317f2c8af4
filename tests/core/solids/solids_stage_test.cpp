// The solids stage: the plan it leaves in the model, the group solids it records, and warning 405 for a group that
// cannot be one manifold solid.
#include "core/solids/solids_stage.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace citymorph::solids {
namespace {

constexpr auto& rect = test::rect_building;

TEST(SolidsStage, OneSolidPerBuildingUnlessGrouped) {
  CityModel m;
  m.buildings = {rect(1, 0, 0, 10, 10, 12), rect(2, 10, 0, 20, 10, 30), rect(3, 40, 0, 50, 10, 9)};
  for (bool grouped : {false, true}) {
    SCOPED_TRACE(grouped ? "group" : "building");
    CityModel model = m;
    Report report;
    StageRecord record;
    SolidsStage(grouped).run(model, report, record);
    EXPECT_EQ(record.counts.at("solids"), grouped ? 2 : 3);
    EXPECT_EQ(solid_count(model.solids), grouped ? 2u : 3u);
    EXPECT_EQ(record.counts.at("group_solids"), grouped ? 1 : 0);
    ASSERT_EQ(report.solids.size(), grouped ? 1u : 0u);
    if (grouped) {
      EXPECT_EQ(report.solids[0].name, "group_1");
      EXPECT_EQ(report.solids[0].buildings, (std::vector<int>{1, 2}));
    }
    EXPECT_TRUE(report.findings.empty());
  }
}

// Code 405: a 2 x 2 block with the tall buildings on one diagonal: above 10 m they touch along one vertical edge, so
// the block cannot be one manifold solid; it is written one solid per building, with a warning naming all four.
TEST(SolidsStage, AGroupThatCannotBeOneManifoldSolidIsWarning405) {
  CityModel m;
  m.buildings = {rect(1, 0, 0, 10, 10, 20), rect(2, 10, 0, 20, 10, 10), rect(3, 10, 10, 20, 20, 20),
                 rect(4, 0, 10, 10, 20, 10)};
  Report report;
  StageRecord record;
  SolidsStage(true).run(m, report, record);
  EXPECT_EQ(record.counts.at("solids"), 4);
  EXPECT_EQ(record.counts.at("groups_split"), 1);
  ASSERT_EQ(report.findings.size(), 1u);
  const Finding& f = report.findings[0];
  EXPECT_EQ(f.code, Code::solid_group_split);
  EXPECT_EQ(f.severity, Severity::warning);
  EXPECT_EQ(f.buildings, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_NE(f.message.find("(10, 10, 10)"), std::string::npos) << f.message;
  EXPECT_EQ(report.error_count(), 0u);
}

}  // namespace
}  // namespace citymorph::solids
