#include "core/pipeline.h"

#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <new>

#include "core/parallel.h"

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

namespace {

// Runs one stage, timed; an exception leaving it becomes a StageError with the exit code of its role.
void run_stage(Stage& stage, CityModel& model, Report& report, StageRecord& record) {
  const auto start = std::chrono::steady_clock::now();
  try {
    stage.run(model, report, record);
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
    throw StageError(record.name, failure_code(stage.role()), e.what());
  } catch (const std::exception& e) {
    throw StageError(record.name, exit_internal, e.what());
  }
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The watcher as one of several stages running at once sees it: one call at a time, and before this stage's news
// the watcher is told it is this stage's (the display names the stage whose count it shows).
class SharedProgress : public Progress {
 public:
  SharedProgress(Progress& inner, std::mutex& mutex, const std::string*& current, std::string stage)
      : inner_(inner), mutex_(mutex), current_(current), stage_(std::move(stage)) {}
  void advance(std::size_t done, std::size_t total, const std::string& unit) override {
    std::lock_guard lock(mutex_);
    if (current_ != &stage_) inner_.stage_started(stage_), current_ = &stage_;
    inner_.advance(done, total, unit);
  }

 private:
  Progress& inner_;
  std::mutex& mutex_;
  const std::string*& current_;
  std::string stage_;
};

// A writer's own report: all the report holds so far but its findings and outputs, which the writer adds and
// which are gathered back (the sources, read for the height sources and fates CityJSON writes, are not).
Report output_scratch(const Report& report) {
  Report r = report;
  r.findings.clear();
  r.outputs.clear();
  return r;
}

}  // namespace

void Pipeline::run(CityModel& model, Report& report, Progress* progress) const {
  check_params(params_);
  for (const auto& stage : stages_) stage->check();
  report.params = params_;
  for (std::size_t i = 0; i < stages_.size();) {
    if (progress && progress->stop_requested()) throw RunStopped(stages_[i]->name());
    std::size_t end = i + 1;  // stages [i, end) run together: consecutive ones that read the model only
    auto fresh = [&](std::size_t k) {  // not a second writer of the same file
      for (std::size_t j = i; j < k; ++j)
        if (stages_[j]->name() == stages_[k]->name()) return false;
      return true;
    };
    if (stages_[i]->concurrent())
      while (end < stages_.size() && stages_[end]->concurrent() && fresh(end)) ++end;
    if (end == i + 1) {
      Stage& stage = *stages_[i];
      StageRecord record;
      record.name = stage.name();
      stage.progress_ = progress;
      if (progress) progress->stage_started(record.name);
      run_stage(stage, model, report, record);
      record.after = model_stats(model);
      if (progress) progress->stage_finished(record, model);
      report.stages.push_back(std::move(record));
      i = end;
      continue;
    }
    // Several at once, each with its own record and its own scratch report; gathered in their order.
    const std::size_t n = end - i;
    std::vector<StageRecord> records(n);
    std::vector<Report> scratch;
    std::vector<std::exception_ptr> failures(n);
    std::mutex mutex;
    const std::string* current = nullptr;
    std::vector<std::unique_ptr<SharedProgress>> shared;
    for (std::size_t k = 0; k < n; ++k) {
      records[k].name = stages_[i + k]->name();
      scratch.push_back(output_scratch(report));
      shared.push_back(progress ? std::make_unique<SharedProgress>(*progress, mutex, current, records[k].name) : nullptr);
      stages_[i + k]->progress_ = shared.back().get();
    }
    parallel_for(n, static_cast<unsigned>(n), [&](std::size_t k) {
      try {
        run_stage(*stages_[i + k], model, scratch[k], records[k]);
      } catch (...) {
        failures[k] = std::current_exception();
      }
    });
    const ModelStats after = model_stats(model);
    for (std::size_t k = 0; k < n; ++k) {
      for (Finding& f : scratch[k].findings) report.findings.push_back(std::move(f));
      for (OutputRecord& o : scratch[k].outputs) report.outputs.push_back(std::move(o));
      if (failures[k]) std::rethrow_exception(failures[k]);
      records[k].after = after;
      if (progress) progress->stage_started(records[k].name), progress->stage_finished(records[k], model);
      report.stages.push_back(std::move(records[k]));
    }
    i = end;
  }
}

}  // namespace citymorph
