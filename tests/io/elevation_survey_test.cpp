#include "io/elevation_survey.h"

#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "core/errors.h"
#include "io/gdal_util.h"
#include "tests/support/files.h"
#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

constexpr double kX0 = 583000, kY0 = 4507000;  // UTM 18N, the raster's north-west corner
constexpr int kSize = 80;                       // pixels of 1 m

// A GeoTIFF of `kSize` x `kSize` 1 m pixels from the corner (kX0, kY0), each `z(x, y)` at its centre (UTM);
// `epsg` 0 writes no CRS.
void write_raster(const std::string& path, const std::function<double(double, double)>& z, int epsg = 32618,
                  const char* unit = nullptr, double nodata = -9999) {
  ensure_gdal();
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDatasetUniquePtr ds(gtiff->Create(path.c_str(), kSize, kSize, 1, GDT_Float32, nullptr));
  double geo[6] = {kX0, 1, 0, kY0, 0, -1};
  ds->SetGeoTransform(geo);
  if (epsg) {
    OGRSpatialReference srs;
    srs.importFromEPSG(epsg);
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(nodata);
  if (unit) band->SetUnitType(unit);
  std::vector<float> values(kSize * kSize);
  for (int r = 0; r < kSize; ++r)
    for (int c = 0; c < kSize; ++c) values[r * kSize + c] = static_cast<float>(z(kX0 + c + 0.5, kY0 - r - 0.5));
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, kSize, kSize, values.data(), kSize, kSize, GDT_Float32, 0, 0), CE_None);
}

// The ground: 10 m rising 2% eastwards. A building on [30, 52] x [-50, -34] m from the corner, its roof at 20 m above
// the ground under its centre; the survey is noiseless, its DSM is the roof there and the ground elsewhere.
double ground(double x, double) { return 10 + 0.02 * (x - kX0); }
bool on_building(double x, double y) {
  return x > kX0 + 30 && x < kX0 + 52 && y > kY0 - 50 && y < kY0 - 34;
}
double surface(double x, double y) { return on_building(x, y) ? ground(kX0 + 41, 0) + 20 : ground(x, y); }

SurveyPolygon building(double dx = 0) {
  return {{{kX0 + 30 + dx, kY0 - 50}, {kX0 + 52 + dx, kY0 - 50}, {kX0 + 52 + dx, kY0 - 34}, {kX0 + 30 + dx, kY0 - 34}}};
}

OGRSpatialReference crs(int epsg) {
  OGRSpatialReference srs;
  srs.importFromEPSG(epsg);
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

struct Files {
  std::string dsm, dtm;
};

Files survey_files(const std::function<double(double, double)>& dsm = surface, const char* unit = nullptr,
                   double scale = 1) {
  const auto dir = test::scratch_dir();
  Files f{(dir / "dsm.tif").string(), (dir / "dtm.tif").string()};
  write_raster(f.dsm, [&](double x, double y) { return dsm(x, y) * scale; }, 32618, unit);
  write_raster(f.dtm, [&](double x, double y) { return ground(x, y) * scale; }, 32618, unit);
  return f;
}

Params survey_params(const Files& f) {
  Params p;
  p.dsm = f.dsm;
  p.dtm = f.dtm;
  return p;
}

SurveyResult measure_one(const Params& params, const SurveyPolygon& footprint, const OGRSpatialReference& srs) {
  const ElevationSurvey survey(params);
  const std::vector<SurveyResult> r = survey.measure({footprint}, srs);
  EXPECT_EQ(r.size(), 1u);
  return r.front();
}

TEST(ElevationSurvey, AFlatRoofOverTheDtmIsItsHeightAndGround) {
  const Files f = survey_files();
  Params p = survey_params(f);
  const SurveyResult r = measure_one(p, building(), crs(32618));
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.height, 20, 0.02);
  EXPECT_NEAR(*r.ground, ground(kX0 + 41, 0), 0.02);
  EXPECT_EQ(r.kind, RoofKind::flat);
}

