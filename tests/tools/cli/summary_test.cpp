#include "tools/cli/summary.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/test_support.h"

namespace citymorph {
namespace {

TEST(InputSummary, OnePerInputThenAllOfThem) {
  Report report;
  report.add_source("a:0", "a.shp", 0);
  report.add_source("a:1", "a.shp", 1);  // rejected: counted as a feature, no polygon
  report.add_source("b:0", "b.shp", 0);
  report.inputs = {InputRecord{"a.shp", "a", "ESRI Shapefile", 2, ""}, InputRecord{"b.shp", "b", "ESRI Shapefile", 1, ""}};
  CityModel m;
  m.buildings.push_back(test::rect_building(1, 0, 0, 10, 4, 6));   // edges 10, 4, 10, 4: two under 5 m
  m.buildings.back().sources = {SourceRef{"a:0", 0}};
  m.buildings.push_back(test::rect_building(2, 20, 0, 30, 10, 12));
  m.buildings.back().sources = {SourceRef{"b:0", 0}};
  m.buildings.push_back(test::rect_building(3, 40, 0, 46, 6, std::nan("")));  // no usable height
  m.buildings.back().sources = {SourceRef{"b:0", 1}};

  const std::vector<InputSummary> s = summarize_inputs(m, report);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].file, "a.shp");
  EXPECT_EQ(s[0].features, 2u);
  EXPECT_EQ(s[0].polygons, 1u);
  EXPECT_EQ(s[0].edges, 4u);
  EXPECT_EQ(s[0].short_edges, 2u);
  EXPECT_DOUBLE_EQ(s[0].area, 40);
  EXPECT_EQ(s[1].file, "b.shp");
  EXPECT_EQ(s[1].polygons, 2u);
  EXPECT_EQ(s[1].with_height, 1u);
  EXPECT_DOUBLE_EQ(s[1].max_x, 46);
  EXPECT_EQ(s[2].file, "(all inputs)");
  EXPECT_EQ(s[2].features, 3u);
  EXPECT_EQ(s[2].polygons, 3u);
  EXPECT_EQ(s[2].with_height, 2u);
  EXPECT_DOUBLE_EQ(s[2].height_median, 9);  // of 6 and 12
  EXPECT_DOUBLE_EQ(s[2].min_x, 0);
  EXPECT_DOUBLE_EQ(s[2].max_y, 10);
}

}  // namespace
}  // namespace citymorph
