// Morphology on a label image (CV_32S: 0 is open ground, k > 0 a building): closing that clusters neighbours,
// opening that removes fins and thin buildings while keeping the built area whole, and the clean-up that makes
// every label's pixels polygonizable (no corner-only contacts). Heights live in tables, not in the image.
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <vector>

namespace citymorph::raster {

// The label of pixel (row, col) of `labels` (CV_32S), 0 (open ground) outside the raster.
inline int label_at(const cv::Mat& labels, int row, int col) {
  return row < 0 || col < 0 || row >= labels.rows || col >= labels.cols ? 0 : labels.at<int>(row, col);
}

// An elliptic structuring element whose diameter in pixels is the odd number nearest below diameter / pixel
// (at least 1): closing with it fills gaps narrower than `diameter`, opening removes parts narrower than it.
cv::Mat disc(double diameter, double pixel);

// Every pixel of `targets` (CV_8U, non-zero) that has label 0 takes the label of the nearest labelled pixel.
void assign_nearest(cv::Mat& labels, const cv::Mat& targets);

// Closes the union of all labels with `element`; new pixels take the nearest building's label.
// Returns how many pixels were added.
std::size_t close_labels(cv::Mat& labels, const cv::Mat& element);

// Enclosed pieces of open ground (4-connected, not reaching the image border) of at most `max_pixels`
// pixels become the nearest building's. Returns how many pieces were filled.
std::size_t fill_small_holes(cv::Mat& labels, int max_pixels);

struct OpeningCounts {
  std::size_t pixels_removed = 0;   // taken out of the built area
  std::size_t crumbs_restored = 0;  // shallow pieces of the outline given back
  std::size_t kept_tall = 0;        // labels the opening would erase, kept for their height
  std::size_t kept_alone = 0;       // a block whose every label was too thin: its largest label kept it
};

// The opening, answering two questions with two openings by `element`. On the union mask: what is built
// (fins and thin outliers go; removed pieces no deeper than `crumb_pixels` from what stays are given back, so
// opening does not round corners). Per label: which buildings stay separate (the same shallow pieces given back,
// so corners where neighbours meet stay square); pixels a label loses inside the built area go to the nearest
// surviving label. A label the opening would erase keeps its pixels when
// `keep[label]` is true (tall buildings). `labels` must be padded by at least the element's radius.
OpeningCounts open_labels(cv::Mat& labels, const cv::Mat& element, double crumb_pixels, const std::vector<bool>& keep);

// Labels that touch along at least one pixel side (4-neighbours), as pairs (a < b) with the number of
// pixel sides they share.
struct Contact {
  int a = 0, b = 0;
  int length = 0;
};
std::vector<Contact> label_contacts(const cv::Mat& labels);

// Removes corner-only contacts: wherever the two diagonal pixels of a 2x2 block meet only at its centre (one
// label pinched, or two different buildings), one more pixel of the block joins them (a building pixel grows
// into open ground first). Afterwards at most three regions meet at any grid point.
// Returns how many pixels changed.
std::size_t resolve_corner_contacts(cv::Mat& labels);

// Fills the slots of open ground narrower than `max_gap_pixels` between two regions (4-connected pieces of
// labels, also two pieces of one label): a pixel that dilations of two regions by half the gap both reach, from
// opposite sides, takes the nearest label (the ground beyond the end of a thin building between two others is not
// a slot); between two regions that share a wall elsewhere only a pixel with one of them on each side does (the
// ground at the end of their wall is not a slot). A pixel filled is ground in the middle of a way between the two:
// open air by the rule of core/open_air.h, read on the raster. Returns how many pixels were filled.
std::size_t fill_narrow_slots(cv::Mat& labels, int max_gap_pixels);

// 4-connected regions of equal non-zero label, numbered from 1 in scan order; `region_label[r]` is the label
// of region r (index 0 unused).
int label_regions(const cv::Mat& labels, cv::Mat& regions, std::vector<int>& region_label);

// Bounding rectangle of every label 1..max_label (empty when the label has no pixel).
std::vector<cv::Rect> label_boxes(const cv::Mat& labels, int max_label);

// Pixel count of every label 0..max_label.
std::vector<int> label_areas(const cv::Mat& labels, int max_label);

// The distance in pixels from a pixel to the nearest non-zero pixel of `to` (CV_8U), the same float that
// cv::distanceTransform(to == 0, DIST_L2, DIST_MASK_PRECISE) gives: the square root of the exact squared
// distance. For the few pixels along outlines: each is searched in growing squares around it, and a pixel whose
// square grows past 32 pixels switches the rest to the whole distance transform. `to` must have a non-zero
// pixel and outlive this object.
class NearestDistance {
 public:
  explicit NearestDistance(const cv::Mat& to) : to_(to) {}
  float at(int row, int col);

 private:
  const cv::Mat& to_;
  cv::Mat whole_;
};

}  // namespace citymorph::raster
