// CityJSON input: the four public files (CityJSON 1.1 and 2.0, LoD 1 solids, several LoDs, LoD 2 parts without a
// ground), heights against the files' own geometry, our own output read back, and bad files.
#include "io/cityjson_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <set>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/geometry_stats.h"
#include "tests/support/files.h"
#include "tests/support/pipeline_check.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

Params as_drawn() {
  Params p;
  p.simplify = "none";
  p.assume_crs = "EPSG:7415";  // for the files without a CRS
  p.min_area = p.min_height = 0;  // every building, however small or low
  return p;
}

std::map<std::string, double> heights_by_source(const test::Converted& c) {
  std::map<std::string, double> out;
  for (const Building& b : c.model.buildings)
    for (const SourceRef& s : b.sources) out[s.feature] = b.height;
  return out;
}

TEST(CityJsonReader, DelftLod1SolidsAreItsBuildingsWithTheirOwnHeights) {
  CITYMORPH_NEEDS_DATA({"cityjson/delft.json"});
  const std::string path = test::shared_data("cityjson/delft.json");
  ASSERT_TRUE(is_cityjson_input(path));
  const test::Converted c = test::convert({path}, as_drawn());
  // The file's own: every Building's solid from its lowest to its highest vertex; the other objects counted.
  const Json doc = Json::parse(test::read_file(path));
  std::size_t buildings = 0, others = 0, checked = 0;
  const auto heights = heights_by_source(c);
  for (const auto& [id, o] : doc["CityObjects"].items()) {
    if (o["type"] != "Building") {
      ++others;
      continue;
    }
    ++buildings;
    double lo = 1e300, hi = -1e300;
    for (const Json& shell : o["geometry"][0]["boundaries"])
      for (const Json& surface : shell)
        for (const Json& ring : surface)
          for (const Json& v : ring) {
            const double z = doc["vertices"][v.get<std::size_t>()][2].get<double>() * doc["transform"]["scale"][2].get<double>() +
                             doc["transform"]["translate"][2].get<double>();
            lo = std::min(lo, z), hi = std::max(hi, z);
          }
    const auto h = heights.find("delft:" + id);
    if (h == heights.end()) continue;  // suppressed (below B_a or B_h)
    EXPECT_NEAR(h->second, hi - lo, 0.0011) << id;
    ++checked;
  }
  EXPECT_EQ(c.report.sources().size(), buildings);
  EXPECT_GT(checked, buildings / 2);
  std::size_t ignored = 0;
  for (const Finding& f : c.report.findings)
    if (f.code == Code::input_objects_ignored) ignored = static_cast<std::size_t>(*f.measured);
  EXPECT_EQ(ignored, others);
  EXPECT_NE(c.model.frame.source_crs_name.find("Amersfoort"), std::string::npos) << c.model.frame.source_crs_name;
  test::expect_validates(c, 0.0);
  for (const std::string& problem : test::accounting_problems(c.model, c.report)) ADD_FAILURE() << problem;
}

