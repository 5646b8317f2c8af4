#include "io/write_stage.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "core/solids/extrude.h"
#include "core/solids/fluid.h"
#include "core/solids/open_contacts.h"
#include "core/solids/solids_stage.h"
#include "io/cad_writers.h"
#include "io/footprint_writer.h"
#include "io/frame.h"
#include "io/gmsh_script.h"
#include "io/openfoam_case.h"

namespace citymorph::io {

namespace {

// The bytes of a file, or of every file in a folder.
std::uintmax_t size_of(const std::filesystem::path& path) {
  if (!std::filesystem::is_directory(path)) return std::filesystem::file_size(path);
  std::uintmax_t n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(path))
    if (e.is_regular_file()) n += e.file_size();
  return n;
}

bool is_brep(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges";
}

}  // namespace

bool is_output_format(const std::string& path) {
  return is_footprint_output(path) || is_cad_output(path) || is_openfoam_case(path);
}

bool wants_solids(const std::string& path) { return is_cad_output(path) || is_openfoam_case(path); }

bool wants_fluid(const std::string& path, const Params& params) { return params.body != "buildings" && is_brep(path); }

bool wants_groups(const std::string& path, const Params& params) {
  if (wants_fluid(path, params)) return true;  // the fluid meets the buildings' groups, without their shared walls
  if (params.solids != "auto") return params.solids == "group";
  const std::string ext = lower_extension(path);
  return is_openfoam_case(path) || ext == ".stl" || ext == ".obj";
}

std::size_t WriteStage::write_fluid(const CityModel& given, const std::vector<SolidUnit>& given_plan, Report& report,
                                    StageRecord& record) {
  if (!given.domain) throw std::logic_error(path_ + ": no flow domain (the domain stage did not run)");
  // A group split per building (warning 405) would leave the air touching itself along an edge: open it first.
  const bool split = std::any_of(given_plan.begin(), given_plan.end(),
                                 [](const SolidUnit& u) { return !u.grouped && u.buildings.size() > 1; });
  solids::OpenedModel opened;
  if (split) {
    try {
      opened = solids::open_edge_contacts(given, given_plan, params_.snap_tolerance);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path_ + ": the fluid volume cannot be made manifold: " + e.what());
    }
    for (const solids::OpenedContact& c : opened.contacts) {
      std::ostringstream os;
      os << path_ << ": buildings " << c.building << " and";
      for (int id : c.others) os << " " << id;
      os << " meet only along a vertical edge from " << c.from << " to " << c.to << " m; in the fluid volume, a "
         << c.width << " m corner of building " << c.building << " is lowered to " << c.from << " m";
      Finding& f = report.add(Code::fluid_contact_opened, os.str());
      f.location = c.where;
      f.buildings = c.others;
      f.buildings.insert(f.buildings.begin(), c.building);
      f.measured = c.width;
      f.file = path_;
    }
    record.counts["contacts_opened"] = static_cast<double>(opened.contacts.size());
  }
  const CityModel& model = split ? opened.model : given;
  const std::vector<SolidUnit>& plan = split ? opened.plan : given_plan;
  const solids::FluidSolid fluid = solids::fluid_solid(model, plan, *model.domain);
  std::vector<solids::Solid> list;
  if (params_.body == "both")
    solids::for_each_solid(model, plan, nullptr,
                           [&](const solids::Solid& s) { list.push_back(solids::in_wind_frame(s, model.domain->frame)); });
  list.push_back(fluid.solid);
  const std::vector<std::string> notes = frame_notes(model.frame, &model.domain->frame);
  write_cad(list, path_, notes, params_.step_schema == "ap203" ? StepSchema::ap203 : StepSchema::ap214);
  if (geo_script_) write_fluid_geo(path_, *model.domain, params_.body == "both", notes);
  record.counts["domain_volume"] = fluid.domain_volume;
  record.counts["buildings_volume"] = fluid.buildings_volume;
  record.counts["fluid_volume"] = fluid.fluid_volume();
  record.counts["fluid_faces"] = static_cast<double>(fluid.solid.faces.size());
  return list.size();
}

void WriteStage::check() const {
  if (!is_output_format(path_))
    throw ParamError(path_ + ": unknown output format (use .geojson .shp .gpkg .step .stp .igs .iges .stl .obj, or "
                             "NAME.foam for an OpenFOAM case in the folder NAME)");
}

void WriteStage::run(CityModel& model, Report& report, StageRecord& record) {
  if (model.buildings.empty()) throw InputError("no building left to write (all rejected or suppressed)");
  OutputRecord out{path_, false, 0, 0, ""};
  if (is_footprint_output(path_)) {
    write_footprints(model, path_);
  } else if (report.validation_errors.value_or(0) > 0 && !force_) {
    out.note = "validation errors remain; --force writes it anyway";
  } else {
    // Solids as the plan groups them, or one per building (trivially planned here).
    const bool grouped = wants_groups(path_, params_);
    if (grouped && model.solids.empty()) throw std::logic_error(path_ + ": no solid plan (the solids stage did not run)");
    const std::vector<SolidUnit> plan = grouped ? model.solids : solids::plan_solids(model, false);
    const std::string ext = lower_extension(path_);
    if (!grouped && (is_openfoam_case(path_) || ext == ".stl" || ext == ".obj")) {
      Finding& f = report.add(Code::mesh_shared_faces, path_ + ": one solid per building (--solids building): the walls "
                                                               "of touching buildings coincide, so the surface is not "
                                                               "closed for a surface mesher");
      f.file = path_;
    }
    if (is_openfoam_case(path_)) {
      write_openfoam_case(model, plan, params_, path_);
    } else if (wants_fluid(path_, params_)) {
      out.solids = write_fluid(model, plan, report, record);
    } else
      write_cad(model, plan, path_, params_.step_schema == "ap203" ? StepSchema::ap203 : StepSchema::ap214,
                params_.walls == "plain" ? Walls::plain : Walls::conforming, ticker("solids"));
    if (!out.solids) out.solids = solids::solid_count(plan);
  }
  if (out.note.empty()) {
    out.written = true;
    out.bytes = size_of(is_openfoam_case(path_) ? case_folder(path_) : path_);
  }
  record.counts["written"] = out.written;
  record.counts["bytes"] = static_cast<double>(out.bytes);
  if (out.solids) record.counts["solids"] = static_cast<double>(out.solids);
  report.outputs.push_back(std::move(out));
}

}  // namespace citymorph::io
