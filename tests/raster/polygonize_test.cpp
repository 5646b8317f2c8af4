// Crack polygonization, label clean-up and clustering on synthetic images.
#include "raster/polygonize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>

#include "core/geometry_stats.h"
#include "raster/labels.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"
#include "tests/support/test_support.h"

namespace citymorph::raster {
namespace {

Grid grid_of(const cv::Mat& m) {
  Grid g;
  g.x0 = 100, g.y0 = 200, g.pixel = 1;
  g.cols = m.cols, g.rows = m.rows;
  return g;
}

CityModel model_of(const std::vector<Footprint>& footprints) {
  CityModel model;
  for (std::size_t r = 1; r < footprints.size(); ++r) {
    Building b;
    b.id = static_cast<int>(r);
    b.footprint = footprints[r];
    model.buildings.push_back(b);
  }
  return model;
}

TEST(Polygonize, NeighboursShareTheirWallExactly) {
  cv::Mat m = cv::Mat::zeros(12, 14, CV_32S);
  m(cv::Rect(2, 2, 5, 7)).setTo(1);
  m(cv::Rect(7, 2, 4, 7)).setTo(2);
  PolygonizeCounts counts;
  const auto f = polygonize(m, 2, grid_of(m), {}, {}, counts);
  EXPECT_NEAR(footprint_area(f[1]), 35, 1e-9);
  EXPECT_NEAR(footprint_area(f[2]), 28, 1e-9);
  const validate::PairContact c = validate::pair_contact(f[1], f[2], 1.5);
  EXPECT_NEAR(c.shared_length, 7, 1e-9);
  EXPECT_FALSE(c.overlap);
  EXPECT_EQ(f[1].outer_boundary().size(), 4u);
}

TEST(Polygonize, IslandInACourtyardBecomesAHole) {
  cv::Mat m = cv::Mat::zeros(20, 20, CV_32S);
  m(cv::Rect(2, 2, 16, 16)).setTo(1);
  m(cv::Rect(6, 6, 8, 8)).setTo(0);
  m(cv::Rect(8, 8, 4, 4)).setTo(2);
  PolygonizeCounts counts;
  const auto f = polygonize(m, 2, grid_of(m), {}, {}, counts);
  ASSERT_EQ(f[1].number_of_holes(), 1u);
  EXPECT_NEAR(footprint_area(f[1]), 16 * 16 - 64, 1e-9);
  EXPECT_NEAR(footprint_area(f[2]), 16, 1e-9);
  EXPECT_TRUE(validate::is_valid(validate::validate_footprint(f[1])));
}

TEST(Labels, CornerOnlyContactsAreResolved) {
  cv::Mat m = cv::Mat::zeros(6, 6, CV_32S);
  m.at<int>(2, 2) = 1, m.at<int>(3, 3) = 2;  // two buildings meeting at a corner
  m.at<int>(1, 4) = 3, m.at<int>(2, 5) = 3;  // one building pinched at a corner
  EXPECT_GT(resolve_corner_contacts(m), 0u);
  EXPECT_EQ(resolve_corner_contacts(m), 0u);
  cv::Mat regions;
  std::vector<int> label;
  const int n = label_regions(m, regions, label);
  int threes = 0;
  for (int r = 1; r <= n; ++r) threes += label[r] == 3;
  EXPECT_EQ(threes, 1);
}

// Random blob images, cleaned the way the stage cleans them, polygonized with strong simplification:
// every polygon valid, no overlaps, T-joints or corner-only contacts. Replay a failure with the printed seed:
// CITYMORPH_SEED=<seed> test_raster --gtest_filter=Polygonize.Random*
TEST(Polygonize, RandomLabelImagesGiveAConformingPartition) {
  const unsigned seed = test::random_seed();
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("seed " + std::to_string(seed) + " trial " + std::to_string(trial));
    cv::Mat m = cv::Mat::zeros(48, 48, CV_32S);
    std::uniform_int_distribution<int> pos(3, 40), size(2, 14), label(1, 6);
    for (int k = 0; k < 14; ++k) m(cv::Rect(pos(rng), pos(rng), size(rng), size(rng)) & cv::Rect(3, 3, 42, 42)).setTo(label(rng));
    for (int k = 0; k < 30; ++k) m.at<int>(pos(rng), pos(rng)) = label(rng) % 3;  // speckle and holes
    resolve_corner_contacts(m);
    cv::Mat regions;
    std::vector<int> region_label;
    const int n = label_regions(m, regions, region_label);
    std::vector<Point> sources;
    for (int k = 0; k < 50; ++k) sources.push_back(Point(100 + pos(rng) + 0.3, 200 - pos(rng) - 0.4));
    PolygonizeOptions o;
    o.arc_tolerance = 3, o.jog_tolerance = 3, o.recover_distance = 1;
    PolygonizeCounts counts;
    const auto f = polygonize(regions, n, grid_of(m), sources, o, counts);
    for (int r = 1; r <= n; ++r) {
      ASSERT_FALSE(f[r].outer_boundary().is_empty()) << "region " << r;
      const auto problems = validate::validate_footprint(f[r]);
      EXPECT_TRUE(validate::is_valid(problems)) << "region " << r << ": " << problems.front().message << "\n"
                                              << f[r];
    }
    for (const Finding& x : validate::validate_partition(model_of(f), 0.0))
      EXPECT_TRUE(x.code != Code::partition_overlap && x.code != Code::partition_t_joint &&
                  x.code != Code::partition_corner_contact)
          << x.message;
  }
}

// A `side` m square centred at (cx, cy) in the world frame of grid_of, turned by `turn` radians, rasterized as
// region 1 of `m`: its walls are staircases. `left_out(u, v)`: whether a point in the square's own frame (u along its
// first wall's normal) stays ground.
void rasterize_turned_square(cv::Mat& m, double side, double turn, double cx, double cy,
                             const std::function<bool(double, double)>& left_out = {}) {
  const Grid g = grid_of(m);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const double x = g.x0 + c + 0.5 - cx, y = g.y0 - r - 0.5 - cy;
      const double u = x * std::cos(turn) + y * std::sin(turn), v = -x * std::sin(turn) + y * std::cos(turn);
      if (std::abs(u) < side / 2 && std::abs(v) < side / 2 && !(left_out && left_out(u, v))) m.at<int>(r, c) = 1;
    }
}

