// citymorph: the command-line tool. Parses the command line, runs the command's pipeline
// (tools/pipeline/convert_pipeline.h) and prints what it did.
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include <csignal>
#include <thread>

#include <pthread.h>
#include <unistd.h>

#include "io/elevation_survey.h"
#include "io/cityjson_reader.h"
#include "io/ogr_info.h"
#include "io/ogr_reader.h"
#include "tools/cli/command_line.h"
#include "tools/cli/reference.h"
#include "tools/cli/summary.h"
#include "tools/edit/edit_server.h"
#include "tools/edit/edit_session.h"
#include "tools/pipeline/command_run.h"
#include "tools/pipeline/convert_pipeline.h"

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

// The stages that change the model (not the writers), with the model's figures after each.
void print_stages(const Report& report) {
  std::printf("%-10s %10s %10s %12s %9s\n", "stage", "buildings", "edges", "edges<5m", "seconds");
  for (const StageRecord& s : report.stages)
    if (s.name.rfind("write ", 0) != 0)
      std::printf("%-10s %10zu %10zu %12zu %9.3f\n", s.name.c_str(), s.after.buildings, s.after.edges,
                  s.after.short_edges, s.seconds);
}


// Progress on stderr as the command line asks: live on a terminal (or with --progress), a line per stage
// otherwise, nothing with --no-progress or --quiet.
std::unique_ptr<Progress> make_progress(const CommandLine& cl) {
  using Mode = CommandLine::ProgressMode;
  if (cl.progress == Mode::off || (cl.quiet && cl.progress != Mode::on)) return nullptr;
  const bool live = cl.progress == Mode::on || isatty(fileno(stderr));
  return std::make_unique<StreamProgress>(stderr, live);
}

// Each input's layers and fields, with example values, and where heights would come from.
void print_layers(const std::vector<std::string>& inputs, const Params& params) {
  for (const std::string& path : inputs) {
    if (io::is_cityjson_input(path)) {  // no layers: its buildings and their LoDs (the summary below counts them)
      std::printf("%s\n  CityJSON: Buildings and BuildingParts read at --lod %s; heights from their geometry\n",
                  path.c_str(), params.lod.c_str());
      continue;
    }
    std::vector<io::LayerInfo> layers;
    try {
      layers = io::describe_layers(path, params);
    } catch (const InputError& e) {
      throw StageError("read", exit_input, e.what());
    }
    std::printf("%s\n", path.c_str());
    for (const io::LayerInfo& l : layers) {
      const std::string count = l.features >= 0 ? std::to_string(l.features) + " features" : "features counted when read";
      std::printf("  layer %s (%s, %s)%s\n", l.name.c_str(), l.geometry.c_str(), count.c_str(),
                  l.read ? ": the one read" : "");
      std::string empty;  // fields without a value in the features looked at
      for (const io::FieldInfo& f : l.fields) {
        if (f.examples.empty()) {
          empty += (empty.empty() ? "" : ", ") + f.name;
          continue;
        }
        std::string examples;
        for (const std::string& e : f.examples) examples += (examples.empty() ? "" : ", ") + ("'" + e + "'");
        std::printf("    %-24s %-12s %s\n", f.name.c_str(), f.type.c_str(), examples.c_str());
      }
      if (!empty.empty()) std::printf("    no values in the first features: %s\n", empty.c_str());
      if (l.read) std::printf("    heights: %s\n", l.heights.c_str());
    }
  }
}

// The elevation survey's rasters, and how many footprints it gives a height.
void print_survey(const Params& params, const Report& report) {
  const io::ElevationSurvey survey(params);
  std::printf("elevation survey: %s\n", survey.method().c_str());
  for (const io::SurveyRasterInfo& r : survey.describe())
    std::printf("  %s %s: %s, %d x %d pixels of %.3g m, vertical unit %s, x %.3f..%.3f, y %.3f..%.3f\n",
                r.role.c_str(), r.path.c_str(), r.crs.c_str(), r.width, r.height, r.pixel_size,
                r.vertical_unit.c_str(), r.extent[0], r.extent[2], r.extent[1], r.extent[3]);
  std::size_t parts = 0, measured = 0, grounds = 0;
  for (const SourceRecord& s : report.sources())
    for (const HeightRecord& h : s.heights) ++parts, measured += h.survey.has_value(), grounds += h.ground.has_value();
  std::size_t not_covered = 0;
  for (const Finding& f : report.findings) not_covered += f.code == Code::input_survey_not_covered;
  std::printf("  coverage: a survey height for %zu of %zu polygons, a ground for %zu; %zu not covered\n", measured,
              parts, grounds, not_covered);
}

