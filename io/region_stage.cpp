#include "io/region_stage.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <memory>

#include "core/geometry_stats.h"
#include "core/number_text.h"
#include "core/suppress_stage.h"
#include "io/frame.h"
#include "io/gdal_util.h"

namespace citymorph::io {
namespace {

std::string number(double v) { return number_text(v, 10); }

// The polygons of the region file in the local frame.
std::vector<Footprint> region_polygons(const std::string& path, const Frame& frame) {
  ensure_gdal();
  GdalMessages messages;
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  if (!ds || ds->GetLayerCount() == 0) throw InputError(path, "--region: cannot be read as a polygon layer");
  OGRLayer* layer = ds->GetLayer(0);
  OGRSpatialReference model_srs;
  if (!frame.source_crs_wkt.empty()) model_srs.importFromWkt(frame.source_crs_wkt.c_str());
  model_srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct;
  if (const OGRSpatialReference* srs = layer->GetSpatialRef(); srs && !frame.source_crs_wkt.empty()) {
    OGRSpatialReference from(*srs);
    from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    if (!from.IsSame(&model_srs)) {
      ct.reset(OGRCreateCoordinateTransformation(&from, &model_srs));
      if (!ct) throw InputError(path, "--region: its CRS cannot be transformed to the input's");
    }
  }
  const FrameTransform tf(frame);
  std::vector<Footprint> out;
  auto ring = [&](const OGRLinearRing& r) {
    Ring out_ring;
    for (int i = 0; i + 1 < r.getNumPoints(); ++i) {  // the closing vertex repeats the first
      double x = r.getX(i), y = r.getY(i);
      if (ct && !ct->Transform(1, &x, &y)) throw InputError(path, "--region: a vertex cannot be transformed");
      out_ring.push_back(tf.to_local(x, y));
    }
    if (out_ring.size() >= 3 && out_ring.orientation() == CGAL::CLOCKWISE) out_ring.reverse_orientation();
    return out_ring;
  };
  for (auto& feature : *layer) {
    const OGRGeometry* g = feature->GetGeometryRef();
    if (!g) continue;
    std::vector<const OGRPolygon*> polygons;
    if (wkbFlatten(g->getGeometryType()) == wkbPolygon) polygons.push_back(g->toPolygon());
    if (wkbFlatten(g->getGeometryType()) == wkbMultiPolygon)
      for (const OGRPolygon* p : *g->toMultiPolygon()) polygons.push_back(p);
    for (const OGRPolygon* p : polygons) {
      if (p->IsEmpty()) continue;
      Ring outer = ring(*p->getExteriorRing());
      std::vector<Ring> holes;
      for (int i = 0; i < p->getNumInteriorRings(); ++i) holes.push_back(ring(*p->getInteriorRing(i)));
      if (outer.size() >= 3) out.emplace_back(std::move(outer), holes.begin(), holes.end());
    }
  }
  if (out.empty()) throw InputError(path, "--region: holds no polygon");
  return out;
}

}  // namespace

bool wants_region(const Params& params) {
  return params.region_radius || !params.region.empty() || !params.region_center.empty();
}

void RegionStage::check() const {
  if (params_.region_radius && !params_.region.empty())
    throw ParamError("--region-radius and --region: give one of them, not both");
  if (!params_.region_center.empty() && !params_.region_radius)
    throw ParamError("--region-center needs --region-radius");
}

void RegionStage::run(CityModel& model, Report& report, StageRecord& record) {
  if (model.buildings.empty()) return;
  CGAL::Bbox_2 data = model.buildings.front().footprint.outer_boundary().bbox();
  for (const Building& b : model.buildings) data += b.footprint.outer_boundary().bbox();
  std::size_t suppressed = 0;
  std::string kept_by;
  if (params_.region_radius) {
    const double r = *params_.region_radius;
    Point centre((data.xmin() + data.xmax()) / 2, (data.ymin() + data.ymax()) / 2);
    if (!params_.region_center.empty()) {
      const std::vector<double> xy = *parse_numbers(params_.region_center, 2);
      centre = FrameTransform(model.frame).to_local(xy[0], xy[1]);
      if (centre.x() < data.xmin() || centre.x() > data.xmax() || centre.y() < data.ymin() || centre.y() > data.ymax())
        throw ParamError("--region-center " + params_.region_center + " lies outside the data (in the local frame (" +
                         number(centre.x()) + ", " + number(centre.y()) + "), the buildings span x " +
                         number(data.xmin()) + ".." + number(data.xmax()) + ", y " + number(data.ymin()) + ".." +
                         number(data.ymax()) + ")");
    }
    auto distance = [centre](const Point& p) { return std::hypot(p.x() - centre.x(), p.y() - centre.y()); };
    suppressed = suppress_outside(
        model, report, [&](const Point& p) { return distance(p) <= r; }, distance, r,
        "farther than --region-radius " + number(r) + " m from the region centre");
    kept_by = "--region-radius " + number(r) + " m";
    record.counts["radius"] = r;
  } else {
    const std::vector<Footprint> region = region_polygons(params_.region, model.frame);
    auto inside = [&](const Point& p) {
      for (const Footprint& f : region)
        if (footprint_side(f, p) != CGAL::ON_UNBOUNDED_SIDE) return true;
      return false;
    };
    suppressed = suppress_outside(
        model, report, inside, [](const Point&) { return std::optional<double>(); }, std::nullopt,
        "its centroid lies outside the region of " + params_.region);
    kept_by = "--region " + params_.region;
  }
  record.counts["suppressed"] = static_cast<double>(suppressed);
  if (model.buildings.empty()) throw ParamError("the influence region (" + kept_by + ") keeps no building");
}

}  // namespace citymorph::io
