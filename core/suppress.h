// Vector suppression (the paper's first stage): drop buildings that are too small or too low.
#pragma once

#include "core/pipeline.h"

namespace citymorph {

// Removes buildings with area < min_area (B_a) or height < min_height (B_h); a low building is
// kept when keep_low_area is set and its area reaches it. Every removal is a fate in the report.
void suppress(CityModel& model, Report& report, const Params& params);

class SuppressStage : public Stage {
 public:
  explicit SuppressStage(Params params) : params_(std::move(params)) {}
  std::string name() const override { return "suppress"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  Params params_;
};

}  // namespace citymorph