TEST(CityJsonReader, MultiLodChoosesTheLodAndLod2BecomesABlock) {
  CITYMORPH_NEEDS_DATA({"cityjson/multi_lod.json"});
  const std::string path = test::shared_data("cityjson/multi_lod.json");
  std::map<std::string, std::map<std::string, double>> by_lod;
  for (const char* lod : {"1.2", "1.3", "2.2", "auto"}) {
    Params p = as_drawn();
    p.lod = lod;
    by_lod[lod] = heights_by_source(test::convert({path}, p));
    EXPECT_EQ(by_lod[lod].size(), 10u) << lod;
  }
  EXPECT_EQ(by_lod["auto"], by_lod["1.3"]);  // the best LoD 1.x
  // Against the file: each LoD 1.x block's height is its solid's from the lowest to the highest vertex.
  const Json doc = Json::parse(test::read_file(path));
  for (const char* lod : {"1.2", "1.3"}) {
    std::size_t with_lod = 0;
    for (const auto& [id, o] : doc["CityObjects"].items())
      for (const Json& g : o["geometry"]) {
        if (g["lod"] != lod) continue;
        ++with_lod;
        double lo = 1e300, hi = -1e300;
        for (const Json& surface : g["boundaries"][0])
          for (const Json& ring : surface)
            for (const Json& v : ring) {
              const double z = doc["vertices"][v.get<std::size_t>()][2].get<double>() * doc["transform"]["scale"][2].get<double>() +
                               doc["transform"]["translate"][2].get<double>();
              lo = std::min(lo, z), hi = std::max(hi, z);
            }
        EXPECT_NEAR(by_lod[lod]["multi_lod:" + id], hi - lo, 0.0011) << lod << " " << id;
      }
    EXPECT_EQ(by_lod[lod].size(), with_lod) << lod;
  }
  std::size_t near = 0;
  for (const auto& [id, h] : by_lod["2.2"]) {
    std::printf("%s: LoD 1.2 %.2f m, 1.3 %.2f m, 2.2 as a block %.2f m\n", id.c_str(), by_lod["1.2"][id],
                by_lod["1.3"][id], h);
    near += std::abs(h - by_lod["1.2"][id]) < 1.5;
  }
  EXPECT_GE(near, 7u);  // the 70th percentile of the roofs, as the file's own LoD 1.2 (3DBAG) mostly is
  Params p = as_drawn();
  p.lod = "3.0";
  const test::Converted none = test::convert({path}, p, {}, true);
  EXPECT_TRUE(none.model.buildings.empty());
  EXPECT_EQ(none.report.count(FateKind::rejected), 10u);
}

TEST(CityJsonReader, ZurichPartsWithoutGroundAreFootprintsOfTheirRoofs) {
  CITYMORPH_NEEDS_DATA({"cityjson/zurich_subset_lod2.json"});
  const test::Converted c = test::convert({test::shared_data("cityjson/zurich_subset_lod2.json")}, as_drawn());
  EXPECT_EQ(c.report.sources().size(), 161u);  // the BuildingParts: their Buildings have no geometry of their own
  // Roofs overhang their walls, so neighbouring parts' footprints overlap: the repair merges them (301).
  const std::size_t kept = c.report.count(FateKind::kept), merged = c.report.count(FateKind::merged);
  std::printf("zurich: %zu parts kept, %zu merged, %zu rejected, %zu buildings\n", kept, merged,
              c.report.count(FateKind::rejected), c.model.buildings.size());
  EXPECT_GE(kept + merged, 130u);
  for (const std::string& problem : test::accounting_problems(c.model, c.report)) ADD_FAILURE() << problem;
  EXPECT_NE(c.model.frame.source_crs_name.find("LV95"), std::string::npos) << c.model.frame.source_crs_name;
  for (const Building& b : c.model.buildings) {
    EXPECT_GT(footprint_area(b.footprint), 0);
    EXPECT_GT(b.height, 0);
  }
}

// labels: external
// Each building as its height and corners in projected metres (local + origin), to the millimetre: equal across
// two runs whose frames differ only in their origin.
std::set<std::pair<long long, std::multiset<std::pair<long long, long long>>>> projected_blocks(const test::Converted& c) {
  std::set<std::pair<long long, std::multiset<std::pair<long long, long long>>>> out;
  const Frame& f = c.model.frame;
  for (const Building& b : c.model.buildings) {
    std::multiset<std::pair<long long, long long>> corners;
    for (const Point& q : b.footprint.outer_boundary())
      corners.insert({std::llround((q.x() + f.origin_x) * 1000), std::llround((q.y() + f.origin_y) * 1000)});
    out.insert({std::llround(b.height * 1000), corners});
  }
  return out;
}

