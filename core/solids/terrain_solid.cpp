#include "core/solids/terrain_solid.h"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace citymorph::solids {
namespace {

// Faces gathered with every vertex once (by its coordinates).
class SurfaceBuilder {
 public:
  explicit SurfaceBuilder(std::string name) { solid_.name = std::move(name); }
  std::size_t vertex(const std::array<double, 3>& p) {
    auto [it, fresh] = index_.try_emplace({p[0], p[1], p[2]}, solid_.vertices.size());
    if (fresh) solid_.vertices.push_back(p);
    return it->second;
  }
  void face(const std::vector<std::array<double, 3>>& loop, const std::array<double, 3>& normal, const std::string& name) {
    PlanarFace f{{{}}, normal, name};
    for (const auto& p : loop) f.loops[0].push_back(vertex(p));
    solid_.faces.push_back(std::move(f));
  }
  Solid take() { return std::move(solid_); }

 private:
  Solid solid_;
  std::map<std::tuple<double, double, double>, std::size_t> index_;
};

void top_faces(SurfaceBuilder& b, const Terrain& t, const std::vector<std::size_t>& triangles) {
  for (std::size_t k : triangles) {
    const auto &p = t.vertices[t.triangles[k][0]], &q = t.vertices[t.triangles[k][1]], &r = t.vertices[t.triangles[k][2]];
    b.face({p, q, r}, unit_normal(p, q, r), "ground");
  }
}

const Terrain& terrain_of(const CityModel& model) {
  if (!model.terrain) throw std::logic_error("no terrain (the terrain stage did not run)");
  return *model.terrain;
}

}  // namespace

std::vector<std::size_t> ground_triangles(const CityModel& model) {
  const Terrain& t = terrain_of(model);
  std::set<int> standing;
  for (const Building& b : model.buildings) standing.insert(b.id);
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < t.triangles.size(); ++k)
    if (!standing.count(t.owner[k])) out.push_back(k);
  return out;
}

Solid terrain_slab(const CityModel& model, bool holes, double bottom_z) {
  const Terrain& t = terrain_of(model);
  SurfaceBuilder b("terrain");
  std::vector<std::size_t> top;
  if (holes) {
    top = ground_triangles(model);
  } else {
    for (std::size_t k = 0; k < t.triangles.size(); ++k) top.push_back(k);
  }
  top_faces(b, t, top);
  // The sides as the walls are laid out (a@lo, b@lo, b@hi, a@hi), outside to the right of the counter-clockwise
  // rectangle; the top edge of each is one terrain edge, the boundary being flat and never split.
  for (int k = 0; k < 4; ++k) {
    const Point &a = t.corners[k], &c = t.corners[(k + 1) % 4];
    const double dx = c.x() - a.x(), dy = c.y() - a.y(), len = std::hypot(dx, dy);
    b.face({{a.x(), a.y(), bottom_z}, {c.x(), c.y(), bottom_z}, {c.x(), c.y(), t.boundary_z}, {a.x(), a.y(), t.boundary_z}},
           {dy / len, -dx / len, 0}, "terrain_side");
  }
  std::vector<std::array<double, 3>> bottom;
  for (int k = 4; k-- > 0;) bottom.push_back({t.corners[k].x(), t.corners[k].y(), bottom_z});
  b.face(bottom, {0, 0, -1}, "terrain_bottom");
  return b.take();
}

Solid terrain_surface(const CityModel& model, double skirt) {
  const Terrain& t = terrain_of(model);
  SurfaceBuilder b("ground");
  top_faces(b, t, ground_triangles(model));
  // The corners pushed out along the rectangle's diagonals' directions (its sides' outward normals summed).
  std::array<std::array<double, 3>, 4> inner, outer;
  for (int k = 0; k < 4; ++k) {
    const Point &p = t.corners[(k + 3) % 4], &c = t.corners[k], &n = t.corners[(k + 1) % 4];
    const double ax = c.x() - p.x(), ay = c.y() - p.y(), la = std::hypot(ax, ay);
    const double bx = n.x() - c.x(), by = n.y() - c.y(), lb = std::hypot(bx, by);
    const double ox = ay / la + by / lb, oy = -ax / la - bx / lb;  // outward normals of the two sides at c
    inner[k] = {c.x(), c.y(), t.boundary_z};
    outer[k] = {c.x() + ox * skirt, c.y() + oy * skirt, t.boundary_z};
  }
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    b.face({inner[j], inner[k], outer[k]}, {0, 0, 1}, "ground");
    b.face({inner[j], outer[k], outer[j]}, {0, 0, 1}, "ground");
  }
  return b.take();
}

Solid without_floors(Solid s) {
  std::vector<PlanarFace> kept;
  for (PlanarFace& f : s.faces)
    if (f.normal[2] >= 0) kept.push_back(std::move(f));
  s.faces = std::move(kept);
  return s;
}

}  // namespace citymorph::solids
