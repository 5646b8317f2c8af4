#include "core/geometry_stats.h"

#include <cmath>
#include <vector>

namespace citymorph {
namespace {

std::size_t short_edges_of(const Ring& r, double limit) {
  std::size_t n = 0;
  const double limit2 = limit * limit;
  for (auto e = r.edges_begin(); e != r.edges_end(); ++e)
    if (CGAL::to_double(e->squared_length()) < limit2) ++n;
  return n;
}

}  // namespace

double footprint_area(const Footprint& f) {
  double a = std::abs(CGAL::to_double(f.outer_boundary().area()));
  for (const Ring& h : f.holes()) a -= std::abs(CGAL::to_double(h.area()));
  return a;
}

Point footprint_centroid(const Footprint& f) {
  // The shoelace sums over every ring; holes run the other way, so they subtract.
  double a = 0, cx = 0, cy = 0;
  auto add = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Point &p = r[i], &q = r[(i + 1) % r.size()];
      const double cross = p.x() * q.y() - q.x() * p.y();
      a += cross, cx += (p.x() + q.x()) * cross, cy += (p.y() + q.y()) * cross;
    }
  };
  for_each_ring(f, add);
  if (a == 0) return f.outer_boundary().is_empty() ? Point(0, 0) : f.outer_boundary()[0];
  return Point(cx / (3 * a), cy / (3 * a));
}

std::size_t edge_count(const Footprint& f) {
  std::size_t n = f.outer_boundary().size();
  for (const Ring& h : f.holes()) n += h.size();
  return n;
}

std::size_t short_edge_count(const Footprint& f, double shorter_than) {
  std::size_t n = short_edges_of(f.outer_boundary(), shorter_than);
  for (const Ring& h : f.holes()) n += short_edges_of(h, shorter_than);
  return n;
}

ModelStats model_stats(const CityModel& model) {
  ModelStats s;
  s.buildings = model.buildings.size();
  for (const Building& b : model.buildings) {
    s.edges += edge_count(b.footprint);
    s.short_edges += short_edge_count(b.footprint);
    s.area += footprint_area(b.footprint);
  }
  return s;
}

// The side of a ring by the parity of its crossings, what Polygon_2::bounded_side computes once it has checked that
// the ring is simple: here a ring may not be (the repair asks about footprints it has not mended yet), and a
// checked build would throw where a release build answers.
namespace {
CGAL::Bounded_side ring_side(const Ring& r, const Point& p) {
  return CGAL::bounded_side_2(r.vertices_begin(), r.vertices_end(), p, r.traits_member());
}
CGAL::Bounded_side ring_side(const Ring& r, const ExactKernel::Point_2& p) {
  std::vector<ExactKernel::Point_2> exact;
  exact.reserve(r.size());
  for (const Point& v : r) exact.push_back(to_exact(v));
  return CGAL::bounded_side_2(exact.begin(), exact.end(), p, ExactKernel());
}

template <class P>
CGAL::Bounded_side side_of(const Footprint& f, const P& p) {
  const auto outer = ring_side(f.outer_boundary(), p);
  if (outer != CGAL::ON_BOUNDED_SIDE) return outer;
  for (const Ring& h : f.holes()) {
    const auto s = ring_side(h, p);
    if (s == CGAL::ON_BOUNDED_SIDE) return CGAL::ON_UNBOUNDED_SIDE;
    if (s == CGAL::ON_BOUNDARY) return CGAL::ON_BOUNDARY;
  }
  return CGAL::ON_BOUNDED_SIDE;
}
}  // namespace

CGAL::Bounded_side footprint_side(const Footprint& f, const Point& p) { return side_of(f, p); }
CGAL::Bounded_side footprint_side(const Footprint& f, const ExactKernel::Point_2& p) { return side_of(f, p); }

}  // namespace citymorph
