// The documentation against the tree and the tool: the generated reference is what the tool prints, and every file,
// folder and section the docs name exists.
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/support/test_support.h"
#include "tests/support/files.h"

namespace citymorph {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = CITYMORPH_SOURCE_DIR;

// The docs a reader meets: the README, the guides in docs/, how to contribute, the history.
std::vector<fs::path> doc_files() {
  std::vector<fs::path> files = {kRoot / "README.md", kRoot / "CONTRIBUTING.md", kRoot / "CHANGELOG.md"};
  for (const auto& e : fs::directory_iterator(kRoot / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A heading's anchor as GitHub makes it: lower case, spaces to '-', punctuation but '-' and '_' dropped.
std::string anchor_of(const std::string& heading) {
  std::string a;
  for (unsigned char c : heading) {
    if (std::isalnum(c) || c == '-' || c == '_') a += static_cast<char>(std::tolower(c));
    else if (c == ' ') a += '-';
  }
  return a;
}

std::set<std::string> anchors_in(const std::string& text) {
  std::set<std::string> out;
  std::istringstream lines(text);
  bool fenced = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("```", 0) == 0) fenced = !fenced;
    if (fenced || line.empty() || line[0] != '#') continue;
    const auto start = line.find_first_not_of('#');
    if (start != std::string::npos) out.insert(anchor_of(line.substr(line.find_first_not_of(' ', start))));
  }
  return out;
}

TEST(Docs, TheReferenceIsWhatTheToolPrints) {
  const auto r = test::run_citymorph("--help --markdown");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, test::read_file(kRoot / "docs/reference.md"))
      << "docs/reference.md is out of date: build/citymorph --help --markdown > docs/reference.md";
  // Every parameter and every finding code is in it.
  const auto codes = test::run_citymorph("validate --list-errors --markdown");
  ASSERT_EQ(codes.exit_code, 0);
  EXPECT_NE(r.output.find(codes.output), std::string::npos);
  for (const char* needle : {"`--min-area M2`", "`--snap-tolerance M`", "| 304 | `partition_corner_contact`"})
    EXPECT_NE(r.output.find(needle), std::string::npos) << needle;
}

TEST(Docs, EveryLinkedFileAndSectionExists) {
  // [text](target) links, and paths of the tree written in backticks (`repair/snap.cpp`, `scripts/setup.sh`).
  const std::regex link(R"(\]\(([^)\s]+)\))");
  const std::regex path(R"(`((?:core|raster|repair|io|tools|tests|scripts|docs|\.ci)/[A-Za-z0-9_./-]*)`)");
  const std::regex placeholder("[A-Z]{4,}");
  std::size_t checked = 0;
  for (const fs::path& doc : doc_files()) {
    const std::string text = test::read_file(doc);
    for (auto m = std::sregex_iterator(text.begin(), text.end(), link); m != std::sregex_iterator(); ++m) {
      std::string target = (*m)[1];
      if (target.find("://") != std::string::npos || target.rfind("mailto:", 0) == 0) continue;
      std::string section;
      if (const auto hash = target.find('#'); hash != std::string::npos) {
        section = target.substr(hash + 1);
        target = target.substr(0, hash);
      }
      const fs::path file = target.empty() ? doc : doc.parent_path() / target;
      ++checked;
      ASSERT_TRUE(fs::exists(file)) << doc.filename() << " links to " << target << ", which does not exist";
      if (!section.empty()) {
        EXPECT_TRUE(anchors_in(test::read_file(file)).count(section))
            << doc.filename() << " links to section #" << section << " of " << file.filename() << ", which has none";
      }
    }
    for (auto m = std::sregex_iterator(text.begin(), text.end(), path); m != std::sregex_iterator(); ++m) {
      std::string p = (*m)[1];
      if (std::regex_search(p, placeholder)) continue;  // tests/FOLDER/NAME_test.cpp: a pattern, not a file
      if (const auto colon = p.find(':'); colon != std::string::npos) p = p.substr(0, colon);
      ++checked;
      EXPECT_TRUE(fs::exists(kRoot / p)) << doc.filename() << " names " << p << ", which does not exist";
    }
  }
  EXPECT_GT(checked, 20u);
}

TEST(Docs, TheReadmeIsShort) {
  std::istringstream lines(test::read_file(kRoot / "README.md"));
  std::size_t n = 0;
  for (std::string line; std::getline(lines, line);) ++n;
  EXPECT_LE(n, 200u) << "README.md is for a newcomer: details go to docs/guide.md, figures to docs/benchmarks.md";
}

}  // namespace
}  // namespace citymorph
