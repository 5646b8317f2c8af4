// The finding codes: one table, each code once, its level in its number.
#include "core/finding_codes.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace citymorph {
namespace {

TEST(FindingCodes, AreUniqueAndGrouped) {
  for (const CodeInfo& a : all_codes()) {
    const int n = static_cast<int>(a.code);
    EXPECT_TRUE((n >= 100 && n < 700) || (n >= 900 && n < 1000)) << n;  // 1xx-5xx levels, 6xx fallbacks, 9xx input
    for (const CodeInfo& b : all_codes())
      if (&a != &b) {
        EXPECT_NE(a.code, b.code);
        EXPECT_NE(a.name, b.name);
      }
  }
}

TEST(FindingCodes, EachHasADescriptionAndIsFoundByItsCode) {
  for (const CodeInfo& c : all_codes()) {
    EXPECT_FALSE(c.description.empty()) << c.name;
    EXPECT_EQ(&code_info(c.code), &c) << c.name;
  }
  EXPECT_THROW(code_info(static_cast<Code>(999)), std::logic_error);
}

TEST(FindingCodes, TheNameSaysTheLevelTheNumberGives) {
  // 1xx ring, 2xx polygon, 3xx partition, 4xx solid, 9xx input.
  const std::pair<int, const char*> levels[] = {{1, "ring_"}, {2, "polygon_"}, {3, "partition_"}, {4, "solid_"},
                                                {9, "input_"}};
  for (const CodeInfo& c : all_codes())
    for (auto [level, prefix] : levels) {
      if (static_cast<int>(c.code) / 100 != level) continue;
      EXPECT_EQ(std::string(c.name).rfind(prefix, 0), 0u) << static_cast<int>(c.code) << " " << c.name;
    }
}

TEST(FindingCodes, SeveritiesHaveNames) {
  EXPECT_EQ(severity_name(Severity::error), "error");
  EXPECT_EQ(severity_name(Severity::warning), "warning");
  EXPECT_EQ(severity_name(Severity::info), "info");
  EXPECT_EQ(code_info(Code::solid_group_split).severity, Severity::warning);
  EXPECT_EQ(code_info(Code::partition_overlap).severity, Severity::error);
}

}  // namespace
}  // namespace citymorph
