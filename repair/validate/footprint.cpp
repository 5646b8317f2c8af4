#include "repair/validate/footprint.h"

#include <CGAL/Polygon_2_algorithms.h>

#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

namespace citymorph::validate {
namespace {

using EPoint = ExactKernel::Point_2;
using ESegment = ExactKernel::Segment_2;
using ERing = CGAL::Polygon_2<ExactKernel>;

std::size_t dedupe(Ring& ring) {
  std::vector<Point> kept;
  kept.reserve(ring.size());
  for (const Point& p : ring)
    if (kept.empty() || kept.back() != p) kept.push_back(p);
  while (kept.size() > 1 && kept.back() == kept.front()) kept.pop_back();
  const std::size_t removed = ring.size() - kept.size();
  if (removed) ring = Ring(kept.begin(), kept.end());
  return removed;
}

std::string ring_name(std::size_t i) { return i == 0 ? "outer ring" : "hole " + std::to_string(i - 1); }

// The first point where two non-adjacent edges meet, to locate a self-intersection.
std::optional<Point> self_crossing(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n > 4000) return std::nullopt;  // the location is a courtesy; skip it on huge rings
  std::vector<Segment> edges(ring.edges_begin(), ring.edges_end());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing vertex
      if (!CGAL::do_intersect(edges[i], edges[j])) continue;
      auto hit = CGAL::intersection(edges[i], edges[j]);
      if (const Point* p = boost::get<Point>(&*hit)) return *p;
      if (const Segment* s = boost::get<Segment>(&*hit)) return s->source();
    }
  return std::nullopt;
}

std::optional<Problem> check_ring(const Ring& ring, const std::string& which, bool locate = true) {
  const std::size_t n = ring.size();
  if (n < 3) {
    return Problem{Code::ring_too_few_points, n ? std::optional<Point>(ring[0]) : std::nullopt,
                   static_cast<double>(n), which + " has " + std::to_string(n) + " distinct vertices"};
  }
  bool collinear = true;
  for (std::size_t i = 2; i < n && collinear; ++i) collinear = CGAL::collinear(ring[0], ring[1], ring[i]);
  if (collinear) return Problem{Code::ring_zero_area, ring[0], 0.0, which + " has all its vertices on one line"};
  for (std::size_t i = 0; i < n; ++i) {
    const Point &prev = ring[(i + n - 1) % n], &cur = ring[i], &next = ring[(i + 1) % n];
    if (CGAL::collinear(prev, cur, next) && !CGAL::collinear_are_ordered_along_line(prev, cur, next)) {
      const double length = std::sqrt(CGAL::to_double(
          std::min(CGAL::squared_distance(prev, cur), CGAL::squared_distance(cur, next))));
      return Problem{Code::ring_spike, cur, length, which + " has a spike at vertex " + std::to_string(i)};
    }
  }
  if (!CGAL::is_simple_2(ring.vertices_begin(), ring.vertices_end(), Kernel()))
    return Problem{Code::ring_self_intersection, locate ? self_crossing(ring) : std::nullopt, std::nullopt,
                   which + " crosses or touches itself"};
  return std::nullopt;
}

ERing exact(const Ring& r) {
  ERing e;
  for (const Point& p : r) e.push_back(to_exact(p));
  return e;
}

// How two rings of one polygon meet.
struct RingContact {
  bool cross = false;  // proper crossing or a shared segment
  std::optional<EPoint> cross_at;
  std::set<EPoint> touches;  // points where they only touch
};

RingContact contact(const ERing& a, const ERing& b) {
  RingContact c;
  const auto ba = a.bbox(), bb = b.bbox();
  if (!CGAL::do_overlap(ba, bb)) return c;
  for (auto ea = a.edges_begin(); ea != a.edges_end(); ++ea) {
    if (!CGAL::do_overlap(ea->bbox(), bb)) continue;
    for (auto eb = b.edges_begin(); eb != b.edges_end(); ++eb) {
      if (!CGAL::do_overlap(ea->bbox(), eb->bbox()) || !CGAL::do_intersect(*ea, *eb)) continue;
      auto hit = CGAL::intersection(*ea, *eb);
      if (const ESegment* s = boost::get<ESegment>(&*hit)) {
        c.cross = true;
        c.cross_at = s->source();
        return c;
      }
      const EPoint& p = *boost::get<EPoint>(&*hit);
      const bool at_vertex = p == ea->source() || p == ea->target() || p == eb->source() || p == eb->target();
      if (!at_vertex) {
        c.cross = true;
        c.cross_at = p;
        return c;
      }
      c.touches.insert(p);
    }
  }
  return c;
}

// Sample points of ring b: its vertices and edge midpoints, exactly.
std::vector<EPoint> samples(const ERing& b) {
  std::vector<EPoint> out(b.vertices_begin(), b.vertices_end());
  for (auto e = b.edges_begin(); e != b.edges_end(); ++e) out.push_back(CGAL::midpoint(e->source(), e->target()));
  return out;
}

std::optional<EPoint> first_with_side(const ERing& a, const ERing& b, CGAL::Bounded_side side) {
  for (const EPoint& p : samples(b))
    if (a.bounded_side(p) == side) return p;
  return std::nullopt;
}

