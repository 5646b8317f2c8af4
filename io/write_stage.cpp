#include "io/write_stage.h"

#include <filesystem>

#include "core/solids/solids_stage.h"
#include "io/cad_writers.h"
#include "io/footprint_writer.h"

namespace citymorph::io {

bool is_output_format(const std::string& path) { return is_footprint_output(path) || is_cad_output(path); }

void WriteStage::check() const {
  if (!is_output_format(path_))
    throw ParamError(path_ + ": unknown output format (use .geojson .shp .gpkg .step .stp .igs .iges .stl .obj)");
}

void WriteStage::run(CityModel& model, Report& report, StageRecord& record) {
  if (model.buildings.empty()) throw InputError("no building left to write (all rejected or suppressed)");
  OutputRecord out{path_, false, 0, 0, ""};
  if (!is_cad_output(path_)) {
    write_footprints(model, path_);
  } else if (report.validation_errors.value_or(0) > 0 && !force_) {
    out.note = "validation errors remain; --force writes it anyway";
  } else {
    if (model.solids.empty()) throw std::logic_error(path_ + ": no solid plan (the solids stage did not run)");
    write_cad(model, model.solids, path_, params_.step_schema == "ap203" ? StepSchema::ap203 : StepSchema::ap214,
              params_.walls == "plain" ? Walls::plain : Walls::conforming);
    out.solids = solids::solid_count(model.solids);
  }
  if (out.note.empty()) {
    out.written = true;
    out.bytes = std::filesystem::file_size(path_);
  }
  record.counts["written"] = out.written;
  record.counts["bytes"] = static_cast<double>(out.bytes);
  if (out.solids) record.counts["solids"] = static_cast<double>(out.solids);
  report.outputs.push_back(std::move(out));
}

}  // namespace citymorph::io
