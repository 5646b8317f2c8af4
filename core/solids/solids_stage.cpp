#include "core/solids/solids_stage.h"

#include "core/solids/extrude.h"

#include "core/parallel.h"

#include <exception>
#include <string>
#include <utility>

namespace citymorph::solids {

std::size_t solid_count(const std::vector<SolidUnit>& plan) {
  std::size_t n = 0;
  for (const SolidUnit& unit : plan) n += unit.grouped ? 1 : unit.buildings.size();
  return n;
}

namespace {

// Every building's solid made once, as the writers make it (conforming walls): a building whose solid cannot be
// made is taken out of the model, so that no writer meets it, and its source parts are rejected with the reason
// (but for parts another building also holds). Returns how many.
std::size_t reject_failed_solids(CityModel& model, Report& report) {
  const WallSplits splits(model);
  std::vector<std::string> failure(model.buildings.size());  // empty: the solid was made
  parallel_for(model.buildings.size(), 0, [&](std::size_t i) {
    try {
      (void)extrude(model.buildings[i], &splits, ground_of(model));
    } catch (const std::exception& e) {
      failure[i] = e.what();
    } catch (...) {
      failure[i] = "unknown error";
    }
  });
  std::vector<Building> kept;
  std::vector<std::pair<Building, std::string>> failed;
  for (std::size_t i = 0; i < model.buildings.size(); ++i) {
    if (failure[i].empty())
      kept.push_back(std::move(model.buildings[i]));
    else
      failed.emplace_back(std::move(model.buildings[i]), failure[i]);
  }
  HeldParts held;
  for (const Building& b : kept) held.add(b);
  for (const auto& [b, reason] : failed)
    report.reject_parts_not_held(
        b.sources, held,
        Finding{Code::solid_fallback, Severity::error, {}, b.source_ids(), {b.id}, std::nullopt, std::nullopt,
                std::nullopt, "the solid of building " + std::to_string(b.id) + " could not be made (" + reason + "): rejected"});
  model.buildings = std::move(kept);
  return failed.size();
}

}  // namespace

void SolidsStage::run(CityModel& model, Report& report, StageRecord& record) {
  const std::size_t rejected = reject_failed_solids(model, report);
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
                   {"groups_split", static_cast<double>(split.size())},
                   {"rejected", static_cast<double>(rejected)}};
}

}  // namespace citymorph::solids
