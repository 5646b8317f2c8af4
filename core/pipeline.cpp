#include "core/pipeline.h"

#include <chrono>

namespace citymorph {

void run_pipeline(const std::vector<std::unique_ptr<Stage>>& stages, CityModel& model, Report& report) {
  for (const auto& stage : stages) {
    StageRecord record;
    record.name = stage->name();
    const auto start = std::chrono::steady_clock::now();
    stage->run(model, report, record);
    record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    record.after = model_stats(model);
    report.stages.push_back(std::move(record));
  }
}

}  // namespace citymorph
