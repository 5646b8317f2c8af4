// The planar partition: all footprints of a group of touching buildings noded together in one exact
// Arrangement_2, every face given to one building (an overlap to the tallest, ties to the lowest id),
// and each building rebuilt from its faces. Shared walls then have the same vertices on both sides
// (no T-joints) and no two buildings overlap, by construction.
#pragma once

#include <set>

#include "core/report.h"

namespace citymorph::repair {

struct PartitionCounts {
  std::size_t groups = 0;          // groups of buildings whose boxes touch, noded together
  std::size_t overlaps = 0;        // overlapping pairs resolved
  double overlap_area = 0;         // m² given to the taller building
  std::size_t split = 0;           // extra buildings from a footprint cut in pieces
  std::size_t absorbed = 0;        // buildings left with no face of their own
};

// `only`, when given, limits the work to the groups holding one of these building ids.
PartitionCounts build_partition(CityModel& model, Report& report, const std::set<int>* only = nullptr);

}  // namespace citymorph::repair
