#include "repair/snap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/box_pairs.h"
#include "core/geometry_stats.h"
#include "core/pieces.h"
#include "repair/cell_grid.h"
#include "repair/grid_round.h"
#include "repair/partition.h"
#include "repair/polygon_ops.h"
#include "repair/validate_footprint.h"
#include "repair/validate_partition.h"

namespace citymorph::repair {
namespace {

constexpr std::size_t kRepairRounds = 6;
constexpr std::size_t kCutRounds = 3;
constexpr double kNearVertex = 0.01;  // metres: vertices of two buildings this close after noding become one
constexpr double kCutMargin = 2 * kGrid;  // metres: what rounding both sides to the grid can take off a gap

using EPoint = ExactKernel::Point_2;
// Every ring of every building as a plain vertex list.
struct Rings {
  std::vector<std::vector<Point>> pts;
  std::vector<std::size_t> owner;  // building index of each ring
};

Rings unpack(const std::vector<Building>& buildings) {
  Rings r;
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    const Footprint& f = buildings[b].footprint;
    r.pts.emplace_back(f.outer_boundary().vertices_begin(), f.outer_boundary().vertices_end());
    r.owner.push_back(b);
    for (const Ring& h : f.holes()) {
      r.pts.emplace_back(h.vertices_begin(), h.vertices_end());
      r.owner.push_back(b);
    }
  }
  return r;
}

void pack(const Rings& r, std::vector<Building>& buildings) {
  std::size_t k = 0;
  for (std::size_t b = 0; b < buildings.size(); ++b) {
    Ring outer(r.pts[k].begin(), r.pts[k].end());
    ++k;
    std::vector<Ring> holes;
    while (k < r.pts.size() && r.owner[k] == b) {
      holes.emplace_back(r.pts[k].begin(), r.pts[k].end());
      ++k;
    }
    buildings[b].footprint = Footprint(std::move(outer), holes.begin(), holes.end());
  }
}

Point rounded(const EPoint& p) { return Point(CGAL::to_double(p.x()), CGAL::to_double(p.y())); }
EPoint exact(const Point& p) { return EPoint(p.x(), p.y()); }

struct Occurrence {
  std::uint32_t ring, index;
};

bool rings_stay_valid(const std::map<std::uint32_t, std::vector<Point>>& rings) {
  for (const auto& [ring, pts] : rings)
    if (validate_ring(Ring(pts.begin(), pts.end()))) return false;
  return true;
}

// Vertex-to-vertex: each vertex gathers the nearest vertex within `tol` of every other building; the
// group moves to its exact centroid (the midpoint for two).
void snap_vertices(Rings& r, double tol, SnapCounts& n) {
  std::vector<Occurrence> occ;
  for (std::uint32_t i = 0; i < r.pts.size(); ++i)
    for (std::uint32_t k = 0; k < r.pts[i].size(); ++k) occ.push_back({i, k});
  auto pos = [&](std::uint32_t o) -> const Point& { return r.pts[occ[o].ring][occ[o].index]; };
  auto owner = [&](std::uint32_t o) { return r.owner[occ[o].ring]; };
  Grid grid(tol);
  for (std::uint32_t o = 0; o < occ.size(); ++o) grid.add(pos(o), o);

  const double tol2 = tol * tol;
  std::vector<char> assigned(occ.size(), 0);
  for (std::uint32_t o = 0; o < occ.size(); ++o) {
    if (assigned[o]) continue;
    assigned[o] = 1;
    const Point seed = pos(o);
    std::map<std::size_t, std::pair<double, std::uint32_t>> nearest;  // building -> (d2, occurrence)
    grid.visit(CGAL::Bbox_2(seed.x(), seed.y(), seed.x(), seed.y()), tol, [&](std::uint32_t w) {
      if (assigned[w] || owner(w) == owner(o)) return;
      const double d2 = CGAL::to_double(CGAL::squared_distance(seed, pos(w)));
      if (d2 >= tol2) return;
      auto [it, fresh] = nearest.try_emplace(owner(w), d2, w);
      if (!fresh && (d2 < it->second.first || (d2 == it->second.first && w < it->second.second)))
        it->second = {d2, w};
    });
    if (nearest.empty()) continue;
    std::vector<std::uint32_t> members{o};
    for (auto& [b, e] : nearest) members.push_back(e.second);
    ExactKernel::FT sx = 0, sy = 0;
    for (std::uint32_t m : members) sx += pos(m).x(), sy += pos(m).y();
    const Point t = rounded(EPoint(sx / static_cast<int>(members.size()), sy / static_cast<int>(members.size())));
    // The move is made only when every ring it touches stays valid.
    std::map<std::uint32_t, std::vector<Point>> changed;
    for (std::uint32_t m : members) {
      auto [it, fresh] = changed.try_emplace(occ[m].ring, r.pts[occ[m].ring]);
      it->second[occ[m].index] = t;
    }
    if (!rings_stay_valid(changed)) {
      ++n.refused;
      continue;
    }
    ++n.vertex_clusters;
    for (std::uint32_t m : members) {
      assigned[m] = 1;
      if (pos(m) != t) ++n.vertices_moved;
    }
    for (auto& [ring, pts] : changed) r.pts[ring] = std::move(pts);
  }
}

// Inserts points into ring edges: `inserts` maps (ring, edge index) to points on that edge.
void apply_inserts(Rings& r, std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<Point>>& inserts) {
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_ring;
  for (auto& [edge, pts] : inserts) by_ring[edge.first].push_back(edge.second);
  for (auto& [ring, edges] : by_ring) {
    const std::vector<Point>& old = r.pts[ring];
    std::vector<Point> fresh;
    for (std::uint32_t k = 0; k < old.size(); ++k) {
      fresh.push_back(old[k]);
      auto it = inserts.find({ring, k});
      if (it == inserts.end()) continue;
      std::vector<Point>& pts = it->second;
      const Point& a = old[k];
      std::sort(pts.begin(), pts.end(), [&](const Point& p, const Point& q) {
        return CGAL::compare_distance_to_point(a, p, q) == CGAL::SMALLER;
      });
      pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
      for (const Point& p : pts)
        if (p != fresh.back() && p != old[(k + 1) % old.size()]) fresh.push_back(p);
    }
    r.pts[ring] = std::move(fresh);
  }
}

// The buildings, and the rings, with a vertex at each distinct point.
struct PointUse {
  std::vector<std::size_t> buildings;  // sorted
  std::vector<std::uint32_t> rings;
  bool has(std::size_t b) const { return std::binary_search(buildings.begin(), buildings.end(), b); }
};

std::map<Point, PointUse> point_uses(const Rings& r) {
  std::map<Point, PointUse> uses;
  for (std::uint32_t i = 0; i < r.pts.size(); ++i)
    for (const Point& p : r.pts[i]) {
      PointUse& u = uses[p];
      if (!u.has(r.owner[i])) u.buildings.insert(std::upper_bound(u.buildings.begin(), u.buildings.end(), r.owner[i]), r.owner[i]);
      if (u.rings.empty() || u.rings.back() != i) u.rings.push_back(i);
    }
  return uses;
}

// Every distinct point of the rings with its uses, in a grid of 1 m cells.
struct PointIndex {
  std::map<Point, PointUse> uses;
  std::vector<const std::pair<const Point, PointUse>*> points;
  Grid grid{1.0};
  explicit PointIndex(const Rings& r) : uses(point_uses(r)) {
    for (const auto& entry : uses) {
      grid.add(entry.first, static_cast<std::uint32_t>(points.size()));
      points.push_back(&entry);
    }
  }
};

// Vertex-to-edge: a vertex within `tol` of another building's edge moves to its projection, which is
// inserted into that edge. Rounds repeat until nothing moves; within a round, an edge that receives a
// vertex keeps its ends, and a moved vertex is no edge's end.
void snap_to_edges(Rings& r, double tol, SnapCounts& n) {
  const double tol2 = tol * tol;
  for (int round = 0; round < 3; ++round) {
    const auto uses = point_uses(r);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    Grid grid(tol);
    for (std::uint32_t i = 0; i < r.pts.size(); ++i)
      for (std::uint32_t k = 0; k < r.pts[i].size(); ++k) {
        const Point &a = r.pts[i][k], &b = r.pts[i][(k + 1) % r.pts[i].size()];
        grid.add(Segment(a, b).bbox(), tol, static_cast<std::uint32_t>(edges.size()));
        edges.emplace_back(i, k);
      }
    std::set<Point> moved, locked;
    std::map<Point, Point> moves;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<Point>> inserts;
    for (const auto& [p, use] : uses) {
      if (locked.count(p)) continue;
      std::optional<std::uint32_t> best;
      double best_d2 = tol2;
      grid.visit(CGAL::Bbox_2(p.x(), p.y(), p.x(), p.y()), 0, [&](std::uint32_t e) {
        const auto [ring, k] = edges[e];
        if (use.has(r.owner[ring])) return;
        const Point &a = r.pts[ring][k], &b = r.pts[ring][(k + 1) % r.pts[ring].size()];
        if (moved.count(a) || moved.count(b)) return;
        const double d2 = CGAL::to_double(CGAL::squared_distance(p, Segment(a, b)));
        if (d2 < best_d2 || (d2 == best_d2 && best && e < *best)) best_d2 = d2, best = e;
      });
      if (!best) continue;
      const auto [ring, k] = edges[*best];
      const Point &a = r.pts[ring][k], &b = r.pts[ring][(k + 1) % r.pts[ring].size()];
      // Exact projection onto the line through a and b, kept only when it falls inside the edge.
      const EPoint ea = exact(a), eb = exact(b), ep = exact(p);
      const auto ab = eb - ea;
      const auto t = ((ep - ea) * ab) / ab.squared_length();
      if (t <= 0 || t >= 1) continue;
      const Point q = rounded(ea + t * ab);
      if (CGAL::to_double(CGAL::squared_distance(q, a)) <= kOnEdge * kOnEdge ||
          CGAL::to_double(CGAL::squared_distance(q, b)) <= kOnEdge * kOnEdge || moved.count(q))
        continue;
      // The move is made only when the rings it touches stay valid (the receiving ring with q inserted).
      std::map<std::uint32_t, std::vector<Point>> changed;
      for (std::uint32_t i : use.rings) {
        std::vector<Point> pts = r.pts[i];
        std::replace(pts.begin(), pts.end(), p, q);
        changed.emplace(i, std::move(pts));
      }
      {
        std::vector<Point> pts = r.pts[ring];
        pts.insert(pts.begin() + k + 1, q);
        changed.emplace(ring, std::move(pts));
      }
      if (!rings_stay_valid(changed)) {
        ++n.refused;
        continue;
      }
      moves[p] = q;
      moved.insert(p);
      moved.insert(q);
      locked.insert(a);
      locked.insert(b);
      inserts[{ring, k}].push_back(q);
      ++n.edge_snaps;
    }
    if (moves.empty()) return;
    for (auto& ring : r.pts)
      for (Point& v : ring)
        if (auto it = moves.find(v); it != moves.end()) v = it->second;
    apply_inserts(r, inserts);
  }
}

// Makes every building valid again after its vertices moved: even-odd repair, split pieces become buildings.
// Records a building's problem, already dealt with, as a warning: "<cause> (<problem>); <remedy>".
void warn_fixed(Report& report, const Building& b, const Problem& problem, const std::string& cause,
                const std::string& remedy) {
  Finding& w = report.add(problem.code, cause + " (" + problem.message + "); " + remedy);
  w.severity = Severity::warning;
  w.sources = b.source_ids();
  w.buildings = {b.id};
  w.location = problem.location;
}

void revalidate(std::vector<Building>& buildings, Report& report, int& next_id, SnapCounts& n) {
  std::vector<Building> extra;
  for (Building& b : buildings) {
    remove_repeated_vertices(b.footprint);
    const std::vector<Problem> problems = validate_footprint(b.footprint);
    if (is_valid(problems)) continue;
    std::vector<Footprint> pieces = repair_even_odd(b.footprint);
    std::erase_if(pieces, [](const Footprint& f) { return !is_valid(validate_footprint(f)); });
    ++n.repaired;
    warn_fixed(report, b, problems.front(), "noding and rounding made the footprint invalid", "repaired by the even-odd rule");
    if (pieces.empty()) {
      b.footprint = Footprint();  // collapsed: dropped by the caller
      continue;
    }
    keep_largest_piece(b, std::move(pieces), next_id, extra);
  }
  for (Building& e : extra) buildings.push_back(std::move(e));
}

Footprint square(const Point& c, double half) {
  Ring r;
  r.push_back(Point(c.x() - half, c.y() - half));
  r.push_back(Point(c.x() + half, c.y() - half));
  r.push_back(Point(c.x() + half, c.y() + half));
  r.push_back(Point(c.x() - half, c.y() + half));
  return Footprint(r);
}

// A contact to open between buildings i and j near `where`: a corner-only contact, or a gap narrower than T_gap.
struct Opening {
  std::size_t i, j;
  Point where;
  Code code;
};

// Each opening cuts out of the lower building (ties: the higher id) everything within `tol` (and the grid's
// rounding) of the higher building near the contact. Returns whether anything was cut.
bool open_between(CityModel& model, Report& report, const std::vector<Opening>& openings, double tol, int& next_id,
                  SnapCounts& n) {
  std::vector<Building>& bs = model.buildings;
  std::vector<char> gone(bs.size(), 0);
  std::vector<Building> extra;  // pieces cut off, appended at the end
  bool cut = false;
  for (auto [i, j, where, code] : openings) {
    if (gone[i] || gone[j] || bs[i].footprint.outer_boundary().is_empty() || bs[j].footprint.outer_boundary().is_empty())
      continue;
    if (code == Code::partition_corner_contact) {  // an earlier cut may have changed the contact
      const PairContact c = pair_contact(bs[i].footprint, bs[j].footprint, 0);
      if (c.overlap || c.shared_length > 0 || c.touch_points == 0) continue;
      where = *c.where;
    }
    const bool i_lower = bs[i].height < bs[j].height || (bs[i].height == bs[j].height && bs[i].id > bs[j].id);
    const std::size_t lo = i_lower ? i : j, hi = i_lower ? j : i;
    Building &lower = bs[lo], &higher = bs[hi];
    std::vector<Footprint> pieces{lower.footprint};
    for (const Footprint& near : intersect(higher.footprint, square(where, 3 * tol))) {
      const Footprint cutter = grow(near, tol + kCutMargin);
      std::vector<Footprint> left;
      for (const Footprint& piece : pieces)
        for (Footprint& f : subtract(piece, cutter)) left.push_back(std::move(f));
      pieces = std::move(left);
    }
    std::erase_if(pieces, [](const Footprint& f) { return !is_valid(validate_footprint(f)); });
    double lost = footprint_area(lower.footprint);
    for (const Footprint& f : pieces) lost -= footprint_area(f);
    const bool corner = code == Code::partition_corner_contact;
    std::string message = (corner ? "corner-only contact with building " : "gap narrower than T_gap to building ") +
                          std::to_string(higher.id) + (corner ? " opened" : " widened") +
                          ": what lies within T_gap of it cut from building " + std::to_string(lower.id);
    ++(corner ? n.corner_contacts : n.gaps_widened);
    cut = true;
    if (pieces.empty()) {
      gone[lo] = 1;
      ++n.absorbed;
      message += "; nothing of building " + std::to_string(lower.id) + " is left";
      for (const SourceRef& s : lower.sources) {
        PartFate& f = report.fate(s);
        f.kind = FateKind::suppressed;
        f.building = std::nullopt;
        f.rule = corner ? "corner-contact" : "narrow-gap";
        f.value = lost;
        f.threshold = tol;
        f.reason = message;
      }
    } else {
      keep_largest_piece(lower, std::move(pieces), next_id, extra);
    }
    Finding& w = report.add(code, message);
    w.severity = Severity::warning;
    w.sources = lower.source_ids();
    for (const std::string& s : higher.source_ids()) w.sources.push_back(s);
    w.buildings = {lower.id, higher.id};
    w.location = where;
    w.measured = lost;
  }
  std::vector<Building> kept;
  for (std::size_t i = 0; i < bs.size(); ++i)
    if (!gone[i]) kept.push_back(std::move(bs[i]));
  for (Building& e : extra) kept.push_back(std::move(e));
  bs = std::move(kept);
  return cut;
}

bool open_corner_contacts(CityModel& model, Report& report, double tol, int& next_id, SnapCounts& n) {
  std::vector<Opening> openings;
  for (auto [i, j] : box_pairs(model.buildings, 1e-6))
    openings.push_back({i, j, Point(0, 0), Code::partition_corner_contact});  // each checked when its turn comes
  return open_between(model, report, openings, tol, next_id, n);
}

// The source parts that one of `buildings` holds, other than the building with id `except`.
std::set<std::pair<std::string, int>> held_parts(const std::vector<Building>& buildings, int except) {
  std::set<std::pair<std::string, int>> held;
  for (const Building& b : buildings)
    if (b.id != except && !b.footprint.outer_boundary().is_empty())
      for (const SourceRef& s : b.sources) held.emplace(s.feature, s.part);
  return held;
}

// Buildings snapping collapsed are dropped: their source parts are rejected, unless another piece of them lives on.
void drop_collapsed(CityModel& model, Report& report) {
  std::erase_if(model.buildings, [&](const Building& b) {
    if (!b.footprint.outer_boundary().is_empty()) return false;
    const auto held = held_parts(model.buildings, b.id);
    std::vector<SourceRef> lost;
    for (const SourceRef& s : b.sources)
      if (!held.count({s.feature, s.part})) lost.push_back(s);
    Finding f{Code::ring_too_few_points, Severity::error, {}, b.source_ids(), {b.id}, std::nullopt, std::nullopt,
              std::nullopt, "nothing is left of building " + std::to_string(b.id) + " after snapping"};
    if (lost.empty()) {  // a piece split off a building that is still there
      f.severity = Severity::warning;
      f.message += "; it was a piece of a footprint that other buildings still hold";
      report.findings.push_back(std::move(f));
    } else {
      report.reject_parts(lost, f);
    }
    return true;
  });
}

// A vertex within kOnEdge of another building's edge (a near T-joint the noding cannot see, since the two do
// not touch) is inserted into that edge, when the edge's ring stays valid. Returns the ids of the buildings
// whose edges received vertices.
std::set<int> insert_near_t_joints(std::vector<Building>& buildings, SnapCounts& n) {
  Rings r = unpack(buildings);
  PointIndex index(r);
  const auto& points = index.points;
  Grid& grid = index.grid;
  const double eps2 = kOnEdge * kOnEdge;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<Point>> inserts;
  for (std::uint32_t i = 0; i < r.pts.size(); ++i)
    for (std::uint32_t k = 0; k < r.pts[i].size(); ++k) {
      const Point &a = r.pts[i][k], &b = r.pts[i][(k + 1) % r.pts[i].size()];
      const Segment edge(a, b);
      std::set<Point> found;
      grid.visit(edge.bbox(), kOnEdge, [&](std::uint32_t id) {
        const auto& [p, use] = *points[id];
        if (use.has(r.owner[i]) || p == a || p == b) return;
        if (CGAL::to_double(CGAL::squared_distance(p, edge)) > eps2) return;
        if (CGAL::to_double(CGAL::squared_distance(p, a)) <= eps2 ||
            CGAL::to_double(CGAL::squared_distance(p, b)) <= eps2)
          return;
        found.insert(p);
      });
      if (!found.empty()) inserts[{i, k}].assign(found.begin(), found.end());
    }
  // Keep only the insertions whose ring stays valid.
  std::map<std::uint32_t, std::vector<std::uint32_t>> by_ring;
  for (auto& [edge, pts] : inserts) by_ring[edge.first].push_back(edge.second);
  std::set<int> changed;
  for (auto& [ring, edges] : by_ring) {
    Rings one;
    one.pts = {r.pts[ring]};
    one.owner = {0};
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<Point>> mine;
    for (std::uint32_t k : edges) mine[{0, k}] = inserts[{ring, k}];
    apply_inserts(one, mine);
    if (validate_ring(Ring(one.pts[0].begin(), one.pts[0].end()))) {
      ++n.refused;
      continue;
    }
    for (auto& [e, pts] : mine) n.t_joints += pts.size();
    r.pts[ring] = std::move(one.pts[0]);
    changed.insert(buildings[r.owner[ring]].id);
  }
  pack(r, buildings);
  return changed;
}

// Vertices of different buildings closer than `tol` (noding and rounding leave them a millimetre or two apart:
// a wall then ends 1 mm short of the junction it belongs to) become one: each moves to the nearby point used by
// the most buildings (then the smallest). A ring this would make invalid keeps its vertices.
void merge_near_vertices(std::vector<Building>& buildings, double tol, SnapCounts& n) {
  Rings r = unpack(buildings);
  PointIndex index(r);
  const auto& points = index.points;
  Grid& grid = index.grid;
  auto better = [](const std::pair<const Point, PointUse>* a, const std::pair<const Point, PointUse>* b) {
    if (a->second.buildings.size() != b->second.buildings.size())
      return a->second.buildings.size() > b->second.buildings.size();
    return a->first < b->first;
  };
  std::map<Point, Point> target;
  for (const auto* entry : points) {
    const auto* best = entry;
    grid.visit(CGAL::Bbox_2(entry->first.bbox()), tol, [&](std::uint32_t id) {
      const auto* other = points[id];
      if (other == entry || CGAL::to_double(CGAL::squared_distance(other->first, entry->first)) >= tol * tol) return;
      bool shared = false;  // of the same building only: not a mismatch between neighbours
      for (std::size_t b : other->second.buildings) shared = shared || entry->second.has(b);
      if (!shared && better(other, best)) best = other;
    });
    if (best != entry && better(best, entry)) target.emplace(entry->first, best->first);
  }
  if (target.empty()) return;
  auto final_target = [&](Point p) {  // follow a chain of moves (each strictly to a better point) to its end
    for (auto it = target.find(p); it != target.end(); it = target.find(p)) p = it->second;
    return p;
  };
  for (std::uint32_t i = 0; i < r.pts.size(); ++i) {
    std::vector<Point> moved;
    for (const Point& p : r.pts[i]) {
      const Point q = final_target(p);
      if (moved.empty() || moved.back() != q) moved.push_back(q);
    }
    while (moved.size() > 1 && moved.front() == moved.back()) moved.pop_back();
    if (moved == r.pts[i] || validate_ring(Ring(moved.begin(), moved.end()))) continue;
    for (const Point& p : r.pts[i]) n.micro_merged += target.count(p);
    r.pts[i] = std::move(moved);
  }
  pack(r, buildings);
}

// Rounds every building to the output grid; a ring rounding makes touch itself is repaired by the even-odd rule,
// a building it collapses is dropped with a finding.
void round_and_repair(CityModel& model, Report& report, int& next_id, SnapCounts& n) {
  const GridCounts g = round_to_grid(model.buildings);
  n.grid_inserted += g.vertices_inserted;
  revalidate(model.buildings, report, next_id, n);
  drop_collapsed(model, report);
}

// Buildings that snapping made invalid go back to their shape before it.
void revert_invalid(std::vector<Building>& buildings, const std::vector<Footprint>& before, Report& report,
                    SnapCounts& n) {
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    Building& b = buildings[i];
    remove_repeated_vertices(b.footprint);
    const std::vector<Problem> problems = validate_footprint(b.footprint);
    if (is_valid(problems)) continue;
    b.footprint = before[i];
    ++n.reverted;
    warn_fixed(report, b, problems.front(), "snapping would make it invalid", "its shape before snapping is kept");
  }
}

}  // namespace

