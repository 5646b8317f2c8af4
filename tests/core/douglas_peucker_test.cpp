#include "core/douglas_peucker.h"

#include <gtest/gtest.h>

#include <random>

namespace citymorph {
namespace {

TEST(DouglasPeucker, KeepsEndsAndFarPoints) {
  const std::vector<Point> pts{{0, 0}, {1, 0.1}, {2, -0.1}, {3, 5}, {4, 0}, {5, 0}};
  EXPECT_EQ(douglas_peucker(pts, 0.5), (std::vector<std::size_t>{0, 2, 3, 4, 5}));
  EXPECT_EQ(douglas_peucker(pts, 10), (std::vector<std::size_t>{0, 5}));
  EXPECT_EQ(douglas_peucker({{0, 0}, {1, 1}}, 1), (std::vector<std::size_t>{0, 1}));
}

TEST(DouglasPeucker, DistanceToSegmentClampsToTheEnds) {
  EXPECT_DOUBLE_EQ(distance_to_segment({0, 1}, {-1, 0}, {1, 0}), 1);
  EXPECT_DOUBLE_EQ(distance_to_segment({3, 4}, {-1, 0}, {0, 0}), 5);
}

// Random polylines of three kinds: walks, pixel staircases (a crack outline's midpoints) and closed loops.
std::vector<std::vector<Point>> random_polylines(std::size_t count, std::size_t max_points) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-1.5, 1.5);
  std::uniform_int_distribution<int> dir(0, 3);
  std::vector<std::vector<Point>> out;
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t n = 3 + rng() % (max_points - 2);
    std::vector<Point> pts{{0, 0}};
    double x = 0, y = 0;
    for (std::size_t k = 1; k < n; ++k) {
      if (c % 3 == 1) {  // unit steps, mostly onwards
        const int d = dir(rng);
        (d < 2 ? x : y) += d == 3 ? -1 : 1;
      } else {
        x += step(rng) + 0.8, y += step(rng);
      }
      pts.emplace_back(x, y);
    }
    if (c % 3 == 2) pts.push_back(pts.front());
    out.push_back(pts);
  }
  return out;
}

// Whether every point between kept ones lies within the tolerance of the segment between them.
bool within(const std::vector<Point>& pts, const std::vector<std::size_t>& kept, double tolerance) {
  for (std::size_t s = 0; s + 1 < kept.size(); ++s)
    for (std::size_t k = kept[s] + 1; k < kept[s + 1]; ++k)
      if (distance_to_segment(pts[k], pts[kept[s]], pts[kept[s + 1]]) > tolerance + 1e-9) return false;
  return true;
}

// The least number of points any choice keeps, by trying every shortcut (cubic: small inputs only).
std::size_t fewest_by_brute_force(const std::vector<Point>& pts, double tolerance) {
  const std::size_t n = pts.size();
  std::vector<std::size_t> best(n, n + 1);
  best[0] = 1;
  for (std::size_t j = 1; j < n; ++j)
    for (std::size_t i = 0; i < j; ++i)
      if (within(pts, {i, j}, tolerance)) best[j] = std::min(best[j], best[i] + 1);
  return best[n - 1];
}

TEST(FewestPoints, KeepsAsFewPointsAsAnyChoiceWithinTheTolerance) {
  std::size_t fewer_than_dp = 0;
  for (const std::vector<Point>& pts : random_polylines(600, 16))
    for (double tolerance : {0.4, 1.0, 2.5}) {
      const std::vector<std::size_t> kept = fewest_points(pts, tolerance);
      ASSERT_GE(kept.size(), 2u);
      EXPECT_EQ(kept.front(), 0u);
      EXPECT_EQ(kept.back(), pts.size() - 1);
      EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
      EXPECT_TRUE(within(pts, kept, tolerance));
      EXPECT_EQ(kept.size(), fewest_by_brute_force(pts, tolerance));
      const std::size_t dp = douglas_peucker(pts, tolerance).size();
      EXPECT_LE(kept.size(), dp);
      fewer_than_dp += kept.size() < dp;
    }
  EXPECT_GT(fewer_than_dp, 50u);  // Douglas-Peucker's first split is often not the best
}

TEST(FewestPoints, LongOutlinesStayWithinTheTolerance) {
  for (const std::vector<Point>& pts : random_polylines(30, 400)) {
    const std::vector<std::size_t> kept = fewest_points(pts, 1.5);
    EXPECT_TRUE(within(pts, kept, 1.5));
    EXPECT_LE(kept.size(), douglas_peucker(pts, 1.5).size());
  }
}

// Long outlines as the tracer gives them: the midpoints of unit cracks, walls of a few to tens of metres between
// turns, so that most points lie inside straight runs.
TEST(FewestPoints, CrackOutlinesWithLongStraightRunsKeepAsFewAsAnyChoice) {
  std::mt19937 rng(11);
  for (int c = 0; c < 40; ++c) {
    std::vector<Point> pts;
    double x = 0.5, y = 0;
    int heading = 0;  // 0 east, 1 north, 2 west, 3 south
    while (pts.size() < 150) {
      const int run = 1 + static_cast<int>(rng() % (c % 2 ? 30 : 6));
      for (int k = 0; k < run; ++k) {
        pts.emplace_back(x, y);
        x += heading == 0 ? 1 : heading == 2 ? -1 : 0, y += heading == 1 ? 1 : heading == 3 ? -1 : 0;
      }
      heading = (heading + (rng() % 2 ? 1 : 3)) % 4;  // turn left or right
      if (heading == 2) heading = 0;                  // mostly onwards: never back west
    }
    for (double tolerance : {1.0, 2.5}) {
      const std::vector<std::size_t> kept = fewest_points(pts, tolerance);
      EXPECT_TRUE(within(pts, kept, tolerance));
      EXPECT_EQ(kept.size(), fewest_by_brute_force(pts, tolerance)) << "outline " << c << ", tolerance " << tolerance;
    }
  }
}

TEST(FewestPoints, StraightStaircaseIsOneWall) {
  std::vector<Point> pts;
  for (int k = 0; k <= 40; ++k) pts.emplace_back(k + 0.5, 0.5 * (k % 2));  // 40 m of half-metre steps
  EXPECT_EQ(fewest_points(pts, 0.5), (std::vector<std::size_t>{0, 40}));
}

}  // namespace
}  // namespace citymorph
