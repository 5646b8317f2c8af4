// Open air between two buildings, the rule of 302 and 502: the way between them has its midpoint inside neither of
// them, and in no other building, on no wall and within a millimetre of none.
#include "repair/validate/open_air.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace citymorph::validate {
namespace {

using test::rect_building;

// Buildings 0 (x 0-2) and 1 (x 6-8), 4 m apart, each a neighbour of every other building given.
struct Street {
  std::vector<Building> buildings{rect_building(1, 0, 0, 2, 10, 10), rect_building(2, 6, 0, 8, 10, 10)};
  std::vector<std::vector<std::size_t>> neighbours() const {
    std::vector<std::vector<std::size_t>> n(buildings.size());
    for (std::size_t i = 0; i < buildings.size(); ++i)
      for (std::size_t j = 0; j < buildings.size(); ++j)
        if (i != j) n[i].push_back(j);
    return n;
  }
  bool open(const Segment& way) const { return open_air(buildings, neighbours(), 0, 1, way); }
};

const Segment across(Point(2, 5), Point(6, 5));

TEST(OpenAir, AnEmptyStreetIsOpenAir) { EXPECT_TRUE(Street().open(across)); }

TEST(OpenAir, ABuildingInTheStreetHoldsItsMiddle) {
  Street s;
  s.buildings.push_back(rect_building(3, 3, 4, 5, 6, 10));
  EXPECT_FALSE(s.open(across));
  EXPECT_TRUE(s.open(Segment(Point(2, 9), Point(6, 9))));  // beside it, the street is open
}

TEST(OpenAir, AWayIsJudgedByItsMiddle) {
  Street s;
  s.buildings.push_back(rect_building(3, 2.5, 4, 3.5, 6, 10));  // across the way, off its middle (x 4)
  EXPECT_TRUE(s.open(across));  // the street has air around it, as GEOS's oracle sees it
}

TEST(OpenAir, AWallWithinAMillimetreOfTheMiddleHoldsIt) {
  Street s;
  s.buildings.push_back(rect_building(3, 3, 5.0005, 5, 8, 10));  // 0.5 mm above the middle (4, 5)
  EXPECT_FALSE(s.open(across));
  s.buildings.back() = rect_building(3, 3, 5.002, 5, 8, 10);  // 2 mm: the way passes under it
  EXPECT_TRUE(s.open(across));
}

TEST(OpenAir, AWayThroughOneOfTheTwoIsNoGap) {
  const std::vector<Building> two{rect_building(1, 0, 0, 10, 10, 10), rect_building(2, 11, 0, 13, 10, 10)};
  const std::vector<std::vector<std::size_t>> neighbours{{1}, {0}};
  EXPECT_FALSE(open_air(two, neighbours, 0, 1, Segment(Point(0, 5), Point(11, 5))));  // from 0's far wall, through it
  EXPECT_TRUE(open_air(two, neighbours, 0, 1, Segment(Point(10, 5), Point(11, 5))));
}

TEST(OpenAir, OnlyTheNeighboursGivenAreLookedAt) {
  Street s;
  s.buildings.push_back(rect_building(3, 3, 4, 5, 6, 10));
  const std::vector<std::vector<std::size_t>> none(3);
  EXPECT_TRUE(open_air(s.buildings, none, 0, 1, across));
}

}  // namespace
}  // namespace citymorph::validate