int info(const CommandLine& cl, const Params& params) {
  print_layers(cl.inputs, params);
  CommandRun run(cl.command, cl.reports, info_pipeline(params, cl.inputs), make_progress(cl));
  run.go();
  for (const InputSummary& s : summarize_inputs(run.model, run.report)) {
    std::printf("%s\n  features %zu, polygons %zu, holes %zu, edges %zu, edges < 5 m %zu, area %.1f m2\n",
                s.file.c_str(), s.features, s.polygons, s.holes, s.edges, s.short_edges, s.area);
    std::printf("  local bbox [%.2f %.2f, %.2f %.2f] m\n", s.min_x, s.min_y, s.max_x, s.max_y);
    if (s.with_height)
      std::printf("  height on %zu polygons: min %.2f, median %.2f, max %.2f m\n", s.with_height, s.height_min,
                  s.height_median, s.height_max);
    else
      std::printf("  no usable heights\n");
  }
  if (io::ElevationSurvey::wanted(params)) print_survey(params, run.report);
  const Frame& f = run.report.frame;
  std::printf("CRS: %s%s%s\n", f.source_crs_name.c_str(), f.geographic ? " (geographic)" : "",
              f.crs_assumed ? " (assumed)" : "");
  std::printf("local frame: %s, origin offset (%.3f, %.3f)\n", f.projected_crs.c_str(), f.origin_x, f.origin_y);
  std::printf("findings:\n");
  print_findings(run.report, 20);
  return exit_ok;
}

int validate(const CommandLine& cl, const Params& params) {
  CommandRun run(cl.command, cl.reports, validate_pipeline(params, cl.inputs), make_progress(cl));
  run.go();
  std::size_t solids = 0;
  for (const StageRecord& s : run.report.stages)
    if (s.name.rfind("check ", 0) == 0) {
      std::printf("%s: %.0f solids, %.6g m3\n", s.name.substr(6).c_str(), s.counts.at("solids"), s.counts.at("volume_m3"));
      solids += static_cast<std::size_t>(s.counts.at("solids"));
    }
  const std::size_t errors = run.report.error_count();
  if (run.report.stages.front().name == "read")
    std::printf("%zu buildings, %zu findings, %zu errors\n", run.model.buildings.size(), run.report.findings.size(),
                errors);
  else
    std::printf("%zu solids, %zu findings, %zu errors\n", solids, run.report.findings.size(), errors);
  if (const Frame& f = run.report.frame; run.report.stages.front().name != "read" && !f.projected_crs.empty())
    std::printf("local frame (from the header): %s, origin offset (%.3f, %.3f)\n", f.projected_crs.c_str(), f.origin_x,
                f.origin_y);
  print_findings(run.report, 50);
  std::printf(errors ? "INVALID\n" : "VALID\n");
  return errors ? exit_invalid : exit_ok;
}

