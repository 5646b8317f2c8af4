// The vector baseline the paper compares against (--simplify dp): every ring of every footprint simplified on its
// own with Douglas-Peucker. Shared walls are not kept conforming (the repair stage that follows has to mend them).
#pragma once

#include "core/pipeline.h"

namespace citymorph::repair {

// The ring simplified with `tolerance`, or nullopt when that would leave it invalid.
std::optional<Ring> simplify_ring(const Ring& ring, double tolerance);

class DpStage : public Stage {
 public:
  explicit DpStage(double tolerance) : tolerance_(tolerance) {}
  std::string name() const override { return "simplify"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  double tolerance_;
};

}  // namespace citymorph::repair
