// Input sanitising, right after reading: repeated vertices removed, invalid footprints repaired with the
// even-odd rule (spikes, self-intersections, holes outside or touching their shell, nested holes), exact
// duplicate buildings merged. Every fix is a finding on that building.
#pragma once

#include "core/pipeline.h"

namespace citymorph::repair {

struct SanitizeCounts {
  std::size_t repeated_vertices = 0;
  std::size_t repaired = 0;    // invalid footprints made valid
  std::size_t split = 0;       // extra buildings created by a repair that gave several polygons
  std::size_t collapsed = 0;   // invalid footprints with nothing left: rejected
  std::size_t duplicates = 0;  // merged into an identical building
};

SanitizeCounts sanitize(CityModel& model, Report& report);

class SanitizeStage : public Stage {
 public:
  std::string name() const override { return "sanitize"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;
};

}  // namespace citymorph::repair
