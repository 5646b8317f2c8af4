#include "core/edit_stage.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "tests/support/test_support.h"

namespace citymorph {
namespace {

// Three 10 m squares 20 m apart, sources a, b, c, and a fourth source d the reader rejected (no building).
struct Fixture {
  CityModel model;
  Report report;
  std::shared_ptr<HeldEdits> held = std::make_shared<HeldEdits>();
  Fixture() {
    for (const char* id : {"t:a", "t:b", "t:c"}) {
      const double x = 20.0 * static_cast<double>(model.buildings.size());
      Building b = test::rect_building(static_cast<int>(model.buildings.size()) + 1, x, 0, x + 10, 10, 12);
      b.sources = {SourceRef{id, 0}};
      SourceRecord& s = report.add_source(id, "t.shp", b.id);
      s.parts.resize(1);
      s.heights.resize(1);
      s.heights[0].source = "attribute";
      s.heights[0].metres = 12;
      report.fate(b.sources[0]).building = b.id;
      model.buildings.push_back(b);
    }
    report.add_source("t:d", "t.shp", 4).parts.resize(1);
    report.fate({"t:d", 0}).kind = FateKind::rejected;
  }
  void run(std::vector<Edit> edits) {
    EditStage stage(std::move(edits), [](const Frame&, double x, double y) { return Point(x, y); }, held);
    StageRecord record;
    stage.run(model, report, record);
  }
  const Building* building(const std::string& id) const {
    for (const Building& b : model.buildings)
      if (b.sources[0].feature == id) return &b;
    return nullptr;
  }
  std::size_t findings(Code code) const {
    std::size_t n = 0;
    for (const Finding& f : report.findings) n += f.code == code;
    return n;
  }
};

Edit on(EditOp op, const std::string& source) { return Edit{op, {source}}; }

TEST(EditStage, DeleteSuppressesTheSourceAndRestoreBringsItBackInReadingOrder) {
  Fixture f;
  f.run({on(EditOp::remove, "t:a")});
  ASSERT_EQ(f.model.buildings.size(), 2u);
  EXPECT_EQ(f.building("t:a"), nullptr);
  const PartFate& gone = f.report.fate({"t:a", 0});
  EXPECT_EQ(gone.kind, FateKind::suppressed);
  EXPECT_EQ(gone.rule, "edit");
  EXPECT_EQ(f.report.edits.at(0).fate, EditFate::applied);

  Fixture g;
  g.run({on(EditOp::remove, "t:a"), on(EditOp::remove, "t:c"), on(EditOp::restore, "t:a")});
  ASSERT_EQ(g.model.buildings.size(), 2u);
  EXPECT_EQ(g.model.buildings[0].sources[0].feature, "t:a");  // back before t:b
  EXPECT_EQ(g.report.fate({"t:a", 0}).kind, FateKind::kept);
  EXPECT_EQ(g.report.fate({"t:a", 0}).building, 1);
  EXPECT_EQ(g.report.fate({"t:c", 0}).kind, FateKind::suppressed);
}

TEST(EditStage, HeightSetsTheBuildingsHeightAndItsSource) {
  Fixture f;
  Edit e = on(EditOp::set_height, "t:b");
  e.height = 31.2345;
  f.run({e});
  EXPECT_DOUBLE_EQ(f.building("t:b")->height, 31.235);  // to the millimetre, as every height
  EXPECT_EQ(f.report.source("t:b").heights[0].source, "edit");
  Edit bad = on(EditOp::set_height, "t:c");
  bad.height = -3;
  f.run({bad});
  EXPECT_EQ(f.building("t:c")->height, 12);
  EXPECT_EQ(f.findings(Code::input_edit_not_applied), 1u);
}

TEST(EditStage, AnEditOfASourceTheInputDoesNotHoldIsAFindingAndChangesNothing) {
  Fixture f;
  const CityModel before = f.model;
  f.run({on(EditOp::remove, "t:gone"), on(EditOp::remove, "t:d")});
  EXPECT_EQ(f.model.buildings.size(), before.buildings.size());
  ASSERT_EQ(f.report.edits.size(), 2u);
  EXPECT_EQ(f.report.edits[0].fate, EditFate::missing);
  EXPECT_EQ(f.findings(Code::input_edit_source_missing), 1u);
  // t:d is in the input but was rejected when read: not applied, with the reason.
  EXPECT_EQ(f.report.edits[1].fate, EditFate::not_applied);
  EXPECT_NE(f.report.edits[1].note.find("rejected"), std::string::npos);
  EXPECT_EQ(f.findings(Code::input_edit_not_applied), 1u);
}

TEST(EditStage, VerticesAreMovedInsertedAndDeleted) {
  Fixture f;
  Edit move = on(EditOp::move_vertex, "t:a");
  move.vertex = 2;  // (10, 10)
  move.x = 14;
  move.y = 12;
  Edit insert = on(EditOp::insert_vertex, "t:b");
  insert.vertex = 1;  // between (20, 0) and (30, 0)
  insert.x = 25;
  insert.y = -3;
  Edit remove = on(EditOp::delete_vertex, "t:c");
  remove.vertex = 3;  // (40, 10): a triangle is left
  f.run({move, insert, remove});
  EXPECT_EQ(f.building("t:a")->footprint.outer_boundary()[2], Point(14, 12));
  EXPECT_EQ(f.building("t:b")->footprint.outer_boundary().size(), 5u);
  EXPECT_EQ(f.building("t:b")->footprint.outer_boundary()[1], Point(25, -3));
  EXPECT_EQ(f.building("t:c")->footprint.outer_boundary().size(), 3u);
  EXPECT_DOUBLE_EQ(footprint_area(f.building("t:c")->footprint), 50);
  for (const EditRecord& r : f.report.edits) EXPECT_EQ(r.fate, EditFate::applied) << r.note;
}

TEST(EditStage, AVertexEditThatBreaksTheRingOrNamesNoVertexIsNotApplied) {
  Fixture f;
  Edit cross = on(EditOp::move_vertex, "t:a");
  cross.vertex = 1;  // (10, 0) past the far side: the ring turns over
  cross.x = -5;
  cross.y = 20;
  Edit none = on(EditOp::delete_vertex, "t:b");
  none.vertex = 9;
  Edit triangle = on(EditOp::delete_vertex, "t:c");
  Edit again = triangle;
  f.run({cross, none, triangle, again, again});  // a square keeps three vertices, then no fewer
  EXPECT_EQ(f.building("t:a")->footprint.outer_boundary()[1], Point(10, 0));
  EXPECT_EQ(f.report.edits[0].fate, EditFate::not_applied);
  EXPECT_EQ(f.report.edits[1].fate, EditFate::not_applied);
  EXPECT_EQ(f.report.edits[2].fate, EditFate::applied);
  EXPECT_EQ(f.report.edits[3].fate, EditFate::not_applied);
  EXPECT_EQ(f.building("t:c")->footprint.outer_boundary().size(), 3u);
  EXPECT_EQ(f.findings(Code::input_edit_not_applied), 4u);
}

TEST(EditStage, KeptBuildingsLeaveTheModelJustBeforeSimplifying) {
  Fixture f;
  Edit move = on(EditOp::move_vertex, "t:b");
  move.vertex = 0;
  move.x = 19;
  move.y = -1;
  f.run({on(EditOp::keep_as_drawn, "t:b"), move});  // a kept building still takes vertex edits
  EXPECT_EQ(f.model.buildings.size(), 3u);
  HoldAsDrawnStage hold(f.held);
  StageRecord record;
  hold.run(f.model, f.report, record);
  EXPECT_EQ(f.model.buildings.size(), 2u);
  ASSERT_EQ(f.held->kept.size(), 1u);
  EXPECT_EQ(f.held->kept[0].building.sources[0].feature, "t:b");
  EXPECT_EQ(f.held->kept[0].building.footprint.outer_boundary()[0], Point(19, -1));
  EXPECT_EQ(f.held->kept[0].edit, 0u);
}

TEST(EditStage, MergesAndPairsKeptApartAreHeldForAfterSimplifying) {
  Fixture f;
  f.run({Edit{EditOp::merge, {"t:a", "t:b"}}, Edit{EditOp::apart, {"t:b", "t:c"}}, Edit{EditOp::apart, {"t:a", "t:gone"}}});
  ASSERT_EQ(f.held->merges.size(), 1u);
  EXPECT_EQ(f.held->merges[0].second, "t:b");
  ASSERT_EQ(f.held->apart.size(), 1u);
  EXPECT_EQ(f.held->apart[0].edit, 1u);
  EXPECT_EQ(f.report.edits[2].fate, EditFate::missing);
  EXPECT_EQ(f.model.buildings.size(), 3u);  // nothing changes before simplifying
  EXPECT_EQ(apart_pairs({Edit{EditOp::apart, {"t:b", "t:c"}}}).at(0).second, "t:c");
}

}  // namespace
}  // namespace citymorph
