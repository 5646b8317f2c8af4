// CityJSON output judged by the CityJSON 2.0 schemas (python3-jsonschema, offline) and read back here: one
// Building per building with a closed LoD 1.2 Solid and its semantics, integer vertices whose transform gives the
// projected coordinates, the terrain as a TINRelief; CityJSONSeq line by line.
#include "io/cityjson_writer.h"

#include <gtest/gtest.h>

#include <ogr_spatialref.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "tests/support/files.h"
#include "tests/support/pipeline_check.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

test::CommandResult schema_check(const std::vector<fs::path>& files) {
  std::string cmd = "python3 " CITYMORPH_SOURCE_DIR "/tests/io/cityjson_schema_check.py ";
  cmd += test::shared_data("cityjson/schemas");
  for (const fs::path& f : files) {
    cmd += ' ';
    cmd += f.string();
  }
  return test::run_shell(cmd);
}

// Every Solid shell of the document closed: each edge used once in each direction.
void expect_closed_solids(const Json& objects) {
  for (const auto& [id, object] : objects.items()) {
    if (!object.contains("geometry")) continue;  // a Building of parts
    for (const Json& g : object["geometry"]) {
      if (g["type"] != "Solid") continue;
      std::map<std::pair<long, long>, int> uses;
      for (const Json& surface : g["boundaries"][0])
        for (const Json& ring : surface)
          for (std::size_t i = 0; i < ring.size(); ++i) ++uses[{ring[i].get<long>(), ring[(i + 1) % ring.size()].get<long>()}];
      for (const auto& [e, n] : uses) {
        const auto back = uses.find({e.second, e.first});
        EXPECT_TRUE(n == 1 && back != uses.end() && back->second == 1) << id << ": edge " << e.first << "-" << e.second;
      }
      EXPECT_EQ(g["semantics"]["values"][0].size(), g["boundaries"][0].size()) << id;
    }
  }
}

// `citymorph validate` of a written file (the footprints and, as for STEP, the solids), in the CRS the file names
// (an EPSG URL, or for lon/lat input the frame's WKT).
void expect_validates(const fs::path& file) {
  const auto v = test::run_citymorph("validate " + file.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("check " + file.string()), std::string::npos) << v.output;
}

// labels: external
TEST(CityJsonWriter, TheSampleIsValidCityJsonAndReadsBackAsItsBuildings) {
  CITYMORPH_NEEDS_DATA({"cityjson/schemas/cityjson.schema.json"});
  const fs::path dir = test::scratch_dir();
  const fs::path whole = dir / "sample.city.json", seq = dir / "sample.city.jsonl";
  const test::Converted c = test::convert({CITYMORPH_SAMPLE}, Params{}, {whole.string(), seq.string()});
  const auto check = schema_check({whole, seq});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("sample.city.json: 1 documents, 0 schema errors"), std::string::npos) << check.output;

  const Json doc = Json::parse(test::read_file(whole));
  EXPECT_EQ(doc["version"], "2.0");
  EXPECT_EQ(doc["CityObjects"].size(), c.model.buildings.size());
  expect_closed_solids(doc["CityObjects"]);
  // The sample is in a projected CRS with an EPSG code: named, and the transform leads to its coordinates.
  EXPECT_EQ(doc["metadata"]["referenceSystem"].get<std::string>().rfind("https://www.opengis.net/def/crs/EPSG/0/", 0), 0u);
  const Json& t = doc["transform"];
  const Building& b = c.model.buildings.front();
  const Json& object = doc["CityObjects"]["building_" + std::to_string(b.id)];
  EXPECT_DOUBLE_EQ(object["attributes"]["measuredHeight"].get<double>(), b.height);
  std::size_t roofs = 0;
  for (const Json& v : object["geometry"][0]["semantics"]["values"][0]) roofs += v == 2;
  EXPECT_GE(roofs, 1u);
  const Point p = b.footprint.outer_boundary()[0];
  bool found = false;
  for (const Json& v : doc["vertices"]) {
    const double x = v[0].get<long long>() * t["scale"][0].get<double>() + t["translate"][0].get<double>();
    const double y = v[1].get<long long>() * t["scale"][1].get<double>() + t["translate"][1].get<double>();
    found = found || (std::abs(x - (p.x() + c.model.frame.origin_x)) < 1e-6 && std::abs(y - (p.y() + c.model.frame.origin_y)) < 1e-6);
  }
  EXPECT_TRUE(found) << "no vertex at the first building's first corner";

  // CityJSONSeq: a header line, then one feature per building, each with its own vertices.
  std::ifstream in(seq);
  std::string line;
  std::size_t features = 0;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(Json::parse(line)["CityObjects"].size(), 0u);
  while (std::getline(in, line)) {
    const Json f = Json::parse(line);
    EXPECT_EQ(f["type"], "CityJSONFeature");
    expect_closed_solids(f["CityObjects"]);
    ++features;
  }
  EXPECT_EQ(features, c.model.buildings.size());
  expect_validates(whole);
  expect_validates(seq);
}

