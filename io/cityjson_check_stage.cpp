#include "io/cityjson_check_stage.h"

#include "io/cityjson_reader.h"

namespace citymorph::io {

void CityJsonCheckStage::run(CityModel&, Report& report, StageRecord& record) {
  const SolidsChecked checked = check_cityjson_solids(path_, params_, report);
  record.counts["solids"] = static_cast<double>(checked.solids);
  record.counts["volume_m3"] = checked.volume;
}

}  // namespace citymorph::io
