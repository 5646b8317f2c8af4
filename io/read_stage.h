// The read stage: every input read into one model (io/ogr_reader.h), the first stage of every command.
#pragma once

#include <string>
#include <vector>

#include "io/ogr_reader.h"

namespace citymorph::io {

class ReadStage : public Stage {
 public:
  ReadStage(std::vector<std::string> paths, Params params, HeightPolicy heights = HeightPolicy::required)
      : paths_(std::move(paths)), params_(std::move(params)), heights_(heights) {}
  std::string name() const override { return "read"; }
  StageRole role() const override { return StageRole::input; }
  void check() const override;
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::vector<std::string> paths_;
  Params params_;
  HeightPolicy heights_;
};

}  // namespace citymorph::io
