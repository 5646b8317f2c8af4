#include "io/cfd/open_contacts.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/solids/extrude.h"

namespace citymorph::cfd {

using solids::extrude;
using solids::plan_solids;

namespace {

using Direction = Kernel::Direction_2;

Ring& ring_of(Footprint& f, std::size_t r) { return r == 0 ? f.outer_boundary() : *std::next(f.holes_begin(), r - 1); }
const Ring& ring_of(const Footprint& f, std::size_t r) {
  return r == 0 ? f.outer_boundary() : *std::next(f.holes_begin(), r - 1);
}

std::size_t ring_count(const Footprint& f) { return 1 + static_cast<std::size_t>(f.number_of_holes()); }

// A building's interior around one of its vertices: from the direction of the next vertex counter-clockwise to the
// direction of the previous one (the interior is left of every ring, outer or hole).
struct Sector {
  std::size_t building;
  Point next, prev;
  double top;
};

// The sectors around every vertex of the unit's buildings, in the order of the buildings.
std::map<Point, std::vector<Sector>> sectors_of(const CityModel& model, const SolidUnit& unit) {
  std::map<Point, std::vector<Sector>> at;
  for (std::size_t i : unit.buildings) {
    const Footprint& f = model.buildings[i].footprint;
    for (std::size_t r = 0; r < ring_count(f); ++r) {
      const Ring& ring = ring_of(f, r);
      const std::size_t n = ring.size();
      for (std::size_t k = 0; k < n; ++k)
        at[ring[k]].push_back({i, ring[(k + 1) % n], ring[(k + n - 1) % n], model.buildings[i].height});
    }
  }
  return at;
}

// The taller-than-z runs around a vertex (its sectors in counter-clockwise order): sequences of sectors above z, each
// touching the next along a wall.
using Runs = std::vector<std::vector<std::size_t>>;

Runs runs_above(const Point& p, const std::vector<Sector>& s, double z) {
  const std::size_t n = s.size();
  auto linked = [&](std::size_t a, std::size_t b) {  // b follows a counter-clockwise along a shared wall
    return Direction(s[a].prev - p) == Direction(s[b].next - p);
  };
  Runs runs;
  std::vector<bool> taken(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t before = (k + n - 1) % n;
    if (s[k].top <= z || (s[before].top > z && linked(before, k) && n > 1)) continue;
    std::vector<std::size_t> run{k};
    taken[k] = true;
    for (std::size_t j = (k + 1) % n; j != k && s[j].top > z && linked(run.back(), j); j = (j + 1) % n)
      run.push_back(j), taken[j] = true;
    runs.push_back(std::move(run));
  }
  // Every sector above z and linked all round: one run, the whole circle.
  if (runs.empty() && std::all_of(s.begin(), s.end(), [&](const Sector& x) { return x.top > z; })) runs.push_back({});
  return runs;
}

std::string where(const Point& p) {
  std::ostringstream os;
  os.precision(12);
  os << "(" << CGAL::to_double(p.x()) << ", " << CGAL::to_double(p.y()) << ")";
  return os.str();
}

// The point `d` metres from p towards q.
Point towards(const Point& p, const Point& q, double d) {
  const double len = std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q)));
  return p + (q - p) * (d / len);
}

// Inserts c into every ring of the model with the edge a-b (either way round), between a and b.
void split_edge(CityModel& model, const Point& a, const Point& b, const Point& c) {
  for (Building& bu : model.buildings)
    for (std::size_t r = 0; r < ring_count(bu.footprint); ++r) {
      Ring& ring = ring_of(bu.footprint, r);
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const Point& u = ring[k];
        const Point& v = ring[(k + 1) % ring.size()];
        if ((u == a && v == b) || (u == b && v == a)) {
          ring.insert(ring.vertices_begin() + static_cast<std::ptrdiff_t>(k + 1), c);
          break;  // a simple ring has the edge once
        }
      }
    }
}

// Whether the triangle p, a, b (a and b on the building's walls from p) holds no other part of the building.
bool corner_is_clear(const Building& bu, const Point& p, const Point& a, const Point& b) {
  const Kernel::Triangle_2 t(p, a, b);
  const Kernel::Segment_2 cut(a, b);
  const Footprint& f = bu.footprint;
  for (std::size_t r = 0; r < ring_count(f); ++r) {
    const Ring& ring = ring_of(f, r);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Point& u = ring[k];
      const Point& v = ring[(k + 1) % ring.size()];
      if (u == p || v == p) continue;  // the two walls the cut runs along
      if (!t.has_on_unbounded_side(u)) return false;
      if (CGAL::do_intersect(Kernel::Segment_2(u, v), cut)) return false;
    }
  }
  return true;
}

