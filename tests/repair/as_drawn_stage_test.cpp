#include "repair/as_drawn_stage.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "repair/polygon_ops.h"
#include "repair/validate/partition.h"
#include "tests/support/test_support.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

struct Fixture {
  CityModel model;
  Report report;
  std::shared_ptr<HeldEdits> held = std::make_shared<HeldEdits>();
  Building add(const std::string& id, double x0, double y0, double x1, double y1, double h) {
    Building b = test::rect_building(static_cast<int>(report.sources().size()) + 1, x0, y0, x1, y1, h);
    b.sources = {SourceRef{id, 0}};
    report.add_source(id, "t.shp", b.id).parts.resize(1);
    report.fate(b.sources[0]).building = b.id;
    return b;
  }
  void run() {
    AsDrawnStage stage(held);
    StageRecord record;
    stage.run(model, report, record);
  }
};

TEST(AsDrawnStage, TheSimplifiedNeighboursGiveWayToABuildingKeptAsDrawn) {
  Fixture f;
  f.model.buildings.push_back(f.add("t:block", 0, 0, 30, 20, 15));  // simplified: grew over the kept one's corner
  f.model.buildings.push_back(f.add("t:under", 26, 2, 28, 4, 9));   // wholly under it
  const Building kept = f.add("t:landmark", 25, 0, 40, 20, 30);
  f.held->kept.push_back({0, kept});
  f.report.edits.push_back({1, "keep", {"t:landmark"}, EditFate::applied, ""});
  f.run();
  ASSERT_EQ(f.model.buildings.size(), 2u);
  const Building& block = f.model.buildings[0];
  EXPECT_DOUBLE_EQ(footprint_area(block.footprint), 25.0 * 20);  // cut at x = 25
  EXPECT_EQ(intersection_area(block.footprint, kept.footprint), 0);
  EXPECT_EQ(f.model.buildings[1].footprint, kept.footprint);     // exactly as drawn
  EXPECT_EQ(f.report.fate({"t:landmark", 0}).kind, FateKind::kept);
  EXPECT_EQ(f.report.fate({"t:landmark", 0}).rule, "edit");
  EXPECT_EQ(f.report.fate({"t:under", 0}).kind, FateKind::merged);
  EXPECT_EQ(f.report.fate({"t:under", 0}).building, kept.id);
}

TEST(AsDrawnStage, TwoTouchingBuildingsMergeIntoTheirUnionWithTheAreaWeightedHeight) {
  Fixture f;
  f.model.buildings.push_back(f.add("t:a", 0, 0, 30, 10, 10));  // 300 m2
  f.model.buildings.push_back(f.add("t:b", 30, 0, 40, 10, 30));  // 100 m2, sharing the wall x = 30
  f.held->merges.push_back({0, "t:b", "t:a"});
  f.report.edits.push_back({1, "merge", {"t:b", "t:a"}, EditFate::applied, ""});
  f.run();
  ASSERT_EQ(f.model.buildings.size(), 1u);
  const Building& one = f.model.buildings[0];
  EXPECT_EQ(one.id, 1);  // the larger one's
  EXPECT_DOUBLE_EQ(one.height, 15);
  EXPECT_DOUBLE_EQ(footprint_area(one.footprint), 400);
  EXPECT_EQ(one.footprint.number_of_holes(), 0u);
  EXPECT_EQ(one.sources.size(), 2u);
  EXPECT_EQ(f.report.fate({"t:b", 0}).kind, FateKind::merged);
  EXPECT_EQ(f.report.fate({"t:b", 0}).building, 1);
  EXPECT_EQ(f.report.edits[0].fate, EditFate::applied);
}

TEST(AsDrawnStage, AMergeOfBuildingsThatDoNotTouchIsNotApplied) {
  Fixture f;
  f.model.buildings.push_back(f.add("t:a", 0, 0, 10, 10, 10));
  f.model.buildings.push_back(f.add("t:b", 12, 0, 20, 10, 10));
  f.held->merges.push_back({0, "t:a", "t:b"});
  f.held->merges.push_back({1, "t:a", "t:gone"});
  f.report.edits.push_back({1, "merge", {"t:a", "t:b"}, EditFate::applied, ""});
  f.report.edits.push_back({2, "merge", {"t:a", "t:gone"}, EditFate::applied, ""});
  f.run();
  EXPECT_EQ(f.model.buildings.size(), 2u);
  EXPECT_EQ(f.report.edits[0].fate, EditFate::not_applied);
  EXPECT_NE(f.report.edits[0].note.find("do not touch"), std::string::npos);
  EXPECT_EQ(f.report.edits[1].fate, EditFate::not_applied);
  std::size_t findings = 0;
  for (const Finding& x : f.report.findings) findings += x.code == Code::input_edit_not_applied;
  EXPECT_EQ(findings, 2u);
}

TEST(AsDrawnStage, BuildingsKeptApartThatEndInOneBuildingAreReported) {
  Fixture f;
  f.model.buildings.push_back(f.add("t:a", 0, 0, 10, 10, 10));
  Building b = f.add("t:b", 10, 0, 20, 10, 10);
  f.report.fate(b.sources[0]).building = 1;  // absorbed into t:a's building by the simplification
  f.model.buildings.push_back(f.add("t:c", 30, 0, 40, 10, 10));
  f.held->apart.push_back({0, "t:a", "t:b"});
  f.held->apart.push_back({1, "t:a", "t:c"});
  f.report.edits.push_back({1, "apart", {"t:a", "t:b"}, EditFate::applied, ""});
  f.report.edits.push_back({2, "apart", {"t:a", "t:c"}, EditFate::applied, ""});
  f.run();
  EXPECT_EQ(f.report.edits[0].fate, EditFate::not_applied);
  EXPECT_NE(f.report.edits[0].note.find("building 1"), std::string::npos);
  EXPECT_EQ(f.report.edits[1].fate, EditFate::applied);
}

}  // namespace
}  // namespace citymorph::repair
