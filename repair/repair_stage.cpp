#include "repair/repair_stage.h"

#include <algorithm>
#include <map>
#include <set>

#include "core/box_pairs.h"
#include "core/fault_injection.h"
#include "core/geometry_stats.h"
#include "core/parallel.h"
#include "core/pieces.h"
#include "core/stage_counts.h"
#include "repair/grid_round.h"
#include "repair/openings.h"
#include "repair/partition.h"
#include "repair/polygon_ops.h"
#include "repair/ring_set.h"
#include "repair/snap.h"
#include "repair/t_joints.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"

namespace citymorph::repair {

using validate::PairChecks;
using validate::Problem;
using validate::is_valid;
using validate::problem_finding;
using validate::remove_repeated_vertices;
using validate::validate_footprint;
using validate::validate_partition;

namespace {

// A safety net: on the shared datasets the first opening leaves nothing (--simplify none on all six; nyc-osm and
// boston with --simplify dp and with clustering off).
constexpr std::size_t kOpeningRounds = 3;

// Records a building's problem, already dealt with, as a warning: "<cause> (<problem>); <remedy>".
void warn_fixed(Report& report, const Building& b, const Problem& problem, const std::string& cause,
                const std::string& remedy) {
  report.findings.push_back(problem_finding(b, problem, Severity::warning, cause + " (" + problem.message + "); " + remedy));
}

// Makes every building valid again after its vertices moved: even-odd repair, split pieces become buildings.
void revalidate(std::vector<Building>& buildings, Report& report, int& next_id, unsigned threads, RepairCounts& n) {
  // Each building's problems on up to `threads` threads, then the invalid ones repaired in order.
  std::vector<std::vector<Problem>> found(buildings.size());
  parallel_for_or_throw(buildings.size(), threads, [&](std::size_t k) {
    remove_repeated_vertices(buildings[k].footprint);
    found[k] = validate_footprint(buildings[k].footprint);
  });
  std::vector<Building> extra;
  for (std::size_t k = 0; k < buildings.size(); ++k) {
    Building& b = buildings[k];
    const std::vector<Problem>& problems = found[k];
    if (is_valid(problems)) continue;
    std::vector<Footprint> pieces = repair_for_solids(b.footprint);
    std::erase_if(pieces, [](const Footprint& f) { return !is_valid(validate_footprint(f)); });
    ++n.repaired;
    warn_fixed(report, b, problems.front(), "noding and rounding made the footprint invalid", "repaired by the even-odd rule");
    if (pieces.empty()) {
      b.footprint = Footprint();  // collapsed: dropped by the caller
      continue;
    }
    keep_largest_piece(b, std::move(pieces), next_id, extra);
  }
  for (Building& e : extra) buildings.push_back(std::move(e));
}

// The source parts that one of `buildings` holds, other than the building with id `except`.
HeldParts held_parts(const std::vector<Building>& buildings, int except) {
  HeldParts held;
  for (const Building& b : buildings)
    if (b.id != except && !b.footprint.outer_boundary().is_empty()) held.add(b);
  return held;
}

// Buildings snapping collapsed are dropped: their source parts are rejected, unless another piece of them lives on.
void drop_collapsed(CityModel& model, Report& report) {
  std::erase_if(model.buildings, [&](const Building& b) {
    if (!b.footprint.outer_boundary().is_empty()) return false;
    const std::vector<SourceRef> lost = held_parts(model.buildings, b.id).not_held(b.sources);
    Finding f{Code::ring_too_few_points, Severity::error, {}, b.source_ids(), {b.id}, std::nullopt, std::nullopt,
              std::nullopt, "nothing is left of building " + std::to_string(b.id) + " after snapping"};
    if (lost.empty()) {  // a piece split off a building that is still there
      f.severity = Severity::warning;
      f.message += "; it was a piece of a footprint that other buildings still hold";
      report.findings.push_back(std::move(f));
    } else {
      report.reject_parts(lost, f);
    }
    return true;
  });
}

// Rounds every building to the output grid; a ring rounding makes touch itself is repaired by the even-odd rule,
// a building it collapses is dropped with a finding.
void round_and_repair(CityModel& model, Report& report, int& next_id, unsigned threads, RepairCounts& n) {
  const GridCounts g = round_to_grid(model.buildings, threads);
  n.grid_inserted += g.vertices_inserted;
  revalidate(model.buildings, report, next_id, threads, n);
  drop_collapsed(model, report);
}

// For each building: whether `ids` names it or its box comes within `reach` of the box of one that `ids` names.
std::vector<char> within_reach(const std::vector<Building>& buildings, const std::set<int>& ids, double reach) {
  std::vector<CGAL::Bbox_2> around;
  for (const Building& b : buildings)
    if (ids.count(b.id)) {
      const CGAL::Bbox_2 box = b.footprint.outer_boundary().bbox();
      around.emplace_back(box.xmin() - reach, box.ymin() - reach, box.xmax() + reach, box.ymax() + reach);
    }
  std::vector<char> near(buildings.size(), 0);
  for (std::size_t k = 0; k < buildings.size(); ++k) {
    const CGAL::Bbox_2 box = buildings[k].footprint.outer_boundary().bbox();
    near[k] = ids.count(buildings[k].id) > 0 ||
              std::any_of(around.begin(), around.end(), [&](const CGAL::Bbox_2& a) { return CGAL::do_overlap(a, box); });
  }
  return near;
}

// round_and_repair of the buildings `changed` names and of those within `reach` of them: the others are on the grid
// already and far from anything new, so rounding the whole model would leave them as they are. The rounded
// buildings keep their places in the model; pieces split off are appended.
void round_near(CityModel& model, Report& report, const std::set<int>& changed, double reach, int& next_id,
                unsigned threads, RepairCounts& n) {
  const std::vector<char> in_reach = within_reach(model.buildings, changed, reach);
  std::vector<std::size_t> near;
  std::vector<Building> part;
  for (std::size_t k = 0; k < model.buildings.size(); ++k)
    if (in_reach[k]) {
      near.push_back(k);
      part.push_back(std::move(model.buildings[k]));
    }
  n.grid_inserted += round_to_grid(part, threads).vertices_inserted;
  revalidate(part, report, next_id, threads, n);
  for (std::size_t m = 0; m < near.size(); ++m) model.buildings[near[m]] = std::move(part[m]);
  for (std::size_t m = near.size(); m < part.size(); ++m) model.buildings.push_back(std::move(part[m]));
  drop_collapsed(model, report);
}

// Buildings that snapping made invalid go back to their shape before it.
void revert_invalid(std::vector<Building>& buildings, const std::vector<Footprint>& before, Report& report,
                    RepairCounts& n) {
  for (std::size_t i = 0; i < buildings.size(); ++i) {
    Building& b = buildings[i];
    remove_repeated_vertices(b.footprint);
    const std::vector<Problem> problems = validate_footprint(b.footprint);
    if (is_valid(problems)) continue;
    b.footprint = before[i];
    ++n.reverted;
    warn_fixed(report, b, problems.front(), "snapping would make it invalid", "its shape before snapping is kept");
  }
}

}  // namespace

RepairCounts repair_buildings(CityModel& model, Report& report, double tolerance) {
  RepairCounts n;
  int next_id = next_building_id(model.buildings);
  std::vector<Footprint> before;
  for (const Building& b : model.buildings) before.push_back(b.footprint);

  // The paper's steps: vertex-to-vertex, then vertex-to-edge snapping.
  Rings r = unpack(model.buildings);
  snap_vertices(r, tolerance, n);
  snap_to_edges(r, tolerance, n);
  pack(r, model.buildings);
  revert_invalid(model.buildings, before, report, n);
  // Noding in one arrangement: T-joints get their vertex on both sides, overlaps go to the taller building.
  PartitionCounts p = build_partition(model, report);
  auto add = [&](const PartitionCounts& again) {
    p.overlaps += again.overlaps, p.split += again.split, p.absorbed += again.absorbed;
  };
  // Near T-joints left by refused snaps, rounding and cuts: insert the vertex, node those groups again.
  auto node_near_t_joints = [&] {
    for (int round = 0; round < 2; ++round) {
      const std::set<int> changed = insert_near_t_joints(model.buildings, n);
      if (changed.empty()) break;
      add(build_partition(model, report, &changed));
    }
  };
  // Vertices left a millimetre or two apart by the noding become one.
  auto settle = [&] {
    node_near_t_joints();
    merge_near_vertices(model.buildings, kNearVertex, n);
  };
  // Contacts are judged on a settled partition: a wall two buildings share, whose vertices the snapping or two
  // cuts that end on it left off the wall and off each other's by rounding, is made one first, or the two would
  // touch at a point only and the lower one lose a strip along the whole wall.
  settle();
  for (int round = 0; round < 2 && !open_point_contacts(model, report, tolerance, next_id, n).empty(); ++round) {
    add(build_partition(model, report));
    settle();
  }
  n.overlaps += p.overlaps;
  n.absorbed += p.absorbed;
  n.split = p.split;
  // Rounding to the output grid then puts every vertex near a wall into that wall.
  round_and_repair(model, report, next_id, 1, n);  // one thread: groups are repaired at once
  return n;
}

namespace {

// Ids of the buildings in an error: invalid ones and both sides of every partition error.
// The partition's errors, found on the way, go to `errors`.
// `checks` keeps the pairs' checks from one call to the next.
std::set<int> buildings_in_error(const CityModel& model, double tolerance, unsigned threads, PairChecks& checks,
                                 std::vector<Finding>& errors) {
  errors.clear();
  std::vector<char> invalid(model.buildings.size(), 0);
  parallel_for_or_throw(model.buildings.size(), threads,
                        [&](std::size_t k) { invalid[k] = !is_valid(validate_footprint(model.buildings[k].footprint)); });
  std::set<int> ids;
  for (std::size_t k = 0; k < model.buildings.size(); ++k)
    if (invalid[k]) ids.insert(model.buildings[k].id);
  for (Finding& f : validate_partition(model, tolerance, threads, &checks))
    if (f.severity == Severity::error) {
      ids.insert(f.buildings.begin(), f.buildings.end());
      errors.push_back(std::move(f));
    }
  return ids;
}

void add_counts(RepairCounts& total, const RepairCounts& n) {
  total.vertex_clusters += n.vertex_clusters, total.vertices_moved += n.vertices_moved;
  total.edge_snaps += n.edge_snaps, total.t_joints += n.t_joints, total.refused += n.refused;
  total.reverted += n.reverted, total.split += n.split, total.overlaps += n.overlaps;
  total.corner_contacts += n.corner_contacts, total.pinches += n.pinches, total.gaps_widened += n.gaps_widened;
  total.repaired += n.repaired, total.absorbed += n.absorbed;
  total.micro_merged += n.micro_merged, total.grid_inserted += n.grid_inserted;
}

// A group whose repair failed (the buildings `members` of `part`) is rejected with the reason, but for the source
// parts another building also holds.
void reject_group(const std::vector<std::size_t>& members, const std::vector<Building>& part, const std::string& reason,
                  Report& report) {
  std::set<int> own;
  std::vector<int> ids;
  for (std::size_t k : members) own.insert(part[k].id), ids.push_back(part[k].id);
  HeldParts held;
  for (const Building& b : part)
    if (!own.count(b.id)) held.add(b);
  std::vector<SourceRef> refs;
  std::vector<std::string> sources;
  for (std::size_t k : members)
    for (const SourceRef& s : part[k].sources) {
      sources.push_back(s.feature);
      refs.push_back(s);
    }
  std::string list;
  for (int id : ids) list += (list.empty() ? "" : ", ") + std::to_string(id);
  report.reject_parts_not_held(
      refs, held,
      Finding{Code::repair_fallback, Severity::error, {}, sources, ids, std::nullopt, std::nullopt, std::nullopt,
              (ids.size() == 1 ? "building " + list
                               : "a group of " + std::to_string(ids.size()) + " touching buildings (" + list + ")") +
                  " could not be repaired (" + reason + "): rejected"});
}

// One group's repair, on its own copy of the group's buildings and of their sources' records.
struct GroupRepair {
  CityModel model;
  Report report;
  RepairCounts counts;
  std::string failure;  // why the repair failed; empty when it did not
};

// Repairs every group of `part` (indices into its buildings), up to `threads` at once (0: one per core); each
// result lands in its own slot.
std::vector<GroupRepair> repair_groups(const CityModel& part, const std::vector<std::vector<std::size_t>>& groups,
                                       const Report& report, double tolerance, unsigned threads) {
  std::vector<GroupRepair> out(groups.size());
  parallel_for(groups.size(), threads, [&](std::size_t g) {
    GroupRepair& r = out[g];
    r.model.frame = part.frame;
    std::vector<int> ids;
    for (std::size_t k : groups[g]) {
      const Building& b = part.buildings[k];
      r.model.buildings.push_back(b);
      ids.push_back(b.id);
      for (const SourceRef& s : b.sources)
        if (!r.report.has_source(s.feature)) {
          const SourceRecord& from = report.source(s.feature);
          r.report.add_source(from.id, from.file, from.fid).parts = from.parts;
        }
    }
    try {
      fault_injection::check(fault_injection::Site::repair_group, ids);
      r.counts = repair_buildings(r.model, r.report, tolerance);
    } catch (const std::exception& e) {
      r.failure = e.what();
    } catch (...) {
      r.failure = "unknown error";
    }
  });
  return out;
}

// Rejects what is still wrong after the repair: each invalid building, and of each pair in a partition error the
// lower (then the smaller) one. Returns how many buildings went.
std::size_t reject_unmended(CityModel& model, Report& report, const std::set<int>& wrong,
                            const std::vector<Finding>& errors) {
  std::map<int, std::size_t> index;
  for (std::size_t k = 0; k < model.buildings.size(); ++k) index[model.buildings[k].id] = k;
  std::map<std::size_t, std::string> reject;  // building index -> the problem
  std::set<int> in_pairs;
  for (const Finding& f : errors) {
    if (f.buildings.size() != 2 || !index.count(f.buildings[0]) || !index.count(f.buildings[1])) continue;
    const Building &a = model.buildings[index[f.buildings[0]]], &b = model.buildings[index[f.buildings[1]]];
    const bool a_lower = a.height < b.height || (a.height == b.height && footprint_area(a.footprint) < footprint_area(b.footprint));
    reject.emplace(index[(a_lower ? a : b).id], f.message);
    in_pairs.insert(a.id), in_pairs.insert(b.id);
  }
  for (int id : wrong)
    if (!in_pairs.count(id) && index.count(id)) reject.emplace(index[id], "the footprint is invalid");
  std::vector<bool> gone(model.buildings.size(), false);
  for (const auto& entry : reject) gone[entry.first] = true;
  HeldParts held;  // by the buildings that stay
  for (std::size_t k = 0; k < model.buildings.size(); ++k)
    if (!gone[k]) held.add(model.buildings[k]);
  for (const auto& [k, problem] : reject) {
    const Building& b = model.buildings[k];
    report.reject_parts_not_held(
        b.sources, held,
        Finding{Code::repair_fallback, Severity::error, {}, b.source_ids(), {b.id}, std::nullopt, std::nullopt,
                std::nullopt,
                "building " + std::to_string(b.id) + " could not be repaired (the repair could not mend it: " +
                    problem + "): rejected"});
  }
  std::vector<Building> kept;
  for (std::size_t k = 0; k < model.buildings.size(); ++k)
    if (!gone[k]) kept.push_back(std::move(model.buildings[k]));
  model.buildings = std::move(kept);
  return reject.size();
}

// One repair of the buildings in `wrong` and their neighbours within reach; the others are left as they are.
RepairCounts repair_around(CityModel& model, Report& report, const std::set<int>& wrong, double tolerance,
                           unsigned threads, std::size_t& repaired) {
  const std::vector<char> near = within_reach(model.buildings, wrong, tolerance);
  CityModel part;
  part.frame = model.frame;
  std::vector<Building> rest;
  for (std::size_t k = 0; k < model.buildings.size(); ++k)
    (near[k] ? part.buildings : rest).push_back(std::move(model.buildings[k]));
  repaired += part.buildings.size();
  // Each group of buildings within reach of each other is repaired on its own, groups in parallel: one that fails
  // is rejected, the others go on. Pieces split off in a group may have taken ids of other buildings: they get
  // fresh ones, group by group in order, so the result does not depend on the threads.
  const std::vector<std::vector<std::size_t>> groups = box_groups(part.buildings, tolerance);
  std::vector<GroupRepair> done = repair_groups(part, groups, report, tolerance, threads);
  std::set<int> taken;
  for (const Building& b : rest) taken.insert(b.id);
  for (const Building& b : part.buildings) taken.insert(b.id);
  int next_id = std::max(next_building_id(rest), next_building_id(part.buildings));
  model.buildings = std::move(rest);
  RepairCounts n;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    GroupRepair& r = done[g];
    if (!r.failure.empty()) {
      reject_group(groups[g], part.buildings, r.failure, report);
      continue;
    }
    for (const SourceRecord& s : r.report.sources()) report.source(s.id).parts = s.parts;
    for (Finding& f : r.report.findings) report.findings.push_back(std::move(f));
    add_counts(n, r.counts);
    std::set<int> own;
    for (std::size_t k : groups[g]) own.insert(part.buildings[k].id);
    for (Building& b : r.model.buildings) {
      if (!own.count(b.id) && taken.count(b.id)) b.id = next_id++;
      taken.insert(b.id);
      model.buildings.push_back(std::move(b));
    }
  }
  std::stable_sort(model.buildings.begin(), model.buildings.end(),
                   [](const Building& a, const Building& b) { return a.id < b.id; });
  return n;
}

// The repair splits, renumbers and absorbs buildings: each kept or merged source part is pointed at the largest
// building that holds it.
void relink_fates(const CityModel& model, Report& report) {
  std::map<std::pair<std::string, int>, std::pair<double, int>> holder;  // part -> (area, building id)
  for (const Building& b : model.buildings) {
    const double area = footprint_area(b.footprint);
    for (const SourceRef& s : b.sources) {
      auto [it, fresh] = holder.try_emplace({s.feature, s.part}, area, b.id);
      if (!fresh && area > it->second.first) it->second = {area, b.id};
    }
  }
  for (const auto& [part, by] : holder) {
    PartFate& f = report.fate(SourceRef{part.first, part.second});
    if (f.kind == FateKind::kept || f.kind == FateKind::merged) f.building = by.second;
  }
}

}  // namespace

