#include "io/ogr_layers.h"

#include <cpl_vsi.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "io/ogr_osm.h"

namespace citymorph::io::ogr {
namespace {

namespace fs = std::filesystem;

// A layer declared as polygons.
bool is_polygon_layer(OGRwkbGeometryType t) {
  switch (wkbFlatten(t)) {
    case wkbPolygon: case wkbMultiPolygon: case wkbCurvePolygon: case wkbMultiSurface:
    case wkbPolyhedralSurface: case wkbTIN:
      return true;
    default:
      return false;
  }
}

// A layer whose features may be polygons (mixed layers are checked feature by feature).
bool may_hold_polygons(OGRwkbGeometryType t) {
  const auto flat = wkbFlatten(t);
  return is_polygon_layer(t) || flat == wkbUnknown || flat == wkbGeometryCollection;
}

// Whether the file exists, also inside GDAL's virtual file systems (/vsizip/, /vsimem/, ...).
bool file_exists(const fs::path& path) {
  VSIStatBufL st;
  return VSIStatL(path.string().c_str(), &st) == 0;
}

// A shapefile needs its index (.shx) and attribute table (.dbf) beside it.
void check_shapefile_sidecars(const fs::path& shp) {
  auto has = [&](const char* lower_ext, const char* upper_ext) {
    fs::path a = shp, b = shp;
    return file_exists(a.replace_extension(lower_ext)) || file_exists(b.replace_extension(upper_ext));
  };
  if (!has(".shx", ".SHX"))
    throw InputError(shp.string(), "the shape index " + shp.stem().string() +
                                       ".shx is missing (restore it with ogr2ogr and SHAPE_RESTORE_SHX=YES)");
  if (!has(".dbf", ".DBF"))
    throw InputError(shp.string(), "the attribute table " + shp.stem().string() +
                                       ".dbf is missing, so no building has a height or an id field");
}

}  // namespace

OGRLayer* choose_layer(GDALDataset& ds, const std::string& path, const std::string& wanted) {
  std::ostringstream names;
  std::vector<OGRLayer*> polygonal, buildings;
  for (OGRLayer* l : ds.GetLayers()) {
    names << (names.tellp() > 0 ? ", " : "") << l->GetName() << " (" << OGRGeometryTypeToName(l->GetGeomType())
          << ")";
    if (is_polygon_layer(l->GetGeomType())) {
      polygonal.push_back(l);
      if (lower(l->GetName()).find("building") != std::string::npos) buildings.push_back(l);
    }
  }
  if (!wanted.empty()) {
    if (OGRLayer* l = ds.GetLayerByName(wanted.c_str())) return l;
    throw InputError(path, "no layer named '" + wanted + "'; layers: " + names.str());
  }
  if (ds.GetLayerCount() == 0) throw InputError(path, "holds no vector layer");
  if (ds.GetLayerCount() == 1) return ds.GetLayer(0);
  if (polygonal.size() == 1) return polygonal.front();
  if (buildings.size() == 1) return buildings.front();
  throw InputError(path, "has several layers, choose one with --layer: " + names.str());
}

int find_field(OGRLayer& layer, const std::string& path, const std::string& name, const char* option) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  const int i = defn->GetFieldIndex(name.c_str());
  if (i >= 0) return i;
  std::ostringstream fields;
  for (int k = 0; k < defn->GetFieldCount(); ++k) fields << (k ? ", " : "") << defn->GetFieldDefn(k)->GetNameRef();
  throw InputError(path, std::string(option) + ": layer '" + layer.GetName() + "' has no field '" + name +
                             "'; its fields are: " + (defn->GetFieldCount() ? fields.str() : "(none)"));
}

// The dataset at `path`, opened for reading vector data; a missing file or shapefile sidecar is an input error.
std::unique_ptr<GDALDataset> open_input(const std::string& path, GdalMessages& messages) {
  if (!file_exists(path)) throw InputError(path, "no such file or directory");
  if (lower(fs::path(path).extension().string()) == ".shp") check_shapefile_sidecars(path);
  const std::vector<std::string> options = open_options(path);
  std::vector<const char*> option_list;
  for (const std::string& o : options) option_list.push_back(o.c_str());
  option_list.push_back(nullptr);
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR,
                                                    nullptr, option_list.data()));
  if (!ds) {
    std::string why = messages.take();
    throw InputError(path, "cannot be opened as vector data" + (why.empty() ? "" : ": " + why));
  }
  return ds;
}

// The layer to read (--layer, or the one that holds buildings), checked to hold polygons, with --where applied.
OGRLayer& building_layer(GDALDataset& ds, const std::string& path, const Params& params, GdalMessages& messages) {
  OGRLayer* layer = choose_layer(ds, path, params.layer);
  if (!may_hold_polygons(layer->GetGeomType()))
    throw InputError(path, std::string("layer '") + layer->GetName() + "' holds " +
                               OGRGeometryTypeToName(layer->GetGeomType()) +
                               " geometries; building footprints must be polygons");
  if (!params.where.empty() && layer->SetAttributeFilter(params.where.c_str()) != OGRERR_NONE)
    throw InputError(path, "--where \"" + params.where + "\" is not a valid filter: " + messages.take());
  select_osm_buildings(*layer, path, params, messages);
  return *layer;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace citymorph::io::ogr
