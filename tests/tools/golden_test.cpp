// The golden cases in tests/golden/, which need nothing outside the repository. Each folder holds a small input,
// the command it is given (`args`), and what the tool must give back: the exit code, the findings (code, severity,
// sources and buildings of each, in order) and the fate of every source (expected-findings.json), and for `convert`
// the footprints byte for byte (expected.geojson), which must validate clean. CITYMORPH_UPDATE_GOLDEN=1 writes the
// expected files from what the tool gives instead: look at the difference before committing it.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"
#include "tests/support/files.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const fs::path kGolden = fs::path(CITYMORPH_SOURCE_DIR) / "tests" / "golden";

std::vector<std::string> golden_cases() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kGolden))
    if (e.is_directory() && fs::exists(e.path() / "input.geojson")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool updating() {
  const char* v = std::getenv("CITYMORPH_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, GivesTheExpectedFindingsAndFootprints) {
  const fs::path dir = kGolden / GetParam();
  std::istringstream args(test::read_file(dir / "args"));
  std::string command, options, word;
  args >> command;
  while (args >> word) options += " " + word;
  ASSERT_TRUE(command == "convert" || command == "validate") << dir / "args";

  const fs::path out = test::scratch_dir();
  std::string line = command + " " + (dir / "input.geojson").string() + options + " --report " +
                     (out / "report.json").string();
  if (command == "convert") line += " -o " + (out / "output.geojson").string();
  const auto r = test::run_citymorph(line);
  ASSERT_TRUE(fs::exists(out / "report.json")) << r.output;

  Json got = {{"exit", r.exit_code}, {"findings", Json::array()}, {"fates", Json::object()}};
  const Json report = Json::parse(test::read_file(out / "report.json"));
  for (const Json& f : report["findings"])
    got["findings"].push_back(
        {{"code", f["code"]}, {"severity", f["severity"]}, {"sources", f["sources"]}, {"buildings", f["buildings"]}});
  // Every source's fate: what became of it, in which building, by which rule.
  for (const Json& source : report["sources"])
    for (const Json& part : source["parts"])
      got["fates"][source["id"].get<std::string>()].push_back(
          {{"fate", part["fate"]}, {"building", part.value("building", Json())}, {"rule", part.value("rule", "")}});
  if (updating()) {
    std::ofstream(dir / "expected-findings.json") << got.dump(1) << "\n";
    if (command == "convert") fs::copy_file(out / "output.geojson", dir / "expected.geojson",
                                            fs::copy_options::overwrite_existing);
  }
  const Json expected = Json::parse(test::read_file(dir / "expected-findings.json"));
  EXPECT_EQ(got, expected) << "got " << got.dump(1) << "\n" << r.output;
  if (command != "convert") return;
  EXPECT_EQ(test::read_file(out / "output.geojson"), test::read_file(dir / "expected.geojson"))
      << "the footprints differ from " << dir / "expected.geojson";
  const auto check = test::run_citymorph("validate " + (out / "output.geojson").string());
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, ::testing::ValuesIn(golden_cases()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(Golden, EveryKindOfFindingTheValidatorMakesIsInACase) {
  // The cases cover each ring, polygon and partition code the 2D validator gives, and the repair's warnings.
  std::set<int> codes;
  for (const std::string& name : golden_cases()) {
    const Json expected = Json::parse(test::read_file(kGolden / name / "expected-findings.json"));
    for (const Json& f : expected["findings"]) codes.insert(f["code"].get<int>());
  }
  for (int code : {102, 103, 104, 105, 201, 202, 205, 301, 302, 303, 304, 305}) EXPECT_TRUE(codes.count(code)) << code;
}

}  // namespace
}  // namespace citymorph
