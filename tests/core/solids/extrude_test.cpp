#include "core/solids/extrude.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "core/geometry_stats.h"
#include "tests/support/test_support.h"

namespace citymorph::solids {
namespace {

constexpr auto& rect = test::rect_building;

Building box(int id, double x0, double x1, double height) { return rect(id, x0, 0, x1, 10, height); }

std::set<std::array<double, 3>> face_points(const Solid& s, const PlanarFace& f) {
  std::set<std::array<double, 3>> pts;
  for (std::size_t v : f.loops[0]) pts.insert(s.vertices[v]);
  return pts;
}

TEST(Extrude, PrismHasBottomTopAndOneWallPerEdge) {
  const Solid s = extrude(box(1, 0, 10, 12));
  EXPECT_EQ(s.name, "building_1");
  EXPECT_EQ(s.faces.size(), 6u);
  EXPECT_EQ(s.vertices.size(), 8u);
  EXPECT_EQ(solid_edges(s).size(), 12u);  // closed: V - E + F = 8 - 12 + 6 = 2
}

// Each directed edge once and its reverse once (a closed, consistently oriented shell).
bool closed(const Solid& s) {
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const PlanarFace& f : s.faces)
    for (const auto& loop : f.loops)
      for (std::size_t i = 0; i < loop.size(); ++i) ++uses[{loop[i], loop[(i + 1) % loop.size()]}];
  for (const auto& [e, n] : uses) {
    auto back = uses.find({e.second, e.first});
    if (n != 1 || back == uses.end() || back->second != 1) return false;
  }
  return true;
}

// Vertices of `a` that lie on a face of `b` (inside it or on its boundary) without being a vertex of that face:
// where an edge of one solid ends in the interior of a face (or an edge) of the other.
int vertices_inside_faces(const Solid& a, const Solid& b) {
  int bad = 0;
  for (const PlanarFace& f : b.faces) {
    const int drop = std::abs(f.normal[2]) > 0.5 ? 2 : std::abs(f.normal[0]) > 0.5 ? 0 : 1;  // project along it
    const int u = drop == 0 ? 1 : 0, v = drop == 2 ? 1 : 2;
    const auto& origin = b.vertices[f.loops[0][0]];
    Ring outline;
    std::set<std::array<double, 3>> corners;
    for (std::size_t i : f.loops[0]) {
      outline.push_back(Point(b.vertices[i][u], b.vertices[i][v]));
      corners.insert(b.vertices[i]);
    }
    for (const auto& p : a.vertices) {
      const double off_plane = (p[0] - origin[0]) * f.normal[0] + (p[1] - origin[1]) * f.normal[1] +
                               (p[2] - origin[2]) * f.normal[2];
      if (std::abs(off_plane) > 1e-9 || corners.count(p)) continue;
      bad += outline.bounded_side(Point(p[u], p[v])) != CGAL::ON_UNBOUNDED_SIDE;
    }
  }
  return bad;
}

TEST(Extrude, ConformingWallsMeetFaceToFace) {
  CityModel m;
  m.buildings = {box(1, 0, 10, 10), box(2, 10, 20, 25)};  // they share the wall x = 10
  const WallSplits splits(m);
  const Solid low = extrude(m.buildings[0], &splits), high = extrude(m.buildings[1], &splits);
  EXPECT_EQ(low.faces.size(), 6u);
  ASSERT_EQ(high.faces.size(), 7u);  // the shared wall split at 10 m
  // The low building's wall on x = 10 is exactly one face of the tall one.
  std::set<std::array<double, 3>> shared{{10, 0, 0}, {10, 10, 0}, {10, 10, 10}, {10, 0, 10}};
  int in_low = 0, in_high = 0;
  for (const PlanarFace& f : low.faces) in_low += face_points(low, f) == shared;
  for (const PlanarFace& f : high.faces) in_high += face_points(high, f) == shared;
  EXPECT_EQ(in_low, 1);
  EXPECT_EQ(in_high, 1);
  // Every edge of the tall solid is used by exactly two of its faces: still a closed shell.
  EXPECT_TRUE(closed(high));
  // No edge of one ends inside a face of the other.
  EXPECT_EQ(vertices_inside_faces(low, high), 0);
  EXPECT_EQ(vertices_inside_faces(high, low), 0);
  // Plain walls: one face per wall, and the low building's two roof corners then lie on the tall one's shared
  // wall and on the side wall's edge, corners of neither.
  const Solid plain = extrude(m.buildings[1]);
  EXPECT_EQ(plain.faces.size(), 6u);
  EXPECT_EQ(vertices_inside_faces(low, plain), 4);
}

// Two buildings meeting at two corners with a sliver of gap between (no wall in common): the taller one's
// vertical edges there still get a vertex at the lower one's top, so the lower roof's corners are corners of it.
TEST(Extrude, AVertexSharedWithoutAWallSplitsTheTallerColumn) {
  CityModel m;
  m.buildings = {box(1, 0, 10, 10), box(2, 10, 20, 25)};
  Ring bent;  // the tall one's side bulges 5 cm away from the shared line, between the shared corners
  for (auto [x, y] : {std::pair{10.0, 0.0}, {20.0, 0.0}, {20.0, 10.0}, {10.0, 10.0}, {10.05, 5.0}}) bent.push_back(Point(x, y));
  m.buildings[1].footprint = Footprint(bent);
  const WallSplits splits(m);
  const Solid low = extrude(m.buildings[0], &splits), high = extrude(m.buildings[1], &splits);
  EXPECT_TRUE(closed(high));
  EXPECT_EQ(vertices_inside_faces(low, high), 0);
  // Unsplit: the two roof corners, each on the two faces of a vertical edge.
  EXPECT_EQ(vertices_inside_faces(low, extrude(m.buildings[1])), 4);
}

// --solids group.


// Volume by the divergence theorem: each face's area vector (Newell, holes included) against one of its points;
// also checks that each face's loops give the area vector its normal says.
double volume(const Solid& s) {
  double v = 0;
  for (const PlanarFace& f : s.faces) {
    std::array<double, 3> area{0, 0, 0};
    for (const auto& loop : f.loops)
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const auto &a = s.vertices[loop[i]], &b = s.vertices[loop[(i + 1) % loop.size()]];
        area[0] += (a[1] - b[1]) * (a[2] + b[2]) / 2;
        area[1] += (a[2] - b[2]) * (a[0] + b[0]) / 2;
        area[2] += (a[0] - b[0]) * (a[1] + b[1]) / 2;
      }
    const double norm = std::hypot(area[0], area[1], area[2]);
    EXPECT_GT(area[0] * f.normal[0] + area[1] * f.normal[1] + area[2] * f.normal[2], 0.999 * norm) << s.name;
    const auto& p = s.vertices[f.loops[0][0]];
    v += (p[0] * area[0] + p[1] * area[1] + p[2] * area[2]) / 3;
  }
  return v;
}

