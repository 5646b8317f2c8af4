#include "core/box_pairs.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

std::vector<Building> squares(std::initializer_list<double> xs) {
  std::vector<Building> b;
  for (double x : xs) {
    Ring r;
    r.push_back(Point(x, 0)), r.push_back(Point(x + 10, 0)), r.push_back(Point(x + 10, 10)), r.push_back(Point(x, 10));
    b.push_back(Building{static_cast<int>(b.size()) + 1, {}, Footprint(r), 10.0});
  }
  return b;
}

TEST(BoxPairs, PairsWithinTwiceTheMarginSorted) {
  const auto b = squares({28, 0, 14, 60});  // gaps: 0-14 and 14-28 are 4 m apart, 60 is 22 m away
  EXPECT_EQ(box_pairs(b, 2.5), (std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}, {1, 2}}));
  EXPECT_TRUE(box_pairs(b, 1.5).empty());
}

TEST(BoxPairs, GroupsJoinTransitively) {
  const auto c = box_groups(squares({0, 14, 28, 60}), 2.5);  // reach 5 m: gaps of 4 m join, 22 m does not
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(c[1], (std::vector<std::size_t>{3}));
}

}  // namespace
}  // namespace citymorph