TEST(CityJsonReader, OurOwnCityJsonReadsBackAsTheSameBuildings) {
  const fs::path dir = test::scratch_dir();
  const fs::path out = dir / "sample.city.json";
  const test::Converted first = test::convert({CITYMORPH_SAMPLE}, Params{}, {out.string()});
  Params p;
  p.simplify = "none";
  const test::Converted again = test::convert({out.string()}, p);
  ASSERT_EQ(again.model.buildings.size(), first.model.buildings.size());
  double area_first = 0, area_again = 0;
  std::multiset<double> h_first, h_again;
  for (const Building& b : first.model.buildings) area_first += footprint_area(b.footprint), h_first.insert(b.height);
  for (const Building& b : again.model.buildings) area_again += footprint_area(b.footprint), h_again.insert(b.height);
  EXPECT_NEAR(area_again, area_first, 1e-6 * area_first);
  EXPECT_EQ(h_again, h_first);
  EXPECT_EQ(again.model.frame.source_crs_name, first.model.frame.source_crs_name);
}

TEST(CityJsonReader, BadFilesAreClearErrorsOrFindings) {
  const fs::path dir = test::scratch_dir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string head = R"({"type":"CityJSON","version":"2.0","transform":{"scale":[0.001,0.001,0.001],"translate":[0,0,0]},)";
  const std::string cube = R"("b1":{"type":"Building","geometry":[{"type":"Solid","lod":"1.2","boundaries":[[[[0,3,2,1]],[[4,5,6,7]],[[0,1,5,4]],[[1,2,6,5]],[[2,3,7,6]],[[3,0,4,7]]]]}]})";
  const std::string verts = R"("vertices":[[0,0,0],[20000,0,0],[20000,20000,0],[0,20000,0],[0,0,10000],[20000,0,10000],[20000,20000,10000],[0,20000,10000]]})";
  Params p;
  p.assume_crs = "EPSG:32633";
  // Not CityJSON, an unknown version, no transform: errors naming the file.
  for (const auto& [name, text, what] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"a.city.json", R"({"type":"FeatureCollection","features":[]})", "not CityJSON"},
           {"b.city.json", R"({"type":"CityJSON","version":"3.0","CityObjects":{},"vertices":[]})", "version '3.0'"},
           {"c.city.json", R"({"type":"CityJSON","version":"2.0","CityObjects":{},"vertices":[]})", "without a transform"},
           {"d.city.json", R"({"type":"CityJSON",)", "not valid CityJSON"}}) {
    const std::string path = write(name, text);
    try {
      test::convert({path}, p);
      ADD_FAILURE() << name << " was read";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  // A vertex index out of range: that building rejected with a finding naming it, the other read.
  const std::string bad = R"("b2":{"type":"Building","geometry":[{"type":"Solid","lod":"1.2","boundaries":[[[[0,3,2,99]]]]}]})";
  const test::Converted c = test::convert({write("e.city.json", head + R"("CityObjects":{)" + cube + "," + bad + "}," + verts)}, p);
  EXPECT_EQ(c.model.buildings.size(), 1u);
  ASSERT_EQ(c.report.count(FateKind::rejected), 1u);
  bool named = false;
  for (const Finding& f : c.report.findings)
    named = named || (f.code == Code::input_unreadable && f.sources == std::vector<std::string>{"e:b2"} &&
                      f.file.find("e.city.json") != std::string::npos);
  EXPECT_TRUE(named);
  EXPECT_NEAR(c.model.buildings.front().height, 10, 1e-9);
  EXPECT_NEAR(footprint_area(c.model.buildings.front().footprint), 400, 1e-6);
}


// Each shared file converts to STEP and STL, and both validate clean (the STEP read back by OpenCASCADE; the STL
// closed for surfaceCheck).
// labels: external
TEST(CityJsonReader, EachSharedFileConvertsToStepAndStlThatValidate) {
  CITYMORPH_NEEDS_DATA({"cityjson/delft.json", "cityjson/multi_lod.json", "cityjson/zurich_subset_lod2.json",
                        "cityjson/DH_01_subs.city.json"});
  for (const char* name : {"delft.json", "multi_lod.json", "zurich_subset_lod2.json", "DH_01_subs.city.json"}) {
    SCOPED_TRACE(name);
    const std::string in = test::shared_data(std::string("cityjson/") + name);
    const fs::path dir = test::scratch_dir() / name;
    fs::create_directories(dir);
    const fs::path step = dir / "city.step", stl = dir / "city.stl";
    const test::Converted c = test::convert({in}, as_drawn(), {step.string(), stl.string()});
    EXPECT_GT(c.model.buildings.size(), 0u);
    const auto v = test::run_citymorph("validate " + step.string());
    EXPECT_EQ(v.exit_code, 0) << v.output;
    const std::string check = test::run_shell("cd " + dir.string() + " && WM_PROJECT_DIR=/usr/share/openfoam surfaceCheck city.stl").output;
    EXPECT_NE(check.find("Surface is closed"), std::string::npos) << check;
    std::printf("%s: %zu buildings, STEP and STL valid\n", name, c.model.buildings.size());
  }
}

// nyc-osm to CityJSON and back with --simplify none: the same footprints (every vertex within 1 mm, in the
// projected frame) and heights. Its frame is a transverse Mercator without an EPSG code, given back by --assume-crs.
TEST(CityJsonReader, NycOsmRoundTripKeepsFootprintsAndHeights) {
  CITYMORPH_NEEDS_DATASET({"nyc-osm-valhalla"});
  const fs::path dir = test::scratch_dir();
  const fs::path out = dir / "nyc.city.json";
  const test::Converted first = test::convert_dataset("nyc-osm-valhalla", [](Params&) {}, {out.string()});
  Params p;
  p.simplify = "none";
  p.min_area = p.min_height = 0;  // the CRS is the file's own: the frame of the lon/lat input, as WKT
  const test::Converted again = test::convert({out.string()}, p);
  ASSERT_EQ(again.model.buildings.size(), first.model.buildings.size());
  const auto a = projected_blocks(first), b = projected_blocks(again);
  std::size_t same = 0;
  for (const auto& k : a) same += b.count(k);
  std::printf("nyc-osm round trip: %zu of %zu buildings with the same height and corners (to the millimetre)\n", same,
              a.size());
  EXPECT_EQ(same, a.size());
}

// Cut, wrong indices, huge and odd numbers: every mutation of a small file is read or refused with an input error;
// nothing crashes or escapes as another exception.
TEST(CityJsonReader, MutatedFilesAreReadOrRefusedCleanly) {
  CITYMORPH_NEEDS_DATA({"cityjson/DH_01_subs.city.json"});
  const std::string original = test::read_file(test::shared_data("cityjson/DH_01_subs.city.json"));
  const fs::path dir = test::scratch_dir();
  std::mt19937 rng(test::random_seed());
  std::size_t read = 0, refused = 0;
  const std::vector<std::string> replacements{"-1", "999999999", "1e308", "-1e308", "null", "\"x\"", "[]", "{}", "0.5"};
  for (int k = 0; k < 120; ++k) {
    std::string text = original;
    if (k < 40) {
      text.resize(std::uniform_int_distribution<std::size_t>(0, text.size())(rng));  // cut short
    } else {  // a number somewhere replaced
      std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(rng);
      at = text.find_first_of("0123456789", at);
      if (at == std::string::npos) continue;
      const std::size_t end = text.find_first_not_of("0123456789.-e", at);
      text.replace(at, end - at, replacements[static_cast<std::size_t>(k) % replacements.size()]);
    }
    std::string name = "m";
    name += std::to_string(k);
    name += ".city.json";
    const fs::path path = dir / name;
    std::ofstream(path) << text;
    Params p = as_drawn();
    try {
      test::convert({path.string()}, p);
      ++read;
    } catch (const InputError&) {
      ++refused;
    } catch (const StageError& e) {
      EXPECT_EQ(e.code(), exit_input) << "mutation " << k << ": " << e.what();
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "mutation " << k << ": " << e.what();
    }
  }
  std::printf("mutations: %zu read, %zu refused with an input error\n", read, refused);
  EXPECT_GT(refused, 30u);
}


// `citymorph validate FILE.city.json` checks its solids as STEP's (4xx): our own output is valid; a face turned
// over, or one taken away, is an error naming the CityObject.
TEST(CityJsonReader, ValidateChecksTheSolidsOfACityJsonFile) {
  const fs::path dir = test::scratch_dir();
  const fs::path good = dir / "sample.city.json";
  test::convert({CITYMORPH_SAMPLE}, Params{}, {good.string()});
  const auto ok = test::run_citymorph("validate " + good.string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("check " + good.string() + ": "), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("VALID"), std::string::npos) << ok.output;
  Json doc = Json::parse(test::read_file(good));
  const std::string id = doc["CityObjects"].begin().key();
  Json& shell = doc["CityObjects"][id]["geometry"][0]["boundaries"][0];
  Json turned = doc, opened = doc;
  {
    Json& ring = turned["CityObjects"][id]["geometry"][0]["boundaries"][0][1][0];
    std::reverse(ring.begin(), ring.end());
  }
  opened["CityObjects"][id]["geometry"][0]["boundaries"][0].erase(shell.size() - 1);
  opened["CityObjects"][id]["geometry"][0]["semantics"]["values"][0].erase(shell.size() - 1);
  for (const auto& [name, changed, code] :
       std::vector<std::tuple<std::string, Json, std::string>>{{"turned", turned, "error 403"}, {"opened", opened, "error 402"}}) {
    const fs::path path = dir / (name + ".city.json");
    std::ofstream(path) << changed.dump();
    const auto r = test::run_citymorph("validate " + path.string());
    EXPECT_EQ(r.exit_code, 5) << name << ": " << r.output;
    EXPECT_NE(r.output.find(code), std::string::npos) << name << ": " << r.output;
    EXPECT_NE(r.output.find(":" + id + ":"), std::string::npos) << name << ": " << r.output;
  }
}

// A CRS in US survey feet (EPSG:2263) is written in metres, its WKT turned to metres in metadata.+crsWkt, and read
// back without --assume-crs as the same blocks.
TEST(CityJsonReader, ACrsInFeetIsWrittenInMetresAndReadBack) {
  const fs::path dir = test::scratch_dir();
  Json features = Json::array();
  for (int i = 0; i < 3; ++i) {
    const double x = 983000 + 200 * i, y = 210000;
    const Json ring = Json::array({{x, y}, {x + 100, y}, {x + 100, y + 60}, {x, y + 60}, {x, y}});
    Json feature{{"type", "Feature"}, {"properties", {{"height", 20 + i}}}};
    feature["geometry"] = {{"type", "Polygon"}, {"coordinates", Json::array({ring})}};
    features.push_back(std::move(feature));
  }
  const Json layer{{"type", "FeatureCollection"},
                   {"crs", {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::2263"}}}}},
                   {"features", features}};
  std::ofstream(dir / "feet.geojson") << layer.dump();
  const fs::path out = dir / "feet.city.json";
  const test::Converted first = test::convert({(dir / "feet.geojson").string()}, Params{}, {out.string()});
  ASSERT_EQ(first.model.buildings.size(), 3u);
  const Json doc = Json::parse(test::read_file(out));
  ASSERT_TRUE(doc["metadata"].contains("+crsWkt"));
  EXPECT_NE(doc["metadata"]["+crsWkt"].get<std::string>().find("300000,LENGTHUNIT[\"Meter\",1]"), std::string::npos)
      << "the false easting, 984250 ftUS, in metres";
  Params p;
  p.simplify = "none";
  const test::Converted again = test::convert({out.string()}, p);
  EXPECT_EQ(projected_blocks(again), projected_blocks(first));
  EXPECT_FALSE(again.model.frame.crs_assumed);
}

}  // namespace
}  // namespace citymorph::io
