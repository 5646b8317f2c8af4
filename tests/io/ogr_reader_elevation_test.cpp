// Heights from the nyc-osm-elevation survey against its truth (the footprints' own heights, which the reader is
// told to ignore).
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <map>

#include "io/gdal_util.h"
#include "io/ogr_reader.h"
#include "tests/support/test_support.h"
#include "tools/check/survey_truth.h"

namespace citymorph::io {
namespace {

const char* kFootprints = "nyc-osm-valhalla/derived/nyc_osm_buildings.shp";
const char* kDsm = "nyc-osm-elevation/dsm.tif";
const char* kDtm = "nyc-osm-elevation/dtm.tif";
const char* kTruth = "nyc-osm-elevation/truth.csv";

struct Scores {
  double flat_mae = 0, pitched_mae = 0, ground_mae = 0;
  double share_off = 0;  // of the buildings with a truth: off by more than 1 m, or without a survey height
  std::size_t flat = 0, pitched = 0, grounds = 0;
  std::map<long long, double> heights;
};

// Reads the footprints with heights from the survey only, and scores them against the truth.
Scores score(const Params& survey) {
  Params p = survey;
  p.height_source = "elevation";
  Report report;
  read_footprints({test::shared_data(kFootprints)}, p, report);
  const std::map<long long, check::SurveyTruth> truth = check::read_survey_truth(test::shared_data(kTruth));
  Scores s;
  std::size_t off = 0;
  for (const SourceRecord& src : report.sources()) {
    const auto t = truth.find(src.fid);
    if (t == truth.end()) continue;
    const HeightRecord* h = src.heights.empty() ? nullptr : &src.heights.front();
    if (!h || h->source != "elevation" || !h->metres) {
      ++off;
      continue;
    }
    const double e = std::abs(*h->metres - t->second.height);
    s.heights[src.fid] = *h->metres;
    off += e > 1;
    (t->second.pitched ? s.pitched_mae : s.flat_mae) += e;
    ++(t->second.pitched ? s.pitched : s.flat);
    if (h->ground) s.ground_mae += std::abs(*h->ground - t->second.ground), ++s.grounds;
  }
  s.flat_mae /= std::max<std::size_t>(1, s.flat);
  s.pitched_mae /= std::max<std::size_t>(1, s.pitched);
  s.ground_mae /= std::max<std::size_t>(1, s.grounds);
  s.share_off = static_cast<double>(off) / static_cast<double>(truth.size());
  std::printf("flat %zu MAE %.3f m, pitched %zu MAE %.3f m, off by > 1 m %.2f%%, ground %zu MAE %.3f m\n", s.flat,
              s.flat_mae, s.pitched, s.pitched_mae, 100 * s.share_off, s.grounds, s.ground_mae);
  return s;
}

void expect_targets(const Scores& s) {
  EXPECT_GT(s.flat, 1150u);
  EXPECT_GT(s.pitched, 300u);
  EXPECT_LE(s.flat_mae, 0.15);
  EXPECT_LE(s.pitched_mae, 0.5);
  EXPECT_LE(s.share_off, 0.02);
  EXPECT_LE(s.ground_mae, 0.3);
}

TEST(ReadFootprintsElevation, HeightsFromTheDsmAndDtmMeetTheTruth) {
  CITYMORPH_NEEDS_DATA({kFootprints, kDsm, kDtm, kTruth});
  Params p;
  p.dsm = test::shared_data(kDsm);
  p.dtm = test::shared_data(kDtm);
  const Scores s = score(p);
  expect_targets(s);
  EXPECT_GT(s.grounds, 1450u);
}

TEST(ReadFootprintsElevation, HeightsFromTheDsmAloneTakeTheGroundAroundTheBuildings) {
  CITYMORPH_NEEDS_DATA({kFootprints, kDsm, kTruth});
  Params p;
  p.dsm = test::shared_data(kDsm);
  const Scores s = score(p);
  expect_targets(s);
  EXPECT_GT(s.grounds, 1450u);
}

// A shared raster's first band whole, as it is stored (no-data as its value).
struct Band {
  int w = 0, h = 0;
  std::vector<float> values;
  double geo[6] = {};
  double nodata = 0;
  const OGRSpatialReference* srs = nullptr;
  GDALDatasetUniquePtr ds;
};

Band read_band(const char* relative) {
  ensure_gdal();
  Band b;
  b.ds.reset(GDALDataset::Open(test::shared_data(relative).c_str(), GDAL_OF_RASTER));
  b.w = b.ds->GetRasterXSize(), b.h = b.ds->GetRasterYSize();
  b.values.resize(static_cast<std::size_t>(b.w) * b.h);
  EXPECT_EQ(b.ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, b.w, b.h, b.values.data(), b.w, b.h, GDT_Float32, 0, 0),
            CE_None);
  b.ds->GetGeoTransform(b.geo);
  int has = 0;
  b.nodata = b.ds->GetRasterBand(1)->GetNoDataValue(&has);
  b.srs = b.ds->GetSpatialRef();
  return b;
}

// The nDSM made from the two (DSM - DTM, no-data where either has none) gives the same heights.
TEST(ReadFootprintsElevation, AnNdsmMadeFromTheTwoGivesTheSameHeights) {
  CITYMORPH_NEEDS_DATA({kFootprints, kDsm, kDtm, kTruth});
  const Band dsm = read_band(kDsm), dtm = read_band(kDtm);
  const int w = dsm.w, h = dsm.h;
  std::vector<float> a = dsm.values;
  const std::vector<float>& b = dtm.values;
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = (a[i] == dsm.nodata || b[i] == dtm.nodata) ? -9999.f : a[i] - b[i];
  const std::string path = (test::scratch_dir() / "ndsm.tif").string();
  GDALDatasetUniquePtr out(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), w, h, 1,
                                                                                    GDT_Float32, nullptr));
  double geo[6];
  std::copy(dsm.geo, dsm.geo + 6, geo);
  out->SetGeoTransform(geo);
  out->SetSpatialRef(dsm.srs);
  out->GetRasterBand(1)->SetNoDataValue(-9999);
  ASSERT_EQ(out->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, w, h, a.data(), w, h, GDT_Float32, 0, 0), CE_None);
  out.reset();

  Params both;
  both.dsm = test::shared_data(kDsm);
  both.dtm = test::shared_data(kDtm);
  const Scores reference = score(both);
  Params ndsm;
  ndsm.ndsm = path;
  const Scores s = score(ndsm);
  expect_targets({s.flat_mae, s.pitched_mae, 0, s.share_off, s.flat, s.pitched, 0, {}});
  EXPECT_NEAR(s.flat_mae, reference.flat_mae, 0.05);
  EXPECT_NEAR(s.pitched_mae, reference.pitched_mae, 0.1);
  std::size_t same = 0;
  for (const auto& [fid, height] : s.heights)
    if (const auto it = reference.heights.find(fid); it != reference.heights.end())
      same += std::abs(it->second - height) <= 0.2;
  EXPECT_GE(same, s.heights.size() * 97 / 100);
}

