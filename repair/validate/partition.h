// Validity of the partition between buildings (codes 3xx): overlaps, narrow gaps, T-joints, corner-only contacts,
// pinches beside a shared wall and duplicates, for every pair whose boxes come within the gap tolerance.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "core/report.h"

namespace citymorph::validate {

// How two valid footprints meet. Orientation does not matter (both are normalised inside).
struct PairContact {
  bool overlap = false;          // interiors share area
  bool duplicate = false;        // same vertices in the same cyclic order
  double shared_length = 0;      // boundary length they share (walls)
  std::size_t touch_points = 0;  // points where boundaries meet without sharing a segment (when they share none)
  std::vector<Point> pinches;    // when they share a wall: points where they also meet, off every shared segment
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

// The area two valid footprints share, exactly (then rounded once).
double intersection_area(const Footprint& a, const Footprint& b);

// The pair checks of earlier calls (how two footprints meet, and the area they share), reused for a pair whose
// footprints are the same, bit for bit: the repair checks the whole partition again after each round, and a
// round changes only the buildings around what was wrong. Holds the pairs of the last call only.
class PairChecks {
 public:
  struct Check {
    Footprint a, b;  // as they were checked
    PairContact contact;
    double shared_area = 0;  // computed when contact.overlap
  };
  // The check of a and b (ids as the model has them) when both are unchanged, else null.
  const Check* find(int id_a, const Footprint& a, int id_b, const Footprint& b, double gap_tolerance) const;
  // Replaces the stored checks by those of one call.
  void keep(std::map<std::pair<int, int>, Check> checks, double gap_tolerance);

 private:
  std::map<std::pair<int, int>, Check> checks_;
  double gap_tolerance_ = -1;
};

// Findings for every offending pair; `gap_tolerance` is T_gap. Two buildings closer than T_gap are a narrow
// gap only where one of their approaches runs through open air (repair/validate/open_air.h: a building filling the
// slot, a short wall of two neighbours between them, or a way through one of them to a far wall, is no gap).
// The pairs are checked on up to `threads` threads (0: one per core); the findings do not depend on them.
// With `checks`, the pairs it holds unchanged are not checked again, and it then holds this call's.
std::vector<Finding> validate_partition(const CityModel& model, double gap_tolerance, unsigned threads = 0,
                                        PairChecks* checks = nullptr);

}  // namespace citymorph::validate
