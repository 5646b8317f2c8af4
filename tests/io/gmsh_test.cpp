// The written STEP and IGES meshed by the gmsh executable: BooleanFragments of all volumes adds no volume
// (no overlaps) and merges exactly the shared wall faces; the 3D mesh finishes without an error.
#include <fstream>
#include <regex>
#include <tuple>

#include "core/extrude.h"
#include "core/suppress.h"
#include "raster/simplify_stage.h"
#include "io/cad_writers.h"
#include "io/ogr_reader.h"
#include "repair/sanitize.h"
#include "repair/snap.h"
#include "tests/test_support.h"

namespace citymorph::io {
namespace {

std::string run(const std::string& cmd) {
  std::string out;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  pclose(pipe);
  return out;
}

// gmsh on one written file: BooleanFragments of all its volumes, then a 3D mesh (mesh3d) or none.
struct Fragments {
  std::size_t before = 0, after = 0, surfaces = 0;
  std::string output;
};
Fragments fragment(const std::filesystem::path& dir, const std::string& name, bool mesh3d) {
  std::ofstream(dir / "frag.geo") << "SetFactory(\"OpenCASCADE\");\nMerge \"" << name << "\";\nv() = Volume{:};\n"
                                  << "BooleanFragments{ Volume{:}; Delete; }{}\nw() = Volume{:};\ns() = Surface{:};\n"
                                  << "Printf(\"volumes before %g after %g surfaces %g\", #v(), #w(), #s());\n";
  Fragments f;
  f.output = run("cd " + dir.string() + (mesh3d ? " && gmsh -3 frag.geo -o mesh.msh" : " && gmsh -0 frag.geo"));
  std::smatch match;
  if (std::regex_search(f.output, match, std::regex("volumes before (\\d+) after (\\d+) surfaces (\\d+)")))
    f.before = std::stoul(match[1]), f.after = std::stoul(match[2]), f.surfaces = std::stoul(match[3]);
  return f;
}

CityModel repaired_sample() {
  Report report;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, report.params, report);
  repair::sanitize(m, report);
  repair::snap_buildings(m, report, 1.5);
  return m;
}

TEST(Gmsh, FragmentsAndMeshesTheSampleWithoutOverlapsOrErrors) {
  const CityModel m = repaired_sample();
  // Expected: every face of every solid, less one for each wall two solids share.
  const WallSplits splits(m);
  std::size_t faces = 0;
  for (const Building& b : m.buildings) faces += extrude(b, &splits).faces.size();
  std::map<std::pair<Point, Point>, int> edge_users;
  for (const Building& b : m.buildings) {
    const Ring& r = b.footprint.outer_boundary();
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Point &p = r[i], &q = r[(i + 1) % r.size()];
      ++edge_users[p < q ? std::pair{p, q} : std::pair{q, p}];
    }
  }
  std::size_t shared = 0;
  for (const auto& [e, n] : edge_users) shared += n == 2;
  ASSERT_GT(shared, 0u);  // the sample's terraces share walls

  const auto dir = test::scratch_dir();
  for (const char* name : {"city.step", "city.igs"}) {
    SCOPED_TRACE(name);
    write_cad(m, (dir / name).string());
    const Fragments f = fragment(dir, name, true);
    EXPECT_EQ(f.before, m.buildings.size()) << f.output;
    EXPECT_EQ(f.after, m.buildings.size());  // fragments added no volume: no overlaps
    EXPECT_EQ(f.surfaces, faces - shared);   // each shared wall is one face
    EXPECT_EQ(f.output.find("Error"), std::string::npos) << f.output.substr(0, 2000);
    EXPECT_NE(f.output.find("Done meshing 3D"), std::string::npos);
    std::printf("%s: %zu solids, %zu faces, %zu shared walls, gmsh fragments and meshes them\n", name,
                m.buildings.size(), faces, shared);
  }
}

