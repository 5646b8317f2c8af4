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

}  // namespace
}  // namespace citymorph::solids
