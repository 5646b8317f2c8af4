// `citymorph validate` of a STEP or IGES file, as a stage: the solids read back with OpenCASCADE and checked (4xx,
// io/cad_reader.h), then their floors checked as a partition (overlapping solids, T-joints and corner-only contacts
// between walls, narrow gaps; repair/validate_partition.h), the numbers being the solids' order in the file.
#pragma once

#include "core/pipeline.h"

namespace citymorph {

class CadCheckStage : public Stage {
 public:
  CadCheckStage(std::string path, double gap_tolerance) : path_(std::move(path)), gap_tolerance_(gap_tolerance) {}
  std::string name() const override { return "check " + path_; }
  StageRole role() const override { return StageRole::input; }
  void run(CityModel& model, Report& report, StageRecord& record) override;  // counts: solids, volume_m3

 private:
  std::string path_;
  double gap_tolerance_;
};

}  // namespace citymorph
