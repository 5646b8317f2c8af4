// Opening the vertical edge contacts of a group that cannot be one manifold solid: the group then plans as one
// solid, and the fluid around it is one closed manifold shell of the right volume.
#include "io/cfd/open_contacts.h"

#include <gtest/gtest.h>

#include "core/geometry_stats.h"
#include "core/solids/extrude.h"
#include "io/cfd/domain_stage.h"
#include "io/cfd/fluid.h"
#include "tests/support/test_support.h"

using namespace citymorph::solids;

namespace citymorph::cfd {
namespace {

constexpr auto& rect = test::rect_building;

double volume_of(const CityModel& m) {
  double v = 0;
  for (const Building& b : m.buildings) v += footprint_area(b.footprint) * b.height;
  return v;
}

// The 2 x 2 block of the 405 test: 20 m buildings 1 and 3 on one diagonal, 10 m ones on the other. Above 10 m, 1
// and 3 meet only along the vertical edge at (10, 10). Building 3 (the tie's higher id) loses its corner there:
// a 1.5 m triangle lowered to 10 m, so that above 10 m the two are 1.06 m apart.
TEST(OpenContacts, TheDiagonalBlockOpensAtTheCornerAndBecomesOneSolid) {
  CityModel m;
  m.buildings = {rect(1, 0, 0, 10, 10, 20), rect(2, 10, 0, 20, 10, 10), rect(3, 10, 10, 20, 20, 20),
                 rect(4, 0, 10, 10, 20, 10)};
  const std::vector<SolidUnit> plan = plan_solids(m, true);
  ASSERT_EQ(plan.size(), 1u);
  ASSERT_FALSE(plan[0].grouped);  // the 405 case
  const OpenedModel result = open_edge_contacts(m, plan, 1.5);
  const CityModel& o = result.model;
  const std::vector<OpenedContact>& opened = result.contacts;
  ASSERT_EQ(opened.size(), 1u);
  EXPECT_EQ(opened[0].building, 3);
  EXPECT_EQ(opened[0].others, std::vector<int>{1});
  EXPECT_EQ(opened[0].where, Point(10, 10));
  EXPECT_EQ(opened[0].from, 10);
  EXPECT_EQ(opened[0].to, 20);
  EXPECT_EQ(opened[0].width, 1.5);
  ASSERT_EQ(o.buildings.size(), 5u);
  EXPECT_EQ(o.buildings[4].id, 5);
  EXPECT_EQ(o.buildings[4].height, 10);
  EXPECT_DOUBLE_EQ(footprint_area(o.buildings[4].footprint), 1.5 * 1.5 / 2);
  EXPECT_EQ(o.buildings[2].footprint.outer_boundary().size(), 5u);  // the square less its corner
  EXPECT_EQ(o.buildings[1].footprint.outer_boundary().size(), 5u);  // a vertex where the cut meets its wall
  EXPECT_EQ(o.buildings[3].footprint.outer_boundary().size(), 5u);
  EXPECT_DOUBLE_EQ(volume_of(o), volume_of(m) - 1.5 * 1.5 / 2 * 10);
  const std::vector<SolidUnit> after = plan_solids(o, true);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_TRUE(after[0].grouped);
  ASSERT_EQ(result.plan.size(), 1u);  // the plan it returns is that one
  EXPECT_EQ(result.plan[0].buildings, after[0].buildings);
  EXPECT_TRUE(result.plan[0].grouped);

  Params p;
  Domain d = size_domain(o, p);
  const FluidSolid f = fluid_solid(o, after, d);
  EXPECT_FALSE(solid_problem(f.solid)) << *solid_problem(f.solid);
  EXPECT_DOUBLE_EQ(f.buildings_volume, volume_of(o));
}

// A group that plans as one solid has nothing to open.
TEST(OpenContacts, AGroupThatIsOneSolidIsLeftAsItIs) {
  CityModel m;
  m.buildings = {rect(1, 0, 0, 10, 10, 20), rect(2, 10, 0, 20, 10, 10)};
  const OpenedModel o = open_edge_contacts(m, plan_solids(m, true), 1.5);
  EXPECT_TRUE(o.contacts.empty());
  EXPECT_EQ(o.model.buildings.size(), 2u);
}

}  // namespace
}  // namespace citymorph::cfd
