// A feature as the OGR reader holds it before the local frame is made: its rings in the source's coordinates, its
// height, and what OpenStreetMap says it is. Internal to the reader (io/ogr_*.cpp).
#pragma once

#include <ogr_geometry.h>
#include <ogr_spatialref.h>

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/frame.h"
#include "io/ogr_heights.h"

namespace citymorph::io::ogr {

using XY = std::array<double, 2>;
using RawRing = std::vector<XY>;
using RawPolygon = std::vector<RawRing>;  // outer ring first, then holes

// What an OpenStreetMap feature is: a building's outline, a building:part (parts replace their outline), or
// neither (an input that is not OSM).
enum class OsmRole { none, outline, part };

struct RawFeature {
  std::string id;
  std::vector<RawPolygon> parts;
  double height = std::numeric_limits<double>::quiet_NaN();
  HeightResult attribute;  // what the height fields said, when the survey is still to be asked
  // With an elevation survey, one per part: its height (NaN: none), ground and whether it was rejected.
  std::vector<double> part_heights;
  std::vector<std::optional<double>> part_grounds;
  std::vector<char> part_rejected;
  OsmRole osm = OsmRole::none;
  std::unique_ptr<OGRGeometry> outline;   // an OSM outline's geometry, to find its parts
  std::optional<OGRPoint> part_point;     // a point inside an OSM part
};

struct RawInput {
  std::string path;
  std::unique_ptr<OGRSpatialReference> srs;  // null when the source has none
  std::vector<RawFeature> features;
  Bounds bounds;
};

}  // namespace citymorph::io::ogr
