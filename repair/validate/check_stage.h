// The check stage of `citymorph info`: removes repeated vertices and reports every footprint's problems
// as findings, keeping all buildings (the conversion repairs them instead: repair/sanitize_stage.h).
#pragma once

#include "core/pipeline.h"
#include "repair/validate/footprint.h"

namespace citymorph::validate {

void check_footprints(CityModel& model, Report& report);

class CheckStage : public Stage {
 public:
  std::string name() const override { return "check"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;
};

}  // namespace citymorph::validate
