// OpenStreetMap input without pre-processing: buildings selected on the multipolygons layer, heights from the
// tags (units, levels), building:part replacing its outline. The .osm file is written by the test.
#include <fstream>
#include <map>

#include "io/ogr_reader.h"
#include "tests/support/test_support.h"

namespace citymorph::io {
namespace {

struct Way {
  long long id;
  double lon, lat, width, depth;  // degrees
  std::map<std::string, std::string> tags;
};

// A small town near Delft: 20 m squares unless given.
std::string write_town(const std::filesystem::path& dir) {
  const double x = 4.37, y = 52.0, w = 0.00029, d = 0.00018;  // about 20 m by 20 m
  const std::vector<Way> ways = {
      {101, x, y, w, d, {{"building", "yes"}, {"height", "12"}}},
      {102, x + 0.0005, y, w, d, {{"building", "house"}, {"building:levels", "4"}}},
      {103, x + 0.0010, y, w, d, {{"building", "yes"}, {"height", "40 ft"}}},
      {104, x + 0.0015, y, w, d, {{"building", "yes"}, {"height", "12,5"}}},
      {105, x + 0.0020, y, w, d, {{"building", "yes"}, {"height", "tall"}}},
      {106, x, y + 0.0005, 2 * w, d, {{"building", "yes"}, {"height", "8"}}},  // the outline of 107 and 108
      {107, x + 0.00002, y + 0.00052, 0.9 * w, 0.8 * d,
       {{"building:part", "yes"}, {"height", "30"}, {"min_height", "10"}}},
      {108, x + w + 0.00002, y + 0.00052, 0.9 * w, 0.8 * d, {{"building:part", "yes"}, {"building:levels", "3"}}},
      {109, x + 0.0010, y + 0.0005, w, d, {{"landuse", "grass"}}},
      {110, x + 0.0015, y + 0.0005, w, d, {{"building", "yes"}, {"building:height", "15 m"}}},
      {111, x + 0.0020, y + 0.0005, w, d, {{"building", "yes"}, {"height", "high"}, {"building:levels", "2"}}},
  };
  const std::string path = (dir / "town.osm").string();
  std::ofstream out(path);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<osm version=\"0.6\" generator=\"citymorph test\">\n";
  out.precision(10);
  long long node = 1;
  for (const Way& way : ways)
    for (auto [dx, dy] : {std::pair{0.0, 0.0}, {way.width, 0.0}, {way.width, way.depth}, {0.0, way.depth}})
      out << "  <node id=\"" << node++ << "\" lat=\"" << way.lat + dy << "\" lon=\"" << way.lon + dx << "\"/>\n";
  node = 1;
  for (const Way& way : ways) {
    out << "  <way id=\"" << way.id << "\">\n";
    for (int k = 0; k < 5; ++k) out << "    <nd ref=\"" << node + k % 4 << "\"/>\n";
    node += 4;
    for (const auto& [k, v] : way.tags) out << "    <tag k=\"" << k << "\" v=\"" << v << "\"/>\n";
    out << "  </way>\n";
  }
  out << "</osm>\n";
  return path;
}

double height_of(const CityModel& m, const std::string& source) {
  for (const Building& b : m.buildings)
    for (const SourceRef& s : b.sources)
      if (s.feature == source) return b.height;
  return -1;
}

TEST(OsmInput, BuildingsPartsAndTaggedHeights) {
  const std::string path = write_town(test::scratch_dir());
  Report r;
  const CityModel m = read_footprints({path}, Params{}, r);
  EXPECT_EQ(r.inputs.at(0).driver, "OSM");
  EXPECT_EQ(r.inputs.at(0).layer, "multipolygons");
  // The grass is not a building: not read at all. Every other way is a source.
  EXPECT_EQ(r.sources().size(), 10u);
  for (const SourceRecord& s : r.sources()) EXPECT_NE(s.id, "multipolygons:109");

  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:101"), 12);
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:102"), 12);  // 4 levels x 3 m
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:103"), 12.192);
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:104"), 12.5);
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:110"), 15);
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:107"), 30);
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:108"), 9);
  // A bad height with usable levels: the levels, and a warning quoting the height.
  EXPECT_DOUBLE_EQ(height_of(m, "multipolygons:111"), 6);
  bool warned = false;
  for (const Finding& f : r.findings)
    warned = warned || (f.severity == Severity::warning && f.sources == std::vector<std::string>{"multipolygons:111"} &&
                        f.message.find("'height' = 'high'") != std::string::npos);
  EXPECT_TRUE(warned);

  // A bad height and nothing else: rejected, the finding quotes the tag.
  EXPECT_EQ(r.source("multipolygons:105").overall(), FateKind::rejected);
  bool quoted = false;
  for (const Finding& f : r.findings)
    quoted = quoted || (f.code == Code::input_bad_height && f.message.find("'height' = 'tall'") != std::string::npos);
  EXPECT_TRUE(quoted);

  // The outline with parts is replaced by them, and says so.
  const PartFate& outline = r.source("multipolygons:106").parts.at(0);
  EXPECT_EQ(outline.kind, FateKind::suppressed);
  EXPECT_EQ(outline.rule, "building:part");
  EXPECT_NE(outline.reason.find("multipolygons:107"), std::string::npos);
  EXPECT_NE(outline.reason.find("multipolygons:108"), std::string::npos);
  EXPECT_LT(height_of(m, "multipolygons:106"), 0);

  // min_height is reported, not modelled.
  std::size_t min_height = 0;
  for (const Finding& f : r.findings)
    if (f.code == Code::input_min_height_ignored) {
      ++min_height;
      EXPECT_EQ(f.sources, std::vector<std::string>{"multipolygons:107"});
      EXPECT_NE(f.message.find("'10'"), std::string::npos);
    }
  EXPECT_EQ(min_height, 1u);
  EXPECT_EQ(m.buildings.size(), 8u);
}

TEST(OsmInput, HeightFieldNamesATagAndWhereOverridesTheSelection) {
  const std::string path = write_town(test::scratch_dir());
  Params p;
  p.floors_field = "building:levels";
  p.default_height = 5;
  p.where = "landuse = 'grass'";
  Report r;
  const CityModel m = read_footprints({path}, p, r);
  ASSERT_EQ(m.buildings.size(), 1u);  // --where decides what is read
  EXPECT_EQ(m.buildings[0].sources.at(0).feature, "multipolygons:109");
  EXPECT_DOUBLE_EQ(m.buildings[0].height, 5);  // no levels tag: the default
  // The finding names the feature and the missing tag (not "no height field" for the whole file).
  bool named = false;
  for (const Finding& f : r.findings)
    named = named || (f.code == Code::input_height_defaulted && f.sources == std::vector<std::string>{"multipolygons:109"} &&
                      f.message.find("no tag 'building:levels'") != std::string::npos);
  EXPECT_TRUE(named);

  p.where.clear();
  p.default_height.reset();
  Report r2;
  const CityModel m2 = read_footprints({path}, p, r2);
  EXPECT_DOUBLE_EQ(height_of(m2, "multipolygons:102"), 12);
  EXPECT_EQ(r2.source("multipolygons:101").overall(), FateKind::rejected);  // only levels asked for
}

}  // namespace
}  // namespace citymorph::io
