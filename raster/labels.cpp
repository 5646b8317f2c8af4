#include "raster/labels.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

namespace citymorph::raster {

cv::Mat disc(double diameter, double pixel) {
  const int k = std::max(1, 2 * static_cast<int>(std::floor((diameter / pixel - 1) / 2 + 1e-9)) + 1);
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k));
}

void assign_nearest(cv::Mat& labels, const cv::Mat& targets) {
  if (cv::countNonZero(targets) == 0 || cv::countNonZero(labels) == 0) return;
  // Distances are computed for the unlabelled pixels; `nearest` names the labelled pixel each is closest to.
  cv::Mat unlabelled = labels == 0, distance, nearest;
  cv::distanceTransform(unlabelled, distance, nearest, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<int> label_of(static_cast<std::size_t>(labels.rows) * labels.cols + 1, 0);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const int* n = nearest.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c)
      if (l[c]) label_of[n[c]] = l[c];
  }
  for (int r = 0; r < labels.rows; ++r) {
    int* l = labels.ptr<int>(r);
    const int* n = nearest.ptr<int>(r);
    const uchar* t = targets.ptr<uchar>(r);
    for (int c = 0; c < labels.cols; ++c)
      if (t[c] && !l[c]) l[c] = label_of[n[c]];
  }
}

std::size_t close_labels(cv::Mat& labels, const cv::Mat& element) {
  cv::Mat mask = labels != 0, closed;
  cv::morphologyEx(mask, closed, cv::MORPH_CLOSE, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
  cv::Mat added = closed & ~mask;
  const std::size_t n = static_cast<std::size_t>(cv::countNonZero(added));
  assign_nearest(labels, added);
  return n;
}

std::size_t fill_small_holes(cv::Mat& labels, int max_pixels) {
  if (max_pixels <= 0) return 0;
  cv::Mat ground = labels == 0, pieces, stats, centroids;
  const int n = cv::connectedComponentsWithStats(ground, pieces, stats, centroids, 4, CV_32S);
  std::vector<bool> fill(static_cast<std::size_t>(n), false);
  std::size_t filled = 0;
  for (int i = 1; i < n; ++i) {
    const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const bool enclosed = x > 0 && y > 0 && x + w < labels.cols && y + h < labels.rows;
    if (enclosed && stats.at<int>(i, cv::CC_STAT_AREA) <= max_pixels) fill[i] = true, ++filled;
  }
  if (!filled) return 0;
  cv::Mat targets = cv::Mat::zeros(labels.size(), CV_8U);
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c)
      if (fill[pieces.at<int>(r, c)]) targets.at<uchar>(r, c) = 255;
  assign_nearest(labels, targets);
  return filled;
}

std::vector<cv::Rect> label_boxes(const cv::Mat& labels, int max_label) {
  std::vector<int> x0(max_label + 1, labels.cols), y0(max_label + 1, labels.rows), x1(max_label + 1, -1),
      y1(max_label + 1, -1);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) {
      const int k = l[c];
      if (!k) continue;
      x0[k] = std::min(x0[k], c), x1[k] = std::max(x1[k], c);
      y0[k] = std::min(y0[k], r), y1[k] = std::max(y1[k], r);
    }
  }
  std::vector<cv::Rect> boxes(max_label + 1);
  for (int k = 1; k <= max_label; ++k)
    if (x1[k] >= 0) boxes[k] = cv::Rect(x0[k], y0[k], x1[k] - x0[k] + 1, y1[k] - y0[k] + 1);
  return boxes;
}

