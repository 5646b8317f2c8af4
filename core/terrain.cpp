#include "core/terrain.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace citymorph {
namespace {

constexpr int kRounds = 200;  // more than enough: each round halves the largest triangles' errors

using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;  // index into Terrain::vertices
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;           // the building over it, or -1
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

double millimetres(double z) { return std::round(z * 1000) / 1000; }

double smooth_step(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Signed distance from p to the rectangle's nearest side (positive inside).
double inside_distance(const std::array<Point, 4>& c, double x, double y) {
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const Point &a = c[k], &b = c[(k + 1) % 4];
    const double ex = b.x() - a.x(), ey = b.y() - a.y();
    d = std::min(d, (ex * (y - a.y()) - ey * (x - a.x())) / std::hypot(ex, ey));
  }
  return d;
}

// Distance (in nodes, 8-neighbour chamfer) from every node to the nearest node with `seed` set.
std::vector<double> chamfer_distance(const std::vector<char>& seed, int nx, int ny) {
  const double inf = std::numeric_limits<double>::infinity(), diagonal = std::sqrt(2.0);
  std::vector<double> d(seed.size(), inf);
  for (std::size_t k = 0; k < seed.size(); ++k)
    if (seed[k]) d[k] = 0;
  auto relax = [&](int i, int j, int di, int dj, double w) {
    const int a = i + di, b = j + dj;
    if (a < 0 || b < 0 || a >= nx || b >= ny) return;
    double& here = d[static_cast<std::size_t>(j) * nx + i];
    here = std::min(here, d[static_cast<std::size_t>(b) * nx + a] + w);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      relax(i, j, -1, 0, 1), relax(i, j, 0, -1, 1), relax(i, j, -1, -1, diagonal), relax(i, j, 1, -1, diagonal);
    }
  for (int j = ny; j-- > 0;)
    for (int i = nx; i-- > 0;) {
      relax(i, j, 1, 0, 1), relax(i, j, 0, 1, 1), relax(i, j, 1, 1, diagonal), relax(i, j, -1, 1, diagonal);
    }
  return d;
}

double squared_distance_to_segment(const Point& p, const Point& a, const Point& b) {
  const double ex = b.x() - a.x(), ey = b.y() - a.y(), len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((p.x() - a.x()) * ex + (p.y() - a.y()) * ey) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = p.x() - (a.x() + t * ex), dy = p.y() - (a.y() + t * ey);
  return dx * dx + dy * dy;
}

// Nodes the TIN may take: inside the rectangle (half a step from its sides), off every footprint and at least a
// third of a step from its edges, so that no inserted node splits a constraint or makes a sliver beside one.
std::vector<char> eligible_nodes(const HeightGrid& g, const std::vector<TerrainFootprint>& footprints,
                                 const std::array<Point, 4>& corners) {
  std::vector<char> ok(static_cast<std::size_t>(g.nx) * g.ny, 0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      ok[static_cast<std::size_t>(j) * g.nx + i] = inside_distance(corners, g.x0 + i * g.step, g.y0 + j * g.step) >= 0.5 * g.step;
  const double margin = g.step / 3;
  for (const TerrainFootprint& f : footprints) {
    const CGAL::Bbox_2 box = f.footprint->outer_boundary().bbox();
    const int i0 = std::max(0, static_cast<int>(std::floor((box.xmin() - margin - g.x0) / g.step)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((box.xmax() + margin - g.x0) / g.step)));
    const int j0 = std::max(0, static_cast<int>(std::floor((box.ymin() - margin - g.y0) / g.step)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((box.ymax() + margin - g.y0) / g.step)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        char& here = ok[static_cast<std::size_t>(j) * g.nx + i];
        if (!here) continue;
        const Point p(g.x0 + i * g.step, g.y0 + j * g.step);
        bool inside = f.footprint->outer_boundary().bounded_side(p) != CGAL::ON_UNBOUNDED_SIDE;
        for (const Ring& h : f.footprint->holes())
          if (h.bounded_side(p) == CGAL::ON_BOUNDED_SIDE) inside = false;
        bool near = false;
        for_each_ring(*f.footprint, [&](const Ring& r) {
          for (auto e = r.edges_begin(); e != r.edges_end() && !near; ++e)
            near = squared_distance_to_segment(p, e->source(), e->target()) < margin * margin;
        });
        if (inside || near) here = 0;
      }
  }
  return ok;
}

class TinBuilder {
 public:
  explicit TinBuilder(Terrain& out) : out_(out) {}

  Cdt::Vertex_handle vertex(const Point& p, double z, Cdt::Face_handle hint = {}) {
    const std::size_t before = cdt_.number_of_vertices();
    Cdt::Vertex_handle v = cdt_.insert(p, hint);
    if (cdt_.number_of_vertices() != before) {
      v->info() = out_.vertices.size();
      out_.vertices.push_back({p.x(), p.y(), millimetres(z)});
    }
    return v;
  }

  Cdt& cdt() { return cdt_; }

  // The TIN's elevation at p inside finite face f (the plane through its three vertices).
  double on_face(Cdt::Face_handle f, double x, double y) const {
    const auto& a = out_.vertices[f->vertex(0)->info()];
    const auto& b = out_.vertices[f->vertex(1)->info()];
    const auto& c = out_.vertices[f->vertex(2)->info()];
    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    const double u = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    const double v = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
    return a[2] + u * (b[2] - a[2]) + v * (c[2] - a[2]);
  }

 private:
  Terrain& out_;
  Cdt cdt_;
};

// Greedy insertion: each round, the node farthest from the TIN in every triangle that has one beyond the
// tolerance. Returns the largest difference measured in the last round.
double refine(TinBuilder& tin, const HeightGrid& g, std::vector<char> eligible, double tolerance) {
  Cdt& cdt = tin.cdt();
  double worst = 0;
  for (int round = 0; round < kRounds; ++round) {
    struct Best {
      double error;
      std::size_t node;
    };
    std::unordered_map<const void*, Best> best;  // face -> its worst node
    worst = 0;
    Cdt::Face_handle hint;
    for (std::size_t k = 0; k < eligible.size(); ++k) {
      if (!eligible[k]) continue;
      const double x = g.x0 + static_cast<double>(k % g.nx) * g.step, y = g.y0 + static_cast<double>(k / g.nx) * g.step;
      Cdt::Locate_type type;
      int li = 0;
      const Cdt::Face_handle f = cdt.locate(Point(x, y), type, li, hint);
      hint = f;
      if (type == Cdt::VERTEX || type == Cdt::OUTSIDE_CONVEX_HULL || type == Cdt::OUTSIDE_AFFINE_HULL ||
          (type == Cdt::EDGE && cdt.is_constrained(Cdt::Edge(f, li)))) {
        eligible[k] = 0;
        continue;
      }
      const double error = std::abs(g.z[k] - tin.on_face(f, x, y));
      worst = std::max(worst, error);
      if (error <= tolerance) continue;
      auto [it, fresh] = best.try_emplace(&*f, Best{error, k});
      if (!fresh && error > it->second.error) it->second = {error, k};
    }
    if (best.empty()) break;
    std::vector<std::size_t> nodes;
    for (const auto& [face, b] : best) nodes.push_back(b.node);
    std::sort(nodes.begin(), nodes.end());  // the insertion order, and so the TIN, does not depend on addresses
    for (std::size_t k : nodes) {
      tin.vertex(Point(g.x0 + static_cast<double>(k % g.nx) * g.step, g.y0 + static_cast<double>(k / g.nx) * g.step), g.z[k]);
      eligible[k] = 0;
    }
  }
  return worst;
}

// Each face on the left of a footprint edge (the inside of its building) and those reached from it without
// crossing a constraint belong to the building; every other face is ground.
void mark_owners(Cdt& cdt, const std::map<std::pair<Point, Point>, int>& edge_owner) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<Cdt::Face_handle> todo;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    for (int i = 0; i < 3; ++i) {
      if (!cdt.is_constrained(Cdt::Edge(f, i))) continue;
      auto it = edge_owner.find({f->vertex(Cdt::ccw(i))->point(), f->vertex(Cdt::cw(i))->point()});
      if (it == edge_owner.end() || f->info() != -1) continue;
      f->info() = it->second;
      todo.push_back(f);
      while (!todo.empty()) {
        const Cdt::Face_handle g = todo.front();
        todo.pop_front();
        for (int k = 0; k < 3; ++k) {
          const Cdt::Face_handle n = g->neighbor(k);
          if (cdt.is_infinite(n) || n->info() != -1 || cdt.is_constrained(Cdt::Edge(g, k))) continue;
          n->info() = g->info();
          todo.push_back(n);
        }
      }
    }
}

std::string where(const Point& p) {
  std::string s = "(";
  s += std::to_string(p.x());
  s += ", ";
  s += std::to_string(p.y());
  s += ")";
  return s;
}

}  // namespace

double HeightGrid::sample(double x, double y) const {
  const double u = std::clamp((x - x0) / step, 0.0, static_cast<double>(nx - 1));
  const double v = std::clamp((y - y0) / step, 0.0, static_cast<double>(ny - 1));
  const int i = std::min(static_cast<int>(u), std::max(0, nx - 2)), j = std::min(static_cast<int>(v), std::max(0, ny - 2));
  const int i1 = std::min(i + 1, nx - 1), j1 = std::min(j + 1, ny - 1);
  const double fu = u - i, fv = v - j;
  return (at(i, j) * (1 - fu) + at(i1, j) * fu) * (1 - fv) + (at(i, j1) * (1 - fu) + at(i1, j1) * fu) * fv;
}

std::size_t fill_missing(std::vector<double>& z, std::vector<char>& missing, int nx, int ny) {
  std::size_t filled = 0;
  bool any_known = false;
  for (char m : missing) any_known = any_known || !m;
  if (!any_known) return 0;
  for (;;) {
    std::vector<std::pair<std::size_t, double>> now;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * nx + i;
        if (!missing[k]) continue;
        double sum = 0;
        int n = 0;
        for (auto [di, dj] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
          const std::size_t m = static_cast<std::size_t>(b) * nx + a;
          if (!missing[m]) sum += z[m], ++n;
        }
        if (n) now.emplace_back(k, sum / n);
      }
    if (now.empty()) return filled;
    for (auto [k, value] : now) z[k] = value, missing[k] = 0;
    filled += now.size();
  }
}

