// One run of a command: its parameters from a config file and settings, and its reports, written also when a
// stage fails.
#include "tools/pipeline/command_run.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/files.h"
#include "tests/support/test_support.h"
#include "tools/pipeline/convert_pipeline.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;

// The config file first, then the settings in their order (the last wins); sized to the mesh around what was
// given: --building-cell-size 4 makes T_f and T_c 8 m, except a T_f the config file set.
TEST(CommandRun, ParametersFromTheConfigThenTheSettingsThenSizedToTheMesh) {
  const fs::path dir = test::scratch_dir();
  std::ofstream(dir / "config.json") << R"({"min-area": 30, "feature-size": 6})";
  const Params p = command_params((dir / "config.json").string(), {{find_param("min-area"), "40"},
                                                                   {find_param("building-cell-size"), "4"},
                                                                   {find_param("min-area"), "50"}});
  EXPECT_EQ(p.min_area, 50);
  EXPECT_EQ(p.feature_size, 6);
  EXPECT_EQ(p.cluster_gap, 8);
  EXPECT_THROW(command_params("", {{find_param("min-area"), "lots"}}), ParamError);
  EXPECT_THROW(command_params((dir / "missing.json").string(), {}), ParamError);
}

// A run whose input cannot be read fails in its read stage, and its JSON report is written all the same, holding
// what the run knew: the command, the parameters, no outputs.
TEST(CommandRun, TheReportIsWrittenWhenAStageFails) {
  const fs::path dir = test::scratch_dir();
  const fs::path report = dir / "report.json";
  const Params p = command_params("", {});
  CommandRun run("convert", {report.string()}, convert_pipeline(p, {{(dir / "none.shp").string()}, {"a.geojson"}}),
                 nullptr);
  EXPECT_THROW(run.go(), StageError);
  ASSERT_TRUE(fs::exists(report));
  const auto j = nlohmann::json::parse(test::read_file(report));
  EXPECT_EQ(j["command"], "convert");
  EXPECT_TRUE(j["outputs"].empty());
  EXPECT_EQ(nlohmann::json::parse(run.report_json())["parameters"], j["parameters"]);
}

}  // namespace
}  // namespace citymorph
