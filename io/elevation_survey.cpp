#include "io/elevation_survey.h"

#include <gdal_priv.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include <unistd.h>

#include "core/errors.h"
#include "core/parallel.h"
#include "io/cad_writers.h"  // lower_extension
#include "io/elevation_points.h"
#include "io/gdal_util.h"
#include "io/ogr_layers.h"

namespace citymorph::io {
namespace {

// Roof samples lie at least this far inside the footprint, so that a registration shift of up to about this much
// or a tree leaning over a wall does not put ground or crown pixels among them; smaller footprints fall back to
// half of it, then to every pixel centre inside.
constexpr double kInwardMargin = 1.0;
// Open ground for a DSM without a DTM: pixels outside every footprint by at least the margin, within the first of
// these distances of the building that gives kGroundSamples of them.
constexpr std::array kGroundRadii = {4.0, 8.0, 16.0, 32.0};
constexpr std::size_t kGroundSamples = 16;
// A footprint needs this share of its pixel centres to hold valid samples (and 4 of them).
constexpr double kMinValidShare = 0.1;
// How far inside a footprint a sample's inset is measured; deeper ones count as this deep (the rules look at the
// outermost few metres only).
constexpr double kInsetReach = 5.0;

// Metres per unit of a vertical unit's name (GDAL band unit types and CRS unit names), or nullopt.
std::optional<double> metres_per(const std::string& unit) {
  const std::string u = ogr::lower(unit);
  if (u.empty() || u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters") return 1.0;
  if (u == "ft" || u == "foot" || u == "feet" || u == "international foot" || u == "foot (international)")
    return 0.3048;
  if (u == "us-ft" || u == "ftus" || u == "us survey foot" || u == "us_survey_foot" || u == "foot_us" ||
      u == "us foot" || u == "foot (us survey)")
    return 1200.0 / 3937.0;
  return std::nullopt;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// The nearest distance from (x, y) to the rings' edges, and whether (x, y) is inside (even-odd).
struct Where {
  bool inside = false;
  double distance = 1e300;
};

using Edge = std::array<double, 4>;  // x0, y0, x1, y1

// Adds edge `e`'s part to `w`: its crossing of the ray from (x, y) to +x, and its distance when below w's.
inline void visit(const Edge& e, double x, double y, Where& w, double& d2) {
  if ((e[1] > y) != (e[3] > y) && x < e[0] + (y - e[1]) * (e[2] - e[0]) / (e[3] - e[1])) w.inside = !w.inside;
  const double dx = e[2] - e[0], dy = e[3] - e[1], len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((x - e[0]) * dx + (y - e[1]) * dy) / len2, 0.0, 1.0) : 0.0;
  const double ex = x - e[0] - t * dx, ey = y - e[1] - t * dy;
  d2 = std::min(d2, ex * ex + ey * ey);
}

std::vector<Edge> edges_of(const std::vector<std::vector<std::array<double, 2>>>& rings) {
  std::vector<Edge> edges;
  for (const auto& ring : rings)
    for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
      const auto& a = ring[i];
      const auto& b = ring[i + 1 < n ? i + 1 : 0];
      edges.push_back({a[0], a[1], b[0], b[1]});
    }
  return edges;
}

Where where(const std::vector<std::vector<std::array<double, 2>>>& rings, double x, double y) {
  Where w;
  double d2 = 1e300;
  for (const auto& ring : rings)
    for (std::size_t i = 0, n = ring.size(); i < n; ++i) {
      const auto& a = ring[i];
      const auto& b = ring[i + 1 < n ? i + 1 : 0];
      visit({a[0], a[1], b[0], b[1]}, x, y, w, d2);
    }
  w.distance = std::sqrt(d2);
  return w;
}

// `where` for the pixel centres of one row after another: only the edges that cross the row or come within
// `reach` of it are visited, so a footprint of many edges costs little more per pixel than a box. Distances
// beyond `reach` come out as `reach` or more.
class RowScan {
 public:
  RowScan(const std::vector<std::vector<std::array<double, 2>>>& rings, double reach)
      : edges_(edges_of(rings)), reach_(reach) {}
  void row(double y) {
    active_.clear();
    for (const Edge& e : edges_)
      if (std::min(e[1], e[3]) - reach_ <= y && std::max(e[1], e[3]) + reach_ >= y) active_.push_back(&e);
  }
  Where at(double x, double y) const {
    Where w;
    double d2 = reach_ * reach_;
    for (const Edge* e : active_) visit(*e, x, y, w, d2);
    w.distance = std::sqrt(d2);
    return w;
  }

