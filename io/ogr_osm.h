// What OpenStreetMap input needs: GDAL's OSM driver told that building parts are polygons, only buildings selected,
// each feature told an outline or a part, and outlines replaced by their parts. Internal to the reader
// (io/ogr_*.cpp).
#pragma once

#include <ogrsf_frmts.h>

#include <map>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/report.h"
#include "io/gdal_util.h"
#include "io/ogr_raw.h"

namespace citymorph::io::ogr {

// The open options of the file's driver: the OSM driver gets a configuration where building:part is a polygon.
std::vector<std::string> open_options(const std::string& path);

// The layer's tag column when it is one of GDAL's OSM layers; -1 otherwise.
int osm_tags_field(OGRLayer& layer);

// The feature's OSM tags (empty when it has none, or they are not an hstore).
std::map<std::string, std::string> osm_tags(OGRFeature& f, int field);

// OSM's multipolygons hold landuse, parks and more: without --where only buildings and building parts are read.
void select_osm_buildings(OGRLayer& layer, const std::string& path, const Params& params, GdalMessages& messages);

// Whether the OSM feature is an outline or a part, and what it needs to find one in the other.
void classify_osm(OGRFeature& f, const std::map<std::string, std::string>& tags, RawFeature& raw);

// A building:part's min_height or building:min_level is not modelled: every solid stands on the ground (910).
void note_min_height(const std::map<std::string, std::string>& tags, const RawFeature& raw, const std::string& path,
                     Report& report);

// Outlines with building:part features inside are replaced by their parts (OSM's simple 3D buildings): the
// outline is suppressed (rule `building:part`), naming its parts.
void replace_outlines_by_parts(RawInput& in, Report& report);

}  // namespace citymorph::io::ogr
