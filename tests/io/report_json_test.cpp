#include "io/report_json.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/pipeline_check.h"

namespace citymorph::io {
namespace {

TEST(ReportJson, CarriesParametersFrameAndEveryFate) {
  const std::string out = (test::scratch_dir() / "x.geojson").string();
  const test::Converted run = test::convert({CITYMORPH_SAMPLE}, Params{}, {out});
  const Report& r = run.report;
  const CityModel& m = run.model;
  const auto j = nlohmann::json::parse(report_json(r, {"convert", 1.5, 0}));
  EXPECT_EQ(j["outputs"], nlohmann::json::array({out}));
  EXPECT_FALSE(j.contains("not_written"));
  EXPECT_EQ(j["parameters"]["min-area"]["value"], 10.0);
  EXPECT_EQ(j["parameters"]["min-area"]["symbol"], "B_a");
  EXPECT_EQ(j["frame"]["origin_offset"][0], m.frame.origin_x);
  EXPECT_EQ(j["sources"].size(), r.sources().size());
  const auto& c = j["counts"];
  EXPECT_EQ(c["source_features"].get<int>(),
            c["kept"].get<int>() + c["merged"].get<int>() + c["suppressed"].get<int>() + c["rejected"].get<int>());
  for (const auto& s : j["sources"])
    if (s["fate"] == "suppressed") {
      EXPECT_TRUE(s["parts"][0].contains("rule"));
      EXPECT_TRUE(s["parts"][0].contains("value"));
    }
}

TEST(Config, ReadsValuesAndListsEveryProblem) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "good.json") << R"({"min-area": 25, "height-field": "h", // comments are allowed
                                          "keep-low-area": "500"})";
  Params p;
  read_config((dir / "good.json").string(), p);
  EXPECT_EQ(p.min_area, 25.0);
  EXPECT_EQ(p.height_field, "h");
  EXPECT_EQ(p.keep_low_area, 500.0);

  std::ofstream(dir / "bad.json") << R"({"min-aera": 25, "min-height": -1, "layer": [1]})";
  try {
    read_config((dir / "bad.json").string(), p);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.json"), std::string::npos);
    EXPECT_NE(msg.find("unknown parameter 'min-aera'"), std::string::npos);
    EXPECT_NE(msg.find("--min-height"), std::string::npos);
    EXPECT_NE(msg.find("'layer' must be"), std::string::npos);
  }
  std::ofstream(dir / "broken.json") << "{";
  EXPECT_THROW(read_config((dir / "broken.json").string(), p), ParamError);
}

}  // namespace
}  // namespace citymorph::io
