// The fluid volume as the tool writes it (--body fluid), judged by the real readers: OpenCASCADE reads one valid
// closed solid whose volume is the domain's less the buildings'; `citymorph validate` finds it clean; gmsh meshes the
// script written beside it in 3D, every physical group holding surfaces, the buildings' as many as the solid has.
#include "io/cfd/gmsh_script.h"

#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <sstream>
#include <regex>

#include "io/cad_reader.h"
#include "tests/support/pipeline_check.h"

using namespace citymorph::io;

namespace citymorph::cfd {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd) { return test::run_shell(cmd).output; }

// The fluid of a dataset or the sample written as STEP and IGES, read back: one valid closed solid of the right
// volume, and clean for `citymorph validate`. Returns the conversion.
test::Converted expect_fluid_reads_back(const std::vector<std::string>& inputs, Params p, const fs::path& dir,
                                        bool force = false) {
  p.body = "fluid";
  const std::string step = (dir / "fluid.step").string(), igs = (dir / "fluid.igs").string();
  const test::Converted c = test::convert(inputs, p, {step, igs}, force);
  double fluid = 0;
  for (const StageRecord& s : c.report.stages)
    if (s.name == "write " + step) fluid = s.counts.at("fluid_volume");
  EXPECT_GT(fluid, 0);
  for (const std::string& path : {step, igs}) {
    SCOPED_TRACE(path);
    const CadCheck check = check_cad_file(path);
    EXPECT_EQ(check.solids, 1u);
    for (const Finding& f : check.findings) ADD_FAILURE() << f.message;
    EXPECT_NEAR(check.volume, fluid, 1e-6 * fluid);
  }
  const auto v = test::run_citymorph("validate " + step + " " + igs);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_TRUE(fs::exists(dir / "fluid.geo"));
  return c;
}

const std::regex groups_line(
    R"(citymorph physical groups: inlet (\d+) outlet (\d+) sides (\d+) top (\d+) ground (\d+) buildings (\d+))");

// The fluid of a wind-rose study's round domain (12 sectors of 6 facets): one valid solid for OpenCASCADE, of the
// prism's volume less the buildings'; gmsh meshes it in 3D with a physical group per sector, 6 facets each.
// labels: external
TEST(FluidVolume, ARoundDomainReadsBackAndMeshesWithASectorGroupEach) {
  const fs::path dir = test::scratch_dir();
  Params p;
  p.wind_directions = "0:360:90";
  p.domain_size = "5,5,5,6";
  p.cell_size = 40;
  const test::Converted c = expect_fluid_reads_back({CITYMORPH_SAMPLE}, p, dir);
  ASSERT_TRUE(c.report.domain && c.report.domain->rose);
  const std::string out = run("cd " + dir.string() + " && timeout 900 gmsh fluid.geo -3 -o fluid.msh");
  EXPECT_EQ(out.find("Error"), std::string::npos) << out.substr(0, 3000);
  EXPECT_NE(out.find("Done meshing 3D"), std::string::npos) << out.substr(0, 3000);
  std::smatch m;
  const std::regex sectors(R"(citymorph physical groups: ((?:sector_\d+ \d+ ){12})top (\d+) ground (\d+) buildings (\d+))");
  ASSERT_TRUE(std::regex_search(out, m, sectors)) << out.substr(0, 3000);
  const std::string each = m[1];
  const std::regex group(R"(sector_(\d+) (\d+))");
  int k = 0;
  for (auto it = std::sregex_iterator(each.begin(), each.end(), group); it != std::sregex_iterator(); ++it, ++k) {
    EXPECT_EQ(std::stoi((*it)[1]), k);
    EXPECT_EQ((*it)[2], "6") << "sector " << k;
  }
  EXPECT_EQ(k, 12);
  EXPECT_EQ(m[2], "1");
  EXPECT_GE(std::stod(m[3]), 1);
  EXPECT_GT(std::stod(m[4]), 0);
}

// labels: external
TEST(FluidVolume, TheSampleReadsBackAndMeshesWithNamedGroups) {
  const fs::path dir = test::scratch_dir();
  const test::Converted c = expect_fluid_reads_back({CITYMORPH_SAMPLE}, Params{}, dir);
  double faces = 0;
  for (const StageRecord& s : c.report.stages)
    if (s.name == "write " + (dir / "fluid.step").string()) faces = s.counts.at("fluid_faces");
  std::ifstream geo(dir / "fluid.geo");
  const std::string script((std::istreambuf_iterator<char>(geo)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("ShapeFromFile(\"fluid.step\")"), std::string::npos) << "the STEP twin, with its names";
  const std::string out = run("cd " + dir.string() + " && timeout 600 gmsh fluid.geo -3 -o fluid.msh");
  EXPECT_EQ(out.find("Error"), std::string::npos) << out.substr(0, 3000);
  EXPECT_NE(out.find("Done meshing 3D"), std::string::npos) << out.substr(0, 3000);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, groups_line)) << out.substr(0, 3000);
  EXPECT_EQ(m[1], "1");
  EXPECT_EQ(m[2], "1");
  EXPECT_EQ(m[3], "2");
  EXPECT_EQ(m[4], "1");
  const double ground = std::stod(m[5]), buildings = std::stod(m[6]);
  EXPECT_GE(ground, 1);
  EXPECT_GT(buildings, 0);
  EXPECT_EQ(1 + 1 + 2 + 1 + ground + buildings, faces);  // every face of the solid in one group

  // An IGES alone has a script of its own, which finds the same groups (OpenCASCADE reads IGES in millimetres too).
  const fs::path igs = dir / "alone" / "fluid.igs";
  fs::create_directories(igs.parent_path());
  Params p;
  p.body = "fluid";
  test::convert({CITYMORPH_SAMPLE}, p, {igs.string()});
  const std::string alone = run("cd " + igs.parent_path().string() + " && timeout 120 gmsh fluid.geo -0");
  EXPECT_EQ(alone.find("Error"), std::string::npos) << alone.substr(0, 3000);
  std::smatch n;
  ASSERT_TRUE(std::regex_search(alone, n, groups_line)) << alone.substr(0, 3000);
  EXPECT_EQ(n.str(0), m.str(0));
}