// A 30 m square turned 30 degrees, rasterized: its walls are staircases. Simplified walls are fitted through the
// middle of the cracks they replace, so the outline's area is the square's within 1%; walls from kept crack point
// to kept crack point lie on one side of each staircase (without the fit: 872 m2, -3.1%).
TEST(Polygonize, TurnedSquareKeepsItsAreaWithoutSourceVertices) {
  const double side = 30;
  cv::Mat m = cv::Mat::zeros(50, 50, CV_32S);
  rasterize_turned_square(m, side, 30 * M_PI / 180, 125, 175);
  const Grid g = grid_of(m);
  PolygonizeOptions o;
  o.recover_distance = 0;  // no source to recover: the walls come from the pixels alone
  o.fit_walls = true;
  PolygonizeCounts counts;
  const auto f = polygonize(m, 1, g, {}, o, counts);
  EXPECT_LE(f[1].outer_boundary().size(), 5u);
  EXPECT_NEAR(footprint_area(f[1]), side * side, 0.01 * side * side);
  EXPECT_TRUE(validate::is_valid(validate::validate_footprint(f[1])));
}

// The same kind of turned square (40 m, 30 degrees) with a narrow wedge cut 12 m into one wall, 2 m wide at the
// wall: simplified, the outline runs into the wedge's tip and must follow its cracks more closely there. Only that
// part is simplified less: the outline keeps its three other walls as one edge each. (Lowering the whole arc put
// the half of the outline around the wedge back on its staircase: 32 corners.)
TEST(Polygonize, AConflictSimplifiesLessOnlyWhereItIs) {
  const double side = 40, depth = 12, width = 2;
  cv::Mat m = cv::Mat::zeros(64, 64, CV_32S);
  rasterize_turned_square(m, side, 30 * M_PI / 180, 130, 170, [&](double u, double v) {
    const double in = side / 2 - u;  // how far into the building from the wall at u = side / 2
    return in < depth && std::abs(v - 3) < width / 2 * (depth - in) / depth;
  });
  const Grid g = grid_of(m);
  PolygonizeOptions o;  // as without clustering
  o.arc_tolerance = 1.5, o.jog_tolerance = 1.5, o.clearance = 0, o.recover_distance = 0, o.fit_walls = true;
  PolygonizeCounts counts;
  const auto f = polygonize(m, 1, g, {}, o, counts);
  EXPECT_GT(counts.arc_cuts, 0u);
  EXPECT_TRUE(validate::is_valid(validate::validate_footprint(f[1])));
  std::size_t long_walls = 0;
  const auto& outer = f[1].outer_boundary();
  for (auto e = outer.edges_begin(); e != outer.edges_end(); ++e)
    long_walls += std::sqrt(CGAL::to_double(e->squared_length())) > 30;
  EXPECT_EQ(long_walls, 3u) << f[1];  // the fourth is the wall the wedge cuts in two
  EXPECT_LE(outer.size(), 10u) << f[1];
}

// Building 1's pixels end 2 m from building 2's straight west wall, but its source has its two east corners 0.8 m
// further east, where simplification would recover them; 3 m of clearance. The two face each other across open
// ground (core/open_air.h), so the east wall may not come closer to building 2 than the traced 2 m: those corners
// are not recovered. Joined by a wall at the top, they touch and are no longer apart: the corners are recovered and
// the gap is 1.2 m, which shows the rule is what holds the wall back.
TEST(Polygonize, BuildingsFacingAcrossOpenGroundComeNoCloserThanTraced) {
  auto image = [](bool joined) {
    cv::Mat m = cv::Mat::zeros(26, 40, CV_32S);
    for (int r = 0; r < 26; ++r)
      for (int c = 0; c < 40; ++c) {
        if (r >= 3 && r < 23 && c < 20) m.at<int>(r, c) = 1;
        else if (c >= 22 || (joined && r < 3 && c >= 10)) m.at<int>(r, c) = 2;
      }
    return m;
  };
  const std::vector<Point> sources = {{100, 197}, {120.8, 197}, {120.8, 177}, {100, 177}};
  PolygonizeOptions o;
  o.recover_distance = 1, o.clearance = 3;
  for (bool joined : {false, true}) {
    SCOPED_TRACE(joined ? "joined" : "apart");
    const cv::Mat m = image(joined);
    PolygonizeCounts counts;
    const auto f = polygonize(m, 2, grid_of(m), sources, o, counts);
    // Building 2's west wall stays straight at x = 122; building 1 reaches as far east as its east wall.
    double east = 0;
    for (const Point& p : f[1].outer_boundary()) east = std::max(east, CGAL::to_double(p.x()));
    const double gap = 122 - east;
    std::printf("%s: %.3f m between them, %zu arcs lowered, %zu recovered\n", joined ? "joined" : "apart", gap,
                counts.arcs_lowered, counts.recovered);
    if (joined) EXPECT_NEAR(gap, 1.2, 1e-9);
    else EXPECT_GE(gap, 2.0 - 1e-6);
  }
}

}  // namespace
}  // namespace citymorph::raster
