// Bad input gets a clear error or finding naming the file, the feature and the reason.
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "core/geometry_stats.h"
#include "io/ogr_reader.h"
#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;
// The nyc shapefile without its extension.
std::string nyc() {
  const std::string shp = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp");
  return shp.substr(0, shp.size() - 4);
}

// Copies the nyc shapefile into `dir` with the given sidecar extensions; returns the .shp path.
std::string copy_nyc(const fs::path& dir, std::initializer_list<const char*> extensions) {
  for (const char* ext : extensions) {
    fs::copy_file(nyc() + ext, dir / (std::string("nyc") + ext));
    fs::permissions(dir / (std::string("nyc") + ext), fs::perms::owner_write, fs::perm_options::add);
  }
  return (dir / "nyc.shp").string();
}

// The message of the InputError that reading `path` throws, or "" when it does not throw.
std::string input_error(const std::string& path, Params params = {}) {
  Report r;
  try {
    read_footprints({path}, params, r);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string square_feature(const std::string& properties) {
  return R"({"type":"Feature","properties":)" + properties +
         R"(,"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,0],[10,10],[0,10],[0,0]]]}})";
}

std::string feature_collection(const std::vector<std::string>& features) {
  std::string s = R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32633"}},"features":[)";
  for (std::size_t i = 0; i < features.size(); ++i) s += (i ? "," : "") + features[i];
  return s + "]}";
}

const Finding* finding_for(const Report& r, const std::string& source) {
  for (const Finding& f : r.findings)
    if (std::find(f.sources.begin(), f.sources.end(), source) != f.sources.end()) return &f;
  return nullptr;
}

TEST(BadInput, MissingFile) {
  const std::string msg = input_error("/nonexistent/city.shp");
  EXPECT_NE(msg.find("/nonexistent/city.shp"), std::string::npos);
  EXPECT_NE(msg.find("no such file"), std::string::npos);
}

TEST(BadInput, MissingShx) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const std::string shp = copy_nyc(test::scratch_dir(), {".shp", ".dbf", ".prj"});
  const std::string msg = input_error(shp);
  EXPECT_NE(msg.find(shp), std::string::npos) << msg;
  EXPECT_NE(msg.find("nyc.shx is missing"), std::string::npos) << msg;
}

TEST(BadInput, MissingDbf) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const std::string shp = copy_nyc(test::scratch_dir(), {".shp", ".shx", ".prj"});
  const std::string msg = input_error(shp);
  EXPECT_NE(msg.find(shp), std::string::npos) << msg;
  EXPECT_NE(msg.find("nyc.dbf is missing"), std::string::npos) << msg;
}

