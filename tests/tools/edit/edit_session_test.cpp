#include "tools/edit/edit_session.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/edits_json.h"
#include "tests/support/files.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/test_support.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;

// The sources of the sample that come through the run kept, in reading order.
std::vector<std::string> kept_sources(const Report& report) {
  std::vector<std::string> ids;
  for (const SourceRecord& s : report.sources())
    if (s.overall() == FateKind::kept) ids.push_back(s.id);
  return ids;
}

std::string edit(const std::string& op, const std::string& source, const std::string& more = "") {
  return "{\"op\": \"" + op + "\", \"source\": \"" + source + "\"" + more + "}";
}

double stage_count(const Report& report, const std::string& stage, const std::string& count) {
  for (const StageRecord& s : report.stages)
    if (s.name == stage) return s.counts.at(count);
  ADD_FAILURE() << "no stage " << stage;
  return -1;
}

TEST(EditSession, ItsExportsEqualTheReplayOfItsEditsFileByteForByte) {
  const fs::path dir = test::scratch_dir();
  SessionOptions options{{CITYMORPH_SAMPLE}, Params{}, (dir / "out").string()};
  EditSession session(options);
  const std::vector<std::string> ids = kept_sources(session.report());
  ASSERT_GE(ids.size(), 4u);
  session.add(edit("delete", ids[0]));
  session.add(edit("height", ids[1], ", \"height\": 41.5"));
  session.add(edit("keep", ids[2]));
  session.add("{\"op\": \"region\", \"frame\": \"local\", \"center\": [0, 0], \"radius\": 600}");
  session.add("{\"op\": \"param\", \"name\": \"wind-direction\", \"value\": \"225\"}");
  const std::vector<std::string> written = session.export_outputs({"model.step", "model.geojson", "sub/model.stl"});
  ASSERT_EQ(written.size(), 3u);
  const Report report = session.report();
  EXPECT_EQ(report.source(ids[0]).parts[0].rule, "edit");
  EXPECT_EQ(report.source(ids[2]).parts[0].reason, "kept as drawn by manual edit 3");
  ASSERT_EQ(report.edits.size(), 5u);
  for (const EditRecord& r : report.edits) EXPECT_EQ(r.fate, EditFate::applied) << r.op << ": " << r.note;

  const fs::path replay = dir / "replay";
  fs::create_directories(replay / "sub");
  const test::CommandResult r = test::run_citymorph(
      "convert " + std::string(CITYMORPH_SAMPLE) + " --edits " + (dir / "out" / "edits.json").string() + " -o " +
      (replay / "model.step").string() + " -o " + (replay / "model.geojson").string() + " -o " +
      (replay / "sub/model.stl").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"model.step", "model.geojson", "sub/model.stl"}) {
    const std::string a = test::read_file(dir / "out" / name), b = test::read_file(replay / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs between the editor's export and the replay";
  }
  // The region edit took effect: fewer buildings than without it.
  EXPECT_GT(report.count(FateKind::suppressed), 1u);
}

// Two buildings the height merge joins on the sample, kept apart by an edit: each in a building of its own.
TEST(EditSession, BuildingsKeptApartAreNotMerged) {
  const fs::path dir = test::scratch_dir();
  EditSession session({{CITYMORPH_SAMPLE}, Params{}, dir.string()});
  const Report before = session.report();
  std::string merged, into;
  for (const SourceRecord& s : before.sources())
    if (merged.empty() && s.parts[0].kind == FateKind::merged && s.parts[0].rule == "merge-tolerance") merged = s.id;
  ASSERT_FALSE(merged.empty());
  const int building = *before.source(merged).parts[0].building;
  for (const SourceRecord& s : before.sources())
    if (s.parts[0].kind == FateKind::kept && s.parts[0].building == building) into = s.id;
  ASSERT_FALSE(into.empty());
  session.add("{\"op\": \"apart\", \"sources\": [\"" + into + "\", \"" + merged + "\"]}");
  const Report apart = session.report();
  EXPECT_NE(apart.source(merged).parts[0].building, apart.source(into).parts[0].building);
  EXPECT_EQ(apart.edits.at(0).fate, EditFate::applied);
  // Undone: merged again.
  session.undo();
  EXPECT_EQ(session.report().source(merged).parts[0].building, building);
}

TEST(EditSession, UndoAndRedoRewriteTheEditsFile) {
  const fs::path dir = test::scratch_dir();
  EditSession session({{CITYMORPH_SAMPLE}, Params{}, dir.string()});
  const std::vector<std::string> ids = kept_sources(session.report());
  const std::size_t buildings = session.report().count(FateKind::kept);
  session.add(edit("delete", ids[0]));
  session.add(edit("delete", ids[1]));
  EXPECT_EQ(io::read_edits(session.edits_path()).size(), 2u);
  EXPECT_TRUE(session.undo());
  EXPECT_EQ(io::read_edits(session.edits_path()).size(), 1u);
  EXPECT_TRUE(session.undo());
  EXPECT_FALSE(session.undo());
  EXPECT_EQ(session.report().count(FateKind::kept), buildings);
  EXPECT_TRUE(session.redo());
  EXPECT_TRUE(session.redo());
  EXPECT_FALSE(session.redo());
  EXPECT_EQ(io::read_edits(session.edits_path()).size(), 2u);
  EXPECT_EQ(session.report().source(ids[1]).parts[0].rule, "edit");
  session.undo();
  session.add(edit("delete", ids[2]));  // a new edit drops what was undone
  EXPECT_FALSE(session.redo());
}

