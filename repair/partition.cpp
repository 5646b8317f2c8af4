#include "repair/partition.h"

#include "core/arrangement_faces.h"
#include "core/box_pairs.h"
#include "core/pieces.h"

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>

#include <algorithm>
#include <optional>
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
  std::optional<Owners> inside;  // buildings covering the face
  int label = -1;                // the building the face is given to, -1 for none
};

using SegmentTraits = CGAL::Arr_segment_traits_2<ExactKernel>;
using Traits = CGAL::Arr_curve_data_traits_2<SegmentTraits, Owners, FlipOwners>;
using Arrangement = CGAL::Arrangement_2<Traits, CGAL::Arr_face_extended_dcel<Traits, FaceInfo>>;
using EPoint = ExactKernel::Point_2;

void add_ring(const Ring& ring, int owner, std::vector<Traits::Curve_2>& curves) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const EPoint a(ring[i].x(), ring[i].y()), b(ring[(i + 1) % n].x(), ring[(i + 1) % n].y());
    if (a != b) curves.emplace_back(SegmentTraits::Curve_2(a, b), Owners{owner});
  }
}

// The group's footprints noded in one arrangement, each face knowing the buildings (group positions) covering it.
void node_group(const std::vector<Building>& bs, const std::vector<std::size_t>& group, Arrangement& arr) {
  std::vector<Traits::Curve_2> curves;
  for (std::size_t k = 0; k < group.size(); ++k) {
    const Footprint& f = bs[group[k]].footprint;
    for_each_ring(f, [&](const Ring& r) { add_ring(r, static_cast<int>(k), curves); });
  }
  CGAL::insert(arr, curves.begin(), curves.end());
  faces::flood_faces(arr, Owners{}, FlipOwners());
}

// Each face goes to the tallest building covering it (ties: the lowest id). Returns the area each building took from
// each other one: (taker, loser) -> area.
std::map<std::pair<int, int>, ExactKernel::FT> label_faces(Arrangement& arr, const std::vector<Building>& bs,
                                                           const std::vector<std::size_t>& group) {
  std::map<std::pair<int, int>, ExactKernel::FT> overlap;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded() || !f->data().inside || f->data().inside->empty()) continue;
    const Owners& in = *f->data().inside;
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
  return overlap;
}

// Every overlap resolved, as a warning naming both buildings and the area given to the taller.
void report_overlaps(const std::map<std::pair<int, int>, ExactKernel::FT>& overlap, const std::vector<Building>& bs,
                     const std::vector<std::size_t>& group, Report& report, PartitionCounts& n) {
  for (const auto& [pair, exact_area] : overlap) {
    // The lazy number's own approximation can be far off after long sums (a report once said -1498 m2): convert
    // the exact value.
    const double area = CGAL::to_double(CGAL::exact(exact_area));
    const Building &taker = bs[group[pair.first]], &loser = bs[group[pair.second]];
    ++n.overlaps;
    n.overlap_area += area;
    Finding& w = report.add(Code::partition_overlap, "overlap of buildings " + std::to_string(loser.id) + " and " +
                                                         std::to_string(taker.id) + " given to " +
                                                         std::to_string(taker.id) + ", the taller");
    w.severity = Severity::warning;
    for (const Building* b : {&loser, &taker})
      for (const SourceRef& s : b->sources) w.sources.push_back(s.feature);
    w.buildings = {loser.id, taker.id};
    w.measured = area;
  }
}

// The pieces of each building (group position) from its faces: edges inside one building's region are not boundary.
std::vector<std::vector<Footprint>> labelled_pieces(Arrangement& arr, std::size_t group_size) {
  std::vector<Arrangement::Halfedge_handle> inner_edges;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    if (e->face()->data().label == e->twin()->face()->data().label) inner_edges.push_back(e);
  for (auto e : inner_edges) arr.remove_edge(e);
  std::vector<std::vector<Footprint>> pieces(group_size);
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if (!f->is_unbounded() && f->data().label >= 0) {
      Footprint fp = faces::face_polygon(f);
      if (!fp.outer_boundary().is_empty()) pieces[f->data().label].push_back(std::move(fp));
    }
  return pieces;
}

// Each building of the group that nothing is left of (`gone`) lies inside taller ones: its sources go to the one
// it overlaps most that is left (through the taller ones that are gone too), which then holds them, so that the
// fates stay linked however often the repair runs.
void absorb_sources(std::vector<Building>& bs, const std::vector<std::size_t>& group,
                    const std::map<std::pair<int, int>, ExactKernel::FT>& overlap, const std::vector<char>& gone,
                    Report& report) {
  auto largest_taker = [&](int k) {  // -1: none
    int best = -1;
    ExactKernel::FT best_area = 0;
    for (const auto& [pair, area] : overlap)
      if (pair.second == k && (best < 0 || area > best_area)) best = pair.first, best_area = area;
    return best;
  };
  for (std::size_t k = 0; k < group.size(); ++k) {
    if (!gone[group[k]]) continue;
    int taker = largest_taker(static_cast<int>(k));
    for (std::size_t hops = 0; taker >= 0 && gone[group[taker]] && hops < group.size(); ++hops) taker = largest_taker(taker);
    if (taker >= 0 && gone[group[taker]]) taker = -1;
    const Building& b = bs[group[k]];
    if (taker < 0) {  // nothing of its own and inside no other: it collapsed in the noding
      HeldParts held;  // by the buildings left
      for (std::size_t i = 0; i < bs.size(); ++i)
        if (!gone[i]) held.add(bs[i]);
      const std::vector<SourceRef> lost = held.not_held(b.sources);
      if (!lost.empty())
        report.reject_parts(lost, Finding{Code::ring_too_few_points, Severity::error, {}, b.source_ids(), {b.id},
                                          std::nullopt, std::nullopt, std::nullopt,
                                          "nothing is left of building " + std::to_string(b.id) +
                                              " after noding with its neighbours"});
      continue;
    }
    for (const SourceRef& s : b.sources) {
      PartFate& fate = report.fate(s);
      fate.kind = FateKind::merged;
      fate.rule = "overlap";
      fate.reason = "lies entirely inside taller buildings; merged into them";
      Building& into = bs[group[taker]];
      fate.building = into.id;
      const bool held = std::any_of(into.sources.begin(), into.sources.end(), [&](const SourceRef& r) {
        return r.feature == s.feature && r.part == s.part;
      });
      if (!held) into.sources.push_back(s);
    }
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
    Arrangement arr;
    node_group(bs, group, arr);
    const auto overlap = label_faces(arr, bs, group);
    report_overlaps(overlap, bs, group, report, n);
    std::vector<std::vector<Footprint>> pieces = labelled_pieces(arr, group.size());
    for (std::size_t k = 0; k < group.size(); ++k) {
      Building& b = bs[group[k]];
      if (!pieces[k].empty()) {
        n.split += keep_largest_piece(b, std::move(pieces[k]), next_id, extra);
        continue;
      }
      gone[group[k]] = 1;  // nothing of its own left: it lies inside taller buildings
      ++n.absorbed;
    }
    absorb_sources(bs, group, overlap, gone, report);
  }
  std::vector<Building> kept;
  for (std::size_t i = 0; i < bs.size(); ++i)
    if (!gone[i]) kept.push_back(std::move(bs[i]));
  for (Building& e : extra) kept.push_back(std::move(e));
  bs = std::move(kept);
  return n;
}

}  // namespace citymorph::repair
