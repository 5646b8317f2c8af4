#include "io/cityjson_check_stage.h"

#include "core/stage_counts.h"
#include "io/cityjson_reader.h"

namespace citymorph::io {

void CityJsonCheckStage::run(CityModel&, Report& report, StageRecord& record) {
  record_counts(record, check_cityjson_solids(path_, params_, report));
}

}  // namespace citymorph::io
