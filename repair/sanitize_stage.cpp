#include "repair/sanitize_stage.h"

#include <algorithm>
#include <map>

#include "core/pieces.h"
#include "core/stage_counts.h"
#include "repair/polygon_ops.h"
#include "repair/validate/footprint.h"
#include "repair/validate/partition.h"

namespace citymorph::repair {

using validate::Problem;
using validate::is_valid;
using validate::pair_contact;
using validate::problem_finding;
using validate::remove_repeated_vertices;
using validate::validate_footprint;

namespace {

// Merges exact duplicates into the first of them, which takes the greater height.
std::size_t merge_duplicates(CityModel& model, Report& report) {
  // Buildings with the same sorted vertex list are candidates; pair_contact decides.
  std::map<std::vector<std::pair<double, double>>, std::vector<std::size_t>> by_vertices;
  for (std::size_t i = 0; i < model.buildings.size(); ++i) {
    std::vector<std::pair<double, double>> key;
    for (const Point& p : model.buildings[i].footprint.outer_boundary()) key.emplace_back(p.x(), p.y());
    std::sort(key.begin(), key.end());
    by_vertices[key].push_back(i);
  }
  std::vector<bool> gone(model.buildings.size(), false);
  std::size_t merged = 0;
  for (auto& [key, group] : by_vertices) {
    if (group.size() < 2) continue;
    std::sort(group.begin(), group.end());
    for (std::size_t k = 1; k < group.size(); ++k) {
      Building& keep = model.buildings[group[0]];
      Building& dup = model.buildings[group[k]];
      if (!pair_contact(keep.footprint, dup.footprint, 0).duplicate) continue;
      keep.height = std::max(keep.height, dup.height);
      for (const SourceRef& s : dup.sources) {
        PartFate& f = report.fate(s);
        f.kind = FateKind::merged;
        f.building = keep.id;
        f.rule = "duplicate";
        f.reason = "exact duplicate of building " + std::to_string(keep.id) + ", merged into it";
        keep.sources.push_back(s);
      }
      Finding& w = report.add(Code::partition_duplicate, "building " + std::to_string(dup.id) +
                                                             " duplicates building " + std::to_string(keep.id) +
                                                             "; merged, keeping the greater height");
      w.severity = Severity::warning;
      w.sources = dup.source_ids();
      w.buildings = {keep.id, dup.id};
      w.location = keep.footprint.outer_boundary()[0];
      gone[group[k]] = true;
      ++merged;
    }
  }
  std::vector<Building> kept;
  for (std::size_t i = 0; i < model.buildings.size(); ++i)
    if (!gone[i]) kept.push_back(std::move(model.buildings[i]));
  model.buildings = std::move(kept);
  return merged;
}

}  // namespace

SanitizeCounts sanitize(CityModel& model, Report& report) {
  SanitizeCounts n;
  int next_id = next_building_id(model.buildings);
  std::vector<Building> out;
  out.reserve(model.buildings.size());
  for (Building& b : model.buildings) {
    const std::vector<Problem> problems = validate_footprint(b.footprint);
    const std::size_t removed = remove_repeated_vertices(b.footprint);
    if (removed) {
      n.repeated_vertices += removed;
      Problem p{Code::ring_repeated_vertex, std::nullopt, static_cast<double>(removed), ""};
      report.findings.push_back(
          problem_finding(b, p, Severity::warning, std::to_string(removed) + " repeated vertices removed"));
    }
    if (is_valid(problems)) {
      out.push_back(std::move(b));
      continue;
    }
    const Problem& first = *std::find_if(problems.begin(), problems.end(),
                                         [](const Problem& p) { return code_info(p.code).severity == Severity::error; });
    std::vector<Footprint> pieces = repair_for_solids(b.footprint);
    std::erase_if(pieces, [](const Footprint& f) { return !is_valid(validate_footprint(f)); });
    if (pieces.empty()) {
      ++n.collapsed;
      report.reject_parts(b.sources,
                          problem_finding(b, first, Severity::error, first.message + "; nothing is left after repair"));
      continue;
    }
    ++n.repaired;
    std::string message = first.message + "; repaired by the even-odd rule";
    if (pieces.size() > 1) message += " into " + std::to_string(pieces.size()) + " buildings";
    report.findings.push_back(problem_finding(b, first, Severity::warning, message));
    for (const SourceRef& s : b.sources) report.fate(s).reason = message;
    std::vector<Building> extra;
    n.split += keep_largest_piece(b, std::move(pieces), next_id, extra);
    out.push_back(std::move(b));
    for (Building& e : extra) out.push_back(std::move(e));
  }
  model.buildings = std::move(out);
  n.duplicates = merge_duplicates(model, report);
  return n;
}

void SanitizeStage::run(CityModel& model, Report& report, StageRecord& record) {
  const SanitizeCounts n = sanitize(model, report);
  record_counts(record, n);
}

}  // namespace citymorph::repair