TEST(ElevationSurvey, FootprintsInAnotherCrsAreTransformedExactly) {
  const Files f = survey_files();
  Params p = survey_params(f);
  // The same building in WGS 84 lon/lat.
  const OGRSpatialReference utm = crs(32618), lonlat = crs(4326);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&utm, &lonlat));
  SurveyPolygon b = building();
  for (auto& xy : b.front()) ASSERT_TRUE(ct->Transform(1, &xy[0], &xy[1]));
  ASSERT_LT(std::abs(b.front()[0][0]), 180);
  const SurveyResult r = measure_one(p, b, lonlat);
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.height, 20, 0.02);
}

TEST(ElevationSurvey, ARasterInFeetGivesMetres) {
  const Files f = survey_files(surface, "ft", 1 / 0.3048);
  Params p = survey_params(f);
  const SurveyResult r = measure_one(p, building(), crs(32618));
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.height, 20, 0.02);
  EXPECT_NEAR(*r.ground, ground(kX0 + 41, 0), 0.02);
  // Told the unit is metres, the same file gives heights 3.28 times as large.
  p.elevation_unit = "m";
  EXPECT_NEAR(*measure_one(p, building(), crs(32618)).height, 20 / 0.3048, 0.05);
}

TEST(ElevationSurvey, AFootprintShiftedAgainstTheRasterKeepsItsHeight) {
  const Files f = survey_files();
  Params p = survey_params(f);
  for (double shift : {0.8, -0.8}) {
    const SurveyResult r = measure_one(p, building(shift), crs(32618));
    ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
    EXPECT_NEAR(*r.height, 20, 0.05) << "shift " << shift;
  }
}

TEST(ElevationSurvey, ARoofWithMostlyNoDataStillHasAHeightAndOneWithOnlyNoDataHasNone) {
  // 60% of the roof's pixels no-data (a striped glass roof).
  Files f = survey_files([](double x, double y) {
    return on_building(x, y) && static_cast<int>(std::floor(x - kX0)) % 5 < 3 ? -9999 : surface(x, y);
  });
  Params p = survey_params(f);
  SurveyResult r = measure_one(p, building(), crs(32618));
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.height, 20, 0.05);

  f = survey_files([](double x, double y) { return on_building(x, y) ? -9999 : surface(x, y); });
  p.dsm = f.dsm;
  p.dtm = f.dtm;
  r = measure_one(p, building(), crs(32618));
  EXPECT_EQ(r.status, SurveyResult::Status::too_few_samples);
  EXPECT_FALSE(r.height);
  EXPECT_NE(r.reason.find("valid survey samples"), std::string::npos) << r.reason;
}

TEST(ElevationSurvey, ADsmAloneTakesTheGroundFromAroundTheBuilding) {
  const Files f = survey_files();
  Params p;
  p.dsm = f.dsm;
  const SurveyResult r = measure_one(p, building(), crs(32618));
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.ground, ground(kX0 + 41, 0), 0.05);
  EXPECT_NEAR(*r.height, 20, 0.05);
}

TEST(ElevationSurvey, ARasterThatCoversNoFootprintIsAnInputErrorNamingBothExtents) {
  const Files f = survey_files();
  Params p;
  p.dsm = f.dsm;
  const ElevationSurvey survey(p);
  SurveyPolygon far = building(5000);
  try {
    survey.measure({far}, crs(32618));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("covers none of the footprints"), std::string::npos) << what;
    EXPECT_NE(what.find("x 583000..583080"), std::string::npos) << what;
    EXPECT_NE(what.find("x 588030..588052"), std::string::npos) << what;
  }
}

