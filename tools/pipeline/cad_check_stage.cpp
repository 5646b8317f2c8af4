#include "tools/pipeline/cad_check_stage.h"

#include <algorithm>
#include <regex>

#include "core/stage_counts.h"
#include "io/cad_reader.h"
#include "io/cad_writers.h"
#include "io/frame.h"
#include "repair/validate/partition.h"

namespace citymorph {

void CadCheckStage::run(CityModel&, Report& report, StageRecord& record) {
  io::CadCheck check = io::check_cad_file(path_, threads_);
  for (Finding& f : check.findings) report.findings.push_back(std::move(f));
  CityModel floors;
  floors.buildings = std::move(check.floors);
  // A terrain slab (written last) lies under the buildings: a solid of its own, not part of their partition.
  const std::vector<std::string> notes = io::read_cad_notes(path_);
  if (std::find(notes.begin(), notes.end(), io::kTerrainNote) != notes.end() && !floors.buildings.empty())
    floors.buildings.erase(std::max_element(floors.buildings.begin(), floors.buildings.end(),
                                            [](const Building& a, const Building& b) { return a.id < b.id; }));
  for (Finding& f : validate::validate_partition(floors, gap_tolerance_, threads_)) {
    f.file = path_;
    f.message = path_ + ": " + std::regex_replace(f.message, std::regex("^buildings"), "solids");
    report.findings.push_back(std::move(f));
  }
  // A file written here says in its header where its coordinates are: the report's frame (the first file's).
  if (report.frame.projected_crs.empty())
    if (auto frame = io::frame_from_notes(notes)) report.frame = *frame;
  record_counts(record, check);
}

}  // namespace citymorph
