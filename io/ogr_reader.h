// Reads building footprints from any OGR vector source into a CityModel in a local metric frame.
#pragma once

#include <string>
#include <vector>

#include "core/pipeline.h"

namespace citymorph::io {

enum class HeightPolicy {
  required,  // a building without a usable height is rejected (unless --default-height)
  optional,  // heights are read where usable, nothing is rejected for lack of one (`info`)
};

// Reads every input into one model. Per-feature problems become findings and rejected fates in
// `report`; problems with a whole input throw InputError (core/errors.h).
CityModel read_footprints(const std::vector<std::string>& paths, const Params& params, Report& report,
                          HeightPolicy heights = HeightPolicy::required, const Ticker& tick = {});

// What `citymorph info` shows of an input before reading it: every layer, its fields with a few example values,
// and where the reader would take heights from.
struct FieldInfo {
  std::string name, type;
  std::vector<std::string> examples;  // up to three distinct values, in the order met
};
struct LayerInfo {
  std::string name, geometry;
  long long features = 0;  // -1 when the driver cannot count without reading
  bool read = false;       // the layer `convert` would read
  std::vector<FieldInfo> fields;
  std::string heights;     // where heights come from: a column, OSM tags, or what is missing
};
std::vector<LayerInfo> describe_layers(const std::string& path, const Params& params);

}  // namespace citymorph::io
