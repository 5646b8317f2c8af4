// What `citymorph info` shows of an input before reading it.
#pragma once

#include <string>
#include <vector>

#include "core/params.h"

namespace citymorph::io {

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
