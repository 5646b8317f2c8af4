// Extreme inputs through `citymorph convert` (issue 15): a million-vertex footprint, 100,000 copies of one
// building, nanometre edges, northings of 1e7 m, buildings across the antimeridian and near the poles, a layer of
// one feature. Each ends in a clear result (converted, or a named finding), with every source accounted for and a
// bounded peak memory (this process's, as ctest runs one test per process). Times are printed, not asserted.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>

#include "core/geometry_stats.h"
#include "repair/validate/footprint.h"
#include "tests/support/pipeline_check.h"

namespace citymorph {
namespace {

using Ring2 = std::vector<std::array<double, 2>>;

// A GeoJSON file of one polygon per ring, in `crs` (empty: lon/lat); heights alternate 15 m and 40 m, so that
// neighbours stay apart (T_m = 10 m).
std::string write_geojson(const std::string& name, const std::vector<Ring2>& rings, const std::string& crs = "") {
  const std::string path = (test::scratch_dir() / name).string();
  std::ofstream out(path);
  out << std::setprecision(15) << R"({"type":"FeatureCollection",)";
  if (!crs.empty()) out << R"("crs":{"type":"name","properties":{"name":")" << crs << R"("}},)";
  out << R"("features":[)";
  for (std::size_t i = 0; i < rings.size(); ++i) {
    out << (i ? "," : "") << R"({"type":"Feature","properties":{"height":)" << (i % 2 ? 40 : 15)
        << R"(},"geometry":{"type":"Polygon","coordinates":[[)";
    for (std::size_t k = 0; k <= rings[i].size(); ++k) {
      const auto& p = rings[i][k % rings[i].size()];
      out << (k ? "," : "") << '[' << p[0] << ',' << p[1] << ']';
    }
    out << "]]}}";
  }
  out << "]}\n";
  return path;
}

Ring2 square(double x, double y, double side) { return {{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}}; }

double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024;
}

// Converts with the default parameters and checks the result clean; prints the time and the peak memory.
test::Converted convert_timed(const std::string& path, const std::string& what, Params p = {}) {
  const auto t = std::chrono::steady_clock::now();
  test::Converted r = test::convert({path}, p);
  std::printf("%s: %.2f s, peak %.0f MB\n", what.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(), peak_mb());
  EXPECT_EQ(r.report.validation_errors.value_or(1), 0u);
  test::expect_clean(r, what);
  return r;
}

double total_area(const CityModel& m) {
  double a = 0;
  for (const Building& b : m.buildings) a += footprint_area(b.footprint);
  return a;
}

TEST(Extremes, AMillionVertexFootprintIsSimplifiedToAFewWalls) {
  Ring2 circle;
  const double r = 40;
  for (int k = 0; k < 1000000; ++k) {
    const double a = 2 * std::numbers::pi * k / 1000000;
    circle.push_back({583000 + r * std::cos(a), 4507000 + r * std::sin(a)});
  }
  const test::Converted out = convert_timed(write_geojson("circle.geojson", {circle}, "urn:ogc:def:crs:EPSG::32618"), "1M vertices");
  ASSERT_EQ(out.model.buildings.size(), 1u);
  EXPECT_LT(out.model.buildings[0].footprint.outer_boundary().size(), 200u);
  EXPECT_NEAR(total_area(out.model), std::numbers::pi * r * r, 0.03 * std::numbers::pi * r * r);
  EXPECT_LT(peak_mb(), 1500);
}

TEST(Extremes, AHundredThousandCopiesOfOneBuildingBecomeOne) {
  const std::vector<Ring2> copies(100000, square(583000, 4507000, 12));  // the taller height wins
  const test::Converted out = convert_timed(write_geojson("copies.geojson", copies, "urn:ogc:def:crs:EPSG::32618"), "100,000 copies");
  ASSERT_EQ(out.model.buildings.size(), 1u);
  EXPECT_NEAR(total_area(out.model), 144, 1e-6);
  EXPECT_EQ(out.report.sources().size(), 100000u);
  EXPECT_EQ(out.report.count(FateKind::kept), 1u);
  EXPECT_EQ(out.report.count(FateKind::merged), 99999u);
  EXPECT_LT(peak_mb(), 2000);
}

TEST(Extremes, NanometreEdgesLeaveNoEdgeShorterThanTheGrid) {
  // A courtyard block whose corners carry extra vertices 1e-9 m away, and a wall with a 1e-9 m jog.
  const double x = 583000, y = 4507000, e = 1e-9;
  const Ring2 block{{x, y},           {x + e, y},          {x + 30, y},      {x + 30, y + e}, {x + 30, y + 15},
                    {x + 30 + e, y + 15}, {x + 30 + e, y + 30}, {x, y + 30},   {x, y + 30 - e}};
  const Ring2 neighbour = square(x + 30 + e, y, 15);
  for (const char* simplify : {"raster", "none"}) {
    Params p;
    p.simplify = simplify;
    const test::Converted out =
        convert_timed(write_geojson("nano.geojson", {block, neighbour}, "urn:ogc:def:crs:EPSG::32618"),
                      std::string("1e-9 m edges, simplify ") + simplify, p);
    ASSERT_EQ(out.model.buildings.size(), 2u) << simplify;
    for (const Building& b : out.model.buildings) {
      const Ring& ring = b.footprint.outer_boundary();
      for (std::size_t i = 0; i < ring.size(); ++i)
        EXPECT_GE(std::sqrt(CGAL::to_double(CGAL::squared_distance(ring[i], ring[(i + 1) % ring.size()]))), 1e-3)
            << simplify << ": building " << b.id;
    }
  }
}

TEST(Extremes, NorthingsOfTenMillionMetresKeepTheirShape) {
  // UTM 33S just south of the equator: northings near 1e7 m, and sub-millimetre walls between the two buildings.
  const double x = 500000, y = 9999950;
  const std::vector<Ring2> rings{square(x, y, 20), square(x + 20.0004, y, 20)};
  const test::Converted out = convert_timed(write_geojson("south.geojson", rings, "urn:ogc:def:crs:EPSG::32733"), "northings 1e7 m");
  ASSERT_EQ(out.model.buildings.size(), 2u);
  EXPECT_NEAR(total_area(out.model), 800, 0.05);
  EXPECT_NEAR(out.report.frame.origin_y, y + 10, 30);  // the local origin carries the large numbers
  for (const Building& b : out.model.buildings)
    EXPECT_LT(std::abs(CGAL::to_double(b.footprint.outer_boundary()[0].y())), 100);
}

TEST(Extremes, BuildingsAcrossTheAntimeridianAreConvertedWhereTheyStand) {
  // Taveuni, Fiji: one building east of 180 degrees, one west of it, one across it; about 20 m x 22 m each.
  const double d = 0.0002, lat = -16.8;
  const std::vector<Ring2> rings{square(179.9995, lat, d), square(-179.9997, lat, d),
                                 {{179.9999, lat + 0.0004}, {-179.9999, lat + 0.0004}, {-179.9999, lat + 0.0006},
                                  {179.9999, lat + 0.0006}}};
  const test::Converted out = convert_timed(write_geojson("fiji.geojson", rings), "antimeridian");
  EXPECT_EQ(out.report.count(FateKind::rejected), 0u);
  ASSERT_EQ(out.model.buildings.size(), 3u);
  EXPECT_EQ(std::abs(out.report.frame.lon0), 180);
  const double one = d * 111320 * std::cos(lat * std::numbers::pi / 180) * d * 110574;  // about 22 m x 21 m
  EXPECT_NEAR(total_area(out.model), 3 * one, 0.03 * 3 * one);
  // Within a hundred metres of each other, not a world apart.
  for (const Building& b : out.model.buildings)
    EXPECT_LT(std::abs(CGAL::to_double(b.footprint.outer_boundary()[0].x())), 100) << b.id;
}

TEST(Extremes, BuildingsWithinADegreeOfThePolesAreConverted) {
  // At the South Pole a square of four vertices 0.0005 degrees from it (about 55.9 m), a quarter turn apart; in the
  // north, a 30 m x 30 m block at 89.5 degrees.
  const double r = 0.0005;
  const Ring2 pole{{0, -90 + r}, {90, -90 + r}, {180, -90 + r}, {-90, -90 + r}};
  const double rho = r * 111694;  // metres per degree of latitude near the pole
  const test::Converted south = convert_timed(write_geojson("pole.geojson", {pole}), "South Pole");
  ASSERT_EQ(south.model.buildings.size(), 1u);
  EXPECT_NEAR(total_area(south.model), 2 * rho * rho, 0.02 * 2 * rho * rho);

  const double dlat = 30 / 111694.0, dlon = 30 / (111694.0 * std::cos(89.5 * std::numbers::pi / 180));
  const Ring2 block{{10, 89.5}, {10 + dlon, 89.5}, {10 + dlon, 89.5 + dlat}, {10, 89.5 + dlat}};
  const test::Converted north = convert_timed(write_geojson("north.geojson", {block}), "89.5 degrees north");
  ASSERT_EQ(north.model.buildings.size(), 1u);
  EXPECT_NEAR(total_area(north.model), 900, 0.03 * 900);
}

TEST(Extremes, ALayerOfOneFeatureIsConverted) {
  const test::Converted out =
      convert_timed(write_geojson("one.geojson", {square(583000, 4507000, 10)}, "urn:ogc:def:crs:EPSG::32618"), "one feature");
  ASSERT_EQ(out.model.buildings.size(), 1u);
  EXPECT_NEAR(total_area(out.model), 100, 1e-6);
}

}  // namespace
}  // namespace citymorph
