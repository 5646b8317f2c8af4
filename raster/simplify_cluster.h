// The raster simplification of one cluster of buildings (the paper's section 2.2): rasterize as a label
// image, close, open, merge by height, polygonize on the pixel cracks. A cluster's result depends only on
// its own buildings.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/city_model.h"
#include "raster/merge.h"
#include "raster/polygonize.h"

namespace citymorph::raster {

// With clustering on, removed pieces of an outline no deeper than this are given back after the opening
// (metres); see crumb_depth.
inline constexpr double kCrumbDepth = 1.5;

struct RasterOptions {
  double pixel = 1;               // PPA
  bool cluster = true;            // closing and merging on
  double cluster_gap = 5;         // T_c
  double feature_size = 5;        // T_f
  double merge_tolerance = 10;    // T_m
  MergeLimit merge_limit = MergeLimit::span;
  std::optional<double> keep_tall;  // a building the opening would erase is kept when at least this tall
  double fill_holes = 25;         // m2: enclosed open ground up to this becomes built
  double min_area = 10;           // m2: pieces smaller than this join a neighbour
  // Pairs of source ids whose buildings the height merge never joins (manual edits: "apart").
  std::vector<std::pair<std::string, std::string>> apart;
  PolygonizeOptions polygonize;
};

// How deep a piece the opening removed may be and still be given back (metres). Without clustering the run
// follows each source outline, so what sticks out no more than the disc's radius comes back: that is the rounding
// of every convex corner of 60 degrees or more, which the opening would otherwise leave as a chamfer.
inline double crumb_depth(const RasterOptions& o) { return o.cluster ? kCrumbDepth : o.feature_size / 2; }

struct ClusterMetrics {
  double area_in = 0, area_out = 0;  // m2, on the metric grid (half a pixel)
  double symmetric_difference = 0;   // m2
  double hausdorff = 0;              // m, over the pixels of the symmetric difference
  std::vector<float> errors;         // distance of every symmetric-difference pixel to the other side
};

struct ClusterResult {
  struct Group {
    std::vector<int> members;  // indices into the cluster's buildings, ascending
    int representative = 0;    // the member whose id the output keeps: largest area, then smallest id
    double height = 0;         // area-weighted over the members
    std::vector<Footprint> pieces;
  };
  struct Gone {
    int member = 0;
    int absorbed_by = -1;  // group index whose building took its ground; -1: removed with the open ground
    double width = 0;      // metres: twice the largest distance from inside it to its outline (pixels)
  };
  std::vector<Group> groups;
  std::vector<Gone> gone;
  std::size_t pixels = 0, closed_pixels = 0, holes_filled = 0, corner_fixes = 0, small_pieces = 0, slot_pixels = 0;
  std::size_t kept_tall = 0, crumbs_restored = 0, merges = 0;
  PolygonizeCounts polygonize;
  ClusterMetrics metrics;
  double seconds_rasterize = 0, seconds_morphology = 0, seconds_merge = 0, seconds_polygonize = 0,
         seconds_metrics = 0;
};

// The raster grid simplify_cluster puts these buildings on: their box, a margin of the larger of T_c and T_f plus
// three pixels.
Grid cluster_grid(const std::vector<const Building*>& buildings, const RasterOptions& o);

ClusterResult simplify_cluster(const std::vector<const Building*>& buildings, const RasterOptions& options);

}  // namespace citymorph::raster
