// The command line of the `citymorph` tool, parsed from the parameter table.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/params.h"

namespace citymorph {

struct CommandLine {
  std::string command;  // "convert", "info", "validate", "edit", "help", "version"
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::vector<std::string> reports;  // --report: .json, .html (several allowed)
  std::string config_path;
  bool help = false;
  bool list_errors = false;
  bool markdown = false;  // --help and --list-errors as Markdown (docs/reference.md is made of them)
  bool force = false;  // write CAD output even when validation errors remain
  bool quiet = false;  // errors only: no summary, no progress
  enum class ProgressMode { automatic, on, off } progress = ProgressMode::automatic;  // automatic: on a terminal
  std::vector<std::pair<const ParamSpec*, std::string>> settings;  // parameter flags, in the order given (command_params)
  int port = 0;              // edit: the port on 127.0.0.1 (0: a free one)
  std::string out_dir = ".";  // edit: the folder exports and edits.json go to
};

// Throws ParamError for an unknown command or flag, or a flag without its value.
CommandLine parse_command_line(int argc, const char* const* argv);

// The commands, and the options that are not parameters, each with the command it belongs to (empty: every one).
struct CommandInfo {
  std::string_view name, arguments, summary;
};
struct GeneralOption {
  std::string_view flag, value, command, help;
};
std::span<const CommandInfo> commands();
std::span<const GeneralOption> general_options();

// A parameter's value as the usage shows it: its choices, or its unit in capitals (TEXT for free text).
std::string flag_placeholder(const ParamSpec& spec);

std::string usage(const std::string& command);

}  // namespace citymorph
