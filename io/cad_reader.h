// STEP and IGES files read back with OpenCASCADE, the reference reader, and their solids checked
// (codes 4xx): valid for BRepCheck_Analyzer, closed shells, every edge shared by two faces, outward faces.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph::io {

bool is_cad_input(const std::string& path);  // .step .stp .igs .iges

struct CadCheck {
  std::size_t solids = 0;
  double volume = 0;  // m3, all solids
  std::vector<Finding> findings;
  // Each solid's floor (its lowest downward face) as a footprint, id = the solid's number, base and height
  // from its z range: for checking the contacts between solids as a partition (overlaps, T-joints, ...).
  std::vector<Building> floors;
  // How it was read: in `parts` (io/step_parts.h), `parts_at_once` processes at a time, the largest of which
  // peaked at `part_peak_mb`; parts = 0 when read whole in this process.
  std::size_t parts = 0;
  unsigned parts_at_once = 0;
  double part_peak_mb = 0;
  // Seconds: cutting the file into parts, OpenCASCADE's reading, the solids' checks (both summed over the parts'
  // processes when in parts), the contacts between solids.
  double seconds_split = 0, seconds_read = 0, seconds_solids = 0, seconds_contacts = 0;

  // The counts the CAD check stage reports (core/stage_counts.h); the split's only when read in parts.
  template <typename F>
  void each(F&& f) const {
    f("solids", static_cast<double>(solids));
    f("volume_m3", volume);
    f("parts", static_cast<double>(parts));
    if (parts > 0) {
      f("seconds_split", seconds_split);
      f("parts_peak_mb", part_peak_mb * parts_at_once);  // an upper bound: each part's process at its own peak
    }
    f("seconds_read", seconds_read);
    f("seconds_solids", seconds_solids);
    f("seconds_contacts", seconds_contacts);
  }
};

// A STEP file's solids are read in parts of about this many bytes of their entities when the file allows it.
constexpr std::uint64_t kStepPartBytes = 8u << 20;

// Throws std::runtime_error naming the file when OpenCASCADE cannot read it. The solids are checked `threads` at
// once (0: one per core), a STEP file in parts of `part_bytes` (0: read whole); the result is the same for any
// number of threads and any part size.
CadCheck check_cad_file(const std::string& path, unsigned threads = 0, std::uint64_t part_bytes = kStepPartBytes);

}  // namespace citymorph::io
