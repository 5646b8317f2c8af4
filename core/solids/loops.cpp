#include "core/solids/loops.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

namespace citymorph::solids {
namespace {

// The clockwise angle at v from the ray towards `back` to the ray towards w, as a half and an order within it.
int clockwise_half(const Point& v, const Point& back, const Point& w) {
  switch (CGAL::orientation(v, back, w)) {
    case CGAL::RIGHT_TURN: return 0;  // (0, pi)
    case CGAL::LEFT_TURN: return 2;   // (pi, 2 pi)
    default: return CGAL::angle(back, v, w) == CGAL::OBTUSE ? 1 : 3;  // pi; straight back last
  }
}

// Whether a comes before b turning clockwise at v from the way back towards `back`.
bool clockwise_before(const Point& v, const Point& back, const Point& a, const Point& b) {
  const int ha = clockwise_half(v, back, a), hb = clockwise_half(v, back, b);
  if (ha != hb) return ha < hb;
  return CGAL::orientation(v, a, b) == CGAL::RIGHT_TURN;
}

}  // namespace

std::vector<std::vector<Point>> boundary_loops(std::vector<Edge> edges, std::string* problem) {
  std::sort(edges.begin(), edges.end());
  std::map<Point, std::vector<Point>> out;
  for (const Edge& e : edges) out[e.first].push_back(e.second);
  std::set<Edge> used;
  std::vector<std::vector<Point>> loops;
  for (const Edge& start : edges) {
    if (used.count(start)) continue;
    std::vector<Point> loop;
    Edge e = start;
    while (true) {
      used.insert(e);
      loop.push_back(e.first);
      const Point &u = e.first, &v = e.second;
      const auto at = out.find(v);
      if (at == out.end()) {  // an open boundary (a model written with --force may have one)
        if (problem) *problem = "the boundary does not close into loops";
        break;
      }
      const std::vector<Point>& next = at->second;
      Point best = next.front();
      for (const Point& w : next)
        if (clockwise_before(v, u, w, best)) best = w;
      const Edge chosen{v, best};
      if (chosen == start) break;
      if (used.count(chosen)) {
        if (problem) *problem = "the boundary does not close into loops";
        break;
      }
      e = chosen;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::vector<std::vector<std::vector<Point>>> faces_of(const std::vector<std::vector<Point>>& loops,
                                                      std::string* problem) {
  std::vector<std::vector<std::vector<Point>>> faces;
  std::vector<Ring> outers;
  std::vector<const std::vector<Point>*> holes;
  for (const auto& loop : loops) {
    const bool outer = loop.size() >= 3 && CGAL::is_simple_2(loop.begin(), loop.end(), Kernel()) &&
                       CGAL::orientation_2(loop.begin(), loop.end(), Kernel()) == CGAL::COUNTERCLOCKWISE;
    if (outer) {
      faces.push_back({loop});
      outers.emplace_back(loop.begin(), loop.end());
    } else {
      holes.push_back(&loop);
    }
  }
  for (const auto* hole : holes) {
    std::optional<std::size_t> home;
    for (std::size_t f = 0; f < outers.size(); ++f) {
      auto side = CGAL::ON_BOUNDARY;
      for (const Point& p : *hole)
        if ((side = outers[f].bounded_side(p)) != CGAL::ON_BOUNDARY) break;
      if (side == CGAL::ON_BOUNDED_SIDE && (!home || std::abs(outers[f].area()) < std::abs(outers[*home].area())))
        home = f;
    }
    if (home) {
      faces[*home].push_back(*hole);
    } else if (problem) {
      *problem = "a loop is neither an outer bound nor inside one";
    }
  }
  return faces;
}

std::vector<std::vector<std::vector<Point>>> union_faces(const std::vector<Edge>& edges, std::string* problem) {
  std::vector<Edge> sorted = edges, boundary;
  std::sort(sorted.begin(), sorted.end());
  for (const Edge& e : edges)
    if (!std::binary_search(sorted.begin(), sorted.end(), Edge{e.second, e.first})) boundary.push_back(e);
  return faces_of(boundary_loops(boundary, problem), problem);
}

}  // namespace citymorph::solids
