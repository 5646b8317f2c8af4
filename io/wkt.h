// WKT to footprints and back, through OGR: for test suites, fixtures and debugging dumps.
#pragma once

#include <string>
#include <vector>

#include "core/kernel.h"

namespace citymorph::io {

// The polygons of a POLYGON or MULTIPOLYGON, rings as written (not re-oriented, closing vertex dropped).
// Throws std::runtime_error for text OGR cannot parse or a geometry that is not polygonal.
std::vector<Footprint> polygons_from_wkt(const std::string& wkt);

// A MULTIPOLYGON of the footprints (POLYGON when there is one).
std::string to_wkt(const std::vector<Footprint>& polygons);

}  // namespace citymorph::io
