// One repair between buildings (repair_buildings, the repair stage's step): snapping, noding, overlaps, corner
// contacts; the result validates clean.
#include "repair/repair_stage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "repair/validate/partition.h"
#include "repair/validate/validate_stage.h"
#include "tests/repair/repair_fixtures.h"
#include "tests/support/test_support.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

using test::Fixture;
using test::polygon;
using test::rect;

// Errors the validator still finds after repair.
std::vector<Code> errors_after_repair(Fixture& f, double tol = 1.5) {
  repair_buildings(f.model, f.report, tol);
  Report check;
  for (const SourceRecord& s : f.report.sources()) check.add_source(s.id, s.file, s.fid);
  validate_model(f.model, check, tol);
  std::vector<Code> out;
  for (const Finding& x : check.findings)
    if (x.severity == Severity::error) out.push_back(x.code);
  return out;
}

TEST(Snap, PartyWallGapBecomesASharedWall) {
  Fixture f;
  f.add(rect(0, 0, 6, 10), 9);
  f.add(rect(6.4, 0, 12, 10), 12);  // a 0.4 m gap
  EXPECT_TRUE(errors_after_repair(f).empty());
  const PairContact c = pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, 1.5);
  EXPECT_FALSE(c.overlap);
  EXPECT_NEAR(c.shared_length, 10.0, 1e-9);
}

TEST(Snap, CloseOverlapSnapsToTheMidpoint) {
  Fixture f;
  f.add(rect(0, 0, 10, 10), 20);
  f.add(rect(9.7, 0, 20, 10), 8);  // 0.3 m overlap: the corners snap to their midpoints
  EXPECT_TRUE(errors_after_repair(f).empty());
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 98.5, 1e-9);
  EXPECT_NEAR(footprint_area(f.model.buildings[1].footprint), 101.5, 1e-9);
}

TEST(Snap, OverlapGoesToTheTallerBuilding) {
  Fixture f;
  f.add(rect(0, 0, 10, 10), 20);
  f.add(rect(7, 2, 20, 8), 8);  // overlaps 3 m x 6 m, no vertex within T_gap of the other
  EXPECT_TRUE(errors_after_repair(f).empty());
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 100.0, 1e-9);  // the taller keeps its shape
  EXPECT_NEAR(footprint_area(f.model.buildings[1].footprint), 78.0 - 18.0, 1e-9);
  bool reported = false;
  for (const Finding& x : f.report.findings)
    reported |= x.code == Code::partition_overlap && x.measured && std::abs(*x.measured - 18.0) < 1e-9;
  EXPECT_TRUE(reported);
}

TEST(Snap, TJointsGetTheirVertexOnBothSides) {
  Fixture f;
  f.add(rect(0, 0, 30, 10), 10);
  f.add(rect(10, 10, 20, 20), 15);  // sits on the long wall
  EXPECT_TRUE(errors_after_repair(f).empty());
  EXPECT_EQ(f.model.buildings[0].footprint.outer_boundary().size(), 6u);  // two vertices inserted
}

TEST(Snap, CornerOnlyContactIsOpened) {
  Fixture f;
  f.add(rect(0, 0, 10, 10), 10);
  f.add(rect(10, 10, 20, 20), 25);
  EXPECT_TRUE(errors_after_repair(f).empty());
  const PairContact c = pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, 1.5);
  EXPECT_GE(c.distance, 1.5 - 1e-9);  // a gap of T_gap, cut from the lower building
  EXPECT_NEAR(footprint_area(f.model.buildings[1].footprint), 100.0, 1e-9);
}

// A pocket between two buildings that share a wall, pinched shut at A's corner (the pair of
// ValidatePartition.APointContactBesideASharedWallIsAPinch): the lower one is cut back from the point.
TEST(Snap, PinchBesideASharedWallIsOpened) {
  Fixture f;
  f.add(polygon({{0, 0}, {10, 0}, {10, 4}, {10, 10}, {0, 10}}), 10);
  f.add(polygon({{10, 0}, {20, 0}, {20, 20}, {10, 20}, {10, 10}, {14, 7}, {10, 4}}), 25);
  EXPECT_TRUE(errors_after_repair(f).empty());
  ASSERT_EQ(f.model.buildings.size(), 2u);
  const PairContact c = pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, 1.5);
  EXPECT_TRUE(c.pinches.empty());
  EXPECT_GT(c.shared_length, 0);  // the wall is still shared
  EXPECT_NEAR(footprint_area(f.model.buildings[1].footprint), 200.0 - 12.0, 1e-9);  // the taller unchanged
  EXPECT_LT(footprint_area(f.model.buildings[0].footprint), 100.0);
  bool reported = false;
  for (const Finding& x : f.report.findings) reported |= x.code == Code::partition_pinch;
  EXPECT_TRUE(reported);
}

