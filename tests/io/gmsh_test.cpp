// The written STEP and IGES meshed by the gmsh executable: BooleanFragments of all volumes adds no volume
// (no overlaps) and merges exactly the shared wall faces; the 3D mesh finishes without an error.
#include <fstream>
#include <regex>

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

TEST(Gmsh, FragmentsAndMeshesTheSampleWithoutOverlapsOrErrors) {
  Report report;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, report.params, report);
  repair::sanitize(m, report);
  repair::snap_buildings(m, report, 1.5);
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
    std::ofstream(dir / "frag.geo") << "SetFactory(\"OpenCASCADE\");\nMerge \"" << name << "\";\nv() = Volume{:};\n"
                                    << "BooleanFragments{ Volume{:}; Delete; }{}\nw() = Volume{:};\ns() = Surface{:};\n"
                                    << "Printf(\"volumes before %g after %g surfaces %g\", #v(), #w(), #s());\n";
    const std::string out = run("cd " + dir.string() + " && gmsh -3 frag.geo -o mesh.msh");
    std::smatch match;
    ASSERT_TRUE(std::regex_search(out, match, std::regex("volumes before (\\d+) after (\\d+) surfaces (\\d+)"))) << out;
    EXPECT_EQ(std::stoul(match[1]), m.buildings.size());
    EXPECT_EQ(std::stoul(match[2]), m.buildings.size());  // fragments added no volume: no overlaps
    EXPECT_EQ(std::stoul(match[3]), faces - shared);      // each shared wall is one face
    EXPECT_EQ(out.find("Error"), std::string::npos) << out.substr(0, 2000);
    EXPECT_NE(out.find("Done meshing 3D"), std::string::npos);
    std::printf("%s: %zu solids, %zu faces, %zu shared walls, gmsh fragments and meshes them\n", name,
                m.buildings.size(), faces, shared);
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
  write_cad(m, (dir / "nyc.step").string());
  std::ofstream(dir / "frag.geo") << "SetFactory(\"OpenCASCADE\");\nMerge \"nyc.step\";\nv() = Volume{:};\n"
                                  << "BooleanFragments{ Volume{:}; Delete; }{}\nw() = Volume{:};\n"
                                  << "Printf(\"volumes before %g after %g\", #v(), #w());\n";
  const std::string out = run("cd " + dir.string() + " && gmsh -0 frag.geo");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(out, match, std::regex("volumes before (\\d+) after (\\d+)"))) << out;
  EXPECT_EQ(std::stoul(match[1]), m.buildings.size());
  EXPECT_EQ(std::stoul(match[2]), m.buildings.size());
  EXPECT_EQ(out.find("Error"), std::string::npos) << out.substr(0, 2000);
  std::printf("nyc-osm STEP: %zu solids, gmsh fragments keep %s volumes\n", m.buildings.size(), match[2].str().c_str());
}

}  // namespace
}  // namespace citymorph::io
