#include "core/solids/solids_stage.h"

#include "core/solids/extrude.h"

namespace citymorph::solids {

std::size_t solid_count(const std::vector<SolidUnit>& plan) {
  std::size_t n = 0;
  for (const SolidUnit& unit : plan) n += unit.grouped ? 1 : unit.buildings.size();
  return n;
}

void SolidsStage::run(CityModel& model, Report& report, StageRecord& record) {
  std::vector<SplitGroup> split;
  model.solids = plan_solids(model, grouped_, &split);
  double grouped = 0, in_groups = 0;
  for (const SolidUnit& unit : model.solids) {
    if (!unit.grouped) continue;
    ++grouped;
    in_groups += static_cast<double>(unit.buildings.size());
    SolidRecord solid{"group_" + std::to_string(model.buildings[unit.buildings.front()].id), {}};
    for (std::size_t i : unit.buildings) solid.buildings.push_back(model.buildings[i].id);
    report.solids.push_back(std::move(solid));
  }
  for (const SplitGroup& g : split) {
    Finding& f = report.add(Code::solid_group_split, "written one solid per building: " + g.problem);
    for (std::size_t i : g.buildings) f.buildings.push_back(model.buildings[i].id);
  }
  record.counts = {{"solids", static_cast<double>(solid_count(model.solids))},
                   {"group_solids", grouped},
                   {"buildings_in_groups", in_groups},
                   {"groups_split", static_cast<double>(split.size())}};
}

}  // namespace citymorph::solids
