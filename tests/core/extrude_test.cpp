#include "core/extrude.h"

#include <gtest/gtest.h>

#include <set>

#include "core/geometry_stats.h"

namespace citymorph {
namespace {

Building box(int id, double x0, double x1, double height) {
  Ring r;
  for (auto [x, y] : {std::pair{x0, 0.0}, {x1, 0.0}, {x1, 10.0}, {x0, 10.0}}) r.push_back(Point(x, y));
  return Building{id, {}, Footprint(r), height};
}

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
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const PlanarFace& f : high.faces)
    for (const auto& loop : f.loops)
      for (std::size_t i = 0; i < loop.size(); ++i) ++uses[{loop[i], loop[(i + 1) % loop.size()]}];
  for (const auto& [e, n] : uses) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(uses.count({e.second, e.first}), 1u) << "open edge";
  }
  // Plain walls: one face per wall.
  EXPECT_EQ(extrude(m.buildings[1]).faces.size(), 6u);
}

}  // namespace
}  // namespace citymorph
