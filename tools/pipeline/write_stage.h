// Writing one output, by its extension: footprints (GeoJSON, shapefile, GeoPackage) in the input's CRS, always, so
// the remaining problems can be looked at in a GIS; solids and meshes (STEP, IGES, STL, OBJ) in the local frame, and
// an OpenFOAM case (NAME.foam) in the wind frame, only from a model that validated clean unless forced. With --body
// fluid or both, a STEP or IGES holds the fluid volume (io/cfd/fluid.h) in the wind frame, with NAME.geo beside.
#pragma once

#include "core/pipeline.h"

namespace citymorph {

// True when the extension names a format written here.
bool is_output_format(const std::string& path);
// Whether the output is made of solids (STEP, IGES, STL, OBJ, an OpenFOAM case).
bool wants_solids(const std::string& path);
// Whether the output is a fluid STEP or IGES (--body fluid or both).
bool wants_fluid(const std::string& path, const Params& params);
// Whether the output takes one solid per group of touching buildings: --solids group, or auto for the formats a
// surface mesher reads (STL, OBJ, the OpenFOAM case).
bool wants_groups(const std::string& path, const Params& params);

class WriteStage : public Stage {
 public:
  // `geo_script`: a fluid STEP or IGES writes its gmsh script beside it (io/cfd/gmsh_script.h writes_geo).
  WriteStage(std::string path, const Params& params, bool force, bool geo_script = true)
      : path_(std::move(path)), params_(params), force_(force), geo_script_(geo_script) {}
  std::string name() const override { return "write " + path_; }
  StageRole role() const override { return StageRole::output; }
  bool concurrent() const override { return true; }  // writers of several outputs write at once
  void check() const override;  // a known format
  // Writes the output. A model with a number that is not finite is refused, an output that would hold one (a
  // text file spelling `inf` or `nan`) is removed, and so is one a writer failed part way: each an error (exit 4).
  void run(CityModel& model, Report& report, StageRecord& record) override;

 private:
  struct Counts;  // the stage's counts (write_stage.cpp)
  void write(CityModel& model, Report& report, Counts& counts);
  // The fluid (and with --body both the buildings' solids) in the wind frame, and the gmsh script beside it; returns
  // how many solids were written. A group the plan splits (warning 405) has its edge contacts opened first (warning
  // 504), in a copy of the model: the fluid's buildings then differ from the model's by the corners lowered.
  std::size_t write_fluid(const CityModel& model, const std::vector<SolidUnit>& plan, Report& report,
                          Counts& counts);

  std::string path_;
  Params params_;
  bool force_;
  bool geo_script_;
};

}  // namespace citymorph
