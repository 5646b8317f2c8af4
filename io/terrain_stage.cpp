#include "io/terrain_stage.h"

#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/errors.h"
#include "core/number_text.h"
#include "core/stage_counts.h"
#include "io/elevation_survey.h"
#include "io/frame.h"
#include "io/gdal_util.h"

namespace citymorph::io {
namespace {

constexpr double kMaxNodes = 4e6;       // the grid's step grows until it has at most this many nodes
constexpr double kRoofClearance = 1.0;  // a raised roof stands this far above the terrain's highest point under it

// Lengths in this stage's messages, to 4 significant digits.
std::string metres(double v) { return metres_text(v, 4); }

std::string source_of(const Params& params) { return params.terrain == "dtm" ? params.dtm : params.terrain; }

// The error of data that does not cover the domain (without --terrain-pad), naming the shortfall.
InputError shortfall(const std::string& source, const TerrainSource& data, double beyond_m2, double domain_m2) {
  std::ostringstream why;
  why << std::fixed;
  why.precision(0);
  why << "--terrain: the elevation data (" << data.crs << ", extent " << data.extent[0] << ", " << data.extent[1]
      << " to " << data.extent[2] << ", " << data.extent[3] << ") does not cover the flow domain: " << beyond_m2
      << " m2 of its " << domain_m2 << " m2 (" << std::setprecision(1) << 100.0 * beyond_m2 / domain_m2
      << "%) lie beyond it; give data that covers it, a smaller --domain-size, or --terrain-pad";
  return InputError(source, why.str());
}

// The stage's counts: the grid sampled, the data's gaps in the domain, the terrain built.
struct TerrainCounts {
  double grid_step = 0, data_pixel = 0;
  double filled_area = 0, padded_area = 0;  // m2 of the domain without elevation data: filled, padded
  std::size_t triangles = 0, vertices = 0;
  double relief = 0, min_z = 0, max_z = 0, boundary_z = 0, tolerance = 0, buffer = 0, max_error = 0;