// Perturbed rows of touching rectangles, replayable from the printed seed.
TEST(Snap, RandomPerturbedTerracesRepairClean) {
  const unsigned seed = citymorph::test::random_seed();
  SCOPED_TRACE("seed " + std::to_string(seed) + " (replay: CITYMORPH_SEED=" + std::to_string(seed) + ")");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> misfit(-0.4, 0.4), height(6, 30);
  int clean = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    Fixture f;
    for (int row = 0; row < 3; ++row)
      for (int i = 0; i < 6; ++i) {
        const double x0 = i * 8 + (i ? misfit(rng) : 0), x1 = (i + 1) * 8 + misfit(rng);
        const double y0 = row * 20 + misfit(rng) * 0.5, y1 = row * 20 + 12 + misfit(rng) * 0.5;
        f.add(rect(x0, y0, x1, y1), height(rng));
      }
    const std::vector<Code> left = errors_after_repair(f);
    if (left.empty()) ++clean;
    for (Code c : left) ADD_FAILURE() << "trial " << t << ": code " << static_cast<int>(c) << " remains";
  }
  EXPECT_EQ(clean, trials);
}

// The validation after the repair reuses the pair checks the repair's last round kept, and finds what a validation
// of its own finds: here a row of overlapping and nearly touching houses, repaired, plus a pair the repair cannot
// see (a narrow gap of 1 m made after it).
TEST(RepairStage, TheValidationAfterItFindsWithTheKeptChecksWhatItFindsAlone) {
  Fixture f;
  for (int k = 0; k < 6; ++k) f.add(rect(k * 9.7, 0, k * 9.7 + 10, 10 + k % 2), 10 + 3 * k);
  f.add(rect(0, 20, 10, 30), 10);
  const auto checks = std::make_shared<PairChecks>();
  RepairStage repair(1.5, 2, checks);
  StageRecord record;
  repair.run(f.model, f.report, record);
  f.model.buildings.push_back(Building{100, {}, rect(11, 20, 20, 30), 10});
  auto messages = [&](std::shared_ptr<PairChecks> with) {
    Report report;
    StageRecord r;
    ValidateStage(1.5, 1, with).run(f.model, report, r);
    std::vector<std::string> out;
    for (const Finding& x : report.findings) out.push_back(x.message);
    return out;
  };
  const std::vector<std::string> alone = messages(nullptr);
  ASSERT_EQ(alone.size(), 1u);  // the gap made after the repair
  EXPECT_NE(alone[0].find("closer than T_gap"), std::string::npos);
  EXPECT_EQ(messages(checks), alone);
  EXPECT_EQ(messages(checks), alone);  // the stage emptied the checks: this one checks everything again
}

// A low house A and a taller B share a 20 m wall; a tower C comes within T_gap of the wall's end, so the repair
// cuts both back from it and each cut ends on the shared wall with a vertex of its own, off the wall and off the
// other's by rounding. Turned by any angle, the two still share the wall afterwards and A loses nothing: before,
// they were found touching at the wall's far end only, and A lost a 1.5 m strip along the whole wall (up to 30 m2)
// in 77 of these 270 cases.
TEST(RepairStage, CutsEndingOnASharedWallKeepItShared) {
  int cases = 0, kept = 0;
  for (const double y0 : {10.6, 11.0, 11.5})
    for (const double gap : {0.5, 0.8})
      for (int degrees = 1; degrees < 90; degrees += 2) {
        const double t = degrees * M_PI / 180, c = std::cos(t), s = std::sin(t);
        auto at = [&](double x, double y) { return Point(1000 + c * x - s * y, 2000 + s * x + c * y); };
        Fixture f;
        f.add(polygon({at(0, 0), at(20, 0), at(20, 10), at(0, 10)}), 8);
        f.add(polygon({at(0, 10), at(20, 10), at(20, 20), at(0, 20)}), 18);
        f.add(polygon({at(20 + gap, y0), at(30, y0), at(30, 22), at(22 + gap, 22)}), 25);
        RepairStage stage(1.5, 1);
        StageRecord record;
        stage.run(f.model, f.report, record);
        const std::string where = std::to_string(degrees) + " degrees, C at " + std::to_string(y0) + " m, gap " +
                                  std::to_string(gap) + " m";
        Report check;
        for (const SourceRecord& r : f.report.sources()) check.add_source(r.id, r.file, r.fid);
        validate_model(f.model, check, 1.5);
        std::size_t errors = 0;
        for (const Finding& x : check.findings) errors += x.severity == Severity::error;
        EXPECT_EQ(errors, 0u) << where;
        const Building* a = nullptr;
        const Building* b = nullptr;
        for (const Building& x : f.model.buildings) {
          if (x.id == 1) a = &x;
          if (x.id == 2) b = &x;
        }
        ASSERT_TRUE(a && b) << where;
        const double area = footprint_area(a->footprint);
        const double shared = pair_contact(a->footprint, b->footprint, 1.5).shared_length;
        EXPECT_GT(area, 199.9) << where;  // the snapping may move its corner towards C
        EXPECT_GT(shared, 18.0) << where;
        ++cases;
        kept += area > 199.9 && shared > 18.0;
      }
  EXPECT_EQ(kept, cases);
}

}  // namespace
}  // namespace citymorph::repair
