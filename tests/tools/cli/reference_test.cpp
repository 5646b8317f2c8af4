// The reference made from the tool's own tables: every parameter, option and code in it, Markdown cells escaped.
#include "tools/cli/reference.h"

#include <gtest/gtest.h>

#include "core/finding_codes.h"
#include "core/params.h"
#include "tools/cli/command_line.h"

namespace citymorph {
namespace {

TEST(Reference, EveryParameterOptionAndCodeIsInIt) {
  const std::string md = reference_markdown();
  for (const ParamSpec& spec : param_specs())
    EXPECT_NE(md.find("| `--" + std::string(spec.name) + " "), std::string::npos) << spec.name;
  for (const GeneralOption& o : general_options()) EXPECT_NE(md.find(std::string(o.flag)), std::string::npos) << o.flag;
  for (const CodeInfo& c : all_codes()) {
    const std::string row = "| " + std::to_string(static_cast<int>(c.code)) + " | `" + std::string(c.name) + "` |";
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
}

TEST(Reference, AChoiceListIsEscapedInItsTableCell) {
  // "raster|dp|none" would end the cell at each '|'.
  const std::string md = reference_markdown();
  EXPECT_NE(md.find("`--simplify raster\\|dp\\|none`"), std::string::npos);
  EXPECT_EQ(md.find("`--simplify raster|dp|none`"), std::string::npos);
}

TEST(Reference, TheTextTableListsEveryCodeOnALine) {
  const std::string text = finding_codes_text();
  std::size_t lines = 0;
  for (char c : text) lines += c == '\n';
  EXPECT_EQ(lines, all_codes().size() + 1);  // and the heading
  EXPECT_EQ(text.rfind("code  name", 0), 0u);
}

}  // namespace
}  // namespace citymorph
