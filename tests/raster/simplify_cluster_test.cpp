// One cluster through the raster stage: its grid, the closing that joins neighbours of a similar height, the
// height rule that keeps a tower apart, the opening that removes what is too thin unless it is tall.
#include "raster/simplify_cluster.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "tests/support/test_support.h"

namespace citymorph::raster {
namespace {

std::vector<const Building*> pointers(const std::vector<Building>& buildings) {
  std::vector<const Building*> out;
  for (const Building& b : buildings) out.push_back(&b);
  return out;
}

double area_of(const ClusterResult::Group& g) {
  double a = 0;
  for (const Footprint& f : g.pieces) a += footprint_area(f);
  return a;
}

TEST(SimplifyCluster, TheGridHoldsTheBuildingsWithAMarginOfTheLargerToleranceAndThreePixels) {
  const std::vector<Building> b = {test::rect_building(1, 100, 200, 110, 210, 10),
                                   test::rect_building(2, 130, 190, 140, 200, 10)};
  RasterOptions o;
  o.feature_size = 7;
  const Grid g = cluster_grid(pointers(b), o);
  EXPECT_LE(g.x0, 100 - 7 - 3);
  EXPECT_GE(g.y0, 210 + 7 + 3);
  EXPECT_GE(g.x0 + g.cols * g.pixel, 140 + 7 + 3);
  EXPECT_LE(g.y0 - g.rows * g.pixel, 190 - 7 - 3);
}

TEST(SimplifyCluster, NeighboursAcrossAHairlineGapOfASimilarHeightBecomeOne) {
  // Two 10 x 20 m houses 0.4 m apart, 10 and 12 m tall.
  const std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 20, 10), test::rect_building(2, 10.4, 0, 20.4, 20, 12)};
  const ClusterResult r = simplify_cluster(pointers(b), RasterOptions{});
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_EQ(r.groups[0].members, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.merges, 1u);
  EXPECT_NEAR(r.groups[0].height, 11.0, 0.05);  // area-weighted, the areas equal
  EXPECT_NEAR(area_of(r.groups[0]), 20.4 * 20, 20.0) << "the gap is not closed";
  EXPECT_TRUE(r.gone.empty());
}

TEST(SimplifyCluster, ATowerBesideAHouseStaysApartAndTheyShareTheWall) {
  const std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 20, 10), test::rect_building(2, 10.4, 0, 20.4, 20, 40)};
  const ClusterResult r = simplify_cluster(pointers(b), RasterOptions{});
  ASSERT_EQ(r.groups.size(), 2u);
  EXPECT_EQ(r.merges, 0u);
  // The gap is closed between them, not left open: their areas add up to the whole row.
  EXPECT_NEAR(area_of(r.groups[0]) + area_of(r.groups[1]), 20.4 * 20, 20.0);
}

TEST(SimplifyCluster, WithoutClusteringAGapWiderThanAPixelStaysAndNothingMerges) {
  // 2.5 m apart: narrower than T_c, so clustering closes it; at 1 m pixels it is no rounding either.
  const std::vector<Building> b = {test::rect_building(1, 0, 0, 10, 20, 10), test::rect_building(2, 12.5, 0, 22.5, 20, 12)};
  EXPECT_EQ(simplify_cluster(pointers(b), RasterOptions{}).groups.size(), 1u);
  RasterOptions off;
  off.cluster = false;
  const ClusterResult r = simplify_cluster(pointers(b), off);
  ASSERT_EQ(r.groups.size(), 2u);
  EXPECT_EQ(r.merges, 0u);
  EXPECT_NEAR(area_of(r.groups[0]) + area_of(r.groups[1]), 400.0, 20.0);  // the 50 m2 gap stays open
}

TEST(SimplifyCluster, AShedThinnerThanTheFeatureSizeGoesUnlessItIsTall) {
  // A 3 x 20 m shed alone: the opening by T_f = 5 m leaves nothing of it.
  const std::vector<Building> shed = {test::rect_building(1, 0, 0, 3, 20, 6)};
  RasterOptions o;
  o.keep_tall = std::nullopt;
  const ClusterResult r = simplify_cluster(pointers(shed), o);
  EXPECT_TRUE(r.groups.empty());
  ASSERT_EQ(r.gone.size(), 1u);
  EXPECT_EQ(r.gone[0].absorbed_by, -1);
  EXPECT_NEAR(r.gone[0].width, 3.0, 1.0);
  // At least --keep-tall high, it stays.
  o.keep_tall = 5;
  const ClusterResult kept = simplify_cluster(pointers(shed), o);
  ASSERT_EQ(kept.groups.size(), 1u);
  EXPECT_EQ(kept.kept_tall, 1u);
}

}  // namespace
}  // namespace citymorph::raster
