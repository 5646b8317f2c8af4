#include "tools/pipeline/write_stage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/solids/extrude.h"
#include "core/stage_counts.h"
#include "core/solids/solids_stage.h"
#include "io/cad_writers.h"
#include "io/cfd/fluid.h"
#include "io/cfd/gmsh_script.h"
#include "io/cfd/open_contacts.h"
#include "io/cfd/openfoam_case.h"
#include "io/cityjson_writer.h"
#include "io/footprint_writer.h"
#include "io/frame.h"
#include "tools/pipeline/non_finite_text.h"

namespace citymorph {

using io::StepSchema;
using io::Walls;
using io::frame_notes;
using io::is_cad_output;
using io::is_cityjson_output;
using io::is_footprint_output;
using io::lower_extension;
using io::write_cad;
using io::write_cityjson;
using io::write_footprints;
using cfd::case_folder;
using cfd::geo_path;
using cfd::is_openfoam_case;
using cfd::write_fluid_geo;
using cfd::write_openfoam_case;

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

// The first building with a height, base, ground or vertex that is not a finite number, as
// "building 12 (a:5): height inf"; nullopt when every number is finite.
std::optional<std::string> non_finite(const CityModel& model) {
  for (const Building& b : model.buildings) {
    std::ostringstream os;
    os << "building " << b.id << " (";
    for (std::size_t i = 0; i < b.sources.size() && i < 3; ++i) os << (i ? ", " : "") << b.sources[i].feature;
    os << (b.sources.size() > 3 ? ", ...): " : "): ");
    if (!std::isfinite(b.height)) return os.str() + "height " + std::to_string(b.height);
    if (!std::isfinite(b.base)) return os.str() + "base " + std::to_string(b.base);
    if (b.ground && !std::isfinite(*b.ground)) return os.str() + "ground " + std::to_string(*b.ground);
    std::optional<std::string> vertex;
    for_each_ring(b.footprint, [&](const Ring& r) {
      for (const Point& p : r)
        if (!vertex && (!std::isfinite(CGAL::to_double(p.x())) || !std::isfinite(CGAL::to_double(p.y()))))
          vertex = "a vertex at (" + std::to_string(CGAL::to_double(p.x())) + ", " +
                   std::to_string(CGAL::to_double(p.y())) + ")";
    });
    if (vertex) return os.str() + *vertex;
  }
  return std::nullopt;
}

// The text files an output consists of (binary formats, shapefile and GeoPackage, have none).
std::vector<std::filesystem::path> text_files(const std::string& path, bool with_geo) {
  std::vector<std::filesystem::path> files;
  if (is_openfoam_case(path)) {
    const std::filesystem::path folder = case_folder(path);
    if (std::filesystem::exists(folder))
      for (const auto& e : std::filesystem::recursive_directory_iterator(folder))
        if (e.is_regular_file()) files.push_back(e.path());
    return files;
  }
  const std::string ext = lower_extension(path);
  if (ext == ".shp" || ext == ".gpkg") return files;
  files.push_back(path);
  if (with_geo && std::filesystem::exists(geo_path(path))) files.push_back(geo_path(path));
  return files;
}

// Removes an output, a case folder with all it holds, and the gmsh script beside a fluid.
void remove_output(const std::string& path, bool with_geo) {
  std::error_code ignored;
  if (is_openfoam_case(path)) std::filesystem::remove_all(case_folder(path), ignored);
  std::filesystem::remove(path, ignored);
  if (with_geo) std::filesystem::remove(geo_path(path), ignored);
  if (lower_extension(path) == ".shp")
    for (const char* ext : {".shx", ".dbf", ".prj", ".cpg"})
      std::filesystem::remove(std::filesystem::path(path).replace_extension(ext), ignored);
}

}  // namespace

bool is_output_format(const std::string& path) {
  return is_cityjson_output(path) || is_footprint_output(path) || is_cad_output(path) || is_openfoam_case(path);
}

bool wants_solids(const std::string& path) {
  return is_cad_output(path) || is_openfoam_case(path) || is_cityjson_output(path);
}

bool wants_fluid(const std::string& path, const Params& params) { return choice<BodyChoice>(params, &Params::body) != BodyChoice::buildings && is_brep(path); }

bool wants_groups(const std::string& path, const Params& params) {
  if (wants_fluid(path, params)) return true;  // the fluid meets the buildings' groups, without their shared walls
  if (const auto solids = choice<SolidsChoice>(params, &Params::solids); solids != SolidsChoice::automatic)
    return solids == SolidsChoice::group;
  const std::string ext = lower_extension(path);
  return is_openfoam_case(path) || ext == ".stl" || ext == ".obj";
}

// What was written (bytes and solids, when written), and for a fluid volume its volumes and faces, and the edge
// contacts opened for it.
struct WriteStage::Counts {
  bool written = false;
  double bytes = 0;
  std::size_t solids = 0;  // written only when there are solids
  std::optional<double> contacts_opened;
  struct Fluid {
    double domain_volume, buildings_volume, fluid_volume, faces;
  };
  std::optional<Fluid> fluid;

