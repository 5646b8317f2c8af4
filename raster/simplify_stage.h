// The raster simplification stage: clusters of reach, each simplified on its own image (in parallel, with a
// result that does not depend on scheduling), then one model again with every source's fate recorded.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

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

// The results of clusters simplified before, by their input (the members' ids, heights and footprints, exactly): an
// editing session re-runs only the clusters an edit changed. A cluster's result depends on nothing else
// (simplify_cluster.h), so a result taken from here is the one a fresh run makes. One cache serves one RasterOptions.
class ClusterCache {
 public:
  struct Entry {
    ClusterResult result;
    std::string failure;  // why the cluster fell back, or empty
  };
  // What a cluster's result depends on: its members' ids, heights and footprints, and the pairs kept apart in it.
  static std::string key(const std::vector<const Building*>& members, const RasterOptions& options);
  std::optional<Entry> find(const std::string& key) const;
  void put(const std::string& key, const Entry& entry);

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, Entry> entries_;
};

class SimplifyStage : public Stage {
 public:
  // `max_memory_mb`: the run is refused (ParamError) when the estimate is above it; unset: the default. `cache`:
  // clusters simplified before are taken from it, the others put in it.
  explicit SimplifyStage(RasterOptions options, unsigned threads = 0, std::optional<double> max_memory_mb = {},
                         std::shared_ptr<ClusterCache> cache = nullptr)
      : options_(options), threads_(threads), max_memory_mb_(max_memory_mb), cache_(std::move(cache)) {}
  std::string name() const override { return "simplify"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  RasterOptions options_;
  unsigned threads_;  // 0: one per core
  std::optional<double> max_memory_mb_;
  std::shared_ptr<ClusterCache> cache_;
};

}  // namespace citymorph::raster