namespace {

cv::Rect padded(const cv::Rect& r, int pad, const cv::Size& size) {
  return cv::Rect(r.x - pad, r.y - pad, r.width + 2 * pad, r.height + 2 * pad) & cv::Rect(cv::Point(0, 0), size);
}

// Gives back to `opened` the pieces of `before` the opening removed that stick out no more than `crumb_pixels`
// from what stays (a corner's rounding, a pixel step). Returns how many pieces.
std::size_t restore_crumbs(const cv::Mat& before, cv::Mat& opened, double crumb_pixels) {
  cv::Mat removed = before & ~opened;
  if (!cv::countNonZero(removed) || !cv::countNonZero(opened)) return 0;
  cv::Mat pieces;
  const int n = cv::connectedComponents(removed, pieces, 8, CV_32S);
  std::vector<float> depth(static_cast<std::size_t>(n), 0.f);
  NearestDistance to_opened(opened);
  for (int r = 0; r < opened.rows; ++r)
    for (int c = 0; c < opened.cols; ++c)
      if (const int p = pieces.at<int>(r, c)) depth[p] = std::max(depth[p], to_opened.at(r, c));
  for (int r = 0; r < opened.rows; ++r)
    for (int c = 0; c < opened.cols; ++c)
      if (const int p = pieces.at<int>(r, c); p && depth[p] <= crumb_pixels) opened.at<uchar>(r, c) = 255;
  std::size_t restored = 0;
  for (int p = 1; p < n; ++p) restored += depth[p] <= crumb_pixels;
  return restored;
}

}  // namespace

OpeningCounts open_labels(cv::Mat& labels, const cv::Mat& element, double crumb_pixels,
                          const std::vector<bool>& keep) {
  OpeningCounts counts;
  const int max_label = static_cast<int>(keep.size()) - 1;
  cv::Mat before = labels != 0, built;
  cv::morphologyEx(before, built, cv::MORPH_OPEN, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);

  counts.crumbs_restored += restore_crumbs(before, built, crumb_pixels);
  counts.pixels_removed = static_cast<std::size_t>(cv::countNonZero(before & ~built));

  // Per label: the opening of its own pixels inside the built area.
  const std::vector<cv::Rect> boxes = label_boxes(labels, max_label);
  const int pad = element.cols / 2 + 1;
  cv::Mat survivors = cv::Mat::zeros(labels.size(), CV_32S);
  std::vector<bool> survived(max_label + 1, false);
  for (int k = 1; k <= max_label; ++k) {
    if (boxes[k].empty()) continue;
    const cv::Rect roi = padded(boxes[k], pad, labels.size());
    cv::Mat own = (labels(roi) == k) & built(roi), opened;
    cv::morphologyEx(own, opened, cv::MORPH_OPEN, element, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0);
    counts.crumbs_restored += restore_crumbs(own, opened, crumb_pixels);
    if (cv::countNonZero(opened)) {
      survivors(roi).setTo(k, opened);
      survived[k] = true;
    } else if (keep[k]) {
      cv::Mat all = labels(roi) == k;
      survivors(roi).setTo(k, all);
      built(roi).setTo(255, all);
      survived[k] = true;
      ++counts.kept_tall;
    }
  }

  // A block of the built area in which no label survived is kept by its largest label.
  cv::Mat blocks;
  const int n_blocks = cv::connectedComponents(built, blocks, 4, CV_32S);
  std::vector<bool> has_survivor(static_cast<std::size_t>(n_blocks), false);
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c)
      if (survivors.at<int>(r, c)) has_survivor[blocks.at<int>(r, c)] = true;
  std::map<int, std::map<int, int>> orphan_counts;  // block -> label -> pixels
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c)
      if (const int b = blocks.at<int>(r, c); b && !has_survivor[b]) ++orphan_counts[b][labels.at<int>(r, c)];
  std::vector<int> keeper(static_cast<std::size_t>(n_blocks), 0);  // block -> its largest label
  for (const auto& [block, per_label] : orphan_counts) {
    int most = -1;
    for (const auto& [k, n] : per_label)
      if (n > most) keeper[block] = k, most = n;
    ++counts.kept_alone;
  }
  if (!orphan_counts.empty())
    for (int r = 0; r < labels.rows; ++r)
      for (int c = 0; c < labels.cols; ++c)
        if (const int k = keeper[blocks.at<int>(r, c)]; k && labels.at<int>(r, c) == k) survivors.at<int>(r, c) = k;

  cv::Mat lost = built & (survivors == 0);
  labels = survivors;
  assign_nearest(labels, lost);
  return counts;
}

