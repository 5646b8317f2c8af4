#include "repair/polygon_ops.h"

#include "core/arrangement_faces.h"
#include "repair/validate/footprint.h"

#include <CGAL/minkowski_sum_2.h>

#include <cmath>
#include <optional>
#include <map>

namespace citymorph::repair {

using validate::RingTouch;
using validate::ring_touches;

namespace {

using faces::add_footprint;
using faces::EPoint;
using faces::FlipOwners;
using Arrangement = faces::OwnerArrangement;
using Traits = faces::OwnerTraits;

// The polygons formed by the faces whose owner mask `keep` accepts, adjacent kept faces merged.
template <typename Keep>
std::vector<Footprint> regions(const std::vector<Traits::Curve_2>& curves, Keep keep) {
  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());
  faces::flood_faces(arr, 0, FlipOwners());
  // Edges with the same side on both faces (inside-inside, outside-outside, antennas) are not boundary.
  std::vector<Arrangement::Halfedge_handle> redundant;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    if (keep(e->face()->data().inside.value_or(-1)) == keep(e->twin()->face()->data().inside.value_or(-1)))
      redundant.push_back(e);
  for (auto e : redundant) arr.remove_edge(e);

  std::vector<Footprint> out;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded() || !keep(f->data().inside.value_or(-1))) continue;
    Footprint fp = faces::face_polygon(f);
    if (!fp.outer_boundary().is_empty()) out.push_back(std::move(fp));
  }
  return out;
}

}  // namespace

Footprint box_around(const CGAL::Bbox_2& box, double margin) {
  Ring r;
  r.push_back(Point(box.xmin() - margin, box.ymin() - margin));
  r.push_back(Point(box.xmax() + margin, box.ymin() - margin));
  r.push_back(Point(box.xmax() + margin, box.ymax() + margin));
  r.push_back(Point(box.xmin() - margin, box.ymax() + margin));
  return Footprint(r);
}

Footprint square_around(const Point& c, double half) { return box_around(CGAL::Bbox_2(c.x(), c.y(), c.x(), c.y()), half); }

Footprint close_pinches(Footprint f) {
  for (int round = 0;; ++round) {
    const std::vector<RingTouch> touches = ring_touches(f);
    if (touches.empty()) return f;
    const std::size_t hole = touches.front().b - 1;  // b > a >= 0: always a hole
    std::vector<Ring> holes(f.holes_begin(), f.holes_end());
    Ring outline = holes[hole];
    outline.reverse_orientation();
    holes.erase(holes.begin() + static_cast<std::ptrdiff_t>(hole));
    if (round < 8 && std::abs(CGAL::to_double(outline.area())) >= kFillHoleArea) {
      for (const Footprint& piece : subtract(Footprint(outline), square_around(touches.front().at, kPinchFill))) {
        Ring r = piece.outer_boundary();
        r.reverse_orientation();
        holes.push_back(std::move(r));
      }
    }
    f = Footprint(f.outer_boundary(), holes.begin(), holes.end());
  }
}

std::vector<Footprint> repair_even_odd(const Footprint& input) {
  return repair_even_odd(std::vector<Footprint>{input});
}

std::vector<Footprint> repair_even_odd(const std::vector<Footprint>& inputs) {
  std::vector<Traits::Curve_2> curves;
  for (const Footprint& input : inputs) add_footprint(input, curves);
  return regions(curves, [](int owners) { return owners == 1; });
}

std::vector<Footprint> repair_for_solids(const Footprint& input) {
  std::vector<Footprint> out = repair_even_odd(input);
  for (Footprint& f : out) f = close_pinches(std::move(f));
  return out;
}

std::vector<Footprint> subtract(const Footprint& a, const Footprint& b) {
  std::vector<Traits::Curve_2> curves;
  add_footprint(a, curves, 1);
  add_footprint(b, curves, 2);
  return regions(curves, [](int owners) { return owners == 1; });
}

std::vector<Footprint> intersect(const Footprint& a, const Footprint& b) {
  std::vector<Traits::Curve_2> curves;
  add_footprint(a, curves, 1);
  add_footprint(b, curves, 2);
  return regions(curves, [](int owners) { return owners == 3; });
}

Footprint grow(const Footprint& f, double distance) {
  using EPolygon = CGAL::Polygon_2<ExactKernel>;
  // Without repeated vertices: CGAL's Minkowski sum crashes on a zero-length edge (found by the fuzzer: a piece
  // cut from a building with its first vertex twice).
  auto exact = [](const Ring& r) {
    EPolygon p;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (r[i] != r[(i + 1) % r.size()]) p.push_back(to_exact(r[i]));
    return p;
  };
  if (exact(f.outer_boundary()).size() < 3) return f;
  std::vector<EPolygon> holes;
  for (const Ring& h : f.holes())
    if (EPolygon e = exact(h); e.size() >= 3) holes.push_back(std::move(e));
  const CGAL::Polygon_with_holes_2<ExactKernel> shape(exact(f.outer_boundary()), holes.begin(), holes.end());
  constexpr int kSides = 16;
  const double circumradius = distance / std::cos(M_PI / kSides);
  EPolygon disc;
  for (int k = 0; k < kSides; ++k) {
    const double angle = 2 * M_PI * (k + 0.5) / kSides;
    disc.push_back(EPoint(circumradius * std::cos(angle), circumradius * std::sin(angle)));
  }
  const auto sum = CGAL::minkowski_sum_2(shape, disc);
  auto rounded = [](const EPolygon& p) {
    Ring r;
    for (const EPoint& v : p) r.push_back(from_exact(v));
    return r;
  };
  std::vector<Ring> out_holes;
  for (auto h = sum.holes_begin(); h != sum.holes_end(); ++h) out_holes.push_back(rounded(*h));
  return Footprint(rounded(sum.outer_boundary()), out_holes.begin(), out_holes.end());
}

}  // namespace citymorph::repair