TEST(ElevationSurvey, ARasterWithoutACrsNeedsOneGiven) {
  const auto dir = test::scratch_dir();
  const std::string dsm = (dir / "dsm.tif").string();
  write_raster(dsm, surface, 0);
  Params p;
  p.dsm = dsm;
  try {
    ElevationSurvey survey(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no CRS; give --elevation-crs"), std::string::npos) << e.what();
  }
  p.elevation_crs = "EPSG:32618";
  const SurveyResult r = measure_one(p, building(), crs(32618));
  EXPECT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
}

TEST(ElevationSurvey, PointCloudsAndDamagedFilesAreClearErrors) {
  const auto dir = test::scratch_dir();
  Params p;
  p.dsm = (dir / "survey.laz").string();
  std::ofstream(p.dsm) << "LASF";
  try {
    ElevationSurvey survey(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("convert the points to a GeoTIFF"), std::string::npos) << e.what();
  }
  // A GeoTIFF cut short: GDAL opens it, its pixels cannot be read.
  const Files f = survey_files();
  std::string bytes = test::read_file(f.dsm);
  p.dsm = (dir / "cut.tif").string();
  std::ofstream(p.dsm, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  try {
    ElevationSurvey survey(p);
    survey.measure({building()}, crs(32618));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.tif"), std::string::npos) << e.what();
  }
}

// Points in a CSV with LAS classes (1 unclassified, 2 ground, 6 building, 7 noise), two a square metre.
TEST(ElevationSurvey, ClassifiedPointsInACsvAreASurfaceAndAGround) {
  const auto dir = test::scratch_dir();
  const std::string csv = (dir / "points.csv").string();
  {
    std::ofstream out(csv);
    out << "x,y,z,classification\n";
    for (int r = 0; r < 2 * kSize; ++r)
      for (int c = 0; c < 2 * kSize; ++c) {
        const double x = kX0 + (c + 0.5) / 2, y = kY0 - (r + 0.5) / 2;
        out.precision(10);
        out << x << "," << y << "," << surface(x, y) << "," << (on_building(x, y) ? 6 : 2) << "\n";
        if (r == 40 && c == 82) out << x << "," << y << "," << 300 << ",7\n";  // a bird, classed noise
      }
  }
  Params p;
  p.dsm = csv;
  try {
    ElevationSurvey survey(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the points have no CRS; give --elevation-crs"), std::string::npos) << e.what();
  }
  p.elevation_crs = "EPSG:32618";
  const ElevationSurvey survey(p);
  ASSERT_EQ(survey.describe().size(), 2u);  // the surface and the ground
  EXPECT_NEAR(survey.describe()[0].pixel_size, 0.5, 1e-9);
  const SurveyResult r = measure_one(p, building(), crs(32618));
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.height, 20, 0.05);
  EXPECT_NEAR(*r.ground, ground(kX0 + 41, 0), 0.05);
}

TEST(ElevationSurvey, WindowsLargerThanTheMemoryAllowedAreRefusedBeforeReading) {
  Params p = survey_params(survey_files());
  p.threads = 1;
  p.max_memory = 8;
  const ElevationSurvey survey(p);
  // A footprint 1 km across: its window of about a million pixels needs more than 8 MB; the building's does not.
  const SurveyPolygon huge = {{{kX0 - 500, kY0 - 500}, {kX0 + 500, kY0 - 500}, {kX0 + 500, kY0 + 500}, {kX0 - 500, kY0 + 500}}};
  try {
    survey.measure({building(), huge}, crs(32618));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("above --max-memory 8 MB"), std::string::npos) << e.what();
  }
  EXPECT_EQ(survey.measure({building()}, crs(32618)).front().status, SurveyResult::Status::ok);
}

TEST(ElevationSurvey, TilesGivenTogetherAreOneRaster) {
  // The west and east halves of the DSM as two files.
  const auto dir = test::scratch_dir();
  const Files whole = survey_files();
  Params p;
  p.dtm = whole.dtm;
  std::string tiles;
  for (int half = 0; half < 2; ++half) {
    const std::string path = (dir / ("dsm" + std::to_string(half) + ".tif")).string();
    GDALDatasetUniquePtr src(GDALDataset::Open(whole.dsm.c_str(), GDAL_OF_RASTER));
    const char* args[] = {"-srcwin", half ? "40" : "0", "0", "40", "80", nullptr};
    GDALTranslateOptions* o = GDALTranslateOptionsNew(const_cast<char**>(args), nullptr);
    GDALClose(GDALTranslate(path.c_str(), GDALDataset::ToHandle(src.get()), o, nullptr));
    GDALTranslateOptionsFree(o);
    tiles += (tiles.empty() ? "" : ",") + path;
  }
  p.dsm = tiles;
  const SurveyResult r = measure_one(p, building(), crs(32618));
  ASSERT_EQ(r.status, SurveyResult::Status::ok) << r.reason;
  EXPECT_NEAR(*r.height, 20, 0.02);
}

}  // namespace
}  // namespace citymorph::io
