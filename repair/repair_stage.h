// Repair between buildings (the paper's vector stage). One repair of a set of buildings: vertex-to-vertex and
// vertex-to-edge snapping (repair/snap.h), noding in one arrangement (repair/partition.h) so shared walls have the
// same vertices on both sides and overlaps go to the taller building, corner-only contacts opened to a gap of
// T_gap (repair/openings.h), near T-joints inserted and near vertices merged (repair/t_joints.h), and the result
// rounded to the 1 mm output grid without new T-joints (repair/grid_round.h). Constructed points (centroids,
// projections, intersections) are exact (EPECK). A building that snapping would make invalid keeps its shape
// before snapping.
//
// The stage runs that repair only where something is wrong (the buildings in an error and their neighbours within
// T_gap), in rounds on what is still wrong, then widens by a cut the gaps still narrower than T_gap.
#pragma once

#include <memory>

#include "core/pipeline.h"
#include "repair/repair_counts.h"
#include "repair/validate/partition.h"

namespace citymorph::repair {

// One repair of every building of the model (no matter whether it is in an error).
RepairCounts repair_buildings(CityModel& model, Report& report, double tolerance);

// `threads`: groups repaired at once (0: one per core); the result is the same for any number. `checks` keeps the
// partition's pair checks from round to round, and for a ValidateStage after it.
class RepairStage : public Stage {
 public:
  explicit RepairStage(double tolerance, unsigned threads = 0,
                       std::shared_ptr<validate::PairChecks> checks = std::make_shared<validate::PairChecks>())
      : tolerance_(tolerance), threads_(threads), checks_(std::move(checks)) {}
  std::string name() const override { return "repair"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  double tolerance_;
  unsigned threads_;
  std::shared_ptr<validate::PairChecks> checks_;
};

}  // namespace citymorph::repair
