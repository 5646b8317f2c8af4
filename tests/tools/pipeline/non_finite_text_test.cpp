#include "tools/pipeline/non_finite_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "tests/support/test_support.h"

namespace citymorph {
namespace {

std::optional<std::string> scan(const std::string& text) {
  const auto file = test::scratch_dir() / "out.txt";
  std::ofstream(file, std::ios::binary) << text;
  return non_finite_word(file);
}

TEST(NonFiniteText, FindsTheWholeWordsInfInfinityAndNanInAnyCase) {
  EXPECT_EQ(scan("1.0, 2.0\n3.0, inf\n"), "line 2: 3.0, inf");
  EXPECT_EQ(scan("x = -Infinity;"), "line 1: x = -Infinity;");
  EXPECT_EQ(scan("a\nb\n(NaN)\r\nc"), "line 3: (NaN)\r");
  EXPECT_EQ(scan("#12=CARTESIAN_POINT('',(1.,nan,0.));\n"), "line 1: #12=CARTESIAN_POINT('',(1.,nan,0.));");
  EXPECT_EQ(scan("+INF"), "line 1: +INF");
}

TEST(NonFiniteText, WordsThatOnlyHoldThoseLettersAreNone) {
  EXPECT_EQ(scan(""), std::nullopt);
  EXPECT_EQ(scan("INFO info nano banana inform infinityx _nan nan_ 2nan inf1 INFINIT naan\n"), std::nullopt);
  EXPECT_EQ(scan("CARTESIAN_POINT('INFINITE',(1.E+10,2.5E-3))\n"), std::nullopt);
}

// Words that straddle the 1 MiB blocks the file is read in are judged whole: an `inf` right at the end of a
// block, a `nan` just after it, and an `infinite` whose `inf` ends a block (not a hit).
TEST(NonFiniteText, AWordAcrossTwoBlocksIsJudgedWhole) {
  const std::size_t block = 1 << 20;
  for (std::size_t before : {block - 3, block - 2, block - 9, block, block + 1, 2 * block - 5}) {
    SCOPED_TRACE("word at byte " + std::to_string(before));
    std::string text(before, ' ');
    for (std::size_t i = 80; i < before; i += 81) text[i] = '\n';
    const std::size_t lines = std::count(text.begin(), text.end(), '\n');
    EXPECT_EQ(scan(text + "infinite 1.0\n"), std::nullopt);
    const auto hit = scan(text + "inf 1.0\n");
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->rfind("line " + std::to_string(lines + 1) + ":", 0), 0u) << *hit;
    const auto nan = scan(text + "x nan");
    ASSERT_TRUE(nan.has_value());
    EXPECT_EQ(nan->rfind("line " + std::to_string(lines + 1) + ":", 0), 0u) << *nan;
  }
}

}  // namespace
}  // namespace citymorph
