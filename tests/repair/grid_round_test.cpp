// Rounding to the 1 mm output grid: every vertex on the grid, no new T-joint, sliver or crossing.
#include "repair/grid_round.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/geometry_stats.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"
#include "tests/repair/repair_fixtures.h"
#include "tests/support/test_support.h"
#include "tools/check/geos_oracle.h"

using namespace citymorph::validate;

namespace citymorph::repair {
namespace {

using test::Fixture;
using test::polygon;
using test::rect;

bool on_grid(double v) {
  const double units = v / kGrid;
  return std::nearbyint(units) / 1000 == v;  // the double nearest to a whole number of millimetres
}

std::vector<Finding> partition_errors(const CityModel& m) {
  std::vector<Finding> out;
  for (Finding& f : validate_partition(m, 1.5))
    if (f.severity == Severity::error) out.push_back(std::move(f));
  return out;
}

TEST(GridRound, EveryVertexLandsOnTheMillimetreGrid) {
  Fixture f;
  f.add(polygon({Point(0.12345, 0.00049), Point(10.0006, 0.3), Point(9.99951, 10.12), Point(-0.0004, 9.8765)}), 10);
  round_to_grid(f.model.buildings);
  for (const Point& p : f.model.buildings[0].footprint.outer_boundary()) {
    EXPECT_TRUE(on_grid(p.x())) << p.x();
    EXPECT_TRUE(on_grid(p.y())) << p.y();
  }
  EXPECT_EQ(f.model.buildings[0].footprint.outer_boundary()[0], Point(0.123, 0.0));
  EXPECT_EQ(f.model.buildings[0].footprint.outer_boundary()[1], Point(10.001, 0.3));
  // Rounding again changes nothing.
  const Footprint once = f.model.buildings[0].footprint;
  const GridCounts again = round_to_grid(f.model.buildings);
  EXPECT_EQ(again.vertices_moved, 0u);
  EXPECT_TRUE(f.model.buildings[0].footprint == once);
}

TEST(GridRound, AVertexWithinAMillimetreOfAWallIsInsertedIntoIt) {
  Fixture f;
  f.add(rect(0, 0, 10, 10), 10);
  f.add(rect(10.0004, 2, 20, 5), 20);  // 0.4 mm from the first one's wall
  const GridCounts n = round_to_grid(f.model.buildings);
  EXPECT_EQ(n.vertices_inserted, 2u);
  EXPECT_EQ(f.model.buildings[0].footprint.outer_boundary().size(), 6u);
  EXPECT_TRUE(partition_errors(f.model).empty());
  const PairContact c = pair_contact(f.model.buildings[0].footprint, f.model.buildings[1].footprint, 1.5);
  EXPECT_DOUBLE_EQ(c.shared_length, 3.0);
}

TEST(GridRound, AHairlineOverlapVanishes) {
  Fixture f;
  // The first pokes 0.4 mm into the second's wall over 10 m: an overlap of 0.002 m2.
  f.add(polygon({Point(0, 0), Point(10, 0), Point(10.0004, 5), Point(10, 10), Point(0, 10)}), 10);
  f.add(rect(10, 0, 20, 10), 20);
  ASSERT_FALSE(partition_errors(f.model).empty());
  round_to_grid(f.model.buildings);
  for (const Finding& e : partition_errors(f.model)) ADD_FAILURE() << e.message;
  EXPECT_NEAR(footprint_area(f.model.buildings[0].footprint), 100.0, 1e-9);
}

TEST(GridRound, AFootprintNarrowerThanTheGridCollapses) {
  Fixture f;
  f.add(rect(0, 0, 10, 0.0004), 10);
  const GridCounts n = round_to_grid(f.model.buildings);
  EXPECT_EQ(n.rings_collapsed, 1u);
  EXPECT_TRUE(f.model.buildings[0].footprint.outer_boundary().is_empty());
}

// Two rows of rectangles sharing walls, turned by a random angle and moved off the grid. The lower row's roof
// corners sit up to 20 micrometres above or below the upper row's floor line (what noding leaves after rounding its
// constructions to doubles, and more), and the upper row's rings hold only some of them: before rounding there are
// T-joints. Rounded, the block is a valid, conforming partition (project validator and GEOS); rounding each vertex
// alone would leave the corners up to a millimetre off the walls. Replayable from the printed seed.
TEST(GridRound, RandomTurnedTerracesBecomeAConformingPartition) {
  const unsigned seed = citymorph::test::random_seed();
  SCOPED_TRACE("seed " + std::to_string(seed) + " (replay: CITYMORPH_SEED=" + std::to_string(seed) + ")");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> width(3, 12), angle(0, 2 * M_PI), shift(-500, 500), misfit(-2e-5, 2e-5);
  std::bernoulli_distribution held(0.5);
  int wrong_before = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double a = angle(rng), dx = shift(rng), dy = shift(rng);
    auto turned = [&](double x, double y) {
      return Point(dx + x * std::cos(a) - y * std::sin(a), dy + x * std::sin(a) + y * std::cos(a));
    };
    // x of the walls of each row, from 0 to 60; the upper row's at least 5 cm from the lower row's (nearer, the
    // corners of the two rows would be a near corner contact, which is the snapping's to resolve).
    std::vector<std::vector<double>> walls(2);
    for (auto& row : walls) {
      for (double x = 0; x < 60; x += width(rng)) {
        bool clear = row.empty() || &row == &walls[0];
        for (double w : walls[0]) clear = clear && std::abs(x - w) >= 0.05;
        if (clear) row.push_back(x);
      }
      row.push_back(60);
    }
    std::vector<double> roof(walls[0].size());  // y of the lower row's roof corners
    for (double& y : roof) y = 10 + misfit(rng);
    Fixture f;
    for (std::size_t i = 0; i + 1 < walls[0].size(); ++i) {  // lower row, its roof through the upper walls
      const double x0 = walls[0][i], x1 = walls[0][i + 1];
      Ring r;
      for (const Point& p : {turned(x0, 0), turned(x1, 0), turned(x1, roof[i + 1])}) r.push_back(p);
      for (auto x = walls[1].rbegin(); x != walls[1].rend(); ++x)
        if (*x > x0 && *x < x1) r.push_back(turned(*x, 10));
      r.push_back(turned(x0, roof[i]));
      f.add(Footprint(r), 10);
    }
    for (std::size_t i = 0; i + 1 < walls[1].size(); ++i) {  // upper row, holding some of the lower corners
      const double x0 = walls[1][i], x1 = walls[1][i + 1];
      Ring r;
      r.push_back(turned(x0, 10));
      for (std::size_t k = 0; k < walls[0].size(); ++k)
        if (walls[0][k] > x0 && walls[0][k] < x1 && held(rng)) r.push_back(turned(walls[0][k], roof[k]));
      for (const Point& p : {turned(x1, 10), turned(x1, 20), turned(x0, 20)}) r.push_back(p);
      f.add(Footprint(r), 11);
    }
    wrong_before += !partition_errors(f.model).empty();
    round_to_grid(f.model.buildings);
    for (const Building& b : f.model.buildings) {
      EXPECT_TRUE(is_valid(validate_footprint(b.footprint))) << "building " << b.id;
      for (const Point& p : b.footprint.outer_boundary()) EXPECT_TRUE(on_grid(p.x()) && on_grid(p.y()));
    }
    for (const Finding& e : partition_errors(f.model)) ADD_FAILURE() << e.message;
    const check::OracleCounts g = check::geos_check(f.model, 1.5);
    EXPECT_EQ(g.invalid + g.overlaps + g.corner_contacts + g.narrow_gaps, 0u);
  }
  std::printf("%d of %d blocks had partition errors before rounding\n", wrong_before, trials);
  EXPECT_GT(wrong_before, trials / 2);
}

}  // namespace
}  // namespace citymorph::repair
