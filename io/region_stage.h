// The influence region: only the buildings whose centroid lies in it are modelled; the others are suppressed with
// the rule "region" (their fate in the report, like every other suppression). The region is a circle,
// --region-radius around --region-center (in the input's CRS; default the centre of the data), or the polygons of
// a file (--region FILE, in any CRS GDAL can transform to the input's).
#pragma once

#include "core/pipeline.h"

namespace citymorph::io {

class RegionStage : public Stage {
 public:
  explicit RegionStage(Params params) : params_(std::move(params)) {}
  std::string name() const override { return "region"; }
  StageRole role() const override { return StageRole::input; }  // it may read the region's file
  void check() const override;  // a radius or a file, not both
  // Refuses (ParamError) a centre outside the data, and a region that keeps no building.
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  Params params_;
};

// Whether the parameters ask for an influence region.
bool wants_region(const Params& params);

}  // namespace citymorph::io