int convert(const CommandLine& cl, const Params& params) {
  if (cl.outputs.empty()) throw ParamError("convert needs at least one -o OUT");
  CommandRun run(cl.command, cl.reports, convert_pipeline(params, {cl.inputs, cl.outputs, cl.force}), make_progress(cl));
  const Report& report = run.report;
  try {
    run.go();
  } catch (const StageError&) {
    print_stages(report);
    throw;
  }
  print_stages(report);
  std::printf("source features %zu: kept %zu, merged %zu, suppressed %zu, rejected %zu\n", report.sources().size(),
              report.count(FateKind::kept), report.count(FateKind::merged), report.count(FateKind::suppressed),
              report.count(FateKind::rejected));
  if (!report.findings.empty()) {
    std::printf("findings:\n");
    print_findings(report, 10);
  }
  for (const OutputRecord& out : report.outputs) {
    if (!out.written)
      std::printf("not written: %s (%s)\n", out.path.c_str(), out.note.c_str());
    else if (out.solids && choice<SolidsChoice>(params, &Params::solids) == SolidsChoice::group)
      std::printf("wrote %s (%zu buildings, %zu solids)\n", out.path.c_str(), run.model.buildings.size(), out.solids);
    else
      std::printf("wrote %s (%zu buildings)\n", out.path.c_str(), run.model.buildings.size());
  }
  for (const std::string& r : cl.reports) std::printf("wrote %s\n", r.c_str());
  if (const std::size_t remaining = report.validation_errors.value_or(0)) {
    std::printf("validation: %zu errors remain in the result (see the findings; `citymorph validate` rechecks a file)\n",
                remaining);
    return exit_invalid;
  }
  return exit_ok;
}

// The map editor: one session served on 127.0.0.1 until Ctrl-C (or SIGTERM); every edit is saved as it is made.
int edit(const CommandLine& cl, const Params& params) {
  // The signals are taken by one thread (below), so they are blocked before any other thread starts.
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stops, nullptr);
  EditSession session({cl.inputs, params, cl.out_dir, cl.force});
  EditServer server(session, new_token());
  server.bind(cl.port);
  std::printf("citymorph edit: open %s\n", server.url().c_str());
  std::printf("%zu edits; each one is saved in %s as it is made; Ctrl-C stops\n", session.edits().size(),
              session.edits_path().c_str());
  std::fflush(stdout);
  std::thread watcher([&] {
    int signal = 0;
    sigwait(&stops, &signal);
    server.stop();
  });
  server.serve();
  kill(getpid(), SIGTERM);  // wakes the watcher when the server stopped by itself (it is blocked, so nothing dies)
  watcher.join();
  std::printf("citymorph edit: stopped; %zu edits in %s\n", session.edits().size(), session.edits_path().c_str());
  return exit_ok;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    // --quiet: errors only. Everything but errors goes to stdout, so stdout goes nowhere.
    if (cl.quiet && !std::freopen("/dev/null", "w", stdout)) throw std::runtime_error("--quiet: cannot close stdout");
    if (cl.command == "version") return std::puts("citymorph " CITYMORPH_VERSION), exit_ok;
    if (cl.command == "help" || cl.help) {
      const std::string text = cl.markdown && cl.command == "help" ? reference_markdown() : usage(cl.command);
      return std::fputs(text.c_str(), stdout), exit_ok;
    }
    if (cl.list_errors)
      return std::fputs((cl.markdown ? finding_codes_markdown() : finding_codes_text()).c_str(), stdout), exit_ok;
    if (cl.inputs.empty()) throw ParamError(cl.command + " needs at least one input file");
    const Params params = command_params(cl.config_path, cl.settings);
    if (cl.command == "info") return info(cl, params);
    if (cl.command == "validate") return validate(cl, params);
    if (cl.command == "edit") return edit(cl, params);
    return convert(cl, params);
  } catch (const ParamError& e) {
    std::fprintf(stderr, "citymorph: %s\n", e.what());
    return exit_usage;
  } catch (const StageError& e) {
    const char* kind = e.code() == exit_input ? "input error: " : e.code() == exit_internal ? "internal error: " : "";
    std::fprintf(stderr, "citymorph: %s%s\n", kind, e.what());
    return e.code();
  } catch (const InputError& e) {  // an --edits file
    std::fprintf(stderr, "citymorph: input error: %s\n", e.what());
    return exit_input;
  } catch (const SessionError& e) {
    std::fprintf(stderr, "citymorph: %s\n", e.what());
    return exit_usage;
  } catch (const std::logic_error& e) {
    std::fprintf(stderr, "citymorph: internal error: %s\n", e.what());
    return exit_internal;
  } catch (const std::exception& e) {  // the report could not be written
    std::fprintf(stderr, "citymorph: %s\n", e.what());
    return exit_output;
  }
}
