#include "raster/simplify_cluster.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "core/edits.h"
#include "core/fault_injection.h"
#include "core/geometry_stats.h"
#include "raster/grid.h"
#include "raster/labels.h"
#include "raster/merge.h"

namespace citymorph::raster {
namespace {

constexpr int kMaxSlotPasses = 64;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

CGAL::Bbox_2 box_of(const std::vector<const Building*>& buildings) {
  CGAL::Bbox_2 box = buildings.front()->footprint.outer_boundary().bbox();
  for (const Building* b : buildings) box += b->footprint.outer_boundary().bbox();
  return box;
}

// Regions smaller than `min_pixels` join the neighbouring label they share most sides with; one without
// a neighbour is dropped when its label has a larger region. Returns how many regions changed.
std::size_t absorb_small_regions(cv::Mat& labels, int min_pixels) {
  cv::Mat regions;
  std::vector<int> region_label;
  const int n = label_regions(labels, regions, region_label);
  const std::vector<int> area = label_areas(regions, n);
  std::map<int, int> largest;  // label -> largest region area
  for (int r = 1; r <= n; ++r) largest[region_label[r]] = std::max(largest[region_label[r]], area[r]);
  std::vector<int> best(n + 1, 0), best_length(n + 1, 0);
  for (const Contact& c : label_contacts(regions)) {
    if (c.length > best_length[c.a] || (c.length == best_length[c.a] && c.b < best[c.a]))
      best[c.a] = c.b, best_length[c.a] = c.length;
    if (c.length > best_length[c.b] || (c.length == best_length[c.b] && c.a < best[c.b]))
      best[c.b] = c.a, best_length[c.b] = c.length;
  }
  std::vector<int> to(n + 1, -1);
  std::size_t changed = 0;
  for (int r = 1; r <= n; ++r) {
    if (area[r] >= min_pixels) continue;
    if (best[r] && area[best[r]] >= min_pixels) {
      to[r] = region_label[best[r]];
    } else if (!best[r] && largest[region_label[r]] > area[r]) {
      to[r] = 0;
    } else {
      continue;
    }
    ++changed;
  }
  if (!changed) return 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x)
      if (const int r = regions.at<int>(y, x); r && to[r] >= 0) labels.at<int>(y, x) = to[r];
  return changed;
}

ClusterMetrics compare(const std::vector<const Building*>& inputs, const std::vector<const Footprint*>& outputs,
                       const Grid& coarse) {
  Grid g = coarse;
  g.pixel = coarse.pixel / 2;
  g.cols = coarse.cols * 2;
  g.rows = coarse.rows * 2;
  cv::Mat in = cv::Mat::zeros(g.rows, g.cols, CV_8U), out = cv::Mat::zeros(g.rows, g.cols, CV_8U);
  for (const Building* b : inputs) scan_footprint(b->footprint, g, [&](int r, int c) { in.at<uchar>(r, c) = 255; });
  for (const Footprint* f : outputs) scan_footprint(*f, g, [&](int r, int c) { out.at<uchar>(r, c) = 255; });
  ClusterMetrics m;
  // Only the box of what is built, in or out, matters (the nearest pixel of one side is inside it).
  const cv::Mat built = in | out;
  if (!cv::countNonZero(built)) return m;
  const cv::Rect box = cv::boundingRect(built);
  in = in(box), out = out(box);
  const double cell = g.pixel * g.pixel;
  const int count_in = cv::countNonZero(in), count_out = cv::countNonZero(out);
  m.area_in = count_in * cell;
  m.area_out = count_out * cell;
  // The pixels of one side only, each with its distance to the other side: first those only in, then those only
  // out, each in row order.
  std::size_t only = 0;
  auto distances = [&](const cv::Mat& from, const cv::Mat& to, bool other_empty) {
    NearestDistance nearest(to);
    for (int r = 0; r < from.rows; ++r) {
      const uchar* f = from.ptr<uchar>(r);
      const uchar* t = to.ptr<uchar>(r);
      for (int c = 0; c < from.cols; ++c) {
        if (!f[c] || t[c]) continue;
        ++only;
        if (other_empty) {
          m.hausdorff = std::numeric_limits<double>::infinity();
          continue;
        }
        const float e = nearest.at(r, c) * static_cast<float>(g.pixel);
        m.errors.push_back(e);
        m.hausdorff = std::max(m.hausdorff, static_cast<double>(e));
      }
    }
  };
  distances(in, out, count_out == 0);
  distances(out, in, count_in == 0);
  m.symmetric_difference = static_cast<double>(only) * cell;
  return m;
}

// The label image of the cluster: where footprints overlap the taller building takes the pixel, then the earlier.
cv::Mat rasterize(const std::vector<const Building*>& buildings, const Grid& grid) {
  cv::Mat labels = cv::Mat::zeros(grid.rows, grid.cols, CV_32S);
  for (std::size_t k = 0; k < buildings.size(); ++k)
    scan_footprint(buildings[k]->footprint, grid, [&](int r, int c) {
      int& l = labels.at<int>(r, c);
      if (!l || buildings[l - 1]->height < buildings[k]->height) l = static_cast<int>(k) + 1;
    });
  return labels;
}

// Closing (clustering on), the two openings, small courtyards filled.
void morphology(cv::Mat& labels, const std::vector<const Building*>& buildings, const RasterOptions& o,
                ClusterResult& result) {
  if (o.cluster) result.closed_pixels = close_labels(labels, disc(o.cluster_gap, o.pixel));
  std::vector<bool> keep(buildings.size() + 1, false);
  for (std::size_t k = 0; k < buildings.size(); ++k) keep[k + 1] = o.keep_tall && buildings[k]->height >= *o.keep_tall;
  const OpeningCounts opening = open_labels(labels, disc(o.feature_size, o.pixel), crumb_depth(o) / o.pixel, keep);
  result.kept_tall = opening.kept_tall;
  result.crumbs_restored = opening.crumbs_restored;
  result.holes_filled = fill_small_holes(labels, static_cast<int>(std::floor(o.fill_holes / (o.pixel * o.pixel))));
}

// The merge groups whose members still have pixels, as output groups: the members left, their area-weighted
// height (again without the members that vanished), and the representative whose id the output keeps (largest
// area, then smallest id). `group_of[label]` becomes the output group + 1 of every surviving label.
void output_groups(const std::vector<MergeGroup>& groups, const std::vector<int>& pixels,
                   const std::vector<const Building*>& buildings, const std::vector<double>& area,
                   std::vector<int>& group_of, ClusterResult& result) {
  for (const MergeGroup& g : groups) {
    std::vector<int> alive;
    for (int m : g.members)
      if (pixels[m + 1]) alive.push_back(m);
    if (alive.empty()) continue;
    ClusterResult::Group out;
    out.members = alive;
    out.height = g.height;
    if (alive.size() != g.members.size()) {
      double a = 0, ah = 0;
      for (int m : alive) a += area[m], ah += area[m] * buildings[m]->height;
      out.height = a > 0 ? ah / a : buildings[alive.front()]->height;
    }
    out.representative = alive.front();
    for (int m : alive)
      if (area[m] > area[out.representative] ||
          (area[m] == area[out.representative] && buildings[m]->id < buildings[out.representative]->id))
        out.representative = m;
    result.merges += alive.size() - 1;
    for (int m : alive) group_of[m + 1] = static_cast<int>(result.groups.size()) + 1;
    result.groups.push_back(std::move(out));
  }
}

// Labels left without pixels are gone: absorbed by the group that holds most of their ground, or removed; each
// with its width (twice the largest distance from inside its source pixels to their outline).
void record_gone(const cv::Mat& source, const cv::Mat& labels, const std::vector<int>& pixels,
                 const std::vector<int>& group_of, double pixel, ClusterResult& result) {
  const int n = static_cast<int>(pixels.size()) - 1;
  std::vector<std::map<int, int>> takers(n + 1);  // vanished label -> group -> pixels of its ground
  for (int r = 0; r < source.rows; ++r)
    for (int c = 0; c < source.cols; ++c)
      if (const int k = source.at<int>(r, c); k && !pixels[k])
        if (const int l = labels.at<int>(r, c)) ++takers[k][group_of[l] - 1];
  const std::vector<cv::Rect> source_boxes = label_boxes(source, n);
  for (int k = 0; k < n; ++k) {
    if (pixels[k + 1]) continue;
    ClusterResult::Gone gone{k, -1, 0};
    if (!source_boxes[k + 1].empty()) {
      const cv::Rect roi = (source_boxes[k + 1] + cv::Size(2, 2)) - cv::Point(1, 1);  // one pixel of ground around
      cv::Mat own = source(roi & cv::Rect(0, 0, source.cols, source.rows)) == k + 1, inside;
      cv::distanceTransform(own, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      double most_inside = 0;
      cv::minMaxLoc(inside, nullptr, &most_inside);
      gone.width = 2 * most_inside * pixel;
    }
    int most = 0;
    for (const auto& [g, count] : takers[k + 1])
      if (count > most) gone.absorbed_by = g, most = count;
    result.gone.push_back(gone);
  }
}

// The members kept apart by the options' source pairs, as pairs of member indices.
std::vector<std::pair<int, int>> apart_members(const std::vector<const Building*>& buildings, const RasterOptions& o) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(buildings.size());
  for (const auto& [first, second] : o.apart)
    for (int a = 0; a < n; ++a)
      if (holds_source(*buildings[a], first))
        for (int b = 0; b < n; ++b)
          if (b != a && holds_source(*buildings[b], second)) out.emplace_back(a, b);
  return out;
}

// Merging by height (clustering on; otherwise every building its own group), then the image relabelled by group.
void merge(cv::Mat& labels, const cv::Mat& source, const std::vector<const Building*>& buildings,
           const std::vector<double>& area, const RasterOptions& o, ClusterResult& result) {
  const int n = static_cast<int>(buildings.size());
  const std::vector<int> pixels = label_areas(labels, n);
  std::vector<MergeGroup> groups;
  if (o.cluster) {
    std::vector<MergeItem> items(n);
    for (int k = 0; k < n; ++k) items[k] = {buildings[k]->id, area[k], buildings[k]->height};
    groups = merge_by_height(items, label_contacts(labels), o.merge_tolerance, o.merge_limit, apart_members(buildings, o));
  } else {
    for (int k = 0; k < n; ++k) groups.push_back({{k}, buildings[k]->height});
  }
  std::vector<int> group_of(n + 1, 0);
  output_groups(groups, pixels, buildings, area, group_of, result);
  record_gone(source, labels, pixels, group_of, o.pixel, result);
  for (int r = 0; r < labels.rows; ++r)
    for (int c = 0; c < labels.cols; ++c) {
      int& l = labels.at<int>(r, c);
      l = group_of[l];
    }
}

// Clean-up that makes the groups polygonizable (corner contacts, small pieces, narrow slots), then the
// polygons traced on the pixel cracks, each piece to its group.
void polygonize_groups(cv::Mat& labels, const Grid& grid, const std::vector<const Building*>& buildings,
                       const RasterOptions& o, ClusterResult& result) {
  const int min_pixels = static_cast<int>(std::ceil(o.min_area / (o.pixel * o.pixel)));
  for (int pass = 0; pass < 4; ++pass) {
    result.corner_fixes += resolve_corner_contacts(labels);
    const std::size_t small = absorb_small_regions(labels, min_pixels);
    result.small_pieces += small;
    if (!small) break;
  }
  // The opening can cut a thin bridge and leave its two ends a pixel apart: slots narrower than the gap
  // tolerance between any two pieces fill, so the pieces touch (a shared wall) instead. Filling one slot can
  // leave a narrower one beside it, so passes go on until none fills (nyc-osm at a 4 m gap needs up to 8; the
  // cap only bounds the loop).
  const int max_gap = static_cast<int>(std::ceil(o.polygonize.clearance / o.pixel)) - 1;
  for (int pass = 0; pass < kMaxSlotPasses; ++pass) {
    const std::size_t filled = fill_narrow_slots(labels, max_gap);
    result.slot_pixels += filled;
    result.corner_fixes += resolve_corner_contacts(labels);
    if (!filled) break;
  }
  cv::Mat regions;
  std::vector<int> region_group;
  const int n_regions = label_regions(labels, regions, region_group);
  std::vector<Point> sources;
  std::vector<Segment> walls;
  auto add_ring = [&](const Ring& ring) {
    for (const Point& p : ring.container()) sources.push_back(p);
    for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e) walls.push_back(*e);
  };
  for (const Building* b : buildings) {
    for_each_ring(b->footprint, add_ring);
  }
  std::vector<Footprint> footprints =
      polygonize(regions, n_regions, grid, sources, o.polygonize, result.polygonize, walls);
  for (int r = 1; r <= n_regions; ++r)
    if (!footprints[r].outer_boundary().is_empty())
      result.groups[region_group[r] - 1].pieces.push_back(std::move(footprints[r]));
}

}  // namespace

