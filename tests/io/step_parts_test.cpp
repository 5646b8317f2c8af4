// STEP files cut into parts read apart (io/step_parts.h): the same check as the file read whole, and the layouts
// that cannot be cut are read whole.
#include "io/step_parts.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "core/geometry_stats.h"
#include "io/cad_reader.h"
#include "io/cad_writers.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/files.h"

namespace citymorph::io {
namespace {

// Four boxes in a row, the first two sharing a wall, one overlapping its neighbour: findings of every kind.
CityModel row_of_boxes() {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 12), test::rect_building(2, 10, 0, 20, 10, 25),
                 test::rect_building(3, 30, 0, 40, 10, 8), test::rect_building(4, 38, 0, 48, 10, 8)};
  return m;
}

void expect_same(const CadCheck& a, const CadCheck& b) {
  EXPECT_EQ(a.solids, b.solids);
  EXPECT_EQ(a.volume, b.volume);  // the same sum in the same order: the same bits
  ASSERT_EQ(a.findings.size(), b.findings.size());
  for (std::size_t i = 0; i < a.findings.size(); ++i) {
    EXPECT_EQ(a.findings[i].code, b.findings[i].code);
    EXPECT_EQ(a.findings[i].message, b.findings[i].message);
  }
  ASSERT_EQ(a.floors.size(), b.floors.size());
  for (std::size_t i = 0; i < a.floors.size(); ++i) {
    EXPECT_EQ(a.floors[i].id, b.floors[i].id);
    EXPECT_EQ(footprint_area(a.floors[i].footprint), footprint_area(b.floors[i].footprint));
    EXPECT_EQ(a.floors[i].height, b.floors[i].height);
  }
}

TEST(StepParts, OnePartPerSolidChecksTheSameAsTheWholeFile) {
  const auto dir = test::scratch_dir();
  const std::string path = (dir / "row.step").string();
  write_cad(row_of_boxes(), path, StepSchema::ap214, Walls::plain);
  const std::optional<StepParts> parts = split_step(path, 1);
  ASSERT_TRUE(parts);
  EXPECT_EQ(parts->solids, 4u);
  ASSERT_EQ(parts->parts.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(parts->parts[k].first_solid, k);
    EXPECT_EQ(parts->parts[k].solids, 1u);
    const std::string text = step_part_text(*parts, k);
    EXPECT_EQ(text.find("ISO-10303-21;"), 0u);
    EXPECT_NE(text.find("END-ISO-10303-21;"), std::string::npos);
  }
  const CadCheck whole = check_cad_file(path, 1, 0);
  EXPECT_EQ(whole.parts, 0u);
  EXPECT_FALSE(whole.findings.empty());  // the overlap and the plain wall between two heights
  for (unsigned threads : {1u, 2u}) {
    const CadCheck apart = check_cad_file(path, threads, 1);
    EXPECT_EQ(apart.parts, 4u);
    expect_same(whole, apart);
  }
  const CadCheck two = check_cad_file(path, 2, test::read_file(path).size() / 3);
  EXPECT_GT(two.parts, 1u);
  EXPECT_LT(two.parts, 4u);
  expect_same(whole, two);
}

TEST(StepParts, TheSampleReadInPartsIsTheSameAsWhole) {
  const auto dir = test::scratch_dir();
  Params p;
  p.simplify = "none";
  const std::string path = (dir / "s.step").string();
  test::convert({CITYMORPH_SAMPLE}, p, {path});
  const CadCheck whole = check_cad_file(path, 2, 0);
  const CadCheck apart = check_cad_file(path, 2, 4096);
  EXPECT_GT(apart.parts, 2u);
  EXPECT_GT(whole.solids, 10u);
  EXPECT_TRUE(whole.findings.empty());
  expect_same(whole, apart);
}

// Layouts read whole: something else refers to a solid (a style), a solid's entity is used outside the solids,
// two representations list solids, the text is not an exchange file.
TEST(StepParts, FilesThatCannotBeCutAreReadWhole) {
  const auto dir = test::scratch_dir();
  const std::string path = (dir / "row.step").string();
  write_cad(row_of_boxes(), path);
  const std::string text = test::read_file(path);
  ASSERT_TRUE(split_step(path, 1));
  const auto solid = text.find("=MANIFOLD_SOLID_BREP(");
  ASSERT_NE(solid, std::string::npos);
  const std::string solid_id = text.substr(text.rfind('#', solid), solid - text.rfind('#', solid));
  const auto point = text.find("=CARTESIAN_POINT(");
  const std::string point_id = text.substr(text.rfind('#', point), point - text.rfind('#', point));
  const auto end = text.find("ENDSEC;", text.find("DATA;"));
  auto with = [&](const std::string& records) {
    const std::string changed = (dir / "changed.step").string();
    std::ofstream(changed) << text.substr(0, end) << records << text.substr(end);
    return changed;
  };
  EXPECT_FALSE(split_step(with("#900001=STYLED_ITEM('',(),"+ solid_id + ");\n"), 1));
  EXPECT_FALSE(split_step(with("#900001=VERTEX_POINT(''," + point_id + ");\n"), 1));
  EXPECT_FALSE(split_step(with("#900001=SHAPE_REPRESENTATION('',(" + solid_id + "),#13);\n"), 1));
  EXPECT_FALSE(split_step(with("#900001=CARTESIAN_POINT('',(0.,0.,0.),#999999);\n"), 1));  // refers to nothing
  std::ofstream(dir / "junk.step") << "not a STEP file\n";
  EXPECT_FALSE(split_step((dir / "junk.step").string(), 1));
  // Read whole, the styled file still checks clean.
  const CadCheck styled = check_cad_file(with("#900001=STYLED_ITEM('',(),"+ solid_id + ");\n"), 2, 1);
  EXPECT_EQ(styled.parts, 0u);
  EXPECT_EQ(styled.solids, 4u);
}

// Strings and comments may hold anything, ";" and "#" too.
TEST(StepParts, StringsAndCommentsAreSkipped) {
  const auto dir = test::scratch_dir();
  const std::string path = (dir / "row.step").string();
  write_cad(row_of_boxes(), path);
  std::string text = test::read_file(path);
  const auto solid = text.find("MANIFOLD_SOLID_BREP('");
  ASSERT_NE(solid, std::string::npos);
  text.insert(solid + std::string("MANIFOLD_SOLID_BREP('").size(), "it''s #7; /* not a comment */ ");
  text.insert(text.find("DATA;") + 5, "\n/* a comment with #1; in it */\n");
  const auto representation = text.find("ADVANCED_BREP_SHAPE_REPRESENTATION('");  // a comment in the list it rewrites
  ASSERT_NE(representation, std::string::npos);
  text.insert(text.find("(#", representation) + 1, "/* #999999; */");
  std::ofstream(path) << text;
  const std::optional<StepParts> parts = split_step(path, 1);
  ASSERT_TRUE(parts);
  EXPECT_EQ(parts->parts.size(), 4u);
  expect_same(check_cad_file(path, 1, 0), check_cad_file(path, 2, 1));
}

}  // namespace
}  // namespace citymorph::io