// labels: external
TEST(CityJsonWriter, NycOsmOnItsTerrainHasATinReliefAndTheSchemaCatchesABrokenFile) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"nyc-osm-elevation/dtm.tif", "cityjson/schemas/cityjson.schema.json"});
  const fs::path dir = test::scratch_dir();
  const fs::path out = dir / "nyc.city.json";
  const test::Converted c = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    p.region_center = "-74.0041,40.7359";
    p.region_radius = 150;
    p.terrain = "dtm";
    p.dtm = test::shared_data("nyc-osm-elevation/dtm.tif");
    p.terrain_pad = "on";
  }, {out.string()});
  ASSERT_TRUE(c.model.terrain);
  const auto check = schema_check({out});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  const Json doc = Json::parse(test::read_file(out));
  ASSERT_TRUE(doc["CityObjects"].contains("terrain"));
  EXPECT_EQ(doc["CityObjects"]["terrain"]["type"], "TINRelief");
  EXPECT_EQ(doc["CityObjects"]["terrain"]["geometry"][0]["boundaries"].size(), c.model.terrain->triangles.size());
  expect_closed_solids(doc["CityObjects"]);
  expect_validates(out);
  // A wrong semantic surface type is a schema error: the check can fail.
  std::string text = test::read_file(out);
  text.replace(text.find("RoofSurface"), 11, "RoofSurfaces");
  std::ofstream(dir / "broken.city.json") << text;
  const auto broken = schema_check({dir / "broken.city.json"});
  EXPECT_EQ(broken.exit_code, 1) << broken.output;
}


// --solids group on nyc-osm: each group of buildings sharing walls a Building whose BuildingParts are its buildings.
// labels: external
TEST(CityJsonWriter, NycOsmGroupsAreBuildingsWithParts) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  CITYMORPH_NEEDS_DATA({"cityjson/schemas/cityjson.schema.json"});
  const fs::path dir = test::scratch_dir();
  const fs::path out = dir / "nyc.city.json", seq = dir / "nyc.city.jsonl";
  const test::Converted c = test::convert_dataset("nyc-osm-valhalla", [](Params& p) {
    p.solids = "group";
    p.region_center = "-74.0041,40.7359";  // its densest 250 m: the schema check takes seconds, not a minute
    p.region_radius = 250;
  }, {out.string(), seq.string()});
  const auto check = schema_check({out, seq});
  EXPECT_EQ(check.exit_code, 0) << check.output;
  const Json doc = Json::parse(test::read_file(out));
  std::size_t parts = 0, groups = 0, alone = 0;
  for (const auto& [id, o] : doc["CityObjects"].items()) {
    if (o["type"] == "BuildingPart") ++parts;
    if (o["type"] == "Building") ++(o.contains("children") ? groups : alone);
  }
  std::size_t in_groups = 0, grouped_units = 0;
  for (const SolidUnit& u : c.model.solids)
    if (u.grouped) in_groups += u.buildings.size(), ++grouped_units;
  std::printf("nyc-osm groups: %zu Buildings with %zu parts, %zu alone\n", groups, parts, alone);
  EXPECT_GT(groups, 0u);
  EXPECT_EQ(groups, grouped_units);
  EXPECT_EQ(parts, in_groups);
  EXPECT_EQ(parts + alone, c.model.buildings.size());
  expect_closed_solids(doc["CityObjects"]);
  expect_validates(out);
  expect_validates(seq);
}

// Each Building names where it came from: its sources' height source (as the report has it), the sources merged
// into it and those absorbed by it. Together with the sources they account for every source the report keeps or
// merges. The frame of lon/lat input is named as WKT and read back as the same CRS.
// labels: external
TEST(CityJsonWriter, NycOsmBuildingsNameTheirSourcesHeightSourcesAndFrame) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const fs::path dir = test::scratch_dir();
  const fs::path out = dir / "nyc.city.json";
  const test::Converted c = test::convert_dataset("nyc-osm-valhalla", [](Params&) {}, {out.string()});
  const Json doc = Json::parse(test::read_file(out));
  std::set<std::string> named, kept;
  std::size_t merged = 0, absorbed = 0;
  for (const auto& [id, o] : doc["CityObjects"].items()) {
    const Json& a = o["attributes"];
    for (const Json& s : a["sources"]) named.insert(s.get<std::string>());
    ASSERT_TRUE(a.contains("heightSource")) << id;
    const SourceRecord& first = c.report.source(a["sources"][0].get<std::string>());
    ASSERT_FALSE(first.heights.empty()) << id;
    EXPECT_NE(a["heightSource"].get<std::string>().find(first.heights[0].source), std::string::npos) << id;
    for (const Json& s : a.value("mergedSources", Json::array())) {
      EXPECT_NE(std::find(a["sources"].begin(), a["sources"].end(), s), a["sources"].end()) << id << " " << s;
      ++merged;
    }
    for (const Json& s : a.value("absorbedSources", Json::array())) named.insert(s.get<std::string>()), ++absorbed;
  }
  for (const SourceRecord& s : c.report.sources())
    if (s.overall() == FateKind::kept || s.overall() == FateKind::merged) kept.insert(s.id);
  std::printf("nyc-osm CityJSON: %zu buildings, %zu merged and %zu absorbed sources named, %zu sources kept or merged\n",
              doc["CityObjects"].size(), merged, absorbed, kept.size());
  EXPECT_GT(merged, 0u);
  EXPECT_GT(absorbed, 0u);
  EXPECT_EQ(named, kept);

  // No EPSG code for the transverse Mercator of lon/lat input: the WKT, which reads back as the frame.
  ASSERT_FALSE(doc["metadata"].contains("referenceSystem"));
  ASSERT_TRUE(doc["metadata"].contains("+crsWkt"));
  OGRSpatialReference written, frame;
  ASSERT_EQ(written.importFromWkt(doc["metadata"]["+crsWkt"].get<std::string>().c_str()), OGRERR_NONE);
  ASSERT_EQ(frame.importFromProj4(c.model.frame.projected_crs.c_str()), OGRERR_NONE);
  EXPECT_TRUE(written.IsSame(&frame));
}

}  // namespace
}  // namespace citymorph::io
