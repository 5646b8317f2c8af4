#include "core/suppress_stage.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

Footprint square(double x, double y, double side) {
  Ring r;
  r.push_back(Point(x, y));
  r.push_back(Point(x + side, y));
  r.push_back(Point(x + side, y + side));
  r.push_back(Point(x, y + side));
  return Footprint(r);
}

// A model of named square buildings and a report that knows their sources.
struct Fixture {
  CityModel model;
  Report report;
  void add(const std::string& id, double side, double height) {
    report.add_source(id, "test", static_cast<long long>(model.buildings.size())).parts.resize(1);
    Building b;
    b.id = static_cast<int>(model.buildings.size()) + 1;
    b.sources = {SourceRef{id, 0}};
    b.footprint = square(model.buildings.size() * 100.0, 0, side);
    b.height = height;
    report.fate(b.sources.front()).building = b.id;
    model.buildings.push_back(b);
  }
};

TEST(Suppress, DropsSmallAndLowWithRuleAndValue) {
  Fixture f;
  f.add("shed", 2.0, 3.0);        // 4 m2: too small (and too low)
  f.add("garage", 5.0, 3.0);      // 25 m2, 3 m: too low
  f.add("house", 8.0, 9.0);       // kept
  f.add("warehouse", 40.0, 4.0);  // 1600 m2, 4 m: too low unless keep-low-area
  suppress(f.model, f.report, Params{});
  ASSERT_EQ(f.model.buildings.size(), 1u);
  EXPECT_EQ(f.model.buildings[0].sources[0].feature, "house");

  const PartFate& shed = f.report.source("shed").parts[0];
  EXPECT_EQ(shed.kind, FateKind::suppressed);
  EXPECT_EQ(shed.rule, "min-area");
  EXPECT_DOUBLE_EQ(*shed.value, 4.0);
  EXPECT_DOUBLE_EQ(*shed.threshold, 10.0);
  const PartFate& garage = f.report.source("garage").parts[0];
  EXPECT_EQ(garage.rule, "min-height");
  EXPECT_DOUBLE_EQ(*garage.value, 3.0);
  EXPECT_EQ(f.report.source("warehouse").overall(), FateKind::suppressed);
  EXPECT_EQ(f.report.count(FateKind::kept) + f.report.count(FateKind::suppressed), 4u);
}

TEST(Suppress, ConjoinedRuleKeepsLowButLarge) {
  Fixture f;
  f.add("garage", 5.0, 3.0);
  f.add("warehouse", 40.0, 4.0);
  Params p;
  p.keep_low_area = 1000.0;
  suppress(f.model, f.report, p);
  ASSERT_EQ(f.model.buildings.size(), 1u);
  const PartFate& w = f.report.source("warehouse").parts[0];
  EXPECT_EQ(w.kind, FateKind::kept);
  EXPECT_EQ(w.rule, "keep-low-area");
  EXPECT_EQ(f.report.source("garage").overall(), FateKind::suppressed);
}

TEST(Suppress, AreaExcludesHoles) {
  Fixture f;
  f.add("courtyard", 10.0, 20.0);  // 100 m2 ...
  Ring hole;
  for (auto [x, y] : {std::pair{1.0, 1.0}, {1.0, 9.5}, {9.5, 9.5}, {9.5, 1.0}}) hole.push_back(Point(x, y));
  f.model.buildings[0].footprint.add_hole(hole);  // ... minus 72.25 m2 leaves 27.75 m2
  Params p;
  p.min_area = 30;
  suppress(f.model, f.report, p);
  EXPECT_TRUE(f.model.buildings.empty());
  EXPECT_NEAR(*f.report.source("courtyard").parts[0].value, 27.75, 1e-9);
}

}  // namespace
}  // namespace citymorph