 private:
  std::vector<Edge> edges_;
  std::vector<const Edge*> active_;
  double reach_;
};

}  // namespace

struct ElevationSurvey::Raster {
  std::string role, path;
  GDALDatasetUniquePtr dataset;
  GDALRasterBand* band = nullptr;
  double geo[6] = {}, inverse[6] = {};
  OGRSpatialReference srs;
  double z_to_metres = 1;
  std::string unit_name = "m";
  std::optional<double> nodata;
  double sx = 1, sy = 1;  // metres per pixel across and down
  mutable std::mutex reading;

  Raster(const std::string& role_, const std::string& paths, const Params& params) : role(role_), path(paths) {
    ensure_gdal();
    GdalMessages messages;
    const std::vector<std::string> files = split_list(paths);
    for (const std::string& f : files)
      if (const std::string ext = lower_extension(f); ext == ".las" || ext == ".laz")
        throw InputError(f, "--" + role + ": LAS/LAZ point clouds cannot be read here (no Debian 12 library reads "
                                          "them); convert the points to a GeoTIFF (for example with PDAL's "
                                          "writers.gdal) or to a CSV of x,y,z[,classification]");
    if (files.size() == 1) {
      dataset.reset(GDALDataset::Open(files.front().c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    } else {
      std::vector<const char*> names;
      for (const std::string& f : files) names.push_back(f.c_str());
      int error = 0;
      dataset.reset(GDALDataset::FromHandle(GDALBuildVRT(("/vsimem/citymorph-" + role + ".vrt").c_str(),
                                                         static_cast<int>(names.size()), nullptr, names.data(),
                                                         nullptr, &error)));
    }
    if (!dataset || dataset->GetRasterCount() < 1)
      throw InputError(path, "--" + role + ": cannot be read as an elevation raster" +
                                 (messages.empty() ? std::string() : ": " + messages.take()));
    set_up(params);
  }

  // A raster made in memory (gridded points), `label` naming where it came from.
  Raster(const std::string& role_, const std::string& label, GDALDatasetUniquePtr made, const Params& params)
      : role(role_), path(label), dataset(std::move(made)) {
    set_up(params);
  }

  void set_up(const Params& params) {
    band = dataset->GetRasterBand(1);
    if (dataset->GetGeoTransform(geo) != CE_None || !GDALInvGeoTransform(geo, inverse))
      throw InputError(path, "--" + role + ": the raster has no georeferencing (geotransform)");
    const OGRSpatialReference* own = dataset->GetSpatialRef();
    if (own && !own->IsEmpty()) {
      srs = *own;
    } else if (!params.elevation_crs.empty()) {
      if (srs.SetFromUserInput(params.elevation_crs.c_str()) != OGRERR_NONE)
        throw InputError(path, "--elevation-crs '" + params.elevation_crs + "' is not a CRS GDAL knows");
    } else {
      throw InputError(path, "--" + role + ": the raster has no CRS; give --elevation-crs");
    }
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    set_vertical_unit(params);
    int has_nodata = 0;
    const double nd = band->GetNoDataValue(&has_nodata);
    if (has_nodata) nodata = nd;
    double linear = srs.IsGeographic() ? 0 : srs.GetLinearUnits();
    double linear_y = linear;
    if (srs.IsGeographic()) {  // degrees: metres at the raster's centre
      const double lat = geo[3] + geo[5] * dataset->GetRasterYSize() / 2.0;
      linear_y = 111320.0;
      linear = 111320.0 * std::cos(lat * M_PI / 180);
    }
    sx = std::hypot(geo[1], geo[4]) * linear;
    sy = std::hypot(geo[2], geo[5]) * linear_y;
  }

  void set_vertical_unit(const Params& params) {
    const bool automatic = choice<ElevationUnit>(params, &Params::elevation_unit) == ElevationUnit::automatic;
    std::string unit = automatic ? band->GetUnitType() : params.elevation_unit;
    if (automatic && unit.empty() && srs.IsCompound()) {
      const char* name = nullptr;
      srs.GetTargetLinearUnits("VERT_CS", &name);
      if (name) unit = name;
    }
    const std::optional<double> factor = metres_per(unit);
    if (!factor)
      throw InputError(path, "--" + role + ": vertical unit '" + unit +
                                 "' is not metres or feet; give --elevation-unit m, ft or us-ft");
    z_to_metres = *factor;
    unit_name = unit.empty() ? "m (none given)" : unit;
  }

  // Whether `other` has the same pixels: the same size, georeferencing and CRS.
  bool same_grid(const Raster& other) const {
    return width() == other.width() && height() == other.height() && std::equal(geo, geo + 6, other.geo) &&
           srs.IsSame(&other.srs);
  }

  int width() const { return dataset->GetRasterXSize(); }
  int height() const { return dataset->GetRasterYSize(); }

  std::array<double, 4> extent() const {
    std::array<double, 4> e{1e300, 1e300, -1e300, -1e300};
    for (double px : {0.0, static_cast<double>(width())})
      for (double py : {0.0, static_cast<double>(height())}) {
        const double x = geo[0] + px * geo[1] + py * geo[2], y = geo[3] + px * geo[4] + py * geo[5];
        e = {std::min(e[0], x), std::min(e[1], y), std::max(e[2], x), std::max(e[3], y)};
      }
    return e;
  }

  // Pixels x0..x0+w, y0..y0+h as metres (NaN where no-data); throws InputError when the file is damaged there.
  std::vector<double> read(int x0, int y0, int w, int h) const {
    std::vector<double> values(static_cast<std::size_t>(w) * h);
    const std::lock_guard<std::mutex> lock(reading);  // a GDAL dataset reads from one thread at a time
    GdalMessages messages;
    if (band->RasterIO(GF_Read, x0, y0, w, h, values.data(), w, h, GDT_Float64, 0, 0) != CE_None)
      throw InputError(path, "--" + role + ": cannot read pixels " + std::to_string(x0) + "," + std::to_string(y0) +
                                 " (" + std::to_string(w) + " x " + std::to_string(h) + "): " + messages.take());
    for (double& v : values)
      v = (!std::isfinite(v) || (nodata && v == *nodata) || std::abs(v) > 1e6) ? std::nan("") : v * z_to_metres;
    return values;
  }

  // Bilinear at pixel coordinates (px, py) from the valid ones of the four pixels around; nullopt for none.
  std::optional<double> at(double px, double py) const {
    const int cx = static_cast<int>(std::floor(px - 0.5)), cy = static_cast<int>(std::floor(py - 0.5));
    const int x0 = std::clamp(cx, 0, width() - 1), y0 = std::clamp(cy, 0, height() - 1);
    const int x1 = std::min(x0 + 1, width() - 1), y1 = std::min(y0 + 1, height() - 1);
    if (px < 0 || py < 0 || px > width() || py > height()) return std::nullopt;
    const std::vector<double> v = read(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    const double fx = std::clamp(px - 0.5 - x0, 0.0, 1.0), fy = std::clamp(py - 0.5 - y0, 0.0, 1.0);
    const int w = x1 - x0 + 1;
    double sum = 0, weight = 0;
    for (int j = 0; j <= y1 - y0; ++j)
      for (int i = 0; i <= x1 - x0; ++i) {
        const double z = v[j * w + i];
        const double wt = (i ? fx : 1 - fx) * (j ? fy : 1 - fy) + 1e-9;
        if (!std::isnan(z)) sum += wt * z, weight += wt;
      }
    if (weight == 0) return std::nullopt;
    return sum / weight;
  }

  void to_pixel(double x, double y, double& px, double& py) const {
    px = inverse[0] + x * inverse[1] + y * inverse[2];
    py = inverse[3] + x * inverse[4] + y * inverse[5];
  }
  void to_geo(double px, double py, double& x, double& y) const {
    x = geo[0] + px * geo[1] + py * geo[2];
    y = geo[3] + px * geo[4] + py * geo[5];
  }
};

namespace {

using MetricRing = std::vector<std::array<double, 2>>;

// A footprint on the primary raster's grid, in metres from the grid's corner (x across, y down).
struct GridFootprint {
  std::vector<MetricRing> rings;
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  double cx = 0, cy = 0;  // the outer ring's centroid
  bool valid = false;
};

// Footprints bucketed by where they lie, to find those near a pixel.
class FootprintIndex {
 public:
  FootprintIndex(const std::vector<GridFootprint>& fps, double cell) : fps_(fps), cell_(cell) {
    for (std::size_t i = 0; i < fps.size(); ++i)
      if (fps[i].valid)
        for (long long gx = key(fps[i].min_x); gx <= key(fps[i].max_x); ++gx)
          for (long long gy = key(fps[i].min_y); gy <= key(fps[i].max_y); ++gy) cells_[{gx, gy}].push_back(i);
  }
  // Whether (x, y) lies inside a footprint other than `self`, or within `margin` of one.
  bool near_other(std::size_t self, double x, double y, double margin) const {
    const auto it = cells_.find({key(x), key(y)});
    if (it == cells_.end()) return false;
    for (std::size_t i : it->second) {
      if (i == self) continue;
      const GridFootprint& f = fps_[i];
      if (x < f.min_x - margin || x > f.max_x + margin || y < f.min_y - margin || y > f.max_y + margin) continue;
      const Where w = where(f.rings, x, y);
      if (w.inside || w.distance < margin) return true;
    }
    return false;
  }

 private:
  long long key(double v) const { return static_cast<long long>(std::floor(v / cell_)); }
  const std::vector<GridFootprint>& fps_;
  double cell_;
  std::map<std::pair<long long, long long>, std::vector<std::size_t>> cells_;
};

}  // namespace

ElevationSurvey::ElevationSurvey(const Params& params) {
  if (!params.dsm.empty() && !params.ndsm.empty())
    throw InputError("--dsm and --ndsm", "give a DSM (with or without a DTM) or an nDSM, not both");
  if (params.dsm.empty() && params.ndsm.empty() && !params.dtm.empty())
    throw InputError(params.dtm, "--dtm gives the ground; the roofs need --dsm");
  if (!params.dsm.empty() && is_point_file(params.dsm)) {
    PointGrids points = grid_points(params.dsm, params);
    dsm_ = std::make_unique<Raster>("dsm", params.dsm, std::move(points.surface), params);
    if (points.ground && params.dtm.empty())
      dtm_ = std::make_unique<Raster>("dtm", params.dsm + " (its ground points)", std::move(points.ground), params);
  } else if (!params.dsm.empty()) {
    dsm_ = std::make_unique<Raster>("dsm", params.dsm, params);
  }
  if (!params.ndsm.empty()) ndsm_ = std::make_unique<Raster>("ndsm", params.ndsm, params);
  if (!params.dtm.empty())
    dtm_ = is_point_file(params.dtm) ? std::make_unique<Raster>("dtm", params.dtm, grid_points(params.dtm, params).surface,
                                                                params)
                                     : std::make_unique<Raster>("dtm", params.dtm, params);
  const Raster& top = dsm_ ? *dsm_ : *ndsm_;
  roof_.pixel_size = std::sqrt(top.sx * top.sy);
  if (params.height_percentile) roof_.percentile = *params.height_percentile;
  if (params.threads) threads_ = static_cast<unsigned>(*params.threads);
  max_memory_mb_ = params.max_memory;
}

ElevationSurvey::~ElevationSurvey() = default;

bool ElevationSurvey::wanted(const Params& params) { return !params.dsm.empty() || !params.ndsm.empty(); }

std::vector<SurveyRasterInfo> ElevationSurvey::describe() const {
  std::vector<SurveyRasterInfo> out;
  for (const Raster* r : {dsm_.get(), dtm_.get(), ndsm_.get()}) {
    if (!r) continue;
    out.push_back(SurveyRasterInfo{r->role, r->path, r->srs.GetName() ? r->srs.GetName() : "",
                                   std::sqrt(r->sx * r->sy), r->unit_name, r->extent(), r->width(), r->height()});
  }
  return out;
}

std::string ElevationSurvey::method() const {
  std::string m = dsm_ ? (dtm_ ? "DSM - DTM" : "DSM, ground from open ground around each building") : "nDSM";
  m += roof_.percentile ? "; roof top: the " + format_number(*roof_.percentile) + "th percentile of the samples"
                        : "; roof top: roof planes (flat: level, pitched: ridge)";
  return m + "; samples 1 m inside the footprint";
}

namespace {

std::string extent_text(const std::array<double, 4>& e) {
  std::ostringstream os;
  os.precision(10);
  os << "x " << e[0] << ".." << e[2] << ", y " << e[1] << ".." << e[3];
  return os.str();
}

// The footprints on `grid`'s pixels, in metres.
std::vector<GridFootprint> on_grid(const std::vector<SurveyPolygon>& footprints, const OGRSpatialReference& crs,
                                   const ElevationSurvey::Raster& grid, std::array<double, 4>& source_extent) {
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&crs, &grid.srs));
  if (!ct) throw InputError(grid.path, "cannot transform the footprints' CRS to the raster's");
  source_extent = {1e300, 1e300, -1e300, -1e300};
  std::vector<GridFootprint> out(footprints.size());
  for (std::size_t f = 0; f < footprints.size(); ++f) {
    GridFootprint& g = out[f];
    g.valid = !footprints[f].empty();
    for (const SurveyRing& ring : footprints[f]) {
      MetricRing m;
      for (auto xy : ring) {
        source_extent = {std::min(source_extent[0], xy[0]), std::min(source_extent[1], xy[1]),
                         std::max(source_extent[2], xy[0]), std::max(source_extent[3], xy[1])};
        if (!ct->Transform(1, &xy[0], &xy[1])) {
          g.valid = false;
          continue;
        }
        double px = 0, py = 0;
        grid.to_pixel(xy[0], xy[1], px, py);
        m.push_back({px * grid.sx, py * grid.sy});
        g.min_x = std::min(g.min_x, px * grid.sx), g.max_x = std::max(g.max_x, px * grid.sx);
        g.min_y = std::min(g.min_y, py * grid.sy), g.max_y = std::max(g.max_y, py * grid.sy);
      }
      g.rings.push_back(std::move(m));
    }
    if (!g.valid || g.rings.front().size() < 3) {
      g.valid = false;
      continue;
    }
    double a = 0, cx = 0, cy = 0;
    const MetricRing& outer = g.rings.front();
    for (std::size_t i = 0; i < outer.size(); ++i) {
      const auto& p = outer[i];
      const auto& q = outer[(i + 1) % outer.size()];
      const double c = (p[0] - outer[0][0]) * (q[1] - outer[0][1]) - (q[0] - outer[0][0]) * (p[1] - outer[0][1]);
      a += c, cx += c * (p[0] + q[0] - 2 * outer[0][0]), cy += c * (p[1] + q[1] - 2 * outer[0][1]);
    }
    if (a == 0) {
      g.valid = false;
      continue;
    }
    g.cx = outer[0][0] + cx / (3 * a), g.cy = outer[0][1] + cy / (3 * a);
  }
  return out;
}

}  // namespace

namespace {

// The windows read at once (one per thread, each the largest footprint's box and, for a DSM alone, the open
// ground around it) against --max-memory (unset: half of this machine's memory); about 24 bytes a pixel, with the
// samples made of it.
void check_memory(const ElevationSurvey::Raster& top, const std::vector<GridFootprint>& grid, double reach,
                  unsigned threads, std::optional<double> max_memory_mb) {
  double largest = 0;
  for (const GridFootprint& g : grid)
    if (g.valid)
      largest = std::max(largest, ((g.max_x - g.min_x + 2 * reach) / top.sx + 2) * ((g.max_y - g.min_y + 2 * reach) / top.sy + 2));
  const double bytes = largest * 24 * thread_count(threads);
  const double limit = max_memory_mb ? *max_memory_mb * 1048576
                                      : static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE) / 2;
  if (bytes > limit)
    throw InputError(top.path, "--" + top.role + ": the windows read under the largest footprint (" +
                                   format_number(std::round(largest)) + " pixels, on " +
                                   std::to_string(thread_count(threads)) + " threads) need about " +
                                   format_number(std::round(bytes / 1048576)) + " MB, above --max-memory " +
                                   format_number(std::round(limit / 1048576)) + " MB; give fewer --threads");
}

// One footprint measured on the survey (ElevationSurvey::measure, one item of its parallel loop).
class FootprintMeasure {
 public:
  // `on_dtm`: each footprint's centroid in the DTM's pixels (nullopt where it cannot be transformed).
  FootprintMeasure(const ElevationSurvey::Raster& top, const ElevationSurvey::Raster* dtm,
                   const std::vector<std::optional<std::array<double, 2>>>& on_dtm, bool ground_from_dsm,
                   const FootprintIndex& index, const RoofOptions& roof)
      : top_(top),
        dtm_(dtm),
        dtm_on_grid_(dtm && dtm->same_grid(top)),
        on_dtm_(on_dtm),
        ground_from_dsm_(ground_from_dsm),
        index_(index),
        roof_(roof) {}

