// Written footprints overlay the input in its CRS and are the same bytes every time.
#include "io/footprint_writer.h"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <fstream>
#include <iterator>

#include "io/frame.h"
#include "io/ogr_reader.h"
#include "tests/support/test_support.h"
#include "tests/support/files.h"

namespace citymorph::io {
namespace {

std::unique_ptr<GDALDataset> open(const std::string& path) {
  return std::unique_ptr<GDALDataset>(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR));
}

// The largest distance, in source CRS units, between a building's vertices taken back to the source
// CRS and the vertices of the matching feature in the written file.
double max_vertex_shift(const CityModel& model, const std::string& written) {
  auto ds = open(written);
  OGRLayer* layer = ds->GetLayer(0);
  EXPECT_EQ(layer->GetFeatureCount(), static_cast<GIntBig>(model.buildings.size()));
  const FrameTransform tf(model.frame);
  double worst = 0;
  for (const Building& b : model.buildings) {
    OGRFeatureUniquePtr f(layer->GetNextFeature());
    if (!f) return 1e300;
    const OGRLinearRing* ring = f->GetGeometryRef()->toPolygon()->getExteriorRing();
    const Ring& outer = b.footprint.outer_boundary();
    EXPECT_EQ(static_cast<std::size_t>(ring->getNumPoints()), outer.size() + 1);  // closed in the file
    for (std::size_t i = 0; i < outer.size() && i < static_cast<std::size_t>(ring->getNumPoints()); ++i) {
      double x, y;
      tf.to_source(outer[i], x, y);
      worst = std::max(worst, std::hypot(x - ring->getX(i), y - ring->getY(i)));
    }
  }
  return worst;
}

// The same for the input file itself: the first vertex of every feature, matched by source id.
double max_shift_from_input(const CityModel& model, const std::string& input) {
  auto ds = open(input);
  OGRLayer* layer = ds->GetLayer(0);
  const FrameTransform tf(model.frame);
  double worst = 0;
  for (const Building& b : model.buildings) {
    const std::string& id = b.sources[0].feature;
    OGRFeatureUniquePtr f(layer->GetFeature(std::stoll(id.substr(id.find(':') + 1))));
    const OGRGeometry* g = f->GetGeometryRef();
    if (wkbFlatten(g->getGeometryType()) == wkbMultiPolygon) g = g->toMultiPolygon()->getGeometryRef(b.sources[0].part);
    const OGRLinearRing* ring = g->toPolygon()->getExteriorRing();
    double best = 1e300;  // the reader may have turned the ring around: match the nearest vertex
    double x, y;
    tf.to_source(b.footprint.outer_boundary()[0], x, y);
    for (int i = 0; i < ring->getNumPoints(); ++i) best = std::min(best, std::hypot(x - ring->getX(i), y - ring->getY(i)));
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(FootprintWriter, GeographicInputIsWrittenBackInLonLat) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const std::string in = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp");
  Params p;
  p.height_field = "height_m";
  p.default_height = 10;
  Report r;
  CityModel m = read_footprints({in}, p, r);
  const std::string out = (test::scratch_dir() / "nyc.geojson").string();
  write_footprints(m, out);
  const double shift_deg = std::max(max_vertex_shift(m, out), max_shift_from_input(m, in));
  std::printf("nyc round trip: largest vertex shift %.3g degrees\n", shift_deg);
  EXPECT_LT(shift_deg, 1e-9);  // about 0.1 mm

  auto ds = open(out);
  OGRLayer* l = ds->GetLayer(0);
  ASSERT_TRUE(l->GetSpatialRef());
  EXPECT_TRUE(l->GetSpatialRef()->IsGeographic());
  OGRFeatureUniquePtr f(l->GetNextFeature());
  EXPECT_EQ(f->GetFieldAsInteger("id"), m.buildings[0].id);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("height"), m.buildings[0].height);
  char** sources = f->GetFieldAsStringList("sources");
  ASSERT_TRUE(sources && sources[0]);
  EXPECT_EQ(std::string(sources[0]), m.buildings[0].sources[0].feature);
}

TEST(FootprintWriter, ProjectedInputInEveryFormatIsDeterministic) {
  Report r;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, Params{}, r);
  const auto dir = test::scratch_dir();
  for (const char* ext : {".geojson", ".shp", ".gpkg"}) {
    // The layer is named after the file, so determinism is checked by writing the same path twice.
    const std::string a = (dir / (std::string("a") + ext)).string();
    write_footprints(m, a);
    const std::string first = test::read_file(a);
    write_footprints(m, a);  // overwriting an existing file works
    EXPECT_TRUE(test::read_file(a) == first) << ext << ": bytes differ between two writes";
    auto ds = open(a);
    ASSERT_TRUE(ds) << a;
    OGRLayer* l = ds->GetLayer(0);
    EXPECT_EQ(l->GetFeatureCount(), static_cast<GIntBig>(m.buildings.size())) << ext;
    OGRSpatialReference utm33;
    utm33.importFromEPSG(32633);
    ASSERT_TRUE(l->GetSpatialRef()) << ext;
    EXPECT_TRUE(l->GetSpatialRef()->IsSame(&utm33)) << ext;
  }
  EXPECT_NE(test::read_file((dir / "a.shp").string()).size(), 0u);
  EXPECT_LT(max_vertex_shift(m, (dir / "a.gpkg").string()), 1e-6);
  EXPECT_LT(max_shift_from_input(m, CITYMORPH_SAMPLE), 1e-6);
}

