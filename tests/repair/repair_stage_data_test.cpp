// The repair on real data without simplification (--simplify none, the paper's T_gap of 1.5 m): every dataset in
// ../shared/data, raw boston among them, comes out a valid, conforming partition on the 1 mm grid, checked by the
// project's validator and by GEOS: 0 invalid, 0 overlapping pairs, 0 gaps narrower than T_gap, 0 T-joints, 0
// corner-only contacts, and every source accounted for. One test per dataset.
#include <gtest/gtest.h>

#include <cmath>

#include "repair/grid_round.h"
#include "tests/pipeline_check.h"

namespace citymorph::repair {
namespace {

bool on_grid(double v) { return std::nearbyint(v / kGrid) / 1000 == v; }

class RepairEveryRawDataset : public ::testing::TestWithParam<std::string> {};

TEST_P(RepairEveryRawDataset, ComesOutClean) {
  CITYMORPH_NEEDS_DATASET({GetParam()});
  const test::Converted r = test::convert_dataset(GetParam(), [](Params& p) { p.simplify = "none"; });
  double in_error = -1, rounds = -1;
  for (const StageRecord& s : r.report.stages)
    if (s.name == "repair") in_error = s.counts.at("buildings_in_error"), rounds = s.counts.at("rounds");
  std::printf("%s raw: %zu buildings, %.0f in an error before the repair (%.0f rounds), %zu after\n",
              GetParam().c_str(), r.read.buildings, in_error, rounds, r.model.buildings.size());
  EXPECT_GT(in_error, 0);  // there was something to repair
  test::expect_clean(r, GetParam());
  std::size_t off_grid = 0;
  for (const Building& b : r.model.buildings) {
    for (const Point& p : b.footprint.outer_boundary()) off_grid += !on_grid(p.x()) || !on_grid(p.y());
    for (const Ring& h : b.footprint.holes())
      for (const Point& p : h) off_grid += !on_grid(p.x()) || !on_grid(p.y());
  }
  EXPECT_EQ(off_grid, 0u);
}

INSTANTIATE_TEST_SUITE_P(RepairData, RepairEveryRawDataset, ::testing::ValuesIn(test::dataset_names()),
                         test::dataset_name);

}  // namespace
}  // namespace citymorph::repair
