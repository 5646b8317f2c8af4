#include "repair/partition.h"

#include "repair/arrangement_faces.h"
#include "core/box_pairs.h"
#include "core/pieces.h"

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include <algorithm>
#include <deque>
#include <map>

namespace citymorph::repair {
namespace {

using Owners = std::vector<int>;  // sorted building indices (within a group)

// Crossing an edge flips membership of the buildings whose rings run along it: overlapping edges combine
// by symmetric difference.
struct FlipOwners {
  Owners operator()(const Owners& a, const Owners& b) const {
    Owners out;
    std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
    return out;
  }
};

struct FaceInfo {
  bool known = false;
  Owners inside;   // buildings covering the face
  int label = -1;  // the building the face is given to, -1 for none
};

using SegmentTraits = CGAL::Arr_segment_traits_2<ExactKernel>;
using Traits = CGAL::Arr_curve_data_traits_2<SegmentTraits, Owners, FlipOwners>;
using Arrangement = CGAL::Arrangement_2<Traits, CGAL::Arr_face_extended_dcel<Traits, FaceInfo>>;
using EPoint = ExactKernel::Point_2;

Owners flip(const Owners& a, const Owners& b) { return FlipOwners()(a, b); }

void add_ring(const Ring& ring, int owner, std::vector<Traits::Curve_2>& curves) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const EPoint a(ring[i].x(), ring[i].y()), b(ring[(i + 1) % n].x(), ring[(i + 1) % n].y());
    if (a != b) curves.emplace_back(SegmentTraits::Curve_2(a, b), Owners{owner});
  }
}

void mark_faces(Arrangement& arr) {
  std::deque<Arrangement::Face_handle> todo{arr.unbounded_face()};
  arr.unbounded_face()->data().known = true;
  auto visit = [&](Arrangement::Ccb_halfedge_circulator start, const Owners& inside) {
    auto he = start;
    do {
      auto other = he->twin()->face();
      if (!other->data().known) {
        other->data().known = true;
        other->data().inside = flip(inside, he->curve().data());
        todo.push_back(other);
      }
    } while (++he != start);
  };
  while (!todo.empty()) {
    auto f = todo.front();
    todo.pop_front();
    const Owners inside = f->data().inside;
    if (!f->is_unbounded()) visit(f->outer_ccb(), inside);
    for (auto inner = f->inner_ccbs_begin(); inner != f->inner_ccbs_end(); ++inner) visit(*inner, inside);
  }
}


}  // namespace

PartitionCounts build_partition(CityModel& model, Report& report, const std::set<int>* only) {
  PartitionCounts n;
  std::vector<Building>& bs = model.buildings;
  int next_id = next_building_id(bs);
  std::vector<Building> extra;
  std::vector<char> gone(bs.size(), 0);

  for (const std::vector<std::size_t>& group : box_groups(bs, 1e-6)) {  // groups of touching boxes
    if (group.size() < 2) continue;
    if (only && std::none_of(group.begin(), group.end(), [&](std::size_t i) { return only->count(bs[i].id); }))
      continue;
    ++n.groups;
    std::vector<Traits::Curve_2> curves;
    for (std::size_t k = 0; k < group.size(); ++k) {
      const Footprint& f = bs[group[k]].footprint;
      add_ring(f.outer_boundary(), static_cast<int>(k), curves);
      for (const Ring& h : f.holes()) add_ring(h, static_cast<int>(k), curves);
    }
    Arrangement arr;
    CGAL::insert(arr, curves.begin(), curves.end());
    mark_faces(arr);

    // Each face goes to the tallest building covering it (ties: the lowest id).
    std::map<std::pair<int, int>, ExactKernel::FT> overlap;  // (taker, loser) -> area
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
      const Owners& in = f->data().inside;
      if (f->is_unbounded() || in.empty()) continue;
      int best = in.front();
      for (int k : in) {
        const Building &a = bs[group[k]], &b = bs[group[best]];
        if (a.height > b.height || (a.height == b.height && a.id < b.id)) best = k;
      }
      f->data().label = best;
      if (in.size() > 1) {
        const ExactKernel::FT area = faces::face_area(f);
        for (int k : in)
          if (k != best) overlap[{best, k}] += area;
      }
    }
    for (auto& [pair, area] : overlap) {
      const Building &taker = bs[group[pair.first]], &loser = bs[group[pair.second]];
      ++n.overlaps;
      n.overlap_area += CGAL::to_double(area);
      Finding& w = report.add(Code::partition_overlap, "overlap of buildings " + std::to_string(loser.id) + " and " +
                                                           std::to_string(taker.id) + " given to " +
                                                           std::to_string(taker.id) + ", the taller");
      w.severity = Severity::warning;
      for (const Building* b : {&loser, &taker})
        for (const SourceRef& s : b->sources) w.sources.push_back(s.feature);
      w.buildings = {loser.id, taker.id};
      w.measured = CGAL::to_double(area);
    }

    // Rebuild each building from its faces: edges inside one building's region are not boundary.
    std::vector<Arrangement::Halfedge_handle> inner_edges;
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
      if (e->face()->data().label == e->twin()->face()->data().label) inner_edges.push_back(e);
    for (auto e : inner_edges) arr.remove_edge(e);
    std::vector<std::vector<Footprint>> pieces(group.size());
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
      if (!f->is_unbounded() && f->data().label >= 0) {
        Footprint fp = faces::face_polygon(f);
        if (!fp.outer_boundary().is_empty()) pieces[f->data().label].push_back(std::move(fp));
      }
    for (std::size_t k = 0; k < group.size(); ++k) {
      Building& b = bs[group[k]];
      auto& mine = pieces[k];
      if (mine.empty()) {
        gone[group[k]] = 1;
        ++n.absorbed;
        for (const SourceRef& s : b.sources) {
          PartFate& fate = report.fate(s);
          fate.kind = FateKind::merged;
          fate.rule = "overlap";
          fate.reason = "lies entirely inside taller buildings; merged into them";
          for (auto& [pair, area] : overlap)
            if (pair.second == static_cast<int>(k)) fate.building = bs[group[pair.first]].id;
        }
        continue;
      }
      n.split += keep_largest_piece(b, std::move(mine), next_id, extra);
    }
  }
  std::vector<Building> kept;
  for (std::size_t i = 0; i < bs.size(); ++i)
    if (!gone[i]) kept.push_back(std::move(bs[i]));
  for (Building& e : extra) kept.push_back(std::move(e));
  bs = std::move(kept);
  return n;
}

}  // namespace citymorph::repair