  template <typename F>
  void each(F&& f) const {
    f("written", written ? 1.0 : 0.0);
    f("bytes", bytes);
    if (solids) f("solids", static_cast<double>(solids));
    if (contacts_opened) f("contacts_opened", *contacts_opened);
    if (fluid) {
      f("domain_volume", fluid->domain_volume);
      f("buildings_volume", fluid->buildings_volume);
      f("fluid_volume", fluid->fluid_volume);
      f("fluid_faces", fluid->faces);
    }
  }
};

std::size_t WriteStage::write_fluid(const CityModel& given, const std::vector<SolidUnit>& given_plan, Report& report,
                                    Counts& counts) {
  if (!given.domain) throw std::logic_error(path_ + ": no flow domain (the domain stage did not run)");
  // A group split per building (warning 405) would leave the air touching itself along an edge: open it first.
  const bool split = std::any_of(given_plan.begin(), given_plan.end(),
                                 [](const SolidUnit& u) { return !u.grouped && u.buildings.size() > 1; });
  cfd::OpenedModel opened;
  if (split) {
    try {
      opened = cfd::open_edge_contacts(given, given_plan, params_.snap_tolerance);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path_ + ": the fluid volume cannot be made manifold: " + e.what());
    }
    for (const cfd::OpenedContact& c : opened.contacts) {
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
    counts.contacts_opened = static_cast<double>(opened.contacts.size());
  }
  const CityModel& model = split ? opened.model : given;
  const std::vector<SolidUnit>& plan = split ? opened.plan : given_plan;
  const cfd::FluidSolid fluid = cfd::fluid_solid(model, plan, *model.domain);
  std::vector<solids::Solid> list;
  if (choice<BodyChoice>(params_, &Params::body) == BodyChoice::both)
    solids::for_each_solid(model, plan, nullptr,
                           [&](const solids::Solid& s) { list.push_back(cfd::in_wind_frame(s, model.domain->frame)); });
  list.push_back(fluid.solid);
  const std::vector<std::string> notes = frame_notes(model.frame, &model.domain->frame);
  write_cad(list, path_, notes, choice<StepSchema>(params_, &Params::step_schema));
  std::vector<std::array<double, 6>> ground_boxes;
  if (model.terrain)
    for (const solids::PlanarFace& f : fluid.solid.faces) {
      if (f.name != "ground") continue;
      std::array<double, 6> b{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
      for (std::size_t v : f.loops.front())
        for (int k = 0; k < 3; ++k)
          b[k] = std::min(b[k], fluid.solid.vertices[v][k]), b[k + 3] = std::max(b[k + 3], fluid.solid.vertices[v][k]);
      ground_boxes.push_back(b);
    }
  if (geo_script_)
    write_fluid_geo(path_, *model.domain, choice<BodyChoice>(params_, &Params::body) == BodyChoice::both, notes,
                    ground_boxes);
  counts.fluid = Counts::Fluid{fluid.domain_volume, fluid.buildings_volume, fluid.fluid_volume(),
                               static_cast<double>(fluid.solid.faces.size())};
  return list.size();
}

void WriteStage::check() const {
  if (!is_output_format(path_))
    throw ParamError(path_ + ": unknown output format (use .geojson .shp .gpkg .step .stp .igs .iges .stl .obj, or "
                             "NAME.foam for an OpenFOAM case in the folder NAME)");
}

void WriteStage::run(CityModel& model, Report& report, StageRecord& record) {
  if (model.buildings.empty()) throw InputError("no building left to write (all rejected or suppressed)");
  // The last guard: no number that is not finite reaches a file, and no file is left half written.
  if (const auto why = non_finite(model)) throw std::runtime_error(path_ + ": not written: " + *why + " is not a finite number");
  const bool with_geo = geo_script_ && wants_fluid(path_, params_);
  Counts counts;
  try {
    write(model, report, counts);
  } catch (...) {
    remove_output(path_, with_geo);
    throw;
  }
  for (const std::filesystem::path& file : text_files(path_, with_geo))
    if (const auto where = non_finite_word(file)) {
      remove_output(path_, with_geo);
      throw std::runtime_error(path_ + ": removed: " + file.string() + " held a number that is not finite, " + *where);
    }
  record_counts(record, counts);
}

void WriteStage::write(CityModel& model, Report& report, Counts& counts) {
  OutputRecord out{path_, false, 0, 0, ""};
  if (is_cityjson_output(path_) && (report.validation_errors.value_or(0) == 0 || force_)) {
    write_cityjson(model, path_, choice<SolidsChoice>(params_, &Params::solids) == SolidsChoice::group, &report);
    out.solids = model.buildings.size();
  } else if (is_cityjson_output(path_)) {
    out.note = "validation errors remain; --force writes it anyway";
  } else if (is_footprint_output(path_)) {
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
      out.solids = write_fluid(model, plan, report, counts);
    } else
      write_cad(model, plan, path_, choice<StepSchema>(params_, &Params::step_schema),
                choice<Walls>(params_, &Params::walls), ticker("solids"));
    if (!out.solids) out.solids = solids::solid_count(plan);
  }
  if (out.note.empty()) {
    out.written = true;
    out.bytes = size_of(is_openfoam_case(path_) ? case_folder(path_) : path_);
  }
  counts.written = out.written;
  counts.bytes = static_cast<double>(out.bytes);
  counts.solids = out.solids;
  report.outputs.push_back(std::move(out));
}

}  // namespace citymorph
