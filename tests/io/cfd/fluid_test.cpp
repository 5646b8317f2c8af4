// The fluid solid: the domain less the buildings, built from the partition: one closed 2-manifold shell, its volume
// the domain's less the buildings', a step face where roofs differ and none where walls touch, each face named.
#include "io/cfd/fluid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/solids/solids_stage.h"
#include "io/cfd/domain_stage.h"
#include "tests/support/test_support.h"

using namespace citymorph::solids;

namespace citymorph::cfd {
namespace {

constexpr auto& rect = test::rect_building;

// The volume a closed shell encloses (divergence theorem over its faces, each fanned from its first vertex).
double enclosed_volume(const Solid& s) {
  double v = 0;
  for (const PlanarFace& f : s.faces)
    for (const auto& loop : f.loops)
      for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
        const auto &a = s.vertices[loop[0]], &b = s.vertices[loop[i]], &c = s.vertices[loop[i + 1]];
        v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
              a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
      }
  return v;
}

// The model's fluid for a westerly wind, the groups planned as the solids stage plans them.
FluidSolid fluid_of(CityModel& m, double wind = 270) {
  Params p;
  p.wind_direction = wind;
  Report report;
  StageRecord record;
  SolidsStage(true).run(m, report, record);
  Domain d = size_domain(m, p);
  d.mesh = size_mesh(d, m, p);
  return fluid_solid(m, m.solids, d);
}

std::map<std::string, int> faces_by_name(const Solid& s) {
  std::map<std::string, int> n;
  for (const PlanarFace& f : s.faces) ++n[f.name];
  return n;
}

// A 10 m and a 25 m building side by side: one face steps from the low roof up to the tall one; where their walls
// touch below 10 m, no face.
TEST(Fluid, TwoBuildingsOfTwoHeightsGiveOneStepFaceAndNoSharedWall) {
  CityModel m;
  m.buildings = {rect(1, 0, 0, 10, 10, 10), rect(2, 10, 0, 20, 10, 25)};
  const FluidSolid f = fluid_of(m);
  EXPECT_FALSE(solid_problem(f.solid)) << *solid_problem(f.solid);
  const auto names = faces_by_name(f.solid);
  EXPECT_EQ(names.at("inlet"), 1);
  EXPECT_EQ(names.at("outlet"), 1);
  EXPECT_EQ(names.at("sides"), 2);
  EXPECT_EQ(names.at("top"), 1);
  EXPECT_EQ(names.at("ground"), 1);
  // The group: two roofs, the step, and the outer walls (3 of the low building, 3 of the tall one).
  EXPECT_EQ(names.at("group_1"), 2 + 1 + 6);
  std::size_t steps = 0, at_the_shared_wall = 0;
  for (const PlanarFace& face : f.solid.faces) {
    if (face.name != "group_1" || face.normal[2] != 0) continue;
    bool on_x10 = true, below_10 = true;
    for (std::size_t v : face.loops[0]) {
      on_x10 = on_x10 && f.solid.vertices[v][0] == 10;
      below_10 = below_10 && f.solid.vertices[v][2] <= 10;
    }
    if (on_x10) ++(below_10 ? at_the_shared_wall : steps);
  }
  EXPECT_EQ(steps, 1u);
  EXPECT_EQ(at_the_shared_wall, 0u);
  EXPECT_NEAR(f.buildings_volume, 100 * 10 + 100 * 25, 1e-9);
  EXPECT_NEAR(enclosed_volume(f.solid), f.fluid_volume(), 1e-6 * f.fluid_volume());
}

// A courtyard's ground is a face of its own; a building standing in the courtyard is a hole in it.
TEST(Fluid, ACourtyardHasItsOwnGroundWithTheBuildingInItAsAHole) {
  Ring outer, court;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {40.0, 0.0}, {40.0, 40.0}, {0.0, 40.0}}) outer.push_back(Point(x, y));
  for (auto [x, y] : {std::pair{10.0, 10.0}, {10.0, 30.0}, {30.0, 30.0}, {30.0, 10.0}}) court.push_back(Point(x, y));
  CityModel m;
  m.buildings = {Building{1, {}, Footprint(outer, &court, &court + 1), 12}, rect(2, 15, 15, 20, 20, 6)};
  const FluidSolid f = fluid_of(m);
  EXPECT_FALSE(solid_problem(f.solid)) << *solid_problem(f.solid);
  std::vector<std::size_t> ground_loops;
  for (const PlanarFace& face : f.solid.faces)
    if (face.name == "ground") ground_loops.push_back(face.loops.size());
  std::sort(ground_loops.begin(), ground_loops.end());
  EXPECT_EQ(ground_loops, (std::vector<std::size_t>{2, 2}));  // the domain less the block; the court less the shed
  EXPECT_NEAR(enclosed_volume(f.solid), f.fluid_volume(), 1e-6 * f.fluid_volume());
}

// Turned to the wind: the domain is aligned with the flow, the solid closed and its volume right.
TEST(Fluid, AnObliqueWindKeepsTheSolidClosed) {
  CityModel m;
  m.buildings = {rect(1, 0, 0, 10, 10, 10), rect(2, 10, 0, 20, 10, 25), rect(3, 40, 5, 52, 17, 14)};
  const FluidSolid f = fluid_of(m, 33);
  EXPECT_FALSE(solid_problem(f.solid)) << *solid_problem(f.solid);
  EXPECT_NEAR(enclosed_volume(f.solid), f.fluid_volume(), 1e-6 * f.fluid_volume());
  for (const PlanarFace& face : f.solid.faces) {
    if (face.name != "inlet") continue;
    for (std::size_t v : face.loops[0]) EXPECT_NEAR(f.solid.vertices[v][0], f.solid.vertices[face.loops[0][0]][0], 1e-9);
  }
}

}  // namespace
}  // namespace citymorph::cfd
