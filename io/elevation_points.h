// Elevation points (a CSV or XYZ of x, y, z[, classification], or a GeoPackage, shapefile or any OGR point layer
// with Z) gridded into a surface and, where the points carry LAS classes, a ground: the rasters the elevation survey
// reads (io/elevation_survey).
#pragma once

#include <gdal_priv.h>

#include <string>

#include "core/params.h"

namespace citymorph::io {

struct PointGrids {
  GDALDatasetUniquePtr surface;  // every point but noise (LAS 7, 18): the mean per cell, like a DSM
  GDALDatasetUniquePtr ground;   // points classed ground (LAS 2): the mean per cell; null without classes
  double cell = 0;               // metres (in the points' CRS units)
  long long points = 0, ground_points = 0;
};

// Whether `path` is a point file rather than a raster: a .csv, .xyz or .txt, or a vector source GDAL opens whose
// first layer holds points.
bool is_point_file(const std::string& path);

// The points of `path` on a grid of `params.elevation_cell` metres (unset: twice the mean point spacing), in the
// points' CRS (or --elevation-crs for a file without one). Throws InputError naming the file for one that holds no
// usable point.
PointGrids grid_points(const std::string& path, const Params& params);

}  // namespace citymorph::io
