// The OpenFOAM case, judged by OpenFOAM v1912 itself (Debian's openfoam): the case citymorph writes meshes with
// blockMesh, surfaceFeatureExtract, snappyHexMesh and checkMesh unmodified, its building surface is closed for
// surfaceCheck, and simpleFoam runs on it.
#include "io/cfd/openfoam_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "core/wind_rose.h"
#include "tests/support/files.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/steep_slope.h"

namespace citymorph::cfd {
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
  // snappyHexMesh names a patch per solid of a surface with several, and the surface's own name for one.
  for (const std::string& s : solids)
    EXPECT_TRUE(have.count(solids.size() == 1 ? "buildings" : "buildings_" + s)) << "no patch for solid " << s;
  std::printf("%s: %ld cells, %zu building solids, each a patch\n", dir.filename().c_str(), cells, solids.size());
}

void expect_runs(const fs::path& cas, int iterations);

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
  expect_runs(cas, 20);
}

// nyc-osm on its DTM (nyc-osm-elevation), the 150 m around its densest part at 16 m background and 4 m wall cells:
// the terrain is the ground patch, the inlet profile starts at the terrain's boundary height, the case meshes and
// runs 20 iterations.
// labels: external
TEST(OpenFoamCase, NycOsmOnTerrainMeshesAndRunsTwentyIterations) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"nyc-osm-elevation/dtm.tif"});
  const fs::path dir = test::scratch_dir();
  const test::Converted c = test::convert_dataset(
      "nyc-osm-valhalla",
      [](Params& p) {
        p.region_center = "-74.0041,40.7359";
        p.region_radius = 150;
        p.cell_size = 16;
        p.building_cell_size = 4;
        p.iterations = 20;
        p.terrain = "dtm";
        p.dtm = test::shared_data("nyc-osm-elevation/dtm.tif");
        p.terrain_pad = "on";
      },
      {(dir / "nyc.foam").string()});
  ASSERT_TRUE(c.model.terrain && c.report.domain);
  const fs::path cas = dir / "nyc";
  ASSERT_TRUE(fs::exists(cas / "constant/triSurface/terrain.stl"));
  // blockMesh starts below the terrain; the point in the air is above every roof.
  EXPECT_LT(c.report.domain->z0, c.model.terrain->min_z);
  for (const Building& b : c.model.buildings) EXPECT_GT(c.report.domain->mesh.location_in_mesh[2], b.base + b.height);
  const std::string inlet = test::read_file(cas / "0/U");
  std::ostringstream ground;
  ground.precision(10);
  ground << "zGround         uniform " << c.model.terrain->boundary_z << ";";
  EXPECT_NE(inlet.find(ground.str()), std::string::npos) << inlet;
  expect_meshes(cas);
  expect_runs(cas, 20);
}

// The steep synthetic block (a 20% slope, tests/support/steep_slope.h) on its terrain meshes and runs.
// labels: external
TEST(OpenFoamCase, ASteepSlopeMeshesAndRunsTwentyIterations) {
  const fs::path dir = test::scratch_dir();
  const test::SteepSlope s = test::steep_slope(dir);
  Params p;
  p.terrain = s.dtm;
  p.simplify = "none";
  p.cell_size = 16;
  p.building_cell_size = 4;
  p.iterations = 20;
  const test::Converted c = test::convert({s.footprints}, p, {(dir / "steep.foam").string()});
  ASSERT_TRUE(c.model.terrain);
  EXPECT_GT(c.model.terrain->relief(), 40);
  expect_meshes(dir / "steep");
  expect_runs(dir / "steep", 20);
}

// The last sum of the flux through each sector patch a direction's simpleFoam log holds (its surfaceFieldValue
// function objects): negative in, positive out.
std::map<int, double> sector_fluxes(const std::string& log) {
  std::map<int, double> out;
  const std::regex sum(R"(sum\(sector_(\d+)\) of phi = ([^\s]+))");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), sum); it != std::sregex_iterator(); ++it)
    out[std::stoi((*it)[1])] = std::strtod((*it)[2].str().c_str(), nullptr);
  return out;
}

