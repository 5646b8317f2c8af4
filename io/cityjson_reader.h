// CityJSON input (1.1 and 2.0, one document or CityJSONSeq): each Building, or its BuildingParts where they carry
// geometry, becomes a footprint with a height, read as the OGR reader reads a feature (io/ogr_raw.h). The footprint
// is the union of the chosen LoD's GroundSurfaces (without semantics, of its faces that face down; with neither, of
// its roofs seen from above); the ground is their lowest point (with no ground surface, the geometry's); the top is the highest point of an LoD 1.x solid, or for LoD 2.x the area-weighted
// --height-percentile (default 70) of its roof surfaces' heights, the block rule of 3DBAG's LoD 1.2. Source ids are
// "<file stem>:<CityObject id>". Internal to the reader.
#pragma once

#include <string>

#include "core/params.h"
#include "core/report.h"

namespace citymorph::io {

namespace ogr {
struct RawInput;  // io/ogr_raw.h
}

// Whether `path` is CityJSON: named .city.json or .city.jsonl, or a .json or .jsonl whose start declares
// "type": "CityJSON".
bool is_cityjson_input(const std::string& path);

// Reads the file's buildings; throws InputError naming the file when it is not CityJSON, has an unknown version
// or no transform. A CityObject whose geometry cannot be used (vertex indices out of range, no ground) is rejected
// with a finding naming it; other city objects are counted in one finding (917). Fills `in`.
void read_cityjson(const std::string& path, const Params& params, Report& report, ogr::RawInput& in);

// `citymorph validate`'s checks of the file's solids, as for STEP (4xx): each Building's or BuildingPart's solid at
// the chosen LoD closed, every edge shared by two faces, outward, its faces planar within 1 mm; findings name the
// CityObject. Returns how many solids were checked and their volume.
struct SolidsChecked {
  std::size_t solids = 0;
  double volume = 0;  // m3

  template <typename F>
  void each(F&& f) const {  // the check stage's counts (core/stage_counts.h)
    f("solids", static_cast<double>(solids));
    f("volume_m3", volume);
  }
};
SolidsChecked check_cityjson_solids(const std::string& path, const Params& params, Report& report);

}  // namespace citymorph::io
