// Raster simplification on small synthetic blocks: the behaviours the paper's parameters promise.
#include "raster/simplify_stage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/geometry_stats.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"
#include "tests/repair/repair_fixtures.h"

namespace citymorph::raster {
namespace {

using repair::test::Fixture;
using repair::test::rect;

Footprint polygon(std::initializer_list<std::pair<double, double>> pts) {
  Ring r;
  for (auto [x, y] : pts) r.push_back(Point(x, y));
  return Footprint(r);
}

void simplify(Fixture& f, RasterOptions o = {}) {
  StageRecord record;
  SimplifyStage(o).run(f.model, f.report, record);
}

const Building* find(const Fixture& f, int id) {
  for (const Building& b : f.model.buildings)
    if (b.id == id) return &b;
  return nullptr;
}

double max_y(const Footprint& fp) { return fp.outer_boundary().bbox().ymax(); }

// Every footprint valid, and no overlap, T-joint or corner-only contact between any two.
void expect_clean_partition(const Fixture& f) {
  for (const Building& b : f.model.buildings)
    EXPECT_TRUE(validate::is_valid(validate::validate_footprint(b.footprint))) << "building " << b.id;
  for (const Finding& x : validate::validate_partition(f.model, 1.5))
    EXPECT_NE(x.severity, Severity::error) << x.message;
}

TEST(Simplify, SmallTallTowerSurvivesWithKeepTall) {
  Fixture f;
  f.add(rect(0, 0, 3, 3), 40);
  RasterOptions o;
  o.keep_tall = 30;
  simplify(f, o);
  ASSERT_EQ(f.model.buildings.size(), 1u);
  EXPECT_EQ(f.model.buildings[0].height, 40);
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 9, 1e-9);
  EXPECT_EQ(f.report.fate({"t:0", 0}).kind, FateKind::kept);
}

TEST(Simplify, SmallTowerGoesWhenKeepTallIsOff) {
  Fixture f;
  f.add(rect(0, 0, 3, 3), 40);
  RasterOptions o;
  o.keep_tall.reset();
  simplify(f, o);
  EXPECT_TRUE(f.model.buildings.empty());
  const PartFate& fate = f.report.fate({"t:0", 0});
  EXPECT_EQ(fate.kind, FateKind::suppressed);
  EXPECT_EQ(fate.rule, "feature-size");
}

TEST(Simplify, SmallLowShedIsRemoved) {
  Fixture f;
  f.add(rect(0, 0, 3, 3), 6);
  f.add(rect(50, 0, 70, 20), 12);  // far away: its own cluster
  RasterOptions o;
  o.keep_tall = 30;
  simplify(f, o);
  ASSERT_EQ(f.model.buildings.size(), 1u);
  EXPECT_EQ(f.model.buildings[0].id, 2);
  EXPECT_EQ(f.report.fate({"t:0", 0}).kind, FateKind::suppressed);
}

TEST(Simplify, TouchingBuildingsWithinTmMergeToTheAreaWeightedHeight) {
  Fixture f;
  f.add(rect(0, 0, 10, 20), 12);   // 200 m2
  f.add(rect(10, 0, 25, 20), 18);  // 300 m2
  simplify(f);
  ASSERT_EQ(f.model.buildings.size(), 1u);
  const Building& b = f.model.buildings[0];
  EXPECT_DOUBLE_EQ(b.height, (200 * 12.0 + 300 * 18.0) / 500);
  EXPECT_EQ(b.id, 2);  // the larger one keeps its id
  EXPECT_EQ(b.sources.size(), 2u);
  EXPECT_EQ(f.report.fate({"t:0", 0}).kind, FateKind::merged);
  EXPECT_EQ(f.report.fate({"t:0", 0}).building, 2);
  EXPECT_NEAR(footprint_area(b.footprint), 500, 1e-6);
}

TEST(Simplify, HeightsFurtherApartThanTmKeepOneSharedWall) {
  Fixture f;
  f.add(rect(0, 0, 10, 20), 12);
  f.add(rect(10, 0, 25, 20), 30);
  simplify(f);
  ASSERT_EQ(f.model.buildings.size(), 2u);
  const validate::PairContact c =
      validate::pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, 1.5);
  EXPECT_FALSE(c.overlap);
  EXPECT_NEAR(c.shared_length, 20, 1e-9);
  EXPECT_EQ(find(f, 1)->height, 12);
  EXPECT_EQ(find(f, 2)->height, 30);
  expect_clean_partition(f);
}

