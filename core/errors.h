// The tool's exit codes and the errors that carry them: a bad parameter (ParamError, core/params.h), an input
// that cannot be used (InputError), and any failure leaving a stage (StageError, with the stage's name).
#pragma once

#include <stdexcept>
#include <string>

namespace citymorph {

// Documented exit codes of the `citymorph` tool.
enum ExitCode : int {
  exit_ok = 0,
  exit_internal = 1,  // a bug: please report it
  exit_usage = 2,     // bad command, flag, parameter value or config file
  exit_input = 3,     // an input cannot be read, or no building in it is usable
  exit_output = 4,    // an output or the report cannot be written
  exit_invalid = 5,   // validation found errors that remain
};

// A whole input cannot be used (missing file or sidecar, no polygon layer, absent field, nothing left to write...).
// The message names the file and the reason.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& path, const std::string& reason) : std::runtime_error(path + ": " + reason) {}
  explicit InputError(const std::string& reason) : std::runtime_error(reason) {}
};

// The run was stopped between stages because its watcher asked (core/progress.h: Progress::stop_requested); `stage`
// is the one that did not start.
class RunStopped : public std::runtime_error {
 public:
  explicit RunStopped(const std::string& stage) : std::runtime_error("stopped before " + stage) {}
};

// An error that stopped the run inside a stage: the message starts with the stage's name, the code is the exit
// code the stage's role gives it (core/pipeline.h).
class StageError : public std::runtime_error {
 public:
  StageError(const std::string& stage, ExitCode code, const std::string& what)
      : std::runtime_error(stage + ": " + what), stage_(stage), code_(code) {}
  const std::string& stage() const { return stage_; }
  ExitCode code() const { return code_; }

 private:
  std::string stage_;
  ExitCode code_;
};

}  // namespace citymorph
