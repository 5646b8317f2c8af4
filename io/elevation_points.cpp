#include "io/elevation_points.h"

#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "io/cad_writers.h"  // lower_extension
#include "io/gdal_util.h"
#include "io/ogr_layers.h"

namespace citymorph::io {
namespace {

constexpr int kGround = 2;                       // LAS classes
constexpr int kLowNoise = 7, kHighNoise = 18;
constexpr double kNoData = -9999;
constexpr double kMaxCells = 4e8;                // a grid larger than this needs a coarser --elevation-cell

struct Point3 {
  double x, y, z;
  int cls;  // -1: none
};

// Whitespace-separated x y z [class] lines; other lines (a header) are skipped.
std::vector<Point3> read_xyz(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot be opened");
  std::vector<Point3> out;
  std::string line;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    Point3 p{0, 0, 0, -1};
    if (!(ss >> p.x >> p.y >> p.z)) continue;
    double cls = 0;
    if (ss >> cls) p.cls = static_cast<int>(cls);
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out.push_back(p);
  }
  return out;
}

// An OGR point layer's points with Z, their class from a field named classification or class; `srs` its CRS.
std::vector<Point3> read_layer(const std::string& path, OGRSpatialReference& srs, bool& has_srs) {
  const char* options[] = {"X_POSSIBLE_NAMES=x,easting", "Y_POSSIBLE_NAMES=y,northing",
                           "Z_POSSIBLE_NAMES=z,elevation,height", "AUTODETECT_TYPE=YES", nullptr};
  GdalMessages messages;
  GDALDatasetUniquePtr ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, options));
  if (!ds || ds->GetLayerCount() < 1) throw InputError(path, "cannot be read as elevation points: " + messages.take());
  OGRLayer* layer = ds->GetLayer(0);
  if (const OGRSpatialReference* s = layer->GetSpatialRef()) srs = *s, has_srs = true;
  int cls_field = -1;
  for (int k = 0; k < layer->GetLayerDefn()->GetFieldCount(); ++k) {
    const std::string name = ogr::lower(layer->GetLayerDefn()->GetFieldDefn(k)->GetNameRef());
    if (name == "classification" || name == "class") cls_field = k;
  }
  std::vector<Point3> out;
  for (OGRFeatureUniquePtr f(layer->GetNextFeature()); f; f.reset(layer->GetNextFeature())) {
    const OGRGeometry* g = f->GetGeometryRef();
    if (!g || wkbFlatten(g->getGeometryType()) != wkbPoint || !g->Is3D()) continue;
    const OGRPoint* p = g->toPoint();
    Point3 q{p->getX(), p->getY(), p->getZ(), cls_field >= 0 && f->IsFieldSetAndNotNull(cls_field)
                                                  ? f->GetFieldAsInteger(cls_field)
                                                  : -1};
    if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) out.push_back(q);
  }
  return out;
}

GDALDatasetUniquePtr grid(const std::vector<Point3>& points, bool ground, double x0, double y1, double cell, int w,
                          int h, const OGRSpatialReference& srs, long long& used) {
  std::vector<double> sum(static_cast<std::size_t>(w) * h, 0);
  std::vector<int> count(sum.size(), 0);
  for (const Point3& p : points) {
    if (ground ? p.cls != kGround : (p.cls == kLowNoise || p.cls == kHighNoise)) continue;
    const int c = std::clamp(static_cast<int>((p.x - x0) / cell), 0, w - 1);
    const int r = std::clamp(static_cast<int>((y1 - p.y) / cell), 0, h - 1);
    sum[static_cast<std::size_t>(r) * w + c] += p.z;
    ++count[static_cast<std::size_t>(r) * w + c];
    ++used;
  }
  if (used == 0) return nullptr;
  std::vector<float> values(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i)
    values[i] = count[i] ? static_cast<float>(sum[i] / count[i]) : static_cast<float>(kNoData);
  GDALDatasetUniquePtr ds(GetGDALDriverManager()->GetDriverByName("MEM")->Create("", w, h, 1, GDT_Float32, nullptr));
  double geo[6] = {x0, cell, 0, y1, 0, -cell};
  ds->SetGeoTransform(geo);
  ds->SetSpatialRef(&srs);
  ds->GetRasterBand(1)->SetNoDataValue(kNoData);
  if (ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, w, h, values.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    return nullptr;
  return ds;
}

}  // namespace

bool is_point_file(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".csv" || ext == ".xyz" || ext == ".txt") return true;
  if (ext == ".tif" || ext == ".tiff" || ext == ".vrt" || ext == ".asc" || ext == ".img") return false;
  ensure_gdal();
  GdalMessages quiet;
  GDALDatasetUniquePtr raster(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (raster) return false;
  GDALDatasetUniquePtr vector(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  return vector && vector->GetLayerCount() > 0 &&
         wkbFlatten(vector->GetLayer(0)->GetGeomType()) == wkbPoint;
}

PointGrids grid_points(const std::string& path, const Params& params) {
  ensure_gdal();
  OGRSpatialReference srs;
  bool has_srs = false;
  const std::string ext = lower_extension(path);
  const std::vector<Point3> points = ext == ".xyz" || ext == ".txt" ? read_xyz(path) : read_layer(path, srs, has_srs);
  if (points.size() < 4) throw InputError(path, "holds " + std::to_string(points.size()) + " points with x, y and z");
  if (!has_srs) {
    if (params.elevation_crs.empty()) throw InputError(path, "the points have no CRS; give --elevation-crs");
    if (srs.SetFromUserInput(params.elevation_crs.c_str()) != OGRERR_NONE)
      throw InputError(path, "--elevation-crs '" + params.elevation_crs + "' is not a CRS GDAL knows");
  }
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const Point3& p : points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  const double area = std::max((x1 - x0) * (y1 - y0), 1e-6);
  PointGrids g;
  g.cell = params.elevation_cell ? *params.elevation_cell
                                 : std::max(0.1, std::round(100 * std::sqrt(area / static_cast<double>(points.size()))) / 100);
  const double cells = std::ceil((x1 - x0) / g.cell + 1) * std::ceil((y1 - y0) / g.cell + 1);
  if (cells > kMaxCells)
    throw InputError(path, "the points' grid would have " + std::to_string(static_cast<long long>(cells)) +
                               " cells of " + format_number(g.cell) + " m; give a coarser --elevation-cell");
  x0 = std::floor(x0 / g.cell) * g.cell, y1 = std::ceil(y1 / g.cell) * g.cell;
  const int w = static_cast<int>(std::ceil((x1 - x0) / g.cell)) + 1, h = static_cast<int>(std::ceil((y1 - y0) / g.cell)) + 1;
  g.surface = grid(points, false, x0, y1, g.cell, w, h, srs, g.points);
  if (!g.surface) throw InputError(path, "every point is classed noise");
  g.ground = grid(points, true, x0, y1, g.cell, w, h, srs, g.ground_points);
  return g;
}

}  // namespace citymorph::io
