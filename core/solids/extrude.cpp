#include "core/solids/extrude.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/box_pairs.h"
#include "core/fault_injection.h"
#include "core/solids/loops.h"

namespace citymorph::solids {
namespace {

std::pair<Point, Point> undirected(const Point& a, const Point& b) { return a < b ? std::pair{a, b} : std::pair{b, a}; }

// Terrain triangle t as a floor face, seen from below; `vertex(point, z)` gives the solid's vertex index.
template <typename VertexOf>
PlanarFace terrain_face(const Terrain& terrain, std::size_t t, VertexOf&& vertex) {
  std::vector<std::size_t> loop;
  std::array<std::array<double, 3>, 3> p;
  for (int k = 0; k < 3; ++k) {
    p[k] = terrain.vertices[terrain.triangles[t][2 - k]];
    loop.push_back(vertex(Point(p[k][0], p[k][1]), p[k][2]));
  }
  return PlanarFace{{std::move(loop)}, unit_normal(p[0], p[1], p[2])};
}

// The floor of building `id` on the terrain: the terrain's triangles under it, each a face of `s`.
template <typename VertexOf>
void terrain_floors(Solid& s, const Terrain& terrain, int id, VertexOf&& vertex) {
  auto floors = terrain.floors.find(id);
  if (floors == terrain.floors.end()) throw std::runtime_error("the terrain has no floor under building " + std::to_string(id));
  for (std::size_t t : floors->second) s.faces.push_back(terrain_face(terrain, t, vertex));
}

}  // namespace

std::size_t WallSplits::EdgeHash::operator()(const std::pair<Point, Point>& e) const {
  std::size_t h = 0;
  for (double c : {e.first.x(), e.first.y(), e.second.x(), e.second.y()})
    h = h * 1000003u ^ std::hash<double>{}(c);
  return h;
}

WallSplits::WallSplits(const CityModel& model) {
  for (const Building& b : model.buildings)
    for_each_edge(b.footprint, [&](const Point& p, const Point& q) {
      tops_[undirected(p, q)].emplace_back(b.id, b.top());
      tops_[{p, p}].emplace_back(b.id, b.top());
    });
}

std::vector<double> WallSplits::at(const Point& p, const Building& building) const { return at(p, p, building); }

std::vector<double> WallSplits::at(const Point& a, const Point& b, const Building& building) const {
  std::vector<double> out;
  auto it = tops_.find(undirected(a, b));
  if (it == tops_.end()) return out;
  const double z0 = building.base, z1 = building.top();
  for (auto [id, top] : it->second)
    if (id != building.id && top > z0 && top < z1) out.push_back(top);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// One function: the vertex columns it builds first are what the floor, the roof and every wall face take their
// vertices from; each of those parts is a few lines.
Solid extrude(const Building& building, const WallSplits* splits, const Terrain* ground) {
  fault_injection::check(fault_injection::Site::solid, std::span<const int>(&building.id, 1));
  Solid s;
  s.building = building.id;
  s.name = "building_" + std::to_string(building.id);
  const double z1 = building.top();
  auto bottom_at = [&](const Point& p) { return ground ? ground->z_at(p) : building.base; };
  std::vector<const Ring*> rings{&building.footprint.outer_boundary()};
  for (const Ring& h : building.footprint.holes()) rings.push_back(&h);

  // Each footprint vertex carries a column of heights: its bottom, the splits of its two walls above it, top.
  std::vector<std::vector<std::vector<double>>> edge_splits(rings.size());   // [ring][edge i->i+1]
  std::vector<std::vector<std::map<double, std::size_t>>> column(rings.size());  // [ring][vertex] z -> index
  std::map<Point, std::size_t> bottom;  // footprint vertex -> its bottom vertex
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    const std::size_t n = ring.size();
    edge_splits[r].resize(n);
    if (splits)
      for (std::size_t i = 0; i < n; ++i) edge_splits[r][i] = splits->at(ring[i], ring[(i + 1) % n], building);
    column[r].resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double z0 = bottom_at(ring[i]);
      std::set<double> zs{z0, z1};
      zs.insert(edge_splits[r][i].begin(), edge_splits[r][i].end());
      zs.insert(edge_splits[r][(i + n - 1) % n].begin(), edge_splits[r][(i + n - 1) % n].end());
      if (splits)
        for (double z : splits->at(ring[i], building)) zs.insert(z);
      for (double z : zs) {
        if (z < z0) continue;  // a split below the terrain here
        column[r][i][z] = s.vertices.size();
        s.vertices.push_back({ring[i].x(), ring[i].y(), z});
      }
      if (ground) bottom[ring[i]] = column[r][i].at(z0);
    }
  }
  PlanarFace top{{}, {0, 0, 1}};
  for (std::size_t r = 0; r < rings.size(); ++r) {
    std::vector<std::size_t> up;
    for (std::size_t i = 0; i < rings[r]->size(); ++i) up.push_back(column[r][i].at(z1));  // as the ring runs
    top.loops.push_back(std::move(up));
  }
  if (ground) {
    terrain_floors(s, *ground, building.id, [&](const Point& p, double) { return bottom.at(p); });
  } else {
    PlanarFace floor{{}, {0, 0, -1}};
    for (std::size_t r = 0; r < rings.size(); ++r) {
      std::vector<std::size_t> down;
      for (std::size_t i = rings[r]->size(); i-- > 0;) down.push_back(column[r][i].begin()->second);  // seen from below
      floor.loops.push_back(std::move(down));
    }
    s.faces.push_back(std::move(floor));
  }
  s.faces.push_back(std::move(top));
  // Walls: the shell runs counter-clockwise and holes clockwise, so the outside is to the right of each edge.
  // A wall split at the neighbours' tops becomes one face per level; every face takes the column vertices
  // inside its height range, so the vertical edges are split the same way on both faces sharing them. The lowest
  // face starts at each end's bottom (the terrain's there).
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const double dx = ring[j].x() - ring[i].x(), dy = ring[j].y() - ring[i].y(), len = std::hypot(dx, dy);
      const double lo_i = column[r][i].begin()->first, lo_j = column[r][j].begin()->first;
      std::vector<double> levels{std::max(lo_i, lo_j)};
      for (double z : edge_splits[r][i])
        if (z > levels.front()) levels.push_back(z);
      levels.push_back(z1);
      for (std::size_t k = 0; k + 1 < levels.size(); ++k) {
        const double lo_a = k ? levels[k] : lo_i, lo_b = k ? levels[k] : lo_j, hi = levels[k + 1];
        std::vector<std::size_t> loop{column[r][i].at(lo_a), column[r][j].at(lo_b)};
        for (auto it = column[r][j].upper_bound(lo_b); it != column[r][j].end() && it->first <= hi; ++it)
          loop.push_back(it->second);  // up the b side, ending at b@hi
        for (auto it = column[r][i].lower_bound(hi); ; --it) {  // down the a side, from a@hi, above lo
          if (it->first <= lo_a) break;
          loop.push_back(it->second);
          if (it == column[r][i].begin()) break;
        }
        s.faces.push_back(PlanarFace{{std::move(loop)}, {dy / len, -dx / len, 0}});
      }
    }
  }
  return s;
}

