// Reading every real dataset in ../shared/data: `info` counts and the local frame.
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <memory>

#include "core/geometry_stats.h"
#include "tools/cli/summary.h"
#include "io/ogr_reader.h"
#include "tests/support/test_support.h"
#include "tools/pipeline/convert_pipeline.h"

namespace citymorph::io {
namespace {

using test::shared_data;

struct Read {
  CityModel model;
  Report report;
  InputSummary total;
};

// What `citymorph info` reads and finds.
Read info(const std::vector<std::string>& paths, Params params = {}) {
  Read r;
  info_pipeline(params, paths).run(r.model, r.report);
  r.total = summarize_inputs(r.model, r.report).back();
  return r;
}

std::size_t findings_with(const Report& r, Code code) {
  return std::count_if(r.findings.begin(), r.findings.end(), [code](const Finding& f) { return f.code == code; });
}

TEST(ReadDatasets, NycOsmShapefile) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  Read r = info({shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp")});
  EXPECT_EQ(r.total.features, 1520u);
  EXPECT_EQ(r.total.polygons, 1520u);
  EXPECT_TRUE(r.model.frame.geographic);
  EXPECT_FALSE(r.model.frame.crs_assumed);
  EXPECT_EQ(r.total.with_height, 1509u);  // height_m present on 1,509 (SOURCE.txt)
  EXPECT_NEAR(r.total.height_min, 2.7, 1e-6);
  EXPECT_NEAR(r.total.height_max, 69.4, 1e-4);
  EXPECT_EQ(r.report.error_count(), 0u);
  // The local frame is centred: coordinates of a 1 km x 2.6 km extract stay within a few km.
  EXPECT_LT(std::abs(r.total.min_x), 2000);
  EXPECT_LT(std::abs(r.total.max_y), 2000);
}

TEST(ReadDatasets, NycOsmPbf) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/nyc.osm.pbf"});
  Params p;
  p.layer = "multipolygons";
  p.where = "building IS NOT NULL";
  Read r = info({shared_data("nyc-osm-valhalla/nyc.osm.pbf")}, p);
  EXPECT_EQ(r.total.features, 1520u);
  EXPECT_EQ(r.report.inputs.at(0).driver, "OSM");
}

TEST(ReadDatasets, NycLowerManhattanWithWhere) {
  CITYMORPH_NEEDS_DATA({"nyc-lower-manhattan/buildings.shp"});
  Read all = info({shared_data("nyc-lower-manhattan/buildings.shp")});
  EXPECT_EQ(all.total.features, 646u);
  Params p;
  p.where = "type='building'";
  Read b = info({shared_data("nyc-lower-manhattan/buildings.shp")}, p);
  EXPECT_EQ(b.total.features, 645u);
  EXPECT_GT(b.total.polygons, b.total.features);  // MultiPolygon records give one building per part
  auto features_with_holes = [](const CityModel& m) {
    std::set<std::string> ids;
    for (const Building& bu : m.buildings) {
      EXPECT_EQ(bu.sources.size(), 1u);
      if (bu.footprint.number_of_holes()) ids.insert(bu.sources[0].feature);
    }
    return ids.size();
  };
  // SOURCE.txt: 9 with holes, one of them the 'ground' plate: 1.7 km2, larger than any building, rejected (912).
  EXPECT_EQ(features_with_holes(all.model), 8u);
  EXPECT_EQ(all.report.source("buildings:645").overall(), FateKind::rejected);
  EXPECT_EQ(findings_with(all.report, Code::input_implausible_geometry), 1u);
  EXPECT_EQ(features_with_holes(b.model), 8u);
}

// labels: slow
TEST(ReadDatasets, BostonReportsItsNineInvalidPolygons) {
  CITYMORPH_NEEDS_DATA({"boston-osgearth/boston_buildings_utm19.shp"});
  Params p;
  p.floors_field = "STORY_HT_";
  Read r = info({shared_data("boston-osgearth/boston_buildings_utm19.shp")}, p);
  EXPECT_EQ(r.total.features, 22192u);
  EXPECT_FALSE(r.model.frame.geographic);
  std::set<std::string> invalid;
  for (const Finding& f : r.report.findings)
    if (f.severity == Severity::error) {
      EXPECT_TRUE(f.code == Code::ring_too_few_points || f.code == Code::ring_self_intersection) << f.message;
      invalid.insert(f.sources.at(0));
    }
  const std::set<std::string> expected = {
      "boston_buildings_utm19:7672",  "boston_buildings_utm19:7799",  "boston_buildings_utm19:8519",
      "boston_buildings_utm19:11201", "boston_buildings_utm19:18292", "boston_buildings_utm19:18491",
      "boston_buildings_utm19:18964", "boston_buildings_utm19:21689", "boston_buildings_utm19:21850"};
  EXPECT_EQ(invalid, expected);
  EXPECT_GT(findings_with(r.report, Code::ring_repeated_vertex), 400u);
  // Storeys x 3 m where STORY_HT_ > 0; 0 means unknown.
  EXPECT_EQ(r.total.with_height, 22192u - 3995u);
}

// labels: slow
TEST(ReadDatasets, HancockTilesAreGeographicWithoutPrj) {
  CITYMORPH_NEEDS_DATA({"hancock-ms"});
  const char* tiles[][2] = {{"ne", "8432"}, {"nw", "3302"}, {"se", "26447"}, {"sw", "2842"}};
  std::vector<std::string> paths;
  for (auto& t : tiles) {
    const std::string path = shared_data(std::string("hancock-ms/footprints_") + t[0] + ".shp");
    paths.push_back(path);
    Read r = info({path});
    EXPECT_EQ(r.total.features, std::stoul(t[1])) << t[0];
    EXPECT_TRUE(r.model.frame.geographic);
    EXPECT_TRUE(r.model.frame.crs_assumed);
    EXPECT_EQ(findings_with(r.report, Code::input_crs_assumed), 1u);
  }
  Read all = info(paths);  // the four tiles form one model
  EXPECT_EQ(all.total.features, 41023u);
  EXPECT_EQ(all.report.inputs.size(), 4u);
}

// Areas in a UTM 16N reference computed by PROJ through OGR.
std::vector<double> utm16_areas(const std::string& path) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR));
  OGRSpatialReference wgs84, utm;
  wgs84.SetWellKnownGeogCS("WGS84");
  utm.importFromEPSG(32616);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs84, &utm));
  std::vector<double> areas;
  for (auto& f : ds->GetLayer(0)) {
    std::unique_ptr<OGRGeometry> g(f->GetGeometryRef()->clone());
    g->transform(ct.get());
    areas.push_back(g->toPolygon()->get_Area());
  }
  return areas;
}

