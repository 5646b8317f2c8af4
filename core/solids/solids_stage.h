// The solids stage: plans which buildings become which solid (one per building, or with --solids group one per
// group sharing walls), records each group solid in the report, and leaves the plan in the model for the writers.
// A group that cannot be one manifold solid is written per building, with warning 405 naming its buildings.
#pragma once

#include "core/pipeline.h"

namespace citymorph::solids {

class SolidsStage : public Stage {
 public:
  explicit SolidsStage(bool grouped) : grouped_(grouped) {}
  std::string name() const override { return "solids"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  bool grouped_;
};

// How many solids the plan writes.
std::size_t solid_count(const std::vector<SolidUnit>& plan);

}  // namespace citymorph::solids
