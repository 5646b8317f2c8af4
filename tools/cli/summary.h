// Per-input statistics for `citymorph info`: what is in the data as read.
#pragma once

#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph {

struct InputSummary {
  std::string file;
  std::size_t features = 0;  // source features read (also those rejected)
  std::size_t polygons = 0;  // polygon parts in the model
  std::size_t holes = 0;
  std::size_t edges = 0;
  std::size_t short_edges = 0;  // shorter than 5 m
  double area = 0;              // m², in the local metric frame
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // local bounding box
  std::size_t with_height = 0;  // polygons with a usable height
  double height_min = 0, height_median = 0, height_max = 0;
};

// One summary per input file (in report.inputs order), then one for all of them together.
std::vector<InputSummary> summarize_inputs(const CityModel& model, const Report& report);

}  // namespace citymorph
