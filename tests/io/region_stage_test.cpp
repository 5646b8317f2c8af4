// The influence region: exactly the buildings whose centroid lies in it are kept, the others suppressed with the rule
// "region"; a centre outside the data and a region that keeps nothing are usage errors.
#include "io/region_stage.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/repair/repair_fixtures.h"
#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

// Buildings 10 m square at x = 0, 30, 60, 90 (centroids 5, 35, 65, 95), in a projected frame with no offset.
repair::test::Fixture row() {
  repair::test::Fixture f;
  for (int k = 0; k < 4; ++k) f.add(repair::test::rect(30.0 * k, 0, 30.0 * k + 10, 10), 12);
  return f;
}

std::vector<std::string> suppressed_by_region(const Report& r) {
  std::vector<std::string> out;
  for (const SourceRecord& s : r.sources())
    if (s.parts[0].kind == FateKind::suppressed && s.parts[0].rule == "region") out.push_back(s.id);
  return out;
}

TEST(RegionStage, ACircleKeepsExactlyTheBuildingsWhoseCentroidIsInIt) {
  repair::test::Fixture f = row();
  Params p;
  p.region_center = "40,5";
  p.region_radius = 30;  // centroids 35 (5 m) and 65 (25 m) inside; 5 (35 m) and 95 (55 m) outside
  StageRecord record;
  RegionStage(p).run(f.model, f.report, record);
  ASSERT_EQ(f.model.buildings.size(), 2u);
  EXPECT_EQ(f.model.buildings[0].id, 2);
  EXPECT_EQ(f.model.buildings[1].id, 3);
  EXPECT_EQ(suppressed_by_region(f.report), (std::vector<std::string>{"t:0", "t:3"}));
  const PartFate& far = f.report.source("t:3").parts[0];
  EXPECT_NEAR(*far.value, 55, 1e-9);
  EXPECT_EQ(*far.threshold, 30);
  EXPECT_NE(far.reason.find("--region-radius"), std::string::npos);
  EXPECT_EQ(record.counts.at("suppressed"), 2);
}

TEST(RegionStage, TheDefaultCentreIsTheMiddleOfTheData) {
  repair::test::Fixture f = row();
  Params p;
  p.region_radius = 20;  // the data spans 0..100: centre 50, centroids 35 and 65 within 15 m
  StageRecord record;
  RegionStage(p).run(f.model, f.report, record);
  EXPECT_EQ(suppressed_by_region(f.report), (std::vector<std::string>{"t:0", "t:3"}));
}

TEST(RegionStage, APolygonFileKeepsTheBuildingsInside) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "region.geojson")
      << R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":)"
      << R"({"type":"Polygon","coordinates":[[[20,-5],[70,-5],[70,20],[20,20],[20,-5]]]}}]})";
  repair::test::Fixture f = row();
  Params p;
  p.region = (dir / "region.geojson").string();
  StageRecord record;
  RegionStage(p).run(f.model, f.report, record);
  EXPECT_EQ(f.model.buildings.size(), 2u);
  EXPECT_EQ(suppressed_by_region(f.report), (std::vector<std::string>{"t:0", "t:3"}));
}

TEST(RegionStage, ACentreOutsideTheDataOrARegionKeepingNothingIsAUsageError) {
  Params outside;
  outside.region_center = "500,5";
  outside.region_radius = 30;
  repair::test::Fixture f = row();
  StageRecord record;
  try {
    RegionStage(outside).run(f.model, f.report, record);
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("lies outside the data"), std::string::npos) << e.what();
  }
  Params empty;
  empty.region_center = "50,5";
  empty.region_radius = 5;  // between the centroids 35 and 65
  repair::test::Fixture g = row();
  try {
    RegionStage(empty).run(g.model, g.report, record);
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("keeps no building"), std::string::npos) << e.what();
  }
  Params both;
  both.region_radius = 5;
  both.region = "r.geojson";
  EXPECT_THROW(RegionStage(both).check(), ParamError);
  Params centre_only;
  centre_only.region_center = "1,2";
  EXPECT_THROW(RegionStage(centre_only).check(), ParamError);
}

}  // namespace
}  // namespace citymorph::io
