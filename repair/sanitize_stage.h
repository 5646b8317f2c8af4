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

  // The stage's record's counts (core/stage_counts.h).
  template <typename F>
  void each(F&& f) const {
    f("repeated_vertices_removed", static_cast<double>(repeated_vertices));
    f("repaired", static_cast<double>(repaired));
    f("split_pieces", static_cast<double>(split));
    f("collapsed_rejected", static_cast<double>(collapsed));
    f("duplicates_merged", static_cast<double>(duplicates));
  }
};

SanitizeCounts sanitize(CityModel& model, Report& report);

class SanitizeStage : public Stage {
 public:
  std::string name() const override { return "sanitize"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;
};

}  // namespace citymorph::repair
