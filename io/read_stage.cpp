#include "io/read_stage.h"

namespace citymorph::io {

void ReadStage::check() const {
  if (paths_.empty()) throw ParamError("give at least one input file");
}

void ReadStage::run(CityModel& model, Report& report, StageRecord& record) {
  model = read_footprints(paths_, params_, report, heights_, ticker("features"));
  record.counts["features"] = static_cast<double>(report.sources().size());
  record.counts["rejected"] = static_cast<double>(report.count(FateKind::rejected));
}

}  // namespace citymorph::io