TEST(Simplify, ChainOfSmallStepsDoesNotCollapseIntoOneBuilding) {
  Fixture f;
  const double heights[] = {10, 18, 26, 34};
  for (int i = 0; i < 4; ++i) f.add(rect(10.0 * i, 0, 10.0 * (i + 1), 20), heights[i]);
  simplify(f);
  ASSERT_EQ(f.model.buildings.size(), 2u);
  for (const Building& b : f.model.buildings) EXPECT_EQ(b.sources.size(), 2u);
  std::vector<double> h{f.model.buildings[0].height, f.model.buildings[1].height};
  std::sort(h.begin(), h.end());
  EXPECT_DOUBLE_EQ(h[0], 14);
  EXPECT_DOUBLE_EQ(h[1], 30);
  expect_clean_partition(f);
}

TEST(Simplify, FourMetreFinDisappearsSixMetreWingStays) {
  // Without clustering too: the fin sticks out 8 m, deeper than what the opening gives back there (T_f / 2).
  Params off;
  off.cluster = "off";
  for (const RasterOptions& o : {RasterOptions{}, raster_options(off)}) {
    Fixture fin, wing;
    fin.add(polygon({{0, 0}, {30, 0}, {30, 20}, {17, 20}, {17, 28}, {13, 28}, {13, 20}, {0, 20}}), 15);
    wing.add(polygon({{0, 0}, {30, 0}, {30, 20}, {18, 20}, {18, 28}, {12, 28}, {12, 20}, {0, 20}}), 15);
    simplify(fin, o);
    simplify(wing, o);
    ASSERT_EQ(fin.model.buildings.size(), 1u);
    ASSERT_EQ(wing.model.buildings.size(), 1u);
    EXPECT_NEAR(max_y(fin.model.buildings[0].footprint), 20, 1.0)
        << o.cluster << ": " << CGAL::Polygon_2<Kernel>(fin.model.buildings[0].footprint.outer_boundary());
    EXPECT_NEAR(max_y(wing.model.buildings[0].footprint), 28, 1.0) << o.cluster;
  }
}

TEST(Simplify, ThinHouseBetweenOthersIsAbsorbedWithoutANotch) {
  Fixture f;
  f.add(rect(0, 0, 12, 20), 10);
  f.add(rect(12, 0, 16, 20), 30);  // 4 m wide: narrower than T_f
  f.add(rect(16, 0, 28, 20), 50);
  simplify(f);
  ASSERT_EQ(f.model.buildings.size(), 2u);
  double area = 0;
  for (const Building& b : f.model.buildings) area += footprint_area(b.footprint);
  EXPECT_NEAR(area, 28 * 20, 1e-6);  // the whole block, no notch where the thin house was
  const PartFate& thin = f.report.fate({"t:1", 0});
  EXPECT_EQ(thin.kind, FateKind::merged);
  EXPECT_EQ(thin.rule, "feature-size");
  ASSERT_TRUE(thin.building);
  EXPECT_TRUE(*thin.building == 1 || *thin.building == 3);
  const validate::PairContact c =
      validate::pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, 1.5);
  EXPECT_NEAR(c.shared_length, 20, 1e-9);
  expect_clean_partition(f);
}

TEST(Simplify, ClosingFillsANarrowGapAndMerges) {
  Fixture f;
  f.add(rect(0, 0, 10, 20), 12);
  f.add(rect(13, 0, 23, 20), 14);  // 3 m gap < T_c
  simplify(f);
  ASSERT_EQ(f.model.buildings.size(), 1u);
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 23 * 20, 1e-6);
}