TEST(BadInput, TruncatedShpIsAnInputErrorUnlessSkipFailures) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const std::string shp = copy_nyc(test::scratch_dir(), {".shp", ".shx", ".dbf", ".prj"});
  fs::resize_file(shp, 50000);
  Params p;
  p.height_field = "height_m";
  // Unreadable features stop the run, naming the file and the count (ogr2ogr's convention).
  const std::string msg = input_error(shp, p);
  EXPECT_NE(msg.find(shp), std::string::npos) << msg;
  EXPECT_NE(msg.find(" of 1520 features cannot be read"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--skip-failures"), std::string::npos) << msg;
  // --skip-failures: findings, and the rest is read.
  p.skip_failures = "on";
  Report r;
  CityModel m = read_footprints({shp}, p, r);
  ASSERT_EQ(r.sources().size(), 1520u);  // every feature is accounted for
  std::size_t unreadable = 0;
  for (const Finding& f : r.findings)
    if (f.code == Code::input_unreadable) {
      ++unreadable;
      EXPECT_EQ(f.file, shp);
      EXPECT_NE(f.message.find("geometry cannot be read"), std::string::npos);
    }
  EXPECT_GT(unreadable, 1000u);
  EXPECT_GT(m.buildings.size(), 100u);
  EXPECT_EQ(r.count(FateKind::kept) + r.count(FateKind::rejected), 1520u);
}

TEST(BadInput, RepeatedIdsGetDistinctSourceIds) {
  const fs::path path = test::scratch_dir() / "dup.geojson";
  // GeoJSON features that share an "id": GDAL gives them the same FID.
  std::string a = square_feature(R"({"height":9})"), b = a, c = a;
  a.insert(1, R"("id":3,)");
  b.insert(1, R"("id":3,)");
  c.insert(1, R"("id":3,)");
  write_text(path, feature_collection({a, b, c}));
  Report r;
  const CityModel m = read_footprints({path.string()}, Params{}, r);
  ASSERT_EQ(r.sources().size(), 3u);
  EXPECT_EQ(r.sources()[0].id, "dup:3");
  EXPECT_EQ(r.sources()[1].id, "dup:3#2");
  EXPECT_EQ(r.sources()[2].id, "dup:3#3");
  for (const SourceRecord& s : r.sources()) EXPECT_EQ(s.fid, 3);  // the original id stays visible
  std::size_t warned = 0;
  for (const Finding& f : r.findings) warned += f.code == Code::input_duplicate_id && f.severity == Severity::warning;
  EXPECT_EQ(warned, 2u);
  EXPECT_EQ(m.buildings.size(), 3u);
}

TEST(BadInput, ImplausibleFootprintsAreRejectedAndTheRestRead) {
  const fs::path dir = test::scratch_dir();
  // A projected file: one square with a coordinate overwritten by a huge number.
  const std::string huge = R"({"type":"Feature","properties":{"height":9},"geometry":{"type":"Polygon","coordinates":)"
                           R"([[[0,0],[10,0],[1e12,10],[0,10],[0,0]]]}})";
  write_text(dir / "huge.geojson", feature_collection({square_feature(R"({"height":9})"), huge}));
  Report r;
  const CityModel m = read_footprints({(dir / "huge.geojson").string()}, Params{}, r);
  EXPECT_EQ(m.buildings.size(), 1u);
  EXPECT_EQ(r.source("huge:1").overall(), FateKind::rejected);
  const Finding* f = finding_for(r, "huge:1");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->code, Code::input_implausible_geometry);
  EXPECT_NE(f->message.find("no building is wider than 5 km"), std::string::npos) << f->message;

  // Lon/lat: one vertex's latitude became 0 (a building thousands of km long), another's longitude 1000.
  auto lonlat = [](const std::string& ring) {
    return R"({"type":"Feature","properties":{"height":9},"geometry":{"type":"Polygon","coordinates":[[)" + ring + "]]}}";
  };
  const std::string ok = lonlat("[4.37,52.0],[4.3703,52.0],[4.3703,52.0002],[4.37,52.0002],[4.37,52.0]");
  const std::string lat0 = lonlat("[4.37,52.0],[4.3703,52.0],[4.3703,0],[4.37,52.0002],[4.37,52.0]");
  const std::string lon1000 = lonlat("[4.37,52.0],[1000,52.0],[4.3703,52.0002],[4.37,52.0002],[4.37,52.0]");
  write_text(dir / "ll.geojson", R"({"type":"FeatureCollection","features":[)" + ok + "," + lat0 + "," + lon1000 + "]}");
  Report g;
  const CityModel mg = read_footprints({(dir / "ll.geojson").string()}, Params{}, g);
  EXPECT_EQ(mg.buildings.size(), 1u);
  EXPECT_EQ(finding_for(g, "ll:1")->code, Code::input_implausible_geometry);
  EXPECT_EQ(finding_for(g, "ll:2")->code, Code::input_implausible_geometry);
  EXPECT_NE(finding_for(g, "ll:2")->message.find("outside lon/lat range"), std::string::npos);
  // The frame is the good building's: the bad ones did not stretch it.
  EXPECT_LT(std::abs(CGAL::to_double(mg.buildings[0].footprint.outer_boundary()[0].x())), 100);
}

