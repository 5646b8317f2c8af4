// The sanitiser against CGAL's own Polygon_repair suite (in/ and ref/ WKT), with GEOS as the area oracle.
#include "repair/polygon_ops.h"

#include <ogr_geometry.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/wkt.h"
#include "repair/validate_footprint.h"
#include "tests/test_support.h"

namespace citymorph::repair {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::unique_ptr<OGRGeometry> geos(const std::string& wkt) {
  OGRGeometry* g = nullptr;
  OGRGeometryFactory::createFromWkt(wkt.c_str(), nullptr, &g);
  return std::unique_ptr<OGRGeometry>(g);
}

double area_of(const OGRGeometry& g) {
  const auto t = wkbFlatten(g.getGeometryType());
  if (t == wkbPolygon) return g.toPolygon()->get_Area();
  if (t == wkbMultiPolygon || t == wkbGeometryCollection) return g.toGeometryCollection()->get_Area();
  return 0;
}

TEST(EvenOddRepair, CgalPolygonRepairSuite) {
  CITYMORPH_NEEDS_DATA({"validity/cgal-polygon-repair"});
  const fs::path dir = test::shared_data("validity/cgal-polygon-repair");
  int cases = 0, with_ref = 0;
  for (const auto& entry : fs::directory_iterator(dir / "in")) {
    const std::string name = entry.path().stem().string();
    SCOPED_TRACE(name);
    const std::string text = read_text(entry.path());
    std::vector<Footprint> inputs;
    try {
      inputs = io::polygons_from_wkt(text);
    } catch (const std::exception&) {
      // not-closed.wkt and friends: OGR refuses them before any repair could run
      std::printf("%-28s input not parsed by OGR\n", name.c_str());
      continue;
    }
    ++cases;
    const std::vector<Footprint> repaired = repair_even_odd(inputs);
    for (const Footprint& r : repaired) EXPECT_TRUE(is_valid(validate_footprint(r))) << io::to_wkt({r});
    const std::string out = repaired.empty() ? "POLYGON EMPTY" : io::to_wkt(repaired);
    const auto ours = geos(out);
    ASSERT_TRUE(ours) << out;
    EXPECT_TRUE(ours->IsValid()) << out;  // GEOS agrees the result is valid
    const fs::path ref = dir / "ref" / (name + ".wkt");
    if (!fs::exists(ref)) {
      std::printf("%-28s %zu polygons, no reference\n", name.c_str(), repaired.size());
      continue;
    }
    ++with_ref;
    std::string ref_text = read_text(ref);
    if (ref_text.find("()") != std::string::npos) ref_text = "POLYGON EMPTY";  // CGAL writes MULTIPOLYGON()
    const auto expected = geos(ref_text);
    ASSERT_TRUE(expected) << ref_text;
    const double ref_area = area_of(*expected);
    std::unique_ptr<OGRGeometry> diff(ours->SymDifference(expected.get()));
    const double diff_area = diff ? area_of(*diff) : 0;
    std::printf("%-28s %zu polygons, area %.6g, symmetric difference %.3g\n", name.c_str(), repaired.size(),
                ref_area, diff_area);
    EXPECT_LE(diff_area, 1e-9 * std::max(ref_area, 1.0)) << "ours: " << out;
  }
  EXPECT_GE(cases, 30);
  EXPECT_EQ(with_ref, 20);
}

}  // namespace
}  // namespace citymorph::repair
