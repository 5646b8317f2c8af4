#include "io/wkt.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace citymorph::io {
namespace {

TEST(Wkt, APolygonWithAHoleGoesThereAndBack) {
  const std::string text = "POLYGON ((0 0,10 0,10 8,0 8,0 0),(2 2,2 4,4 4,4 2,2 2))";
  const std::vector<Footprint> polygons = polygons_from_wkt(text);
  ASSERT_EQ(polygons.size(), 1u);
  EXPECT_EQ(polygons[0].outer_boundary().size(), 4u);  // the closing vertex dropped
  ASSERT_EQ(polygons[0].number_of_holes(), 1u);
  EXPECT_EQ(to_wkt(polygons), text);
}

TEST(Wkt, AMultiPolygonKeepsItsPartsAndTheirOrientation) {
  // The second part written clockwise stays clockwise: rings come as written.
  const std::vector<Footprint> polygons =
      polygons_from_wkt("MULTIPOLYGON (((0 0,1 0,1 1,0 1,0 0)),((5 5,5 6,6 6,6 5,5 5)))");
  ASSERT_EQ(polygons.size(), 2u);
  EXPECT_GT(polygons[0].outer_boundary().area(), 0);
  EXPECT_LT(polygons[1].outer_boundary().area(), 0);
  EXPECT_EQ(to_wkt(polygons).rfind("MULTIPOLYGON", 0), 0u);
}

TEST(Wkt, TextThatIsNotAPolygonIsRefused) {
  EXPECT_THROW(polygons_from_wkt("POLYGON ((0 0, 1"), std::runtime_error);
  EXPECT_THROW(polygons_from_wkt("LINESTRING (0 0,1 1)"), std::runtime_error);
}

}  // namespace
}  // namespace citymorph::io
