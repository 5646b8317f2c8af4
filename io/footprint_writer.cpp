#include "io/footprint_writer.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "io/frame.h"
#include "io/gdal_util.h"

namespace citymorph::io {
namespace {

namespace fs = std::filesystem;

const char* driver_for(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".geojson" || ext == ".json") return "GeoJSON";
  if (ext == ".shp") return "ESRI Shapefile";
  if (ext == ".gpkg") return "GPKG";
  return nullptr;
}

[[noreturn]] void fail(const std::string& path, const std::string& why, GdalMessages& messages) {
  const std::string said = messages.take();
  throw std::runtime_error(path + ": cannot write: " + why + (said.empty() ? "" : " (" + said + ")"));
}

OGRLinearRing source_ring(const Ring& ring, const FrameTransform& tf) {
  OGRLinearRing out;
  for (const Point& p : ring) {
    double x, y;
    tf.to_source(p, x, y);
    out.addPoint(x, y);
  }
  out.closeRings();
  return out;
}

}  // namespace

bool is_footprint_output(const std::string& path) { return driver_for(path) != nullptr; }

void write_footprints(const CityModel& model, const std::string& path) {
  ensure_gdal();
  const char* driver_name = driver_for(path);
  if (!driver_name) throw std::runtime_error(path + ": unknown output format (use .geojson, .shp or .gpkg)");
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName(driver_name);
  GdalMessages messages;
  if (!driver) fail(path, std::string("GDAL has no ") + driver_name + " driver", messages);
  if (fs::exists(path)) driver->Delete(path.c_str());
  messages.take();

  // Fixed timestamps keep the bytes independent of the day the file is written.
  CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", "2000-01-01T00:00:00Z");
  std::unique_ptr<GDALDataset> ds(driver->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) fail(path, "cannot create the file", messages);

  OGRSpatialReference srs;
  if (!model.frame.source_crs_wkt.empty()) srs.importFromWkt(model.frame.source_crs_wkt.c_str());
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const char* shp_options[] = {"DBF_DATE_LAST_UPDATE=2000-01-01", "ENCODING=UTF-8", nullptr};
  // GeoJSON names a CRS only by an authority code; without one the CRS would be lost and the file read as lon/lat.
  // Such a file is written as RFC 7946 GeoJSON instead: WGS 84 lon/lat, reprojected by GDAL, all digits kept.
  const char* lonlat_options[] = {"RFC7946=YES", "COORDINATE_PRECISION=15", nullptr};
  char** layer_options = nullptr;
  if (std::string(driver_name) == "ESRI Shapefile") layer_options = const_cast<char**>(shp_options);
  if (std::string(driver_name) == "GeoJSON" && !model.frame.source_crs_wkt.empty() &&
      !srs.GetAuthorityCode(nullptr) && srs.AutoIdentifyEPSG() != OGRERR_NONE)
    layer_options = const_cast<char**>(lonlat_options);
  OGRLayer* layer = ds->CreateLayer(fs::path(path).stem().string().c_str(),
                                    model.frame.source_crs_wkt.empty() ? nullptr : &srs, wkbPolygon, layer_options);
  if (!layer) fail(path, "cannot create the layer", messages);

  // Formats without list fields (shapefile) get the sources as one comma-separated string.
  const char* types = driver->GetMetadataItem(GDAL_DMD_CREATIONFIELDDATATYPES);
  const bool has_lists = types && std::string(types).find("StringList") != std::string::npos;
  OGRFieldDefn id("id", OFTInteger), height("height", OFTReal), sources("sources", has_lists ? OFTStringList : OFTString);
  if (!has_lists) sources.SetWidth(254);
  for (OGRFieldDefn* f : {&id, &height, &sources})
    if (layer->CreateField(f) != OGRERR_NONE) fail(path, std::string("cannot create field ") + f->GetNameRef(), messages);
  // The surveyed ground under each building, when an elevation survey gave one (the heights are above it).
  const bool grounds = std::any_of(model.buildings.begin(), model.buildings.end(),
                                   [](const Building& b) { return b.ground.has_value(); });
  OGRFieldDefn ground_z("ground_z", OFTReal);
  if (grounds && layer->CreateField(&ground_z) != OGRERR_NONE) fail(path, "cannot create field ground_z", messages);

  const FrameTransform tf(model.frame);
  if (layer->StartTransaction() != OGRERR_NONE) messages.take();  // not every driver has transactions
  for (const Building& b : model.buildings) {
    OGRFeature f(layer->GetLayerDefn());
    f.SetField("id", b.id);
    f.SetField("height", b.height);
    if (b.ground) f.SetField("ground_z", std::round(*b.ground * 1000) / 1000);
    std::vector<std::string> ids;
    for (const SourceRef& s : b.sources)
      if (ids.empty() || ids.back() != s.feature) ids.push_back(s.feature);
    if (has_lists) {
      CPLStringList list;
      for (const std::string& s : ids) list.AddString(s.c_str());
      f.SetField("sources", list.List());
    } else {
      std::string joined;
      for (const std::string& s : ids) joined += (joined.empty() ? "" : ",") + s;
      f.SetField("sources", joined.c_str());
    }
    OGRPolygon poly;
    OGRLinearRing outer = source_ring(b.footprint.outer_boundary(), tf);
    poly.addRing(&outer);
    for (const Ring& h : b.footprint.holes()) {
      OGRLinearRing ring = source_ring(h, tf);
      poly.addRing(&ring);
    }
    f.SetGeometry(&poly);
    if (layer->CreateFeature(&f) != OGRERR_NONE) fail(path, "cannot write building " + std::to_string(b.id), messages);
  }
  if (layer->CommitTransaction() != OGRERR_NONE) messages.take();
  messages.take();
  CPLErrorReset();
  ds.reset();  // flushes and closes
  CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", nullptr);
  if (CPLGetLastErrorType() == CE_Failure) fail(path, "closing the file failed", messages);
}

}  // namespace citymorph::io