TEST(Simplify, ClusterOffKeepsGapsAndHeights) {
  Fixture f;
  f.add(rect(0, 0, 10, 20), 12);
  f.add(rect(13, 0, 23, 20), 14);
  RasterOptions o;
  o.cluster = false;
  simplify(f, o);
  ASSERT_EQ(f.model.buildings.size(), 2u);
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 200, 1e-6);
  EXPECT_NEAR(footprint_area(f.model.buildings[1].footprint), 200, 1e-6);
}

TEST(Simplify, VertexRecoveryKeepsSourceCoordinates) {
  Fixture f;
  f.add(rect(0.3, 0.2, 20.3, 15.2), 12);  // off the pixel grid
  RasterOptions o;
  o.polygonize.recover_distance = 1.0;
  simplify(f, o);
  ASSERT_EQ(f.model.buildings.size(), 1u);
  const Ring& r = f.model.buildings[0].footprint.outer_boundary();
  ASSERT_EQ(r.size(), 4u);
  for (const Point& p : r.container())
    EXPECT_TRUE(p == Point(0.3, 0.2) || p == Point(20.3, 0.2) || p == Point(20.3, 15.2) || p == Point(0.3, 15.2))
        << p;
}

// The options `citymorph convert --cluster off` uses (the paper's per-polygon setting).
RasterOptions cluster_off() {
  RasterOptions o;
  o.cluster = false;
  o.polygonize.arc_tolerance = 1.5;
  o.polygonize.recover_distance = 1.5;
  o.polygonize.fit_walls = true;
  o.polygonize.clearance = 0;
  o.polygonize.nodes_at_source_vertices = true;
  return o;
}

TEST(Simplify, StaircaseWallOfOneMetreStepsBecomesOneEdge) {
  Ring r;
  for (const Point& p : {Point(0, 0), Point(40, 0), Point(40, 10)}) r.push_back(p);
  for (int i = 0; i < 30; ++i) {  // from (40, 10) to (10, 40) in 1 m steps: a wall 42 m long
    r.push_back(Point(40 - i, 11 + i));
    r.push_back(Point(39 - i, 11 + i));
  }
  r.push_back(Point(0, 40));
  ASSERT_EQ(r.size(), 64u);
  // Without clustering, and with the tool's defaults (clustering on, arcs to the fewest walls).
  for (const RasterOptions& o : {cluster_off(), raster_options(Params{})}) {
    Fixture f;
    f.add(Footprint(r), 12);
    simplify(f, o);
    ASSERT_EQ(f.model.buildings.size(), 1u);
    const Ring& out = f.model.buildings[0].footprint.outer_boundary();
    EXPECT_LE(out.size(), 6u) << out;
    std::size_t slanted = 0;  // the staircase's one edge; the other walls run along the axes
    for (auto e = out.edges_begin(); e != out.edges_end(); ++e)
      if (e->source().x() != e->target().x() && e->source().y() != e->target().y()) {
        ++slanted;
        EXPECT_NEAR(std::sqrt(e->squared_length()), 30 * std::sqrt(2.0), 1.5) << out;
      }
    EXPECT_EQ(slanted, 1u) << "cluster " << o.cluster << ": " << out;
    expect_clean_partition(f);
  }
}

TEST(Simplify, AParallelogramKeepsItsAcuteCornersWithTheDefaults) {
  // 60 and 120 degree corners: the opening rounds the acute ones, which are also the outline's farthest-apart
  // points, where a lone outline's nodes used to go (and nodes never move, so the rounding stayed as a chamfer).
  const double h = 20 * std::sin(M_PI / 3), run = 20 * std::cos(M_PI / 3);
  const Footprint parallelogram = polygon({{0, 0}, {40, 0}, {40 + run, h}, {run, h}});
  for (const char* simplifier : {"fewest", "dp"}) {
    Params p;
    p.arc_simplifier = simplifier;
    Fixture f;
    f.add(parallelogram, 12);
    simplify(f, raster_options(p));
    ASSERT_EQ(f.model.buildings.size(), 1u);
    const Ring& out = f.model.buildings[0].footprint.outer_boundary();
    EXPECT_EQ(out.size(), 4u) << simplifier << ": " << out;
    // With the default's walls fitted through the cracks the tips come back to within a metre (93% before).
    if (p.arc_simplifier == "fewest") {
      EXPECT_GT(footprint_area(f.model.buildings[0].footprint), 0.95 * 40 * h) << out;
    }
  }
}

