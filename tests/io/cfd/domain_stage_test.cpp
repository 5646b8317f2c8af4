// The flow domain by the guidelines: distances in multiples of the tallest building, aligned with the wind, the
// cross-section enlarged for the blockage ratio; the mesh sizes and the features below the wall cell.
#include "io/cfd/domain_stage.h"

#include <gtest/gtest.h>

#include <cmath>

#include "repair/validate/mesh_features.h"
#include "tests/support/test_support.h"

namespace citymorph::cfd {
namespace {

CityModel cube_model() {
  CityModel m;
  m.buildings.push_back(test::rect_building(1, 0, 0, 10, 10, 10));
  return m;
}

Params wind(double deg) {
  Params p;
  p.wind_direction = deg;
  return p;
}

TEST(Domain, ATenMetreCubeWithAWesterlyWind) {
  const Domain d = size_domain(cube_model(), wind(270));
  EXPECT_EQ(d.frame.ux, 1);
  EXPECT_EQ(d.frame.uy, 0);
  EXPECT_EQ(d.h_max, 10);
  EXPECT_DOUBLE_EQ(d.x0, -50);
  EXPECT_DOUBLE_EQ(d.x1, 10 + 150);
  EXPECT_DOUBLE_EQ(d.y0, -50);
  EXPECT_DOUBLE_EQ(d.y1, 10 + 50);
  EXPECT_DOUBLE_EQ(d.z0, 0);
  EXPECT_DOUBLE_EQ(d.z1, 60);
  EXPECT_DOUBLE_EQ(d.frontal_area, 100);
  EXPECT_DOUBLE_EQ(d.blockage, 100.0 / (110 * 60));
  ASSERT_EQ(d.rules.size(), 4u);
  EXPECT_NE(d.rules[0].second.find("COST 732"), std::string::npos) << d.rules[0].second;
}

// A northerly wind flows south: the inlet is north of the cube, the box's x runs southwards.
TEST(Domain, ANortherlyWindTurnsTheBox) {
  const Domain d = size_domain(cube_model(), wind(0));
  EXPECT_EQ(d.frame.ux, 0);
  EXPECT_EQ(d.frame.uy, -1);
  EXPECT_DOUBLE_EQ(d.x0, -10 - 50);  // along the flow: -north, the cube spans -10..0
  EXPECT_DOUBLE_EQ(d.x1, 0 + 150);
  const Point inlet_centre = d.frame.to_local(Point(d.x0, (d.y0 + d.y1) / 2));
  EXPECT_DOUBLE_EQ(inlet_centre.y(), 60);  // 50 m north of the cube's north wall
  EXPECT_DOUBLE_EQ(inlet_centre.x(), 5);
}

TEST(Domain, ANortheasterlyWindTurnsTheBox45Degrees) {
  const Domain d = size_domain(cube_model(), wind(45));
  EXPECT_NEAR(d.frame.ux, -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(d.frame.uy, -std::sqrt(0.5), 1e-15);
  // The cube's extent across the flow is its diagonal; along the flow, too.
  EXPECT_NEAR(d.buildings[2] - d.buildings[0], 10 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(d.buildings[3] - d.buildings[1], 10 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(d.frontal_area, 10 * 10 * std::sqrt(2.0), 1e-9);
  // The inlet lies to the north-east of the cube.
  const Point inlet = d.frame.to_local(Point(d.x0, (d.y0 + d.y1) / 2));
  EXPECT_GT(inlet.x(), 10);
  EXPECT_GT(inlet.y(), 10);
  for (const Point& p : {Point(0, 0), Point(10, 10), Point(3, 7)}) EXPECT_NEAR(d.frame.to_local(d.frame.to_wind(p)).x(), p.x(), 1e-12);
}

// A 1 km row of 50 m buildings across the wind blocks 1000 x 50 of a 1500 x 300 cross-section (11%): the domain is
// widened and raised until the ratio is 3%.
TEST(Domain, AWideRowThatBlocksMoreThanThreePercentGetsAWiderTallerDomain) {
  CityModel m;
  for (int k = 0; k < 20; ++k) m.buildings.push_back(test::rect_building(k + 1, 0, 50.0 * k, 20, 50.0 * k + 50, 50));
  const Domain d = size_domain(m, wind(270));
  EXPECT_NEAR(d.frontal_area, 1000 * 50, 1e-6);
  EXPECT_LE(d.blockage, 0.03);
  EXPECT_GT(d.blockage, 0.03 * (1 - 1e-9));
  EXPECT_GT(d.y1 - d.y0, 1000 + 2 * 5 * 50);
  EXPECT_GT(d.z1, 6 * 50);
  EXPECT_NEAR((d.y0 + d.y1) / 2, 500, 1e-9);  // widened on both sides
  EXPECT_NE(d.rules[1].second.find("widened"), std::string::npos) << d.rules[1].second;
  EXPECT_NE(d.rules[3].second.find("widened"), std::string::npos) << d.rules[3].second;
  EXPECT_DOUBLE_EQ(d.x0, -5 * 50);  // inlet and outlet stay by the guideline
}

// Projections that overlap count once: two buildings one behind the other block as much as the front one.
TEST(Domain, FrontalAreaIsTheUnionOfTheProjections) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 20), test::rect_building(2, 30, 5, 40, 15, 10)};
  // Across a westerly wind: 0..10 at 20 m, then 10..15 at 10 m.
  EXPECT_NEAR(frontal_area(m.buildings, WindFrame(270)), 10 * 20 + 5 * 10, 1e-9);
  EXPECT_NEAR(frontal_area(m.buildings, WindFrame(180)), 10 * 20 + 10 * 10, 1e-9);  // side by side
}

TEST(Domain, MeshSizesFollowTheCellsAndAPointInTheAir) {
  CityModel m = cube_model();
  Params p = wind(270);
  p.cell_size = 4;
  p.building_cell_size = 1;
  Domain d = size_domain(m, p);
  d.mesh = size_mesh(d, m, p);
  EXPECT_EQ(d.mesh.wall_level, 2);
  EXPECT_DOUBLE_EQ(d.mesh.wall_cell, d.mesh.cell / 4);
  EXPECT_EQ(d.mesh.cells[0], 210 / 4 + 1);  // 210 m long: 53 cells of 3.96 m
  const auto& at = d.mesh.location_in_mesh;
  EXPECT_GT(at[2], d.h_max);
  EXPECT_LT(at[2], d.z1);
  // Off every face of the background cells and of their halvings.
  for (int k = 0; k < 3; ++k) {
    const double origin = k == 0 ? d.x0 : k == 1 ? d.y0 : d.z0;
    const double length = k == 0 ? d.x1 - d.x0 : k == 1 ? d.y1 - d.y0 : d.z1 - d.z0;
    const double cells = (at[k] - origin) / (length / d.mesh.cells[k]) * 8;  // in eighths of a cell
    EXPECT_GT(std::abs(cells - std::round(cells)), 0.05) << k;
  }
  EXPECT_GT(d.mesh.estimated_cells, d.mesh.cells[0] * d.mesh.cells[1] * d.mesh.cells[2]);
}

// Only a run that meshes the domain (an OpenFOAM case) is refused; a CAD fluid volume is written, its estimate reported.
TEST(Domain, TheStageRefusesAMeshAboveMaxCellsNamingTheFlags) {
  CityModel m = cube_model();
  Params p = wind(270);
  p.cell_size = 0.5;
  p.max_cells = 1e6;
  Report report;
  StageRecord record;
  DomainStage(p, false).run(m, report, record);
  ASSERT_TRUE(m.domain);
  EXPECT_GT(record.counts.at("estimated_cells"), p.max_cells);
  m.domain.reset();
  try {
    DomainStage(p, true).run(m, report, record);
    ADD_FAILURE() << "no ParamError";
  } catch (const ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("estimated at"), std::string::npos) << what;
    EXPECT_NE(what.find("--cell-size"), std::string::npos) << what;
    EXPECT_NE(what.find("--max-cells"), std::string::npos) << what;
  }
  EXPECT_FALSE(m.domain);
}

// Code 502: a wall shorter, a gap narrower or a roof step smaller than the wall cell.
TEST(Domain, FeaturesBelowTheWallCellAreWarnings502) {
  CityModel m;
  m.buildings = {test::rect_building(1, 0, 0, 10, 10, 12), test::rect_building(2, 10, 0, 20, 10, 13),
                 test::rect_building(3, 21, 0, 31, 10, 12), test::rect_building(4, 50, 0, 51.5, 10, 12)};
  const MeshFeatures f = validate::mesh_features(m, 2.0);
  EXPECT_DOUBLE_EQ(f.shortest_wall.size, 1.5);
  EXPECT_EQ(f.shortest_wall.below, 2u);  // the two short ends of building 4
  EXPECT_DOUBLE_EQ(f.narrowest_gap.size, 1.0);  // between 2 and 3
  EXPECT_DOUBLE_EQ(f.smallest_step.size, 1.0);  // 12 m next to 13 m
  Params p;
  p.building_cell_size = 2;
  p.cell_size = 8;
  Report report;
  StageRecord record;
  DomainStage(p, true).run(m, report, record);
  std::size_t warnings = 0;
  for (const Finding& w : report.findings) warnings += w.code == Code::mesh_feature_below_cell;
  EXPECT_EQ(warnings, 3u);
  ASSERT_TRUE(m.domain);
  EXPECT_EQ(record.counts.at("shortest_wall"), 1.5);
}

TEST(Domain, WindDirectionOutsideZeroTo360IsAUsageError) {
  Params p;
  const ParamSpec& spec = *find_param("wind-direction");
  EXPECT_THROW(set_param(p, spec, "360"), ParamError);
  EXPECT_THROW(set_param(p, spec, "-1"), ParamError);
  EXPECT_NO_THROW(set_param(p, spec, "359.5"));
  EXPECT_THROW(set_param(p, *find_param("domain-size"), "5,5,15"), ParamError);
  EXPECT_THROW(set_param(p, *find_param("region-center"), "12"), ParamError);
}

TEST(Domain, BuildingCellSizeSizesTheSimplification) {
  Params p;
  p.building_cell_size = 4;
  size_to_mesh(p, {"snap-tolerance"});
  EXPECT_EQ(p.feature_size, 8);
  EXPECT_EQ(p.cluster_gap, 8);
  EXPECT_EQ(p.jog_tolerance, 4);
  EXPECT_EQ(p.snap_tolerance, 1.5);  // given by the user: left as it is
  Params q;
  size_to_mesh(q, {});
  EXPECT_EQ(q.feature_size, 5);  // without a wall cell size, nothing changes
}

}  // namespace
}  // namespace citymorph::cfd

namespace citymorph::cfd {
namespace {

// --domain: an explicit box (here in a frame where input and local coordinates are the same), its extent in the
// wind frame; not enlarged for the blockage; one that leaves a building out is refused.
TEST(Domain, AnExplicitBoxIsKeptAsGiven) {
  const ToLocal same = [](const Frame&, double x, double y) { return Point(x, y); };
  Params p;
  p.domain = "-100,-80,300,90";
  const Domain d = size_domain(cube_model(), p, same);
  EXPECT_DOUBLE_EQ(d.x0, -100);
  EXPECT_DOUBLE_EQ(d.x1, 300);
  EXPECT_DOUBLE_EQ(d.y0, -80);
  EXPECT_DOUBLE_EQ(d.y1, 90);
  EXPECT_DOUBLE_EQ(d.z1, 60);  // the top: --domain-size's 6 x H_max
  EXPECT_NE(d.rules[0].second.find("--domain"), std::string::npos);
  p.domain = "-100,-80,5,90";  // the cube reaches x = 10
  EXPECT_THROW(size_domain(cube_model(), p, same), ParamError);
}

}  // namespace
}  // namespace citymorph::cfd
