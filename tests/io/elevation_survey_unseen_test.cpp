// The height rule on a survey it was not made on: a district drawn here, in another CRS (New York's state plane in
// US survey feet, horizontally and vertically), at 0.5 m pixels, on hillier ground, with a larger registration
// shift (1.2 m) than nyc-osm-elevation's, rotated buildings, gable and hip roofs, plant, trees, noise, outliers and
// holes. The footprints come as lon/lat. Targets as for nyc-osm-elevation.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <random>

#include "io/gdal_util.h"
#include "io/ogr_reader.h"
#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

constexpr double kFoot = 1200.0 / 3937.0;  // US survey foot, metres
constexpr double kX0 = 980000, kY0 = 205000;  // state plane feet: the raster's north-west corner
constexpr int kSize = 1600;                   // pixels
constexpr double kPixelM = 0.5;
constexpr double kShiftM = 1.2;  // the survey against the footprints, metres east

struct Drawn {
  double cx, cy, length, width, angle;  // metres from the corner (x east, y south), radians
  double height;                        // the roof's top above the ground at the centre
  bool pitched;
  double eave;                          // a pitched roof's eave height (ridge: `height`)
  bool hip;
};

// Terrain in metres at (x, y) metres from the corner: a tilt and two hills, about 25 m of relief.
double terrain(double x, double y) {
  return 30 + 0.015 * x - 0.01 * y + 8 * std::exp(-(std::pow(x - 200, 2) + std::pow(y - 500, 2)) / 20000) +
         6 * std::exp(-(std::pow(x - 550, 2) + std::pow(y - 200, 2)) / 15000);
}

// (u, v): along and across the building, metres from its centre.
void local(const Drawn& b, double x, double y, double& u, double& v) {
  const double dx = x - b.cx, dy = y - b.cy;
  u = dx * std::cos(b.angle) + dy * std::sin(b.angle);
  v = -dx * std::sin(b.angle) + dy * std::cos(b.angle);
}

// The roof above the ground at the centre, or NaN outside the building.
double roof(const Drawn& b, double x, double y) {
  double u = 0, v = 0;
  local(b, x, y, u, v);
  if (std::abs(u) > b.length / 2 || std::abs(v) > b.width / 2) return NAN;
  if (!b.pitched) return b.height;
  const double rise = b.height - b.eave;
  double d = std::abs(v) / (b.width / 2);                                       // gable: 0 at the ridge
  if (b.hip) d = std::max(d, (std::abs(u) - (b.length - b.width) / 2) / (b.width / 2));  // hip ends
  return b.height - rise * std::clamp(d, 0.0, 1.0);
}

std::vector<Drawn> draw_district(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Drawn> out;
  for (int gx = 0; gx < 16; ++gx)
    for (int gy = 0; gy < 16; ++gy) {
      Drawn b;
      b.cx = 40 + gx * 46 + U(rng) * 6, b.cy = 40 + gy * 46 + U(rng) * 6;
      b.length = 8 + U(rng) * 22, b.width = 6 + U(rng) * std::min(14.0, b.length - 6);
      b.angle = U(rng) * M_PI;
      b.pitched = U(rng) < 0.3;
      b.hip = b.pitched && U(rng) < 0.5;
      b.height = b.pitched ? 7 + U(rng) * 12 : 4 + U(rng) * 36;
      b.eave = b.height - (0.3 + U(rng) * 0.5) * b.width / 2;  // 17 to 39 degrees
      out.push_back(b);
    }
  return out;
}