TEST(Simplify, WithoutClusteringCornersDownToSixtyDegreesComeBackSharp) {
  // The opening's disc (radius T_f / 2) rounds a convex corner of angle a by r (1 / sin(a / 2) - 1): r at 60
  // degrees. Without clustering that much is given back, so the corner stays a corner (a 65 degree one used to
  // come out as a chamfer, 6 corners, and the 60 degree tips were cut: 97.5% of the area). Fins still go:
  // FourMetreFinDisappearsSixMetreWingStays.
  Params p;
  p.cluster = "off";
  for (double degrees : {60.0, 65.0}) {
    const double a = degrees * M_PI / 180, h = 20 * std::sin(a), run = 20 * std::cos(a);
    Fixture f;
    f.add(polygon({{0, 0}, {40, 0}, {40 + run, h}, {run, h}}), 12);
    simplify(f, raster_options(p));
    ASSERT_EQ(f.model.buildings.size(), 1u);
    const Ring& out = f.model.buildings[0].footprint.outer_boundary();
    EXPECT_EQ(out.size(), 4u) << degrees << ": " << out;
    EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 40 * h, 0.005 * 40 * h) << degrees << ": " << out;
    expect_clean_partition(f);
  }
}

TEST(Simplify, WithoutClusteringTurnedRectanglesKeepFourCorners) {
  // Rectangles 30 to 80 m long, 12 or 20 m wide, turned 7 to 84 degrees: four source corners, traced as staircases.
  // A corner split in two by a short piece across it, the corner within the jog tolerance of that piece, is cut
  // back to the corner; a point recovered onto a source wall between two corners on that wall is dropped. Without
  // those two rules 54 of the 66 kept four corners (jog tolerance 1.5 m); with them 65 at 1.5 m (50 x 12 m at 13
  // degrees kept a 4.3 m piece across a corner 1.8 m off it), and all 66 at the default, half of T_f (2.5 m).
  Params p;
  p.cluster = "off";
  std::size_t four = 0, cases = 0;
  std::string others;
  for (const double length : {30.0, 50.0, 80.0})
    for (const double width : {12.0, 20.0})
      for (const double degrees : {7.0, 13.0, 22.0, 31.0, 38.0, 44.0, 51.0, 58.0, 63.0, 72.0, 84.0}) {
        const double a = degrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
        Ring r;
        for (auto [x, y] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}})
          r.push_back(Point(std::round(1000 * (0.3 + x * length * c - y * width * s)) / 1000,
                            std::round(1000 * (0.7 + x * length * s + y * width * c)) / 1000));
        Fixture f;
        f.add(Footprint(r), 12);
        simplify(f, raster_options(p));
        ASSERT_EQ(f.model.buildings.size(), 1u);
        const Ring& out = f.model.buildings[0].footprint.outer_boundary();
        ++cases;
        if (out.size() == 4) ++four;
        else others += " " + std::to_string(int(length)) + "x" + std::to_string(int(width)) + "@" +
                       std::to_string(int(degrees)) + ": " + std::to_string(out.size());
        expect_clean_partition(f);
      }
  std::printf("four corners: %zu of %zu;%s\n", four, cases, others.c_str());
  EXPECT_EQ(four, cases) << others;
}

