#include "repair/validate/check_stage.h"

namespace citymorph::validate {

void check_footprints(CityModel& model, Report& report) {
  for (Building& b : model.buildings) {
    for (const Problem& p : validate_footprint(b.footprint)) report.findings.push_back(problem_finding(b, p));
    remove_repeated_vertices(b.footprint);
  }
}

void CheckStage::run(CityModel& model, Report& report, StageRecord& record) {
  const std::size_t before = report.error_count();
  check_footprints(model, report);
  record.counts["errors"] = static_cast<double>(report.error_count() - before);
}

}  // namespace citymorph::validate
