// The CAD check stage of `citymorph validate FILE.step`: the solids read back (4xx) and their floors as a partition
// (3xx), the partition's findings reported as solids of the file.
#include "tools/pipeline/cad_check_stage.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "io/cad_writers.h"
#include "tests/support/pipeline_check.h"

namespace citymorph {
namespace {

struct Checked {
  CityModel model;
  Report report;
  StageRecord record;
};

Checked check(const std::string& path) {
  Checked c;
  CadCheckStage stage(path, 1.5, 1);
  EXPECT_EQ(stage.name(), "check " + path);
  EXPECT_EQ(stage.role(), StageRole::input);
  stage.run(c.model, c.report, c.record);
  return c;
}

TEST(CadCheckStage, TheSampleSolidsAreCountedWithTheirVolumeAndTheFrameOfTheHeader) {
  const auto dir = test::scratch_dir();
  Params p;
  p.simplify = "none";
  const std::string path = (dir / "sample.step").string();
  const test::Converted written = test::convert({CITYMORPH_SAMPLE}, p, {path});
  double volume = 0;
  for (const Building& b : written.model.buildings) volume += footprint_area(b.footprint) * b.height;
  const Checked c = check(path);
  EXPECT_EQ(c.record.counts.at("solids"), static_cast<double>(written.model.buildings.size()));
  EXPECT_NEAR(c.record.counts.at("volume_m3"), volume, 1e-6 * volume);
  EXPECT_TRUE(c.report.findings.empty()) << c.report.findings.front().message;
  EXPECT_EQ(c.report.frame.projected_crs, written.report.frame.projected_crs);
  EXPECT_NEAR(c.report.frame.origin_x, written.report.frame.origin_x, 1e-3);
  EXPECT_NEAR(c.report.frame.origin_y, written.report.frame.origin_y, 1e-3);
  EXPECT_TRUE(c.model.buildings.empty());  // the stage checks a file; the model stays as it was
}

TEST(CadCheckStage, ContactsBetweenSolidsAreFindingsThatNameTheFileAndTheSolids) {
  const auto dir = test::scratch_dir();
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 12), test::rect_building(2, 8, 0, 18, 10, 12),
                 test::rect_building(3, 30, 0, 40, 10, 12), test::rect_building(4, 40.5, 0, 50, 10, 12)};
  const std::string path = (dir / "contacts.step").string();
  io::write_cad(m, path);
  const Checked c = check(path);
  EXPECT_EQ(c.record.counts.at("solids"), 4);
  std::size_t overlaps = 0, gaps = 0;
  for (const Finding& f : c.report.findings) {
    if (static_cast<int>(f.code) / 100 != 3) continue;  // the solids' own contacts (4xx) are cad_reader's
    EXPECT_EQ(f.file, path);
    EXPECT_EQ(f.message.rfind(path + ": solids ", 0), 0u) << f.message;
    overlaps += f.code == Code::partition_overlap;
    gaps += f.code == Code::partition_narrow_gap;
  }
  EXPECT_EQ(overlaps, 1u);  // solids 1 and 2
  EXPECT_EQ(gaps, 1u);      // solids 3 and 4, 0.5 m apart
}

}  // namespace
}  // namespace citymorph
