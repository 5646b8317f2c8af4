// The stage runner. A stage has one lifecycle: its options are checked before any stage runs, then it runs
// (reading and changing the CityModel, appending to the Report) and records its counts. The runner times every
// stage and records the model's statistics after it. Which stages a command runs, in which order, is declared in
// one place: the pipeline facade (tools/pipeline/convert_pipeline.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/errors.h"
#include "core/progress.h"
#include "core/report.h"

namespace citymorph {

// What a stage does decides the exit code of an error leaving it: an input stage's is an input error (3), an
// output stage's an output error (4), any other stage's an internal error (1). A ParamError is a usage error (2)
// and an InputError an input error wherever they come from; a std::logic_error is always a bug (1).
enum class StageRole { input, work, output };

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string name() const = 0;
  virtual StageRole role() const { return StageRole::work; }
  // What only this stage can check before anything runs (an output's format, an input list); the parameter
  // table checks every parameter's value and choices. Throws ParamError naming the option.
  virtual void check() const {}
  // Does the stage's work; adds stage-specific counts to `record`.
  virtual void run(CityModel& model, Report& report, StageRecord& record) = 0;
  // True for a stage that only reads the model and only adds findings and outputs to the report (a writer): the
  // runner runs consecutive ones at the same time, each with a report of its own that holds the parameters, inputs,
  // frame, solids, validation errors and domain; their findings and outputs are gathered in the stages' order.
  virtual bool concurrent() const { return false; }

 protected:
  // Reports the stage's work done of a total, in `unit`, to whoever watches the run (nothing when no one does).
  Ticker ticker(std::string unit) const;

 private:
  friend class Pipeline;
  Progress* progress_ = nullptr;
};

class Pipeline {
 public:
  explicit Pipeline(Params params) : params_(std::move(params)) {}
  Pipeline& add(std::unique_ptr<Stage> stage);
  const Params& params() const { return params_; }
  std::vector<std::string> stage_names() const;

  // Checks the parameters (their ranges and choices) and every stage's options, throwing ParamError before any
  // stage runs; then runs the stages in order (consecutive concurrent() ones at once, differently named). `report.params` becomes the pipeline's parameters. An exception
  // leaving a stage is rethrown as a StageError that names the stage, with the exit code of its role.
  // `progress`, when given, hears when each stage starts and ends and how far it is.
  void run(CityModel& model, Report& report, Progress* progress = nullptr) const;

 private:
  Params params_;
  std::vector<std::unique_ptr<Stage>> stages_;
};

}  // namespace citymorph