void RepairStage::run(CityModel& model, Report& report, StageRecord& record) {
  // One pass. The whole model goes on the output grid (iterated snap rounding); then the buildings in an error and
  // their neighbours within reach are repaired once (the paper's snapping, noding, openings): snapping moves
  // vertices that are close but already right (a wall's vertices 1 m apart), so the others stay as they are. What
  // that leaves (a gap the snapping could not close, a contact or overlap it made) is opened in one planned step,
  // every pair at once by a cut and no snapping, and what it cut rounded again with its neighbours.
  RepairCounts n;
  int next_id = next_building_id(model.buildings);
  round_and_repair(model, report, next_id, threads_, n);
  std::vector<Finding> errors;  // of the partition, as the last check found them
  PairChecks& checks = *checks_;
  std::set<int> wrong = buildings_in_error(model, tolerance_, threads_, checks, errors);
  n.buildings_in_error = wrong.size();
  if (!wrong.empty()) {
    add_counts(n, repair_around(model, report, wrong, tolerance_, threads_, n.buildings_repaired));
    wrong = buildings_in_error(model, tolerance_, threads_, checks, errors);
  }
  n.left_by_snapping = wrong.size();
  for (; n.opening_rounds < kOpeningRounds && !wrong.empty(); ++n.opening_rounds) {
    next_id = next_building_id(model.buildings);  // the repair has made new buildings
    std::map<int, std::size_t> index;
    for (std::size_t k = 0; k < model.buildings.size(); ++k) index[model.buildings[k].id] = k;
    std::vector<Opening> openings;
    for (const Finding& f : errors)
      if (f.buildings.size() == 2 && f.location &&
          (f.code == Code::partition_overlap || f.code == Code::partition_narrow_gap ||
           f.code == Code::partition_corner_contact || f.code == Code::partition_pinch))
        openings.push_back({index.at(f.buildings[0]), index.at(f.buildings[1]), *f.location, f.code});
    const std::set<int> cut = open_between(model, report, openings, tolerance_, next_id, n);
    if (cut.empty()) break;
    round_near(model, report, cut, tolerance_, next_id, threads_, n);
    wrong = buildings_in_error(model, tolerance_, threads_, checks, errors);
  }
  // The last resort: what the pass could not mend is rejected (an invalid building; of a pair, the lower one), so
  // that the result validates clean.
  for (int pass = 0; pass < 4 && !wrong.empty(); ++pass) {
    n.rejected_unmended += reject_unmended(model, report, wrong, errors);
    wrong = buildings_in_error(model, tolerance_, threads_, checks, errors);
  }
  relink_fates(model, report);
  record_counts(record, n);
}

}  // namespace citymorph::repair
