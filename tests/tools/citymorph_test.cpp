// The command-line tool end to end: exit codes, outputs, and the report's accounting.
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "core/finding_codes.h"
#include "tests/support/pipeline_check.h"
#include "tests/support/test_support.h"

namespace citymorph {
namespace {

using test::run_citymorph;

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The record of the report's stage with this name (a failure when there is none).
nlohmann::json stage(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report["stages"])
    if (s["name"] == name) return s;
  ADD_FAILURE() << "no stage " << name;
  return nlohmann::json::object();
}

TEST(Cli, ConvertsTheSample) {
  const auto dir = test::scratch_dir();
  const auto r = run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o " + (dir / "d.geojson").string() +
                               " -o " + (dir / "d.gpkg").string() + " --report " + (dir / "r.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "d.geojson"));
  EXPECT_TRUE(std::filesystem::exists(dir / "d.gpkg"));
  const auto j = read_json(dir / "r.json");
  EXPECT_EQ(j["command"], "convert");
  std::vector<std::string> stages;
  for (const auto& s : j["stages"]) stages.push_back(s["name"]);
  EXPECT_EQ(stages, (std::vector<std::string>{"read", "sanitize", "suppress", "simplify", "repair", "validate",
                                              "write " + (dir / "d.geojson").string(),
                                              "write " + (dir / "d.gpkg").string()}));
  EXPECT_EQ(stage(j, "validate")["counts"]["errors"], 0);  // the repaired sample validates clean
  EXPECT_EQ(j["outputs"].size(), 2u);
  // The sample's sheds are too small, the warehouse too low, one building has no height.
  EXPECT_EQ(j["counts"]["rejected"], 1);
  EXPECT_GE(j["counts"]["suppressed"].get<int>(), 4);
}

TEST(Cli, KeepLowAreaKeepsTheWarehouse) {
  const auto dir = test::scratch_dir();
  const std::string base = std::string("convert ") + CITYMORPH_SAMPLE + " -o " + (dir / "d.geojson").string();
  ASSERT_EQ(run_citymorph(base + " --report " + (dir / "a.json").string()).exit_code, 0);
  ASSERT_EQ(run_citymorph(base + " --keep-low-area 1000 --report " + (dir / "b.json").string()).exit_code, 0);
  EXPECT_EQ(read_json(dir / "b.json")["counts"]["kept"].get<int>(),
            read_json(dir / "a.json")["counts"]["kept"].get<int>() + 1);
}

TEST(Cli, NycSuppressionAccountsForEveryBuilding) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const auto dir = test::scratch_dir();
  const auto r = run_citymorph("convert " + test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp") +
                               " --height-field height_m -o " + (dir / "nyc.geojson").string() + " --report " +
                               (dir / "r.json").string());
  // Simplified, repaired and validated clean: exit 0.
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(dir / "r.json");
  EXPECT_EQ(stage(j, "validate")["counts"]["errors"], 0);
  const auto& c = j["counts"];
  EXPECT_EQ(c["source_features"], 1520);
  EXPECT_EQ(c["kept"].get<int>() + c["merged"].get<int>() + c["suppressed"].get<int>() + c["rejected"].get<int>(),
            1520);
  EXPECT_EQ(c["rejected"], 11);  // height_m is missing on 11 of the 1,520 (SOURCE.txt: present on 1,509)
  int suppressed = 0, by_area = 0, by_height = 0;
  for (const auto& s : j["sources"]) {
    if (s["fate"] != "suppressed") continue;
    ++suppressed;
    for (const auto& p : s["parts"]) {
      ASSERT_TRUE(p.contains("rule") && p.contains("value") && p.contains("threshold")) << s.dump();
      if (p["rule"] == "min-area") {
        ++by_area;
        EXPECT_LT(p["value"].get<double>(), 10.0);
      } else if (p["rule"] == "feature-size") {
        EXPECT_LT(p["value"].get<double>(), 5.0);  // narrower than T_f: removed by the raster opening
        EXPECT_EQ(p["threshold"], 5.0);
      } else if (p["rule"] == "corner-contact" || p["rule"] == "pinch") {
        EXPECT_EQ(p["threshold"], 1.5);  // nothing left after opening a corner contact to T_gap
      } else {
        EXPECT_EQ(p["rule"], "min-height");
        EXPECT_LT(p["value"].get<double>(), 5.0);
        ++by_height;
      }
    }
  }
  EXPECT_EQ(suppressed, c["suppressed"].get<int>());
  EXPECT_GT(by_height, 0);
  std::printf("nyc-osm suppression: %d suppressed (%d by area, %d by height), %d kept, %d rejected\n", suppressed,
              by_area, by_height, c["kept"].get<int>(), c["rejected"].get<int>());
  // Every kept or merged part names a building that is in the written file, and every written building
  // comes from a source that says so.
  const auto out = read_json(dir / "nyc.geojson");
  std::set<int> written;
  for (const auto& f : out["features"]) written.insert(f["properties"]["id"].get<int>());
  EXPECT_EQ(written.size(), stage(j, "validate")["after"]["buildings"].get<std::size_t>());
  std::set<int> claimed;
  for (const auto& s : j["sources"])
    for (const auto& p : s["parts"])
      if (p["fate"] == "kept" || p["fate"] == "merged") {
        ASSERT_TRUE(p.contains("building")) << s.dump();
        EXPECT_TRUE(written.count(p["building"].get<int>())) << s.dump();
        claimed.insert(p["building"].get<int>());
      }
  for (int id : written)
    if (!claimed.count(id)) {
      // pieces split off a footprint carry the sources of the footprint they came from
      bool from_split = false;
      for (const auto& f : out["features"])
        if (f["properties"]["id"] == id) from_split = !f["properties"]["sources"].empty();
      EXPECT_TRUE(from_split) << id;
    }
}

TEST(Cli, ExitCodes) {
  EXPECT_EQ(run_citymorph("--help").exit_code, 0);
  EXPECT_EQ(run_citymorph("convert --help").exit_code, 0);
  EXPECT_EQ(run_citymorph("frobnicate x").exit_code, 2);
  EXPECT_EQ(run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o x.dxf").exit_code, 2);
  EXPECT_EQ(run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o x.geojson --min-area ten").exit_code, 2);
  EXPECT_EQ(run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE).exit_code, 2);  // no output
  const auto missing = run_citymorph("convert /nonexistent.shp -o x.geojson");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.output.find("input error: read: /nonexistent.shp"), std::string::npos) << missing.output;
  const auto unwritable = run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o /nonexistent-dir/x.geojson");
  EXPECT_EQ(unwritable.exit_code, 4);
  EXPECT_NE(unwritable.output.find("citymorph: write /nonexistent-dir/x.geojson: "), std::string::npos)
      << unwritable.output;
  const auto nothing_left =
      run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " --min-area 1e9 -o " +
                    (test::scratch_dir() / "x.geojson").string());
  EXPECT_EQ(nothing_left.exit_code, 3);
  EXPECT_NE(nothing_left.output.find("no building left to write"), std::string::npos) << nothing_left.output;
  const auto bad_choice = run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o x.geojson --simplify potrace");
  EXPECT_EQ(bad_choice.exit_code, 2);
  EXPECT_NE(bad_choice.output.find("--simplify: 'potrace' is not raster, dp or none"), std::string::npos)
      << bad_choice.output;
}

