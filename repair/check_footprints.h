// The check stage: removes repeated vertices and validates every footprint as read.
#pragma once

#include "core/pipeline.h"
#include "repair/validate_footprint.h"

namespace citymorph::repair {

enum class OnInvalid {
  reject,  // an invalid footprint is removed and its sources rejected
  report,  // findings only (`info`, `validate`)
};

// Removes repeated vertices (a warning finding) and validates every building.
void check_footprints(CityModel& model, Report& report, OnInvalid on_invalid);

class CheckStage : public Stage {
 public:
  explicit CheckStage(OnInvalid on_invalid) : on_invalid_(on_invalid) {}
  std::string name() const override { return "check"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  OnInvalid on_invalid_;
};

}  // namespace citymorph::repair