// The survey as classified points (an XYZ of x y z class, one point per pixel at a random place in it; class 2
// where the DSM is within 0.5 m of the DTM), gridded at their spacing; the ground from the ground points around.
TEST(ReadFootprintsElevation, ClassifiedPointsMeetTheTruthToo) {
  CITYMORPH_NEEDS_DATA({kFootprints, kDsm, kDtm, kTruth});
  const Band dsm = read_band(kDsm), dtm = read_band(kDtm);
  const int w = dsm.w, h = dsm.h;
  const std::vector<float>&a = dsm.values, &b = dtm.values;
  const double* geo = dsm.geo;
  const std::string path = (test::scratch_dir() / "points.xyz").string();
  FILE* out = std::fopen(path.c_str(), "w");
  std::mt19937 rng(test::random_seed());
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float z = a[static_cast<std::size_t>(r) * w + c], t = b[static_cast<std::size_t>(r) * w + c];
      if (z == dsm.nodata || t == dtm.nodata) continue;
      std::fprintf(out, "%.2f %.2f %.2f %d\n", geo[0] + (c + 0.5 + jitter(rng)) * geo[1],
                   geo[3] + (r + 0.5 + jitter(rng)) * geo[5], z, z - t < 0.5 ? 2 : 1);
    }
  std::fclose(out);
  Params p;
  p.dsm = path;
  p.elevation_crs = "EPSG:32618";
  const Scores s = score(p);
  EXPECT_LE(s.flat_mae, 0.15);
  EXPECT_LE(s.pitched_mae, 0.5);
  EXPECT_LE(s.ground_mae, 0.3);
  // Gridded, the points lose a few of the smallest buildings the raster keeps (measured: 2.3% against the raster's
  // 1.9%, seed 20261214).
  EXPECT_LE(s.share_off, 0.03);
  EXPECT_GT(s.grounds, 1450u);
}

// With the attribute first (the default order), the survey checks it: every building keeps its attribute height,
// and none of the 1,509 disagree by more than the default 3 m except a few the survey cannot see well.
TEST(ReadFootprintsElevation, TheSurveyChecksTheAttributeHeights) {
  CITYMORPH_NEEDS_DATA({kFootprints, kDsm, kDtm, kTruth});
  Params p;
  p.dsm = test::shared_data(kDsm);
  p.dtm = test::shared_data(kDtm);
  p.height_field = "height_m";
  Report report;
  read_footprints({test::shared_data(kFootprints)}, p, report);
  std::size_t from_attribute = 0, from_survey = 0, disagree = 0;
  for (const SourceRecord& src : report.sources())
    for (const HeightRecord& h : src.heights) from_attribute += h.source == "attribute", from_survey += h.source == "elevation";
  for (const Finding& f : report.findings) disagree += f.code == Code::input_height_disagrees;
  EXPECT_EQ(from_attribute, 1509u);
  EXPECT_GT(from_survey, 0u);  // the footprints without a height attribute
  EXPECT_LE(disagree, 15u);
  EXPECT_GT(disagree, 0u);
}

}  // namespace
}  // namespace citymorph::io