  SurveyResult operator()(const GridFootprint& g, std::size_t self) const {
    SurveyResult r;
    const std::vector<ElevationSample> inside = pixels_inside(top_, g, r.pixels);
    r.samples = static_cast<int>(inside.size());
    if (inside.size() < 4 || inside.size() < kMinValidShare * r.pixels) {
      r.status = SurveyResult::Status::too_few_samples;
      r.reason = std::to_string(inside.size()) + " valid survey samples of " + std::to_string(r.pixels) +
                 " pixels under the footprint (at least 4 and " + format_number(kMinValidShare * 100) + "% needed)";
      return r;
    }
    std::vector<ElevationSample> samples;
    for (double margin : {kInwardMargin, kInwardMargin / 2, 0.0}) {
      samples.clear();
      for (const ElevationSample& s : inside)
        if (s.inset >= margin) samples.push_back(s);
      if (samples.size() >= 8 || margin == 0) break;
    }
    const std::optional<RoofEstimate> roof = estimate_roof(samples, roof_);
    r.samples = static_cast<int>(samples.size());
    if (!roof) {
      r.status = SurveyResult::Status::no_roof;
      r.reason = "no roof plane holds enough of the " + std::to_string(samples.size()) + " survey samples";
      return r;
    }
    r.kind = roof->kind;
    r.spread = roof->spread;
    if (dtm_) r.ground = dtm_ground(g, self);
    if (ground_from_dsm_) r.ground = open_ground(top_, g, self);
    if (!dtm_ && !ground_from_dsm_) {  // an nDSM: the samples are heights
      r.height = roof->top;
    } else if (r.ground) {
      r.height = roof->top - *r.ground;
    } else {
      r.status = SurveyResult::Status::too_few_samples;
      r.reason = dtm_ ? "the DTM has no ground at the footprint's centroid"
                      : "too little open ground around the building (within 32 m, outside every other footprint)";
      return r;
    }
    r.status = SurveyResult::Status::ok;
    return r;
  }

