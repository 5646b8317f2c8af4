// The written STEP and IGES meshed by the gmsh executable: BooleanFragments of all volumes adds no volume
// (no overlaps) and merges exactly the shared wall faces; the 3D mesh finishes without an error.
#include <fstream>
#include <regex>
#include <tuple>

#include "core/solids/extrude.h"
#include "core/solids/solids_stage.h"
#include "io/cad_writers.h"
#include "tests/support/pipeline_check.h"

namespace citymorph::io {
namespace {

using namespace solids;
using test::repaired_sample;

std::string run(const std::string& cmd) { return test::run_shell(cmd).output; }

// gmsh on one written file: BooleanFragments of all its volumes, then a 3D mesh (mesh3d) or none. Surfaces are
// counted before the fragments (the file's faces) and after (faces shared by two solids merged, faces cut where
// another solid's edge ends in them).
struct Fragments {
  std::size_t before = 0, after = 0, surfaces_before = 0, surfaces = 0;
  std::string output;
};
Fragments fragment(const std::filesystem::path& dir, const std::string& name, bool mesh3d) {
  std::ofstream(dir / "frag.geo") << "SetFactory(\"OpenCASCADE\");\nMerge \"" << name << "\";\nv() = Volume{:};\n"
                                  << "t() = Surface{:};\nBooleanFragments{ Volume{:}; Delete; }{}\nw() = Volume{:};\n"
                                  << "s() = Surface{:};\n"
                                  << "Printf(\"volumes before %g after %g surfaces before %g after %g\", #v(), #w(), "
                                     "#t(), #s());\n";
  Fragments f;
  f.output = run("cd " + dir.string() + (mesh3d ? " && gmsh -3 frag.geo -o mesh.msh" : " && gmsh -0 frag.geo"));
  std::smatch match;
  if (std::regex_search(f.output, match,
                        std::regex("volumes before (\\d+) after (\\d+) surfaces before (\\d+) after (\\d+)")))
    f.before = std::stoul(match[1]), f.after = std::stoul(match[2]), f.surfaces_before = std::stoul(match[3]),
    f.surfaces = std::stoul(match[4]);
  return f;
}

// labels: external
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
// labels: external
TEST(Gmsh, ConformingWallsShareExactlyOneFace) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 10), test::rect_building(2, 10, 0, 20, 10, 25)};
  const auto dir = test::scratch_dir();
  write_cad(m, (dir / "pair.step").string());
  const Fragments conforming = fragment(dir, "pair.step", true);
  EXPECT_EQ(conforming.before, 2u) << conforming.output;
  EXPECT_EQ(conforming.after, 2u);
  EXPECT_EQ(conforming.surfaces, 6u + 7u - 1u);
  EXPECT_EQ(conforming.output.find("Error"), std::string::npos) << conforming.output.substr(0, 2000);
  EXPECT_EQ(conforming.surfaces_before, 6u + 7u);  // the fragments only merged the shared face
  write_cad(m, (dir / "pair.step").string(), StepSchema::ap214, Walls::plain);
  const Fragments plain = fragment(dir, "pair.step", false);
  EXPECT_EQ(plain.after, 2u);
  // Plain walls: the tall wall is one face, so the fragments had to cut it at 10 m (one face more) before the low
  // wall could be shared (one face less).
  EXPECT_EQ(plain.surfaces_before, 6u + 6u);
  EXPECT_EQ(plain.surfaces, 6u + 6u + 1u - 1u);
  std::printf("10 m + 25 m sharing a wall: %zu surfaces after fragments (conforming), %zu (plain walls)\n",
              conforming.surfaces, plain.surfaces);
}

// --solids group on the sample: each terrace one solid, no face shared between solids, and gmsh meshes them.
// labels: external
TEST(Gmsh, MeshesTheSampleAsOneSolidPerTerrace) {
  const auto dir = test::scratch_dir();
  Params p;
  p.simplify = "none";
  p.solids = "group";
  const CityModel m = test::convert({CITYMORPH_SAMPLE}, p, {(dir / "city.step").string(), (dir / "city.igs").string()}).model;
  std::size_t solids = 0, faces = 0;
  for_each_solid(m, m.solids, nullptr, [&](const Solid& s) { ++solids, faces += s.faces.size(); });
  ASSERT_LT(solids, m.buildings.size());  // the terraces became one solid each
  for (const char* name : {"city.step", "city.igs"}) {
    SCOPED_TRACE(name);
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

// The simplified nyc-osm district, as the raster stage leaves it (no repair): gmsh fragments its STEP without adding
// a volume (no two solids overlap), one solid per building and one per wall group.
// labels: external
TEST(Gmsh, FragmentsTheSimplifiedNycOsmWithoutOverlaps) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const auto dir = test::scratch_dir();
  for (const char* solids : {"building", "group"}) {
    SCOPED_TRACE(std::string("--solids ") + solids);
    const test::Converted c = test::convert_dataset(
        "nyc-osm-valhalla",
        [&](Params& p) {
          p.repair = "none";
          p.solids = solids;
        },
        {(dir / "nyc.step").string()});
    ASSERT_EQ(c.report.validation_errors, 0u);  // the raster stage's own output is clean: the STEP was written
    const std::size_t count = solid_count(c.model.solids);
    if (std::string(solids) == "group") {
      EXPECT_LT(count, c.model.buildings.size());  // the wall groups became one solid each
    }
    const Fragments f = fragment(dir, "nyc.step", false);
    EXPECT_EQ(f.before, count) << f.output;
    EXPECT_EQ(f.after, count);
    EXPECT_EQ(f.output.find("Error"), std::string::npos) << f.output.substr(0, 2000);
    std::printf("nyc-osm STEP, --solids %s: %zu solids, gmsh fragments keep %zu volumes\n", solids, count, f.after);
  }
}

}  // namespace
}  // namespace citymorph::io
