// A wind-rose study: the direction list, which sectors are inlets for directions on and between sector centres, the
// radius rule, and the blockage of the worst direction.
#include "core/wind_rose.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/cfd/domain_stage.h"
#include "tests/support/test_support.h"

namespace citymorph {

using cfd::size_domain;
namespace {

TEST(WindRose, DirectionListsAndRanges) {
  EXPECT_EQ(parse_wind_directions("0:360:90"), (std::vector<double>{0, 90, 180, 270}));
  EXPECT_EQ(parse_wind_directions("0,45,270"), (std::vector<double>{0, 45, 270}));
  EXPECT_EQ(parse_wind_directions("360"), (std::vector<double>{0}));
  // A step that does not divide the range stops at the last direction below STOP.
  EXPECT_EQ(parse_wind_directions("0:100:40"), (std::vector<double>{0, 40, 80}));
  EXPECT_EQ(parse_wind_directions("10:360:30").size(), 12u);
  for (const char* bad : {"", " ", "0:360", "0:360:0", "0:360:-30", "90:0:30", "0,90,90", "0,360", "a,b", "400",
                          "-10", "0:360:x"})
    EXPECT_THROW(parse_wind_directions(bad), ParamError) << bad;
  EXPECT_FALSE(check_wind_directions(""));  // not a study
  EXPECT_TRUE(check_wind_directions("0,0"));
}

// 12 sectors, the first centred on north. Wind from the north (0): the flow goes south, in through the northern
// sectors; the sectors centred east and west (3 and 9) lie along the flow and are outlets.
TEST(WindRose, SectorsOnAndBetweenCentres) {
  std::vector<int> inlets;
  for (int k = 0; k < 12; ++k)
    if (sector_is_inlet(k, 12, 0)) inlets.push_back(k);
  EXPECT_EQ(inlets, (std::vector<int>{0, 1, 2, 10, 11}));
  // From 15 degrees (between the centres of sectors 0 and 1): the six sectors centred within 90 degrees of it, 300
  // to 90.
  inlets.clear();
  for (int k = 0; k < 12; ++k)
    if (sector_is_inlet(k, 12, 15)) inlets.push_back(k);
  EXPECT_EQ(inlets, (std::vector<int>{0, 1, 2, 3, 10, 11}));
  // From the west (270): the western sectors.
  inlets.clear();
  for (int k = 0; k < 8; ++k)
    if (sector_is_inlet(k, 8, 270)) inlets.push_back(k);
  EXPECT_EQ(inlets, (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(sector_name(0), "sector_00");
  EXPECT_EQ(sector_name(11), "sector_11");
}

CityModel two_blocks() {
  CityModel m;
  // A long, thin block across the north-south axis: it blocks a northerly wind the most.
  m.buildings.push_back(test::rect_building(1, -60, -5, 60, 5, 20));
  m.buildings.push_back(test::rect_building(2, -5, 30, 5, 40, 10));
  return m;
}

TEST(WindRose, TheRadiusHoldsTheInletAndOutletDistancesEveryWay) {
  EXPECT_DOUBLE_EQ(rose_radius(50, 100, 300), 350);
  Params p;
  p.wind_directions = "0:360:90";
  p.max_blockage = 1;  // no enlargement here
  const CityModel m = two_blocks();
  const Domain d = size_domain(m, p);
  ASSERT_TRUE(d.rose);
  EXPECT_TRUE(d.rose->round);
  EXPECT_EQ(d.rose->sectors, 12);
  // The centre of the extent (0, 17.5); the farthest corner (60, -5) or (-60, -5); H = 20: 15 H = 300 m outlet.
  const double farthest = std::hypot(60.0, 22.5);
  EXPECT_DOUBLE_EQ(d.rose->radius, farthest + 15 * 20);
  EXPECT_DOUBLE_EQ(d.z1, 6 * 20);
  // The background box holds the polygon's corners.
  for (const Point& c : d.rose->corners()) {
    EXPECT_GT(CGAL::to_double(c.x()), d.x0);
    EXPECT_LT(CGAL::to_double(c.x()), d.x1);
    EXPECT_GT(CGAL::to_double(c.y()), d.y0);
    EXPECT_LT(CGAL::to_double(c.y()), d.y1);
  }
  EXPECT_EQ(d.rose->corners().size(), 12u * 6);
  ASSERT_EQ(d.rose->directions.size(), 4u);
  EXPECT_EQ(d.rose->directions[0].inlets, (std::vector<int>{0, 1, 2, 10, 11}));
}

// The worst direction decides: from the north the long block shows 120 m x 20 m, from the east 10 m x 20 m (and the
// small block behind it); the radius and top grow until that direction's blockage is at the limit.
TEST(WindRose, TheWorstDirectionsBlockageIsWithinTheLimit) {
  Params p;
  p.wind_directions = "0,90";
  p.max_blockage = 0.01;
  const Domain d = size_domain(two_blocks(), p);
  ASSERT_TRUE(d.rose);
  const RoseDirection &north = d.rose->directions[0], &east = d.rose->directions[1];
  EXPECT_DOUBLE_EQ(north.frontal_area, 120 * 20);
  EXPECT_LT(east.frontal_area, north.frontal_area);
  EXPECT_NEAR(north.blockage, 0.01, 1e-9);
  EXPECT_LE(north.blockage, 0.01);
  EXPECT_LT(east.blockage, north.blockage);
  EXPECT_DOUBLE_EQ(d.blockage, north.blockage);
  EXPECT_NE(d.rules[0].second.find("widened"), std::string::npos) << d.rules[0].second;
  EXPECT_NEAR(north.blockage, north.frontal_area / (2 * d.rose->radius * (d.z1 - d.z0)), 1e-15);
}

TEST(WindRose, ShapesAndTheirLimits) {
  Params p;
  p.wind_directions = "0:360:30";
  p.domain_shape = "polygon";
  const Domain d = size_domain(two_blocks(), p);
  ASSERT_TRUE(d.rose);
  EXPECT_FALSE(d.rose->round);
  EXPECT_EQ(d.rose->corners().size(), 12u);
  // A box takes one direction.
  p.domain_shape = "box";
  EXPECT_THROW(size_domain(two_blocks(), p), ParamError);
  // Too few sectors: refused by the table with the minimum.
  try {
    set_param(p, *find_param("domain-sectors"), "6");
    FAIL() << "6 sectors were taken";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(kMinSectors)), std::string::npos) << e.what();
  }
  p.domain_shape = "round";
  p.domain_sectors = 12.5;
  EXPECT_THROW(size_domain(two_blocks(), p), ParamError);
}

}  // namespace
}  // namespace citymorph