 private:
  struct Window {
    int x0, y0, w, h;
  };
  Window window(const GridFootprint& g, double reach) const {
    const int x0 = std::max(0, static_cast<int>(std::floor((g.min_x - reach) / top_.sx)));
    const int y0 = std::max(0, static_cast<int>(std::floor((g.min_y - reach) / top_.sy)));
    const int x1 = std::min(top_.width(), static_cast<int>(std::ceil((g.max_x + reach) / top_.sx)));
    const int y1 = std::min(top_.height(), static_cast<int>(std::ceil((g.max_y + reach) / top_.sy)));
    return {x0, y0, x1 - x0, y1 - y0};
  }

  // The valid samples of `raster` (on the DSM's grid) at pixel centres inside the footprint, each with its inset;
  // `pixels`: all centres inside.
  std::vector<ElevationSample> pixels_inside(const ElevationSurvey::Raster& raster, const GridFootprint& g,
                                             int& pixels) const {
    const Window win = window(g, 0);
    const std::vector<double> z = raster.read(win.x0, win.y0, win.w, win.h);
    std::vector<ElevationSample> out;
    RowScan scan(g.rings, kInsetReach);
    for (int j = 0; j < win.h; ++j) {
      scan.row((win.y0 + j + 0.5) * top_.sy);
      for (int i = 0; i < win.w; ++i) {
        const double x = (win.x0 + i + 0.5) * top_.sx, y = (win.y0 + j + 0.5) * top_.sy;
        const Where at = scan.at(x, y);
        if (!at.inside) continue;
        ++pixels;
        const double v = z[static_cast<std::size_t>(j) * win.w + i];
        if (!std::isnan(v)) out.push_back({x - g.cx, y - g.cy, v, at.distance, win.x0 + i, win.y0 + j});
      }
    }
    return out;
  }