namespace {

// One function, as extrude: the walls, roofs and floors it gathers share one vertex index and the columns of breaks.
Solid build_group(const CityModel& model, const std::vector<std::size_t>& members, std::string* problem) {
  Solid s;
  const Building& first = model.buildings[members.front()];
  s.building = first.id;
  s.group = true;
  s.name = "group_" + std::to_string(first.id);
  const double base = first.base;
  const Terrain* ground = ground_of(model);
  auto bottom_at = [&](const Point& p) { return ground ? ground->z_at(p) : base; };

  std::map<Edge, std::size_t> owner;  // directed footprint edge -> member
  for (std::size_t m = 0; m < members.size(); ++m)
    for_each_edge(model.buildings[members[m]].footprint, [&](const Point& p, const Point& q) { owner[{p, q}] = m; });
  auto top_of = [&](std::size_t m) { return model.buildings[members[m]].top(); };

  std::vector<Edge> floor;
  std::map<double, std::vector<Edge>> roofs;  // roof level -> its boundary edges
  struct Wall {
    Point p, q;
    double lo_p, lo_q, hi;
  };
  std::vector<Wall> walls;
  std::map<Point, std::set<double>> column;  // the heights at which each vertex's vertical edges break
  for (std::size_t m = 0; m < members.size(); ++m) {
    const double top = top_of(m);
    for_each_edge(model.buildings[members[m]].footprint, [&](const Point& p, const Point& q) {
      auto other = owner.find({q, p});
      if (other == owner.end()) {  // an outer wall: from the ground up
        floor.push_back({p, q});
        roofs[top].push_back({p, q});
        walls.push_back({p, q, bottom_at(p), bottom_at(q), top});
        column[p].insert({bottom_at(p), top});
        column[q].insert({bottom_at(q), top});
        return;
      }
      const double beyond = top_of(other->second);
      if (beyond != top) roofs[top].push_back({p, q});
      if (beyond < top) {
        walls.push_back({p, q, beyond, beyond, top});
        for (const Point* v : {&p, &q}) column[*v].insert({beyond, top});
      }
    });
  }

  std::map<std::tuple<double, double, double>, std::size_t> index;
  auto vertex = [&](const Point& p, double z) {
    auto [it, fresh] = index.try_emplace({p.x(), p.y(), z}, s.vertices.size());
    if (fresh) s.vertices.push_back({p.x(), p.y(), z});
    return it->second;
  };
  auto horizontal = [&](const std::vector<Edge>& edges, double z, bool downwards) {
    for (const auto& face : faces_of(boundary_loops(edges, problem), problem)) {
      PlanarFace f{{}, {0, 0, downwards ? -1.0 : 1.0}};
      for (const auto& loop : face) {
        std::vector<std::size_t> ids;
        for (const Point& p : loop) ids.push_back(vertex(p, z));
        if (downwards) std::reverse(ids.begin(), ids.end());  // seen from below
        f.loops.push_back(std::move(ids));
      }
      s.faces.push_back(std::move(f));
    }
  };
  if (ground) {
    for (std::size_t m : members) terrain_floors(s, *ground, model.buildings[m].id, vertex);
  } else {
    horizontal(floor, base, true);
  }
  for (const auto& [z, edges] : roofs) horizontal(edges, z, false);
  // Each wall as in extrude: a@lo, b@lo, up the b side to b@hi, a@hi, down the a side, taking every break of the
  // two vertical edges inside its height range.
  for (const Wall& w : walls) {
    const double dx = w.q.x() - w.p.x(), dy = w.q.y() - w.p.y(), len = std::hypot(dx, dy);
    std::vector<std::size_t> loop{vertex(w.p, w.lo_p), vertex(w.q, w.lo_q)};
    const std::set<double>& up = column.at(w.q);
    for (auto it = up.upper_bound(w.lo_q); it != up.end() && *it <= w.hi; ++it) loop.push_back(vertex(w.q, *it));
    const std::set<double>& down = column.at(w.p);
    for (auto it = std::make_reverse_iterator(down.upper_bound(w.hi)); it != down.rend() && *it > w.lo_p; ++it)
      loop.push_back(vertex(w.p, *it));
    s.faces.push_back(PlanarFace{{std::move(loop)}, {dy / len, -dx / len, 0}});
  }
  return s;
}

std::string where(const std::array<double, 3>& v) {
  std::ostringstream os;
  os.precision(10);
  os << '(' << v[0] << ", " << v[1] << ", " << v[2] << ')';
  return os.str();
}

}  // namespace

