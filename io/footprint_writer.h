// Writes the 2D footprints back in the input's CRS (GeoJSON, shapefile or GeoPackage by extension).
#pragma once

#include <string>

#include "core/city_model.h"

namespace citymorph::io {

// True when `path` names a 2D footprint format this writer handles.
bool is_footprint_output(const std::string& path);

// Writes one feature per building with properties id, height and sources. Replaces an existing file.
// Throws std::runtime_error naming the file on failure. Output bytes depend only on the model.
void write_footprints(const CityModel& model, const std::string& path);

}  // namespace citymorph::io