  // The DTM's ground at the centroid: on the DSM's grid, the plane through the DTM under the footprint (RANSAC, so
  // that its noise averages out and a slope is followed); on another grid, bilinear at the centroid.
  std::optional<double> dtm_ground(const GridFootprint& g, std::size_t self) const {
    if (dtm_on_grid_) {
      int pixels = 0;
      const std::vector<ElevationSample> under = pixels_inside(*dtm_, g, pixels);
      if (under.size() >= kMinValidShare * pixels)
        if (const auto z = ground_at(under, 0, 0, roof_.plane_tolerance)) return z;
      // Ground points stop at the walls: their grid has none under the roof, but around the building.
      if (const auto z = open_ground(*dtm_, g, self)) return z;
    }
    if (!on_dtm_[self]) return std::nullopt;
    return dtm_->at((*on_dtm_[self])[0], (*on_dtm_[self])[1]);
  }

  // The ground at the centroid from open ground around the building: within the first radius that gives enough
  // samples, outside every footprint by the margin.
  std::optional<double> open_ground(const ElevationSurvey::Raster& raster, const GridFootprint& g,
                                    std::size_t self) const {
    // Pixels outside the footprint with their distance to it (-1 once checked against the other footprints).
    std::vector<std::pair<double, ElevationSample>> outside;
    std::vector<ElevationSample> ground;
    std::optional<Window> seen;
    for (double radius : kGroundRadii) {
      const Window win = window(g, radius);
      const std::vector<double> z = raster.read(win.x0, win.y0, win.w, win.h);
      // Farther out, every few pixels: open ground is plentiful there or absent, and one in a few tells which.
      const int stride = std::max(1, static_cast<int>(radius / kGroundRadii.front()));
      RowScan scan(g.rings, radius);
      for (int j = 0; j < win.h; ++j) {
        scan.row((win.y0 + j + 0.5) * top_.sy);
        for (int i = 0; i < win.w; ++i) {
          const int col = win.x0 + i, row = win.y0 + j;
          if (col % stride || row % stride) continue;
          if (seen && col >= seen->x0 && col < seen->x0 + seen->w && row >= seen->y0 && row < seen->y0 + seen->h)
            continue;
          const double v = z[static_cast<std::size_t>(j) * win.w + i];
          if (std::isnan(v)) continue;
          const double x = (col + 0.5) * top_.sx, y = (row + 0.5) * top_.sy;
          const Where at = scan.at(x, y);
          if (!at.inside && at.distance > kInwardMargin && at.distance < radius)
            outside.push_back({at.distance, {x - g.cx, y - g.cy, v, 0, col, row}});
        }
      }
      seen = win;
      for (auto& [distance, sample] : outside) {  // checked against the other footprints once, when in reach
        if (distance > radius || distance < 0) continue;
        if (!index_.near_other(self, sample.x + g.cx, sample.y + g.cy, kInwardMargin)) ground.push_back(sample);
        distance = -1;
      }
      if (ground.size() >= kGroundSamples) break;
    }
    return ground_at(ground, 0, 0, roof_.plane_tolerance);
  }

