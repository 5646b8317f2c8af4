#include "repair/validate/partition.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/arrangement_faces.h"
#include "core/box_pairs.h"
#include "core/geometry_stats.h"
#include "core/parallel.h"
#include "core/segment_geometry.h"
#include "repair/validate/open_air.h"

namespace citymorph::validate {
namespace {

using EPoint = ExactKernel::Point_2;
using ESegment = ExactKernel::Segment_2;

// A footprint's edges with the interior on their left (shell counter-clockwise, holes clockwise).
std::vector<Segment> oriented_edges(const Footprint& f) {
  std::vector<Segment> out;
  auto add = [&](const Ring& r, bool ccw) {
    const bool flip = (r.area() > 0) != ccw;
    for (auto e = r.edges_begin(); e != r.edges_end(); ++e) out.push_back(flip ? e->opposite() : *e);
  };
  add(f.outer_boundary(), true);
  for (const Ring& h : f.holes()) add(h, false);
  return out;
}

bool same_cycle(const Ring& a, const Ring& b) {
  if (a.size() != b.size() || a.is_empty()) return false;
  const std::size_t n = a.size();
  for (std::size_t shift = 0; shift < n; ++shift) {
    if (b[shift] != a[0]) continue;
    bool fwd = true, back = true;
    for (std::size_t i = 0; i < n && (fwd || back); ++i) {
      fwd = fwd && a[i] == b[(shift + i) % n];
      back = back && a[i] == b[(shift + n - i) % n];
    }
    if (fwd || back) return true;
  }
  return false;
}

Point midpoint(const Segment& s) { return CGAL::midpoint(s.source(), s.target()); }
ESegment exact(const Segment& s) {
  return ESegment(to_exact(s.source()), to_exact(s.target()));
}

// Vertices of `from` inside an edge of `to` (within kOnEdge) with no vertex of `to` near them.
void find_t_joints(const std::vector<Segment>& from, const std::vector<Segment>& to, std::vector<Point>& out) {
  const double eps2 = kOnEdge * kOnEdge;
  std::set<Point> shared;
  for (const Segment& e : to) shared.insert(e.source());
  for (const Segment& s : from) {
    const Point& v = s.source();
    if (shared.count(v)) continue;  // a vertex of both cannot be a T-joint
    for (const Segment& e : to) {
      if (CGAL::to_double(CGAL::squared_distance(v, e)) > eps2) continue;
      if (CGAL::to_double(CGAL::squared_distance(v, e.source())) <= eps2 ||
          CGAL::to_double(CGAL::squared_distance(v, e.target())) <= eps2)
        continue;
      out.push_back(v);
      break;
    }
  }
}

// From each end point and the midpoint of s and of t, the shortest segment to the other, where shorter than
// `limit` (the midpoints find a slot whose ends other buildings close).
void add_approaches(const Segment& s, const Segment& t, double limit, std::vector<Segment>& out) {
  const Point ms = midpoint(s), mt = midpoint(t);
  for (const Segment& candidate : {Segment(s.source(), nearest_on(t, s.source())),
                                   Segment(s.target(), nearest_on(t, s.target())),
                                   Segment(nearest_on(s, t.source()), t.source()),
                                   Segment(nearest_on(s, t.target()), t.target()), Segment(ms, nearest_on(t, ms)),
                                   Segment(nearest_on(s, mt), mt)})
    if (CGAL::to_double(candidate.squared_length()) < limit * limit) out.push_back(candidate);
}

// Bit for bit: the same vertices in the same order, ring by ring (a zero and a negative zero differ).
bool same_bits(const Footprint& a, const Footprint& b) {
  auto same_ring = [](const Ring& r, const Ring& s) {
    if (r.size() != s.size()) return false;
    for (std::size_t k = 0; k < r.size(); ++k)
      if (std::memcmp(&r[k], &s[k], sizeof(Point)) != 0) return false;
    return true;
  };
  if (a.number_of_holes() != b.number_of_holes() || !same_ring(a.outer_boundary(), b.outer_boundary())) return false;
  for (auto h = a.holes_begin(), k = b.holes_begin(); h != a.holes_end(); ++h, ++k)
    if (!same_ring(*h, *k)) return false;
  return true;
}

}  // namespace

const PairChecks::Check* PairChecks::find(int id_a, const Footprint& a, int id_b, const Footprint& b,
                                          double gap_tolerance) const {
  if (gap_tolerance != gap_tolerance_) return nullptr;
  const auto it = checks_.find({id_a, id_b});
  if (it == checks_.end() || !same_bits(it->second.a, a) || !same_bits(it->second.b, b)) return nullptr;
  return &it->second;
}

void PairChecks::keep(std::map<std::pair<int, int>, Check> checks, double gap_tolerance) {
  checks_ = std::move(checks);
  gap_tolerance_ = gap_tolerance;
}

// One function: a single walk over the pairs of edges gathers everything the partition checks need of a pair at
// once (shared walls, touches, crossings, the nearest approach); the steps after it read what that walk gathered.
PairContact pair_contact(const Footprint& a, const Footprint& b, double near_distance) {
  PairContact c;
  if (same_cycle(a.outer_boundary(), b.outer_boundary()) && a.number_of_holes() == b.number_of_holes()) {
    c.duplicate = c.overlap = true;
    c.where = a.outer_boundary()[0];
    return c;
  }
  const std::vector<Segment> ea = oriented_edges(a), eb = oriented_edges(b);
  std::set<Point> touches;
  std::vector<ESegment> walls;  // the pieces they share
  std::vector<std::pair<const Segment*, const Segment*>> near_edges;  // apart, but closer than near_distance
  double best2 = near_distance * near_distance;
  for (const Segment& s : ea) {
    const auto bs = s.bbox();
    for (const Segment& t : eb) {
      const auto bt = t.bbox();
      const bool boxes_near = bs.xmin() - near_distance <= bt.xmax() && bt.xmin() - near_distance <= bs.xmax() &&
                              bs.ymin() - near_distance <= bt.ymax() && bt.ymin() - near_distance <= bs.ymax();
      if (!boxes_near) continue;
      if (!CGAL::do_intersect(s, t)) {
        const double d2 = CGAL::to_double(CGAL::squared_distance(s, t));
        if (d2 < near_distance * near_distance) near_edges.emplace_back(&s, &t);
        if (d2 < best2) best2 = d2, c.where = CGAL::midpoint(s.source(), t.source());
        continue;
      }
      best2 = 0;
      const ESegment xs = exact(s), xt = exact(t);
      auto hit = CGAL::intersection(xs, xt);
      if (const ESegment* shared = boost::get<ESegment>(&*hit)) {
        // A shared piece is a wall when the interiors lie on opposite sides (edges run opposite ways).
        const bool same_direction = CGAL::angle(s.to_vector(), t.to_vector()) == CGAL::ACUTE;
        const Point m = from_exact(CGAL::midpoint(shared->source(), shared->target()));
        if (same_direction) c.overlap = true, c.where = m;
        walls.push_back(*shared);
        c.shared_length += std::sqrt(CGAL::to_double(shared->squared_length()));
        if (!c.where) c.where = m;
        continue;
      }
      const EPoint& p = *boost::get<EPoint>(&*hit);
      const bool at_end = p == xs.source() || p == xs.target() || p == xt.source() || p == xt.target();
      const Point q(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
      if (!at_end) {
        c.overlap = true;  // boundaries cross properly
        c.where = q;
      } else {
        touches.insert(q);
      }
    }
  }
  if (!c.overlap) {
    // One inside the other, or crossing at vertices: a vertex or edge midpoint strictly inside the other. The
    // midpoint rounded to doubles can fall a hair inside across a wall both share, so that one is confirmed
    // exactly.
    auto inside = [&](const std::vector<Segment>& edges, const Footprint& other) -> std::optional<Point> {
      for (const Segment& s : edges) {
        if (footprint_side(other, s.source()) == CGAL::ON_BOUNDED_SIDE) return s.source();
        const Point m = midpoint(s);
        if (footprint_side(other, m) != CGAL::ON_BOUNDED_SIDE) continue;
        const ESegment e = exact(s);
        if (footprint_side(other, CGAL::midpoint(e.source(), e.target())) == CGAL::ON_BOUNDED_SIDE) return m;
      }
      return std::nullopt;
    };
    if (auto p = inside(ea, b)) c.overlap = true, c.where = p;
    else if (auto q = inside(eb, a)) c.overlap = true, c.where = q;
  }
  c.distance = std::sqrt(best2);
  if (c.shared_length == 0 && touches.empty() && !c.overlap)  // the ways across matter only to a pair apart
    for (auto [s, t] : near_edges) add_approaches(*s, *t, near_distance, c.approaches);
  if (c.shared_length > 0 || !touches.empty() || c.overlap) {
    find_t_joints(ea, eb, c.t_joints);
    find_t_joints(eb, ea, c.t_joints);
  }
  // Touch points that are ends of shared segments belong to the wall, not to a corner contact; off the walls,
  // beside them, they pinch the space between the two.
  if (c.shared_length == 0) c.touch_points = touches.size();
  else
    for (const Point& q : touches) {
      const EPoint p(q.x(), q.y());
      if (std::none_of(walls.begin(), walls.end(), [&](const ESegment& w) { return w.has_on(p); }))
        c.pinches.push_back(q);
    }
  if (!c.where && !touches.empty()) c.where = *touches.begin();
  return c;
}

double intersection_area(const Footprint& a, const Footprint& b) {
  std::vector<faces::OwnerTraits::Curve_2> curves;
  faces::add_footprint(a, curves, 1);
  faces::add_footprint(b, curves, 2);
  faces::OwnerArrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());
  faces::flood_faces(arr, 0, faces::FlipOwners());
  ExactKernel::FT area = 0;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if (!f->is_unbounded() && f->data().inside == 3) area += faces::face_area(f);
  return CGAL::to_double(CGAL::exact(area));  // the lazy approximation can be far off after long sums
}

// One function: the candidate pairs and the neighbour lists (for the open-air test) are shared by the per-pair
// check, which runs in parallel slots whose findings are gathered here in the pairs' order.
std::vector<Finding> validate_partition(const CityModel& model, double gap_tolerance, unsigned threads,
                                        PairChecks* checks) {
  // Sorted: the same order of findings every run.
  const std::vector<std::pair<std::size_t, std::size_t>> pairs = box_pairs(model.buildings, gap_tolerance / 2);

  std::vector<std::vector<std::size_t>> neighbours(model.buildings.size());
  for (auto [i, j] : pairs) neighbours[i].push_back(j), neighbours[j].push_back(i);
  // The midpoint of the first approach between i and j through open air: the empty space between them.
  auto empty_between = [&](std::size_t i, std::size_t j, const std::vector<Segment>& approaches) -> std::optional<Point> {
    for (const Segment& way : approaches)
      if (open_air(model.buildings, neighbours, i, j, way)) return midpoint(way);
    return std::nullopt;
  };
  std::vector<PairChecks::Check> done(pairs.size());  // each pair's check, found or made
  auto check_pair = [&](std::size_t n, std::vector<Finding>& findings) {
    const auto [i, j] = pairs[n];
    auto add = [&](Code code, const Building& a, const Building& b, std::optional<Point> where,
                   std::optional<double> measured, std::optional<double> tolerance, std::string message) {
      Finding f{code, code_info(code).severity, {}, {}, {a.id, b.id}, where, measured, tolerance, std::move(message)};
      for (const Building* x : {&a, &b})
        for (const SourceRef& s : x->sources) f.sources.push_back(s.feature);
      findings.push_back(std::move(f));
    };
    const Building &a = model.buildings[i], &b = model.buildings[j];
    PairChecks::Check& check = done[n];
    if (const PairChecks::Check* known = checks ? checks->find(a.id, a.footprint, b.id, b.footprint, gap_tolerance)
                                                : nullptr) {
      check = *known;
    } else {
      check.contact = pair_contact(a.footprint, b.footprint, gap_tolerance);
      if (check.contact.overlap && !check.contact.duplicate)
        check.shared_area = intersection_area(a.footprint, b.footprint);
      if (checks) check.a = a.footprint, check.b = b.footprint;
    }
    const PairContact& c = check.contact;
    const std::string who = "buildings " + std::to_string(a.id) + " and " + std::to_string(b.id);
    if (c.duplicate) {
      add(Code::partition_duplicate, a, b, c.where, footprint_area(a.footprint), std::nullopt, who + " are duplicates");
    } else if (const double area = check.shared_area; area > kSliverArea) {
      add(Code::partition_overlap, a, b, c.where, area, 0.0, who + " overlap");
    } else if (c.shared_length > 0 || c.touch_points > 0 || c.overlap) {
      // In contact (boundaries that cross with no more overlap than the rounding sliver meet at a point).
      if (c.shared_length == 0)
        add(Code::partition_corner_contact, a, b, c.where, static_cast<double>(std::max<std::size_t>(c.touch_points, 1)),
            std::nullopt, who + " touch at points only");
      else if (!c.pinches.empty())
        add(Code::partition_pinch, a, b, c.pinches.front(), static_cast<double>(c.pinches.size()), std::nullopt,
            who + " share a wall and also touch at a point apart from it");
      for (const Point& t : c.t_joints)
        add(Code::partition_t_joint, a, b, t, std::nullopt, kOnEdge, who + ": a vertex lies on the other's edge");
    } else if (c.distance < gap_tolerance) {
      if (const auto empty = empty_between(i, j, c.approaches))
        add(Code::partition_narrow_gap, a, b, empty, c.distance, gap_tolerance, who + " are closer than T_gap");
    }
  };
  // Each pair's findings in its own slot, on up to `threads` threads; then in the pairs' order.
  std::vector<std::vector<Finding>> found(pairs.size());
  parallel_for_or_throw(pairs.size(), threads, [&](std::size_t n) { check_pair(n, found[n]); });
  std::vector<Finding> findings;
  for (std::vector<Finding>& of_pair : found)
    for (Finding& f : of_pair) findings.push_back(std::move(f));
  if (checks) {
    std::map<std::pair<int, int>, PairChecks::Check> kept;
    for (std::size_t n = 0; n < pairs.size(); ++n)
      kept.insert_or_assign({model.buildings[pairs[n].first].id, model.buildings[pairs[n].second].id}, std::move(done[n]));
    checks->keep(std::move(kept), gap_tolerance);
  }
  return findings;
}

}  // namespace citymorph::validate
