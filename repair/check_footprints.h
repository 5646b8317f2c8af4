// Ring and polygon validity of each footprint (codes 1xx, 2xx), checked bottom-up: polygon-level
// checks run only on footprints whose rings are all valid.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/pipeline.h"

namespace citymorph::repair {

struct Problem {
  Code code;
  std::optional<Point> location;
  std::optional<double> measured;
  std::string message;
};

// Removes consecutive duplicate vertices from every ring; returns how many were removed.
std::size_t remove_repeated_vertices(Footprint& footprint);

// The problems of one footprint with its repeated vertices already removed; empty when valid.
std::vector<Problem> check_footprint(const Footprint& footprint);

enum class OnInvalid {
  reject,  // an invalid footprint is removed and its sources rejected
  report,  // findings only (`info`)
};

// Removes repeated vertices (a warning finding) and checks every building.
void check_footprints(CityModel& model, Report& report, OnInvalid on_invalid);

class CheckStage : public Stage {
 public:
  explicit CheckStage(OnInvalid on_invalid) : on_invalid_(on_invalid) {}
  std::string name() const override { return "check"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  OnInvalid on_invalid_;
};

}  // namespace citymorph::repair
