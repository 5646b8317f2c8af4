// `citymorph validate FILE.city.json`: the file's solids checked as STEP's are (4xx), each finding naming its
// CityObject; the footprints read from it are validated by the validate stage (1xx-3xx).
#pragma once

#include "core/pipeline.h"

namespace citymorph::io {

class CityJsonCheckStage : public Stage {
 public:
  CityJsonCheckStage(std::string path, Params params) : path_(std::move(path)), params_(std::move(params)) {}
  std::string name() const override { return "check " + path_; }
  StageRole role() const override { return StageRole::input; }
  // counts: solids (those checked), volume_m3
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::string path_;
  Params params_;
};

}  // namespace citymorph::io
