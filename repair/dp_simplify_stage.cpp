#include "repair/dp_simplify_stage.h"

#include "core/douglas_peucker.h"
#include "repair/validate/footprint.h"

namespace citymorph::repair {

using validate::is_valid;
using validate::validate_footprint;
using validate::validate_ring;

std::optional<Ring> simplify_ring(const Ring& ring, double tolerance) {
  const auto& v = ring.container();
  const std::size_t n = v.size();
  if (n < 4) return ring;
  // A closed ring is cut at its first vertex and the vertex farthest from it; each half is simplified.
  std::size_t far = 1;
  for (std::size_t k = 1; k < n; ++k)
    if (CGAL::squared_distance(v[0], v[k]) > CGAL::squared_distance(v[0], v[far])) far = k;
  std::vector<Point> first(v.begin(), v.begin() + static_cast<long>(far) + 1);
  std::vector<Point> second(v.begin() + static_cast<long>(far), v.end());
  second.push_back(v[0]);
  Ring out;
  for (std::size_t k : douglas_peucker(first, tolerance))
    if (k + 1 < first.size()) out.push_back(first[k]);
  for (std::size_t k : douglas_peucker(second, tolerance))
    if (k + 1 < second.size()) out.push_back(second[k]);
  if (out.size() < 3 || validate_ring(out)) return std::nullopt;
  if (out.orientation() != ring.orientation()) return std::nullopt;
  return out;
}

void DpStage::run(CityModel& model, Report&, StageRecord& record) {
  std::size_t simplified = 0, kept = 0;
  for (Building& b : model.buildings) {
    auto outer = simplify_ring(b.footprint.outer_boundary(), tolerance_);
    if (!outer) {
      ++kept;
      continue;
    }
    Footprint f(*outer);
    bool ok = true;
    for (const Ring& h : b.footprint.holes()) {
      auto hole = simplify_ring(h, tolerance_);
      ok = ok && hole.has_value();
      if (hole) f.add_hole(*hole);
    }
    if (!ok || !is_valid(validate_footprint(f))) {
      ++kept;
      continue;
    }
    b.footprint = std::move(f);
    ++simplified;
  }
  record.counts["simplified"] = static_cast<double>(simplified);
  record.counts["left_as_they_were"] = static_cast<double>(kept);  // simplifying would have made them invalid
}

}  // namespace citymorph::repair