double prisms_volume(const CityModel& m, const std::vector<std::size_t>& members) {
  double v = 0;
  for (std::size_t i : members) v += footprint_area(m.buildings[i].footprint) * m.buildings[i].height;
  return v;
}

TEST(ExtrudeGroup, TwoHeightsSharingAWallAreOneSolidWithOneStep) {
  CityModel m;
  m.buildings = {box(1, 0, 10, 10), box(2, 10, 20, 25), box(3, 30, 40, 8)};  // 3 stands apart
  const auto groups = wall_groups(m);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0], (std::vector<std::size_t>{0, 1}));
  const Solid s = extrude_group(m, groups[0]);
  EXPECT_EQ(s.name, "group_1");
  EXPECT_TRUE(s.group);
  EXPECT_FALSE(solid_problem(s).has_value()) << *solid_problem(s);
  EXPECT_TRUE(closed(s));
  // One floor, two roofs, three outer walls each, and the step from 10 m to 25 m: no wall inside below 10 m.
  EXPECT_EQ(s.faces.size(), 1u + 2u + 6u + 1u);
  const std::set<std::array<double, 3>> step{{10, 0, 10}, {10, 10, 10}, {10, 10, 25}, {10, 0, 25}};
  int steps = 0;
  for (const PlanarFace& f : s.faces) {
    steps += face_points(s, f) == step;
    for (std::size_t v : f.loops[0]) EXPECT_FALSE(s.vertices[v][0] == 10 && s.vertices[v][2] == 5);
  }
  EXPECT_EQ(steps, 1);
  EXPECT_NEAR(volume(s), 100 * 10 + 100 * 25, 1e-9);
  // Equal heights: one roof over both, no wall between them.
  m.buildings[1].height = 10;
  const Solid flat = extrude_group(m, groups[0]);
  EXPECT_EQ(flat.faces.size(), 1u + 1u + 6u);
  EXPECT_NEAR(volume(flat), 2000, 1e-9);
}

