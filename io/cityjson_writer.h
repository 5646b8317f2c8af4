// CityJSON 2.0 output: `.city.json` (one document) or `.city.jsonl` (CityJSONSeq: a header line, then one
// CityJSONFeature per building, streamed). Each building is a Building with one LoD 1.2 Solid whose surfaces carry
// the semantics GroundSurface, WallSurface and RoofSurface (conforming walls, as in STEP); the terrain, when there
// is one, a TINRelief. Vertices are integers with a 1 mm transform whose translate is the local frame's origin, so
// they are the projected CRS's coordinates, named in metadata.referenceSystem when the input's CRS has an EPSG code
// in metres; otherwise the metric frame, described as WKT 2 in metadata "+crsWkt" (which the reader honours).
// Attributes per building: measuredHeight, groundElevation, the source ids, and with the report the height source
// and the sources merged into it (held) and absorbed by it (their ground went to it).
#pragma once

#include <string>

#include "core/city_model.h"
#include "core/report.h"

namespace citymorph::io {

// Whether the path names a CityJSON output (.city.json or .city.jsonl, any case).
bool is_cityjson_output(const std::string& path);

// Writes the model; `grouped` (--solids group): each group of the solid plan a Building whose BuildingParts are its
// buildings; `report`, when given, the height sources and fates of the buildings' sources. Throws
// std::runtime_error naming the file on failure.
void write_cityjson(const CityModel& model, const std::string& path, bool grouped = false, const Report* report = nullptr);

}  // namespace citymorph::io
