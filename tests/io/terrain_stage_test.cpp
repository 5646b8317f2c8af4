// The terrain judged by independent readers: OpenFOAM's surfaceCheck (the STL of terrain and buildings is one
// closed surface), OpenCASCADE (the STEP's solids and the fluid read back valid, the fluid's volume), gmsh (the
// fluid's script meshes), GDAL (the walls end on the surveyed ground): on nyc-osm-elevation's DTM and on a steep
// synthetic slope.
#include "io/terrain_stage.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "io/cad_reader.h"
#include "io/frame.h"
#include "tests/support/files.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/steep_slope.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;
using Triangle = std::array<std::array<double, 3>, 3>;

// The triangles of an ASCII STL, by solid name.
std::map<std::string, std::vector<Triangle>> stl_triangles(const fs::path& path) {
  std::map<std::string, std::vector<Triangle>> out;
  std::ifstream in(path);
  std::string line, solid;
  Triangle t{};
  int k = 0;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string word;
    is >> word;
    if (word == "solid") is >> solid;
    if (word == "vertex") {
      is >> t[k][0] >> t[k][1] >> t[k][2];
      if (++k == 3) out[solid].push_back(t), k = 0;
    }
  }
  return out;
}

// The elevation of the upward triangles of `surface` at (x, y); NaN where none holds it.
double surface_z(const std::vector<Triangle>& surface, double x, double y) {
  for (const Triangle& t : surface) {
    const auto &a = t[0], &b = t[1], &c = t[2];
    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (det <= 0) continue;  // a side or the bottom of the slab
    const double u = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    const double v = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
    if (u >= -1e-9 && v >= -1e-9 && u + v <= 1 + 1e-9) return a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]);
  }
  return std::nan("");
}

// Each building solid's lowest point under every (x, y) of its vertices: where its walls end.
std::map<std::pair<double, double>, double> wall_bottoms(const std::vector<Triangle>& solid) {
  std::map<std::pair<double, double>, double> low;
  for (const Triangle& t : solid)
    for (const auto& v : t) {
      auto [it, fresh] = low.try_emplace({v[0], v[1]}, v[2]);
      if (!fresh) it->second = std::min(it->second, v[2]);
    }
  return low;
}

void expect_surface_check(const fs::path& stl) {
  const std::string out =
      test::run_shell("cd " + stl.parent_path().string() + " && WM_PROJECT_DIR=/usr/share/openfoam surfaceCheck " +
                      stl.filename().string()).output;
  EXPECT_NE(out.find("Surface is closed. All edges connected to two faces."), std::string::npos) << out;
  EXPECT_NE(out.find("Surface has no illegal triangles."), std::string::npos) << out;
}

// The STL's buildings each end on its terrain within 1 cm, at every corner of their outlines (the corners of the
// terrain's holes; a corner inside a group of buildings is none). Returns how many corners.
std::size_t expect_on_terrain(const fs::path& stl) {
  const auto solids = stl_triangles(stl);
  EXPECT_TRUE(solids.count("terrain"));
  const std::vector<Triangle>& terrain = solids.at("terrain");
  std::set<std::pair<double, double>> ground_vertices;
  for (const Triangle& t : terrain)
    for (const auto& v : t) ground_vertices.insert({v[0], v[1]});
  std::size_t checked = 0;
  double worst = 0;
  for (const auto& [name, triangles] : solids) {
    if (name == "terrain") continue;
    std::size_t corners = 0;
    for (const auto& [xy, z] : wall_bottoms(triangles)) {
      if (!ground_vertices.count(xy)) continue;
      const double ground = surface_z(terrain, xy.first, xy.second);
      EXPECT_FALSE(std::isnan(ground)) << name << " at " << xy.first << ", " << xy.second;
      worst = std::max(worst, std::abs(z - ground));
      ++corners;
    }
    EXPECT_GE(corners, 3u) << name << " stands on no terrain";
    checked += corners;
  }
  EXPECT_LE(worst, 0.01);
  std::printf("%s: %zu wall bottoms on the terrain, the farthest %.4f m\n", stl.filename().c_str(), checked, worst);
  return checked;
}

double count(const Report& report, const std::string& stage, const std::string& key) {
  for (const StageRecord& s : report.stages)
    if (s.name == stage && s.counts.count(key)) return s.counts.at(key);
  return std::nan("");
}

