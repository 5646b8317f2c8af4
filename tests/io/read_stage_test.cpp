#include "io/read_stage.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

TEST(ReadStage, NoInputIsAUsageErrorBeforeAnythingRuns) {
  EXPECT_THROW(ReadStage({}, Params{}).check(), ParamError);
  EXPECT_NO_THROW(ReadStage({"a.shp"}, Params{}).check());
}

TEST(ReadStage, ReadsTheSampleAndCountsItsFeatures) {
  ReadStage stage({CITYMORPH_SAMPLE}, Params{});
  CityModel model;
  Report report;
  StageRecord record;
  stage.run(model, report, record);
  EXPECT_EQ(record.counts.at("features"), static_cast<double>(report.sources().size()));
  EXPECT_EQ(record.counts.at("rejected"), static_cast<double>(report.count(FateKind::rejected)));
  EXPECT_GT(model.buildings.size(), 10u);
  EXPECT_EQ(stage.role(), StageRole::input);  // its errors exit 3
}

}  // namespace
}  // namespace citymorph::io
