// The command line of the `citymorph` tool, parsed from the parameter table.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/params.h"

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

struct CommandLine {
  std::string command;  // "convert", "info", "help", "version"
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::string report_path;
  std::string config_path;
  bool help = false;
  bool list_errors = false;
  bool force = false;  // write CAD output even when validation errors remain
  std::vector<std::pair<const ParamSpec*, std::string>> settings;  // parameter flags, in the order given
};

// Throws ParamError for an unknown command or flag, or a flag without its value.
CommandLine parse_command_line(int argc, const char* const* argv);

// Applies the parameter flags (after any config file, so flags win).
void apply_settings(const CommandLine& cl, Params& params);

std::string usage(const std::string& command);

}  // namespace citymorph
