// Opening an input and choosing the layer of buildings in it. Internal to the reader (io/ogr_*.cpp).
#pragma once

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <memory>
#include <string>

#include "core/params.h"
#include "io/gdal_util.h"

namespace citymorph::io::ogr {

std::string lower(std::string s);

// The dataset at `path`, opened for reading vector data; a missing file or shapefile sidecar is an input error.
std::unique_ptr<GDALDataset> open_input(const std::string& path, GdalMessages& messages);

// --layer, or the only layer, the only polygon layer, or the one named like "building"; an input error otherwise.
OGRLayer* choose_layer(GDALDataset& ds, const std::string& path, const std::string& wanted);

// The layer to read (--layer, or the one that holds buildings), checked to hold polygons, with --where applied.
OGRLayer& building_layer(GDALDataset& ds, const std::string& path, const Params& params, GdalMessages& messages);

// The index of the field `name`, given with `option`; an input error naming the layer's fields when it has none.
int find_field(OGRLayer& layer, const std::string& path, const std::string& name, const char* option);

}  // namespace citymorph::io::ogr