HeightGrid eased_grid(const HeightGrid& grid, const std::array<Point, 4>& corners, double buffer, double* boundary_z) {
  std::vector<char> uncovered(grid.z.size());
  for (std::size_t k = 0; k < grid.z.size(); ++k) uncovered[k] = !grid.covered[k];
  const std::vector<double> to_uncovered = chamfer_distance(uncovered, grid.nx, grid.ny);
  std::vector<double> distance(grid.z.size());
  double sum = 0, all = 0;
  std::size_t n = 0, n_all = 0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * grid.nx + i;
      distance[k] = std::min(inside_distance(corners, grid.x0 + i * grid.step, grid.y0 + j * grid.step),
                             to_uncovered[k] * grid.step);
      if (!grid.covered[k]) continue;
      all += grid.z[k], ++n_all;
      if (distance[k] < buffer) sum += grid.z[k], ++n;
    }
  const double zb = millimetres(n ? sum / static_cast<double>(n) : n_all ? all / static_cast<double>(n_all) : 0);
  if (boundary_z) *boundary_z = zb;
  HeightGrid out = grid;
  for (std::size_t k = 0; k < out.z.size(); ++k) {
    const double w = buffer > 0 ? smooth_step(distance[k] / buffer) : (distance[k] > 0 ? 1.0 : 0.0);
    out.z[k] = grid.covered[k] ? zb + (grid.z[k] - zb) * w : zb;
  }
  return out;
}