// labels: slow
TEST(ReadDatasets, HancockAreasAgreeWithUtm16N) {
  CITYMORPH_NEEDS_DATA({"hancock-ms"});
  for (const char* tile : {"nw", "sw"}) {
    const std::string path = shared_data(std::string("hancock-ms/footprints_") + tile + ".shp");
    Read r = info({path});
    const std::vector<double> reference = utm16_areas(path);
    ASSERT_EQ(reference.size(), r.model.buildings.size());
    double ours = 0, theirs = 0, worst = 0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
      const double a = footprint_area(r.model.buildings[i].footprint);
      ours += a;
      theirs += reference[i];
      worst = std::max(worst, std::abs(a - reference[i]) / reference[i]);
    }
    std::printf("hancock %s: total area %.1f m2 (UTM 16N %.1f m2), worst relative difference %.5f%%\n", tile, ours,
                theirs, worst * 100);
    EXPECT_LT(std::abs(ours - theirs) / theirs, 1e-3);
    EXPECT_LT(worst, 1e-3);
  }
}

TEST(ReadDatasets, SwellendamShapefileAndGeoPackage) {
  CITYMORPH_NEEDS_DATA({"swellendam-qgis/derived/swellendam_buildings.shp", "swellendam-qgis/training_data.gpkg"});
  Read shp = info({shared_data("swellendam-qgis/derived/swellendam_buildings.shp")});
  EXPECT_EQ(shp.total.features, 4708u);
  Params p;
  p.layer = "buildings";
  Read gpkg = info({shared_data("swellendam-qgis/training_data.gpkg")}, p);
  EXPECT_EQ(gpkg.total.features, 4708u);
  EXPECT_EQ(gpkg.total.polygons, 4708u);
  EXPECT_TRUE(gpkg.model.frame.geographic);
  EXPECT_EQ(gpkg.report.inputs.at(0).driver, "GPKG");
}

TEST(ReadDatasets, SwellendamDirtyLevelsAreRejectedWithTheirText) {
  CITYMORPH_NEEDS_DATA({"swellendam-qgis/training_data.gpkg"});
  Params p;
  p.layer = "buildings";
  p.floors_field = "building:levels";
  CityModel m;
  Report r;
  m = read_footprints({shared_data("swellendam-qgis/training_data.gpkg")}, p, r);
  std::size_t brick = 0;
  for (const Finding& f : r.findings)
    if (f.code == Code::input_bad_height && f.message.find("'brick'") != std::string::npos) ++brick;
  EXPECT_GE(brick, 1u);
  EXPECT_EQ(r.count(FateKind::kept) + r.count(FateKind::rejected), 4708u);
  EXPECT_EQ(m.buildings.size(), r.count(FateKind::kept));
}

// labels: slow
TEST(ReadDatasets, TudCampusGeoJson) {
  CITYMORPH_NEEDS_DATA({"city4cfd/tudcampus.geojson"});
  Read r = info({shared_data("city4cfd/tudcampus.geojson")});
  EXPECT_EQ(r.total.features, 1529u);
  EXPECT_EQ(r.total.polygons, 1530u);
  EXPECT_FALSE(r.model.frame.geographic);
  EXPECT_NE(r.model.frame.source_crs_name.find("Amersfoort"), std::string::npos);
}

// GDAL's virtual file systems: a file in memory, and one inside a zip archive, are read like any file; a missing
// one is the usual input error.
TEST(ReadVirtual, FilesInMemoryAndInsideAZipAreRead) {
  const std::string geojson =
      R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32633"}},)"
      R"("features":[{"type":"Feature","properties":{"height":12},"geometry":{"type":"Polygon","coordinates":)"
      R"([[[500000,5000000],[500010,5000000],[500010,5000010],[500000,5000010],[500000,5000000]]]}}]})";
  const std::string zip = (test::scratch_dir() / "city.zip").string();
  for (const std::string& path : {std::string("/vsimem/citymorph-test.geojson"), "/vsizip/" + zip + "/city.geojson"}) {
    VSILFILE* f = VSIFOpenL(path.c_str(), "wb");
    ASSERT_NE(f, nullptr) << path;
    VSIFWriteL(geojson.data(), 1, geojson.size(), f);
    VSIFCloseL(f);
    Report r;
    const CityModel m = read_footprints({path}, Params{}, r);
    ASSERT_EQ(m.buildings.size(), 1u) << path;
    EXPECT_NEAR(footprint_area(m.buildings[0].footprint), 100, 1e-9) << path;
  }
  VSIUnlink("/vsimem/citymorph-test.geojson");
  Report r;
  try {
    read_footprints({"/vsimem/citymorph-missing.geojson"}, Params{}, r);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace citymorph::io