// The fluid in STEP reads back as one valid solid of the volume above the terrain less the buildings, validate
// finds it clean, and gmsh meshes its script (in 2D, or 3D).
void expect_fluid(const test::Converted& c, const fs::path& step, bool mesh3d) {
  const double fluid = count(c.report, "write " + step.string(), "fluid_volume");
  ASSERT_GT(fluid, 0);
  const CadCheck check = check_cad_file(step.string());
  EXPECT_EQ(check.solids, 1u);
  for (const Finding& f : check.findings) ADD_FAILURE() << f.message;
  EXPECT_NEAR(check.volume, fluid, 1e-6 * fluid);
  const auto v = test::run_citymorph("validate " + step.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  const std::string out = test::run_shell("cd " + step.parent_path().string() + " && timeout 900 gmsh " +
                                          step.stem().string() + ".geo " + (mesh3d ? "-3" : "-2") + " -o fluid.msh")
                              .output;
  EXPECT_EQ(out.find("Error"), std::string::npos) << out.substr(0, 3000);
  EXPECT_NE(out.find(mesh3d ? "Done meshing 3D" : "Done meshing 2D"), std::string::npos) << out.substr(0, 3000);
  // The script's groups hold each face once: its ground the STEP's faces named ground, its buildings the others.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(physical groups: inlet 1 outlet 1 sides 2 top 1 ground (\d+) buildings (\d+))")))
      << out.substr(0, 3000);
  const std::string text = test::read_file(step);
  std::size_t ground = 0, buildings = 0;
  const std::regex face(R"(ADVANCED_FACE\('([a-z]+))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), face); it != std::sregex_iterator(); ++it) {
    ground += (*it)[1] == "ground";
    buildings += (*it)[1] == "group" || (*it)[1] == "building";
  }
  EXPECT_EQ(std::stoul(m[1]), ground);
  EXPECT_EQ(std::stoul(m[2]), buildings);
  EXPECT_GT(ground, 100u);
}

// The DTM's elevation under the local point (x, y) of the model's frame, bilinear between pixel centres.
class Dtm {
 public:
  Dtm(const std::string& path, const Frame& frame) : tf_(frame) {
    ds_.reset(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    ds_->GetGeoTransform(geo_);
    OGRSpatialReference source;
    source.importFromWkt(frame.source_crs_wkt.c_str());
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    OGRSpatialReference own(*ds_->GetSpatialRef());
    own.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    ct_.reset(OGRCreateCoordinateTransformation(&source, &own));
  }
  double at(double x, double y) const {
    double sx = 0, sy = 0;
    tf_.to_source(Point(x, y), sx, sy);
    ct_->Transform(1, &sx, &sy);
    const double px = (sx - geo_[0]) / geo_[1] - 0.5, py = (sy - geo_[3]) / geo_[5] - 0.5;
    const int i = static_cast<int>(std::floor(px)), j = static_cast<int>(std::floor(py));
    float v[4];
    if (ds_->GetRasterBand(1)->RasterIO(GF_Read, i, j, 2, 2, v, 2, 2, GDT_Float32, 0, 0) != CE_None) return std::nan("");
    const double fx = px - i, fy = py - j;
    return (v[0] * (1 - fx) + v[1] * fx) * (1 - fy) + (v[2] * (1 - fx) + v[3] * fx) * fy;
  }

 private:
  FrameTransform tf_;
  GDALDatasetUniquePtr ds_;
  double geo_[6] = {};
  std::unique_ptr<OGRCoordinateTransformation> ct_;
};

const char* kNycCentre = "-74.0041,40.7359";  // lon, lat: the median of nyc-osm's buildings

void nyc_terrain(Params& p, double radius) {
  p.region_center = kNycCentre;
  p.region_radius = radius;
  p.cell_size = 16;
  p.building_cell_size = 4;
  p.terrain = "dtm";
  p.dtm = test::shared_data("nyc-osm-elevation/dtm.tif");
  p.terrain_pad = "on";  // the DTM covers the footprints, not the 15 H behind them
}

// labels: external
TEST(Terrain, NycOsmOnItsDtmIsClosedValidAndEndsOnTheGround) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"nyc-osm-elevation/dtm.tif"});
  const fs::path dir = test::scratch_dir();
  const fs::path stl = dir / "nyc.stl", step = dir / "nyc.step", obj = dir / "nyc.obj";
  const test::Converted c = test::convert_dataset(
      "nyc-osm-valhalla", [](Params& p) { nyc_terrain(p, 250); }, {stl.string(), step.string(), obj.string()});
  ASSERT_TRUE(c.model.terrain);
  const Terrain& t = *c.model.terrain;
  std::printf("terrain: %zu triangles, relief %.2f m, tolerance %.3f m, buffer %.1f m, boundary at %.3f m\n",
              t.triangles.size(), t.relief(), t.tolerance, t.buffer, t.boundary_z);
  EXPECT_GT(t.relief(), 3);  // "a few metres of relief"
  EXPECT_LE(t.max_error, t.tolerance);
  EXPECT_EQ(count(c.report, "terrain", "triangles"), static_cast<double>(t.triangles.size()));
  expect_surface_check(stl);
  EXPECT_GT(expect_on_terrain(stl), 500u);

  // The walls' bottoms against the DTM itself (GDAL, bilinear): within the terrain's grid interpolation.
  const Dtm dtm(test::shared_data("nyc-osm-elevation/dtm.tif"), c.model.frame);
  double worst = 0;
  for (const Building& b : c.model.buildings)
    for (const Point& p : b.footprint.outer_boundary()) worst = std::max(worst, std::abs(t.z_at(p) - dtm.at(p.x(), p.y())));
  std::printf("footprint vertices against the DTM: the farthest %.3f m\n", worst);
  EXPECT_LT(worst, 0.3);

  // STEP: the buildings and the slab read back valid, and validate finds the file clean.
  const CadCheck check = check_cad_file(step.string());
  EXPECT_EQ(check.solids, c.model.buildings.size() + 1);
  for (const Finding& f : check.findings) ADD_FAILURE() << f.message;
  const auto v = test::run_citymorph("validate " + step.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("VALID"), std::string::npos) << v.output;
  // The OBJ has the terrain as one object more.
  const std::string text = test::read_file(obj);
  EXPECT_NE(text.find("\no terrain\n"), std::string::npos);
}

