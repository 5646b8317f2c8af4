#include "core/report.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

TEST(Report, FeatureFateFollowsItsParts) {
  Report r;
  r.add_source("a:0", "f", 0).parts.resize(2);
  r.fate({"a:0", 0}).kind = FateKind::suppressed;
  EXPECT_EQ(r.source("a:0").overall(), FateKind::kept);  // one part still kept
  r.fate({"a:0", 1}).kind = FateKind::suppressed;
  EXPECT_EQ(r.source("a:0").overall(), FateKind::suppressed);
  Finding f{Code::ring_self_intersection, Severity::error};
  r.reject_parts({{"a:0", 1}}, f);
  EXPECT_EQ(r.source("a:0").overall(), FateKind::suppressed);
  r.reject_parts({{"a:0", 0}}, f);
  EXPECT_EQ(r.source("a:0").overall(), FateKind::rejected);
  EXPECT_EQ(r.findings.size(), 2u);
  EXPECT_EQ(r.error_count(), 2u);
}

TEST(Report, RefusesUnknownAndDuplicateSources) {
  Report r;
  r.add_source("a:0", "f", 0);
  EXPECT_THROW(r.add_source("a:0", "f", 0), std::logic_error);
  EXPECT_THROW(r.source("b:1"), std::logic_error);
  EXPECT_THROW(r.fate({"a:0", 3}), std::logic_error);
}

}  // namespace
}  // namespace citymorph
