// A STEP file's parts (io/step_parts.h) read and checked by processes of their own: OpenCASCADE's readers share
// state between threads. Each process sends its solids' results back through a pipe. Internal to io/.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "io/step_parts.h"
#include "repair/validate/solid.h"

namespace citymorph::io {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The solids of a file and how it was read.
struct ReadResult {
  std::vector<validate::SolidResult> solids;  // in the file's order
  std::vector<bool> loose_shells_closed;      // shells outside any solid
  std::size_t parts = 0;                      // 0: the file read whole in this process
  double seconds_split = 0, seconds_read = 0, seconds_solids = 0, part_peak_mb = 0;
  unsigned parts_at_once = 0;
};

// The parts read and checked by processes of their own, `threads` at once (OpenCASCADE's readers share state
// between threads); std::nullopt when a part failed.
std::optional<ReadResult> read_in_parts(const std::string& path, const StepParts& parts, unsigned threads);

}  // namespace citymorph::io