SnapCounts snap_buildings(CityModel& model, Report& report, double tolerance) {
  SnapCounts n;
  int next_id = next_building_id(model.buildings);
  std::vector<Footprint> before;
  for (const Building& b : model.buildings) before.push_back(b.footprint);

  // The paper's steps: vertex-to-vertex, then vertex-to-edge snapping.
  Rings r = unpack(model.buildings);
  snap_vertices(r, tolerance, n);
  snap_to_edges(r, tolerance, n);
  pack(r, model.buildings);
  revert_invalid(model.buildings, before, report, n);
  // Noding in one arrangement: T-joints get their vertex on both sides, overlaps go to the taller building.
  PartitionCounts p = build_partition(model, report);
  auto add = [&](const PartitionCounts& again) {
    p.overlaps += again.overlaps, p.split += again.split, p.absorbed += again.absorbed;
  };
  for (int round = 0; round < 2 && open_corner_contacts(model, report, tolerance, next_id, n); ++round)
    add(build_partition(model, report));
  // Near T-joints left by refused snaps, rounding and cuts: insert the vertex, node those groups again.
  for (int round = 0; round < 2; ++round) {
    const std::set<int> changed = insert_near_t_joints(model.buildings, n);
    if (changed.empty()) break;
    add(build_partition(model, report, &changed));
  }
  // Vertices left a millimetre or two apart by the noding become one; rounding to the output grid then puts
  // every vertex near a wall into that wall.
  merge_near_vertices(model.buildings, kNearVertex, n);
  n.overlaps = p.overlaps;
  n.absorbed += p.absorbed;
  n.split = p.split;
  round_and_repair(model, report, next_id, n);
  return n;
}