Terrain build_terrain(const HeightGrid& raw, const std::vector<TerrainFootprint>& footprints, const TerrainOptions& options) {
  Terrain out;
  out.corners = options.corners;
  out.tolerance = options.tolerance;
  out.buffer = options.buffer;
  const HeightGrid g = eased_grid(raw, options.corners, options.buffer, &out.boundary_z);
  TinBuilder tin(out);
  Cdt& cdt = tin.cdt();
  std::array<Cdt::Vertex_handle, 4> corner;
  for (int k = 0; k < 4; ++k) {
    corner[k] = tin.vertex(options.corners[k], out.boundary_z);
    out.vertex_of[options.corners[k]] = corner[k]->info();
  }
  for (int k = 0; k < 4; ++k) cdt.insert_constraint(corner[k], corner[(k + 1) % 4]);

  std::map<std::pair<Point, Point>, int> edge_owner;  // directed footprint edge (inside on the left) -> building
  std::map<Point, Cdt::Vertex_handle> handle;
  for (const TerrainFootprint& f : footprints)
    for_each_ring(*f.footprint, [&](const Ring& r) {
      for (const Point& p : r) {
        if (inside_distance(options.corners, p.x(), p.y()) <= 0)
          throw std::invalid_argument("building " + std::to_string(f.building) + " reaches beyond the domain at " + where(p));
        const Cdt::Vertex_handle v = tin.vertex(p, g.sample(p.x(), p.y()));
        handle[p] = v;
        out.vertex_of[p] = v->info();
      }
    });
  for (const TerrainFootprint& f : footprints)
    for_each_ring(*f.footprint, [&](const Ring& r) {
      for (auto e = r.edges_begin(); e != r.edges_end(); ++e) {
        edge_owner[{e->source(), e->target()}] = f.building;
        cdt.insert_constraint(handle.at(e->source()), handle.at(e->target()));
      }
    });
  for (const TerrainFootprint& f : footprints)
    for_each_ring(*f.footprint, [&](const Ring& r) {
      for (auto e = r.edges_begin(); e != r.edges_end(); ++e) {
        if (!cdt.is_edge(handle.at(e->source()), handle.at(e->target())))
          throw std::invalid_argument("the edge from " + where(e->source()) + " to " + where(e->target()) +
                                      " of building " + std::to_string(f.building) + " meets another footprint");
      }
    });
  // Crossing constraints would have added vertices of their own.
  if (out.vertices.size() != cdt.number_of_vertices())
    throw std::invalid_argument("footprints cross one another: the terrain cannot hold them as they are");

  std::vector<char> eligible = eligible_nodes(g, footprints, options.corners);
  out.grid_nodes = static_cast<std::size_t>(std::count(eligible.begin(), eligible.end(), 1));
  out.max_error = refine(tin, g, std::move(eligible), options.tolerance);
  mark_owners(cdt, edge_owner);

  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    out.owner.push_back(f->info());
    if (f->info() >= 0) out.floors[f->info()].push_back(out.triangles.size() - 1);
  }
  out.min_z = std::numeric_limits<double>::infinity();
  out.max_z = -out.min_z;
  for (const auto& v : out.vertices) out.min_z = std::min(out.min_z, v[2]), out.max_z = std::max(out.max_z, v[2]);
  return out;
}

double steepest_slope_under(const Terrain& terrain, int id) {
  double steepest = 0;
  const auto floors = terrain.floors.find(id);
  if (floors == terrain.floors.end()) return 0;
  for (std::size_t t : floors->second) {
    const auto& a = terrain.vertices[terrain.triangles[t][0]];
    const auto& b = terrain.vertices[terrain.triangles[t][1]];
    const auto& c = terrain.vertices[terrain.triangles[t][2]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    if (nz != 0) steepest = std::max(steepest, std::hypot(nx, ny) / std::abs(nz));
  }
  return steepest;
}

}  // namespace citymorph
