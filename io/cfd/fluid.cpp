#include "io/cfd/fluid.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "core/geometry_stats.h"
#include "core/solids/loops.h"
#include "core/solids/terrain_solid.h"
#include "core/wind_rose.h"

namespace citymorph::cfd {

using solids::Edge;
using solids::PlanarFace;
using solids::Solid;
using solids::boundary_loops;
using solids::faces_of;
using solids::for_each_edge;
using solids::for_each_solid;
using solids::ground_triangles;
using solids::solid_problem;
using solids::unit_normal;

namespace {

// The fluid's faces gathered in the local frame, every vertex once (by its coordinates), turned into the wind frame
// at the end.
class FluidBuilder {
 public:
  FluidBuilder() { solid_.name = "fluid"; }

  std::size_t vertex(double x, double y, double z) {
    auto [it, fresh] = index_.try_emplace({x, y, z}, solid_.vertices.size());
    if (fresh) solid_.vertices.push_back({x, y, z});
    return it->second;
  }

  // A face given by its loops of points (outer first), counter-clockwise seen from outside the fluid.
  void face(const std::vector<std::vector<std::array<double, 3>>>& loops, std::array<double, 3> normal,
            const std::string& name) {
    PlanarFace f{{}, normal, name};
    for (const auto& loop : loops) {
      std::vector<std::size_t> ids;
      for (const auto& p : loop) ids.push_back(vertex(p[0], p[1], p[2]));
      f.loops.push_back(std::move(ids));
    }
    solid_.faces.push_back(std::move(f));
  }

  // The faces of a building solid that face the air (all but its floors), turned inside out: the fluid is outside.
  void building_faces(const Solid& building) {
    for (const PlanarFace& f : building.faces) {
      if (f.normal[2] < 0) continue;  // a floor: on the ground, a hole of the ground face
      std::vector<std::vector<std::array<double, 3>>> loops;
      for (const auto& loop : f.loops) {
        std::vector<std::array<double, 3>> pts;
        for (auto it = loop.rbegin(); it != loop.rend(); ++it) pts.push_back(building.vertices[*it]);
        loops.push_back(std::move(pts));
      }
      face(loops, {-f.normal[0], -f.normal[1], -f.normal[2]}, building.name);
    }
  }

  Solid take() { return std::move(solid_); }

 private:
  Solid solid_;
  std::map<std::tuple<double, double, double>, std::size_t> index_;
};

// The footprint edges that bound a unit's floor, interior on the left: every edge of its buildings whose reverse is
// not an edge of another of them.
std::vector<Edge> floor_boundary(const CityModel& model, const SolidUnit& unit) {
  std::vector<Edge> all;
  for (std::size_t i : unit.buildings)
    for_each_edge(model.buildings[i].footprint, [&](const Point& p, const Point& q) { all.push_back({p, q}); });
  if (!unit.grouped) return all;
  std::vector<Edge> sorted = all, out;
  std::sort(sorted.begin(), sorted.end());
  for (const Edge& e : all)
    if (!std::binary_search(sorted.begin(), sorted.end(), Edge{e.second, e.first})) out.push_back(e);
  return out;
}


// The flat ground: the domain's outline (counter-clockwise) less every unit's floor, as faces (a courtyard's ground
// one of its own).
void flat_ground(FluidBuilder& b, const CityModel& model, const std::vector<SolidUnit>& plan,
                 const std::vector<Point>& outline, const Domain& d, FluidSolid& out) {
  std::vector<Edge> ground;
  for (std::size_t k = 0; k < outline.size(); ++k) ground.push_back({outline[k], outline[(k + 1) % outline.size()]});
  for (const SolidUnit& unit : plan) {
    for (const Edge& e : floor_boundary(model, unit)) ground.push_back({e.second, e.first});
    for (std::size_t i : unit.buildings) {
      const Building& bu = model.buildings[i];
      if (bu.base != d.z0) throw std::runtime_error("fluid: building " + std::to_string(bu.id) + " is not on the ground");
      out.buildings_volume += footprint_area(bu.footprint) * bu.height;
    }
  }
  std::string problem;
  for (const auto& face : faces_of(boundary_loops(ground, &problem), &problem)) {
    std::vector<std::vector<std::array<double, 3>>> loops;
    for (const auto& loop : face) {
      std::vector<std::array<double, 3>> pts;
      for (auto it = loop.rbegin(); it != loop.rend(); ++it) pts.push_back({it->x(), it->y(), d.z0});  // from below
      loops.push_back(std::move(pts));
    }
    b.face(loops, {0, 0, -1}, "ground");
  }
  if (!problem.empty()) throw std::runtime_error("fluid: the ground around the buildings: " + problem);
}

// The terrain's ground: each of its triangles off the buildings a face seen from below. The domain's volume is the
// prism from every terrain triangle up to the top, a building's the prisms from its floor up to its roof.
void terrain_ground(FluidBuilder& b, const CityModel& model, const Terrain& t, const Domain& d, FluidSolid& out) {
  auto prism = [&](std::size_t k, double top) {
    const auto &p = t.vertices[t.triangles[k][0]], &q = t.vertices[t.triangles[k][1]], &r = t.vertices[t.triangles[k][2]];
    const double area = ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1])) / 2;
    return area * (top - (p[2] + q[2] + r[2]) / 3);
  };
  for (std::size_t k : ground_triangles(model)) {
    const auto &p = t.vertices[t.triangles[k][0]], &q = t.vertices[t.triangles[k][1]], &r = t.vertices[t.triangles[k][2]];
    const std::array<double, 3> up = unit_normal(p, q, r);
    b.face({{r, q, p}}, {-up[0], -up[1], -up[2]}, "ground");  // seen from below
  }
  for (std::size_t k = 0; k < t.triangles.size(); ++k) out.domain_volume += prism(k, d.z1);
  for (const Building& bu : model.buildings) {
    auto floors = t.floors.find(bu.id);
    if (floors == t.floors.end()) continue;
    for (std::size_t k : floors->second) out.buildings_volume += prism(k, bu.top());
  }
}

