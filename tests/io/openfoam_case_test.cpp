// The OpenFOAM case, judged by OpenFOAM v1912 itself (Debian's openfoam): the case citymorph writes meshes with
// blockMesh, surfaceFeatureExtract, snappyHexMesh and checkMesh unmodified, its building surface is closed for
// surfaceCheck, and simpleFoam runs on it.
#include "io/openfoam_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/pipeline_check.h"
#include "tests/support/files.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;

// Runs a command in `dir` with OpenFOAM's environment (its binaries need only WM_PROJECT_DIR); stdout and stderr.
std::string foam(const fs::path& dir, const std::string& command) {
  return test::run_shell("cd " + dir.string() + " && WM_PROJECT_DIR=/usr/share/openfoam " + command).output;
}

// The names of the solids in an ASCII STL.
std::set<std::string> stl_solids(const fs::path& p) {
  std::set<std::string> names;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("solid ", 0) == 0) names.insert(line.substr(6));
  return names;
}

// The patch names of a mesh's boundary file.
std::set<std::string> patches(const fs::path& boundary) {
  std::set<std::string> names;
  const std::string text = test::read_file(boundary);
  const std::regex entry(R"(\n\s*([A-Za-z_][A-Za-z0-9_]*)\s*\n\s*\{)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  return names;
}

long cells_of(const std::string& check_mesh_log) {
  std::smatch m;
  return std::regex_search(check_mesh_log, m, std::regex(R"(cells:\s+(\d+))")) ? std::stol(m[1]) : -1;
}

// Meshes the case in `dir` with its Allrun: checkMesh says Mesh OK, the mesh has cells and a patch for every solid.
void expect_meshes(const fs::path& dir) {
  const std::string allrun = foam(dir, "./Allrun");
  EXPECT_NE(allrun.find("checkMesh: Mesh OK"), std::string::npos) << allrun << test::read_file(dir / "log.snappyHexMesh").substr(0, 3000);
  const std::string check = test::read_file(dir / "log.checkMesh");
  EXPECT_NE(check.find("\nMesh OK."), std::string::npos) << check;
  EXPECT_EQ(check.find("Failed"), std::string::npos) << check;
  const long cells = cells_of(check);
  EXPECT_GT(cells, 0);
  const std::set<std::string> have = patches(dir / "constant/polyMesh/boundary");
  for (const char* p : {"inlet", "outlet", "sides", "top", "ground"}) EXPECT_TRUE(have.count(p)) << p;
  const std::set<std::string> solids = stl_solids(dir / "constant/triSurface/buildings.stl");
  EXPECT_FALSE(solids.empty());
  for (const std::string& s : solids) EXPECT_TRUE(have.count("buildings_" + s)) << "no patch for solid " << s;
  std::printf("%s: %ld cells, %zu building solids, each a patch\n", dir.filename().c_str(), cells, solids.size());
}

// labels: external
TEST(OpenFoamCase, TheSampleMeshesAndRunsTwentyIterations) {
  const fs::path dir = test::scratch_dir();
  Params p;
  p.iterations = 20;
  const test::Converted c = test::convert({CITYMORPH_SAMPLE}, p, {(dir / "sample.foam").string()});
  ASSERT_TRUE(c.report.domain);
  const fs::path cas = dir / "sample";
  ASSERT_TRUE(fs::exists(cas / "sample.foam"));
  expect_meshes(cas);
  const std::string run = foam(cas, "simpleFoam");
  EXPECT_NE(run.find("\nEnd\n"), std::string::npos) << run.substr(run.size() > 3000 ? run.size() - 3000 : 0);
  // A floating-point error is trapped (FOAM_SIGFPE, announced in the header) and ends the run with a stack trace.
  EXPECT_EQ(run.find("sigFpe::sigHandler"), std::string::npos) << run;
  EXPECT_EQ(run.find("printStack"), std::string::npos) << run;
  EXPECT_NE(run.find("Floating point exception trapping enabled"), std::string::npos);
  std::size_t residuals = 0;
  const std::regex residual(R"(Initial residual = ([^,]+),)");
  for (auto it = std::sregex_iterator(run.begin(), run.end(), residual); it != std::sregex_iterator(); ++it) {
    const double r = std::strtod((*it)[1].str().c_str(), nullptr);
    EXPECT_TRUE(std::isfinite(r)) << (*it)[0];
    ++residuals;
  }
  EXPECT_GE(residuals, 20u * 5);  // Ux, Uy, Uz, p, epsilon, k every iteration
  EXPECT_NE(run.find("Time = 20\n"), std::string::npos);
}

// nyc-osm, the 250 m around its densest part (73 buildings after simplification) at 16 m background and 4 m wall
// cells: the building surface is closed with no illegal triangle, and the case meshes.
// labels: external
TEST(OpenFoamCase, NycOsmSurfaceIsClosedAndMeshes) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const fs::path dir = test::scratch_dir();
  const test::Converted c = test::convert_dataset(
      "nyc-osm-valhalla",
      [](Params& p) {
        p.region_center = "-74.0041,40.7359";  // lon, lat: the median of the buildings
        p.region_radius = 250;
        p.cell_size = 16;
        p.building_cell_size = 4;
        size_to_mesh(p, {});  // as the tool does with --building-cell-size
      },
      {(dir / "nyc.foam").string()});
  ASSERT_TRUE(c.report.domain);
  const fs::path cas = dir / "nyc";
  const std::string surface = foam(cas, "surfaceCheck constant/triSurface/buildings.stl");
  EXPECT_NE(surface.find("Surface is closed. All edges connected to two faces."), std::string::npos) << surface;
  EXPECT_NE(surface.find("Surface has no illegal triangles."), std::string::npos) << surface;
  expect_meshes(cas);
}

}  // namespace
}  // namespace citymorph::io
