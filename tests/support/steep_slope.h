// A steep synthetic district for the terrain's tests: footprints (GeoJSON) and a DTM (GeoTIFF) written to a folder.
#pragma once

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace citymorph::test {

// A steep synthetic district: a DTM rising 20% to the east (UTM 33N, 2 m pixels) under a block of six buildings
// sharing walls, 12 to 45 m tall.
struct SteepSlope {
  std::string footprints, dtm;
};

inline SteepSlope steep_slope(const std::filesystem::path& dir) {
  GDALAllRegister();
  SteepSlope s{(dir / "block.geojson").string(), (dir / "slope.tif").string()};
  const double x0 = 500000, y0 = 4000000;
  std::ofstream out(s.footprints);
  out.precision(12);
  out << R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32633"}},)"
      << R"("features":[)";
  const double heights[6] = {12, 40, 22, 30, 15, 45};  // neighbours differ by more than T_m: none merges
  for (int k = 0; k < 6; ++k) {
    const double ax = x0 + (k % 3) * 20, ay = y0 + (k / 3) * 18;
    out << (k ? "," : "") << R"({"type":"Feature","properties":{"height":)" << heights[k]
        << R"(},"geometry":{"type":"Polygon","coordinates":[[)";
    const char* comma = "";
    for (auto [dx, dy] : {std::pair{0, 0}, {20, 0}, {20, 18}, {0, 18}, {0, 0}}) {
      out << comma << "[" << ax + dx << "," << ay + dy << "]";
      comma = ",";
    }
    out << "]]}}";
  }
  out << "]}";
  out.close();

  const int w = 1200, h = 800;  // 2.4 x 1.6 km around the block
  GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(s.dtm.c_str(), w, h, 1, GDT_Float32, nullptr));
  double geo[6] = {x0 - 1000, 2, 0, y0 + 800, 0, -2};
  ds->SetGeoTransform(geo);
  OGRSpatialReference srs;
  srs.importFromEPSG(32633);
  ds->SetSpatialRef(&srs);
  std::vector<float> z(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) z[static_cast<std::size_t>(j) * w + i] = static_cast<float>(100 + 0.2 * (geo[0] + (i + 0.5) * 2 - x0));
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0), CE_None);
  return s;
}

}  // namespace citymorph::test