TEST(BadInput, PointAndLineLayers) {
  CITYMORPH_NEEDS_DATA({"shapefile/shapelib-eg"});
  for (const char* name : {"3dpoints.shp", "multipnt.shp", "pline.shp"}) {
    const std::string path = test::shared_data(std::string("shapefile/shapelib-eg/") + name);
    const std::string msg = input_error(path);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("footprints must be polygons"), std::string::npos) << msg;
  }
}

TEST(BadInput, EmptyLayerAndEmptySelection) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const fs::path dir = test::scratch_dir();
  write_text(dir / "empty.geojson", feature_collection({}));
  const std::string msg = input_error((dir / "empty.geojson").string());
  EXPECT_NE(msg.find("empty.geojson"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has no features"), std::string::npos) << msg;

  Params p;
  p.where = "osm_id = 'none'";
  const std::string none = input_error(nyc() + ".shp", p);
  EXPECT_NE(none.find("has no features matching --where"), std::string::npos) << none;
}

TEST(BadInput, AbsentHeightFieldNamesTheFields) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  Params p;
  p.height_field = "hoehe";
  const std::string msg = input_error(nyc() + ".shp", p);
  EXPECT_NE(msg.find("no field 'hoehe'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("height_m"), std::string::npos) << msg;  // lists what is there
}

// Code 909: GDAL reads a ring that does not close, but says so; the building is kept (closed) and the driver's
// message is a warning on the feature being read when it came. The GeoJSON driver parses ahead, so that is the
// first feature here, and the message says it may concern a later one.
TEST(BadInput, AReaderMessageAboutAFeatureIsWarning909) {
  const fs::path dir = test::scratch_dir();
  const std::string open_ring =
      R"({"type":"Feature","properties":{"h":9},"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,0],[10,10],[0,10]]]}})";
  write_text(dir / "open.geojson", feature_collection({square_feature(R"({"h":12})"), open_ring}));
  Params p;
  p.height_field = "h";
  Report r;
  const CityModel m = read_footprints({(dir / "open.geojson").string()}, p, r);
  EXPECT_EQ(m.buildings.size(), 2u);
  ASSERT_EQ(r.findings.size(), 1u);
  const Finding& f = r.findings[0];
  EXPECT_EQ(f.code, Code::input_reader_message);
  EXPECT_EQ(f.severity, Severity::warning);
  EXPECT_EQ(f.sources.size(), 1u);
  EXPECT_NE(f.message.find("Non closed ring"), std::string::npos) << f.message;
  EXPECT_NE(f.message.find("may concern a later one"), std::string::npos) << f.message;
  EXPECT_EQ(f.file, (dir / "open.geojson").string());
}

TEST(BadInput, NonNumericAndNegativeHeightsAreFindingsWithTheRawText) {
  const fs::path dir = test::scratch_dir();
  write_text(dir / "text.geojson",
             feature_collection({square_feature(R"({"h":"12"})"), square_feature(R"({"h":"brick"})"),
                                 square_feature(R"({"h":"1i"})"), square_feature(R"({"h":"-5"})"),
                                 square_feature(R"({"h":""})"), square_feature(R"({"h":null})"),
                                 square_feature(R"({"h":"nan"})")}));
  Params p;
  p.height_field = "h";
  Report r;
  CityModel m = read_footprints({(dir / "text.geojson").string()}, p, r);
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_EQ(m.buildings[0].height, 12.0);
  const struct {
    const char* source;
    Code code;
    const char* text;
  } expected[] = {{"text:1", Code::input_bad_height, "'h' = 'brick'"},
                  {"text:2", Code::input_bad_height, "'h' = '1i'"},
                  {"text:3", Code::input_bad_height, "'h' = '-5'"},
                  {"text:4", Code::input_bad_height, "'h' = ''"},
                  {"text:5", Code::input_no_height, "'h' is empty"},
                  {"text:6", Code::input_bad_height, "'h' = 'nan'"}};
  for (const auto& e : expected) {
    const Finding* f = finding_for(r, e.source);
    ASSERT_NE(f, nullptr) << e.source;
    EXPECT_EQ(f->code, e.code) << e.source;
    EXPECT_NE(f->message.find(e.text), std::string::npos) << f->message;
    EXPECT_EQ(f->file, (dir / "text.geojson").string());
    EXPECT_EQ(r.source(e.source).overall(), FateKind::rejected);
  }
}

