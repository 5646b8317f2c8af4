// The raster simplification stage: clusters of reach, each simplified on its own image (in parallel, with a
// result that does not depend on scheduling), then one model again with every source's fate recorded.
#pragma once

#include "core/pipeline.h"
#include "raster/simplify_cluster.h"

namespace citymorph::raster {

RasterOptions raster_options(const Params& params);

class SimplifyStage : public Stage {
 public:
  explicit SimplifyStage(RasterOptions options, unsigned threads = 0) : options_(options), threads_(threads) {}
  std::string name() const override { return "simplify"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  RasterOptions options_;
  unsigned threads_;  // 0: one per core
};

}  // namespace citymorph::raster
