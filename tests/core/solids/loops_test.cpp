// Chaining directed edges into loops: closed boundaries give their loops; an open one is a problem, not a crash.
#include "core/solids/loops.h"

#include <gtest/gtest.h>

namespace citymorph::solids {
namespace {

TEST(Loops, ASquareIsOneLoopAndAnOpenChainIsAProblem) {
  const Point a(0, 0), b(1, 0), c(1, 1), d(0, 1);
  std::string problem;
  const auto loops = boundary_loops({{a, b}, {b, c}, {c, d}, {d, a}}, &problem);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 4u);
  EXPECT_TRUE(problem.empty());
  boundary_loops({{a, b}, {b, c}, {c, d}}, &problem);  // d has no way on
  EXPECT_EQ(problem, "the boundary does not close into loops");
}

TEST(Loops, TwoSquaresSharingAnEdgeAreOneFaceAndARingAroundAHoleKeepsIt) {
  const Point a(0, 0), b(1, 0), c(2, 0), d(2, 1), e(1, 1), f(0, 1);
  std::string problem;
  // [a b e f] and [b c d e]: b-e and e-b cancel.
  const auto one = union_faces({{a, b}, {b, e}, {e, f}, {f, a}, {b, c}, {c, d}, {d, e}, {e, b}}, &problem);
  EXPECT_TRUE(problem.empty()) << problem;
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(one[0].size(), 1u);
  EXPECT_EQ(one[0][0].size(), 6u);  // b and e stay on the outline
  // Four strips around a unit hole: one face with one hole.
  const Point p0(0, 0), p1(3, 0), p2(3, 3), p3(0, 3), q0(1, 1), q1(2, 1), q2(2, 2), q3(1, 2);
  const auto ring = union_faces({{p0, p1}, {p1, q1}, {q1, q0}, {q0, p0},  // south strip
                                 {p1, p2}, {p2, q2}, {q2, q1}, {q1, p1},  // east
                                 {p2, p3}, {p3, q3}, {q3, q2}, {q2, p2},  // north
                                 {p3, p0}, {p0, q0}, {q0, q3}, {q3, p3}},  // west
                                &problem);
  EXPECT_TRUE(problem.empty()) << problem;
  ASSERT_EQ(ring.size(), 1u);
  EXPECT_EQ(ring[0].size(), 2u);  // outer bound and the hole
}

}  // namespace
}  // namespace citymorph::solids
