// STEP and IGES read back with OpenCASCADE and checked: what `citymorph validate` does with CAD files.
#include "io/cad_reader.h"

#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Builder.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shell.hxx>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>

#include "core/geometry_stats.h"
#include "io/cad_shape.h"
#include "io/cad_writers.h"
#include "repair/validate/solid.h"
#include "tests/support/pipeline_check.h"

using namespace citymorph::validate;

namespace citymorph::io {
namespace {

bool has(const CadCheck& c, Code code) {
  for (const Finding& f : c.findings)
    if (f.code == code) return true;
  return false;
}

TEST(CadReader, WrittenSampleSolidsAreClean) {
  const auto dir = test::scratch_dir();
  Params p;
  p.simplify = "none";
  const CityModel m = test::convert({CITYMORPH_SAMPLE}, p, {(dir / "s.step").string(), (dir / "s.igs").string()}).model;
  for (const char* name : {"s.step", "s.igs"}) {
    const std::string path = (dir / name).string();
    const CadCheck c = check_cad_file(path);
    EXPECT_EQ(c.solids, m.buildings.size()) << name;
    EXPECT_TRUE(c.findings.empty()) << name << ": " << c.findings.front().message;
    EXPECT_GT(c.volume, 0);
  }
  const auto r = test::run_citymorph("validate " + (dir / "s.step").string() + " " + (dir / "s.igs").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\nVALID\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("INVALID"), std::string::npos) << r.output;
}

// Contacts between solids: their floors read back equal the footprints written, so overlapping solids and a
// wall that does not conform (a T-joint) are found; `citymorph validate` names the solids.
TEST(CadReader, OverlappingAndNonConformingSolidsAreFlagged) {
  auto box = [](int id, double x0, double y0, double x1, double y1) { return test::rect_building(id, x0, y0, x1, y1, 12); };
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
  auto box = [](int id, double x0, double x1, double height) { return test::rect_building(id, x0, 0, x1, 10, height); };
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

// The STEP file of one 10 x 8 x 12 m box as citymorph writes it, its text changed by `edit`; returns its path.
std::string edited_box(const std::function<void(std::string&)>& edit) {
  CityModel m;
  m.buildings.push_back(test::rect_building(1, 0, 0, 10, 8, 12));
  const auto dir = test::scratch_dir();
  const std::string path = (dir / "edited.step").string();
  write_cad(m, path);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  edit(text);
  std::ofstream(path) << text;
  return path;
}
CadCheck check_edited_box(const std::function<void(std::string&)>& edit) { return check_cad_file(edited_box(edit)); }

TEST(CadReader, OpenShellIsFlagged) {
  const std::string path = edited_box([](std::string& text) {  // drop the shell's first face: the box loses a side
    const auto shell = text.find("CLOSED_SHELL('',(");
    ASSERT_NE(shell, std::string::npos);
    const auto first = shell + std::string("CLOSED_SHELL('',(").size();
    text.erase(first, text.find(',', first) - first + 1);
  });
  const CadCheck c = check_cad_file(path);
  ASSERT_EQ(c.solids, 1u);
  EXPECT_TRUE(has(c, Code::solid_not_closed) || has(c, Code::solid_non_manifold_edge));
  const auto r = test::run_citymorph("validate " + path);
  EXPECT_EQ(r.exit_code, 5) << r.output;
}

// STEP is read without OpenCASCADE's shape healing, which would turn a face the right way round or move a vertex
// back onto its face before the check sees them.
TEST(CadReader, AStepFaceTurnedTheWrongWayIsFlaggedNotHealed) {
  EXPECT_TRUE(check_edited_box([](std::string&) {}).findings.empty());
  const CadCheck c = check_edited_box([](std::string& text) {
    const auto face = text.find("ADVANCED_FACE(");
    ASSERT_NE(face, std::string::npos);
    const auto sense = text.find(".T.);", face);  // the face's same_sense flag
    ASSERT_NE(sense, std::string::npos);
    text.replace(sense, 3, ".F.");
  });
  EXPECT_TRUE(has(c, Code::solid_invalid)) << (c.findings.empty() ? "no findings" : c.findings.front().message);
}

// A corner 0.5 m off its faces: the reader widens the vertex's tolerance to make it meet them, a gap (407).
TEST(CadReader, AStepCornerMovedOffItsFacesIsAGap407) {
  const CadCheck c = check_edited_box([](std::string& text) {
    const std::string corner = "CARTESIAN_POINT('',(0.,0.,12.))";
    const auto at = text.find(corner);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, corner.size(), "CARTESIAN_POINT('',(0.,0.,12.5))");  // a roof corner 0.5 m up
  });
  EXPECT_TRUE(has(c, Code::solid_gap)) << (c.findings.empty() ? "no findings" : c.findings.front().message);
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

namespace citymorph::io {
namespace {

std::vector<Code> codes_of(const std::vector<Finding>& findings) {
  std::vector<Code> out;
  for (const Finding& f : findings) out.push_back(f.code);
  return out;
}

// OpenCASCADE's IGES reader heals on reading (reversed faces, a face off its plane, vertices off their edges all came
// back valid in our trials; STEP is read without healing, tests above), so the solid checks themselves are tested on
// solids made in memory.

// Code 404: a box turned inside out (every face reversed) has a negative volume.
TEST(CadReader, ASolidWhoseFacesPointInwardsIsInsideOut404) {
  const TopoDS_Solid box = BRepPrimAPI_MakeBox(10, 8, 12).Solid();
  EXPECT_TRUE(check_solid(box, "box", 1).findings.empty());
  const SolidCheck c = check_solid(TopoDS::Solid(box.Reversed()), "box", 1);
  EXPECT_EQ(codes_of(c.findings), std::vector<Code>{Code::solid_inside_out});
  EXPECT_NEAR(c.volume, -960, 1e-9);
  EXPECT_NE(c.findings.at(0).message.find("solid 1: negative volume"), std::string::npos);
}

// Code 401: a solid whose only shell lost a face: BRepCheck_Analyzer rejects it (and the shell is open, and the
// edges around the hole have one face each).
TEST(CadReader, ASolidWithAFaceMissingIsInvalid401) {
  const TopoDS_Solid box = BRepPrimAPI_MakeBox(10, 8, 12).Solid();
  BRep_Builder builder;
  TopoDS_Shell shell;
  builder.MakeShell(shell);
  int faces = 0;
  for (TopExp_Explorer ex(box, TopAbs_FACE); ex.More(); ex.Next())
    if (faces++ > 0) builder.Add(shell, ex.Current());  // all but the first
  TopoDS_Solid solid;
  builder.MakeSolid(solid);
  builder.Add(solid, shell);
  const std::vector<Code> codes = codes_of(check_solid(solid, "box", 3).findings);
  EXPECT_EQ(codes, (std::vector<Code>{Code::solid_invalid, Code::solid_not_closed, Code::solid_non_manifold_edge}));
}

}  // namespace
}  // namespace citymorph::io
