#include "raster/labels.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <random>

namespace citymorph::raster {
namespace {

// Every open pixel's distance, from the local search and from OpenCV's exact transform, as the same float.
void expect_same_as_distance_transform(const cv::Mat& to) {
  cv::Mat not_to = to == 0, whole;
  cv::distanceTransform(not_to, whole, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  NearestDistance nearest(to);
  int mismatches = 0;
  for (int r = 0; r < to.rows; ++r)
    for (int c = 0; c < to.cols; ++c)
      if (!to.at<uchar>(r, c) && nearest.at(r, c) != whole.at<float>(r, c)) ++mismatches;
  EXPECT_EQ(mismatches, 0);
}

TEST(NearestDistance, IsTheExactDistanceTransformNearOutlinesAndFarFromThem) {
  std::mt19937 random(7);
  for (int image = 0; image < 40; ++image) {
    const int rows = 20 + static_cast<int>(random() % 150), cols = 20 + static_cast<int>(random() % 150);
    cv::Mat to = cv::Mat::zeros(rows, cols, CV_8U);
    const int size = image % 2 ? 40 : 3;  // large blocks leave open ground far from any (the whole transform)
    for (int k = 0; k < 1 + image % 6; ++k)
      cv::rectangle(to, cv::Rect(static_cast<int>(random() % cols), static_cast<int>(random() % rows),
                                 1 + static_cast<int>(random() % size), 1 + static_cast<int>(random() % size)),
                    255, cv::FILLED);
    expect_same_as_distance_transform(to);
  }
}

TEST(NearestDistance, OnePixelFarAwayIsFoundByTheWholeTransform) {
  cv::Mat to = cv::Mat::zeros(120, 90, CV_8U);
  to.at<uchar>(100, 80) = 255;
  NearestDistance nearest(to);
  EXPECT_FLOAT_EQ(nearest.at(0, 0), std::hypot(100.0f, 80.0f));
  EXPECT_FLOAT_EQ(nearest.at(99, 80), 1.0f);
  expect_same_as_distance_transform(to);
}

// Two 12 by 9 pixel buildings side by side and a third across their ends: the opening by a 7 pixel disc rounds
// every corner of each label's own pixels, and the corners where they meet must come back to their own label (not
// go to the neighbour nearest to them), so that every label keeps exactly its pixels.
TEST(OpenLabels, CornersWhereNeighboursMeetStaySquare) {
  cv::Mat labels = cv::Mat::zeros(40, 40, CV_32S);
  labels(cv::Rect(8, 8, 12, 9)).setTo(1);
  labels(cv::Rect(20, 8, 12, 9)).setTo(2);
  labels(cv::Rect(8, 17, 24, 9)).setTo(3);
  const cv::Mat before = labels.clone();
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(7, 7));
  const OpeningCounts counts = open_labels(labels, element, 1.5, std::vector<bool>(4, false));
  EXPECT_EQ(cv::countNonZero(labels != before), 0);
  EXPECT_EQ(counts.pixels_removed, 0u);
}

cv::Mat label_image(const std::vector<std::vector<int>>& rows) {
  cv::Mat labels(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_32S);
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c) labels.at<int>(r, c) = rows[r][c];
  return labels;
}

// One pixel of open ground between two buildings fills; the ground at the end of a wall they share does not.
TEST(FillNarrowSlots, OnePixelGapFillsButNotTheGroundBesideASharedWall) {
  cv::Mat apart = label_image({{1, 1, 0, 2, 2},  //
                               {1, 1, 0, 2, 2}});
  EXPECT_EQ(fill_narrow_slots(apart, 1), 2u);
  EXPECT_EQ(cv::countNonZero(apart == 0), 0);
  cv::Mat sharing = label_image({{1, 1, 2, 2},  //
                                 {1, 0, 0, 2},  //
                                 {0, 0, 0, 0}});
  EXPECT_EQ(fill_narrow_slots(sharing, 1), 0u);
}

// Building 1 shares a wall with 2 above and 3 below; the ground at (2, 3) is one pixel from both 2 and 3, which
// share none. 1 reaches that pixel first, and it sits at the end of 1's walls with both: the pair 2-3 must be
// judged too (it was not, and the rotated lower Manhattan left 149 and 335 1 m apart for the repair).
TEST(FillNarrowSlots, GroundBesideAThirdBuildingsCornerFills) {
  cv::Mat labels = label_image({{1, 1, 1, 2, 2, 2},  //
                                {1, 1, 1, 2, 2, 2},  //
                                {1, 1, 1, 0, 0, 0},  //
                                {1, 1, 3, 0, 0, 0},  //
                                {3, 3, 3, 3, 3, 3}});
  fill_narrow_slots(labels, 1);
  EXPECT_NE(labels.at<int>(2, 3), 0);
}

// Three one-pixel rows that end side by side, at a 3 pixel gap (T_gap 4 m at 1 m pixels): the outer two share no
// wall and both reach the ground beyond the ends, but from the same side, across the middle one: no slot. The rows
// used to grow a pixel or two per pass until the image ended (lower Manhattan turned 23 degrees at 4 m cells: three
// rows 12 m into a building of another cluster). Ground 3 pixels wide between two buildings still fills.
TEST(FillNarrowSlots, TheGroundBeyondTheEndsOfThinRowsIsNoSlot) {
  cv::Mat rows = cv::Mat::zeros(5, 20, CV_32S);
  for (int r = 1; r <= 3; ++r) rows(cv::Rect(0, r, 6, 1)).setTo(r);
  EXPECT_EQ(fill_narrow_slots(rows, 3), 0u);
  cv::Mat apart = label_image({{1, 1, 0, 0, 0, 2, 2},  //
                               {1, 1, 0, 0, 0, 2, 2}});
  for (int pass = 0; pass < 4 && fill_narrow_slots(apart, 3); ++pass) {
  }
  EXPECT_EQ(cv::countNonZero(apart == 0), 0);
}

}  // namespace
}  // namespace citymorph::raster