// labels: external
TEST(Terrain, NycOsmFlatBasesAreAtTheLowestTerrainUnderEachBuilding) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"nyc-osm-elevation/dtm.tif"});
  const fs::path dir = test::scratch_dir();
  const fs::path stl = dir / "flat.stl";
  const test::Converted c = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    nyc_terrain(p, 150);
    p.flat_bases = "on";
  }, {stl.string()});
  ASSERT_TRUE(c.model.terrain);
  const auto solids = stl_triangles(stl);
  std::size_t buildings = 0;
  for (const Building& b : c.model.buildings) {
    double lowest = 1e300;
    for_each_ring(b.footprint, [&](const Ring& r) {
      for (const Point& p : r) lowest = std::min(lowest, c.model.terrain->z_at(p));
    });
    EXPECT_DOUBLE_EQ(b.base, lowest) << b.id;
    ++buildings;
  }
  // Every building solid's floor is one level: its lowest vertices, at its base, from the file.
  for (const auto& [name, triangles] : solids) {
    if (name == "terrain") continue;
    double low = 1e300;
    for (const Triangle& tr : triangles)
      for (const auto& p : tr) low = std::min(low, p[2]);
    std::size_t floor_triangles = 0;
    for (const Triangle& tr : triangles)
      floor_triangles += tr[0][2] == low && tr[1][2] == low && tr[2][2] == low;
    EXPECT_GT(floor_triangles, 0u) << name;
  }
  EXPECT_GT(buildings, 10u);
  // Each solid is closed by itself (they stand in the slab, so the file as a whole is not one surface): every edge
  // of its triangles used once each way.
  for (const auto& [name, triangles] : solids) {
    std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> uses;
    for (const Triangle& tr : triangles)
      for (int k = 0; k < 3; ++k) ++uses[{tr[k], tr[(k + 1) % 3]}];
    std::size_t open = 0;
    for (const auto& [edge, n] : uses) {
      const auto back = uses.find({edge.second, edge.first});
      open += n != 1 || back == uses.end() || back->second != 1;
    }
    EXPECT_EQ(open, 0u) << name;
  }
}

// labels: external
TEST(Terrain, NycOsmFluidAboveTheTerrainReadsBackAndMeshes) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"nyc-osm-elevation/dtm.tif"});
  const fs::path dir = test::scratch_dir();
  const fs::path step = dir / "fluid.step";
  const test::Converted c = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    nyc_terrain(p, 150);
    p.body = "fluid";
  }, {step.string()});
  expect_fluid(c, step, false);
}

