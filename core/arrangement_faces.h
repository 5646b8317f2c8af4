// Faces of an exact CGAL arrangement: which rings each lies inside (a flood fill from the unbounded face), and
// reading them back as footprints; shared by the polygon operations, the partition and the area two footprints share.
#pragma once

#include <deque>
#include <map>
#include <optional>
#include <vector>

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include "core/kernel.h"

namespace citymorph::faces {

using EPoint = ExactKernel::Point_2;

// An edge's data is a bit mask of the rings' owners whose inside flips across it. Overlapping edges combine
// by XOR: two edges of one owner on the same segment flip it twice (even-odd), edges of two owners flip both.
struct FlipOwners {
  int operator()(int a, int b) const { return a ^ b; }
};

using SegmentTraits = CGAL::Arr_segment_traits_2<ExactKernel>;
using OwnerTraits = CGAL::Arr_curve_data_traits_2<SegmentTraits, int, FlipOwners>;
struct FaceInside {
  std::optional<int> inside;  // mask of the owners the face is inside of
};
using OwnerArrangement = CGAL::Arrangement_2<OwnerTraits, CGAL::Arr_face_extended_dcel<OwnerTraits, FaceInside>>;

// A ring's edges as curves of `owner` (its bit), zero-length edges left out.
inline void add_ring(const Ring& ring, std::vector<OwnerTraits::Curve_2>& curves, int owner = 1) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const EPoint a(ring[i].x(), ring[i].y()), b(ring[(i + 1) % n].x(), ring[(i + 1) % n].y());
    if (a != b) curves.emplace_back(SegmentTraits::Curve_2(a, b), owner);
  }
}

inline void add_footprint(const Footprint& f, std::vector<OwnerTraits::Curve_2>& curves, int owner = 1) {
  for_each_ring(f, [&](const Ring& r) { add_ring(r, curves, owner); });
}

// Gives every face its `inside` value (face data with a member `std::optional<Value> inside`), walking out
// breadth-first from the unbounded face, whose value is `outside`: the face beyond an edge gets
// `cross(value of this face, the edge's curve data)`.
template <typename Arrangement, typename Value, typename Cross>
void flood_faces(Arrangement& arr, const Value& outside, Cross cross) {
  std::deque<typename Arrangement::Face_handle> todo{arr.unbounded_face()};
  arr.unbounded_face()->data().inside = outside;
  auto visit = [&](typename Arrangement::Ccb_halfedge_circulator start, const Value& inside) {
    auto he = start;
    do {
      auto other = he->twin()->face();
      if (!other->data().inside) {
        other->data().inside = cross(inside, he->curve().data());
        todo.push_back(other);
      }
    } while (++he != start);
  };
  while (!todo.empty()) {
    auto f = todo.front();
    todo.pop_front();
    const Value inside = *f->data().inside;
    if (!f->is_unbounded()) visit(f->outer_ccb(), inside);
    for (auto inner = f->inner_ccbs_begin(); inner != f->inner_ccbs_end(); ++inner) visit(*inner, inside);
  }
}

// Splits a closed boundary walk at repeated vertices into simple cycles.
inline std::vector<std::vector<EPoint>> simple_cycles(const std::vector<EPoint>& walk) {
  std::vector<std::vector<EPoint>> cycles;
  std::vector<EPoint> stack;
  std::map<EPoint, std::size_t> position;
  for (const EPoint& p : walk) {
    auto it = position.find(p);
    if (it == position.end()) {
      position.emplace(p, stack.size());
      stack.push_back(p);
      continue;
    }
    std::vector<EPoint> cycle(stack.begin() + it->second, stack.end());
    for (std::size_t k = it->second + 1; k < stack.size(); ++k) position.erase(stack[k]);
    stack.resize(it->second + 1);
    if (cycle.size() >= 3) cycles.push_back(std::move(cycle));
  }
  if (stack.size() >= 3) cycles.push_back(std::move(stack));
  return cycles;
}

template <typename Circulator>
std::vector<EPoint> walk(Circulator start) {
  std::vector<EPoint> pts;
  auto he = start;
  do pts.push_back(he->source()->point());
  while (++he != start);
  return pts;
}

// The signed area enclosed by a boundary walk, exactly.
template <typename Circulator>
ExactKernel::FT walk_area(Circulator start) {
  ExactKernel::FT twice = 0;
  auto he = start;
  do {
    const EPoint &p = he->source()->point(), &q = he->target()->point();
    twice += p.x() * q.y() - q.x() * p.y();
  } while (++he != start);
  return twice / 2;
}

template <typename FaceHandle>
ExactKernel::FT face_area(FaceHandle f) {
  ExactKernel::FT a = walk_area(f->outer_ccb());
  for (auto inner = f->inner_ccbs_begin(); inner != f->inner_ccbs_end(); ++inner) a += walk_area(*inner);
  return a;
}

inline Ring to_ring(const std::vector<EPoint>& cycle) {
  Ring r;
  for (const EPoint& p : cycle) r.push_back(from_exact(p));
  return r;
}

// A bounded face as a valid footprint: the outer walk has one counter-clockwise cycle, the shell; cycles
// pinched off it, and the inner walks, are holes. Empty when the face has no shell.
template <typename FaceHandle>
Footprint face_polygon(FaceHandle f) {
  std::optional<Ring> shell;
  std::vector<Ring> holes;
  for (auto& cycle : simple_cycles(walk(f->outer_ccb()))) {
    Ring r = to_ring(cycle);
    if (r.area() > 0 && !shell) {
      shell = std::move(r);
    } else {
      if (r.area() > 0) r.reverse_orientation();
      holes.push_back(std::move(r));
    }
  }
  for (auto inner = f->inner_ccbs_begin(); inner != f->inner_ccbs_end(); ++inner)
    for (auto& cycle : simple_cycles(walk(*inner))) {
      Ring r = to_ring(cycle);
      if (r.area() > 0) r.reverse_orientation();
      holes.push_back(std::move(r));
    }
  return shell ? Footprint(std::move(*shell), holes.begin(), holes.end()) : Footprint();
}

}  // namespace citymorph::faces
