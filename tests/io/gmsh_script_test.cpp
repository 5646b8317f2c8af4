// The fluid volume as the tool writes it (--body fluid), judged by the real readers: OpenCASCADE reads one valid
// closed solid whose volume is the domain's less the buildings'; `citymorph validate` finds it clean; gmsh meshes the
// script written beside it in 3D, every physical group holding surfaces, the buildings' as many as the solid has.
#include "io/gmsh_script.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "io/cad_reader.h"
#include "tests/pipeline_check.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd) {
  std::string out;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  pclose(pipe);
  return out;
}

// The fluid of a dataset or the sample written as STEP and IGES, read back: one valid closed solid of the right
// volume, and clean for `citymorph validate`. Returns the conversion.
test::Converted expect_fluid_reads_back(const std::vector<std::string>& inputs, Params p, const fs::path& dir) {
  p.body = "fluid";
  const std::string step = (dir / "fluid.step").string(), igs = (dir / "fluid.igs").string();
  const test::Converted c = test::convert(inputs, p, {step, igs});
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

TEST(FluidVolume, NycOsmAndTheCampusReadBack) {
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
}  // namespace citymorph::io