// A round or polygonal domain's sides, each facet named by its sector, and its top; returns the outline on the
// ground (counter-clockwise) and its area.
std::vector<Point> rose_sides(FluidBuilder& b, const Domain& d, double& area) {
  const Rose& r = *d.rose;
  const std::vector<Point> outline = r.corners();
  const std::size_t n = outline.size();
  std::vector<std::array<double, 3>> top;
  area = 0;
  for (std::size_t m = 0; m < n; ++m) {
    const Point& p = outline[m];
    const Point& q = outline[(m + 1) % n];
    const double px = CGAL::to_double(p.x()), py = CGAL::to_double(p.y());
    const double qx = CGAL::to_double(q.x()), qy = CGAL::to_double(q.y());
    area += (px * qy - qx * py) / 2;
    const double len = std::hypot(qy - py, px - qx);
    const int sector = side_sector(m, r.sectors, r.facets);
    b.face({{{px, py, d.z0}, {qx, qy, d.z0}, {qx, qy, d.z1}, {px, py, d.z1}}}, {(qy - py) / len, (px - qx) / len, 0},
           sector_name(sector));
    top.push_back({px, py, d.z1});
  }
  b.face({top}, {0, 0, 1}, "top");
  return outline;
}

}  // namespace

Solid in_wind_frame(Solid solid, const WindFrame& frame) {
  for (auto& v : solid.vertices) {
    const Point w = frame.to_wind(Point(v[0], v[1]));
    v = {w.x(), w.y(), v[2]};
  }
  for (PlanarFace& f : solid.faces) {
    const Point n = frame.to_wind(Point(f.normal[0], f.normal[1]));  // linear: the origin is shared
    f.normal = {n.x(), n.y(), f.normal[2]};
  }
  return solid;
}

FluidSolid fluid_solid(const CityModel& model, const std::vector<SolidUnit>& plan, const Domain& d) {
  FluidSolid out;
  FluidBuilder b;
  const WindFrame& wf = d.frame;
  // The domain's corners in the local frame, computed once so that the faces sharing them share them exactly.
  std::array<std::array<double, 3>, 8> c;  // 0..3 on the ground (x0 y0, x1 y0, x1 y1, x0 y1), 4..7 on top
  const std::array<Point, 4> corners = domain_corners(d);
  const Terrain* terrain = model.terrain ? &*model.terrain : nullptr;
  if (terrain && model.flat_bases)
    throw std::runtime_error("fluid: with --flat-bases the buildings are sunk into the terrain; the fluid needs walls "
                             "that end on it (leave --flat-bases off)");
  const double ground_z = terrain ? terrain->boundary_z : d.z0;  // the sides' bottom
  for (int k = 0; k < 4; ++k) {
    c[k] = {corners[k].x(), corners[k].y(), ground_z};
    c[k + 4] = {corners[k].x(), corners[k].y(), d.z1};
  }
  std::vector<Point> outline;  // on the ground, counter-clockwise
  double area = 0;             // of the outline
  if (d.rose) {
    if (terrain) throw std::runtime_error("fluid: a round or polygonal domain on a terrain is not built yet");
    outline = rose_sides(b, d, area);
  } else {
    const std::array<double, 3> along{wf.ux, wf.uy, 0}, left{-wf.uy, wf.ux, 0};
    b.face({{c[0], c[4], c[7], c[3]}}, {-along[0], -along[1], 0}, "inlet");
    b.face({{c[1], c[2], c[6], c[5]}}, along, "outlet");
    b.face({{c[0], c[1], c[5], c[4]}}, {-left[0], -left[1], 0}, "sides");
    b.face({{c[3], c[7], c[6], c[2]}}, left, "sides");
    b.face({{c[4], c[5], c[6], c[7]}}, {0, 0, 1}, "top");
    for (int k = 0; k < 4; ++k) outline.emplace_back(c[k][0], c[k][1]);
    area = (d.x1 - d.x0) * (d.y1 - d.y0);
  }

  if (terrain) {
    terrain_ground(b, model, *terrain, d, out);
  } else {
    flat_ground(b, model, plan, outline, d, out);
  }

  for_each_solid(model, plan, nullptr, [&](const Solid& s) { b.building_faces(s); });
  Solid solid = b.take();
  if (const auto why = solid_problem(solid))
    throw std::runtime_error("fluid: the domain less the buildings is not one closed manifold solid: " + *why);
  out.solid = in_wind_frame(std::move(solid), wf);
  if (!terrain) out.domain_volume = area * (d.z1 - d.z0);
  return out;
}

}  // namespace citymorph::cfd
