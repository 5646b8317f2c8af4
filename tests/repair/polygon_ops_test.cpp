// The sanitiser against CGAL's own Polygon_repair suite (in/ and ref/ WKT), with GEOS as the area oracle.
#include "repair/polygon_ops.h"

#include <ogr_geometry.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/wkt.h"
#include "repair/validate/footprint.h"
#include "tests/support/files.h"
#include "tests/support/test_support.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

namespace fs = std::filesystem;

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
    const std::string text = test::read_file(entry.path());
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
    for (const Footprint& r : repaired) {  // valid for OGC: rings may touch at points (205), which
      std::vector<Problem> problems = validate_footprint(r);  // close_pinches then takes out
      std::erase_if(problems, [](const Problem& p) { return p.code == Code::polygon_rings_touch; });
      EXPECT_TRUE(is_valid(problems)) << io::to_wkt({r});
      EXPECT_TRUE(is_valid(validate_footprint(close_pinches(r)))) << io::to_wkt({r});
    }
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
    std::string ref_text = test::read_file(ref);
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

Ring ring_of(std::initializer_list<Point> points) { return Ring(points.begin(), points.end()); }

// A 20 m square building whose hole touches the outer ring at the point (10, 0) of its bottom wall. OGC calls it valid; its solid would pinch there (205); close_pinches fills a small hole and takes the
// touch out of a large one.
TEST(ClosePinches, AHoleTouchingTheOuterRingIsClosedThere) {
  const Ring outer = ring_of({Point(0, 0), Point(20, 0), Point(20, 20), Point(0, 20)});
  for (const double size : {2.0, 8.0}) {  // a 2 m2 and a 32 m2 triangle, its apex on the bottom wall
    SCOPED_TRACE(size);
    const Ring hole = ring_of({Point(10, 0), Point(10 - size / 2, size), Point(10 + size / 2, size)});  // clockwise
    ASSERT_EQ(hole.orientation(), CGAL::CLOCKWISE);
    const Footprint pinched(outer, &hole, &hole + 1);
    const std::vector<Problem> problems = validate_footprint(pinched);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].code, Code::polygon_rings_touch);
    EXPECT_EQ(*problems[0].location, Point(10, 0));
    const Footprint closed = close_pinches(pinched);
    EXPECT_TRUE(validate_footprint(closed).empty());
    EXPECT_TRUE(ring_touches(closed).empty());
    const double hole_area = size * size / 2;
    if (hole_area < kFillHoleArea) {
      EXPECT_EQ(closed.number_of_holes(), 0u);  // filled
      continue;
    }
    ASSERT_EQ(closed.number_of_holes(), 1u);
    const double left = -CGAL::to_double(closed.holes_begin()->area());
    EXPECT_LT(left, hole_area);  // what lay near the touch is filled, no more than the square around it
    EXPECT_GT(left, hole_area - 4 * kPinchFill * kPinchFill);
  }
  // The same through the repair sanitising uses: the even-odd rule leaves the touch, repair_for_solids does not.
  const Ring hole = ring_of({Point(10, 0), Point(6, 8), Point(14, 8)});
  const std::vector<Footprint> even_odd = repair_even_odd(Footprint(outer, &hole, &hole + 1));
  ASSERT_EQ(even_odd.size(), 1u);
  EXPECT_FALSE(ring_touches(even_odd[0]).empty());
  for (const Footprint& f : repair_for_solids(Footprint(outer, &hole, &hole + 1))) EXPECT_TRUE(ring_touches(f).empty());
}

}  // namespace
}  // namespace citymorph::repair
