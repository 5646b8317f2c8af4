// The raster simplification stage: clusters of reach, each simplified on its own image (in parallel, with a
// result that does not depend on scheduling), then one model again with every source's fate recorded.
#pragma once

#include "core/pipeline.h"
#include "raster/simplify_cluster.h"

namespace citymorph::raster {

RasterOptions raster_options(const Params& params);

// What the raster stage will take before it takes it: the pixels of each cluster's raster, as simplify_cluster
// sizes them, and the peak memory of running the largest ones at once.
struct RasterEstimate {
  std::size_t clusters = 0;
  std::size_t largest_pixels = 0;    // the largest cluster's raster
  std::size_t largest_buildings = 0;  // in that cluster
  int largest_cols = 0, largest_rows = 0;
  double model_bytes = 0;            // the model's share (does not shrink with the pixel)
  double peak_bytes = 0;             // the rasters of the `threads` largest clusters at once, and the model
  double seconds = 0;                // the stage's time: its pixels shared by the threads, at least the largest
};
RasterEstimate estimate_raster(const CityModel& model, const std::vector<std::vector<std::size_t>>& clusters,
                               const RasterOptions& options, unsigned threads);

// Half of the machine's physical memory, in MB (the default of --max-memory); 4096 when unknown.
double default_max_memory_mb();

class SimplifyStage : public Stage {
 public:
  // `max_memory_mb`: the run is refused (ParamError) when the estimate is above it; unset: the default.
  explicit SimplifyStage(RasterOptions options, unsigned threads = 0, std::optional<double> max_memory_mb = {})
      : options_(options), threads_(threads), max_memory_mb_(max_memory_mb) {}
  std::string name() const override { return "simplify"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  RasterOptions options_;
  unsigned threads_;  // 0: one per core
  std::optional<double> max_memory_mb_;
};

}  // namespace citymorph::raster