namespace {

// Ids of the buildings in an error: invalid ones and both sides of every partition error.
// The partition's errors, found on the way, go to `errors`.
std::set<int> buildings_in_error(const CityModel& model, double tolerance, std::vector<Finding>& errors) {
  errors.clear();
  std::set<int> ids;
  for (const Building& b : model.buildings)
    if (!is_valid(validate_footprint(b.footprint))) ids.insert(b.id);
  for (Finding& f : validate_partition(model, tolerance))
    if (f.severity == Severity::error) {
      ids.insert(f.buildings.begin(), f.buildings.end());
      errors.push_back(std::move(f));
    }
  return ids;
}

// One repair of the buildings in `wrong` and their neighbours within reach; the others are left as they are.
SnapCounts repair_around(CityModel& model, Report& report, const std::set<int>& wrong, double tolerance,
                         std::size_t& repaired) {
  std::vector<CGAL::Bbox_2> reach;
  for (const Building& b : model.buildings)
    if (wrong.count(b.id)) {
      const CGAL::Bbox_2 box = b.footprint.outer_boundary().bbox();
      reach.emplace_back(box.xmin() - tolerance, box.ymin() - tolerance, box.xmax() + tolerance,
                         box.ymax() + tolerance);
    }
  CityModel part;
  part.frame = model.frame;
  std::vector<Building> rest;
  for (Building& b : model.buildings) {
    bool near = wrong.count(b.id) > 0;
    for (std::size_t k = 0; k < reach.size() && !near; ++k)
      near = CGAL::do_overlap(reach[k], b.footprint.outer_boundary().bbox());
    (near ? part.buildings : rest).push_back(std::move(b));
  }
  repaired += part.buildings.size();
  SnapCounts n = snap_buildings(part, report, tolerance);
  // Pieces split off in the repaired part may have taken ids of untouched buildings: give them fresh ones.
  std::set<int> taken;
  for (const Building& b : rest) taken.insert(b.id);
  int next_id = std::max(next_building_id(rest), next_building_id(part.buildings));
  model.buildings = std::move(rest);
  for (Building& b : part.buildings) {
    if (taken.count(b.id)) b.id = next_id++;
    model.buildings.push_back(std::move(b));
  }
  std::stable_sort(model.buildings.begin(), model.buildings.end(),
                   [](const Building& a, const Building& b) { return a.id < b.id; });
  return n;
}

// The repair splits, renumbers and absorbs buildings: each kept or merged source part is pointed at the largest
// building that holds it.
void relink_fates(const CityModel& model, Report& report) {
  std::map<std::pair<std::string, int>, std::pair<double, int>> holder;  // part -> (area, building id)
  for (const Building& b : model.buildings) {
    const double area = footprint_area(b.footprint);
    for (const SourceRef& s : b.sources) {
      auto [it, fresh] = holder.try_emplace({s.feature, s.part}, area, b.id);
      if (!fresh && area > it->second.first) it->second = {area, b.id};
    }
  }
  for (const auto& [part, by] : holder) {
    PartFate& f = report.fate(SourceRef{part.first, part.second});
    if (f.kind == FateKind::kept || f.kind == FateKind::merged) f.building = by.second;
  }
}

void add_counts(SnapCounts& total, const SnapCounts& n) {
  total.vertex_clusters += n.vertex_clusters, total.vertices_moved += n.vertices_moved;
  total.edge_snaps += n.edge_snaps, total.t_joints += n.t_joints, total.refused += n.refused;
  total.reverted += n.reverted, total.split += n.split, total.overlaps += n.overlaps;
  total.corner_contacts += n.corner_contacts, total.gaps_widened += n.gaps_widened;
  total.repaired += n.repaired, total.absorbed += n.absorbed;
  total.micro_merged += n.micro_merged, total.grid_inserted += n.grid_inserted;
}

}  // namespace