TEST(ExtrudeGroup, CourtyardIsAHoleInTheFloorAndTheRoofs) {
  CityModel m;  // four wings around a 10 x 10 courtyard
  m.buildings = {rect(1, 0, 0, 30, 10, 10), rect(2, 20, 10, 30, 20, 12), rect(3, 0, 20, 30, 30, 14),
                 rect(4, 0, 10, 10, 20, 16)};
  // Conforming: the long wings carry the vertices where the short ones meet them.
  m.buildings[0].footprint = Footprint([] {
    Ring r;
    for (auto [x, y] : {std::pair{0.0, 0.0}, {30.0, 0.0}, {30.0, 10.0}, {20.0, 10.0}, {10.0, 10.0}, {0.0, 10.0}})
      r.push_back(Point(x, y));
    return r;
  }());
  m.buildings[2].footprint = Footprint([] {
    Ring r;
    for (auto [x, y] : {std::pair{0.0, 20.0}, {10.0, 20.0}, {20.0, 20.0}, {30.0, 20.0}, {30.0, 30.0}, {0.0, 30.0}})
      r.push_back(Point(x, y));
    return r;
  }());
  const auto plan = plan_solids(m, true);
  ASSERT_EQ(plan.size(), 1u);
  ASSERT_TRUE(plan[0].grouped);
  const Solid s = extrude_group(m, plan[0].buildings);
  EXPECT_TRUE(closed(s));
  ASSERT_EQ(s.faces[0].normal[2], -1);
  EXPECT_EQ(s.faces[0].loops.size(), 2u);  // the floor: the outline and the courtyard
  EXPECT_NEAR(volume(s), prisms_volume(m, plan[0].buildings), 1e-9);
}

TEST(ExtrudeGroup, TallerBuildingsMeetingOnlyAtAnEdgeAreWrittenPerBuilding) {
  CityModel m;  // a 2 x 2 block, the tall ones on one diagonal: above 10 m they touch along one vertical edge
  m.buildings = {rect(1, 0, 0, 10, 10, 20), rect(2, 10, 0, 20, 10, 10), rect(3, 10, 10, 20, 20, 20),
                 rect(4, 0, 10, 10, 20, 10)};
  std::vector<SplitGroup> split;
  const auto plan = plan_solids(m, true, &split);
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_FALSE(plan[0].grouped);
  ASSERT_EQ(split.size(), 1u);
  EXPECT_EQ(split[0].buildings.size(), 4u);
  EXPECT_NE(split[0].problem.find("(10, 10, 10)"), std::string::npos) << split[0].problem;
  // The other diagonal lower: the block is one solid again (the 10 m level pinches, the 20 m one does not).
  m.buildings[1].height = 20;
  EXPECT_TRUE(plan_solids(m, true)[0].grouped);
}

// Random heights on grids of touching rectangles (with random cells left empty): every solid of the plan is
// closed and holds exactly its buildings' prisms; a group is written per building only for a reason.
TEST(ExtrudeGroup, RandomBlocksGiveClosedSolidsOfTheRightVolume) {
  const unsigned seed = test::random_seed();
  std::mt19937 rng(seed);
  std::size_t grouped = 0, per_building = 0;
  for (int round = 0; round < 50; ++round) {
    CityModel m;
    const int n = 2 + static_cast<int>(rng() % 5);
    int id = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (rng() % 5 != 0) m.buildings.push_back(rect(++id, 10 * i, 10 * j, 10 * i + 10, 10 * j + 10, 5 + rng() % 4 * 5));
    if (m.buildings.empty()) continue;
    std::vector<SplitGroup> split;
    const auto plan = plan_solids(m, true, &split);
    std::size_t buildings = 0;
    for (const SolidUnit& unit : plan) {
      buildings += unit.buildings.size();
      if (unit.buildings.size() > 1) ++(unit.grouped ? grouped : per_building);
      if (!unit.grouped) continue;
      const Solid s = extrude_group(m, unit.buildings);
      EXPECT_TRUE(closed(s)) << "seed " << seed << " round " << round << " " << s.name;
      EXPECT_NEAR(volume(s), prisms_volume(m, unit.buildings), 1e-6) << "seed " << seed << " " << s.name;
    }
    EXPECT_EQ(buildings, m.buildings.size());
    for (const SplitGroup& g : split) EXPECT_FALSE(g.problem.empty());
  }
  std::printf("groups: %zu one solid, %zu per building\n", grouped, per_building);
  EXPECT_GT(grouped, 0u);
}

}  // namespace
}  // namespace citymorph::solids
