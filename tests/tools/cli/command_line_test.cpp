#include "tools/cli/command_line.h"

#include <gtest/gtest.h>

#include <vector>

#include "tools/pipeline/command_run.h"

namespace citymorph {
namespace {

CommandLine parse(std::vector<const char*> args) {
  args.insert(args.begin(), "citymorph");
  return parse_command_line(static_cast<int>(args.size()), args.data());
}

TEST(CommandLine, ConvertWithSeveralInputsAndOutputs) {
  CommandLine cl = parse({"convert", "a.shp", "b.shp", "-o", "x.geojson", "--output=y.gpkg", "--min-area", "20",
                          "--where=type='building'", "--report", "r.json"});
  EXPECT_EQ(cl.command, "convert");
  EXPECT_EQ(cl.inputs, (std::vector<std::string>{"a.shp", "b.shp"}));
  EXPECT_EQ(cl.outputs, (std::vector<std::string>{"x.geojson", "y.gpkg"}));
  EXPECT_EQ(cl.reports, std::vector<std::string>{"r.json"});
  const Params p = command_params("", cl.settings);
  EXPECT_EQ(p.min_area, 20.0);
  EXPECT_EQ(p.where, "type='building'");
}

TEST(CommandLine, RefusesWhatItDoesNotKnow) {
  EXPECT_THROW(parse({"frobnicate", "a.shp"}), ParamError);
  EXPECT_THROW(parse({"convert", "a.shp", "--min-aera", "3"}), ParamError);
  EXPECT_THROW(parse({"convert", "a.shp", "-o"}), ParamError);
  CommandLine cl = parse({"convert", "a.shp", "--min-area", "lots"});
  EXPECT_THROW(command_params("", cl.settings), ParamError);
}

TEST(CommandLine, HelpShowsEveryParameterWithSymbolAndDefault) {
  const std::string text = usage("convert");
  for (const ParamSpec& spec : param_specs()) EXPECT_NE(text.find("--" + std::string(spec.name)), std::string::npos);
  EXPECT_NE(text.find("[B_a, default 10]"), std::string::npos);
  EXPECT_NE(text.find("[B_h, default 5]"), std::string::npos);
  EXPECT_NE(text.find("exit codes"), std::string::npos);
}

}  // namespace
}  // namespace citymorph
