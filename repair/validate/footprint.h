// Validity of one footprint, bottom-up: ring checks (1xx) first, polygon checks (2xx) only when
// every ring is valid. OGC simple-feature rules, with exact predicates; repeated vertices are a warning. Stricter
// than OGC in one way, for solids: rings may not touch at a point (205), where the solid's walls would pinch.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/report.h"

namespace citymorph::validate {

struct Problem {
  Code code;
  std::optional<Point> location;
  std::optional<double> measured;
  std::string message;
};

// Removes consecutive duplicate vertices (and a closing copy of the first) from every ring;
// returns how many were removed.
std::size_t remove_repeated_vertices(Footprint& footprint);

// Every problem of the footprint; warnings (102) do not make it invalid.
std::vector<Problem> validate_footprint(const Footprint& footprint);

// Where two rings of a valid footprint touch at a point (rings a < b; 0 is the outer ring, i the hole i - 1).
struct RingTouch {
  std::size_t a, b;
  Point at;
};
std::vector<RingTouch> ring_touches(const Footprint& footprint);

// The first problem of one ring (repeated vertices ignored), or nullopt when it is valid.
std::optional<Problem> validate_ring(const Ring& ring);

// True when none of the problems is an error.
bool is_valid(const std::vector<Problem>& problems);

// A building's problem as a finding: the problem's code, location, measured value and message (or `message` when
// given), the building's id and sources, and the code's severity (or `severity`: a problem already fixed is a
// warning).
Finding problem_finding(const Building& b, const Problem& p, std::optional<Severity> severity = std::nullopt,
                        std::string message = {});

}  // namespace citymorph::validate