// Rings of a polygon with valid rings: holes inside the shell, not nested, rings not crossing, interior connected.
std::vector<Problem> check_polygon(const Footprint& f) {
  std::vector<ERing> rings{exact(f.outer_boundary())};
  for (const Ring& h : f.holes()) rings.push_back(exact(h));
  std::vector<Problem> problems;
  std::optional<Problem> touch;  // the first two rings that touch at a point
  // Rings and touch points form a graph (ring - point where it touches); a cycle cuts the interior apart.
  std::vector<std::size_t> parent(rings.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::map<EPoint, std::size_t> point_node;
  std::set<std::pair<std::size_t, std::size_t>> links;
  std::function<std::size_t(std::size_t)> root = [&](std::size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  auto link = [&](std::size_t ring, const EPoint& p) {  // false when the link closes a cycle
    auto [it, fresh] = point_node.emplace(p, parent.size());
    if (fresh) parent.push_back(parent.size());
    if (!links.emplace(ring, it->second).second) return true;
    const std::size_t a = root(ring), b = root(it->second);
    if (a == b) return false;
    parent[a] = b;
    return true;
  };
  for (std::size_t i = 0; i < rings.size(); ++i)
    for (std::size_t j = std::max<std::size_t>(i + 1, 1); j < rings.size(); ++j) {
      const RingContact c = contact(rings[i], rings[j]);
      if (c.cross) {
        problems.push_back({Code::polygon_rings_cross, from_exact(*c.cross_at), std::nullopt,
                            ring_name(i) + " and " + ring_name(j) + " cross or share a segment"});
        continue;
      }
      if (i == 0) {
        if (auto p = first_with_side(rings[0], rings[j], CGAL::ON_UNBOUNDED_SIDE))
          problems.push_back({Code::polygon_hole_outside, from_exact(*p), std::nullopt,
                              ring_name(j) + " lies (partly) outside the outer ring"});
      } else {
        auto p = first_with_side(rings[i], rings[j], CGAL::ON_BOUNDED_SIDE);
        if (!p) p = first_with_side(rings[j], rings[i], CGAL::ON_BOUNDED_SIDE);
        if (p)
          problems.push_back({Code::polygon_nested_holes, from_exact(*p), std::nullopt,
                              ring_name(i) + " and " + ring_name(j) + " overlap or nest"});
      }
      for (const EPoint& t : c.touches)
        if (!link(i, t) || !link(j, t)) {
          problems.push_back({Code::polygon_disconnected_interior, from_exact(t), std::nullopt,
                              "rings touch in a loop at this point: the interior is not connected"});
          return problems;
        }
      if (!c.touches.empty() && !touch)
        touch = Problem{Code::polygon_rings_touch, from_exact(*c.touches.begin()), static_cast<double>(c.touches.size()),
                        ring_name(i) + " and " + ring_name(j) + " touch at a point: the solid would pinch there"};
    }
  if (touch) problems.push_back(*touch);
  return problems;
}

}  // namespace

std::size_t remove_repeated_vertices(Footprint& footprint) {
  std::size_t n = dedupe(footprint.outer_boundary());
  for (Ring& h : footprint.holes()) n += dedupe(h);
  return n;
}

std::vector<Problem> validate_footprint(const Footprint& original) {
  std::vector<Problem> problems;
  Footprint f = original;
  if (std::size_t removed = remove_repeated_vertices(f))
    problems.push_back({Code::ring_repeated_vertex, std::nullopt, static_cast<double>(removed),
                        std::to_string(removed) + " repeated vertices"});
  bool rings_ok = true;
  if (auto p = check_ring(f.outer_boundary(), ring_name(0))) problems.push_back(*p), rings_ok = false;
  std::size_t h = 1;
  for (const Ring& hole : f.holes())
    if (auto p = check_ring(hole, ring_name(h++))) problems.push_back(*p), rings_ok = false;
  if (!rings_ok) return problems;  // bottom-up: polygon checks need valid rings
  for (Problem& p : check_polygon(f)) problems.push_back(std::move(p));
  return problems;
}

std::vector<RingTouch> ring_touches(const Footprint& f) {
  std::vector<ERing> rings{exact(f.outer_boundary())};
  for (const Ring& h : f.holes()) rings.push_back(exact(h));
  std::vector<RingTouch> out;
  for (std::size_t i = 0; i < rings.size(); ++i)
    for (std::size_t j = i + 1; j < rings.size(); ++j)
      for (const EPoint& t : contact(rings[i], rings[j]).touches) out.push_back(RingTouch{i, j, from_exact(t)});
  return out;
}

std::optional<Problem> validate_ring(const Ring& ring) {
  Ring r = ring;
  dedupe(r);
  return check_ring(r, "ring", /*locate=*/false);
}

Finding problem_finding(const Building& b, const Problem& p, std::optional<Severity> severity, std::string message) {
  return Finding{p.code, severity.value_or(code_info(p.code).severity), {}, b.source_ids(), {b.id}, p.location,
                 p.measured, std::nullopt, message.empty() ? p.message : std::move(message)};
}

bool is_valid(const std::vector<Problem>& problems) {
  for (const Problem& p : problems)
    if (code_info(p.code).severity == Severity::error) return false;
  return true;
}

}  // namespace citymorph::validate