TEST(Simplify, ArcsGoToTheFewestWallsByDefaultOnlyWithClustering) {
  Params p;
  EXPECT_TRUE(raster_options(p).polygonize.fewest_points);
  p.cluster = "off";
  EXPECT_FALSE(raster_options(p).polygonize.fewest_points);
  p.arc_simplifier = "fewest";
  EXPECT_TRUE(raster_options(p).polygonize.fewest_points);
  p.cluster = "on";
  p.arc_simplifier = "dp";
  EXPECT_FALSE(raster_options(p).polygonize.fewest_points);
}

TEST(Simplify, WithoutClusteringJogsAreStraightenedUpToHalfTheFeatureSize) {
  Params p;
  EXPECT_EQ(raster_options(p).polygonize.jog_tolerance, 3.0);  // clustering on: its own 3 m
  p.cluster = "off";
  EXPECT_EQ(raster_options(p).polygonize.jog_tolerance, 2.5);  // T_f / 2, the opening's radius
  p.feature_size = 8;
  EXPECT_EQ(raster_options(p).polygonize.jog_tolerance, 4.0);
  p.jog_tolerance = 1.5;
  EXPECT_EQ(raster_options(p).polygonize.jog_tolerance, 1.5);
}

TEST(Simplify, LShapeOneAndAHalfDegreesOffOrthogonalIsMadeOrthogonal) {
  const double off = 10 * std::tan(1.5 * M_PI / 180);  // the east wall leans 1.5 degrees
  const Footprint l = polygon({{0, 0}, {30, 0}, {30 + off, 10}, {12, 10}, {12, 20}, {0, 20}});
  for (double angle : {0.0, 2.0}) {
    Fixture f;
    f.add(l, 12);
    RasterOptions o = cluster_off();
    o.polygonize.regularise_angle = angle;
    simplify(f, o);
    ASSERT_EQ(f.model.buildings.size(), 1u);
    const Ring& out = f.model.buildings[0].footprint.outer_boundary();
    ASSERT_EQ(out.size(), 6u) << out;
    double worst = 0;  // the largest |cos| between consecutive walls
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Point &a = out[k], &b = out[(k + 1) % out.size()], &c = out[(k + 2) % out.size()];
      const double ux = b.x() - a.x(), uy = b.y() - a.y(), vx = c.x() - b.x(), vy = c.y() - b.y();
      worst = std::max(worst, std::abs(ux * vx + uy * vy) / (std::hypot(ux, uy) * std::hypot(vx, vy)));
    }
    if (angle == 0) {
      EXPECT_NEAR(worst, std::sin(1.5 * M_PI / 180), 1e-6) << "without regularisation the lean stays: " << out;
    } else {
      EXPECT_LT(worst, 1e-9) << out;
      // The walls that were orthogonal stay where they were: only the leaning one turned.
      for (const Point& p : {Point(0, 0), Point(30, 0), Point(12, 20), Point(0, 20)})
        EXPECT_NE(std::find(out.vertices_begin(), out.vertices_end(), p), out.vertices_end()) << p << " in " << out;
    }
    expect_clean_partition(f);
  }
}

TEST(Simplify, TerracedHousesWhosePartyWallJogsByOneMetreKeepOneStraightSharedWall) {
  Fixture f;
  f.add(polygon({{0, 0}, {10, 0}, {10, 10}, {11, 10}, {11, 20}, {0, 20}}), 9);
  f.add(polygon({{10, 0}, {22, 0}, {22, 20}, {11, 20}, {11, 10}, {10, 10}}), 12);
  simplify(f, cluster_off());
  ASSERT_EQ(f.model.buildings.size(), 2u);
  const Footprint &a = find(f, 1)->footprint, &b = find(f, 2)->footprint;
  EXPECT_EQ(a.outer_boundary().size(), 4u) << a.outer_boundary();
  EXPECT_EQ(b.outer_boundary().size(), 4u) << b.outer_boundary();
  const validate::PairContact c = validate::pair_contact(a, b, 1.5);
  EXPECT_FALSE(c.overlap);
  EXPECT_NEAR(c.shared_length, std::hypot(1.0, 20.0), 0.5);  // one wall from the front corner to the back one
  expect_clean_partition(f);
}

