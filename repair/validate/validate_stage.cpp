#include "repair/validate/validate_stage.h"

#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"

namespace citymorph::validate {

std::size_t validate_model(const CityModel& model, Report& report, double gap_tolerance, unsigned threads,
                           PairChecks* checks) {
  const std::size_t errors_before = report.error_count();
  CityModel valid;
  for (const Building& b : model.buildings) {
    const std::vector<Problem> problems = validate_footprint(b.footprint);
    for (const Problem& p : problems) report.findings.push_back(problem_finding(b, p));
    if (is_valid(problems)) {
      valid.buildings.push_back(b);
      remove_repeated_vertices(valid.buildings.back().footprint);
    }
  }
  for (Finding& f : validate_partition(valid, gap_tolerance, threads, checks)) report.findings.push_back(std::move(f));
  return report.error_count() - errors_before;
}

void ValidateStage::run(CityModel& model, Report& report, StageRecord& record) {
  report.validation_errors = validate_model(model, report, gap_tolerance_, threads_, checks_.get());
  if (checks_) *checks_ = PairChecks();  // nothing checks the partition after this stage: the memory goes
  record.counts["errors"] = static_cast<double>(*report.validation_errors);
}

}  // namespace citymorph::validate
