#include "io/cfd/domain_stage.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/geometry_stats.h"
#include "core/number_text.h"
#include "core/wind_rose.h"
#include "repair/validate/mesh_features.h"

namespace citymorph::cfd {
namespace {

std::string times_h(double factor, double h) {
  std::string text = number_text(factor);
  text += " x H_max = ";
  text += metres_text(factor * h);
  return text;
}

}  // namespace

double frontal_area(const std::vector<Building>& buildings, const WindFrame& frame) {
  // Each building: the interval it spans across the flow, and its top; the union by a sweep across the flow, the
  // tallest building over each stretch counting.
  std::vector<std::pair<double, std::pair<int, double>>> events;  // (y, (+1 opens / -1 closes, top))
  for (const Building& b : buildings) {
    const Ring& outer = b.footprint.outer_boundary();
    if (outer.is_empty()) continue;
    double lo = 1e300, hi = -1e300;
    for (const Point& p : outer) {
      const double y = frame.to_wind(p).y();
      lo = std::min(lo, y), hi = std::max(hi, y);
    }
    if (hi > lo) events.push_back({lo, {+1, b.top()}}), events.push_back({hi, {-1, b.top()}});
  }
  std::sort(events.begin(), events.end());
  std::multiset<double> open;
  double area = 0, last = 0;
  for (const auto& [y, e] : events) {
    if (!open.empty()) area += (y - last) * *open.rbegin();
    if (e.first > 0) open.insert(e.second);
    else open.erase(open.find(e.second));
    last = y;
  }
  return area;
}

namespace {

// The explicit --domain box: its extent in the wind frame, the buildings inside it.
void explicit_box(Domain& d, const CityModel& model, const Params& params, const ToLocal& to_local) {
  if (!to_local) throw std::logic_error("--domain needs the input's frame transform");
  const std::vector<double> box = *parse_numbers(params.domain, 4);
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (auto [x, y] : {std::pair{box[0], box[1]}, {box[2], box[1]}, {box[2], box[3]}, {box[0], box[3]}}) {
    const Point w = d.frame.to_wind(to_local(model.frame, x, y));
    xmin = std::min(xmin, w.x()), xmax = std::max(xmax, w.x()), ymin = std::min(ymin, w.y()), ymax = std::max(ymax, w.y());
  }
  if (d.buildings[0] < xmin || d.buildings[2] > xmax || d.buildings[1] < ymin || d.buildings[3] > ymax)
    throw ParamError("--domain " + params.domain + " does not hold every building (give --region to keep only the "
                     "buildings inside it)");
  d.x0 = xmin, d.x1 = xmax, d.y0 = ymin, d.y1 = ymax;
  const std::string rule = "--domain " + params.domain + " (the input's CRS), its extent in the wind frame";
  d.rules[0].second = d.rules[1].second = d.rules[2].second = rule;
}

}  // namespace

namespace {

bool wants_rose(const Params& params) {
  const DomainShape shape = choice<DomainShape>(params, &Params::domain_shape);
  return shape == DomainShape::round || shape == DomainShape::polygon ||
         (shape == DomainShape::automatic && !params.wind_directions.empty());
}

// The buildings' tallest top and extent (local frame) into `d`, the extent's centre into `rose`; returns the
// distance from it to the farthest footprint corner.
double rose_extent(const CityModel& model, Domain& d, Rose& rose) {
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (const Building& b : model.buildings) {
    d.h_max = std::max(d.h_max, b.top());
    for (const Point& p : b.footprint.outer_boundary()) {
      xmin = std::min(xmin, CGAL::to_double(p.x())), xmax = std::max(xmax, CGAL::to_double(p.x()));
      ymin = std::min(ymin, CGAL::to_double(p.y())), ymax = std::max(ymax, CGAL::to_double(p.y()));
    }
  }
  d.buildings = {xmin, ymin, xmax, ymax};
  const double cx = (xmin + xmax) / 2, cy = (ymin + ymax) / 2;
  rose.centre = Point(cx, cy);
  double farthest = 0;
  for (const Building& b : model.buildings)
    for (const Point& p : b.footprint.outer_boundary())
      farthest = std::max(farthest, std::hypot(CGAL::to_double(p.x()) - cx, CGAL::to_double(p.y()) - cy));
  return farthest;
}

// A round or polygonal domain around the buildings (--wind-directions): centred on their extent, its inscribed
// radius the farthest corner plus the larger of the inlet and outlet distances, its top --domain-size's; both grow
// by one factor until the blockage of the worst direction is within --max-blockage.
Domain rose_domain(const CityModel& model, const Params& params) {
  if (!params.domain.empty()) throw ParamError("--domain (a box) and a round or polygonal domain exclude each other");
  const double sectors = params.domain_sectors;
  if (sectors != std::floor(sectors))
    throw ParamError("--domain-sectors " + std::to_string(sectors) + " is not a whole number");
  Domain d;
  d.frame = WindFrame(270);  // the local frame
  Rose rose;
  rose.round = choice<DomainShape>(params, &Params::domain_shape) != DomainShape::polygon;
  rose.sectors = static_cast<int>(sectors);
  rose.facets = rose.round ? 6 : 1;
  const double farthest = rose_extent(model, d, rose);
  const double cx = CGAL::to_double(rose.centre.x()), cy = CGAL::to_double(rose.centre.y());
  const std::vector<double> size = *parse_numbers(params.domain_size, 4);
  const double h = d.h_max;
  rose.radius = rose_radius(farthest, size[0] * h, size[2] * h);
  d.z0 = 0;
  d.z1 = size[3] * h;
  const std::vector<double> directions =
      params.wind_directions.empty() ? std::vector<double>{params.wind_direction} : parse_wind_directions(params.wind_directions);
  auto worst_blockage = [&] {
    double worst = 0;
    for (RoseDirection& r : rose.directions)
      worst = std::max(worst, r.blockage = r.frontal_area / (2 * rose.radius * (d.z1 - d.z0)));
    return worst;
  };
  for (double direction : directions) {
    RoseDirection r;
    r.direction = direction;
    r.frontal_area = frontal_area(model.buildings, WindFrame(direction));
    for (int k = 0; k < rose.sectors; ++k)
      if (sector_is_inlet(k, rose.sectors, direction)) r.inlets.push_back(k);
    rose.directions.push_back(r);
  }
  d.rules = {{"inlet", "the farthest footprint corner, " + metres_text(farthest) +
                           " from the centre, plus the larger of " + times_h(size[0], h) + " (inlet) and " +
                           times_h(size[2], h) +
                           " (outlet) (COST 732 / Franke et al. 2007): radius " + metres_text(rose.radius) +
                           ", so that in every direction the inlet is at least that far upwind"},
             {"sides", "the same radius: the domain is round"},
             {"outlet", "the same radius (City4CFD's round domain is the reference)"},
             {"top", times_h(size[3], h) + " above the ground (--domain-size)"}};
  if (const double worst = worst_blockage(); worst > params.max_blockage) {
    double s = std::sqrt(worst / params.max_blockage);
    const double radius = rose.radius, top = d.z1;
    for (;; s *= 1 + 1e-12) {
      rose.radius = radius * s, d.z1 = top * s;
      if (worst_blockage() <= params.max_blockage) break;
    }
    std::ostringstream why;
    why.precision(4);
    why << "; widened and raised " << s << " times so the blockage ratio of the worst direction is at most "
        << 100 * params.max_blockage << "% (COST 732: below 3%)";
    d.rules[0].second += why.str();
    d.rules[3].second += why.str();
  }
  // The background mesh's box: the polygon's corners with a margin (a sixteenth of the radius, at least 2 m).
  const double circumradius = rose.radius / std::cos(M_PI / (rose.sectors * rose.facets));
  const double margin = std::max(circumradius / 16, 2.0);
  d.x0 = cx - circumradius - margin, d.x1 = cx + circumradius + margin;
  d.y0 = cy - circumradius - margin, d.y1 = cy + circumradius + margin;
  d.frontal_area = 0, d.blockage = 0;
  for (const RoseDirection& r : rose.directions)
    if (r.blockage >= d.blockage) d.frontal_area = r.frontal_area, d.blockage = r.blockage;
  d.rose = std::move(rose);
  return d;
}

}  // namespace

Domain size_domain(const CityModel& model, const Params& params, const ToLocal& to_local) {
  if (model.buildings.empty()) throw InputError("no building left to put in a flow domain");
  if (wants_rose(params)) return rose_domain(model, params);
  if (!params.wind_directions.empty())
    throw ParamError("a box domain is sized for one wind direction: a study of several (--wind-directions) is a "
                     "box case per direction or a round or polygonal domain");
  Domain d;
  d.frame = WindFrame(params.wind_direction);
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (const Building& b : model.buildings) {
    d.h_max = std::max(d.h_max, b.top());
    for (const Point& p : b.footprint.outer_boundary()) {
      const Point w = d.frame.to_wind(p);
      xmin = std::min(xmin, w.x()), xmax = std::max(xmax, w.x());
      ymin = std::min(ymin, w.y()), ymax = std::max(ymax, w.y());
    }
  }
  d.buildings = {xmin, ymin, xmax, ymax};
  const std::vector<double> size = *parse_numbers(params.domain_size, 4);  // checked with the parameters
  const double h = d.h_max;
  const bool guideline = params.domain_size == Params{}.domain_size;
  d.x0 = xmin - size[0] * h;
  d.y0 = ymin - size[1] * h;
  d.x1 = xmax + size[2] * h;
  d.y1 = ymax + size[1] * h;
  d.z0 = 0;
  d.z1 = size[3] * h;
  const std::string source = guideline ? " (COST 732 / Franke et al. 2007" : " (--domain-size";
  d.rules = {{"inlet", times_h(size[0], h) + " upstream of the buildings" + source + (guideline ? "; AIJ: 5 H)" : ")")},
             {"sides", times_h(size[1], h) + " beside them" + source + (guideline ? "; AIJ: 5 H)" : ")")},
             {"outlet", times_h(size[2], h) + " downstream" + source + (guideline ? "; AIJ: at least 10 H)" : ")")},
             {"top", times_h(size[3], h) + " above the ground" + source +
                         (guideline ? ": 5 H above the tallest building)" : ")")}};
  if (!params.domain.empty()) explicit_box(d, model, params, to_local);
  d.frontal_area = frontal_area(model.buildings, d.frame);
  d.blockage = d.frontal_area / ((d.y1 - d.y0) * (d.z1 - d.z0));
  if (d.blockage > params.max_blockage && params.domain.empty()) {
    // Width and height grow by one factor s, so the ratio falls by s^2 to the limit (s nudged until it holds).
    double s = std::sqrt(d.blockage / params.max_blockage);
    const double cy = (d.y0 + d.y1) / 2, half = (d.y1 - d.y0) / 2, top = d.z1;
    for (;; s *= 1 + 1e-12) {
      d.y0 = cy - half * s, d.y1 = cy + half * s, d.z1 = top * s;
      if (d.frontal_area / ((d.y1 - d.y0) * (d.z1 - d.z0)) <= params.max_blockage) break;
    }
    std::ostringstream why;
    why.precision(4);
    why << "; widened and raised " << s << " times so the blockage ratio is at most " << 100 * params.max_blockage
        << "% (COST 732: below 3%)";
    d.rules[1].second += why.str();
    d.rules[3].second += why.str();
    d.blockage = d.frontal_area / ((d.y1 - d.y0) * (d.z1 - d.z0));
  }
  return d;
}

MeshSizes size_mesh(const Domain& d, const CityModel& model, const Params& params) {
  MeshSizes m;
  const double cell = params.cell_size.value_or(std::max(2.0, d.h_max / 4));
  const double wall = params.building_cell_size.value_or(cell / 4);
  m.wall_level = std::max(0, static_cast<int>(std::lround(std::log2(cell / wall))));
  const std::array<double, 3> length{d.x1 - d.x0, d.y1 - d.y0, d.z1 - d.z0};
  for (int k = 0; k < 3; ++k) m.cells[k] = std::max(1, static_cast<int>(std::ceil(length[k] / cell - 1e-9)));
  m.cell = length[0] / m.cells[0];
  m.wall_cell = m.cell / std::pow(2.0, m.wall_level);
  // The refinement box: the buildings and half the tallest one's height around them, up to 1.5 x its height, one
  // level coarser than the walls.
  const double margin = std::max(d.h_max / 2, 2 * m.cell);
  m.refinement_box = {std::max(d.x0, d.buildings[0] - margin), std::max(d.y0, d.buildings[1] - margin), d.z0,
                      std::min(d.x1, d.buildings[2] + margin), std::min(d.y1, d.buildings[3] + margin),
                      std::min(d.z1, 1.5 * d.h_max)};
  // Estimate: the background cells; the box's cells at its level (each background cell split 8^level times); a
  // band three wall cells thick over the buildings' surface at the wall level.
  const double background = static_cast<double>(m.cells[0]) * m.cells[1] * m.cells[2];
  const auto& b = m.refinement_box;
  const int box_level = std::max(0, m.wall_level - 1);
  const double box_volume = (b[3] - b[0]) * (b[4] - b[1]) * (b[5] - b[2]);
  double surface = 0;  // walls and roofs
  for (const Building& bu : model.buildings) {
    double perimeter = 0;
    auto ring = [&](const Ring& r) {
      for (auto e = r.edges_begin(); e != r.edges_end(); ++e) perimeter += std::sqrt(CGAL::to_double(e->squared_length()));
    };
    for_each_ring(bu.footprint, ring);
    surface += perimeter * bu.height + footprint_area(bu.footprint);
  }
  m.estimated_cells = background + box_volume / std::pow(m.cell, 3) * (std::pow(8.0, box_level) - 1) +
                      3 * surface / (m.wall_cell * m.wall_cell);
  // A point in the air: the middle of the top layer of background cells, at fractions of a cell with no finite
  // binary expansion (1/3, 3/7, 3/5), so that no refinement (halving) puts it on a face.
  const double dy = length[1] / m.cells[1], dz = length[2] / m.cells[2];
  m.location_in_mesh = {d.x0 + (m.cells[0] / 2 + 1.0 / 3) * m.cell, d.y0 + (m.cells[1] / 2 + 3.0 / 7) * dy,
                        d.z0 + (m.cells[2] - 1 + 0.6) * dz};
  return m;
}

void DomainStage::run(CityModel& model, Report& report, StageRecord& record) {
  Domain d = size_domain(model, params_, to_local_);
  if (d.blockage > params_.max_blockage) {  // an explicit box is not enlarged: said, not changed
    Finding& w = report.add(Code::domain_blockage, "the --domain box is kept as given, though the buildings block more "
                                                   "than --max-blockage of its cross-section");
    w.severity = Severity::warning;
    w.measured = d.blockage;
    w.tolerance = params_.max_blockage;
  }
  d.mesh = size_mesh(d, model, params_);
  d.features = validate::mesh_features(model, d.mesh.wall_cell);
  for (auto [feature, what] : {std::pair{&d.features.shortest_wall, "walls are shorter"},
                               {&d.features.narrowest_gap, "gaps between buildings are narrower"},
                               {&d.features.smallest_step, "steps between touching roofs are smaller"}}) {
    if (!feature->below) continue;
    Finding& w = report.add(Code::mesh_feature_below_cell,
                            std::to_string(feature->below) + " " + what + " than the wall cell " +
                                metres_text(d.mesh.wall_cell) + " (the smallest " + metres_text(feature->size) +
                                "): the mesh does not resolve them; a larger --feature-size, --cluster-gap or "
                                "--snap-tolerance (or --building-cell-size given first) removes them");
    w.location = feature->where;
    w.measured = feature->size;
    w.tolerance = d.mesh.wall_cell;
  }
  if (meshed_ && d.mesh.estimated_cells > params_.max_cells) {
    std::ostringstream os;
    os << "the mesh of the flow domain is estimated at " << std::llround(d.mesh.estimated_cells) << " cells ("
       << d.mesh.cells[0] << " x " << d.mesh.cells[1] << " x " << d.mesh.cells[2] << " background cells of "
       << metres_text(d.mesh.cell) << ", walls at " << metres_text(d.mesh.wall_cell) << "), more than --max-cells "
       << std::llround(params_.max_cells)
       << "; a larger --cell-size or --building-cell-size, a smaller --domain-size or --region-radius, or a larger "
          "--max-cells changes that";
    throw ParamError(os.str());
  }
  if (const std::string& rule = d.rose ? d.rules[0].second : d.rules[1].second; rule.find("widened") != std::string::npos) {
    Finding& f = report.add(Code::domain_blockage, "the domain's cross-section was enlarged: " + rule);
    f.measured = d.blockage;
    f.tolerance = params_.max_blockage;
  }
  record.counts = {{"h_max", d.h_max},
                   {"length", d.x1 - d.x0},
                   {"width", d.y1 - d.y0},
                   {"height", d.z1 - d.z0},
                   {"frontal_area", d.frontal_area},
                   {"blockage", d.blockage},
                   {"cell", d.mesh.cell},
                   {"wall_cell", d.mesh.wall_cell},
                   {"estimated_cells", d.mesh.estimated_cells},
                   {"shortest_wall", d.features.shortest_wall.size},
                   {"narrowest_gap", d.features.narrowest_gap.size},
                   {"smallest_roof_step", d.features.smallest_step.size}};
  report.domain = d;
  model.domain = std::move(d);
}

}  // namespace citymorph::cfd
