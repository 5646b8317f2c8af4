// The write stage: a known format or a usage error before anything runs; footprints always written, solids only from
// a model that validated clean unless forced; nothing left to write is an input error.
#include "tools/pipeline/write_stage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/solids/solids_stage.h"
#include "tests/support/test_support.h"

namespace citymorph {
namespace {

CityModel one_building() {
  CityModel m;
  m.buildings.push_back(test::rect_building(1, 0, 0, 10, 8, 12));
  StageRecord record;
  Report report;
  solids::SolidsStage(false).run(m, report, record);
  return m;
}

TEST(WriteStage, AnUnknownFormatIsAUsageErrorNamingTheFile) {
  try {
    WriteStage("city.dxf", Params{}, false).check();
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("city.dxf: unknown output format"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(WriteStage("city.IGES", Params{}, false).check());
}

TEST(WriteStage, SolidsOnlyFromACleanModelUnlessForced) {
  const auto dir = test::scratch_dir();
  for (std::size_t errors : {0, 3}) {
    for (bool force : {false, true}) {
      SCOPED_TRACE(std::to_string(errors) + " errors" + (force ? ", forced" : ""));
      CityModel m = one_building();
      Report report;
      report.validation_errors = errors;
      const std::string step = (dir / "c.step").string(), json = (dir / "c.geojson").string();
      std::filesystem::remove(step);
      StageRecord a, b;
      WriteStage(step, Params{}, force).run(m, report, a);
      WriteStage(json, Params{}, force).run(m, report, b);
      const bool solids = errors == 0 || force;
      EXPECT_EQ(std::filesystem::exists(step), solids);
      ASSERT_EQ(report.outputs.size(), 2u);
      EXPECT_EQ(report.outputs[0].written, solids);
      EXPECT_EQ(report.outputs[0].solids, solids ? 1u : 0u);
      EXPECT_EQ(report.outputs[0].note.empty(), solids);
      EXPECT_TRUE(report.outputs[1].written);  // footprints: always
      EXPECT_EQ(b.counts.at("bytes"), static_cast<double>(std::filesystem::file_size(json)));
    }
  }
}

TEST(WriteStage, NothingLeftToWriteIsAnInputError) {
  CityModel empty;
  Report report;
  StageRecord record;
  EXPECT_THROW(WriteStage((test::scratch_dir() / "c.geojson").string(), Params{}, false).run(empty, report, record),
               InputError);
}

}  // namespace
}  // namespace citymorph

namespace citymorph {
namespace {

// The last guard: a model holding a number that is not finite writes no file in any format, and says which
// building and which file (exit 4 from the stage's role).
TEST(WriteStage, ANumberThatIsNotFiniteNeverReachesAFile) {
  const auto dir = test::scratch_dir();
  for (const char* name : {"c.step", "c.igs", "c.stl", "c.obj", "c.geojson", "c.shp", "c.foam"}) {
    for (int bad = 0; bad < 2; ++bad) {
      SCOPED_TRACE(std::string(name) + (bad ? ": infinite ground" : ": NaN height"));
      CityModel m = one_building();
      m.buildings.push_back(test::rect_building(2, 20, 0, 30, 8, 9));
      m.buildings.back().sources = {SourceRef{"city:7", 0}};
      if (bad) m.buildings.back().ground = std::numeric_limits<double>::infinity();
      else m.buildings.back().height = std::nan("");
      Report report;
      StageRecord record;
      const std::string path = (dir / name).string();
      try {
        WriteStage(path, Params{}, false).run(m, report, record);
        ADD_FAILURE() << "written";
      } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path + ": not written: building 2 (city:7)"), std::string::npos) << what;
      }
      EXPECT_FALSE(std::filesystem::exists(path));
      EXPECT_FALSE(std::filesystem::exists(dir / "c"));  // the case folder
    }
  }
}

}  // namespace
}  // namespace citymorph
