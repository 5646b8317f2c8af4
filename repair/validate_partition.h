// Validity of the partition between buildings (codes 3xx): overlaps, narrow gaps, T-joints,
// corner-only contacts and duplicates, for every pair whose boxes come within the gap tolerance.
#pragma once

#include <optional>
#include <set>
#include <vector>

#include "core/report.h"

namespace citymorph::repair {

// How two valid footprints meet. Orientation does not matter (both are normalised inside).
struct PairContact {
  bool overlap = false;          // interiors share area
  bool duplicate = false;        // same vertices in the same cyclic order
  double shared_length = 0;      // boundary length they share (walls)
  std::size_t touch_points = 0;  // points where boundaries meet without sharing a segment
  std::optional<Point> where;    // a point of the contact (overlap, touch or nearest approach)
  double distance = 0;           // boundary distance when they do not meet
  // When they do not touch: from each vertex of one, the shortest segment to each edge of the other, where it is
  // shorter than near_distance and the two edges do not meet (the ways across the space between them).
  std::vector<Segment> approaches;
  std::vector<Point> t_joints;   // vertices of one lying inside an edge of the other
};

inline constexpr double kOnEdge = 1e-3;  // metres: a vertex this close to an edge is on it
// m2: two buildings whose interiors share less than this do not overlap: the sliver a vertex inserted into a
// wall leaves when it is off the wall's line by rounding (a 1 m wall moved by a nanometre; at 1 cm, 0.1 um, the
// length tolerance of OpenCASCADE).
inline constexpr double kSliverArea = 1e-9;

PairContact pair_contact(const Footprint& a, const Footprint& b, double near_distance);

// Findings for every offending pair; `gap_tolerance` is T_gap. Two buildings closer than T_gap are a narrow
// gap only where the space between them is empty: where the midpoint of one of their approaches is covered by
// no other building (a building filling the slot, or a short wall of two neighbours between them, is no gap).
std::vector<Finding> validate_partition(const CityModel& model, double gap_tolerance);

}  // namespace citymorph::repair
