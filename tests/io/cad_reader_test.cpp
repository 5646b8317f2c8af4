// STEP and IGES read back with OpenCASCADE and checked: what `citymorph validate` does with CAD files.
#include "io/cad_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "io/cad_writers.h"
#include "io/ogr_reader.h"
#include "repair/sanitize.h"
#include "repair/snap.h"
#include "tests/test_support.h"

namespace citymorph::io {
namespace {

bool has(const CadCheck& c, Code code) {
  for (const Finding& f : c.findings)
    if (f.code == code) return true;
  return false;
}

TEST(CadReader, WrittenSampleSolidsAreClean) {
  Report report;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, report.params, report);
  repair::sanitize(m, report);
  repair::snap_buildings(m, report, 1.5);
  const auto dir = test::scratch_dir();
  for (const char* name : {"s.step", "s.igs"}) {
    const std::string path = (dir / name).string();
    write_cad(m, path);
    const CadCheck c = check_cad_file(path);
    EXPECT_EQ(c.solids, m.buildings.size()) << name;
    EXPECT_TRUE(c.findings.empty()) << name << ": " << c.findings.front().message;
    EXPECT_GT(c.volume, 0);
  }
  const auto r = test::run_citymorph("validate " + (dir / "s.step").string() + " " + (dir / "s.igs").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("VALID"), std::string::npos);
}

TEST(CadReader, OpenShellIsFlagged) {
  CityModel m;
  Ring ring;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 8.0}, {0.0, 8.0}}) ring.push_back(Point(x, y));
  m.buildings.push_back(Building{1, {}, Footprint(ring), 12.0});
  const auto dir = test::scratch_dir();
  const std::string path = (dir / "box.step").string();
  write_cad(m, path);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Drop the shell's first face: the box loses a side.
  const auto shell = text.find("CLOSED_SHELL('',(");
  ASSERT_NE(shell, std::string::npos);
  const auto first = shell + std::string("CLOSED_SHELL('',(").size();
  text.erase(first, text.find(',', first) - first + 1);
  std::ofstream(path) << text;
  const CadCheck c = check_cad_file(path);
  ASSERT_EQ(c.solids, 1u);
  EXPECT_TRUE(has(c, Code::solid_not_closed) || has(c, Code::solid_non_manifold_edge));
  const auto r = test::run_citymorph("validate " + path);
  EXPECT_EQ(r.exit_code, 5) << r.output;
}

TEST(CadReader, UnreadableFileNamesIt) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "junk.igs") << "not an IGES file\n";
  try {
    const CadCheck c = check_cad_file((dir / "junk.igs").string());
    EXPECT_TRUE(has(c, Code::input_unreadable));  // OpenCASCADE may read it as empty
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.igs"), std::string::npos);
  }
}

}  // namespace
}  // namespace citymorph::io
