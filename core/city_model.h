// The model every stage reads and returns: buildings in a local metric frame, and the solids made of them.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <optional>

#include "core/flow_domain.h"
#include "core/kernel.h"
#include "core/terrain.h"

namespace citymorph {

// Which polygon part of which source feature a building came from.
struct SourceRef {
  std::string feature;  // "<layer>:<fid>", unique over all inputs
  int part = 0;         // polygon index inside a MultiPolygon, 0 otherwise
};

// Heights are kept to the millimetre (read and merged ones alike), so two roofs are either level or at least
// 1 mm apart: no wall is split into a sliver face by a neighbour whose top differs by a rounding error.
inline double round_height(double metres) { return metres > 0 ? std::max(0.001, std::round(metres * 1000) / 1000) : metres; }

struct Building {
  int id = 0;                      // stable: assigned in reading order
  std::vector<SourceRef> sources;  // after merges, several
  Footprint footprint;             // local metric coordinates, outer ring CCW, holes CW
  double height = 0;               // metres above base
  double base = 0;                 // base elevation (0 for now)
  std::optional<double> ground;    // the surveyed ground's elevation at the footprint, when a survey gave it

  double top() const { return base + height; }  // the roof's elevation

  std::vector<std::string> source_ids() const {
    std::vector<std::string> ids;
    for (const SourceRef& s : sources) ids.push_back(s.feature);
    return ids;
  }
};

// How local coordinates relate to the source data.
//   projected = local + origin, in the metric frame described by `projected_crs`;
//   for geographic input that frame is a transverse Mercator centred on the data.
struct Frame {
  std::string source_crs_wkt;   // CRS of the input as WKT; empty when the input had none
  std::string source_crs_name;  // human-readable name
  bool geographic = false;      // source coordinates are lon/lat degrees
  bool crs_assumed = false;     // no CRS in the source: geographic guessed or --assume-crs
  double unit_to_metre = 1;     // projected input whose linear unit is not the metre
  // Transverse Mercator used for geographic input (unused otherwise).
  double lon0 = 0, lat0 = 0;
  double semi_major = 6378137.0, inv_flattening = 298.257223563;
  std::string projected_crs;    // the metric frame as a PROJ string (or the source name)
  double origin_x = 0, origin_y = 0;  // local = projected - origin
};

// Input coordinates (the input's CRS) to the local frame: io/frame's FrameTransform, given by the caller (core knows
// no projection).
using ToLocal = std::function<Point(const Frame&, double x, double y)>;

// Buildings that become one solid together, or each its own (core/solids/solids_stage.h plans them).
struct SolidUnit {
  std::vector<std::size_t> buildings;  // indices into the model's buildings, ascending
  bool grouped = false;                // one solid of them all (--solids group); otherwise one solid per building
};

// What flows from stage to stage: the buildings in their frame, and once the solids stage has run, how they
// become solids (the writers of STEP, IGES, STL and OBJ follow that plan), and the flow domain around them.
struct CityModel {
  Frame frame;
  std::vector<Building> buildings;
  std::vector<SolidUnit> solids;  // empty until the solids stage runs; indices into `buildings`
  std::optional<Domain> domain;   // the flow domain, once the domain stage has sized it
  std::optional<Terrain> terrain; // the ground under the domain (--terrain); none: the plane z = 0
  bool flat_bases = false;        // with a terrain: each building's floor flat at its base (--flat-bases)
};

}  // namespace citymorph
