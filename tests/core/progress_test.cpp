// Progress on a stream: live lines redrawn in place on a terminal, summary lines only elsewhere.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/progress.h"

namespace citymorph {
namespace {

// What `fn` writes to a StreamProgress.
template <typename Fn>
std::string written(bool live, Fn fn) {
  std::FILE* f = std::tmpfile();
  {
    StreamProgress p(f, live);
    fn(p);
  }
  std::rewind(f);
  std::string out;
  char buf[512];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  std::fclose(f);
  return out;
}

void run_stage(Progress& p) {
  StageRecord r;
  r.name = "simplify";
  r.seconds = 1.25;
  r.after.buildings = 12;
  r.after.edges = 80;
  p.stage_started(r.name);
  for (std::size_t i = 1; i <= 1000; ++i) p.advance(i, 1000, "clusters");
  p.stage_finished(r, CityModel{});
}

TEST(Progress, LiveLinesAreRedrawnAndEndWithTheSummary) {
  const std::string out = written(true, run_stage);
  EXPECT_NE(out.find("\r\033[Ksimplify: 1 of 1000 clusters, 0%"), std::string::npos) << out;  // the first at once
  EXPECT_NE(out.find("simplify: 1000 of 1000 clusters, 100%"), std::string::npos) << out;      // the last always
  // At most ten redraws a second: a thousand quick steps draw a few lines, not a thousand.
  std::size_t redraws = 0;
  for (std::size_t at = 0; (at = out.find(" of 1000 clusters", at)) != std::string::npos; ++at) ++redraws;
  EXPECT_LE(redraws, 10u);
  const std::string end = "\r\033[Ksimplify: 12 buildings, 80 edges, 1.25 s\n";
  ASSERT_GE(out.size(), end.size());
  EXPECT_EQ(out.substr(out.size() - end.size()), end);
}

TEST(Progress, WithoutATerminalOnlyTheSummaryLine) {
  const std::string out = written(false, run_stage);
  EXPECT_EQ(out, "simplify: 12 buildings, 80 edges, 1.25 s\n");
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(Progress, AnUnknownTotalCountsWithoutAPercentage) {
  const std::string out = written(true, [](Progress& p) {
    p.stage_started("read");
    p.advance(256, 0, "features");
  });
  EXPECT_NE(out.find("read: 256 features, "), std::string::npos) << out;
  EXPECT_EQ(out.find('%'), std::string::npos);
}

}  // namespace
}  // namespace citymorph