TEST(BadInput, NumericNegativeAndZeroHeights) {
  const fs::path dir = test::scratch_dir();
  write_text(dir / "num.geojson", feature_collection({square_feature(R"({"h":-3.5})"), square_feature(R"({"h":0})"),
                                                      square_feature(R"({"h":7.25})")}));
  Params p;
  p.height_field = "h";
  Report r;
  CityModel m = read_footprints({(dir / "num.geojson").string()}, p, r);
  ASSERT_EQ(m.buildings.size(), 1u);
  EXPECT_NE(finding_for(r, "num:0")->message.find("'-3.5'"), std::string::npos);
  EXPECT_EQ(finding_for(r, "num:1")->code, Code::input_bad_height);

  // With --default-height the same buildings are kept, each with a warning.
  p.default_height = 9.0;
  Report r2;
  CityModel m2 = read_footprints({(dir / "num.geojson").string()}, p, r2);
  EXPECT_EQ(m2.buildings.size(), 3u);
  EXPECT_EQ(m2.buildings[0].height, 9.0);
  EXPECT_EQ(finding_for(r2, "num:0")->code, Code::input_height_defaulted);
  EXPECT_EQ(r2.error_count(), 0u);
}

TEST(BadInput, FloorsFieldFillsMissingHeights) {
  const fs::path dir = test::scratch_dir();
  write_text(dir / "fl.geojson", feature_collection({square_feature(R"({"h":null,"lv":4})"),
                                                     square_feature(R"({"h":20.5,"lv":2})")}));
  Params p;
  p.height_field = "h";
  p.floors_field = "lv";
  p.floor_height = 3.5;
  Report r;
  CityModel m = read_footprints({(dir / "fl.geojson").string()}, p, r);
  ASSERT_EQ(m.buildings.size(), 2u);
  EXPECT_EQ(m.buildings[0].height, 14.0);
  EXPECT_EQ(m.buildings[1].height, 20.5);
}

TEST(BadInput, MixedGeometriesRejectTheNonPolygons) {
  const fs::path dir = test::scratch_dir();
  write_text(dir / "mixed.geojson",
             feature_collection({square_feature(R"({"h":10})"),
                                 R"({"type":"Feature","properties":{"h":10},"geometry":{"type":"Point","coordinates":[1,2]}})",
                                 R"({"type":"Feature","properties":{"h":10},"geometry":null})"}));
  Params p;
  p.height_field = "h";
  Report r;
  CityModel m = read_footprints({(dir / "mixed.geojson").string()}, p, r);
  EXPECT_EQ(m.buildings.size(), 1u);
  EXPECT_EQ(finding_for(r, "mixed:1")->code, Code::input_unsupported_geometry);
  EXPECT_NE(finding_for(r, "mixed:1")->message.find("Point"), std::string::npos);
  EXPECT_EQ(finding_for(r, "mixed:2")->code, Code::input_empty_geometry);
}

