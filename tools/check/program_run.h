// Running another program, the one way the tests and the benchmark start one: posix_spawn with the arguments as they
// are (no shell unless asked for), its stdout and stderr together captured, written to a file or dropped, and what it
// cost (wall seconds, its peak resident memory).
#pragma once

#include <string>
#include <vector>

namespace citymorph::check {

struct ProgramRun {
  int exit_code = -1;   // -1: it could not start, or a signal ended it
  std::string output;   // stdout and stderr together, when captured
  double seconds = 0;   // wall time
  double peak_mb = 0;   // its peak resident memory by wait4, which may count the spawning process's image too
};

// Runs argv[0] (looked up on PATH when it holds no slash) with argv[1...]. Its stdout and stderr go together to
// `output_file` (created or truncated; "/dev/null" drops them), or are captured in ProgramRun::output when it is empty.
ProgramRun run_program(const std::vector<std::string>& argv, const std::string& output_file = {});

// A shell command line (already quoted) through /bin/sh -c, as run_program.
ProgramRun run_shell(const std::string& command, const std::string& output_file = {});

}  // namespace citymorph::check
