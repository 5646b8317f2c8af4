#include "tests/support/test_support.h"

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

namespace citymorph::test {
namespace {

const ::testing::TestInfo& this_test() { return *::testing::UnitTest::GetInstance()->current_test_info(); }

TEST(ScratchDir, IsFreshAndEmpty) {
  const auto dir = scratch_dir();
  std::ofstream(dir / "left.txt") << "from before";
  const auto again = scratch_dir();
  EXPECT_EQ(again, dir);
  EXPECT_TRUE(std::filesystem::is_directory(again));
  EXPECT_TRUE(std::filesystem::is_empty(again));
}

TEST(ScratchCleaner, RemovesTheFolderOfATestThatDidNotFail) {
  const auto dir = scratch_dir();
  std::ofstream(dir / "out.txt") << "written by the test";
  ::unsetenv("CITYMORPH_KEEP_SCRATCH");
  ScratchCleaner().OnTestEnd(this_test());
  EXPECT_FALSE(std::filesystem::exists(dir));
}

class ScratchOfAParameterizedTest : public ::testing::TestWithParam<int> {};

TEST_P(ScratchOfAParameterizedTest, GoesWithTheFoldersItsNameMakes) {
  const auto dir = scratch_dir();  // .../Params/ScratchOfAParameterizedTest.GoesWith.../0
  std::ofstream(dir / "out.txt") << "written by the test";
  ASSERT_NE(dir.parent_path().parent_path(), scratch_root());
  ::unsetenv("CITYMORPH_KEEP_SCRATCH");
  ScratchCleaner().OnTestEnd(this_test());
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_FALSE(std::filesystem::exists(scratch_root() / "Params"));
}
INSTANTIATE_TEST_SUITE_P(Params, ScratchOfAParameterizedTest, ::testing::Values(0));

TEST(ScratchCleaner, KeepsItWhenAsked) {
  const auto dir = scratch_dir();
  std::ofstream(dir / "out.txt") << "written by the test";
  ::setenv("CITYMORPH_KEEP_SCRATCH", "1", 1);
  ScratchCleaner().OnTestEnd(this_test());
  ::unsetenv("CITYMORPH_KEEP_SCRATCH");
  EXPECT_TRUE(std::filesystem::exists(dir / "out.txt"));
}

}  // namespace
}  // namespace citymorph::test
