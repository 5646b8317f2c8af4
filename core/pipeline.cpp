#include "core/pipeline.h"

#include <chrono>
#include <new>

namespace citymorph {
namespace {

ExitCode failure_code(StageRole role) {
  switch (role) {
    case StageRole::input: return exit_input;
    case StageRole::output: return exit_output;
    case StageRole::work: return exit_internal;
  }
  return exit_internal;
}

}  // namespace

Ticker Stage::ticker(std::string unit) const {
  Progress* progress = progress_;
  if (!progress) return {};
  return [progress, unit = std::move(unit)](std::size_t done, std::size_t total) {
    progress->advance(done, total, unit);
  };
}

Pipeline& Pipeline::add(std::unique_ptr<Stage> stage) {
  stages_.push_back(std::move(stage));
  return *this;
}

std::vector<std::string> Pipeline::stage_names() const {
  std::vector<std::string> names;
  for (const auto& s : stages_) names.push_back(s->name());
  return names;
}

void Pipeline::run(CityModel& model, Report& report, Progress* progress) const {
  check_params(params_);
  for (const auto& stage : stages_) stage->check();
  report.params = params_;
  for (const auto& stage : stages_) {
    StageRecord record;
    record.name = stage->name();
    stage->progress_ = progress;
    if (progress) progress->stage_started(record.name);
    const auto start = std::chrono::steady_clock::now();
    try {
      stage->run(model, report, record);
    } catch (const StageError&) {
      throw;
    } catch (const ParamError& e) {
      throw StageError(record.name, exit_usage, e.what());
    } catch (const InputError& e) {
      throw StageError(record.name, exit_input, e.what());
    } catch (const std::logic_error& e) {
      throw StageError(record.name, exit_internal, e.what());
    } catch (const std::bad_alloc& e) {
      throw StageError(record.name, exit_internal, e.what());
    } catch (const std::runtime_error& e) {
      throw StageError(record.name, failure_code(stage->role()), e.what());
    } catch (const std::exception& e) {
      throw StageError(record.name, exit_internal, e.what());
    }
    record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    record.after = model_stats(model);
    if (progress) progress->stage_finished(record, model);
    report.stages.push_back(std::move(record));
  }
}

}  // namespace citymorph