  const ElevationSurvey::Raster& top_;
  const ElevationSurvey::Raster* dtm_;
  bool dtm_on_grid_;  // the DTM has the DSM's pixels
  const std::vector<std::optional<std::array<double, 2>>>& on_dtm_;
  bool ground_from_dsm_;
  const FootprintIndex& index_;
  const RoofOptions& roof_;
};

}  // namespace

std::vector<SurveyResult> ElevationSurvey::measure(const std::vector<SurveyPolygon>& footprints,
                                                   const OGRSpatialReference& crs) const {
  const Raster& top = dsm_ ? *dsm_ : *ndsm_;
  std::array<double, 4> source_extent{};
  const std::vector<GridFootprint> grid = on_grid(footprints, crs, top, source_extent);
  const double w_m = top.width() * top.sx, h_m = top.height() * top.sy;
  auto covered = [&](const GridFootprint& g) {
    return g.valid && g.max_x > 0 && g.min_x < w_m && g.max_y > 0 && g.min_y < h_m;
  };
  if (!footprints.empty() && std::none_of(grid.begin(), grid.end(), covered))
    throw InputError(top.path, "--" + top.role + ": the raster (" + extent_text(top.extent()) + " in " +
                                   top.srs.GetName() + ") covers none of the footprints (" +
                                   extent_text(source_extent) + " in " + crs.GetName() + ")");
  check_memory(top, grid, dsm_ && !dtm_ ? kGroundRadii.back() : 0, threads_, max_memory_mb_);
  const FootprintIndex index(grid, 16.0);  // metres: a few footprints per cell
  std::vector<std::optional<std::array<double, 2>>> on_dtm(grid.size());
  if (dtm_) {
    std::unique_ptr<OGRCoordinateTransformation> to_dtm(OGRCreateCoordinateTransformation(&top.srs, &dtm_->srs));
    for (std::size_t f = 0; f < grid.size(); ++f) {
      double x = 0, y = 0;
      top.to_geo(grid[f].cx / top.sx, grid[f].cy / top.sy, x, y);
      if (!to_dtm || !to_dtm->Transform(1, &x, &y)) continue;
      on_dtm[f].emplace();
      dtm_->to_pixel(x, y, (*on_dtm[f])[0], (*on_dtm[f])[1]);
    }
  }
  const FootprintMeasure measure_one(top, dtm_.get(), on_dtm, dsm_ && !dtm_, index, roof_);

  std::vector<SurveyResult> results(footprints.size());
  parallel_for_or_throw(grid.size(), threads_, [&](std::size_t f) {
    if (!covered(grid[f])) {
      results[f].reason = "the survey does not cover the footprint";
      return;
    }
    results[f] = measure_one(grid[f], f);
  });
  return results;
}

}  // namespace citymorph::io

