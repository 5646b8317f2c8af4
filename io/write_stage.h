// Writing one output, by its extension: footprints (GeoJSON, shapefile, GeoPackage) in the input's CRS, always, so
// the remaining problems can be looked at in a GIS; solids and meshes (STEP, IGES, STL, OBJ) in the local frame, and
// an OpenFOAM case (NAME.foam) in the wind frame, only from a model that validated clean unless forced.
#pragma once

#include "core/pipeline.h"

namespace citymorph::io {

// True when the extension names a format written here.
bool is_output_format(const std::string& path);
// Whether the output is made of solids (STEP, IGES, STL, OBJ, an OpenFOAM case).
bool wants_solids(const std::string& path);
// Whether the output takes one solid per group of touching buildings: --solids group, or auto for the formats a
// surface mesher reads (STL, OBJ, the OpenFOAM case).
bool wants_groups(const std::string& path, const Params& params);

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
