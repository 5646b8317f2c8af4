// The pipeline facade: which stages each command runs for which parameters.
#include "tools/pipeline/convert_pipeline.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

using Names = std::vector<std::string>;

TEST(ConvertPipeline, StagesFollowTheParameters) {
  Params p;
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {"a.geojson"}}).stage_names(),
            (Names{"read", "sanitize", "suppress", "simplify", "repair", "validate", "write a.geojson"}));
  // A solid or mesh output adds the solids stage before the writers, which keep the order given.
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {"a.step", "b.geojson", "c.stl"}}).stage_names(),
            (Names{"read", "sanitize", "suppress", "simplify", "repair", "validate", "solids", "write a.step",
                   "write b.geojson", "write c.stl"}));
  p.simplify = "none";
  p.repair = "none";
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {}}).stage_names(), (Names{"read", "sanitize", "suppress", "validate"}));
  p.simplify = "dp";
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {}}).stage_names(),
            (Names{"read", "sanitize", "suppress", "simplify", "validate"}));
}

// An OpenFOAM case adds the domain stage (after validation: it is sized from what is kept); a region, the region
// stage before the suppression.
TEST(ConvertPipeline, TheCaseAndTheRegionAddTheirStages) {
  Params p;
  p.region_radius = 300;
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {"city.foam", "city.step"}}).stage_names(),
            (Names{"read", "sanitize", "region", "suppress", "simplify", "repair", "validate", "domain", "solids",
                   "write city.foam", "write city.step"}));
}

// A study of box cases: each direction's domain sized, then its case written; a round study: one domain.
TEST(ConvertPipeline, AStudyOfBoxCasesSizesADomainPerDirection) {
  Params p;
  p.wind_directions = "0,90";
  p.domain_shape = "box";
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {"r.foam", "r.step"}}).stage_names(),
            (Names{"read", "sanitize", "suppress", "simplify", "repair", "validate", "solids", "domain",
                   "write r_0.foam", "domain", "write r_90.foam", "write r.step"}));
  p.domain_shape = "auto";
  EXPECT_EQ(convert_pipeline(p, {{"in.shp"}, {"r.foam"}}).stage_names(),
            (Names{"read", "sanitize", "suppress", "simplify", "repair", "validate", "domain", "solids", "write r.foam"}));
  p.domain_shape = "box";
  p.body = "fluid";
  EXPECT_THROW(convert_pipeline(p, {{"in.shp"}, {"f.step"}}), ParamError);
}

TEST(ConvertPipeline, ValidateTakesFootprintsOrSolidsNotBoth) {
  const Params p;
  EXPECT_EQ(validate_pipeline(p, {"a.shp", "b.gpkg"}).stage_names(), (Names{"read", "validate"}));
  EXPECT_EQ(validate_pipeline(p, {"a.step", "b.IGS"}).stage_names(), (Names{"check a.step", "check b.IGS"}));
  EXPECT_THROW(validate_pipeline(p, {"a.shp", "b.step"}), ParamError);
  EXPECT_EQ(info_pipeline(p, {"a.shp"}).stage_names(), (Names{"read", "check"}));
}

TEST(ConvertPipeline, NoInputIsAUsageErrorBeforeAnythingRuns) {
  CityModel model;
  Report report;
  EXPECT_THROW(convert_pipeline(Params{}, {{}, {"a.geojson"}}).run(model, report), ParamError);
  EXPECT_TRUE(report.stages.empty());
}

}  // namespace
}  // namespace citymorph
