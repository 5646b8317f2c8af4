// The manual edits that act after simplifying (core/edit_stage.h holds them): buildings kept as drawn come back
// into the model, and the simplified buildings give way to them (their overlap is cut off, exactly); buildings to
// merge become one (their exact union, with the area-weighted height), when they touch.
#pragma once

#include <memory>

#include "core/edit_stage.h"
#include "core/pipeline.h"

namespace citymorph::repair {

class AsDrawnStage : public Stage {
 public:
  explicit AsDrawnStage(std::shared_ptr<HeldEdits> held) : held_(std::move(held)) {}
  std::string name() const override { return "as drawn"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::shared_ptr<HeldEdits> held_;
};

}  // namespace citymorph::repair
