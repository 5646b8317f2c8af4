// Heights no building has never reach a file: a 60-building nyc-osm extract with one height set to a typo.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "tests/support/files.h"
#include "tests/support/test_support.h"

namespace citymorph {
namespace {

const char* kFootprints = "nyc-osm-valhalla/derived/nyc_osm_buildings.shp";

// The first 60 footprints with a height, as GeoJSON with `height_m`; the first `typos.size()` heights are `typos`,
// written as they are (JSON numbers or quoted strings).
std::string extract_with(const std::vector<std::string>& typos, const std::filesystem::path& dir) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(test::shared_data(kFootprints).c_str(), GDAL_OF_VECTOR));
  OGRLayer* layer = ds->GetLayer(0);
  std::string json = "{\"type\": \"FeatureCollection\", \"features\": [\n";
  int n = 0;
  for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f && n < 60; f.reset(layer->GetNextFeature())) {
    if (!f->IsFieldSetAndNotNull(f->GetFieldIndex("height_m"))) continue;
    char* geometry = f->GetGeometryRef()->exportToJson();
    const std::string height = n < static_cast<int>(typos.size()) ? typos[n] : std::to_string(f->GetFieldAsDouble("height_m"));
    if (n) json += ",\n";
    json += "{\"type\": \"Feature\", \"id\": ";
    json += std::to_string(n);
    json += ", \"properties\": {\"height_m\": ";
    json += height;
    json += "}, \"geometry\": ";
    json += geometry;
    json += "}";
    CPLFree(geometry);
    ++n;
  }
  json += "\n]}\n";
  const std::string path = (dir / "extract.geojson").string();
  std::ofstream(path) << json;
  return path;
}

// Whether any file under `dir` (but the input and the report) spells a number inf or nan.
std::string non_finite_in(const std::filesystem::path& dir) {
  const std::regex word("(^|[^A-Za-z0-9_])[-+]?(inf|infinity|nan)([^A-Za-z0-9_]|$)", std::regex::icase);
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "extract.geojson" || e.path().extension() == ".json") continue;
    if (std::regex_search(test::read_file(e.path()), word)) return e.path().string();
  }
  return "";
}

struct Row {
  const char* given;
  int code;  // the finding
};

// labels: slow
TEST(ImplausibleHeights, ATypoGivesAFindingAndTheOtherBuildingsAreConverted) {
  CITYMORPH_NEEDS_DATA({kFootprints});
  for (const Row& row : {Row{"1e+308", 916}, Row{"1e6", 916}, Row{"5000", 916}, Row{"-5", 904}, Row{"\"nan\"", 904},
                         Row{"\"inf\"", 904}, Row{"\"1e400\"", 904}}) {
    SCOPED_TRACE(row.given);
    const auto dir = test::scratch_dir() / "run";
    std::filesystem::create_directories(dir);
    const std::string in = extract_with({row.given}, dir);
    const std::string out = (dir / "x").string();
    const auto r = test::run_citymorph("convert '" + in + "' --height-field height_m -o '" + out + ".step' -o '" + out +
                                       ".stl' -o '" + out + ".geojson' --report '" + out + ".json'");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string report = test::read_file(out + ".json");
    std::string code_key = "\"";
    code_key += std::to_string(row.code);
    code_key += "\": *\\{";  // in findings_by_code
    const std::regex finding(code_key);
    EXPECT_TRUE(std::regex_search(report, finding)) << "no finding " << row.code;
    EXPECT_TRUE(std::regex_search(report, std::regex("\"source_features\": *60\\b")));
    EXPECT_TRUE(std::regex_search(report, std::regex("\"rejected\": *1\\b"))) << "the typo rejected, the 59 others kept";
    EXPECT_EQ(non_finite_in(dir), "");
  }
}

// labels: slow
TEST(ImplausibleHeights, TheFluidIsWrittenAroundTheOthers) {
  CITYMORPH_NEEDS_DATA({kFootprints});
  const auto dir = test::scratch_dir();
  const std::string in = extract_with({"1e+308"}, dir);
  const auto r = test::run_citymorph("convert '" + in + "' --height-field height_m --body both -o '" +
                                     (dir / "x.step").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "x.step"));
  EXPECT_TRUE(std::filesystem::exists(dir / "x.geo"));
  EXPECT_EQ(non_finite_in(dir), "");
}

// Mutations of many heights in one file: huge, tiny, negative, zero, non-numeric, exponent overflow, a unit (read
// strictly outside OSM tags), empty, and heights in two units. Every feature is accounted for, the unusable ones
// are rejected with their finding, and no output holds a height above the limit or a number that is not finite.
// labels: slow
TEST(ImplausibleHeights, ManyTyposInOneFileAreEachAFinding) {
  CITYMORPH_NEEDS_DATA({kFootprints});
  const std::vector<std::string> typos = {"1e+308", "3e5", "5000", "1e-300", "-5", "0", "\"brick\"", "\"1e400\"",
                                          "\"40 ft\"", "\"\"", "\"NaN\"", "1001", "\"12.5\"", "39.37"};
  const auto dir = test::scratch_dir();
  const std::string in = extract_with(typos, dir);
  const std::string out = (dir / "x").string();
  const auto r = test::run_citymorph("convert '" + in + "' --height-field height_m -o '" + out + ".geojson' -o '" + out +
                                     ".stl' --report '" + out + ".json'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = test::read_file(out + ".json");
  // Too high: 1e+308, 3e5, 5000, 1001 (916); not a positive number: -5, 0, brick, 1e400, 40 ft, "", NaN (904).
  EXPECT_TRUE(std::regex_search(report, std::regex("\"916\": *\\{[^}]*\"count\": *4\\b"))) << report.substr(0, 2000);
  EXPECT_TRUE(std::regex_search(report, std::regex("\"904\": *\\{[^}]*\"count\": *7\\b")));
  EXPECT_TRUE(std::regex_search(report, std::regex("\"rejected\": *11\\b")));
  EXPECT_TRUE(std::regex_search(report, std::regex("\"source_features\": *60\\b")));
  EXPECT_EQ(non_finite_in(dir), "");
  // The heights written: each at most 1,000 m (1e-300 was read as 1 mm, then suppressed as lower than B_h).
  const std::string geojson = test::read_file(out + ".geojson");
  const std::regex height("\"height\": *([0-9.eE+-]+)");
  for (auto it = std::sregex_iterator(geojson.begin(), geojson.end(), height); it != std::sregex_iterator(); ++it)
    EXPECT_LE(std::stod((*it)[1]), 1000.0);
}

}  // namespace
}  // namespace citymorph
