#include "core/douglas_peucker.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace citymorph
