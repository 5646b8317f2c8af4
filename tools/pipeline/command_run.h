// One run of a command, as the tool and the Python module make it: the parameters from a config file and settings,
// the command's pipeline watched by a progress display, and the reports asked for written, also when a stage fails.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/pipeline.h"
#include "core/progress.h"

namespace citymorph {

// The parameters of a run: the --config file's (when `config_path` is not empty), then the settings in their order
// (flags win), then sized to the mesh around what was given (core/params.h: size_to_mesh). Throws ParamError.
Params command_params(const std::string& config_path,
                      const std::vector<std::pair<const ParamSpec*, std::string>>& settings);

class CommandRun {
 public:
  // `reports`: .json or .html files written when the run ends; `display`: progress, or null.
  CommandRun(std::string command, std::vector<std::string> reports, Pipeline pipeline,
             std::unique_ptr<Progress> display);
  ~CommandRun();

  // Runs the pipeline; the reports are written also when a stage fails or the display stops the run (RunStopped),
  // with what they hold by then.
  void go();
  // The report as the JSON report file holds it (for the wall time and memory so far).
  std::string report_json() const;

  CityModel model;
  Report report;

 private:
  class Watch;
  void write_reports() const;

  std::string command_;
  std::vector<std::string> reports_;
  Pipeline pipeline_;
  std::unique_ptr<Watch> watch_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace citymorph
