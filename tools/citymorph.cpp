// citymorph: the command-line tool. Parses the command, runs the stages, writes the outputs.
#include <algorithm>
#include <chrono>
#include <map>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include "core/command_line.h"
#include "core/suppress.h"
#include "core/summary.h"
#include "io/cad_reader.h"
#include "io/cad_writers.h"
#include "io/footprint_writer.h"
#include "io/ogr_reader.h"
#include "io/report_json.h"
#include "raster/simplify_stage.h"
#include "repair/check_footprints.h"
#include "repair/dp_simplify.h"
#include "repair/sanitize.h"
#include "repair/snap.h"
#include "repair/validate_model.h"
#include "repair/validate_partition.h"

using namespace citymorph;

namespace {

void print_findings(const Report& report, std::size_t max_listed) {
  std::map<std::pair<int, Severity>, std::size_t> by_code;
  for (const Finding& f : report.findings) ++by_code[{static_cast<int>(f.code), f.severity}];
  for (auto [key, n] : by_code)
    std::printf("  %d %-28s %-7s %zu\n", key.first, std::string(code_info(static_cast<Code>(key.first)).name).c_str(),
                std::string(severity_name(key.second)).c_str(), n);
  std::size_t listed = 0;
  for (const Finding& f : report.findings) {
    if (f.severity != Severity::error || listed++ >= max_listed) continue;
    std::string who;
    for (const std::string& s : f.sources) who += (who.empty() ? "" : ",") + s;
    std::printf("  error %d %s: %s\n", static_cast<int>(f.code), who.c_str(), f.message.c_str());
  }
  if (listed > max_listed) std::printf("  ... %zu more errors (see --report)\n", listed - max_listed);
}

void print_stages(const Report& report) {
  std::printf("%-10s %10s %10s %12s %9s\n", "stage", "buildings", "edges", "edges<5m", "seconds");
  for (const StageRecord& s : report.stages)
    std::printf("%-10s %10zu %10zu %12zu %9.3f\n", s.name.c_str(), s.after.buildings, s.after.edges,
                s.after.short_edges, s.seconds);
}

// Peak resident memory of this process since it started (VmHWM, Linux), in MB; 0 when unknown.
double peak_memory_mb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  double kb = 0;
  while (status >> key)
    if (key == "VmHWM:" && status >> kb) return kb / 1024;
  return 0;
}

void write_report_if_asked(const CommandLine& cl, const Report& report, io::RunInfo run,
                           std::chrono::steady_clock::time_point start) {
  if (cl.report_path.empty()) return;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_memory_mb = peak_memory_mb();
  io::write_report(report, run, cl.report_path);
}

int info(const CommandLine& cl, const Params& params, Report& report) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<Stage>> stages;
  stages.push_back(std::make_unique<io::ReadStage>(cl.inputs, params, io::HeightPolicy::optional));
  stages.push_back(std::make_unique<repair::CheckStage>());
  CityModel model;
  run_pipeline(stages, model, report);
  for (const InputSummary& s : summarize_inputs(model, report)) {
    std::printf("%s\n  features %zu, polygons %zu, holes %zu, edges %zu, edges < 5 m %zu, area %.1f m2\n",
                s.file.c_str(), s.features, s.polygons, s.holes, s.edges, s.short_edges, s.area);
    std::printf("  local bbox [%.2f %.2f, %.2f %.2f] m\n", s.min_x, s.min_y, s.max_x, s.max_y);
    if (s.with_height)
      std::printf("  height on %zu polygons: min %.2f, median %.2f, max %.2f m\n", s.with_height, s.height_min,
                  s.height_median, s.height_max);
    else
      std::printf("  no usable heights\n");
  }
  const Frame& f = report.frame;
  std::printf("CRS: %s%s%s\n", f.source_crs_name.c_str(), f.geographic ? " (geographic)" : "",
              f.crs_assumed ? " (assumed)" : "");
  std::printf("local frame: %s, origin offset (%.3f, %.3f)\n", f.projected_crs.c_str(), f.origin_x, f.origin_y);
  std::printf("findings:\n");
  print_findings(report, 20);
  write_report_if_asked(cl, report, {"info", {}, 0}, start);
  return exit_ok;
}

void list_errors() {
  std::printf("%-5s %-30s %-8s %s\n", "code", "name", "severity", "meaning");
  for (const CodeInfo& c : all_codes())
    std::printf("%-5d %-30s %-8s %s\n", static_cast<int>(c.code), std::string(c.name).c_str(),
                std::string(severity_name(c.severity)).c_str(), std::string(c.description).c_str());
}

