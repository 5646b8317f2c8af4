// The convert pipeline as the tool runs it (read, sanitise, suppress, simplify when asked, repair, validate), and
// the check that its result is clean: the project's validator, GEOS, and every source accounted for.
#pragma once

#include <gtest/gtest.h>

#include "core/suppress.h"
#include "io/ogr_reader.h"
#include "raster/simplify_stage.h"
#include "repair/sanitize.h"
#include "repair/snap.h"
#include "repair/validate_model.h"
#include "tests/geos_oracle.h"
#include "tests/test_support.h"

namespace citymorph::test {

struct Converted {
  CityModel model;
  Report report;
  ModelStats read, out;
};

inline Converted convert(const std::vector<std::string>& paths, const Params& p) {
  Converted r;
  std::vector<std::unique_ptr<Stage>> stages;
  stages.push_back(std::make_unique<io::ReadStage>(paths, p));
  stages.push_back(std::make_unique<repair::SanitizeStage>());
  stages.push_back(std::make_unique<SuppressStage>(p));
  if (p.simplify == "raster") stages.push_back(std::make_unique<raster::SimplifyStage>(raster::raster_options(p)));
  stages.push_back(std::make_unique<repair::SnapStage>(p.snap_tolerance));
  stages.push_back(std::make_unique<repair::ValidateStage>(p.snap_tolerance));
  run_pipeline(stages, r.model, r.report);
  r.read = r.report.stages.front().after;
  r.out = r.report.stages.back().after;
  return r;
}

// The result validates clean (project validator and GEOS) and every source is accounted for.
inline void expect_clean(const Converted& r, const std::string& name) {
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

// Every footprint dataset in ../shared/data with the options it needs (heights, layer, selection).
struct Dataset {
  std::string name;
  std::vector<std::string> paths;
  Params params;
};

inline std::vector<Dataset> shared_datasets() {
  std::vector<Dataset> d(6);
  d[0] = {"nyc-osm", {shared_data("nyc-osm-valhalla/derived/nyc_osm_buildings.shp")}, {}};
  d[0].params.height_field = "height_m";
  d[1] = {"boston", {shared_data("boston-osgearth/boston_buildings_utm19.shp")}, {}};
  d[1].params.where = "STORY_HT_ > 0";
  d[1].params.floors_field = "STORY_HT_";
  d[1].params.floor_height = 3;
  d[2] = {"nyc-lower-manhattan", {shared_data("nyc-lower-manhattan/buildings.shp")}, {}};
  d[2].params.where = "type='building'";
  d[2].params.height_field = "height";
  d[3] = {"swellendam", {shared_data("swellendam-qgis/training_data.gpkg")}, {}};
  d[3].params.layer = "buildings";
  d[3].params.floors_field = "building:levels";
  d[3].params.default_height = 6;
  d[4] = {"city4cfd", {shared_data("city4cfd/tudcampus.geojson")}, {}};
  d[4].params.default_height = 10;
  d[5] = {"hancock", {}, {}};
  for (const char* tile : {"ne", "nw", "se", "sw"})
    d[5].paths.push_back(shared_data(std::string("hancock-ms/footprints_") + tile + ".shp"));
  d[5].params.default_height = 8;
  return d;
}

}  // namespace citymorph::test
