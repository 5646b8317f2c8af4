// STEP and IGES read back with OpenCASCADE and checked: what `citymorph validate` does with CAD files.
#include "io/cad_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "core/geometry_stats.h"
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

// Contacts between solids: their floors read back equal the footprints written, so overlapping solids and a
// wall that does not conform (a T-joint) are found; `citymorph validate` names the solids.
TEST(CadReader, OverlappingAndNonConformingSolidsAreFlagged) {
  auto box = [](int id, double x0, double y0, double x1, double y1) {
    Ring r;
    for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) r.push_back(Point(x, y));
    return Building{id, {}, Footprint(r), 12.0};
  };
  CityModel m;
  m.buildings = {box(1, 0, 0, 10, 10), box(2, 8, 0, 18, 10), box(3, 0, 10, 5, 15)};  // 1-2 overlap; 3 on 1's wall
  const auto dir = test::scratch_dir();
  for (const char* name : {"bad.step", "bad.igs"}) {
    SCOPED_TRACE(name);
    const std::string path = (dir / name).string();
    write_cad(m, path);
    const CadCheck c = check_cad_file(path);
    ASSERT_EQ(c.floors.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(footprint_area(c.floors[i].footprint), footprint_area(m.buildings[i].footprint), 1e-9);
      EXPECT_NEAR(c.floors[i].height, 12.0, 1e-9);
    }
    const auto r = test::run_citymorph("validate " + path);
    EXPECT_EQ(r.exit_code, 5) << r.output;
    EXPECT_NE(r.output.find("solids 1 and 2 overlap"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("solids 1 and 3: a vertex lies on the other's edge"), std::string::npos) << r.output;
  }
}

// A 10 m and a 25 m building sharing a wall: with the wall split at 10 m (conforming) the solids meet face to face;
// with one face per wall (plain) the low one's roof corners lie in the tall one's wall and on its edge: code 406,
// and only that code.
TEST(CadReader, PlainWallsBetweenTwoHeightsDoNotMeetFaceToFace) {
  auto box = [](int id, double x0, double x1, double height) {
    Ring r;
    for (auto [x, y] : {std::pair{x0, 0.0}, {x1, 0.0}, {x1, 10.0}, {x0, 10.0}}) r.push_back(Point(x, y));
    return Building{id, {}, Footprint(r), height};
  };
  CityModel m;
  m.buildings = {box(1, 0, 10, 10), box(2, 10, 20, 25)};
  const auto dir = test::scratch_dir();
  for (Walls walls : {Walls::conforming, Walls::plain}) {
    for (const char* name : {"pair.step", "pair.igs"}) {
      SCOPED_TRACE(std::string(name) + (walls == Walls::plain ? " plain" : " conforming"));
      const std::string path = (dir / name).string();
      write_cad(m, path, StepSchema::ap214, walls);
      const CadCheck c = check_cad_file(path);
      std::vector<Code> codes;
      for (const Finding& f : c.findings) codes.push_back(f.code);
      if (walls == Walls::conforming) {
        EXPECT_TRUE(codes.empty());
        continue;
      }
      ASSERT_EQ(codes, std::vector<Code>{Code::solid_non_conforming});
      EXPECT_EQ(c.findings[0].buildings, (std::vector<int>{1, 2}));
      EXPECT_EQ(c.findings[0].measured, 2.0);  // the low roof's two corners on the shared wall
      const auto r = test::run_citymorph("validate " + path);
      EXPECT_EQ(r.exit_code, 5) << r.output;
      EXPECT_NE(r.output.find("406"), std::string::npos) << r.output;
    }
  }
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
