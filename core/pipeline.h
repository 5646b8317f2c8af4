// The stage runner: every stage reads and returns the CityModel and appends to the Report.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/report.h"

namespace citymorph {

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string name() const = 0;
  // Does the stage's work; may add stage-specific counts to `record`.
  virtual void run(CityModel& model, Report& report, StageRecord& record) = 0;
};

// An error that stops the run; the message starts with the stage name.
class StageError : public std::runtime_error {
 public:
  StageError(const std::string& stage, const std::string& what) : std::runtime_error(stage + ": " + what) {}
};

// Runs the stages in order, timing each and recording the model's statistics after it.
void run_pipeline(const std::vector<std::unique_ptr<Stage>>& stages, CityModel& model, Report& report);

}  // namespace citymorph