TEST(EditSession, AHeightChangeSimplifiesOnlyItsOwnClusterAgain) {
  const fs::path dir = test::scratch_dir();
  EditSession session({{CITYMORPH_SAMPLE}, Params{}, dir.string()});
  const double clusters = stage_count(session.report(), "simplify", "clusters");
  EXPECT_EQ(stage_count(session.report(), "simplify", "clusters_reused"), 0);
  ASSERT_GE(clusters, 3);
  session.add(edit("height", kept_sources(session.report())[3], ", \"height\": 33"));
  EXPECT_EQ(stage_count(session.report(), "simplify", "clusters_reused"), clusters - 1);
  // A parameter of the raster makes every cluster new.
  session.add("{\"op\": \"param\", \"name\": \"cluster-gap\", \"value\": \"4\"}");
  EXPECT_EQ(stage_count(session.report(), "simplify", "clusters_reused"), 0);
  // And the result of a run from the cache is the fresh run's.
  const test::Converted fresh = test::convert({CITYMORPH_SAMPLE}, [&] {
    Params q;
    q.edits = session.edits_path();
    return q;
  }());
  const Report cached = session.report();
  EXPECT_EQ(fresh.report.count(FateKind::kept), cached.count(FateKind::kept));
  EXPECT_EQ(fresh.report.count(FateKind::merged), cached.count(FateKind::merged));
}

TEST(EditSession, ABadEditIsRefusedAndChangesNothing) {
  const fs::path dir = test::scratch_dir();
  EditSession session({{CITYMORPH_SAMPLE}, Params{}, dir.string()});
  const std::string id = kept_sources(session.report())[0];
  session.add(edit("delete", id));
  const std::string file = test::read_file(session.edits_path());
  for (const std::string& bad : {std::string("{\"op\": \"delete\""), std::string("[1, 2]"), std::string("{\"op\": \"erase\"}"),
                                 edit("height", id, ", \"height\": \"tall\""),
                                 std::string("{\"op\": \"param\", \"name\": \"min-area\", \"value\": \"-1\"}"),
                                 std::string("{\"op\": \"param\", \"name\": \"simplify\", \"value\": \"magic\"}")})
    EXPECT_THROW(session.add(bad), SessionError) << bad;
  EXPECT_EQ(session.edits().size(), 1u);
  EXPECT_EQ(test::read_file(session.edits_path()), file);
}

TEST(EditSession, ASecondSessionOnTheSameEditsFileIsRefused) {
  const fs::path dir = test::scratch_dir();
  EditSession first({{CITYMORPH_SAMPLE}, Params{}, dir.string()});
  EXPECT_THROW(EditSession({{CITYMORPH_SAMPLE}, Params{}, dir.string()}), SessionError);
}

TEST(EditSession, ExportsStayInsideTheOutputFolder) {
  const fs::path dir = test::scratch_dir();
  EditSession session({{CITYMORPH_SAMPLE}, Params{}, (dir / "out").string()});
  for (const char* bad : {"../x.step", "/tmp/x.step", "a/../../x.step", "./x.step", "x.txt", "", "..\\x.step"})
    EXPECT_THROW(session.export_outputs({bad}), SessionError) << bad;
  EXPECT_THROW(session.export_outputs({}), SessionError);
  EXPECT_FALSE(fs::exists(dir / "x.step"));
  EXPECT_EQ(session.export_outputs({"a/b/model.geojson"}).size(), 1u);
  EXPECT_TRUE(fs::exists(dir / "out/a/b/model.geojson"));
}

TEST(EditSession, AnEditsFileOfOtherDataReportsWhatItCannotFindAndAppliesTheRest) {
  const fs::path dir = test::scratch_dir();
  const std::vector<std::string> ids = kept_sources(test::convert({CITYMORPH_SAMPLE}, Params{}).report);
  Edit gone{EditOp::remove, {"district:987654"}};
  Edit height{EditOp::set_height, {ids[0]}};
  height.height = 27;
  io::write_edits({gone, height}, (dir / "edits.json").string());
  Params p;
  p.edits = (dir / "edits.json").string();
  const test::Converted r = test::convert({CITYMORPH_SAMPLE}, p);
  ASSERT_EQ(r.report.edits.size(), 2u);
  EXPECT_EQ(r.report.edits[0].fate, EditFate::missing);
  EXPECT_EQ(r.report.edits[1].fate, EditFate::applied);
  std::size_t missing = 0;
  for (const Finding& f : r.report.findings) missing += f.code == Code::input_edit_source_missing;
  EXPECT_EQ(missing, 1u);
  EXPECT_EQ(r.report.source(ids[0]).heights[0].source, "edit");
  // The JSON report lists every edit with its fate.
  const test::CommandResult cli = test::run_citymorph("convert " + std::string(CITYMORPH_SAMPLE) + " --edits " + p.edits + " -o " +
                                                      (dir / "x.geojson").string() + " --report " +
                                                      (dir / "r.json").string());
  ASSERT_EQ(cli.exit_code, 0) << cli.output;
  const auto report = nlohmann::json::parse(test::read_file(dir / "r.json"));
  ASSERT_EQ(report["edits"].size(), 2u);
  EXPECT_EQ(report["edits"][0]["fate"], "missing");
  EXPECT_EQ(report["edits"][1]["op"], "height");
}

}  // namespace
}  // namespace citymorph
