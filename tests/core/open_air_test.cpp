#include "core/open_air.h"

#include <gtest/gtest.h>

#include <vector>

namespace citymorph {
namespace {

// One of the two buildings holds the square [4, 6] x [-1, 1], a third the square [14, 16] x [-1, 1]; ways along the
// x axis and beside it.
bool in_square(const Point& p, double x) { return p.x() >= x && p.x() <= x + 2 && p.y() >= -1 && p.y() <= 1; }

TEST(OpenAir, AWayIsJudgedByItsMidpointOnly) {
  std::vector<Point> asked;
  auto inside_either = [&](const Point& p) {
    asked.push_back(p);
    return in_square(p, 4);
  };
  auto held_by_another = [&](const Point& p) { return in_square(p, 14); };
  EXPECT_FALSE(open_air(Segment(Point(0, 0), Point(10, 0)), inside_either, held_by_another));  // (5, 0): inside
  EXPECT_TRUE(open_air(Segment(Point(0, 0), Point(6, 0)), inside_either, held_by_another));    // (3, 0): off the middle
  EXPECT_TRUE(open_air(Segment(Point(0, 3), Point(10, 3)), inside_either, held_by_another));   // passes beside
  EXPECT_FALSE(open_air(Segment(Point(10, 0), Point(20, 0)), inside_either, held_by_another));  // (15, 0): a third's
  ASSERT_EQ(asked.size(), 4u);  // one point asked per way
  EXPECT_EQ(asked[0], Point(5, 0));
  EXPECT_EQ(asked[1], Point(3, 0));
  EXPECT_EQ(asked[2], Point(5, 3));
  EXPECT_EQ(asked[3], Point(15, 0));
}

TEST(OpenAir, AThirdBuildingIsNotAskedOfAWayInsideOneOfTheTwo) {
  int third_asked = 0;
  auto held_by_another = [&](const Point&) { return ++third_asked, false; };
  EXPECT_FALSE(open_air(Segment(Point(0, 0), Point(10, 0)), [](const Point&) { return true; }, held_by_another));
  EXPECT_EQ(third_asked, 0);
  EXPECT_TRUE(open_air(Segment(Point(0, 0), Point(10, 0)), [](const Point&) { return false; }, held_by_another));
  EXPECT_EQ(third_asked, 1);
}

}  // namespace
}  // namespace citymorph
