#include "repair/validate/mesh_features.h"

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/box_pairs.h"
#include "core/segment_geometry.h"
#include "repair/validate/open_air.h"

namespace citymorph::validate {

MeshFeatures mesh_features(const CityModel& model, double cell) {
  MeshFeatures f;
  auto note = [cell](Feature& feature, double size, const Point& where) {
    if (size <= 0) return;
    if (feature.size == 0 || size < feature.size) feature.size = size, feature.where = where;
    feature.below += size < cell;
  };
  for (const Building& b : model.buildings) {
    auto ring = [&](const Ring& r) {
      for (auto e = r.edges_begin(); e != r.edges_end(); ++e)
        note(f.shortest_wall, std::sqrt(CGAL::to_double(e->squared_length())), CGAL::midpoint(e->source(), e->target()));
    };
    for_each_ring(b.footprint, ring);
  }
  // Pairs within reach of a cell: touching (a shared point) is a roof step when the heights differ, apart a gap
  // where the way between them runs through open air (repair/validate/open_air.h). Two buildings facing each other
  // across a third have no gap of air between them: what lies between it and each of the two is a gap of its own.
  const auto pairs = box_pairs(model.buildings, cell / 2);
  std::vector<std::vector<std::size_t>> near(model.buildings.size());
  for (auto [i, j] : pairs) near[i].push_back(j), near[j].push_back(i);
  for (auto [i, j] : pairs) {
    const Building &a = model.buildings[i], &b = model.buildings[j];
    double best = std::numeric_limits<double>::infinity();
    Point where(0, 0);
    auto edges = [](const Footprint& fp) {
      std::vector<Segment> out;
      for_each_ring(fp, [&](const Ring& r) { out.insert(out.end(), r.edges_begin(), r.edges_end()); });
      return out;
    };
    const std::vector<Segment> ea = edges(a.footprint), eb = edges(b.footprint);
    for (const Segment& s : ea) {
      const auto sb = s.bbox();
      for (const Segment& t : eb) {
        const auto tb = t.bbox();
        if (sb.xmin() - cell > tb.xmax() || tb.xmin() - cell > sb.xmax() || sb.ymin() - cell > tb.ymax() ||
            tb.ymin() - cell > sb.ymax())
          continue;
        const double d2 = CGAL::to_double(CGAL::squared_distance(s, t));
        if (d2 >= best) continue;
        if (d2 == 0) {
          best = 0, where = CGAL::midpoint(s.source(), t.source());
          continue;
        }
        const auto [p, q] = closest_points(s, t);
        if (open_air(model.buildings, near, i, j, Segment(p, q))) best = d2, where = CGAL::midpoint(p, q);
      }
    }
    if (best == 0)
      note(f.smallest_step, std::abs(a.top() - b.top()), where);
    else if (std::isfinite(best))
      note(f.narrowest_gap, std::sqrt(best), where);
  }
  return f;
}

}  // namespace citymorph::validate
