// Written CAD files read back with OpenCASCADE: one valid closed solid per building, volumes right.
#include "io/cad_writers.h"

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>

#include <array>
#include <fstream>
#include <map>
#include <iterator>
#include <sstream>

#include "core/geometry_stats.h"
#include "io/cad_shape.h"
#include "io/frame.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/files.h"

namespace citymorph::io {
namespace {

struct ReadBack {
  int solids = 0, invalid = 0, open_shells = 0;
  std::vector<double> volumes;
};

ReadBack read_back(const std::string& path) {
  ReadBack r;
  const TopoDS_Shape shape = read_cad_shape(path);
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) {
    ++r.solids;
    const TopoDS_Solid& solid = TopoDS::Solid(ex.Current());
    if (!BRepCheck_Analyzer(solid).IsValid()) ++r.invalid;
    for (TopExp_Explorer sh(solid, TopAbs_SHELL); sh.More(); sh.Next())
      if (!BRep_Tool::IsClosed(sh.Current())) ++r.open_shells;
    GProp_GProps props;
    BRepGProp::VolumeProperties(solid, props);
    r.volumes.push_back(props.Mass());
  }
  return r;
}

using test::repaired_sample;

TEST(CadWriters, StepAndIgesReadBackAsValidClosedSolidsWithTheRightVolumes) {
  const CityModel m = repaired_sample();
  const auto dir = test::scratch_dir();
  for (const char* name : {"city.step", "city203.stp", "city.igs"}) {
    const std::string path = (dir / name).string();
    write_cad(m, path, std::string(name) == "city203.stp" ? StepSchema::ap203 : StepSchema::ap214);
    const ReadBack r = read_back(path);
    ASSERT_EQ(r.solids, static_cast<int>(m.buildings.size())) << path;
    EXPECT_EQ(r.invalid, 0);
    EXPECT_EQ(r.open_shells, 0);
    for (std::size_t i = 0; i < m.buildings.size(); ++i) {
      const double expected = footprint_area(m.buildings[i].footprint) * m.buildings[i].height;
      EXPECT_NEAR(r.volumes[i], expected, 1e-6 * expected) << path << ": building " << m.buildings[i].id;
    }
  }
  // Deterministic: the same model gives the same bytes (the file's name is in its header: same path).
  const std::string first = test::read_file((dir / "city.step").string());
  write_cad(m, (dir / "city.step").string());
  EXPECT_TRUE(test::read_file((dir / "city.step").string()) == first);
}

// STEP's file description, IGES's start section and OBJ's comments say where the coordinates are (frame_notes), and
// the files still read back whole: a CRS name with an apostrophe, a backslash and a letter outside ASCII, notes
// longer than an IGES line.
TEST(CadWriters, StepIgesAndObjSayWhereTheirCoordinatesAre) {
  CityModel m = repaired_sample();
  m.frame.source_crs_name = m.frame.projected_crs = "Bob's \\ grid \xc3\xa9";
  m.frame.origin_x = 329543.25;
  m.frame.origin_y = 4690819.125;
  const auto dir = test::scratch_dir();
  const std::string offset = "local + origin offset (329543.25, 4690819.125)";
  for (const char* name : {"city.step", "city.igs", "city.obj"}) {
    const std::string path = (dir / name).string();
    write_cad(m, path);
    const std::string text = test::read_file(path);
    if (std::string(name) == "city.step") {
      EXPECT_NE(text.find(offset + "'"), std::string::npos);
      EXPECT_NE(text.find("'projected CRS: Bob''s \\\\ grid ?\?'"), std::string::npos);
    } else if (std::string(name) == "city.igs") {
      std::string start;  // the start section's text, its lines joined
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) {
        ASSERT_EQ(line.size(), 80u) << line;
        if (line[72] != 'S') continue;
        std::string t = line.substr(0, 72);
        t.erase(t.find_last_not_of(' ') + 1);
        t.erase(0, t.find_first_not_of(' '));  // a note's continuation lines are indented
        start += t + " ";
      }
      EXPECT_NE(start.find(offset), std::string::npos) << start;
      EXPECT_NE(start.find("projected CRS: Bob's \\ grid ??"), std::string::npos) << start;
    } else {
      EXPECT_NE(text.find("\n# projected CRS coordinates = " + offset + "\n"), std::string::npos);
      continue;
    }
    EXPECT_EQ(read_cad_notes(path), frame_notes(m.frame)) << path;
    const ReadBack r = read_back(path);
    EXPECT_EQ(r.solids, static_cast<int>(m.buildings.size())) << path;
    EXPECT_EQ(r.invalid, 0) << path;
  }
}

