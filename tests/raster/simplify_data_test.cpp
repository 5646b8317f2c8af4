// The raster stage on real data with the paper's parameters (B_a 10, B_h 5, PPA 1, T_c 5, T_f 5, T_m 10),
// through the whole convert pipeline: reduction of edges and short edges, a valid conforming result checked
// by the project's validator and by GEOS, and the approximation error without clustering.
#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "repair/validate_footprint.h"
#include "tests/pipeline_check.h"
#include "tests/test_support.h"

namespace citymorph::raster {
namespace {

using test::Converted;
using test::convert;
using test::expect_clean;

void expect_simplified_and_clean(const Converted& r, const std::string& name) {
  const double edges = 1 - double(r.out.edges) / double(r.read.edges);
  const double shorts = 1 - double(r.out.short_edges) / double(r.read.short_edges);
  std::printf("%s: %zu -> %zu buildings, edges %zu -> %zu (-%.1f%%), edges < 5 m %zu -> %zu (-%.1f%%)\n",
              name.c_str(), r.read.buildings, r.out.buildings, r.read.edges, r.out.edges, 100 * edges,
              r.read.short_edges, r.out.short_edges, 100 * shorts);
  EXPECT_GE(edges, 0.70);
  EXPECT_GE(shorts, 0.90);
  expect_clean(r, name);
}

TEST(SimplifyData, NycOsmClusteredReducesEdgesAndStaysConforming) {
  Params p;
  p.height_field = "height_m";
  const Converted r = convert({test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp")}, p);
  expect_simplified_and_clean(r, "nyc-osm");
}

TEST(SimplifyData, BostonClusteredReducesEdgesAndStaysConforming) {
  Params p;
  p.where = "STORY_HT_ > 0";
  p.floors_field = "STORY_HT_";
  p.floor_height = 3;
  const Converted r = convert({test::shared_data("boston-osgearth/boston_buildings_utm19.shp")}, p);
  expect_simplified_and_clean(r, "boston");
}

// The other datasets of ../shared/data through the same pipeline: each result validates clean.
TEST(SimplifyData, EveryOtherDatasetComesOutClean) {
  for (const test::Dataset& d : test::shared_datasets()) {
    if (d.name == "nyc-osm" || d.name == "boston") continue;  // above, with their reductions
    SCOPED_TRACE(d.name);
    const Converted r = convert(d.paths, d.params);
    std::printf("%s: %zu buildings, %zu edges\n", d.name.c_str(), r.model.buildings.size(), model_stats(r.model).edges);
    expect_clean(r, d.name);
  }
}

// Without clustering, against the buildings that survive suppression, measured with GEOS.
TEST(SimplifyData, NycOsmUnclusteredApproximationError) {
  Params p;
  p.height_field = "height_m";
  p.cluster = "off";
  CityModel input;
  Report report;
  {
    std::vector<std::unique_ptr<Stage>> stages;
    stages.push_back(std::make_unique<io::ReadStage>(
        std::vector<std::string>{test::shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp")}, p));
    stages.push_back(std::make_unique<repair::SanitizeStage>());
    stages.push_back(std::make_unique<SuppressStage>(p));
    run_pipeline(stages, input, report);
  }
  std::vector<const Footprint*> in;
  double area = 0;
  for (const Building& b : input.buildings) in.push_back(&b.footprint), area += footprint_area(b.footprint);
  auto ratio = [&](std::optional<double> recover) {
    Params q = p;
    q.recover_distance = recover;
    CityModel model = input;
    Report rep = report;
    StageRecord record;
    SimplifyStage(raster_options(q)).run(model, rep, record);
    std::vector<const Footprint*> out;
    for (const Building& b : model.buildings) {
      EXPECT_TRUE(repair::is_valid(repair::validate_footprint(b.footprint))) << b.id;
      out.push_back(&b.footprint);
    }
    return test::symmetric_difference_area(in, out) / area;
  };
  const double with = ratio(std::nullopt), without = ratio(0.0);
  std::printf("nyc-osm --cluster off: symmetric difference %.2f%% with vertex recovery, %.2f%% without\n",
              100 * with, 100 * without);
  EXPECT_LE(with, 0.05);
  EXPECT_LT(with, without);
}

}  // namespace
}  // namespace citymorph::raster
