#include "tools/cli/summary.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace citymorph {
namespace {

struct Accumulator {
  InputSummary s;
  std::vector<double> heights;
  bool has_box = false;

  void add(const Building& b) {
    ++s.polygons;
    s.holes += b.footprint.number_of_holes();
    s.edges += edge_count(b.footprint);
    s.short_edges += short_edge_count(b.footprint);
    s.area += footprint_area(b.footprint);
    if (std::isfinite(b.height)) heights.push_back(b.height);
    if (b.footprint.outer_boundary().is_empty()) return;
    const auto box = b.footprint.outer_boundary().bbox();
    if (!has_box) {
      s.min_x = box.xmin(), s.min_y = box.ymin(), s.max_x = box.xmax(), s.max_y = box.ymax();
      has_box = true;
    }
    s.min_x = std::min(s.min_x, box.xmin());
    s.min_y = std::min(s.min_y, box.ymin());
    s.max_x = std::max(s.max_x, box.xmax());
    s.max_y = std::max(s.max_y, box.ymax());
  }

  InputSummary finish() {
    std::sort(heights.begin(), heights.end());
    s.with_height = heights.size();
    if (!heights.empty()) {
      s.height_min = heights.front();
      s.height_max = heights.back();
      const std::size_t n = heights.size();
      s.height_median = n % 2 ? heights[n / 2] : (heights[n / 2 - 1] + heights[n / 2]) / 2;
    }
    return s;
  }
};

}  // namespace

std::vector<InputSummary> summarize_inputs(const CityModel& model, const Report& report) {
  std::map<std::string, Accumulator> by_file;
  Accumulator all;
  all.s.file = "(all inputs)";
  for (const SourceRecord& src : report.sources()) {
    ++by_file[src.file].s.features;
    ++all.s.features;
  }
  for (const Building& b : model.buildings) {
    by_file[report.source(b.sources.front().feature).file].add(b);
    all.add(b);
  }
  std::vector<InputSummary> out;
  for (const InputRecord& in : report.inputs) {
    Accumulator& a = by_file[in.path];
    a.s.file = in.path;
    out.push_back(a.finish());
  }
  out.push_back(all.finish());
  return out;
}

}  // namespace citymorph