  template <typename F>
  void each(F&& f) const {
    f("grid_step", grid_step);
    f("data_pixel", data_pixel);
    f("filled_area", filled_area);
    f("padded_area", padded_area);
    f("triangles", static_cast<double>(triangles));
    f("vertices", static_cast<double>(vertices));
    f("relief", relief);
    f("min_z", min_z);
    f("max_z", max_z);
    f("boundary_z", boundary_z);
    f("tolerance", tolerance);
    f("buffer", buffer);
    f("max_error", max_error);
  }
};

// The findings and counts of the domain's ground filled (no-data) and padded (beyond the data).
void report_gaps(const std::string& source, double filled_m2, double padded_m2, Report& report, TerrainCounts& counts) {
  if (filled_m2 > 0) {
    Finding& f = report.add(Code::terrain_filled, source + ": " + metres(filled_m2) +
                                                      "2 of the domain had no elevation: filled from their neighbours");
    f.file = source;
    f.measured = filled_m2;
  }
  if (padded_m2 > 0) {
    Finding& f = report.add(Code::terrain_padded, source + ": " + metres(padded_m2) +
                                                      "2 of the domain lie beyond the elevation data: flat at the "
                                                      "boundary height (--terrain-pad)");
    f.file = source;
    f.measured = padded_m2;
  }
  counts.filled_area = filled_m2;
  counts.padded_area = padded_m2;
}

// The grid over the domain's rectangle, its nodes sampled from the data (no-data filled, reported).
HeightGrid sample_grid(const CityModel& model, const std::array<Point, 4>& corners, double step, const Params& params,
                       Report& report, TerrainCounts& counts) {
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (const Point& c : corners)
    xmin = std::min(xmin, c.x()), ymin = std::min(ymin, c.y()), xmax = std::max(xmax, c.x()), ymax = std::max(ymax, c.y());
  // On the millimetre grid, as every other vertex of the model.
  step = std::ceil(std::max(step, std::sqrt((xmax - xmin) * (ymax - ymin) / kMaxNodes)) * 1000) / 1000;
  HeightGrid g;
  g.step = step;
  g.x0 = std::round(std::floor(xmin / step) * step * 1000) / 1000;
  g.y0 = std::round(std::floor(ymin / step) * step * 1000) / 1000;
  g.nx = static_cast<int>(std::ceil((xmax - g.x0) / step)) + 1;
  g.ny = static_cast<int>(std::ceil((ymax - g.y0) / step)) + 1;
  const FrameTransform tf(model.frame);
  std::vector<std::array<double, 2>> points(static_cast<std::size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      auto& p = points[static_cast<std::size_t>(j) * g.nx + i];
      tf.to_source(Point(g.x0 + i * step, g.y0 + j * step), p[0], p[1]);
    }
  ensure_gdal();
  OGRSpatialReference crs;
  const std::string source = source_of(params);
  if (model.frame.source_crs_wkt.empty() || crs.importFromWkt(model.frame.source_crs_wkt.c_str()) != OGRERR_NONE)
    throw InputError(source, "--terrain: the footprints have no CRS to place the elevation data in; give --assume-crs");
  crs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::vector<char> outside;
  const TerrainSource data = sample_terrain(source, params, points, crs, g.z, outside);

  // Only nodes inside the domain matter (the grid is the rectangle's bounding box).
  auto in_domain = [&](std::size_t k) {
    const double x = g.x0 + static_cast<double>(k % g.nx) * step, y = g.y0 + static_cast<double>(k / g.nx) * step;
    for (int c = 0; c < 4; ++c) {
      const Point &a = corners[c], &b = corners[(c + 1) % 4];
      if ((b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x()) < -step * std::hypot(b.x() - a.x(), b.y() - a.y()))
        return false;
    }
    return true;
  };
  std::size_t beyond = 0, nodes = 0;
  std::vector<char> missing(g.z.size(), 0);
  g.covered.assign(g.z.size(), 1);
  for (std::size_t k = 0; k < g.z.size(); ++k) {
    if (outside[k]) {
      g.covered[k] = 0;
      if (in_domain(k)) ++beyond;
    } else if (std::isnan(g.z[k])) {
      missing[k] = 1;
    }
    if (in_domain(k)) ++nodes;
  }
  const double cell_area = step * step;
  if (beyond > 0 && choice<Switch>(params, &Params::terrain_pad) == Switch::off)
    throw shortfall(source, data, static_cast<double>(beyond) * cell_area, static_cast<double>(nodes) * cell_area);
  // No-data inside the data: filled from the neighbours, counted where it lies in the domain.
  std::size_t missing_in_domain = 0;
  for (std::size_t k = 0; k < missing.size(); ++k) missing_in_domain += missing[k] && in_domain(k);
  std::vector<char> unknown = missing;
  for (std::size_t k = 0; k < unknown.size(); ++k)
    if (!g.covered[k]) unknown[k] = 1, g.z[k] = std::nan("");
  fill_missing(g.z, unknown, g.nx, g.ny);
  for (std::size_t k = 0; k < g.z.size(); ++k)
    if (std::isnan(g.z[k])) g.z[k] = 0, g.covered[k] = 0;  // no value anywhere near: eased to the boundary
  report_gaps(source, static_cast<double>(missing_in_domain) * cell_area, static_cast<double>(beyond) * cell_area,
              report, counts);
  counts.grid_step = step;
  counts.data_pixel = data.pixel_size;
  return g;
}

// Each building on the terrain: its base the lowest terrain along its outline, its roof at its ground (the survey's,
// else that base) + its height, raised when the terrain reaches it.
void place_buildings(CityModel& model, const Params& params, Report& report) {
  const Terrain& t = *model.terrain;
  for (Building& b : model.buildings) {
    double low = 1e300, high = -1e300;
    for_each_ring(b.footprint, [&](const Ring& r) {
      for (const Point& p : r) low = std::min(low, t.z_at(p)), high = std::max(high, t.z_at(p));
    });
    double roof = b.ground.value_or(low) + b.height;
    if (roof < high + kRoofClearance) {
      Finding& f = report.add(Code::terrain_roof_raised,
                              "building " + std::to_string(b.id) + ": its roof (" + metres(roof) +
                                  ") is not above the terrain along its outline (up to " + metres(high) +
                                  "): raised to " + metres(high + kRoofClearance));
      f.buildings = {b.id};
      f.sources = b.source_ids();
      f.location = b.footprint.outer_boundary()[0];
      f.measured = roof - high;
      roof = high + kRoofClearance;
    }
    b.base = low;
    b.height = round_height(roof - low);
    const double slope = steepest_slope_under(t, b.id);
    if (slope * 100 > params.max_slope) {
      Finding& f = report.add(Code::terrain_steep, "building " + std::to_string(b.id) + ": the terrain under it rises " +
                                                       std::to_string(static_cast<int>(std::lround(slope * 100))) +
                                                       "% (more than --max-slope)");
      f.buildings = {b.id};
      f.sources = b.source_ids();
      f.location = b.footprint.outer_boundary()[0];
      f.measured = slope * 100;
      f.tolerance = params.max_slope;
    }
  }
}

// The domain's box and background mesh, from the terrain's lowest point to the same clearance above the highest
// roof as on flat ground; the point in the air still in the top layer of cells.
void lift_domain(Domain& d, const CityModel& model) {
  const Terrain& t = *model.terrain;
  double top = t.max_z;
  for (const Building& b : model.buildings) top = std::max(top, b.top());
  const double clearance = d.z1 - d.h_max;
  MeshSizes& m = d.mesh;
  d.z0 = std::floor(t.min_z) - m.cell;
  d.z1 = top + clearance;
  m.cells[2] = std::max(1, static_cast<int>(std::ceil((d.z1 - d.z0) / m.cell - 1e-9)));
  const double dz = (d.z1 - d.z0) / m.cells[2];
  m.location_in_mesh[2] = d.z0 + (m.cells[2] - 1 + 0.6) * dz;
  m.refinement_box[2] = t.min_z;
  m.refinement_box[5] = std::min(d.z1, top + d.h_max / 2);
}

}  // namespace

bool wants_terrain(const Params& params) { return params.terrain != "flat"; }

void TerrainStage::check() const {
  if (params_.terrain == "dtm" && params_.dtm.empty())
    throw ParamError("--terrain dtm: give the terrain model with --dtm (or a file: --terrain FILE)");
}

void TerrainStage::run(CityModel& model, Report& report, StageRecord& record) {
  if (!model.domain) throw std::logic_error("terrain: no flow domain (the domain stage did not run)");
  Domain& d = *model.domain;
  const std::array<Point, 4> corners = domain_corners(d);
  TerrainOptions options;
  options.corners = corners;
  options.tolerance = params_.terrain_tolerance.value_or(d.mesh.cell / 16);
  const double room = std::min({d.buildings[0] - d.x0, d.buildings[1] - d.y0, d.x1 - d.buildings[2], d.y1 - d.buildings[3]});
  options.buffer = params_.terrain_buffer.value_or(std::max(0.0, room / 2));
  TerrainCounts counts;
  const HeightGrid grid = sample_grid(model, corners, d.mesh.wall_cell, params_, report, counts);
  std::vector<TerrainFootprint> footprints;
  for (const Building& b : model.buildings) footprints.push_back({b.id, &b.footprint});
  try {
    model.terrain = build_terrain(grid, footprints, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(source_of(params_), std::string("--terrain: ") + e.what());
  }
  model.flat_bases = choice<Switch>(params_, &Params::flat_bases) == Switch::on;
  place_buildings(model, params_, report);
  lift_domain(d, model);
  report.domain = d;
  const Terrain& t = *model.terrain;
  counts.triangles = t.triangles.size();
  counts.vertices = t.vertices.size();
  counts.relief = t.relief();
  counts.min_z = t.min_z;
  counts.max_z = t.max_z;
  counts.boundary_z = t.boundary_z;
  counts.tolerance = t.tolerance;
  counts.buffer = t.buffer;
  counts.max_error = t.max_error;
  record_counts(record, counts);
}

}  // namespace citymorph::io