// The CFD case's bad input: a clear error, and nothing written.
TEST(Cli, BadCaseInputIsAClearErrorAndWritesNothing) {
  const auto dir = test::scratch_dir();
  const std::string base = std::string("convert ") + CITYMORPH_SAMPLE + " -o " + (dir / "c.foam").string();
  const struct {
    const char* flags;
    const char* says;
  } cases[] = {
      {" --wind-direction 360", "--wind-direction: 360 must be less than 360"},
      {" --wind-direction -5", "--wind-direction: -5 must be at least 0"},
      {" --region-radius 1", "keeps no building"},
      {" --region-center 1,2 --region-radius 50", "lies outside the data"},
      {" --max-cells 1000", "more than --max-cells 1000"},
      {" --domain-size 5,5", "--domain-size: '5,5' is not four positive numbers"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.flags);
    const auto r = run_citymorph(base + c.flags);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "c"));
  }
}

TEST(Cli, ConfigFileAndFlagsOverrideIt) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "c.json") << R"({"min-area": 1000, "min-height": 1})";
  const std::string base = std::string("convert ") + CITYMORPH_SAMPLE + " -o " + (dir / "d.geojson").string() +
                           " --config " + (dir / "c.json").string();
  ASSERT_EQ(run_citymorph(base + " --report " + (dir / "a.json").string()).exit_code, 0);
  EXPECT_EQ(read_json(dir / "a.json")["parameters"]["min-area"]["value"], 1000.0);
  ASSERT_EQ(run_citymorph(base + " --min-area 20 --report " + (dir / "b.json").string()).exit_code, 0);
  EXPECT_EQ(read_json(dir / "b.json")["parameters"]["min-area"]["value"], 20.0);
  std::ofstream(dir / "bad.json") << R"({"min_area": 3})";
  const auto bad = run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o x.geojson --config " +
                                 (dir / "bad.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("unknown parameter 'min_area'"), std::string::npos) << bad.output;
}