std::vector<std::vector<std::size_t>> wall_groups(const CityModel& model) {
  std::map<std::pair<Point, Point>, std::size_t> first_owner;  // undirected edge -> building
  std::vector<std::pair<std::size_t, std::size_t>> shared;      // buildings with a common edge and base
  for (std::size_t i = 0; i < model.buildings.size(); ++i)
    for_each_edge(model.buildings[i].footprint, [&](const Point& p, const Point& q) {
      auto [it, fresh] = first_owner.try_emplace(undirected(p, q), i);
      if (!fresh && (ground_of(model) || model.buildings[it->second].base == model.buildings[i].base))
        shared.emplace_back(it->second, i);
    });
  return linked_groups(model.buildings.size(), shared);
}

Solid extrude_group(const CityModel& model, const std::vector<std::size_t>& members) {
  return build_group(model, members, nullptr);
}

std::optional<std::string> solid_problem(const Solid& solid) {
  std::map<std::pair<std::size_t, std::size_t>, int> uses;  // directed edge -> faces using it
  for (const PlanarFace& f : solid.faces) {
    std::set<std::size_t> on_face;
    for (const auto& loop : f.loops) {
      if (loop.size() < 3) return "a face loop has fewer than three vertices";
      for (std::size_t i = 0; i < loop.size(); ++i) {
        if (!on_face.insert(loop[i]).second) return "vertex " + where(solid.vertices[loop[i]]) + " twice on one face";
        ++uses[{loop[i], loop[(i + 1) % loop.size()]}];
      }
    }
  }
  for (const auto& [edge, n] : uses) {
    auto back = uses.find({edge.second, edge.first});
    if (n != 1 || back == uses.end() || back->second != 1)
      return "the edge from " + where(solid.vertices[edge.first]) + " to " + where(solid.vertices[edge.second]) +
             " is not shared by exactly two faces";
  }
  return std::nullopt;
}

std::vector<SolidUnit> plan_solids(const CityModel& model, bool grouped, std::vector<SplitGroup>* split) {
  std::vector<SolidUnit> plan;
  if (!grouped) {
    for (std::size_t i = 0; i < model.buildings.size(); ++i) plan.push_back({{i}, false});
    return plan;
  }
  for (auto& members : wall_groups(model)) {
    if (members.size() == 1) {
      plan.push_back({std::move(members), false});
      continue;
    }
    std::string problem;
    const Solid solid = build_group(model, members, &problem);
    if (problem.empty()) problem = solid_problem(solid).value_or("");
    if (!problem.empty() && split) split->push_back({members, problem});
    plan.push_back({std::move(members), problem.empty()});
  }
  return plan;
}

std::vector<SolidEdge> solid_edges(const Solid& solid) {
  std::set<std::pair<std::size_t, std::size_t>> seen;
  std::vector<SolidEdge> out;
  for (const PlanarFace& f : solid.faces)
    for (const auto& loop : f.loops)
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const std::size_t a = std::min(loop[i], loop[(i + 1) % loop.size()]);
        const std::size_t b = std::max(loop[i], loop[(i + 1) % loop.size()]);
        if (seen.emplace(a, b).second) out.push_back({a, b});
      }
  return out;
}

}  // namespace citymorph::solids
