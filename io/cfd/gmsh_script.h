// The gmsh script written beside a fluid STEP or IGES (NAME.geo next to NAME.step): it loads the file with
// OpenCASCADE and declares the fluid's boundaries as physical groups (inlet, outlet, sides, top, ground, buildings),
// found by where they lie in the wind frame, so that `gmsh NAME.geo -3` gives named patches.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/city_model.h"

namespace citymorph::cfd {

// The script's path for a CAD file ("out/fluid.step" -> "out/fluid.geo").
std::string geo_path(const std::string& cad_path);

// Whether the CAD output writes the script beside it: not an IGES whose STEP twin (same folder and stem) is also
// written, since the STEP carries the face names and both would write the same NAME.geo.
bool writes_geo(const std::string& cad_path, const std::vector<std::string>& outputs);

// Writes the script for the fluid of `domain` in `cad_path` (which also holds the buildings' solids when
// `with_buildings`: the fluid is then the last volume), `notes` (the frame: frame_notes) as comments at its head.
// `ground_boxes` (xmin, ymin, zmin, xmax, ymax, zmax, wind frame): on a terrain, one box around each ground face;
// empty, the ground is the domain's bottom plane. Throws std::runtime_error naming the file on failure.
void write_fluid_geo(const std::string& cad_path, const Domain& domain, bool with_buildings,
                     const std::vector<std::string>& notes, const std::vector<std::array<double, 6>>& ground_boxes = {});

}  // namespace citymorph::cfd