void SnapStage::run(CityModel& model, Report& report, StageRecord& record) {
  // Snapping moves vertices that are close but already right (a wall's vertices 1 m apart), so it runs only
  // where something is wrong: on the buildings in an error and the neighbours within reach of them. The
  // others stay as they are (a partition with nothing to repair is left untouched). A repair can leave a new
  // problem with a building just outside its reach: up to kRepairRounds rounds, each on what is still wrong.
  SnapCounts n;
  int next_id = next_building_id(model.buildings);
  round_and_repair(model, report, next_id, n);  // the whole model on the output grid, then repair what is wrong
  std::vector<Finding> errors;  // of the partition, as the last check found them
  std::set<int> wrong = buildings_in_error(model, tolerance_, errors);
  record.counts["buildings_in_error"] = static_cast<double>(wrong.size());
  std::size_t repaired = 0, rounds = 0;
  for (; rounds < kRepairRounds && !wrong.empty(); ++rounds) {
    add_counts(n, repair_around(model, report, wrong, tolerance_, repaired));
    wrong = buildings_in_error(model, tolerance_, errors);
  }
  // The snapping of one round can narrow a gap another round widened. Gaps still narrower than T_gap, and corner
  // contacts, are opened by a cut (no snapping), and the model rounded again.
  for (std::size_t cut = 0; cut < kCutRounds && !wrong.empty(); ++cut) {
    next_id = next_building_id(model.buildings);  // the rounds have made new buildings
    std::map<int, std::size_t> index;
    for (std::size_t k = 0; k < model.buildings.size(); ++k) index[model.buildings[k].id] = k;
    std::vector<Opening> openings;
    for (const Finding& f : errors)
      if (f.buildings.size() == 2 && f.location &&
          (f.code == Code::partition_narrow_gap || f.code == Code::partition_corner_contact))
        openings.push_back({index.at(f.buildings[0]), index.at(f.buildings[1]), *f.location, f.code});
    if (!open_between(model, report, openings, tolerance_, next_id, n)) break;
    round_and_repair(model, report, next_id, n);
    wrong = buildings_in_error(model, tolerance_, errors);
  }
  relink_fates(model, report);
  record.counts["rounds"] = static_cast<double>(rounds);
  record.counts["buildings_repaired"] = static_cast<double>(repaired);
  record.counts["vertex_clusters"] = static_cast<double>(n.vertex_clusters);
  record.counts["vertices_moved"] = static_cast<double>(n.vertices_moved);
  record.counts["edge_snaps"] = static_cast<double>(n.edge_snaps);
  record.counts["refused"] = static_cast<double>(n.refused);
  record.counts["near_t_joints_inserted"] = static_cast<double>(n.t_joints);
  record.counts["reverted"] = static_cast<double>(n.reverted);
  record.counts["split_pieces"] = static_cast<double>(n.split);
  record.counts["overlaps_resolved"] = static_cast<double>(n.overlaps);
  record.counts["corner_contacts_opened"] = static_cast<double>(n.corner_contacts);
  record.counts["gaps_widened"] = static_cast<double>(n.gaps_widened);
  record.counts["repaired_after_snapping"] = static_cast<double>(n.repaired);
  record.counts["absorbed"] = static_cast<double>(n.absorbed);
  record.counts["near_vertices_merged"] = static_cast<double>(n.micro_merged);
  record.counts["grid_vertices_inserted"] = static_cast<double>(n.grid_inserted);
}

}  // namespace citymorph::repair
