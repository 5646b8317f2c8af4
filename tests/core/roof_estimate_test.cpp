#include "core/roof_estimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "tests/support/test_support.h"

namespace citymorph {
namespace {

// The pixel centres (1 m pixels) of the rectangle [0, w] x [0, d] at least `margin` inside it, each at
// `surface(x, y)` plus Gaussian noise of 0.1 m.
std::vector<ElevationSample> roof_samples(double w, double d, const std::function<double(double, double)>& surface,
                                          std::mt19937& rng, double margin = 1) {
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<ElevationSample> out;
  for (int row = 0; row < d; ++row)
    for (int col = 0; col < w; ++col) {
      const double x = col + 0.5, y = row + 0.5;
      const double inset = std::min({x, w - x, y, d - y});
      if (inset < margin) continue;
      out.push_back({x - w / 2, y - d / 2, surface(x, y) + noise(rng), inset, col, row});
    }
  return out;
}

TEST(RoofEstimate, AFlatRoofWithAPlantBoxIsTheRoofNotTheBox) {
  std::mt19937 rng(test::random_seed());
  // 20 m x 15 m at 30 m, a 4 m x 4 m box 3 m high on it.
  const auto samples = roof_samples(20, 15, [](double x, double y) {
    return 30 + (x > 8 && x < 12 && y > 5 && y < 9 ? 3 : 0);
  }, rng);
  const auto roof = estimate_roof(samples, {});
  ASSERT_TRUE(roof);
  EXPECT_EQ(roof->kind, RoofKind::flat);
  EXPECT_NEAR(roof->top, 30, 0.05);
}

TEST(RoofEstimate, ABoxLargerThanTheRoofAroundItIsStillPlant) {
  std::mt19937 rng(test::random_seed());
  // A small roof (8 m x 8 m) whose box covers most of what lies 1 m inside the walls.
  const auto samples = roof_samples(8, 8, [](double x, double y) {
    return 12 + (x > 2 && x < 6.5 && y > 1.8 && y < 6.5 ? 3.5 : 0);
  }, rng);
  const auto roof = estimate_roof(samples, {});
  ASSERT_TRUE(roof);
  EXPECT_NEAR(roof->top, 12, 0.1);
}

TEST(RoofEstimate, APitchedRoofsTopIsItsRidge) {
  std::mt19937 rng(test::random_seed());
  // A gable across a 12 m deep house: eaves at 8 m, the ridge at 12 m along y = 6.
  const auto samples = roof_samples(18, 12, [](double, double y) { return 12 - 4 * std::abs(y - 6) / 6; }, rng);
  const auto roof = estimate_roof(samples, {});
  ASSERT_TRUE(roof);
  EXPECT_EQ(roof->kind, RoofKind::pitched);
  EXPECT_NEAR(roof->top, 12, 0.2);
  // The percentiles of the samples miss the ridge; the 90th is what City4CFD takes.
  RoofOptions p90;
  p90.percentile = 90;
  EXPECT_LT(estimate_roof(samples, p90)->top, 11.8);
}

TEST(RoofEstimate, AHipRoofWhoseRidgeIsOffTheGridStillGivesTheRidge) {
  std::mt19937 rng(test::random_seed());
  // The ridge at y = 6.3 (between pixel centres), steep faces (40 degrees).
  const auto samples = roof_samples(16, 12.6, [](double, double y) { return 20 - 0.84 * std::abs(y - 6.3); }, rng);
  const auto roof = estimate_roof(samples, {});
  ASSERT_TRUE(roof);
  EXPECT_EQ(roof->kind, RoofKind::pitched);
  EXPECT_NEAR(roof->top, 20, 0.25);
}

TEST(RoofEstimate, ATreeOverOneWallIsNotTheRoof) {
  std::mt19937 rng(test::random_seed());
  // A crown 5 m in radius, 16 m high, centred 1 m outside the wall x = 0 of a roof at 9 m.
  const auto samples = roof_samples(20, 14, [](double x, double y) {
    const double r = std::hypot(x + 1, y - 7);
    const double crown = r < 5 ? 11 + std::sqrt(25 - r * r) : 0;
    return std::max(9.0, crown);
  }, rng);
  const auto roof = estimate_roof(samples, {});
  ASSERT_TRUE(roof);
  EXPECT_EQ(roof->kind, RoofKind::flat);
  EXPECT_NEAR(roof->top, 9, 0.05);
}

TEST(RoofEstimate, OutliersAndMissingSamplesDoNotMoveTheRoof) {
  std::mt19937 rng(test::random_seed());
  auto samples = roof_samples(24, 18, [](double, double) { return 15; }, rng);
  // 60% of the samples gone (no-data), 3% of the rest tens of metres off.
  std::bernoulli_distribution gone(0.6), wild(0.03);
  std::vector<ElevationSample> kept;
  for (ElevationSample s : samples) {
    if (gone(rng)) continue;
    if (wild(rng)) s.z += (kept.size() % 2 ? 40 : -25);
    kept.push_back(s);
  }
  const auto roof = estimate_roof(kept, {});
  ASSERT_TRUE(roof);
  EXPECT_NEAR(roof->top, 15, 0.05);
}

TEST(RoofEstimate, TooFewSamplesGiveNoRoof) {
  const std::vector<ElevationSample> three = {{0, 0, 5, 1, 0, 0}, {1, 0, 5, 1, 1, 0}, {0, 1, 5, 1, 0, 1}};
  EXPECT_FALSE(estimate_roof(three, {}));
}

TEST(RoofEstimate, TheGroundBesideABuildingIsItsPlaneNotTheCars) {
  std::mt19937 rng(test::random_seed());
  // Open ground sloping 5% in x, with a few cars (1.5 m) on it: its height at the building's centre (0, 0).
  auto ground = roof_samples(30, 30, [](double x, double y) {
    return 100 + 0.05 * (x - 15) + ((int(x) * 7 + int(y) * 3) % 11 == 0 ? 1.5 : 0);
  }, rng, 0);
  const auto z = ground_at(ground, 0, 0, 0.3);
  ASSERT_TRUE(z);
  EXPECT_NEAR(*z, 100, 0.05);
}

TEST(RoofEstimate, PercentilesAreLinearBetweenOrderStatistics) {
  std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(percentile_of(v, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile_of(v, 100), 4);
  EXPECT_DOUBLE_EQ(percentile_of(v, 0), 1);
}

}  // namespace
}  // namespace citymorph
