// Opening a contact between two buildings: a corner-only contact (non-manifold in 3D), a point contact beside a
// shared wall, or a gap narrower than T_gap, by cutting from the lower building what lies within T_gap of the
// higher one (the higher one's Minkowski sum with a 16-gon); an overlap by cutting the higher one out of the lower.
// Each cut is a warning finding.
#pragma once

#include <set>
#include <vector>

#include "core/report.h"
#include "repair/repair_counts.h"

namespace citymorph::repair {

// A contact to open between buildings i and j near `where`: a corner-only contact, a pinch, a gap narrower than
// T_gap, or an overlap.
struct Opening {
  std::size_t i, j;
  Point where;
  Code code;
};

// Each opening cuts out of the lower building (ties: the higher id) everything within `tol` (and the grid's
// rounding) of the higher building: all along the two when they share no wall, else near the contact. An overlap
// cuts the higher building out of the lower one. Returns the ids of the buildings cut (those cut away entirely
// among them) and of the pieces cut off them: empty when nothing was cut.
std::set<int> open_between(CityModel& model, Report& report, const std::vector<Opening>& openings, double tol,
                           int& next_id, RepairCounts& n);

// Opens every corner-only contact of the model, and every point contact beside a shared wall (a pinch). Returns
// what open_between returns.
std::set<int> open_point_contacts(CityModel& model, Report& report, double tol, int& next_id, RepairCounts& n);

}  // namespace citymorph::repair
