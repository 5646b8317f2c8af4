// The command line of the `citymorph` tool, parsed from the parameter table.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/params.h"

namespace citymorph {

struct CommandLine {
  std::string command;  // "convert", "info", "help", "version"
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::vector<std::string> reports;  // --report: .json, .html (several allowed)
  std::string config_path;
  bool help = false;
  bool list_errors = false;
  bool force = false;  // write CAD output even when validation errors remain
  bool quiet = false;  // errors only: no summary, no progress
  enum class ProgressMode { automatic, on, off } progress = ProgressMode::automatic;  // automatic: on a terminal
  std::vector<std::pair<const ParamSpec*, std::string>> settings;  // parameter flags, in the order given
};

// Throws ParamError for an unknown command or flag, or a flag without its value.
CommandLine parse_command_line(int argc, const char* const* argv);

// Applies the parameter flags (after any config file, so flags win).
void apply_settings(const CommandLine& cl, Params& params);

std::string usage(const std::string& command);

}  // namespace citymorph
