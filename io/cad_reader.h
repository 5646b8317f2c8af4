// STEP and IGES files read back with OpenCASCADE, the reference reader, and their solids checked
// (codes 4xx): valid for BRepCheck_Analyzer, closed shells, every edge shared by two faces, outward faces.
#pragma once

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
  double seconds_read = 0, seconds_solids = 0, seconds_contacts = 0;  // OpenCASCADE's reading, the solids, the contacts
};

// Throws std::runtime_error naming the file when OpenCASCADE cannot read it. The solids are checked `threads` at
// once (0: one per core); the result is the same for any number.
CadCheck check_cad_file(const std::string& path, unsigned threads = 0);

}  // namespace citymorph::io
