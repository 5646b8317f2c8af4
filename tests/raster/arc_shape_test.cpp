// The shape of one arc: the points it keeps, collinear points dropped, jogs removed, walls turned to a direction.
// The arc's two ends never move.
#include "raster/arc_shape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/segment_geometry.h"

namespace citymorph::raster {
namespace {

std::vector<long> ids_for(const std::vector<Point>& pts) {
  std::vector<long> ids;
  for (std::size_t k = 0; k < pts.size(); ++k) ids.push_back(static_cast<long>(k));
  return ids;
}

TEST(ArcShape, KeptPointsDropABumpWithinTheToleranceAndKeepACorner) {
  const std::vector<Point> pts = {{0, 0}, {2, 0.1}, {4, 0}, {6, 0}, {6, 2}, {6, 4}};
  for (bool fewest : {false, true}) {
    const std::vector<std::size_t> kept = kept_points(pts, 0.5, fewest);
    EXPECT_EQ(kept, (std::vector<std::size_t>{0, 3, 5})) << (fewest ? "fewest" : "dp");
  }
  EXPECT_EQ(kept_points(pts, 0.05, true).size(), 4u);  // the bump stays at a tighter tolerance
}

TEST(ArcShape, DropCollinearKeepsTheEndsAndEveryTurn) {
  std::vector<Point> pts = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 3}};
  std::vector<long> ids = ids_for(pts);
  drop_collinear(pts, ids);
  EXPECT_EQ(pts, (std::vector<Point>{{0, 0}, {2, 0}, {2, 3}}));
  EXPECT_EQ(ids, (std::vector<long>{0, 2, 4}));
  // A point repeated is dropped with the others on the line; the one kept at the corner is the last of them.
  std::vector<Point> twice = {{0, 0}, {2, 0}, {2, 0}, {2, 3}};
  std::vector<long> twice_ids = ids_for(twice);
  drop_collinear(twice, twice_ids);
  EXPECT_EQ(twice, (std::vector<Point>{{0, 0}, {2, 0}, {2, 3}}));
}

TEST(ArcShape, AJogBetweenTwoParallelWallsGoes) {
  // A 20 m wall with a 0.5 m offset half way along.
  std::vector<Point> pts = {{0, 0}, {10, 0}, {10, 0.5}, {20, 0.5}, {20, 10}};
  std::vector<long> ids = ids_for(pts);
  long fresh = -1;
  EXPECT_GE(remove_jogs(pts, ids, 3.0, fresh), 1u);
  EXPECT_EQ(pts.front(), Point(0, 0));
  EXPECT_EQ(pts.back(), Point(20, 10));
  EXPECT_EQ(ids.size(), pts.size());
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) EXPECT_GT(length(pts[k], pts[k + 1]), 1.0) << "a jog is left";
  // Below the tolerance it stays.
  std::vector<Point> kept = {{0, 0}, {10, 0}, {10, 0.5}, {20, 0.5}, {20, 10}};
  std::vector<long> kept_ids = ids_for(kept);
  EXPECT_EQ(remove_jogs(kept, kept_ids, 0.2, fresh), 0u);
  EXPECT_EQ(kept.size(), 5u);
}

TEST(ArcShape, WallsNearADirectionTurnToItAndMeetWhereTheirLinesMeet) {
  // Two walls about 1 degree off east and north; the ends stay, so the corner moves to (10.2, 0).
  std::vector<Point> pts = {{0, 0}, {10, 0.2}, {10.2, 10}};
  std::vector<long> ids = ids_for(pts);
  long fresh = -1;
  const double deg = M_PI / 180;
  EXPECT_EQ(regularise(pts, ids, {0.0}, 2 * deg, 0.5, 0.5, fresh), 2u);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts.front(), Point(0, 0));
  EXPECT_EQ(pts.back(), Point(10.2, 10));
  EXPECT_NEAR(pts[1].x(), 10.2, 1e-9);
  EXPECT_NEAR(pts[1].y(), 0, 1e-9);
  // Both walls farther off than the angle allows (5.7 and 6.3 degrees): nothing turns.
  std::vector<Point> steep = {{0, 0}, {10, 1}, {11, 10}};
  std::vector<long> steep_ids = ids_for(steep);
  EXPECT_EQ(regularise(steep, steep_ids, {0.0}, 2 * deg, 0.5, 0.5, fresh), 0u);
  EXPECT_EQ(steep[1], Point(10, 1));
}

}  // namespace
}  // namespace citymorph::raster