Grid cluster_grid(const std::vector<const Building*>& buildings, const RasterOptions& o) {
  const int pad = static_cast<int>(std::ceil(std::max(o.cluster_gap, o.feature_size) / o.pixel)) + 3;
  return grid_around(box_of(buildings), o.pixel, pad);
}

ClusterResult simplify_cluster(const std::vector<const Building*>& buildings, const RasterOptions& o) {
  std::vector<int> ids;
  for (const Building* b : buildings) ids.push_back(b->id);
  fault_injection::check(fault_injection::Site::simplify_cluster, ids);
  ClusterResult result;
  auto t = Clock::now();
  const Grid grid = cluster_grid(buildings, o);
  cv::Mat labels = rasterize(buildings, grid);
  const cv::Mat source = labels.clone();
  std::vector<double> area;
  for (const Building* b : buildings) area.push_back(footprint_area(b->footprint));
  result.pixels = static_cast<std::size_t>(cv::countNonZero(labels));
  result.seconds_rasterize = since(t);

  t = Clock::now();
  morphology(labels, buildings, o, result);
  result.seconds_morphology = since(t);

  t = Clock::now();
  merge(labels, source, buildings, area, o, result);
  result.seconds_merge = since(t);

  t = Clock::now();
  polygonize_groups(labels, grid, buildings, o, result);
  result.seconds_polygonize = since(t);

  t = Clock::now();
  std::vector<const Footprint*> outputs;
  for (const ClusterResult::Group& g : result.groups)
    for (const Footprint& f : g.pieces) outputs.push_back(&f);
  result.metrics = compare(buildings, outputs, grid);
  result.seconds_metrics = since(t);
  return result;
}

}  // namespace citymorph::raster
