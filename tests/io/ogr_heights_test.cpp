// Where a part's height comes from: the sources in --height-source order, heights above --max-height refused.
#include "io/ogr_heights.h"

#include <gtest/gtest.h>

namespace citymorph::io::ogr {
namespace {

HeightResult attribute(std::optional<double> metres, std::string reason = "") {
  HeightResult h;
  h.metres = metres;
  h.source = metres ? "attribute" : "";
  h.reason = std::move(reason);
  if (!metres) h.code = Code::input_no_height;
  return h;
}

SurveyResult survey(std::optional<double> height, SurveyResult::Status status = SurveyResult::Status::ok) {
  SurveyResult s;
  s.status = status;
  s.height = height;
  s.ground = 4.5;
  s.samples = 120;
  s.reason = height ? "" : "3 valid survey samples of 200 pixels under the footprint";
  return s;
}

std::vector<Code> codes(const HeightChoice& c) {
  std::vector<Code> out;
  for (const Finding& f : c.notes) out.push_back(f.code);
  return out;
}

TEST(ChooseHeight, TheAttributeComesFirstAndTheSurveyChecksIt) {
  const SurveyResult s = survey(19.0);
  HeightChoice c = choose_height(attribute(12.0), &s, Params{});
  EXPECT_EQ(c.metres, 12.0);
  EXPECT_EQ(c.record.source, "attribute");
  EXPECT_EQ(c.record.survey, 19.0);
  EXPECT_EQ(c.record.ground, 4.5);
  EXPECT_EQ(codes(c), std::vector<Code>{Code::input_height_disagrees});  // 7 m apart, above --height-check 3 m
  Params off;
  off.height_check = std::nullopt;
  EXPECT_TRUE(choose_height(attribute(12.0), &s, off).notes.empty());
}

TEST(ChooseHeight, TheSurveyFillsWhatTheAttributesLack) {
  const SurveyResult s = survey(19.0);
  HeightChoice c = choose_height(attribute(std::nullopt, "'height' is empty"), &s, Params{});
  EXPECT_EQ(c.metres, 19.0);
  EXPECT_EQ(c.record.source, "elevation");
  EXPECT_TRUE(c.notes.empty());
}

TEST(ChooseHeight, AnUnusableSurveyFallsBackToTheDefaultWithAFinding) {
  Params p;
  p.default_height = 8;
  const SurveyResult few = survey(std::nullopt, SurveyResult::Status::too_few_samples);
  HeightChoice c = choose_height(attribute(std::nullopt, "'height' is empty"), &few, p);
  EXPECT_EQ(c.metres, 8.0);
  EXPECT_TRUE(c.defaulted);
  ASSERT_EQ(codes(c), std::vector<Code>{Code::input_survey_unusable});
  EXPECT_NE(c.notes[0].message.find("3 valid survey samples"), std::string::npos) << c.notes[0].message;
  EXPECT_NE(c.notes[0].message.find("the default height was used"), std::string::npos) << c.notes[0].message;
  const SurveyResult outside = survey(std::nullopt, SurveyResult::Status::not_covered);
  EXPECT_EQ(codes(choose_height(attribute(std::nullopt), &outside, p)), std::vector<Code>{Code::input_survey_not_covered});
}

TEST(ChooseHeight, AHeightAboveTheLimitIsRefusedFromEverySource) {
  const SurveyResult s = survey(21.0);
  // A typo in the attribute: the survey is taken, with a warning that names the value and the limit.
  HeightChoice c = choose_height(attribute(5000.0), &s, Params{});
  EXPECT_EQ(c.metres, 21.0);
  ASSERT_EQ(codes(c).front(), Code::input_implausible_height);
  EXPECT_EQ(c.notes.front().severity, Severity::warning);
  EXPECT_EQ(c.notes.front().measured, 5000.0);
  EXPECT_EQ(c.notes.front().tolerance, 1000.0);
  // Nothing else: rejected with 916.
  c = choose_height(attribute(1e308), nullptr, Params{});
  EXPECT_FALSE(c.metres);
  EXPECT_EQ(c.code, Code::input_implausible_height);
  EXPECT_NE(c.reason.find("above --max-height 1000 m"), std::string::npos) << c.reason;
  // The survey's own height and the default are held to it too.
  const SurveyResult tower = survey(1500.0);
  EXPECT_EQ(choose_height(attribute(std::nullopt), &tower, Params{}).code, Code::input_implausible_height);
  Params p;
  p.default_height = 2000;
  EXPECT_FALSE(choose_height(attribute(std::nullopt), nullptr, p).metres);
  p.max_height = 2500;
  EXPECT_EQ(choose_height(attribute(std::nullopt), nullptr, p).metres, 2000.0);
}

TEST(ChooseHeight, TheOrderIsTheUsers) {
  const SurveyResult s = survey(19.0);
  Params p;
  p.height_source = "elevation,attribute";
  EXPECT_EQ(choose_height(attribute(12.0), &s, p).record.source, "elevation");
  p.height_source = "elevation";
  const SurveyResult none = survey(std::nullopt, SurveyResult::Status::no_roof);
  const HeightChoice c = choose_height(attribute(12.0), &none, p);
  EXPECT_FALSE(c.metres);  // the attribute is not asked
  EXPECT_NE(c.reason.find("3 valid survey samples"), std::string::npos) << c.reason;
}

}  // namespace
}  // namespace citymorph::io::ogr
