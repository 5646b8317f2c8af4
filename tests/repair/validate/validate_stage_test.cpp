#include "repair/validate/validate_stage.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace citymorph::validate {
namespace {

TEST(ValidateStage, CountsTheErrorsAndChangesNothing) {
  CityModel m;
  m.buildings.push_back(test::rect_building(1, 0, 0, 10, 10, 8));
  m.buildings.push_back(test::rect_building(2, 5, 5, 15, 15, 8));   // overlaps 1 (301)
  m.buildings.push_back(test::rect_building(3, 30, 0, 40, 10, 8));  // clean
  const CityModel before = m;
  Report report;
  StageRecord record;
  ValidateStage(1.5).run(m, report, record);
  ASSERT_TRUE(report.validation_errors);
  EXPECT_GE(*report.validation_errors, 1u);
  EXPECT_EQ(record.counts.at("errors"), static_cast<double>(*report.validation_errors));
  bool overlap = false;
  for (const Finding& f : report.findings) overlap |= f.code == Code::partition_overlap;
  EXPECT_TRUE(overlap);
  ASSERT_EQ(m.buildings.size(), before.buildings.size());
  for (std::size_t i = 0; i < m.buildings.size(); ++i)
    EXPECT_EQ(m.buildings[i].footprint, before.buildings[i].footprint);

  CityModel clean;
  clean.buildings.push_back(test::rect_building(1, 0, 0, 10, 10, 8));
  Report ok;
  ValidateStage(1.5).run(clean, ok, record);
  EXPECT_EQ(ok.validation_errors, 0u);
}

}  // namespace
}  // namespace citymorph::validate
