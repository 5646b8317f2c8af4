// OSM tag text: the hstore of GDAL's other_tags, and heights and levels with units.
#include <gtest/gtest.h>

#include "io/osm_tags.h"

namespace citymorph::io {
namespace {

TEST(OsmTags, ParsesGdalsHstore) {
  const auto tags = parse_hstore(R"("height"=>"12","building:levels"=>"4", "name"=>"a \"quoted\" name")");
  ASSERT_TRUE(tags);
  EXPECT_EQ(tags->at("height"), "12");
  EXPECT_EQ(tags->at("building:levels"), "4");
  EXPECT_EQ(tags->at("name"), "a \"quoted\" name");
  EXPECT_TRUE(parse_hstore("")->empty());
  EXPECT_FALSE(parse_hstore(R"("height"=>"12)"));  // unbalanced quote
  EXPECT_FALSE(parse_hstore(R"("height"="12")"));  // no =>
  EXPECT_FALSE(parse_hstore(R"("a"=>"1" "b"=>"2")"));  // no comma
}

TEST(OsmTags, LengthsWithUnits) {
  EXPECT_DOUBLE_EQ(*parse_osm_length("12"), 12);
  EXPECT_DOUBLE_EQ(*parse_osm_length("12 m"), 12);
  EXPECT_DOUBLE_EQ(*parse_osm_length("12.5m"), 12.5);
  EXPECT_DOUBLE_EQ(*parse_osm_length("12,5"), 12.5);
  EXPECT_DOUBLE_EQ(*parse_osm_length(" 7 metres "), 7);
  EXPECT_DOUBLE_EQ(*parse_osm_length("40 ft"), 40 * 0.3048);
  EXPECT_DOUBLE_EQ(*parse_osm_length("40'"), 40 * 0.3048);
  EXPECT_DOUBLE_EQ(*parse_osm_length("12'6\""), 12 * 0.3048 + 6 * 0.0254);
  for (const char* bad : {"tall", "", "-5", "0", "12 storeys", "1e3", "12.5.1", "12 m high", "nan", "inf", "'", "12'x"})
    EXPECT_FALSE(parse_osm_length(bad)) << bad;
}

TEST(OsmTags, Levels) {
  EXPECT_DOUBLE_EQ(*parse_osm_levels("4"), 4);
  EXPECT_DOUBLE_EQ(*parse_osm_levels("4,5"), 4.5);
  EXPECT_DOUBLE_EQ(*parse_osm_levels("0"), 0);
  for (const char* bad : {"four", "", "-1", "4 floors", "2;3"}) EXPECT_FALSE(parse_osm_levels(bad)) << bad;
}

}  // namespace
}  // namespace citymorph::io