// A file name longer than an IGES line, and one outside ASCII: every line still 80 columns, the file read back whole.
TEST(CadWriters, IgesLinesStayEightyColumnsWhateverTheFileName) {
  const CityModel m = repaired_sample();
  const auto dir = test::scratch_dir();
  for (const std::string& stem : {std::string(100, 'a'), std::string("d\xc3\xa9j\xc3\xa0 vu")}) {
    const std::string path = (dir / (stem + ".igs")).string();
    write_cad(m, path);
    std::istringstream lines(test::read_file(path));
    for (std::string line; std::getline(lines, line);) ASSERT_EQ(line.size(), 80u) << line;
    EXPECT_EQ(read_back(path).solids, static_cast<int>(m.buildings.size())) << path;
  }
}

// Every solid of an ASCII STL: closed (each directed edge once, its reverse once) and oriented outwards
// (positive volume equal to area x height).
TEST(CadWriters, StlSolidsAreClosedAndOrientedOutwards) {
  const CityModel m = repaired_sample();
  const std::string path = (test::scratch_dir() / "city.stl").string();
  write_cad(m, path);
  std::ifstream in(path);
  std::string word;
  std::size_t solid = 0;
  std::map<std::pair<std::string, std::string>, int> directed;
  std::vector<std::array<double, 3>> tri;
  std::vector<std::string> keys;
  double volume = 0;
  auto finish_solid = [&]() {
    for (const auto& [edge, n] : directed) {
      EXPECT_EQ(n, 1) << "solid " << solid;
      const auto back = directed.find({edge.second, edge.first});
      EXPECT_TRUE(back != directed.end() && back->second == 1) << "solid " << solid << ": open edge";
    }
    const Building& b = m.buildings.at(solid);
    const double expected = footprint_area(b.footprint) * b.height;
    EXPECT_NEAR(volume, expected, 1e-6 * expected) << "solid " << solid;
    directed.clear();
    volume = 0;
    ++solid;
  };
  while (in >> word) {
    if (word == "vertex") {
      std::array<double, 3> v;
      std::string text[3];
      in >> text[0] >> text[1] >> text[2];
      for (int k = 0; k < 3; ++k) v[k] = std::stod(text[k]);
      tri.push_back(v);
      keys.push_back(text[0] + " " + text[1] + " " + text[2]);
      if (tri.size() == 3) {
        for (int k = 0; k < 3; ++k) ++directed[{keys[k], keys[(k + 1) % 3]}];
        const auto &a = tri[0], &b = tri[1], &c = tri[2];
        volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                   a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
        tri.clear();
        keys.clear();
      }
    } else if (word == "endsolid") {
      finish_solid();
    }
  }
  EXPECT_EQ(solid, m.buildings.size());
}

}  // namespace
}  // namespace citymorph::io