// labels: slow
TEST(Cli, ValidateRawBostonNamesTheInvalidPolygonsAndOverlaps) {
  CITYMORPH_NEEDS_DATA({"boston-osgearth/boston_buildings_utm19.shp"});
  const auto dir = test::scratch_dir();
  const auto r = run_citymorph("validate " + test::shared_data("boston-osgearth/boston_buildings_utm19.shp") +
                               " --report " + (dir / "v.json").string());
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("INVALID"), std::string::npos);
  const auto j = read_json(dir / "v.json");
  std::set<std::string> invalid;
  int overlaps = 0, big_overlaps = 0, duplicates = 0;
  for (const auto& f : j["findings"]) {
    const int code = f["code"];
    if (code >= 100 && code < 300 && f["severity"] == "error") invalid.insert(f["sources"][0].get<std::string>());
    if (code == 301) {
      ++overlaps;
      ASSERT_EQ(f["buildings"].size(), 2u);
      if (f["measured"].get<double>() > 0.01) ++big_overlaps;
    }
    if (code == 305) ++duplicates;
  }
  const std::set<std::string> expected = {
      "boston_buildings_utm19:7672",  "boston_buildings_utm19:7799",  "boston_buildings_utm19:8519",
      "boston_buildings_utm19:11201", "boston_buildings_utm19:18292", "boston_buildings_utm19:18491",
      "boston_buildings_utm19:18964", "boston_buildings_utm19:21689", "boston_buildings_utm19:21850"};
  EXPECT_EQ(invalid, expected);
  // SOURCE.txt (GEOS): 146 pairs overlap by more than 0.01 m2, and 89 pairs are exact duplicates. The
  // validator works bottom-up, so pairs with one of the 9 invalid polygons are not partition-checked, and it
  // counts a pair of identical footprints as a duplicate, not an overlap: compare the sums, within 2 pairs.
  std::printf("boston raw: %d overlapping pairs (%d over 0.01 m2), %d duplicate pairs\n", overlaps, big_overlaps,
              duplicates);
  EXPECT_NEAR(big_overlaps + duplicates, 146 + 89, 2);
  EXPECT_GE(duplicates, 89);
}

