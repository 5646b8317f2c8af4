// The validator over a whole model, bottom-up: every footprint (1xx, 2xx), then the partition
// between the footprints that are valid (3xx). Findings only; the model is not changed.
#pragma once

#include <memory>

#include "core/pipeline.h"
#include "repair/validate/partition.h"

namespace citymorph::validate {

// Adds one finding per problem; returns the number of error findings added. The partition is checked on up to
// `threads` threads (0: one per core); the findings do not depend on them. With `checks`, as validate_partition.
std::size_t validate_model(const CityModel& model, Report& report, double gap_tolerance, unsigned threads = 0,
                           PairChecks* checks = nullptr);

// Records the errors it finds in report.validation_errors: the writers of solids read it. `checks`: the pair
// checks the repair stage before it kept (the pairs it left unchanged are not checked again).
class ValidateStage : public Stage {
 public:
  explicit ValidateStage(double gap_tolerance, unsigned threads = 0, std::shared_ptr<PairChecks> checks = nullptr)
      : gap_tolerance_(gap_tolerance), threads_(threads), checks_(std::move(checks)) {}
  std::string name() const override { return "validate"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  double gap_tolerance_;
  unsigned threads_;
  std::shared_ptr<PairChecks> checks_;
};

}  // namespace citymorph::validate
