// The terrain stage (--terrain dtm|FILE): the ground under the flow domain as a TIN (core/terrain.h) from
// elevation data, every building placed on it (its base the lowest terrain along its outline, its roof at its
// ground + height), and the domain's bottom, top and mesh heights moved to the terrain.
#pragma once

#include "core/pipeline.h"

namespace citymorph::io {

class TerrainStage : public Stage {
 public:
  explicit TerrainStage(Params params) : params_(std::move(params)) {}
  std::string name() const override { return "terrain"; }
  StageRole role() const override { return StageRole::input; }  // it reads the elevation data
  void check() const override;  // --terrain dtm needs --dtm
  // Throws InputError when the data does not cover the domain (without --terrain-pad), naming the shortfall.
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  Params params_;
};

// Whether the parameters ask for a terrain (--terrain other than flat).
bool wants_terrain(const Params& params);

}  // namespace citymorph::io
