#include "repair/check_footprints.h"

#include <CGAL/Polygon_2_algorithms.h>

#include <sstream>

namespace citymorph::repair {
namespace {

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

// The first point where two non-adjacent edges meet, for locating a self-intersection.
std::optional<Point> crossing_point(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n > 2000) return std::nullopt;  // the location is a courtesy; skip it on huge rings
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

std::optional<Problem> check_ring(const Ring& ring, const std::string& which) {
  if (ring.size() < 3) {
    std::ostringstream os;
    os << which << " has " << ring.size() << " distinct vertices";
    return Problem{Code::ring_too_few_points,
                   ring.is_empty() ? std::nullopt : std::optional<Point>(ring[0]),
                   static_cast<double>(ring.size()), os.str()};
  }
  bool collinear = true;
  for (std::size_t i = 2; i < ring.size() && collinear; ++i) collinear = CGAL::collinear(ring[0], ring[1], ring[i]);
  if (collinear) return Problem{Code::ring_zero_area, ring[0], 0.0, which + " has all its vertices on one line"};
  if (!CGAL::is_simple_2(ring.vertices_begin(), ring.vertices_end(), Kernel()))
    return Problem{Code::ring_self_intersection, crossing_point(ring), std::nullopt,
                   which + " crosses or touches itself"};
  return std::nullopt;
}

}  // namespace

std::size_t remove_repeated_vertices(Footprint& footprint) {
  std::size_t n = dedupe(footprint.outer_boundary());
  for (Ring& h : footprint.holes()) n += dedupe(h);
  return n;
}

std::vector<Problem> check_footprint(const Footprint& footprint) {
  std::vector<Problem> problems;
  if (auto p = check_ring(footprint.outer_boundary(), "outer ring")) problems.push_back(*p);
  std::size_t h = 0;
  for (const Ring& hole : footprint.holes())
    if (auto p = check_ring(hole, "hole " + std::to_string(h++))) problems.push_back(*p);
  if (!problems.empty()) return problems;  // bottom-up: polygon checks need valid rings

  const Ring& outer = footprint.outer_boundary();
  h = 0;
  for (const Ring& hole : footprint.holes()) {
    for (const Point& p : hole)
      if (outer.bounded_side(p) == CGAL::ON_UNBOUNDED_SIDE) {
        problems.push_back({Code::polygon_hole_outside, p, std::nullopt,
                            "hole " + std::to_string(h) + " has a vertex outside the outer ring"});
        break;
      }
    ++h;
  }
  return problems;
}

void check_footprints(CityModel& model, Report& report, OnInvalid on_invalid) {
  std::vector<Building> kept;
  kept.reserve(model.buildings.size());
  for (Building& b : model.buildings) {
    std::vector<std::string> ids;
    for (const SourceRef& s : b.sources) ids.push_back(s.feature);
    if (std::size_t removed = remove_repeated_vertices(b.footprint)) {
      Finding& w = report.add(Code::ring_repeated_vertex,
                              std::to_string(removed) + " repeated vertices removed");
      w.sources = ids;
      w.buildings = {b.id};
      w.measured = static_cast<double>(removed);
    }
    std::vector<Problem> problems = check_footprint(b.footprint);
    for (const Problem& p : problems) {
      Finding f{p.code, code_info(p.code).severity, {}, ids, {b.id}, p.location, p.measured, std::nullopt,
                p.message};
      if (on_invalid == OnInvalid::reject)
        report.reject_parts(b.sources, f);
      else
        report.findings.push_back(f);
    }
    if (problems.empty() || on_invalid == OnInvalid::report) kept.push_back(std::move(b));
  }
  model.buildings = std::move(kept);
}

void CheckStage::run(CityModel& model, Report& report, StageRecord& record) {
  const std::size_t before = model.buildings.size();
  check_footprints(model, report, on_invalid_);
  record.counts["invalid_removed"] = static_cast<double>(before - model.buildings.size());
}

}  // namespace citymorph::repair
