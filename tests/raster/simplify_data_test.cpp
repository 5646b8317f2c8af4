// The raster stage on real data with the paper's parameters (B_a 10, B_h 5, PPA 1, T_c 5, T_f 5, T_m 10),
// through the whole convert pipeline: reduction of edges and short edges, a valid conforming result checked
// by the project's validator and by GEOS, and the approximation error without clustering.
#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "core/suppress.h"
#include "io/ogr_reader.h"
#include "raster/simplify_stage.h"
#include "repair/sanitize.h"
#include "repair/snap.h"
#include "repair/validate_footprint.h"
#include "repair/validate_model.h"
#include "tests/geos_oracle.h"
#include "tests/test_support.h"

namespace citymorph::raster {
namespace {

struct Converted {
  CityModel model;
  Report report;
  ModelStats read, out;
};

Converted convert(const std::vector<std::string>& paths, const Params& p) {
  Converted r;
  std::vector<std::unique_ptr<Stage>> stages;
  stages.push_back(std::make_unique<io::ReadStage>(paths, p));
  stages.push_back(std::make_unique<repair::SanitizeStage>());
  stages.push_back(std::make_unique<SuppressStage>(p));
  stages.push_back(std::make_unique<SimplifyStage>(raster_options(p)));
  stages.push_back(std::make_unique<repair::SnapStage>(p.snap_tolerance));
  stages.push_back(std::make_unique<repair::ValidateStage>(p.snap_tolerance));
  run_pipeline(stages, r.model, r.report);
  r.read = r.report.stages.front().after;
  r.out = r.report.stages.back().after;
  return r;
}

// The result validates clean (project validator and GEOS) and every source is accounted for.
void expect_clean(const Converted& r, const std::string& name) {
  // The project's validator on the result (the report also holds the input's own errors: rejected features).
  Report check;
  for (const SourceRecord& s : r.report.sources()) check.add_source(s.id, s.file, s.fid);
  EXPECT_EQ(repair::validate_model(r.model, check, 1.5), 0u);
  for (const Finding& f : check.findings)
    if (f.severity == Severity::error) ADD_FAILURE() << f.message;
  // GEOS.
  const test::OracleCounts g = test::geos_check(r.model, 1.5);
  std::printf("%s GEOS: %zu invalid, %zu overlaps, %zu corner contacts, %zu gaps < 1.5 m\n", name.c_str(), g.invalid,
              g.overlaps, g.corner_contacts, g.narrow_gaps);
  EXPECT_EQ(g.invalid, 0u);
  EXPECT_EQ(g.overlaps, 0u);
  EXPECT_EQ(g.corner_contacts, 0u);
  EXPECT_EQ(g.narrow_gaps, 0u);
  for (const std::string& gap : g.gap_details) ADD_FAILURE() << "GEOS narrow gap: " << gap;
  // Every source accounted for.
  for (const SourceRecord& s : r.report.sources())
    for (const PartFate& f : s.parts) {
      if (f.kind == FateKind::kept || f.kind == FateKind::merged) {
        ASSERT_TRUE(f.building) << s.id;
        bool found = false;
        for (const Building& b : r.model.buildings) found = found || b.id == *f.building;
        EXPECT_TRUE(found) << s.id << " points at building " << *f.building;
      } else {
        EXPECT_FALSE(f.reason.empty()) << s.id;
      }
    }
}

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
  struct Case {
    const char* name;
    std::vector<std::string> files;
    Params params;
  };
  std::vector<Case> cases(4);
  cases[0] = {"nyc-lower-manhattan", {"nyc-lower-manhattan/buildings.shp"}, {}};
  cases[0].params.where = "type='building'";
  cases[0].params.height_field = "height";
  cases[1] = {"swellendam", {"swellendam-qgis/training_data.gpkg"}, {}};
  cases[1].params.layer = "buildings";
  cases[1].params.floors_field = "building:levels";
  cases[1].params.default_height = 6;
  cases[2] = {"city4cfd", {"city4cfd/tudcampus.geojson"}, {}};
  cases[2].params.default_height = 10;
  cases[3] = {"hancock", {}, {}};
  for (const char* tile : {"ne", "nw", "se", "sw"}) cases[3].files.push_back(std::string("hancock-ms/footprints_") + tile + ".shp");
  cases[3].params.default_height = 8;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<std::string> paths;
    for (const std::string& f : c.files) paths.push_back(test::shared_data(f));
    const Converted r = convert(paths, c.params);
    std::printf("%s: %zu buildings, %zu edges\n", c.name, r.model.buildings.size(), model_stats(r.model).edges);
    expect_clean(r, c.name);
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