// The DTM is missing where it must be: an error naming the shortfall, and no-data inside is filled (520).
TEST(Terrain, ADtmThatDoesNotCoverTheDomainIsAnErrorAndNoDataIsFilled) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"nyc-osm-elevation/dtm.tif"});
  const fs::path dir = test::scratch_dir();
  const std::string nyc = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp");
  const std::string dtm = test::shared_data("nyc-osm-elevation/dtm.tif");
  const auto r = test::run_citymorph("convert " + nyc + " --height-field height_m --region-center=" + kNycCentre +
                                     " --region-radius 150 --terrain dtm --dtm " + dtm + " -o " + (dir / "a.stl").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("does not cover the flow domain"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--terrain-pad"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "a.stl"));
  // A copy of the DTM with a 60 x 60 m hole of no-data in the middle of the district.
  const fs::path holed = dir / "holed.tif";
  GDALAllRegister();
  {
    GDALDatasetUniquePtr src(GDALDataset::Open(dtm.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    GDALDatasetUniquePtr copy(GetGDALDriverManager()->GetDriverByName("GTiff")->CreateCopy(holed.c_str(), src.get(), false, nullptr, nullptr, nullptr));
    // The pixel of the district's centre.
    OGRSpatialReference lonlat, utm;
    lonlat.importFromEPSG(4326);
    lonlat.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    utm.importFromEPSG(32618);
    utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&lonlat, &utm));
    double x = -74.0041, y = 40.7359, geo[6];
    ASSERT_TRUE(ct->Transform(1, &x, &y));
    copy->GetGeoTransform(geo);
    const int px = static_cast<int>((x - geo[0]) / geo[1]) - 30, py = static_cast<int>((y - geo[3]) / geo[5]) - 30;
    std::vector<float> nodata(60 * 60, -9999.0f);
    ASSERT_EQ(copy->GetRasterBand(1)->RasterIO(GF_Write, px, py, 60, 60, nodata.data(), 60, 60, GDT_Float32, 0, 0), CE_None);
  }
  Params p;
  p.height_field = "height_m";
  nyc_terrain(p, 150);
  p.terrain = holed.string();
  const test::Converted c = test::convert({nyc}, p, {(dir / "b.stl").string()});
  std::size_t filled = 0;
  for (const Finding& f : c.report.findings) filled += f.code == Code::terrain_filled;
  EXPECT_EQ(filled, 1u);
  EXPECT_GT(count(c.report, "terrain", "filled_area"), 1000);
  expect_surface_check(dir / "b.stl");
}

// labels: external
TEST(Terrain, ASteepSlopeUnderABlockIsClosedValidWarnedAndTheFluidMeshes) {
  const fs::path dir = test::scratch_dir();
  const test::SteepSlope s = test::steep_slope(dir);
  Params p;
  p.terrain = s.dtm;
  p.max_slope = 15;
  p.simplify = "none";  // the footprints as drawn: 20 m wide, 4 m of slope each
  p.cell_size = 32;     // a coarse mesh: gmsh meshes the fluid in 3D within seconds
  const fs::path stl = dir / "steep.stl", step = dir / "steep.step", fluid = dir / "fluid.step";
  const test::Converted c = test::convert({s.footprints}, p, {stl.string(), step.string()});
  ASSERT_EQ(c.model.buildings.size(), 6u);
  std::size_t steep = 0;
  for (const Finding& f : c.report.findings) steep += f.code == Code::terrain_steep;
  EXPECT_EQ(steep, 6u);
  const Terrain& t = *c.model.terrain;
  for (const Building& b : c.model.buildings) {
    // Each roof at its ground (the lowest terrain on its outline) plus its height: 20% over 20 m is 4 m of slope.
    double low = 1e300, high = -1e300;
    for (const Point& q : b.footprint.outer_boundary()) low = std::min(low, t.z_at(q)), high = std::max(high, t.z_at(q));
    EXPECT_NEAR(high - low, 4.0, 0.01);
    EXPECT_GT(b.base + b.height, high + 1);
  }
  expect_surface_check(stl);
  expect_on_terrain(stl);
  const auto v = test::run_citymorph("validate " + step.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  p.body = "fluid";
  const test::Converted f = test::convert({s.footprints}, p, {fluid.string()});
  expect_fluid(f, fluid, true);
}

}  // namespace
}  // namespace citymorph::io