// STEP/IGES files: the solids read back with OpenCASCADE and checked (4xx), and the contacts between them (3xx).
int validate_cad(const CommandLine& cl, const Params& params, Report& report,
                 std::chrono::steady_clock::time_point start) {
  std::size_t solids = 0;
  for (const std::string& path : cl.inputs) {
    io::CadCheck check;
    try {
      check = io::check_cad_file(path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "citymorph: %s\n", e.what());
      return exit_input;
    }
    std::printf("%s: %zu solids, %.6g m3\n", path.c_str(), check.solids, check.volume);
    solids += check.solids;
    for (Finding& f : check.findings) report.findings.push_back(std::move(f));
    // Between solids: their floors as a partition (overlapping solids, T-joints and corner-only contacts between
    // walls, narrow gaps), the numbers being the solids' in the file.
    CityModel floors;
    floors.buildings = std::move(check.floors);
    for (Finding& f : repair::validate_partition(floors, params.snap_tolerance)) {
      f.file = path;
      f.message = path + ": " + std::regex_replace(f.message, std::regex("^buildings"), "solids");
      report.findings.push_back(std::move(f));
    }
  }
  const std::size_t errors = report.error_count();
  std::printf("%zu solids, %zu findings, %zu errors\n", solids, report.findings.size(), errors);
  print_findings(report, 50);
  write_report_if_asked(cl, report, {"validate", {}, 0}, start);
  std::printf(errors ? "INVALID\n" : "VALID\n");
  return errors ? exit_invalid : exit_ok;
}

int validate(const CommandLine& cl, const Params& params, Report& report) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t cad = static_cast<std::size_t>(std::count_if(cl.inputs.begin(), cl.inputs.end(), io::is_cad_input));
  if (cad == cl.inputs.size() && cad > 0) return validate_cad(cl, params, report, start);
  if (cad > 0) throw ParamError("validate: give either footprint files or STEP/IGES files, not both");
  std::vector<std::unique_ptr<Stage>> stages;
  stages.push_back(std::make_unique<io::ReadStage>(cl.inputs, params, io::HeightPolicy::optional));
  stages.push_back(std::make_unique<repair::ValidateStage>(params.snap_tolerance));
  CityModel model;
  run_pipeline(stages, model, report);
  const std::size_t errors = report.error_count();
  std::printf("%zu buildings, %zu findings, %zu errors\n", model.buildings.size(), report.findings.size(), errors);
  print_findings(report, 50);
  write_report_if_asked(cl, report, {"validate", {}, 0}, start);
  std::printf(errors ? "INVALID\n" : "VALID\n");
  return errors ? exit_invalid : exit_ok;
}

// The solids to write: one per building, or (--solids group) one per group sharing walls. A group that cannot be
// one manifold solid is written per building, with a warning naming its buildings and the reason.
std::vector<SolidUnit> plan_and_record_solids(const CityModel& model, const Params& params, Report& report) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<SplitGroup> split;
  std::vector<SolidUnit> plan = plan_solids(model, params.solids == "group", &split);
  StageRecord record{"solids", 0, model_stats(model), {}};
  double solids = 0, grouped = 0, in_groups = 0;
  for (const SolidUnit& unit : plan) {
    solids += unit.grouped ? 1 : unit.buildings.size();
    if (!unit.grouped) continue;
    ++grouped;
    in_groups += unit.buildings.size();
    SolidRecord solid{"group_" + std::to_string(model.buildings[unit.buildings.front()].id), {}};
    for (std::size_t i : unit.buildings) solid.buildings.push_back(model.buildings[i].id);
    report.solids.push_back(std::move(solid));
  }
  for (const SplitGroup& g : split) {
    Finding& f = report.add(Code::solid_group_split, "written one solid per building: " + g.problem);
    for (std::size_t i : g.buildings) f.buildings.push_back(model.buildings[i].id);
  }
  record.counts = {{"solids", solids}, {"group_solids", grouped}, {"buildings_in_groups", in_groups},
                   {"groups_split", static_cast<double>(split.size())}};
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.stages.push_back(record);
  return plan;
}