// The sample as a wind-rose study (4 directions, 12 sectors) on a round and on a polygonal domain: the Allrun meshes
// once (checkMesh Mesh OK, a patch per sector) and runs 20 simpleFoam iterations for the wind from 0 and from 90 on
// the shared mesh, each with finite residuals; the flux enters through every sector clearly upwind (its normal
// within 75 degrees of the wind's origin) and leaves through every sector clearly downwind.
// labels: external
TEST(OpenFoamCase, TheSampleAsAWindRoseMeshesOnceAndRunsTwoDirections) {
  for (const char* shape : {"round", "polygon"}) {
    SCOPED_TRACE(shape);
    const fs::path dir = test::scratch_dir() / shape;
    fs::create_directories(dir);
    Params p;
    p.iterations = 20;
    p.wind_directions = "0:360:90";
    p.domain_shape = shape;
    p.cell_size = 20;
    p.domain_size = "5,5,5,6";  // a radius 5 H past the buildings, not 15 H: CI-sized (62,472 cells when measured)
    const test::Converted c = test::convert({CITYMORPH_SAMPLE}, p, {(dir / "rose.foam").string()});
    ASSERT_TRUE(c.report.domain && c.report.domain->rose);
    const fs::path cas = dir / "rose";
    for (const char* d : {"wind_0", "wind_90", "wind_180", "wind_270"}) EXPECT_TRUE(fs::exists(cas / d / "0/U")) << d;
    const std::string allrun = foam(cas, "./Allrun 0 90");
    ASSERT_NE(allrun.find("checkMesh: Mesh OK"), std::string::npos)
        << allrun << test::read_file(cas / "log.snappyHexMesh").substr(0, 3000);
    const std::string check = test::read_file(cas / "log.checkMesh");
    EXPECT_NE(check.find("\nMesh OK."), std::string::npos) << check;
    const std::set<std::string> have = patches(cas / "constant/polyMesh/boundary");
    for (int k = 0; k < 12; ++k) EXPECT_TRUE(have.count(sector_name(k))) << sector_name(k);
    std::printf("%s rose: %ld cells, radius %.1f m\n", shape, cells_of(check), c.report.domain->rose->radius);
    for (double direction : {0.0, 90.0}) {
      const std::string name = direction == 0 ? "wind_0" : "wind_90";
      const std::string log = test::read_file(cas / name / "log.simpleFoam");
      EXPECT_NE(log.find("\nEnd\n"), std::string::npos) << log.substr(log.size() > 3000 ? log.size() - 3000 : 0);
      const std::regex residual(R"(Initial residual = ([^,]+),)");
      std::size_t residuals = 0;
      for (auto it = std::sregex_iterator(log.begin(), log.end(), residual); it != std::sregex_iterator(); ++it, ++residuals)
        EXPECT_TRUE(std::isfinite(std::strtod((*it)[1].str().c_str(), nullptr))) << (*it)[0];
      EXPECT_GE(residuals, 20u * 5);
      const std::map<int, double> flux = sector_fluxes(log);
      ASSERT_EQ(flux.size(), 12u) << name;
      const WindFrame wind(direction);
      for (const auto& [k, phi] : flux) {
        const Point n = sector_normal(k, 12);
        const double along = CGAL::to_double(n.x()) * wind.ux + CGAL::to_double(n.y()) * wind.uy;
        std::printf("  %s sector_%02d: n.u %+.2f, flux %+.4g m3/s\n", name.c_str(), k, along, phi);
        if (along < -0.26) {
          EXPECT_LT(phi, 0) << name << " sector " << k << " is upwind";
        }
        if (along > 0.26) {
          EXPECT_GT(phi, 0) << name << " sector " << k << " is downwind";
        }
      }
    }
  }
}

// A study of box cases (--domain-shape box): a case per direction, each aligned with its wind (the frame its
// blockMeshDict names) and sized for it; the one for 90 degrees meshes.
// labels: external
TEST(OpenFoamCase, AStudyOfBoxCasesWritesACasePerDirection) {
  const fs::path dir = test::scratch_dir();
  Params p;
  p.wind_directions = "0,90";
  p.domain_shape = "box";
  const test::Converted c = test::convert({CITYMORPH_SAMPLE}, p, {(dir / "box.foam").string()});
  std::size_t domains = 0;
  for (const StageRecord& s : c.report.stages) domains += s.name == "domain";
  EXPECT_EQ(domains, 2u);
  for (const char* d : {"box_0", "box_90"}) {
    EXPECT_TRUE(fs::exists(dir / d / (std::string(d) + ".foam"))) << d;
    EXPECT_TRUE(fs::exists(dir / d / "0/U")) << d;
  }
  EXPECT_FALSE(fs::exists(dir / "box"));
  const std::string north = test::read_file(dir / "box_0/system/blockMeshDict");
  const std::string east = test::read_file(dir / "box_90/system/blockMeshDict");
  EXPECT_NE(north, east);
  expect_meshes(dir / "box_90");
}

// simpleFoam runs `iterations` iterations on the meshed case with finite residuals and no floating-point trap.
void expect_runs(const fs::path& cas, int iterations) {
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
  EXPECT_GE(residuals, static_cast<std::size_t>(iterations) * 5);  // Ux, Uy, Uz, p, epsilon, k every iteration
  EXPECT_NE(run.find("Time = " + std::to_string(iterations) + "\n"), std::string::npos);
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
}  // namespace citymorph::cfd