TEST(BadInput, NanCoordinates) {
  const fs::path dir = test::scratch_dir();
  const std::string path = (dir / "nan.gpkg").string();
  {
    GDALAllRegister();
    std::unique_ptr<GDALDataset> ds(
        GetGDALDriverManager()->GetDriverByName("GPKG")->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference srs;
    srs.importFromEPSG(32633);
    OGRLayer* layer = ds->CreateLayer("nan", &srs, wkbPolygon, nullptr);
    OGRFieldDefn h("height", OFTReal);
    layer->CreateField(&h);
    for (double bad : {0.0, std::numeric_limits<double>::quiet_NaN()}) {
      OGRFeature f(layer->GetLayerDefn());
      f.SetField("height", 10.0);
      OGRLinearRing ring;
      ring.addPoint(0, 0);
      ring.addPoint(10, bad);
      ring.addPoint(10, 10);
      ring.addPoint(0, 10);
      ring.closeRings();
      OGRPolygon poly;
      poly.addRing(&ring);
      f.SetGeometry(&poly);
      ASSERT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
    }
  }
  Report r;
  CityModel m = read_footprints({path}, Params{}, r);
  EXPECT_EQ(m.buildings.size(), 1u);
  const Finding* f = finding_for(r, "nan:2");  // GeoPackage fids start at 1
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->code, Code::input_non_finite_coordinate);
  EXPECT_NE(f->message.find("vertex 1"), std::string::npos) << f->message;
  EXPECT_EQ(f->file, path);
}

// A one-square shapefile without a .prj, its square at (x, y).
// A square of side `size` at (x, y) in a shapefile without a .prj.
std::string shapefile_without_crs(const fs::path& dir, double x, double y, double size = 10) {
  const std::string path = (dir / "nocrs.shp").string();
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GetGDALDriverManager()->GetDriverByName("ESRI Shapefile")->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  OGRLayer* layer = ds->CreateLayer("nocrs", nullptr, wkbPolygon, nullptr);
  OGRFieldDefn h("height", OFTReal);
  layer->CreateField(&h);
  OGRFeature f(layer->GetLayerDefn());
  f.SetField("height", 10.0);
  OGRLinearRing ring;
  for (auto [dx, dy] : {std::pair{0.0, 0.0}, {size, 0.0}, {size, size}, {0.0, size}, {0.0, 0.0}})
    ring.addPoint(x + dx, y + dy);
  OGRPolygon poly;
  poly.addRing(&ring);
  f.SetGeometry(&poly);
  EXPECT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
  return path;
}

TEST(BadInput, NoCrsOutsideLonLatNeedsAssumeCrs) {
  const std::string path = shapefile_without_crs(test::scratch_dir(), 500000, 5800000);
  const std::string msg = input_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("give --assume-crs"), std::string::npos) << msg;
  Params p;
  p.assume_crs = "EPSG:32633";
  Report r;
  CityModel m = read_footprints({path}, p, r);
  EXPECT_EQ(m.buildings.size(), 1u);
  EXPECT_TRUE(m.frame.crs_assumed);
  EXPECT_FALSE(m.frame.geographic);
  EXPECT_NEAR(footprint_area(m.buildings[0].footprint), 100.0, 1e-9);
}

TEST(BadInput, GeoJsonWithoutItsProjectedCrsIsNotReadAsLonLat) {
  // A GeoJSON file without a "crs" member is lon/lat by definition; these numbers are UTM metres.
  const fs::path path = test::scratch_dir() / "lost_crs.geojson";
  write_text(path, R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"height":9},)"
                   R"("geometry":{"type":"Polygon","coordinates":[[[332131,4692761],[332128,4692756],)"
                   R"([332135,4692751],[332131,4692761]]]}}]})");
  const std::string msg = input_error(path.string());
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not lon/lat"), std::string::npos) << msg;
}

TEST(BadInput, NoCrsInsideLonLatIsGeographicWithAWarning) {
  const std::string path = shapefile_without_crs(test::scratch_dir(), 10.0, 50.0, 0.0002);  // 14 m by 22 m
  Report r;
  CityModel m = read_footprints({path}, Params{}, r);
  EXPECT_TRUE(m.frame.geographic);
  EXPECT_TRUE(m.frame.crs_assumed);
  ASSERT_EQ(r.findings.size(), 1u);
  EXPECT_EQ(r.findings[0].code, Code::input_crs_assumed);
  EXPECT_EQ(r.findings[0].severity, Severity::warning);
  EXPECT_NE(r.findings[0].message.find("lon/lat"), std::string::npos);
}

}  // namespace
}  // namespace citymorph::io