TEST(Cli, SolidsAreWrittenOnlyFromACleanModelUnlessForced) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const auto dir = test::scratch_dir();
  // The sample validates clean: every format is written.
  const auto ok = run_citymorph(std::string("convert ") + CITYMORPH_SAMPLE + " -o " + (dir / "d.step").string() +
                                " -o " + (dir / "d.igs").string() + " -o " + (dir / "d.stl").string() + " -o " +
                                (dir / "d.obj").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  for (const char* f : {"d.step", "d.igs", "d.stl", "d.obj"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  // nyc-osm as it is (no simplification, no repair) has validation errors: footprints yes, solids only with
  // --force.
  const std::string nyc = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp") +
                          " --height-field height_m --simplify none --repair none";
  const auto refused = run_citymorph("convert " + nyc + " -o " + (dir / "n.step").string() + " -o " +
                                     (dir / "n.geojson").string());
  EXPECT_EQ(refused.exit_code, 5);
  EXPECT_FALSE(std::filesystem::exists(dir / "n.step"));
  EXPECT_TRUE(std::filesystem::exists(dir / "n.geojson"));
  EXPECT_NE(refused.output.find("not written"), std::string::npos);
  const auto forced = run_citymorph("convert " + nyc + " --force -o " + (dir / "n.step").string());
  EXPECT_EQ(forced.exit_code, 5);
  EXPECT_TRUE(std::filesystem::exists(dir / "n.step"));
}

// The TU Delft campus (city4cfd) through the whole pipeline: the STEP and IGES, one solid per building and one
// per wall group, validate clean when read back (merged heights once differed by 1e-15 m and split walls into
// sliver faces that OpenCASCADE rejects).
// labels: slow
TEST(Cli, CampusSolidsValidateCleanPerBuildingAndPerGroup) {
  CITYMORPH_NEEDS_DATA({"city4cfd/tudcampus.geojson"});
  const auto dir = test::scratch_dir();
  for (const char* mode : {"building", "group"}) {
    SCOPED_TRACE(mode);
    const auto step = dir / (std::string(mode) + ".step"), igs = dir / (std::string(mode) + ".igs");
    const auto r = run_citymorph("convert " + test::shared_data("city4cfd/tudcampus.geojson") +
                                 " --default-height 10 --solids " + mode + " -o " + step.string() + " -o " +
                                 igs.string() + " --report " + (dir / "r.json").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = read_json(dir / "r.json");
    const double solids = stage(j, "solids")["counts"]["solids"];
    const auto v = run_citymorph("validate " + step.string() + " " + igs.string() + " --report " +
                                 (dir / "v.json").string());
    EXPECT_EQ(v.exit_code, 0) << v.output;
    EXPECT_NE(v.output.find(std::to_string(static_cast<int>(2 * solids)) + " solids, 0 findings"), std::string::npos)
        << v.output;
    // The files say where they are: validate's report has the frame the conversion used.
    const auto vj = read_json(dir / "v.json");
    for (const char* key : {"source_crs", "projected_crs", "origin_offset", "geographic_input", "crs_assumed"})
      EXPECT_EQ(vj["frame"][key], j["frame"][key]) << key;
    EXPECT_NE(v.output.find("local frame (from the header): "), std::string::npos) << v.output;
    if (std::string(mode) == "group") {
      std::set<int> in_groups;
      for (const auto& g : j["solids"])
        for (int id : g["buildings"]) EXPECT_TRUE(in_groups.insert(id).second) << id << " in two solids";
      const double buildings = stage(j, "validate")["after"]["buildings"];
      EXPECT_EQ(solids, buildings - static_cast<double>(in_groups.size()) + static_cast<double>(j["solids"].size()));
      EXPECT_GT(j["solids"].size(), 0u);
    }
  }
}

TEST(Cli, ListErrorsPrintsEveryCode) {
  const auto r = run_citymorph("validate --list-errors");
  EXPECT_EQ(r.exit_code, 0);
  for (const CodeInfo& c : all_codes()) {
    const std::string line = std::to_string(static_cast<int>(c.code)) + "   " + std::string(c.name);
    EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
  }
}

TEST(Cli, InfoOnLowerManhattan) {
  CITYMORPH_NEEDS_DATA({"nyc-lower-manhattan/buildings.shp"});
  const auto r = run_citymorph("info " + test::shared_data("nyc-lower-manhattan/buildings.shp") +
                               " --where \"type='building'\"");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("features 645,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(geographic)"), std::string::npos);
}

// `info` with an elevation survey: its rasters (CRS, pixel size, unit, extent) and how many footprints it covers.
TEST(Cli, InfoDescribesTheSurveyAndItsCoverage) {
  const char* shp = "nyc-osm-valhalla/derived/nyc_osm_buildings.shp";
  CITYMORPH_NEEDS_DATA({shp, "nyc-osm-elevation/dsm.tif", "nyc-osm-elevation/dtm.tif"});
  const auto r = run_citymorph("info " + test::shared_data(shp) + " --dsm " +
                               test::shared_data("nyc-osm-elevation/dsm.tif") + " --dtm " +
                               test::shared_data("nyc-osm-elevation/dtm.tif"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("elevation survey: DSM - DTM"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("WGS 84 / UTM zone 18N, 1193 x 2762 pixels of 1 m, vertical unit"), std::string::npos)
      << r.output;
  const std::size_t at = r.output.find("coverage: a survey height for ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GE(std::stoi(r.output.substr(at + 30)), 1500);
}

}  // namespace
}  // namespace citymorph

namespace citymorph {
namespace {

// Hancock County: 41,023 buildings over about 1,500 km2 (clusters keep the images small), no heights.
// labels: slow
TEST(Cli, HancockCompletesWithinTwoGigabytes) {
  CITYMORPH_NEEDS_DATASET({"hancock-ms"});
  const auto dir = test::scratch_dir();
  std::string args = "convert";
  for (const std::string& path : check::dataset_paths(check::shared_dataset("hancock-ms"))) args += " " + path;
  args += " --default-height 8 -o " + (dir / "h.geojson").string() + " --report " + (dir / "r.json").string();
  const auto r = test::run_citymorph(args);
  ASSERT_EQ(r.exit_code, 0) << r.output.substr(0, 2000);
  std::ifstream in(dir / "r.json");
  const auto j = nlohmann::json::parse(in);
  const double mb = j["peak_memory_mb"].get<double>();
  std::printf("hancock: %d source features, %.0f MB peak, %.1f s\n", j["counts"]["source_features"].get<int>(), mb,
              j["seconds"].get<double>());
  EXPECT_EQ(j["counts"]["source_features"], 41023);
  EXPECT_LT(mb, 2048);
}

}  // namespace
}  // namespace citymorph

namespace citymorph {
namespace {

// The sample converted to STEP and IGES in a fresh folder, with the extra flags; the command line.
std::string sample_convert(const std::string& flags) {
  const auto dir = test::scratch_dir();
  return std::string(CITYMORPH_BINARY) + " convert " + CITYMORPH_SAMPLE + " -o " + (dir / "d.step").string() + " -o " +
         (dir / "d.igs").string() + " " + flags;
}

TEST(Cli, ProgressOnATerminalUpdatesInPlaceAndEndsWithEachSummary) {
  // `script` runs the command on a pseudo-terminal.
  const auto r = test::run_shell("script -qfec '" + sample_convert("") + "' /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\r\033[Ksimplify: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" clusters, 100%"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" solids, 100%"), std::string::npos) << r.output;
  for (const char* stage : {"read", "sanitize", "suppress", "simplify", "repair", "validate", "solids"})
    EXPECT_NE(r.output.find(std::string("\r\033[K") + stage + ": "), std::string::npos) << stage;
  EXPECT_NE(r.output.find("write "), std::string::npos);
}

TEST(Cli, WithoutATerminalProgressIsAPlainLinePerStage) {
  const auto r = test::run_shell(sample_convert(""));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  EXPECT_NE(r.output.find("simplify: 11 buildings, "), std::string::npos) << r.output;
  const auto none = test::run_shell(sample_convert("--no-progress"));
  EXPECT_EQ(none.output.find("simplify: "), std::string::npos) << none.output;
  const auto forced = test::run_shell(sample_convert("--progress"));
  EXPECT_NE(forced.output.find("\r\033[Ksimplify: "), std::string::npos) << forced.output;
}

TEST(Cli, QuietPrintsNothingOnACleanRunAndStillTheErrors) {
  const auto r = test::run_shell(sample_convert("--quiet"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, "");
  const auto bad = test::run_shell(std::string(CITYMORPH_BINARY) + " convert /no/such.shp -o x.step --quiet");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.output.find("/no/such.shp: no such file"), std::string::npos) << bad.output;
}

TEST(Cli, ACutShapefileExitsThreeUnlessSkipFailures) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const auto dir = test::scratch_dir();
  const std::string shp = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp");
  const std::string src = shp.substr(0, shp.size() - 4);
  for (const char* ext : {".shp", ".shx", ".dbf", ".prj"}) std::filesystem::copy_file(src + ext, dir / (std::string("c") + ext));
  std::filesystem::resize_file(dir / "c.shp", 30000);
  const std::string base = "convert " + (dir / "c.shp").string() + " --height-field height_m -o " +
                           (dir / "c.step").string() + " --no-progress";
  const auto stopped = run_citymorph(base);
  EXPECT_EQ(stopped.exit_code, 3) << stopped.output;
  EXPECT_NE(stopped.output.find("features cannot be read"), std::string::npos) << stopped.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.step"));
  const auto skipped = run_citymorph(base + " --skip-failures");
  EXPECT_EQ(skipped.exit_code, 0) << skipped.output;
  EXPECT_NE(skipped.output.find("901 input_unreadable"), std::string::npos) << skipped.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "c.step"));
  for (const char* command : {"info", "validate"}) {
    const auto r = run_citymorph(std::string(command) + " " + (dir / "c.shp").string() + " --height-field height_m");
    EXPECT_EQ(r.exit_code, 3) << command << ": " << r.output;
  }
}

// Every output of one run, by name: the bytes of each file, and the report without what varies by nature (times,
// memory) and the --threads it records (the memory estimate counts the rasters the threads hold at once).
std::map<std::string, std::string> outputs_of(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (e.path().filename() == "report.json") {
      nlohmann::json j = nlohmann::json::parse(bytes);
      std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& v) {
        if (v.is_object()) {
          for (auto it = v.begin(); it != v.end();)
            if (it.key().find("seconds") != std::string::npos || it.key().find("memory") != std::string::npos ||
                it.key() == "threads" || it.key() == "estimated_peak_mb")
              it = v.erase(it);
            else
              strip(*it++);
        } else if (v.is_array()) {
          for (auto& x : v) strip(x);
        }
      };
      strip(j);
      bytes = j.dump();
    }
    out[e.path().filename().string()] = std::move(bytes);
  }
  return out;
}

// The same input gives the same bytes in every format, on a second run and with one thread or two.
void expect_same_bytes_in_every_format(const std::string& input_args) {
  const auto root = test::scratch_dir();
  std::vector<std::map<std::string, std::string>> runs;
  for (const char* threads : {"1", "2", "2"}) {
    const auto dir = root / ("run" + std::to_string(runs.size()));
    std::filesystem::create_directories(dir);
    const auto r = test::run_shell("cd " + dir.string() + " && " + CITYMORPH_BINARY + " convert " + input_args +
                                   " --threads " + threads +
                                   " -o city.step -o city.igs -o city.stl -o city.obj -o city.geojson -o city.shp"
                                   " -o city.gpkg --report report.json --no-progress");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    runs.push_back(outputs_of(dir));
  }
  ASSERT_GE(runs[0].size(), 10u);  // step igs stl obj geojson shp shx dbf prj gpkg report
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    for (const auto& [name, bytes] : runs[0]) EXPECT_TRUE(runs[k].at(name) == bytes) << name << " differs in run " << k;
  }
}

