// Writing one output file, by its extension: footprints (GeoJSON, shapefile, GeoPackage) in the input's CRS, always,
// so the remaining problems can be looked at in a GIS; solids and meshes (STEP, IGES, STL, OBJ) in the local frame,
// following the model's solid plan, only from a model that validated clean unless forced.
#pragma once

#include "core/pipeline.h"

namespace citymorph::io {

// True when the extension names a format written here.
bool is_output_format(const std::string& path);

class WriteStage : public Stage {
 public:
  WriteStage(std::string path, const Params& params, bool force)
      : path_(std::move(path)), params_(params), force_(force) {}
  std::string name() const override { return "write " + path_; }
  StageRole role() const override { return StageRole::output; }
  void check() const override;  // a known format
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  std::string path_;
  Params params_;
  bool force_;
};

}  // namespace citymorph::io
