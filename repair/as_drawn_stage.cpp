#include "repair/as_drawn_stage.h"

#include <algorithm>
#include <optional>

#include "core/geometry_stats.h"
#include "repair/polygon_ops.h"
#include "repair/validate/partition.h"

namespace citymorph::repair {

using validate::intersection_area;

namespace {

bool boxes_meet(const Footprint& a, const Footprint& b) {
  return CGAL::do_overlap(a.outer_boundary().bbox(), b.outer_boundary().bbox());
}

EditRecord* record_of(Report& report, std::size_t edit) {
  for (EditRecord& r : report.edits)
    if (r.index == edit + 1) return &r;
  return nullptr;
}

void not_applied(Report& report, std::size_t edit, const std::vector<std::string>& sources, const std::string& why) {
  if (EditRecord* r = record_of(report, edit)) {
    r->fate = EditFate::not_applied;
    r->note = why;
  }
  Finding& f = report.add(Code::input_edit_not_applied, "edit " + std::to_string(edit + 1) + ": " + why);
  f.sources = sources;
}

// The simplified buildings give way to one kept as drawn: each overlapping one keeps its largest part outside it;
// one wholly under it is merged into it.
std::size_t give_way(std::vector<Building>& buildings, const Building& kept, Report& report) {
  std::size_t cut = 0;
  std::erase_if(buildings, [&](Building& b) {
    if (!boxes_meet(b.footprint, kept.footprint) || intersection_area(b.footprint, kept.footprint) <= 0) return false;
    ++cut;
    std::vector<Footprint> rest = subtract(b.footprint, kept.footprint);
    std::sort(rest.begin(), rest.end(), [](const Footprint& x, const Footprint& y) { return footprint_area(x) > footprint_area(y); });
    if (!rest.empty() && footprint_area(rest.front()) > 0) {
      b.footprint = std::move(rest.front());
      return false;
    }
    for (const SourceRef& ref : b.sources) {
      PartFate& f = report.fate(ref);
      f = PartFate{};
      f.kind = FateKind::merged;
      f.building = kept.id;
      f.rule = "edit";
      f.reason = "under building " + std::to_string(kept.id) + ", kept as drawn by a manual edit";
    }
    return true;
  });
  return cut;
}

std::optional<std::size_t> holding(const std::vector<Building>& buildings, const std::string& id) {
  for (std::size_t i = 0; i < buildings.size(); ++i)
    if (holds_source(buildings[i], id)) return i;
  return std::nullopt;
}

// Two buildings made one: their exact union (the second's part outside the first, joined by the even-odd rule
// along their shared walls), the larger one's id, the area-weighted height.
std::string merge(std::vector<Building>& buildings, std::size_t edit, const HeldEdits::Merge& m, Report& report) {
  const auto ia = holding(buildings, m.first), ib = holding(buildings, m.second);
  if (!ia || !ib) return "a source of the merge has no building after simplifying (deleted, suppressed or absorbed)";
  if (*ia == *ib) return "";  // one building already
  Building& a = buildings[*ia];
  Building& b = buildings[*ib];
  std::vector<Footprint> rings{a.footprint};
  for (Footprint& piece : subtract(b.footprint, a.footprint)) rings.push_back(std::move(piece));
  std::vector<Footprint> united = repair_even_odd(rings);
  if (united.size() != 1) return "the buildings of " + m.first + " and " + m.second + " do not touch";
  const double area_a = footprint_area(a.footprint), area_b = footprint_area(b.footprint);
  Building& keep = area_a >= area_b ? a : b;
  const Building& gone = area_a >= area_b ? b : a;
  keep.height = round_height((a.height * area_a + b.height * area_b) / (area_a + area_b));
  if (a.ground && b.ground) keep.ground = (*a.ground * area_a + *b.ground * area_b) / (area_a + area_b);
  keep.footprint = std::move(united.front());
  keep.sources.insert(keep.sources.end(), gone.sources.begin(), gone.sources.end());
  for (const SourceRef& ref : keep.sources) {
    PartFate& f = report.fate(ref);
    f.building = keep.id;
    if (std::find_if(gone.sources.begin(), gone.sources.end(), [&](const SourceRef& s) { return s.feature == ref.feature && s.part == ref.part; }) == gone.sources.end())
      continue;
    f.kind = FateKind::merged;
    f.rule = "edit";
    f.reason = "merged into building " + std::to_string(keep.id) + " by manual edit " + std::to_string(edit + 1);
  }
  buildings.erase(buildings.begin() + static_cast<long>(&gone == &a ? *ia : *ib));
  return "";
}

// The output building two sources both live in, if any.
std::optional<int> common_building(const Report& report, const std::string& first, const std::string& second) {
  if (!report.has_source(first) || !report.has_source(second)) return std::nullopt;
  for (const PartFate& a : report.source(first).parts)
    for (const PartFate& b : report.source(second).parts)
      if (a.building && a.building == b.building) return a.building;
  return std::nullopt;
}

}  // namespace

void AsDrawnStage::run(CityModel& model, Report& report, StageRecord& record) {
  std::size_t cut = 0;
  for (const HeldEdits::Kept& k : held_->kept) {
    cut += give_way(model.buildings, k.building, report);
    for (const SourceRef& ref : k.building.sources) {
      PartFate& f = report.fate(ref);
      f = PartFate{};
      f.kind = FateKind::kept;
      f.building = k.building.id;
      f.rule = "edit";
      f.reason = "kept as drawn by manual edit " + std::to_string(k.edit + 1);
    }
    model.buildings.push_back(k.building);
  }
  std::size_t merged = 0;
  for (const HeldEdits::Merge& m : held_->merges) {
    const std::string why = merge(model.buildings, m.edit, m, report);
    if (why.empty()) ++merged;
    else not_applied(report, m.edit, {m.first, m.second}, why);
  }
  // Buildings kept apart: the height merge did not join them (raster/merge.h), but the opening may still have
  // given one's ground to the other, or a merge by hand joined them.
  for (const HeldEdits::Merge& m : held_->apart)
    if (const std::optional<int> joined = common_building(report, m.first, m.second))
      not_applied(report, m.edit, {m.first, m.second},
                  "the simplification joined them all the same (building " + std::to_string(*joined) +
                      "): one was absorbed by the other, or they were merged by hand");
  record.counts["kept_as_drawn"] = static_cast<double>(held_->kept.size());
  record.counts["gave_way"] = static_cast<double>(cut);
  record.counts["merged"] = static_cast<double>(merged);
}

}  // namespace citymorph::repair