// The DSM (in US survey feet, its pixels shifted kShiftM east of the footprints) and the footprints as lon/lat.
void write_survey(const std::vector<Drawn>& district, std::mt19937& rng, const std::string& dsm_path,
                  const std::string& footprints_path) {
  ensure_gdal();
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<float> z(static_cast<std::size_t>(kSize) * kSize);
  // Plant on a third of the flat roofs, trees by a fifth of the buildings.
  struct Box { double x, y, r, top; };
  std::vector<Box> plant, trees;
  for (const Drawn& b : district) {
    const double ground = terrain(b.cx, b.cy);
    if (!b.pitched && U(rng) < 0.33) plant.push_back({b.cx + (U(rng) - 0.5) * b.width / 3, b.cy + (U(rng) - 0.5) * b.width / 3,
                                                     1 + U(rng), ground + b.height + 2 + 2 * U(rng)});
    if (U(rng) < 0.2) {
      const double a = b.angle + M_PI / 2;
      trees.push_back({b.cx + std::cos(a) * (b.width / 2 + 1), b.cy + std::sin(a) * (b.width / 2 + 1), 2.5 + 3 * U(rng),
                       ground + std::min(b.height + 3, 6 + 10 * U(rng))});
    }
  }
  // Each pixel's surface: where the footprints see its centre, kShiftM west of where the raster puts it.
  auto at = [](int c, int r, double& x, double& y) { x = (c + 0.5) * kPixelM - kShiftM, y = (r + 0.5) * kPixelM; };
  std::vector<double> surface(z.size());
  for (int r = 0; r < kSize; ++r)
    for (int c = 0; c < kSize; ++c) {
      double x = 0, y = 0;
      at(c, r, x, y);
      surface[static_cast<std::size_t>(r) * kSize + c] = terrain(x, y);
    }
  // Raises the pixels within `reach` metres of (cx, cy) to `top(x, y)` where that is higher (NaN: not there).
  auto raise = [&](double cx, double cy, double reach, const auto& top) {
    const int c0 = std::max(0, static_cast<int>((cx - reach + kShiftM) / kPixelM));
    const int c1 = std::min(kSize - 1, static_cast<int>((cx + reach + kShiftM) / kPixelM));
    const int r0 = std::max(0, static_cast<int>((cy - reach) / kPixelM)), r1 = std::min(kSize - 1, static_cast<int>((cy + reach) / kPixelM));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        double x = 0, y = 0;
        at(c, r, x, y);
        const double t = top(x, y);
        double& s = surface[static_cast<std::size_t>(r) * kSize + c];
        if (!std::isnan(t)) s = std::max(s, t);
      }
  };
  for (const Drawn& b : district)
    raise(b.cx, b.cy, 25, [&](double x, double y) { return terrain(b.cx, b.cy) + roof(b, x, y); });
  for (const Box& p : plant)
    raise(p.x, p.y, p.r, [&](double x, double y) {
      return std::abs(x - p.x) < p.r && std::abs(y - p.y) < p.r ? p.top : NAN;
    });
  for (const Box& t : trees)
    raise(t.x, t.y, t.r, [&](double x, double y) {
      const double d = std::hypot(x - t.x, y - t.y);
      return d < t.r ? t.top - t.r + std::sqrt(t.r * t.r - d * d) : NAN;
    });
  for (int r = 0; r < kSize; ++r)
    for (int c = 0; c < kSize; ++c) {
      double h = surface[static_cast<std::size_t>(r) * kSize + c] + noise(rng);
      if (U(rng) < 0.001) h += 30;           // outliers
      const bool hole = U(rng) < 0.02;       // no-data
      z[static_cast<std::size_t>(r) * kSize + c] = hole ? -9999.f : static_cast<float>(h / kFoot);
    }
  OGRSpatialReference feet;
  feet.importFromEPSG(2263);  // NAD83 / New York Long Island (ftUS)
  GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(dsm_path.c_str(), kSize, kSize, 1,
                                                                                   GDT_Float32, nullptr));
  double geo[6] = {kX0, kPixelM / kFoot, 0, kY0, 0, -kPixelM / kFoot};
  ds->SetGeoTransform(geo);
  ds->SetSpatialRef(&feet);
  ds->GetRasterBand(1)->SetNoDataValue(-9999);
  ds->GetRasterBand(1)->SetUnitType("US survey foot");
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, kSize, kSize, z.data(), kSize, kSize, GDT_Float32, 0, 0),
            CE_None);
  ds.reset();

  // The footprints, from the corner's metres to state plane feet to lon/lat.
  OGRSpatialReference lonlat;
  lonlat.importFromEPSG(4326);
  lonlat.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  feet.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&feet, &lonlat));
  GDALDatasetUniquePtr out(GetGDALDriverManager()->GetDriverByName("GPKG")->Create(footprints_path.c_str(), 0, 0, 0,
                                                                                   GDT_Unknown, nullptr));
  OGRLayer* layer = out->CreateLayer("buildings", &lonlat, wkbPolygon, nullptr);
  for (const Drawn& b : district) {
    OGRLinearRing ring;
    for (auto [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}}) {
      const double u = su * b.length / 2, v = sv * b.width / 2;
      double x = b.cx + u * std::cos(b.angle) - v * std::sin(b.angle);
      double y = b.cy + u * std::sin(b.angle) + v * std::cos(b.angle);
      x = kX0 + x / kFoot, y = kY0 - y / kFoot;
      ASSERT_TRUE(ct->Transform(1, &x, &y));
      ring.addPoint(x, y);
    }
    OGRPolygon poly;
    poly.addRing(&ring);
    OGRFeature f(layer->GetLayerDefn());
    f.SetGeometry(&poly);
    ASSERT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
  }
}

TEST(ElevationSurveyUnseen, AnotherCrsUnitPixelReliefAndShiftMeetTheTargets) {
  std::mt19937 rng(test::random_seed());
  const std::vector<Drawn> district = draw_district(rng);
  const auto dir = test::scratch_dir();
  const std::string dsm = (dir / "dsm.tif").string(), footprints = (dir / "buildings.gpkg").string();
  write_survey(district, rng, dsm, footprints);

  Params p;
  p.dsm = dsm;
  p.height_source = "elevation";
  Report report;
  read_footprints({footprints}, p, report);
  double flat = 0, pitched = 0, ground = 0;
  std::size_t n_flat = 0, n_pitched = 0, n_ground = 0, off = 0;
  for (const SourceRecord& s : report.sources()) {
    const Drawn& b = district.at(static_cast<std::size_t>(s.fid - 1));  // GeoPackage ids start at 1
    const HeightRecord* h = s.heights.empty() ? nullptr : &s.heights.front();
    if (!h || !h->metres) {
      ++off;
      continue;
    }
    const double e = std::abs(*h->metres - b.height);
    if (e > 1)
      std::printf("off: %lld %s (found %s) %.1f x %.1f m, %.2f m for %.2f m\n", s.fid, b.pitched ? "pitched" : "flat",
                  h->roof.c_str(), b.length, b.width, *h->metres, b.height);
    off += e > 1;
    (b.pitched ? pitched : flat) += e;
    ++(b.pitched ? n_pitched : n_flat);
    if (h->ground) ground += std::abs(*h->ground - terrain(b.cx, b.cy)), ++n_ground;
  }
  std::printf("flat %zu MAE %.3f m, pitched %zu MAE %.3f m, off by > 1 m %zu of %zu, ground %zu MAE %.3f m\n",
              n_flat, flat / n_flat, n_pitched, pitched / n_pitched, off, district.size(), n_ground, ground / n_ground);
  ASSERT_EQ(report.sources().size(), district.size());
  EXPECT_LE(flat / n_flat, 0.15);
  EXPECT_LE(pitched / n_pitched, 0.5);
  EXPECT_LE(static_cast<double>(off) / district.size(), 0.02 + 1e-9);
  EXPECT_LE(ground / n_ground, 0.3);
}

}  // namespace
}  // namespace citymorph::io