// A 10 m and a 25 m building sharing a wall: with conforming walls gmsh's fragments share exactly one face (the
// low building's wall, 6 + 7 - 1 surfaces); with plain walls the tall wall has to be cut by the fragments.
TEST(Gmsh, ConformingWallsShareExactlyOneFace) {
  CityModel m;
  for (auto [id, x0, h] : {std::tuple{1, 0.0, 10.0}, {2, 10.0, 25.0}}) {
    Ring r;
    for (auto [x, y] : {std::pair{x0, 0.0}, {x0 + 10, 0.0}, {x0 + 10, 10.0}, {x0, 10.0}}) r.push_back(Point(x, y));
    m.buildings.push_back(Building{id, {}, Footprint(r), h});
  }
  const auto dir = test::scratch_dir();
  write_cad(m, (dir / "pair.step").string());
  const Fragments conforming = fragment(dir, "pair.step", true);
  EXPECT_EQ(conforming.before, 2u) << conforming.output;
  EXPECT_EQ(conforming.after, 2u);
  EXPECT_EQ(conforming.surfaces, 6u + 7u - 1u);
  EXPECT_EQ(conforming.output.find("Error"), std::string::npos) << conforming.output.substr(0, 2000);
  write_cad(m, (dir / "pair.step").string(), StepSchema::ap214, Walls::plain);
  const Fragments plain = fragment(dir, "pair.step", false);
  EXPECT_EQ(plain.after, 2u);
  std::printf("10 m + 25 m sharing a wall: %zu surfaces after fragments (conforming), %zu (plain walls)\n",
              conforming.surfaces, plain.surfaces);
}

// --solids group on the sample: each terrace one solid, no face shared between solids, and gmsh meshes them.
TEST(Gmsh, MeshesTheSampleAsOneSolidPerTerrace) {
  const CityModel m = repaired_sample();
  const std::vector<SolidUnit> plan = plan_solids(m, true);
  std::size_t solids = 0, faces = 0;
  for_each_solid(m, plan, nullptr, [&](const Solid& s) { ++solids, faces += s.faces.size(); });
  ASSERT_LT(solids, m.buildings.size());  // the terraces became one solid each
  const auto dir = test::scratch_dir();
  for (const char* name : {"city.step", "city.igs"}) {
    SCOPED_TRACE(name);
    write_cad(m, plan, (dir / name).string());
    const Fragments f = fragment(dir, name, true);
    EXPECT_EQ(f.before, solids) << f.output;
    EXPECT_EQ(f.after, solids);
    EXPECT_EQ(f.surfaces, faces);  // no face shared between two solids
    EXPECT_EQ(f.output.find("Error"), std::string::npos) << f.output.substr(0, 2000);
    EXPECT_NE(f.output.find("Done meshing 3D"), std::string::npos);
    std::printf("%s: %zu buildings as %zu solids, %zu faces, gmsh fragments and meshes them\n", name,
                m.buildings.size(), solids, faces);
  }
}

}  // namespace
}  // namespace citymorph::io

namespace citymorph::io {
namespace {

// The simplified nyc-osm district: gmsh fragments its STEP without adding a volume (no two solids overlap).
TEST(Gmsh, FragmentsTheSimplifiedNycOsmWithoutOverlaps) {
  Params p;
  p.height_field = "height_m";
  Report report;
  CityModel m = read_footprints({test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp")}, p, report);
  repair::sanitize(m, report);
  suppress(m, report, p);
  StageRecord record;
  raster::SimplifyStage(raster::raster_options(p)).run(m, report, record);
  const auto dir = test::scratch_dir();
  for (bool grouped : {false, true}) {
    SCOPED_TRACE(grouped ? "--solids group" : "--solids building");
    const std::vector<SolidUnit> plan = plan_solids(m, grouped);
    std::size_t solids = 0;
    for_each_solid(m, plan, nullptr, [&](const Solid&) { ++solids; });
    if (grouped) EXPECT_LT(solids, m.buildings.size());
    write_cad(m, plan, (dir / "nyc.step").string());
    const Fragments f = fragment(dir, "nyc.step", false);
    EXPECT_EQ(f.before, solids) << f.output;
    EXPECT_EQ(f.after, solids);
    EXPECT_EQ(f.output.find("Error"), std::string::npos) << f.output.substr(0, 2000);
    std::printf("nyc-osm STEP, %s: %zu solids, gmsh fragments keep %zu volumes\n",
                grouped ? "one per wall group" : "one per building", solids, f.after);
  }
}

}  // namespace
}  // namespace citymorph::io