int convert(const CommandLine& cl, const Params& params, Report& report) {
  const auto start = std::chrono::steady_clock::now();
  if (cl.outputs.empty()) throw ParamError("convert needs at least one -o OUT");
  for (const std::string& out : cl.outputs)
    if (!io::is_footprint_output(out) && !io::is_cad_output(out))
      throw ParamError(out + ": unknown output format (use .geojson .shp .gpkg .step .stp .igs .iges .stl .obj)");
  if (params.step_schema != "ap214" && params.step_schema != "ap203")
    throw ParamError("--step-schema: '" + params.step_schema + "' is not ap214 or ap203");
  if (params.walls != "conforming" && params.walls != "plain")
    throw ParamError("--walls: '" + params.walls + "' is not conforming or plain");
  if (params.solids != "building" && params.solids != "group")
    throw ParamError("--solids: '" + params.solids + "' is not building or group");
  if (params.simplify != "raster" && params.simplify != "dp" && params.simplify != "none")
    throw ParamError("--simplify: '" + params.simplify + "' is not raster, dp or none");
  if (params.repair != "snap" && params.repair != "none")
    throw ParamError("--repair: '" + params.repair + "' is not snap or none");

  std::vector<std::unique_ptr<Stage>> stages;
  stages.push_back(std::make_unique<io::ReadStage>(cl.inputs, params));
  stages.push_back(std::make_unique<repair::SanitizeStage>());
  stages.push_back(std::make_unique<SuppressStage>(params));
  if (params.simplify == "raster") stages.push_back(std::make_unique<raster::SimplifyStage>(raster::raster_options(params)));
  if (params.simplify == "dp") stages.push_back(std::make_unique<repair::DpStage>(params.dp_tolerance));
  if (params.repair == "snap") stages.push_back(std::make_unique<repair::SnapStage>(params.snap_tolerance));
  stages.push_back(std::make_unique<repair::ValidateStage>(params.snap_tolerance));
  CityModel model;
  run_pipeline(stages, model, report);
  print_stages(report);
  std::printf("source features %zu: kept %zu, merged %zu, suppressed %zu, rejected %zu\n", report.sources().size(),
              report.count(FateKind::kept), report.count(FateKind::merged), report.count(FateKind::suppressed),
              report.count(FateKind::rejected));
  if (!report.findings.empty()) {
    std::printf("findings:\n");
    print_findings(report, 10);
  }
  if (model.buildings.empty()) {
    write_report_if_asked(cl, report, {"convert", {}, 0}, start);
    std::fprintf(stderr, "citymorph: no building left to write (all rejected or suppressed)\n");
    return exit_input;
  }
  // Footprints are always written (to inspect in a GIS); solids only from a clean model, unless --force.
  const double remaining = report.stages.back().counts["errors"];
  std::vector<std::string> written;
  std::vector<SolidUnit> plan;
  const std::size_t solids_stage = report.stages.size();
  if (std::any_of(cl.outputs.begin(), cl.outputs.end(), io::is_cad_output)) plan = plan_and_record_solids(model, params, report);
  for (const std::string& out : cl.outputs) {
    if (io::is_cad_output(out)) {
      if (remaining > 0 && !cl.force) {
        std::printf("not written: %s (validation errors remain; --force writes it anyway)\n", out.c_str());
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      io::write_cad(model, plan, out, params.step_schema == "ap203" ? io::StepSchema::ap203 : io::StepSchema::ap214,
                    params.walls == "plain" ? io::Walls::plain : io::Walls::conforming);
      StageRecord w{"write " + out, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                    model_stats(model), {}};
      w.counts["bytes"] = static_cast<double>(std::filesystem::file_size(out));
      report.stages.push_back(w);
    } else {
      io::write_footprints(model, out);
    }
    written.push_back(out);
    if (io::is_cad_output(out) && params.solids == "group")
      std::printf("wrote %s (%zu buildings, %.0f solids)\n", out.c_str(), model.buildings.size(),
                  report.stages[solids_stage].counts["solids"]);
    else
      std::printf("wrote %s (%zu buildings)\n", out.c_str(), model.buildings.size());
  }
  write_report_if_asked(cl, report, {"convert", written, 0}, start);
  if (!cl.report_path.empty()) std::printf("wrote %s\n", cl.report_path.c_str());
  if (remaining > 0) {
    std::printf("validation: %.0f errors remain in the result (see the findings; `citymorph validate` rechecks a file)\n",
                remaining);
    return exit_invalid;
  }
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    if (cl.command == "version") return std::puts("citymorph 0.1.0"), exit_ok;
    if (cl.command == "help" || cl.help) return std::fputs(usage(cl.command).c_str(), stdout), exit_ok;
    if (cl.list_errors) return list_errors(), exit_ok;
    if (cl.inputs.empty()) throw ParamError(cl.command + " needs at least one input file");
    Report report;
    if (!cl.config_path.empty()) io::read_config(cl.config_path, report.params);
    apply_settings(cl, report.params);
    if (cl.command == "info") return info(cl, report.params, report);
    if (cl.command == "validate") return validate(cl, report.params, report);
    return convert(cl, report.params, report);
  } catch (const ParamError& e) {
    std::fprintf(stderr, "citymorph: %s\n", e.what());
    return exit_usage;
  } catch (const io::InputError& e) {
    std::fprintf(stderr, "citymorph: input error: %s\n", e.what());
    return exit_input;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "citymorph: %s\n", e.what());
    return exit_output;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "citymorph: internal error: %s\n", e.what());
    return exit_internal;
  }
}
