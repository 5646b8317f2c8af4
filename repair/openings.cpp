#include "repair/openings.h"

#include <algorithm>

#include "core/box_pairs.h"
#include "core/geometry_stats.h"
#include "core/pieces.h"
#include "repair/grid_round.h"
#include "repair/polygon_ops.h"
#include "repair/t_joints.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"

namespace citymorph::repair {

using validate::PairContact;
using validate::is_valid;
using validate::kSliverArea;
using validate::pair_contact;
using validate::validate_footprint;

namespace {

constexpr double kCutMargin = 2 * kGrid;  // metres: what rounding both sides to the grid can take off a gap

// How each kind of opening is told in the report and counted.
struct OpeningKind {
  const char* contact;  // the message's start, before the higher building's id
  const char* done;     // what the cut did to it
  const char* cut;      // what was cut, before the lower building's id
  const char* rule;     // the fate rule of a building cut away entirely
  std::size_t RepairCounts::*count;
};

OpeningKind kind_of(Code code) {
  constexpr const char* kNear = ": what lies within T_gap of it cut from building ";
  switch (code) {
    case Code::partition_corner_contact:
      return {"corner-only contact with building ", " opened", kNear, "corner-contact", &RepairCounts::corner_contacts};
    case Code::partition_pinch:
      return {"point contact beside the shared wall with building ", " opened", kNear, "pinch", &RepairCounts::pinches};
    case Code::partition_overlap:
      return {"overlap with building ", " resolved", ": what lies inside it cut from building ", "overlap",
              &RepairCounts::overlaps};
    default:
      return {"gap narrower than T_gap to building ", " widened", kNear, "narrow-gap", &RepairCounts::gaps_widened};
  }
}

// `lower` without what lies within `tol` (and the grid's rounding) of the part of `higher` inside `reach`.
std::vector<Footprint> cut_near(const Footprint& lower, const Footprint& higher, const Footprint& reach, double tol) {
  std::vector<Footprint> pieces{lower};
  for (const Footprint& near : intersect(higher, reach)) {
    const Footprint cutter = grow(near, tol + kCutMargin);
    std::vector<Footprint> left;
    for (const Footprint& piece : pieces)
      for (Footprint& f : subtract(piece, cutter)) left.push_back(std::move(f));
    pieces = std::move(left);
  }
  return pieces;
}

// What is left of `lower` once the opening is made: for an overlap, `lower` without `higher`; else without what
// lies within `tol` of `higher`. Two buildings that share no wall are opened wherever they come that close (a gap
// or a corner contact found at one place may run on along the walls); beside a shared wall only near the contact,
// `where`, so that the wall stays. Where the wall does not stay (a short wall the cut took, an overlap that leaves
// the two touching at points or barely), they are opened as a pair apart.
std::vector<Footprint> opened(const Footprint& lower, const Footprint& higher, const Point& where, Code code,
                              bool share_a_wall, double tol) {
  const Footprint all_along = box_around(lower.outer_boundary().bbox(), 2 * (tol + kCutMargin));
  if (!share_a_wall && code != Code::partition_overlap) return cut_near(lower, higher, all_along, tol);
  std::vector<Footprint> pieces = code == Code::partition_overlap
                                      ? subtract(lower, higher)
                                      : cut_near(lower, higher, square_around(where, 3 * tol), tol);
  auto keeps_the_wall = [&](const Footprint& f) { return pair_contact(f, higher, 0).shared_length > kNearVertex; };
  if (std::none_of(pieces.begin(), pieces.end(), keeps_the_wall)) return cut_near(lower, higher, all_along, tol);
  return pieces;
}

// An opening planned before the cuts, checked again on the footprints as earlier cuts left them: false when there
// is nothing left to open, else `code` and `where` say what to open. A pinch is a point contact beside a shared wall
// (the validator has let a sliver's overlap below kSliverArea pass).
bool recheck_opening(const Footprint& a, const Footprint& b, const PairContact& c, double tol, Code& code,
                     Point& where) {
  if (code == Code::partition_corner_contact || code == Code::partition_pinch) {
    if (c.shared_length == 0 && c.touch_points > 0 && !c.overlap) {
      code = Code::partition_corner_contact, where = *c.where;
    } else if (!c.pinches.empty()) {
      code = Code::partition_pinch, where = c.pinches.front();
    } else {
      return false;
    }
  } else if (code == Code::partition_overlap && !c.overlap) {
    // A cut took the overlap away: what it left, a contact at points or a gap, is opened as such.
    if (c.shared_length > 0) return false;
    if (c.touch_points > 0) code = Code::partition_corner_contact;
    else if (pair_contact(a, b, tol).distance < tol) code = Code::partition_narrow_gap;
    else return false;
  }
  return true;
}

// The fates of a lower building the cut left nothing of: merged into the higher one when it lay all inside it
// (`inside`: an overlap), else suppressed by the opening's rule with the area lost. `message` gets the reason.
void record_nothing_left(Report& report, const Building& lower, Building& higher, bool inside, const std::string& rule,
                         double lost, double tol, std::string& message) {
  message += "; nothing of building " + std::to_string(lower.id) + " is left";
  if (inside) message += ", it is merged into building " + std::to_string(higher.id);
  for (const SourceRef& s : lower.sources) {
    PartFate& f = report.fate(s);
    f.rule = rule;
    f.reason = message;
    if (inside) {
      f.kind = FateKind::merged;
      f.building = higher.id;
      if (std::none_of(higher.sources.begin(), higher.sources.end(),
                       [&](const SourceRef& r) { return r.feature == s.feature && r.part == s.part; }))
        higher.sources.push_back(s);
    } else {
      f.kind = FateKind::suppressed;
      f.building = std::nullopt;
      f.value = lost;
      f.threshold = tol;
    }
  }
}

}  // namespace

std::set<int> open_between(CityModel& model, Report& report, const std::vector<Opening>& openings, double tol,
                           int& next_id, RepairCounts& n) {
  std::vector<Building>& bs = model.buildings;
  std::vector<char> gone(bs.size(), 0);
  std::vector<Building> extra;  // pieces cut off, appended at the end
  std::vector<char> cut(bs.size(), 0);
  // Pairs apart first (gaps, corner contacts), then pinches, overlaps last: a cut can take away a wall, or an
  // overlap, that another pair's opening would rely on, and that opening then sees what the cut left.
  auto rank = [](Code c) { return c == Code::partition_overlap ? 2 : c == Code::partition_pinch ? 1 : 0; };
  std::vector<Opening> ordered = openings;
  std::stable_sort(ordered.begin(), ordered.end(),
                   [&](const Opening& a, const Opening& b) { return rank(a.code) < rank(b.code); });
  for (auto [i, j, where, code] : ordered) {
    if (gone[i] || gone[j] || bs[i].footprint.outer_boundary().is_empty() || bs[j].footprint.outer_boundary().is_empty())
      continue;
    const PairContact c = pair_contact(bs[i].footprint, bs[j].footprint, 0);
    if (!recheck_opening(bs[i].footprint, bs[j].footprint, c, tol, code, where)) continue;
    const bool i_lower = bs[i].height < bs[j].height || (bs[i].height == bs[j].height && bs[i].id > bs[j].id);
    const std::size_t lo = i_lower ? i : j, hi = i_lower ? j : i;
    Building &lower = bs[lo], &higher = bs[hi];
    std::vector<Footprint> pieces = opened(lower.footprint, higher.footprint, where, code, c.shared_length > 0, tol);
    std::erase_if(pieces, [](const Footprint& f) { return !is_valid(validate_footprint(f)); });
    double lost = footprint_area(lower.footprint);
    for (const Footprint& f : pieces) lost -= footprint_area(f);
    const OpeningKind kind = kind_of(code);
    std::string message = kind.contact + std::to_string(higher.id) + kind.done + kind.cut + std::to_string(lower.id);
    ++(n.*kind.count);
    cut[lo] = 1;
    if (pieces.empty()) {
      gone[lo] = 1;
      ++n.absorbed;
      record_nothing_left(report, lower, higher, code == Code::partition_overlap, kind.rule, lost, tol, message);
    } else {
      keep_largest_piece(lower, std::move(pieces), next_id, extra);
    }
    Finding& w = report.add(code, message);
    w.severity = Severity::warning;
    w.sources = lower.source_ids();
    for (const std::string& s : higher.source_ids()) w.sources.push_back(s);
    w.buildings = {lower.id, higher.id};
    w.location = where;
    w.measured = lost;
  }
  std::set<int> changed;
  std::vector<Building> kept;
  for (std::size_t i = 0; i < bs.size(); ++i) {
    if (cut[i]) changed.insert(bs[i].id);
    if (!gone[i]) kept.push_back(std::move(bs[i]));
  }
  for (Building& e : extra) {
    changed.insert(e.id);
    kept.push_back(std::move(e));
  }
  bs = std::move(kept);
  return changed;
}

std::set<int> open_point_contacts(CityModel& model, Report& report, double tol, int& next_id, RepairCounts& n) {
  std::vector<Opening> openings;
  for (auto [i, j] : box_pairs(model.buildings, 1e-6))
    openings.push_back({i, j, Point(0, 0), Code::partition_corner_contact});  // or a pinch: checked when its turn comes
  return open_between(model, report, openings, tol, next_id, n);
}

}  // namespace citymorph::repair
