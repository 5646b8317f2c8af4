#include "core/number_text.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

TEST(NumberText, KeepsAtMostTheSignificantDigitsAndNoTrailingZeros) {
  EXPECT_EQ(number_text(2.5), "2.5");
  EXPECT_EQ(number_text(1.0 / 3), "0.333333");
  EXPECT_EQ(number_text(1.0 / 3, 4), "0.3333");
  EXPECT_EQ(number_text(1234.5678, 4), "1235");
  EXPECT_EQ(number_text(1e6, 4), "1e+06");
  EXPECT_EQ(number_text(0.1 + 0.2, 15), "0.3");
  EXPECT_EQ(number_text(0.1 + 0.2, 17), "0.30000000000000004");
}

TEST(NumberText, MetresCarryTheUnit) {
  EXPECT_EQ(metres_text(1.5), "1.5 m");
  EXPECT_EQ(metres_text(12.3456, 4), "12.35 m");
  EXPECT_EQ(metres_text(-0.25), "-0.25 m");
}

}  // namespace
}  // namespace citymorph
