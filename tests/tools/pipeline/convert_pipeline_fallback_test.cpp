// A part of the work that fails falls back and the rest of the run goes on (issue 15): a cluster of the raster
// stage keeps its footprints from before the stage, a group of the repair and a building whose solid cannot be made
// are rejected. The failures are injected (core/fault_injection.h) into the sample's conversion to STEP, which must
// still be written, read back clean, and account for every source.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/fault_injection.h"
#include "io/cad_reader.h"
#include "tests/support/pipeline_check.h"

namespace citymorph {
namespace {

using fault_injection::Site;

// Arms one site for one building for the test's duration.
struct Armed {
  Armed(Site site, int building) { fault_injection::arm_for_tests(site, building); }
  ~Armed() { fault_injection::disarm_for_tests(); }
};

std::vector<const Finding*> with_code(const Report& r, Code code) {
  std::vector<const Finding*> out;
  for (const Finding& f : r.findings)
    if (f.code == code) out.push_back(&f);
  return out;
}

const Building* building(const CityModel& m, int id) {
  for (const Building& b : m.buildings)
    if (b.id == id) return &b;
  return nullptr;
}

// The sample to STEP with the fault armed; the STEP must be written and read back clean.
test::Converted convert_with_step(const std::string& step) {
  test::Converted r = test::convert({CITYMORPH_SAMPLE}, Params{}, {step});
  EXPECT_TRUE(r.report.outputs.at(0).written) << r.report.outputs.at(0).note;
  const io::CadCheck cad = io::check_cad_file(step);
  EXPECT_EQ(cad.solids, r.model.buildings.size());
  for (const Finding& f : cad.findings) EXPECT_NE(f.severity, Severity::error) << f.message;
  test::expect_clean(r, "sample");
  return r;
}

TEST(Fallback, AClusterThatCannotBeSimplifiedKeepsItsFootprints) {
  const test::Converted clean = test::convert({CITYMORPH_SAMPLE}, Params{});
  // A building the raster merged with a neighbour: its cluster has several buildings.
  const auto merged = std::find_if(clean.model.buildings.begin(), clean.model.buildings.end(),
                                   [](const Building& b) { return b.sources.size() > 1; });
  ASSERT_NE(merged, clean.model.buildings.end());
  const Armed armed(Site::simplify_cluster, merged->id);
  const test::Converted r = convert_with_step((test::scratch_dir() / "a.step").string());

  const auto fell_back = with_code(r.report, Code::simplify_fallback);
  ASSERT_EQ(fell_back.size(), 1u);
  EXPECT_EQ(fell_back[0]->severity, Severity::warning);
  EXPECT_NE(fell_back[0]->message.find("injected fault"), std::string::npos) << fell_back[0]->message;
  const std::vector<int>& ids = fell_back[0]->buildings;
  EXPECT_NE(std::find(ids.begin(), ids.end(), merged->id), ids.end());
  EXPECT_GE(ids.size(), 2u);
  // Nothing of that cluster was merged: each of its buildings is still there, under its own id.
  for (int id : ids) {
    const Building* b = building(r.model, id);
    ASSERT_NE(b, nullptr) << id;
    EXPECT_EQ(b->sources.size(), 1u) << id;
  }
  // The other clusters were simplified as before.
  EXPECT_EQ(r.model.buildings.size(), clean.model.buildings.size() - 1 + ids.size());
  for (const StageRecord& s : r.report.stages)
    if (s.name == "simplify") {
      EXPECT_EQ(s.counts.at("clusters_fallen_back"), 1);
    }
}

TEST(Fallback, AGroupThatCannotBeRepairedIsRejectedAndTheRestRepaired) {
  Params p;
  p.simplify = "none";  // the sample's own degenerate contacts reach the repair
  const test::Converted clean = test::convert({CITYMORPH_SAMPLE}, p);
  int in_error = 0;  // a building the repair stage works on: one of a partition error in the sample as read
  for (const Finding& f : clean.report.findings)
    if (f.code == Code::partition_overlap && !f.buildings.empty()) in_error = f.buildings.front();
  ASSERT_GT(in_error, 0);
  const Armed armed(Site::repair_group, in_error);
  const std::string step = (test::scratch_dir() / "a.step").string();
  test::Converted r = test::convert({CITYMORPH_SAMPLE}, p, {step});
  EXPECT_TRUE(r.report.outputs.at(0).written) << r.report.outputs.at(0).note;
  test::expect_clean(r, "sample");

  const auto rejected = with_code(r.report, Code::repair_fallback);
  ASSERT_EQ(rejected.size(), 1u);
  const std::vector<int>& ids = rejected[0]->buildings;
  EXPECT_NE(std::find(ids.begin(), ids.end(), in_error), ids.end());
  for (int id : ids) EXPECT_EQ(building(r.model, id), nullptr) << id;
  for (const std::string& s : rejected[0]->sources) {
    EXPECT_EQ(r.report.source(s).overall(), FateKind::rejected) << s;
    EXPECT_EQ(r.report.source(s).parts.front().rule, "repair_fallback") << s;
  }
  EXPECT_GT(r.model.buildings.size(), 0u);
  EXPECT_EQ(io::check_cad_file(step).solids, r.model.buildings.size());
}

TEST(Fallback, ABuildingWhoseSolidCannotBeMadeIsRejectedAndTheRestWritten) {
  const test::Converted clean = test::convert({CITYMORPH_SAMPLE}, Params{});
  const int victim = clean.model.buildings.at(clean.model.buildings.size() / 2).id;
  const Armed armed(Site::solid, victim);
  const test::Converted r = convert_with_step((test::scratch_dir() / "a.step").string());

  const auto rejected = with_code(r.report, Code::solid_fallback);
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0]->buildings, std::vector<int>{victim});
  EXPECT_EQ(building(r.model, victim), nullptr);
  EXPECT_EQ(r.model.buildings.size(), clean.model.buildings.size() - 1);
  for (const std::string& s : rejected[0]->sources) EXPECT_EQ(r.report.source(s).overall(), FateKind::rejected) << s;
}

TEST(FaultInjection, OnlyTheArmedSiteAndBuildingFail) {
  const std::vector<int> ids{3, 7};
  EXPECT_NO_THROW(fault_injection::check(Site::solid, ids));
  {
    const Armed armed(Site::solid, 7);
    EXPECT_THROW(fault_injection::check(Site::solid, ids), std::runtime_error);
    EXPECT_NO_THROW(fault_injection::check(Site::repair_group, ids));
    EXPECT_NO_THROW(fault_injection::check(Site::solid, std::vector<int>{3}));
  }
  EXPECT_NO_THROW(fault_injection::check(Site::solid, ids));
}

}  // namespace
}  // namespace citymorph