TEST(Simplify, ResultDoesNotDependOnThreads) {
  Fixture one, two;
  for (int i = 0; i < 30; ++i)
    for (Fixture* f : {&one, &two}) {
      const double x = 40.0 * (i % 6), y = 35.0 * (i / 6);
      f->add(rect(x, y, x + 11.3, y + 17.7), 8 + i);
      f->add(rect(x + 11.3, y, x + 19.1, y + 12.4), 30 + i);
    }
  StageRecord r1, r2;
  SimplifyStage(RasterOptions{}, 1).run(one.model, one.report, r1);
  SimplifyStage(RasterOptions{}, 2).run(two.model, two.report, r2);
  ASSERT_EQ(one.model.buildings.size(), two.model.buildings.size());
  for (std::size_t i = 0; i < one.model.buildings.size(); ++i) {
    EXPECT_EQ(one.model.buildings[i].id, two.model.buildings[i].id);
    EXPECT_EQ(one.model.buildings[i].height, two.model.buildings[i].height);
    EXPECT_TRUE(one.model.buildings[i].footprint.outer_boundary().container() ==
                two.model.buildings[i].footprint.outer_boundary().container());
  }
}

}  // namespace
}  // namespace citymorph::raster

namespace citymorph::raster {
namespace {

TEST(SimplifyMemory, TheEstimateFollowsTheClusterGridsAndTheLargestRunsAtOnce) {
  repair::test::Fixture f;
  f.add(repair::test::rect(0, 0, 100, 50), 10);    // one cluster ...
  f.add(repair::test::rect(102, 0, 150, 50), 10);  // ... with this one (2 m apart)
  f.add(repair::test::rect(1000, 0, 1020, 20), 10);  // alone
  RasterOptions o;
  const std::vector<std::vector<std::size_t>> clusters = {{0, 1}, {2}};
  const RasterEstimate one = estimate_raster(f.model, clusters, o, 1);
  const Grid big = cluster_grid({&f.model.buildings[0], &f.model.buildings[1]}, o);
  EXPECT_EQ(one.clusters, 2u);
  EXPECT_EQ(one.largest_pixels, static_cast<std::size_t>(big.cols) * big.rows);
  EXPECT_EQ(one.largest_buildings, 2u);
  // Two threads hold the two largest rasters at once; a finer pixel takes four times the raster.
  const RasterEstimate two = estimate_raster(f.model, clusters, o, 2);
  EXPECT_GT(two.peak_bytes, one.peak_bytes);
  o.pixel = 0.5;
  const RasterEstimate fine = estimate_raster(f.model, clusters, o, 1);
  EXPECT_NEAR(static_cast<double>(fine.largest_pixels) / one.largest_pixels, 4, 0.4);
}

TEST(SimplifyMemory, ARasterAboveMaxMemoryIsRefusedBeforeItStarts) {
  repair::test::Fixture f;
  f.add(repair::test::rect(0, 0, 400, 300), 10);
  RasterOptions o;
  o.pixel = 0.01;  // 40,000 x 30,000 pixels: about 54 GB
  StageRecord record;
  try {
    SimplifyStage(o, 1, 1000).run(f.model, f.report, record);
    FAIL() << "not refused";
  } catch (const ParamError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--pixel-size 0.01: the raster stage would take about"), std::string::npos) << m;
    EXPECT_NE(m.find("more than --max-memory 1000 MB"), std::string::npos) << m;
    EXPECT_NE(m.find("would fit"), std::string::npos) << m;
    // The pixel size it names does fit.
    const double fits = std::stod(m.substr(m.rfind("--pixel-size ") + 13));
    o.pixel = fits;
    EXPECT_LE(estimate_raster(f.model, {{0}}, o, 1).peak_bytes, 1000 * 1048576.0) << fits;
  }
  EXPECT_EQ(f.model.buildings.size(), 1u);  // nothing ran
}

}  // namespace
}  // namespace citymorph::raster
