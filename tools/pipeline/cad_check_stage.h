// `citymorph validate` of a STEP or IGES file, as a stage: the solids read back with OpenCASCADE and checked (4xx,
// io/cad_reader.h), then their floors checked as a partition (overlapping solids, T-joints and corner-only contacts
// between walls, narrow gaps; repair/validate/partition.h), the numbers being the solids' order in the file.
#pragma once

#include "core/pipeline.h"

namespace citymorph {

class CadCheckStage : public Stage {
 public:
  // `threads`: solids checked at once (0: one per core).
  CadCheckStage(std::string path, double gap_tolerance, unsigned threads = 0)
      : path_(std::move(path)), gap_tolerance_(gap_tolerance), threads_(threads) {}
  std::string name() const override { return "check " + path_; }
  StageRole role() const override { return StageRole::input; }
  // counts: solids, volume_m3, and the seconds of OpenCASCADE's reading, of the solids' checks and of the contacts
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::string path_;
  double gap_tolerance_;
  unsigned threads_;
};

}  // namespace citymorph
