#include "tools/pipeline/convert_pipeline.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <sstream>

#include "core/edit_stage.h"
#include "core/solids/solids_stage.h"
#include "core/suppress_stage.h"
#include "core/wind_rose.h"
#include "io/cad_reader.h"
#include "io/cad_writers.h"
#include "io/cfd/domain_stage.h"
#include "io/cfd/gmsh_script.h"
#include "io/cfd/openfoam_case.h"
#include "io/cityjson_check_stage.h"
#include "io/cityjson_reader.h"
#include "io/edits_json.h"
#include "io/frame.h"
#include "io/read_stage.h"
#include "io/region_stage.h"
#include "io/terrain_stage.h"
#include "raster/simplify_stage.h"
#include "repair/as_drawn_stage.h"
#include "repair/dp_simplify_stage.h"
#include "repair/repair_stage.h"
#include "repair/sanitize_stage.h"
#include "repair/validate/check_stage.h"
#include "repair/validate/validate_stage.h"
#include "tools/pipeline/cad_check_stage.h"
#include "tools/pipeline/write_stage.h"

namespace citymorph {
namespace {

// --threads as the stages take it: 0 (not given) is one per core.
unsigned threads_of(const Params& params) {
  return params.threads ? std::max(1u, static_cast<unsigned>(*params.threads)) : 0;
}

}  // namespace

std::vector<Edit> job_edits(const Params& params, const ConvertJob& job) {
  if (job.edits) return *job.edits;
  if (params.edits.empty()) return {};
  return io::read_edits(params.edits);
}

Pipeline convert_pipeline(const Params& given, const ConvertJob& job) {
  const std::vector<Edit> edits = job_edits(given, job);
  Params params = given;
  apply_edit_params(params, edits);
  const auto held = std::make_shared<HeldEdits>();
  const ToLocal to_local = [](const Frame& frame, double x, double y) { return io::FrameTransform(frame).to_local(x, y); };
  if (!io::wants_terrain(params) &&
      (choice<Switch>(params, &Params::flat_bases) == Switch::on || choice<Switch>(params, &Params::terrain_pad) == Switch::on))
    throw ParamError("--flat-bases and --terrain-pad need a terrain: give --terrain dtm or --terrain FILE");
  const DomainShape shape = choice<DomainShape>(params, &Params::domain_shape);
  const bool box_study = shape == DomainShape::box && !params.wind_directions.empty();
  if ((!params.wind_directions.empty() || shape == DomainShape::round || shape == DomainShape::polygon) &&
      io::wants_terrain(params))
    throw ParamError("a study of several directions or a round or polygonal domain does not take a terrain yet");
  if (box_study && std::any_of(job.outputs.begin(), job.outputs.end(), [&](const std::string& out) { return wants_fluid(out, params); }))
    throw ParamError("--domain-shape box with --wind-directions writes a case per direction; the fluid volume needs "
                     "one domain (round or polygon, or one --wind-direction)");
  Pipeline p(params);
  p.add(std::make_unique<io::ReadStage>(job.inputs, params));
  p.add(std::make_unique<repair::SanitizeStage>());
  if (!edits.empty()) p.add(std::make_unique<EditStage>(edits, to_local, held));
  if (io::wants_region(params)) p.add(std::make_unique<io::RegionStage>(params));
  p.add(std::make_unique<SuppressStage>(params));
  const unsigned threads = threads_of(params);
  const SimplifyMethod simplify = choice<SimplifyMethod>(params, &Params::simplify);
  if (!edits.empty()) p.add(std::make_unique<HoldAsDrawnStage>(held));
  if (simplify == SimplifyMethod::raster) {
    raster::RasterOptions options = raster::raster_options(params);
    options.apart = apart_pairs(edits);
    p.add(std::make_unique<raster::SimplifyStage>(options, threads, params.max_memory, job.clusters));
  }
  if (simplify == SimplifyMethod::dp) p.add(std::make_unique<repair::DpStage>(params.dp_tolerance));
  if (!edits.empty()) p.add(std::make_unique<repair::AsDrawnStage>(held));
  // The validation after the repair reuses the checks of the pairs the repair's last check saw unchanged.
  const auto checks = std::make_shared<validate::PairChecks>();
  if (choice<RepairMethod>(params, &Params::repair) == RepairMethod::snap) p.add(std::make_unique<repair::RepairStage>(params.snap_tolerance, threads, checks));
  p.add(std::make_unique<validate::ValidateStage>(params.snap_tolerance, threads, checks));
  // A terrain lies under the flow domain: with --terrain every output has one.
  auto needs_domain = [&](const std::string& out) {
    return io::wants_terrain(params) || cfd::is_openfoam_case(out) || wants_fluid(out, params);
  };
  if (!box_study && std::any_of(job.outputs.begin(), job.outputs.end(), needs_domain))
    p.add(std::make_unique<cfd::DomainStage>(params, std::any_of(job.outputs.begin(), job.outputs.end(), cfd::is_openfoam_case),
                                        to_local));
  if (io::wants_terrain(params) && !job.outputs.empty()) p.add(std::make_unique<io::TerrainStage>(params));
  if (std::any_of(job.outputs.begin(), job.outputs.end(), wants_solids)) {
    const bool grouped = std::any_of(job.outputs.begin(), job.outputs.end(),
                                     [&](const std::string& out) { return wants_groups(out, params); });
    p.add(std::make_unique<solids::SolidsStage>(grouped));
  }
  for (const std::string& out : job.outputs) {
    if (!box_study || !cfd::is_openfoam_case(out)) {
      p.add(std::make_unique<WriteStage>(out, params, job.force, cfd::writes_geo(out, job.outputs)));
      continue;
    }
    // A box study: a box case per direction, NAME_DEG.foam, each with the domain sized for it.
    for (double direction : parse_wind_directions(params.wind_directions)) {
      Params one = params;
      one.wind_direction = direction;
      one.wind_directions.clear();
      std::ostringstream name;
      name.precision(10);
      name << std::filesystem::path(out).stem().string() << '_' << direction << ".foam";
      p.add(std::make_unique<cfd::DomainStage>(one, true, to_local));
      p.add(std::make_unique<WriteStage>((std::filesystem::path(out).parent_path() / name.str()).string(), one,
                                             job.force, false));
    }
  }
  return p;
}

Pipeline validate_pipeline(const Params& params, const std::vector<std::string>& inputs) {
  Pipeline p(params);
  const auto cad = std::count_if(inputs.begin(), inputs.end(), io::is_cad_input);
  if (cad > 0 && cad == static_cast<long>(inputs.size())) {
    for (const std::string& path : inputs)
      p.add(std::make_unique<CadCheckStage>(path, params.snap_tolerance, threads_of(params)));
    return p;
  }
  if (cad > 0) throw ParamError("validate: give either footprint files or STEP/IGES files, not both");
  p.add(std::make_unique<io::ReadStage>(inputs, params, io::HeightPolicy::optional));
  for (const std::string& path : inputs)  // a CityJSON file's solids, as a STEP file's
    if (io::is_cityjson_input(path)) p.add(std::make_unique<io::CityJsonCheckStage>(path, params));
  p.add(std::make_unique<validate::ValidateStage>(params.snap_tolerance, threads_of(params)));
  return p;
}

Pipeline info_pipeline(const Params& params, const std::vector<std::string>& inputs) {
  Pipeline p(params);
  p.add(std::make_unique<io::ReadStage>(inputs, params, io::HeightPolicy::optional));
  p.add(std::make_unique<validate::CheckStage>());
  return p;
}

}  // namespace citymorph