// Rectangles {x0, y0, x1, y1, height} in metres from (500000, 4000000), UTM 33N, as a GeoJSON file.
std::string rectangles(const fs::path& dir, const std::vector<std::array<double, 5>>& rects) {
  const fs::path path = dir / "rects.geojson";
  std::ofstream out(path);
  out.precision(12);
  out << R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32633"}},)"
      << R"("features":[)";
  for (std::size_t i = 0; i < rects.size(); ++i) {
    const auto [x0, y0, x1, y1, h] = rects[i];
    auto at = [&](double x, double y) {
      std::ostringstream p;
      p.precision(12);
      p << "[" << 500000 + x << "," << 4000000 + y << "]";
      return p.str();
    };
    out << (i ? "," : "") << R"({"type":"Feature","properties":{"height":)" << h
        << R"(},"geometry":{"type":"Polygon","coordinates":[[)" << at(x0, y0) << "," << at(x1, y0) << ","
        << at(x1, y1) << "," << at(x0, y1) << "," << at(x0, y0) << "]]}}";
  }
  out << "]}";
  return path.string();
}

// Two 20 x 15 m buildings side by side, the second's west wall `nudge` metres into the first.
std::string two_buildings(const fs::path& dir, double nudge) {
  return rectangles(dir, {{0, 0, 20, 15, 12}, {20 - nudge, 0, 40, 15, 20}});
}

// Validation judges the fluid file, not the run that wrote it: the two buildings touching give a clean fluid; one
// nudged 0.5 mm into the other, written anyway (--force, no repair), gives a fluid OpenCASCADE rejects, and
// `citymorph validate` says so.
TEST(FluidVolume, ABuildingNudgedHalfAMillimetreIntoItsNeighbourIsFlagged) {
  const fs::path dir = test::scratch_dir();
  Params p;
  p.body = "fluid";
  p.simplify = "none";
  p.repair = "none";
  for (double nudge : {0.0, 0.0005}) {
    SCOPED_TRACE(nudge);
    const std::string step = (dir / "fluid.step").string();
    const test::Converted c = test::convert({two_buildings(dir, nudge)}, p, {step}, true);
    ASSERT_TRUE(fs::exists(step));
    const auto v = test::run_citymorph("validate " + step);
    if (nudge == 0) {
      EXPECT_EQ(c.report.error_count(), 0u);
      EXPECT_EQ(v.exit_code, 0) << v.output;
    } else {
      EXPECT_GT(c.report.error_count(), 0u);  // the overlap, found before writing
      EXPECT_NE(v.exit_code, 0) << v.output;
      EXPECT_NE(v.output.find("401"), std::string::npos) << v.output;  // the solid, found in the file
    }
  }
}

// The 2 x 2 block with the 20 m buildings on one diagonal, 10 m on the other, not repaired (the repair opens the
// diagonal's corner contact in 2D, 304) and written anyway: a group that cannot be one solid (405), yet the fluid is
// one valid closed solid, its contact opened at the corner (504 says where), its volume that of what was written.
TEST(FluidVolume, ADiagonalBlockIsOpenedAndTheFluidValidates) {
  const fs::path dir = test::scratch_dir();
  const std::string in = rectangles(dir, {{0, 0, 10, 10, 20}, {10, 0, 20, 10, 10}, {10, 10, 20, 20, 20}, {0, 10, 10, 20, 10}});
  Params p;
  p.simplify = "none";  // the raster stage would merge them (heights within T_m)
  p.repair = "none";
  const test::Converted c = expect_fluid_reads_back({in}, p, dir, true);
  std::size_t opened = 0;
  for (const Finding& f : c.report.findings)
    if (f.code == Code::fluid_contact_opened) {
      ++opened;
      ASSERT_TRUE(f.location);
      EXPECT_NE(f.message.find("from 10 to 20 m"), std::string::npos) << f.message;
    }
  EXPECT_EQ(opened, 2u);  // once in the STEP, once in the IGES
}

// labels: slow
TEST(FluidVolume, NycOsmAndTheCampusReadBack) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla", "city4cfd"});
  for (const char* name : {"nyc-osm-valhalla", "city4cfd"}) {
    SCOPED_TRACE(name);
    const check::Dataset& d = check::shared_dataset(name);
    std::vector<std::string> paths;
    for (const std::string& in : d.inputs) paths.push_back(test::shared_data(in));
    const fs::path dir = test::scratch_dir() / name;
    fs::create_directories(dir);
    expect_fluid_reads_back(paths, d.params, dir);
  }
}

}  // namespace
}  // namespace citymorph::cfd