// Opens one contact at p above z: the run to lower loses its corner at p. Returns false when p has none.
bool open_at(CityModel& model, const Point& p, std::vector<Sector> s, double width,
             std::vector<OpenedContact>& opened) {
  if (s.size() < 2) return false;
  std::sort(s.begin(), s.end(), [&](const Sector& a, const Sector& b) { return Direction(a.next - p) < Direction(b.next - p); });
  std::vector<double> levels{0};
  for (const Sector& x : s) levels.push_back(x.top);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  for (std::size_t l = 0; l + 1 < levels.size(); ++l) {
    const double z = levels[l];
    Runs runs = runs_above(p, s, z);
    if (runs.size() < 2) continue;
    if (z == 0) throw std::runtime_error("buildings touch only at the corner " + where(p) + " on the ground");
    // The run to lower: the lowest top; ties, the one holding the highest id (as the repair cuts the lower building).
    auto key = [&](const std::vector<std::size_t>& run) {
      double top = 0;
      int id = 0;
      for (std::size_t k : run) top = std::max(top, s[k].top), id = std::max(id, model.buildings[s[k].building].id);
      return std::pair{top, -id};
    };
    std::sort(runs.begin(), runs.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
    OpenedContact c;
    c.where = p;
    c.from = z;
    c.to = key(runs[0]).first;
    for (std::size_t r = 1; r < runs.size(); ++r)
      for (std::size_t k : runs[r]) c.others.push_back(model.buildings[s[k].building].id);
    // One width for every wall at p, so that the walls two cut sectors share are cut at the same point.
    double d = width;
    for (std::size_t k : runs[0]) {
      if (CGAL::orientation(s[k].prev, p, s[k].next) != CGAL::LEFT_TURN)
        throw std::runtime_error("the contact at " + where(p) + " is at a reflex corner of building " +
                                 std::to_string(model.buildings[s[k].building].id));
      for (const Point& q : {s[k].next, s[k].prev})
        d = std::min(d, std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q))) / 3);
    }
    for (int tries = 0;; ++tries) {
      bool clear = true;
      for (std::size_t k : runs[0])
        clear = clear && corner_is_clear(model.buildings[s[k].building], p, towards(p, s[k].next, d),
                                         towards(p, s[k].prev, d));
      if (clear) break;
      if (tries == 10) throw std::runtime_error("no room to open the contact at " + where(p));
      d /= 2;
    }
    c.width = d;
    for (std::size_t k : runs[0]) {
      const Sector& x = s[k];
      const Point a = towards(p, x.next, d), b = towards(p, x.prev, d);
      split_edge(model, p, x.next, a);
      split_edge(model, p, x.prev, b);
      Building& bu = model.buildings[x.building];
      // Its ring now runs ... b, p, a ...: p leaves it, and the triangle b, p, a becomes the piece.
      for (std::size_t r = 0; r < ring_count(bu.footprint); ++r) {
        Ring& ring = ring_of(bu.footprint, r);
        const std::size_t n = ring.size();
        for (std::size_t i = 0; i < n; ++i)
          if (ring[i] == p && ring[(i + 1) % n] == a && ring[(i + n - 1) % n] == b) {
            ring.erase(ring.vertices_begin() + static_cast<std::ptrdiff_t>(i));
            break;
          }
      }
      Building piece;
      piece.sources = bu.sources;
      piece.base = bu.base;
      piece.height = z;
      const std::vector<Point> corner{b, p, a};
      piece.footprint = Footprint(Ring(corner.begin(), corner.end()));
      c.building = bu.id;
      model.buildings.push_back(std::move(piece));
    }
    opened.push_back(std::move(c));
    return true;
  }
  return false;
}

}  // namespace

OpenedModel open_edge_contacts(const CityModel& model, const std::vector<SolidUnit>& plan, double width) {
  OpenedModel result{model, plan, {}};
  CityModel& out = result.model;
  std::vector<SolidUnit>& units = result.plan;
  std::vector<OpenedContact>& opened = result.contacts;
  int next_id = 0;
  for (const Building& b : out.buildings) next_id = std::max(next_id, b.id);
  std::size_t cuts = 0;
  for (int round = 0;; ++round) {
    bool any = false;
    for (const SolidUnit& unit : units) {
      if (unit.grouped || unit.buildings.size() < 2) continue;
      SolidUnit current = unit;  // and the pieces cut from it
      // One contact at a time: each changes the sectors around it.
      for (bool again = true; again;) {
        again = false;
        for (const auto& [p, s] : sectors_of(out, current)) {
          const std::size_t before = out.buildings.size();
          if (!open_at(out, p, s, width, opened)) continue;
          for (std::size_t i = before; i < out.buildings.size(); ++i)
            out.buildings[i].id = ++next_id, current.buildings.push_back(i);
          if (++cuts > 100000) throw std::runtime_error("the contacts cannot be opened: more than 100000 cuts");
          again = any = true;
          break;
        }
      }
    }
    if (!any) break;
    units = plan_solids(out, true);
    if (std::all_of(units.begin(), units.end(), [](const SolidUnit& u) { return u.grouped || u.buildings.size() < 2; }))
      break;
    if (round == 8) throw std::runtime_error("the contacts cannot be opened: a group stays split after 8 rounds");
  }
  return result;
}

}  // namespace citymorph::cfd