std::vector<Contact> label_contacts(const cv::Mat& labels) {
  std::map<std::pair<int, int>, int> shared;
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const int* below = r + 1 < labels.rows ? labels.ptr<int>(r + 1) : nullptr;
    for (int c = 0; c < labels.cols; ++c) {
      if (!l[c]) continue;
      if (c + 1 < labels.cols && l[c + 1] && l[c + 1] != l[c])
        ++shared[{std::min(l[c], l[c + 1]), std::max(l[c], l[c + 1])}];
      if (below && below[c] && below[c] != l[c]) ++shared[{std::min(l[c], below[c]), std::max(l[c], below[c])}];
    }
  }
  std::vector<Contact> out;
  for (const auto& [pair, n] : shared) out.push_back({pair.first, pair.second, n});
  return out;
}

std::size_t resolve_corner_contacts(cv::Mat& labels) {
  std::size_t changed = 0;
  for (int sweep = 0; sweep < 32; ++sweep) {
    std::size_t now = 0;
    for (int r = 0; r + 1 < labels.rows; ++r) {
      int* top = labels.ptr<int>(r);
      int* bottom = labels.ptr<int>(r + 1);
      for (int c = 0; c + 1 < labels.cols; ++c) {
        int &p00 = top[c], &p01 = top[c + 1], &p10 = bottom[c], &p11 = bottom[c + 1];
        // Diagonal p00-p11 meeting only at this corner: the same label pinched, two buildings touching at a
        // point, or open ground pinched between two buildings.
        const bool a = p00 == p11 ? p01 != p00 && p10 != p00
                                  : p00 && p11 && p01 != p00 && p01 != p11 && p10 != p00 && p10 != p11;
        if (a) {
          if (p00 != 0) {
            (p01 == 0 || p10 != 0 ? p01 : p10) = p00;
          } else {
            p00 = p01;  // two buildings meeting at a corner: open ground between them becomes one of them
          }
          ++now;
        }
        const bool b = p01 == p10 ? p00 != p01 && p11 != p01
                                  : p01 && p10 && p00 != p01 && p00 != p10 && p11 != p01 && p11 != p10;
        if (b) {
          if (p01 != 0) {
            (p00 == 0 || p11 != 0 ? p00 : p11) = p01;
          } else {
            p01 = p00;
          }
          ++now;
        }
      }
    }
    changed += now;
    if (!now) break;
  }
  return changed;
}

int label_regions(const cv::Mat& labels, cv::Mat& regions, std::vector<int>& region_label) {
  regions = cv::Mat::zeros(labels.size(), CV_32S);
  region_label.assign(1, 0);
  std::vector<cv::Point> stack;
  int next = 0;
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c) {
      const int k = labels.at<int>(r, c);
      if (!k || regions.at<int>(r, c)) continue;
      ++next;
      region_label.push_back(k);
      regions.at<int>(r, c) = next;
      stack.assign(1, cv::Point(c, r));
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        const cv::Point around[4] = {{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
        for (const cv::Point& q : around) {
          if (q.x < 0 || q.y < 0 || q.x >= labels.cols || q.y >= labels.rows) continue;
          if (labels.at<int>(q) != k || regions.at<int>(q)) continue;
          regions.at<int>(q) = next;
          stack.push_back(q);
        }
      }
    }
  return next;
}

namespace {

// True when the pixel has region a on one side and region b on the opposite side (across or diagonally).
bool between(const cv::Mat& regions, int r, int c, int a, int b) {
  auto at = [&](int y, int x) { return label_at(regions, y, x); };
  auto pair = [&](int p, int q) { return (p == a && q == b) || (p == b && q == a); };
  return pair(at(r, c - 1), at(r, c + 1)) || pair(at(r - 1, c), at(r + 1, c)) ||
         pair(at(r - 1, c - 1), at(r + 1, c + 1)) || pair(at(r - 1, c + 1), at(r + 1, c - 1));
}

// True when a pixel of region a and one of region b within `radius` of the pixel lie on opposite sides of it (at
// more than a right angle): the ground there is between them, not beyond the end of something that parts them.
bool opposite(const cv::Mat& regions, int r, int c, int a, int b, int radius) {
  std::vector<cv::Point> of_a, of_b;
  for (int y = std::max(0, r - radius); y <= std::min(regions.rows - 1, r + radius); ++y)
    for (int x = std::max(0, c - radius); x <= std::min(regions.cols - 1, c + radius); ++x) {
      const int k = regions.at<int>(y, x);
      if (k == a) of_a.emplace_back(x - c, y - r);
      else if (k == b) of_b.emplace_back(x - c, y - r);
    }
  for (const cv::Point& p : of_a)
    for (const cv::Point& q : of_b)
      if (p.dot(q) < 0) return true;
  return false;
}

}  // namespace

