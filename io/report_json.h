// The JSON forms of the report and of the --config file.
#pragma once

#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph::io {

struct RunInfo {
  std::string command;               // "convert", "info", "validate"
  double seconds = 0;                // wall time of the whole run
  double peak_memory_mb = 0;         // peak resident memory of the process so far, and of the processes it ran
                                     // for a stage (at their own peaks, an upper bound); 0: unknown
};

// Writes the report as JSON; throws std::runtime_error naming the file on failure.
void write_report(const Report& report, const RunInfo& run, const std::string& path);
std::string report_json(const Report& report, const RunInfo& run);

// Reads a JSON object of parameter names to values into `params`, returning the names it set. Every problem (unknown
// key, wrong type, bad value) is collected; throws ParamError listing them all.
std::vector<std::string> read_config(const std::string& path, Params& params);

}  // namespace citymorph::io
