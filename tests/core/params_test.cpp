#include "core/params.h"

#include <gtest/gtest.h>

namespace citymorph {
namespace {

TEST(Params, DefaultsAreThePapers) {
  Params p;
  EXPECT_EQ(p.min_area, 10.0);   // B_a
  EXPECT_EQ(p.min_height, 5.0);  // B_h
  EXPECT_FALSE(p.keep_low_area);
  EXPECT_FALSE(p.default_height);
  EXPECT_EQ(find_param("min-area")->symbol, "B_a");
  EXPECT_EQ(find_param("min-height")->symbol, "B_h");
}

TEST(Params, EveryNameIsUnique) {
  for (const ParamSpec& a : param_specs())
    for (const ParamSpec& b : param_specs())
      if (&a != &b) {
        EXPECT_NE(a.name, b.name);
      }
}

TEST(Params, SetFromTextParsesAndChecks) {
  Params p;
  set_param(p, *find_param("min-area"), "25.5");
  EXPECT_EQ(p.min_area, 25.5);
  set_param(p, *find_param("keep-low-area"), "400");
  EXPECT_EQ(p.keep_low_area, 400.0);
  set_param(p, *find_param("height-field"), "height_m");
  EXPECT_EQ(p.height_field, "height_m");
  EXPECT_THROW(set_param(p, *find_param("min-area"), "ten"), ParamError);
  EXPECT_THROW(set_param(p, *find_param("min-area"), "-1"), ParamError);
  EXPECT_THROW(set_param(p, *find_param("floor-height"), "0"), ParamError);  // must be > 0
  EXPECT_THROW(set_param(p, *find_param("default-height"), "nan"), ParamError);
  EXPECT_EQ(p.min_area, 25.5);  // a refused value changes nothing
}

TEST(Params, TextRoundTrip) {
  Params p;
  EXPECT_EQ(param_text(p, *find_param("min-area")), "10");
  EXPECT_EQ(param_text(p, *find_param("keep-low-area")), "");
  EXPECT_EQ(param_number(p, *find_param("keep-low-area")), std::nullopt);
}

TEST(Params, ClusterDefaultsFollowTheClusteringModeAndAGivenValueWins) {
  Params p;
  EXPECT_EQ(resolved(p, &Params::arc_tolerance), 2.5);
  EXPECT_EQ(resolved(p, &Params::jog_tolerance), 3.0);
  EXPECT_EQ(resolved(p, &Params::recover_distance), 0.5);
  p.cluster = "off";
  p.feature_size = 7;
  EXPECT_EQ(resolved(p, &Params::arc_tolerance), 1.5);
  EXPECT_EQ(resolved(p, &Params::jog_tolerance), 3.5);  // half the feature size
  EXPECT_EQ(resolved(p, &Params::recover_distance), 1.5);
  p.arc_tolerance = 4;
  EXPECT_EQ(resolved(p, &Params::arc_tolerance), 4);
  EXPECT_THROW(resolved(p, &Params::keep_low_area), std::logic_error);
  // The help says what the stage takes.
  EXPECT_EQ(default_text(*find_param("arc-tolerance")), "2.5 with --cluster on, 1.5 off");
  EXPECT_EQ(default_text(*find_param("jog-tolerance")), "3 with --cluster on, half the feature size off");
  EXPECT_EQ(default_text(*find_param("min-area")), "10");
  EXPECT_EQ(default_text(*find_param("keep-low-area")), "");
}

TEST(ParseNumber, IsStrict) {
  EXPECT_EQ(parse_number("12.5"), 12.5);
  EXPECT_EQ(parse_number(" 7 "), 7.0);
  EXPECT_EQ(parse_number("+3"), 3.0);
  EXPECT_EQ(parse_number("-4"), -4.0);
  EXPECT_EQ(parse_number("1e2"), 100.0);
  for (const char* bad : {"", " ", "1i", "brick", "1`", "12 m", "nan", "inf", "-inf", "1,5", "0x10", "3..5"})
    EXPECT_EQ(parse_number(bad), std::nullopt) << "'" << bad << "'";
}

}  // namespace
}  // namespace citymorph

#include "io/cad_writers.h"
#include "raster/merge.h"

namespace citymorph {
namespace {

// Each enum a choice is read as lists its values in the order of the table's choices.
template <typename Enum>
void expect_order(std::string Params::*field, std::initializer_list<std::pair<const char*, Enum>> values) {
  for (const auto& [text, value] : values) {
    Params p;
    p.*field = text;
    EXPECT_EQ(choice<Enum>(p, field), value) << text;
  }
}

TEST(Params, ChoicesReadAsTheirEnums) {
  expect_order<SimplifyMethod>(&Params::simplify, {{"raster", SimplifyMethod::raster}, {"dp", SimplifyMethod::dp},
                                                   {"none", SimplifyMethod::none}});
  expect_order<Clustering>(&Params::cluster, {{"on", Clustering::on}, {"off", Clustering::off}});
  expect_order<SkipFailures>(&Params::skip_failures, {{"off", SkipFailures::off}, {"on", SkipFailures::on}});
  expect_order<RepairMethod>(&Params::repair, {{"snap", RepairMethod::snap}, {"none", RepairMethod::none}});
  expect_order<SolidsChoice>(&Params::solids, {{"auto", SolidsChoice::automatic}, {"building", SolidsChoice::building},
                                               {"group", SolidsChoice::group}});
  expect_order<BodyChoice>(&Params::body, {{"buildings", BodyChoice::buildings}, {"fluid", BodyChoice::fluid},
                                           {"both", BodyChoice::both}});
  expect_order<ElevationUnit>(&Params::elevation_unit, {{"auto", ElevationUnit::automatic}, {"m", ElevationUnit::m},
                                                        {"ft", ElevationUnit::ft}, {"us-ft", ElevationUnit::us_ft}});
  expect_order<ArcSimplifier>(&Params::arc_simplifier, {{"auto", ArcSimplifier::automatic},
                                                        {"dp", ArcSimplifier::dp}, {"fewest", ArcSimplifier::fewest}});
  expect_order<io::StepSchema>(&Params::step_schema, {{"ap214", io::StepSchema::ap214}, {"ap203", io::StepSchema::ap203}});
  expect_order<io::Walls>(&Params::walls, {{"conforming", io::Walls::conforming}, {"plain", io::Walls::plain}});
  expect_order<raster::MergeLimit>(&Params::merge_limit, {{"span", raster::MergeLimit::span},
                                                          {"change", raster::MergeLimit::change}});
  Params bad;
  bad.body = "air";
  EXPECT_THROW(choice<BodyChoice>(bad, &Params::body), std::logic_error);
  EXPECT_THROW(choice_index(bad, &Params::dsm), std::logic_error);  // no choices
}

}  // namespace
}  // namespace citymorph
