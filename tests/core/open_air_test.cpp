#include "core/open_air.h"

#include <gtest/gtest.h>

#include <vector>

namespace citymorph {
namespace {

TEST(OpenAir, AWayIsJudgedByItsMidpointOnly) {
  // A building holds the square [4, 6] x [-1, 1]; ways along the x axis.
  std::vector<Point> asked;
  auto held = [&](const Point& p) {
    asked.push_back(p);
    return p.x() >= 4 && p.x() <= 6 && p.y() >= -1 && p.y() <= 1;
  };
  EXPECT_FALSE(open_air_at_midpoint(Segment(Point(0, 0), Point(10, 0)), held));  // its middle (5, 0) is held
  EXPECT_TRUE(open_air_at_midpoint(Segment(Point(0, 0), Point(6, 0)), held));    // (3, 0): the square off its middle
  EXPECT_TRUE(open_air_at_midpoint(Segment(Point(0, 3), Point(10, 3)), held));   // passes beside the square
  ASSERT_EQ(asked.size(), 3u);  // one point asked per way
  EXPECT_EQ(asked[0], Point(5, 0));
  EXPECT_EQ(asked[1], Point(3, 0));
  EXPECT_EQ(asked[2], Point(5, 3));
}

}  // namespace
}  // namespace citymorph