namespace citymorph::io {
namespace {

// nyc-osm through the whole convert pipeline (paper parameters), with or without the raster stage, writing `outputs`.
test::Converted nyc_pipeline(const std::string& simplify, const std::vector<std::string>& outputs,
                             const std::string& solids = "building") {
  return test::convert_dataset(
      "nyc-osm-valhalla",
      [&](Params& p) {
        p.simplify = simplify;
        p.solids = solids;
      },
      outputs);
}

// labels: slow
TEST(CadWriters, NycOsmFullPipelineReadsBackAndShrinksTheIges) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const auto dir = test::scratch_dir();
  const std::string raw_igs = (dir / "raw.igs").string(), igs = (dir / "nyc.igs").string(),
                    step = (dir / "nyc.step").string();
  const CityModel raw = nyc_pipeline("none", {raw_igs}).model, simplified = nyc_pipeline("raster", {igs, step}).model;
  for (const std::string& path : {igs, step}) {
    const ReadBack r = read_back(path);
    ASSERT_EQ(r.solids, static_cast<int>(simplified.buildings.size())) << path;
    EXPECT_EQ(r.invalid, 0) << path;
    EXPECT_EQ(r.open_shells, 0) << path;
    for (std::size_t i = 0; i < simplified.buildings.size(); ++i) {
      const Building& b = simplified.buildings[i];
      const double expected = footprint_area(b.footprint) * b.height;
      EXPECT_NEAR(r.volumes[i], expected, 1e-6 * expected) << path << ": building " << b.id;
    }
  }
  const auto raw_size = std::filesystem::file_size(raw_igs);
  const auto size = std::filesystem::file_size(igs);
  std::printf("nyc-osm IGES: %ju kB unsimplified (%zu solids), %ju kB simplified (%zu solids)\n",
              static_cast<std::uintmax_t>(raw_size / 1024), raw.buildings.size(),
              static_cast<std::uintmax_t>(size / 1024), simplified.buildings.size());
  EXPECT_LT(size, raw_size);
}

// --solids group: one solid per group of buildings sharing walls, each holding exactly its buildings' prisms.
// labels: slow
TEST(CadWriters, NycOsmWallGroupsReadBackAsOneValidSolidEach) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const auto dir = test::scratch_dir();
  const std::string igs = (dir / "nyc.igs").string(), step = (dir / "nyc.step").string();
  const test::Converted c = nyc_pipeline("raster", {igs, step}, "group");
  const CityModel& m = c.model;
  std::vector<double> expected;  // per solid, in the order written
  std::size_t grouped = 0;
  for (const SolidUnit& unit : m.solids) {
    double v = 0;
    for (std::size_t i : unit.buildings) {
      const double prism = footprint_area(m.buildings[i].footprint) * m.buildings[i].height;
      if (unit.grouped) v += prism; else expected.push_back(prism);
    }
    if (unit.grouped) expected.push_back(v), ++grouped;
  }
  ASSERT_GT(grouped, 0u);
  for (const std::string& path : {igs, step}) {
    const ReadBack r = read_back(path);
    ASSERT_EQ(r.solids, static_cast<int>(expected.size())) << path;
    EXPECT_EQ(r.invalid, 0) << path;
    EXPECT_EQ(r.open_shells, 0) << path;
    for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(r.volumes[i], expected[i], 1e-6 * expected[i]) << path;
  }
  std::size_t split = 0;
  for (const Finding& f : c.report.findings) split += f.code == Code::solid_group_split;
  std::printf("nyc-osm: %zu buildings as %zu solids (%zu wall groups, %zu groups written per building)\n",
              m.buildings.size(), expected.size(), grouped, split);
}

}  // namespace
}  // namespace citymorph::io

namespace citymorph::io {
namespace {

// Past IGES's line limit the writer refuses, naming the limit, and leaves no file; under it the file is whole.
// The limit is lowered for the test so that the model over it is small.
TEST(CadWriters, AnIgesOverItsLineLimitIsRefusedAndNotLeftBehind) {
  const CityModel m = test::repaired_sample();
  const std::filesystem::path dir = test::scratch_dir();
  const std::string igs = (dir / "over.igs").string();
  set_iges_line_limit_for_tests(200);
  try {
    write_cad(m, igs);
    ADD_FAILURE() << "not refused";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("more than its limit of 200"), std::string::npos) << msg;
    EXPECT_NE(msg.find("write STEP"), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(igs));
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "the parameter data's temporary file is left";
  set_iges_line_limit_for_tests(0);
  write_cad(m, igs);
  EXPECT_EQ(read_back(igs).solids, static_cast<int>(m.buildings.size()));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
}

}  // namespace
}  // namespace citymorph::io