TEST(FootprintWriter, ACrsWithoutAnAuthorityCodeGoesToGeoJsonAsLonLat) {
  Report r;
  CityModel m = read_footprints({CITYMORPH_SAMPLE}, Params{}, r);
  // A transverse Mercator no registry knows: GeoJSON could not name it.
  OGRSpatialReference custom;
  custom.SetProjCS("a local grid");
  custom.SetWellKnownGeogCS("WGS84");
  custom.SetTM(0, 15.123, 0.9999, 500000, 0);
  custom.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  ASSERT_NE(custom.AutoIdentifyEPSG(), OGRERR_NONE);
  char* wkt = nullptr;
  custom.exportToWkt(&wkt);
  m.frame.source_crs_wkt = wkt;
  CPLFree(wkt);
  const std::string out = (test::scratch_dir() / "custom.geojson").string();
  write_footprints(m, out);

  auto ds = open(out);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_TRUE(layer->GetSpatialRef());
  ASSERT_TRUE(layer->GetSpatialRef()->IsGeographic());
  std::unique_ptr<OGRCoordinateTransformation> back(OGRCreateCoordinateTransformation(layer->GetSpatialRef(), &custom));
  ASSERT_TRUE(back);
  const FrameTransform tf(m.frame);
  double worst = 0;
  for (const Building& b : m.buildings) {
    OGRFeatureUniquePtr f(layer->GetNextFeature());
    ASSERT_TRUE(f);
    const OGRLinearRing* ring = f->GetGeometryRef()->toPolygon()->getExteriorRing();
    for (int i = 0; i + 1 < ring->getNumPoints(); ++i) {
      double x = ring->getX(i), y = ring->getY(i), sx, sy;
      ASSERT_TRUE(back->Transform(1, &x, &y));
      double best = 1e300;  // RFC 7946 may turn rings around: match the nearest vertex
      for (const Point& p : b.footprint.outer_boundary()) {
        tf.to_source(p, sx, sy);
        best = std::min(best, std::hypot(x - sx, y - sy));
      }
      worst = std::max(worst, best);
    }
  }
  std::printf("custom CRS through lon/lat GeoJSON: largest vertex shift %.3g m\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(FootprintWriter, RefusesUnknownFormats) {
  EXPECT_FALSE(is_footprint_output("city.dxf"));
  EXPECT_TRUE(is_footprint_output("city.GeoJSON"));
  CityModel m;
  EXPECT_THROW(write_footprints(m, "city.dxf"), std::runtime_error);
}

}  // namespace
}  // namespace citymorph::io
