// Vector suppression (the paper's first stage): drop buildings that are too small or too low.
#pragma once

#include <functional>

#include "core/pipeline.h"

namespace citymorph {

// Removes buildings with area < min_area (B_a) or height < min_height (B_h); a low building is
// kept when keep_low_area is set and its area reaches it. Every removal is a fate in the report.
void suppress(CityModel& model, Report& report, const Params& params);

// The influence region: buildings whose centroid `inside` rejects are suppressed with the rule "region", the
// measured value (`measure`, e.g. the distance to the centre) against `threshold`, and `reason`. Returns how many.
std::size_t suppress_outside(CityModel& model, Report& report, const std::function<bool(const Point&)>& inside,
                             const std::function<std::optional<double>(const Point&)>& measure, std::optional<double> threshold,
                             const std::string& reason);

class SuppressStage : public Stage {
 public:
  explicit SuppressStage(Params params) : params_(std::move(params)) {}
  std::string name() const override { return "suppress"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  Params params_;
};

}  // namespace citymorph
