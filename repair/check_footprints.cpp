#include "repair/check_footprints.h"

namespace citymorph::repair {

void check_footprints(CityModel& model, Report& report, OnInvalid on_invalid) {
  std::vector<Building> kept;
  kept.reserve(model.buildings.size());
  for (Building& b : model.buildings) {
    std::vector<std::string> ids;
    for (const SourceRef& s : b.sources) ids.push_back(s.feature);
    const std::vector<Problem> problems = validate_footprint(b.footprint);
    remove_repeated_vertices(b.footprint);
    for (const Problem& p : problems) {
      Finding f{p.code, code_info(p.code).severity, {}, ids, {b.id}, p.location, p.measured, std::nullopt,
                p.message};
      if (on_invalid == OnInvalid::reject && f.severity == Severity::error)
        report.reject_parts(b.sources, f);
      else
        report.findings.push_back(f);
    }
    if (is_valid(problems) || on_invalid == OnInvalid::report) kept.push_back(std::move(b));
  }
  model.buildings = std::move(kept);
}

void CheckStage::run(CityModel& model, Report& report, StageRecord& record) {
  const std::size_t before = model.buildings.size();
  check_footprints(model, report, on_invalid_);
  record.counts["invalid_removed"] = static_cast<double>(before - model.buildings.size());
}

}  // namespace citymorph::repair
