// The manual edits on the model as read: deletions and restorations, heights, vertices (after sanitizing, before
// the region and the suppression). Buildings kept as drawn are taken out just before simplifying (HoldAsDrawnStage)
// and, with the merges, held for repair/as_drawn_stage.h, which places them after simplifying. Every edit's fate goes to the report (Report::edits); one that names a source the
// input does not hold is finding 918, one that cannot be applied 919.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "core/edits.h"
#include "core/pipeline.h"

namespace citymorph {

// What the edit stage hands to the stage after simplifying.
struct HeldEdits {
  struct Kept {
    std::size_t edit = 0;  // index into the edits
    Building building;
  };
  struct Merge {
    std::size_t edit = 0;
    std::string first, second;  // source ids
  };
  std::vector<Kept> kept;  // in the order of the model (HoldAsDrawnStage fills it)
  std::vector<std::pair<std::size_t, std::string>> keep;  // the edits that keep a source as drawn, and its id
  std::vector<Merge> merges;
  std::vector<Merge> apart;  // the simplification was told (RasterOptions::apart); checked after it
};

class EditStage : public Stage {
 public:
  // `to_local`: the input's CRS to the model's frame (io::FrameTransform), for the vertices' coordinates.
  EditStage(std::vector<Edit> edits, ToLocal to_local, std::shared_ptr<HeldEdits> held)
      : edits_(std::move(edits)), to_local_(std::move(to_local)), held_(std::move(held)) {}
  std::string name() const override { return "edits"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::vector<Edit> edits_;
  ToLocal to_local_;
  std::shared_ptr<HeldEdits> held_;
};

// Just before simplifying: the buildings of the sources kept as drawn leave the model for the as-drawn stage.
class HoldAsDrawnStage : public Stage {
 public:
  explicit HoldAsDrawnStage(std::shared_ptr<HeldEdits> held) : held_(std::move(held)) {}
  std::string name() const override { return "hold as drawn"; }
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::shared_ptr<HeldEdits> held_;
};

}  // namespace citymorph