TEST(Cli, TheSampleIsTheSameBytesInEveryFormatAcrossRunsAndThreads) {
  expect_same_bytes_in_every_format(CITYMORPH_SAMPLE);
}

// labels: slow
TEST(Cli, NycOsmIsTheSameBytesInEveryFormatAcrossRunsAndThreads) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  expect_same_bytes_in_every_format(test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp") +
                                    " --height-field height_m");
}

// Unsimplified: the repair's rounds, its partition checks and its grid rounding run on both cores.
// labels: slow
TEST(Cli, RawNycOsmIsTheSameBytesInEveryFormatAcrossRunsAndThreads) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  expect_same_bytes_in_every_format(test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp") +
                                    " --height-field height_m --simplify none");
}

// The tool links jemalloc and this test program keeps glibc's allocator: the tool writes the bytes the library writes,
// so nothing depends on where memory comes from.
TEST(Cli, TheToolWritesTheBytesTheLibraryWrites) {
  CITYMORPH_NEEDS_DATA({"nyc-osm-valhalla/derived/nyc_osm_buildings.shp"});
  const std::string input = test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp");
  const auto root = test::scratch_dir();
  const std::vector<std::string> names{"city.step", "city.igs", "city.stl", "city.geojson"};
  std::filesystem::create_directories(root / "tool");
  std::filesystem::create_directories(root / "library");
  std::string outputs;
  std::vector<std::string> library_outputs;
  for (const std::string& n : names) {
    outputs += " -o " + (root / "tool" / n).string();
    library_outputs.push_back((root / "library" / n).string());
  }
  const auto r = run_citymorph("convert " + input + " --height-field height_m --no-progress" + outputs);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Params p;
  p.height_field = "height_m";
  test::convert({input}, p, library_outputs);
  const auto tool = outputs_of(root / "tool"), library = outputs_of(root / "library");
  ASSERT_EQ(tool.size(), names.size());
  for (const std::string& n : names) EXPECT_TRUE(tool.at(n) == library.at(n)) << n << " differs";
}

TEST(Cli, VersionAndInfoFields) {
  const auto v = run_citymorph("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.output.rfind("citymorph ", 0), 0u) << v.output;
  EXPECT_NE(v.output.find('.'), std::string::npos);
  const auto r = run_citymorph(std::string("info ") + CITYMORPH_SAMPLE + " --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("layer district (Polygon, 38 features): the one read"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("kind"), std::string::npos);
  EXPECT_NE(r.output.find("'terrace'"), std::string::npos);
  EXPECT_NE(r.output.find("heights: column 'height'"), std::string::npos);
}

}  // namespace
}  // namespace citymorph