std::size_t fill_narrow_slots(cv::Mat& labels, int max_gap_pixels) {
  if (max_gap_pixels <= 0) return 0;
  const int radius = (max_gap_pixels + 1) / 2;
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::Mat regions;
  std::vector<int> region_label;
  const int n = label_regions(labels, regions, region_label);
  const std::vector<cv::Rect> boxes = label_boxes(regions, n);
  std::set<std::pair<int, int>> touching;  // regions sharing a wall are not across a slot from each other
  for (const Contact& c : label_contacts(regions)) touching.emplace(c.a, c.b);
  // Every pair of regions that reach a pixel is judged, not only pairs with the first to reach it: where a
  // third building's corner sits between two others, it reaches the ground beside it first.
  cv::Mat first = cv::Mat::zeros(labels.size(), CV_32S), slots = cv::Mat::zeros(labels.size(), CV_8U);
  std::unordered_map<long, std::vector<int>> later;  // pixel (row * cols + col) -> the other regions reaching it
  for (int k = 1; k <= n; ++k) {
    const cv::Rect roi = padded(boxes[k], radius, labels.size());
    cv::Mat own = regions(roi) == k, reach;
    cv::dilate(own, reach, element);
    for (int r = 0; r < roi.height; ++r)
      for (int c = 0; c < roi.width; ++c) {
        const int row = roi.y + r, col = roi.x + c;
        if (!reach.at<uchar>(r, c) || labels.at<int>(row, col)) continue;
        int& f = first.at<int>(row, col);
        if (!f) {
          f = k;
          continue;
        }
        std::vector<int>& others = later[static_cast<long>(row) * labels.cols + col];
        auto across = [&](int o) {
          return touching.count({std::min(o, k), std::max(o, k)}) ? between(regions, row, col, o, k)
                                                                  : opposite(regions, row, col, o, k, radius);
        };
        if (across(f) || std::any_of(others.begin(), others.end(), across)) slots.at<uchar>(row, col) = 255;
        others.push_back(k);
      }
  }
  const std::size_t filled = static_cast<std::size_t>(cv::countNonZero(slots));
  assign_nearest(labels, slots);
  return filled;
}

std::vector<int> label_areas(const cv::Mat& labels, int max_label) {
  std::vector<int> area(max_label + 1, 0);
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    for (int c = 0; c < labels.cols; ++c) ++area[l[c]];
  }
  return area;
}

float NearestDistance::at(int row, int col) {
  constexpr int kSearchLimit = 32;
  if (!whole_.empty()) return whole_.at<float>(row, col);
  auto square = [](long v) { return v * v; };
  long best = std::numeric_limits<long>::max();
  for (int rad = 1; rad <= kSearchLimit; ++rad) {
    const int top = row - rad, bottom = row + rad, left = col - rad, right = col + rad;
    auto scan_row = [&](int y) {
      if (y < 0 || y >= to_.rows) return;
      const uchar* t = to_.ptr<uchar>(y);
      for (int x = std::max(left, 0); x <= std::min(right, to_.cols - 1); ++x)
        if (t[x]) best = std::min(best, square(x - col) + square(y - row));
    };
    auto scan_column = [&](int x) {
      if (x < 0 || x >= to_.cols) return;
      for (int y = std::max(top + 1, 0); y <= std::min(bottom - 1, to_.rows - 1); ++y)
        if (to_.at<uchar>(y, x)) best = std::min(best, square(x - col) + square(y - row));
    };
    scan_row(top), scan_row(bottom), scan_column(left), scan_column(right);
    // Every pixel of the next square is at least rad + 1 away.
    if (best <= square(rad + 1)) return std::sqrt(static_cast<float>(best));
  }
  const cv::Mat not_to = to_ == 0;
  cv::distanceTransform(not_to, whole_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return whole_.at<float>(row, col);
}

}  // namespace citymorph::raster