namespace citymorph::io {

TerrainSource sample_terrain(const std::string& source, const Params& params,
                             const std::vector<std::array<double, 2>>& points, const OGRSpatialReference& crs,
                             std::vector<double>& z, std::vector<char>& outside) {
  std::unique_ptr<ElevationSurvey::Raster> raster;
  if (is_point_file(source)) {
    PointGrids grids = grid_points(source, params);
    const bool classified = static_cast<bool>(grids.ground);
    raster = std::make_unique<ElevationSurvey::Raster>("terrain", source + (classified ? " (its ground points)" : ""),
                                                       classified ? std::move(grids.ground) : std::move(grids.surface),
                                                       params);
  } else {
    raster = std::make_unique<ElevationSurvey::Raster>("terrain", source, params);
  }
  const ElevationSurvey::Raster& r = *raster;
  std::vector<double> px(points.size()), py(points.size());
  {
    std::vector<double> x(points.size()), y(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) x[k] = points[k][0], y[k] = points[k][1];
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&crs, &r.srs));
    if (!ct || !ct->Transform(points.size(), x.data(), y.data()))
      throw InputError(r.path, "--terrain: the domain cannot be transformed from the footprints' CRS to the data's");
    for (std::size_t k = 0; k < points.size(); ++k) r.to_pixel(x[k], y[k], px[k], py[k]);
  }
  z.assign(points.size(), std::nan(""));
  outside.assign(points.size(), 1);
  // One window holding every point inside the data, read once.
  int x0 = r.width(), y0 = r.height(), x1 = -1, y1 = -1;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!(px[k] >= 0 && py[k] >= 0 && px[k] <= r.width() && py[k] <= r.height())) continue;
    outside[k] = 0;
    x0 = std::min(x0, std::max(0, static_cast<int>(std::floor(px[k] - 0.5))));
    y0 = std::min(y0, std::max(0, static_cast<int>(std::floor(py[k] - 0.5))));
    x1 = std::max(x1, std::min(r.width() - 1, static_cast<int>(std::floor(px[k] - 0.5)) + 1));
    y1 = std::max(y1, std::min(r.height() - 1, static_cast<int>(std::floor(py[k] - 0.5)) + 1));
  }
  TerrainSource out{r.path, r.srs.GetName() ? r.srs.GetName() : "", std::sqrt(r.sx * r.sy), r.extent()};
  if (x1 < x0 || y1 < y0) return out;
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  const std::vector<double> window = r.read(x0, y0, w, h);
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (outside[k]) continue;
    const int cx = std::clamp(static_cast<int>(std::floor(px[k] - 0.5)), x0, x1);
    const int cy = std::clamp(static_cast<int>(std::floor(py[k] - 0.5)), y0, y1);
    const int ex = std::min(cx + 1, x1), ey = std::min(cy + 1, y1);
    const double fx = std::clamp(px[k] - 0.5 - cx, 0.0, 1.0), fy = std::clamp(py[k] - 0.5 - cy, 0.0, 1.0);
    double sum = 0, weight = 0;
    for (int j = cy; j <= ey; ++j)
      for (int i = cx; i <= ex; ++i) {
        const double v = window[static_cast<std::size_t>(j - y0) * w + (i - x0)];
        const double wt = (i == cx ? 1 - fx : fx) * (j == cy ? 1 - fy : fy) + 1e-9;
        if (!std::isnan(v)) sum += wt * v, weight += wt;
      }
    if (weight > 0) z[k] = sum / weight;
  }
  return out;
}

}  // namespace citymorph::io
