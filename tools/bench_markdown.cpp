#include "tools/bench_markdown.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <initializer_list>
#include <fstream>
#include <sstream>
#include <thread>

namespace citymorph {
namespace {

using Json = nlohmann::json;

// The value of a "key : value" line of a /proc file.
std::string proc_value(const char* path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? "" : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "";
}

double number(const Json& row, const char* key) {
  return row.contains(key) && row[key].is_number() ? row[key].get<double>() : NAN;
}

// A number with thousands separators and `decimals` places; "-" for none.
std::string fmt(double v, int decimals = 0) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v));
  std::string digits = buf, out;
  const auto dot = digits.find('.');
  const std::string whole = digits.substr(0, dot), rest = dot == std::string::npos ? "" : digits.substr(dot);
  for (std::size_t i = 0; i < whole.size(); ++i) {
    if (i && (whole.size() - i) % 3 == 0) out += ',';
    out += whole[i];
  }
  return (v < 0 ? "-" : "") + out + rest;
}

std::string percent(double ratio) { return std::isnan(ratio) ? "-" : fmt(100 * ratio, 2) + "%"; }

std::string text(const Json& row, const char* key) {
  return row.contains(key) && row[key].is_string() ? row[key].get<std::string>() : "-";
}

std::string yes_no(const Json& row, const char* key) {
  return row.contains(key) && row[key].is_boolean() ? (row[key].get<bool>() ? "yes" : "no") : "-";
}

// One table row: the cells between bars.
std::string row(std::initializer_list<std::string> cells) {
  std::string out = "|";
  for (const std::string& c : cells) out.append(" ").append(c).append(" |");
  return out + '\n';
}

void paper_table(std::ostringstream& os, const Json& rows) {
  os << "## The paper's table\n\nEvery row is one run of the whole `convert` pipeline (read, sanitise, suppress, "
        "simplify, repair, validate, write IGES + STEP + GeoJSON, `--force`) in its own process, at the paper's "
        "parameters. \"input\" is `--simplify none`, \"dp\" is `--simplify dp --dp-tolerance 1`, \"raster\" the "
        "default, \"raster-cluster-off\" `--cluster off`. The symmetric difference is measured by GEOS against the "
        "input run's footprints; defects are the validation errors left. Peak MB is the run's own high-water "
        "mark.\n\n"
        "| dataset | method | buildings | edges | edges < 5 m | IGES kB | STEP kB | sym. diff. | defects | seconds | "
        "peak MB |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Json& r : rows) {
    const bool reference = r["symmetric_difference_ratio"].is_null();  // the input run the others are measured on
    os << row({text(r, "dataset"), text(r, "method"), fmt(number(r, "buildings")), fmt(number(r, "edges")),
               fmt(number(r, "edges_lt_5m")), fmt(number(r, "iges_bytes") / 1024), fmt(number(r, "step_bytes") / 1024),
               reference ? "reference" : percent(number(r, "symmetric_difference_ratio")), fmt(number(r, "defects")),
               fmt(number(r, "seconds"), 2), fmt(number(r, "peak_mb"))});
  }
}

void matched_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Douglas-Peucker at the raster's error\n\nThe DP tolerance bisected (six steps) to each raster run's "
        "symmetric difference.\n\n| dataset | matched to | DP tolerance | DP edges < 5 m | DP sym. diff. | raster "
        "edges < 5 m | raster sym. diff. |\n|---|---|---:|---:|---:|---:|---:|\n";
  for (const Json& r : rows) {
    const std::string method = text(r, "method");  // "dp-<tolerance>"
    const std::string tolerance = method.rfind("dp-", 0) == 0 ? method.substr(3) + " m" : method;
    os << row({text(r, "dataset"), text(r, "matched_to"), tolerance,
               fmt(number(r, "edges_lt_5m")), percent(number(r, "symmetric_difference_ratio")),
               fmt(number(r, "raster_edges_lt_5m")), percent(number(r, "raster_symmetric_difference_ratio"))});
  }
}

void scaling_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Scaling\n\nBoston's first N features (raster, IGES + STEP), the faster of two runs per size.\n\n"
        "| boston part | buildings read | seconds | peak MB |\n|---|---:|---:|---:|\n";
  double exponent = NAN;
  for (const Json& r : rows) {
    if (r.contains("exponent")) {
      exponent = number(r, "exponent");
      continue;
    }
    const double fraction = number(r, "fraction");
    os << row({fraction == 1 ? "all" : "1/" + fmt(1 / fraction), fmt(number(r, "buildings_in")),
               fmt(number(r, "seconds"), 2), fmt(number(r, "peak_mb"))});
  }
  os << "\nFitted exponent (time ~ buildings^k): k = " << fmt(exponent, 2) << ".\n";
}

void speed_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Speed targets\n\nEach run the faster of two processes; peak memory from the run's own report (for "
        "`validate`, its part processes counted at their own peaks).\n\n| run | seconds | other run | target s | "
        "peak MB | target MB | met |\n|---|---:|---:|---:|---:|---:|---|\n";
  for (const Json& r : rows)
    os << row({text(r, "run"), fmt(number(r, "seconds"), 2), fmt(number(r, "other_run_seconds"), 2),
               fmt(number(r, "target_seconds"), 1), fmt(number(r, "peak_mb")), fmt(number(r, "target_mb")),
               yes_no(r, "met")});
}

void case_table(std::ostringstream& os, const Json& rows) {
  os << "\n## The OpenFOAM case\n\nnyc-osm at 16 m background cells, the same mesh settings for the input "
        "(`--simplify none`), Douglas-Peucker at 1 m and the raster stage; then blockMesh, surfaceFeatureExtract, "
        "snappyHexMesh, checkMesh and surfaceCheck. \"r250\" is the 250 m around (-74.0041, 40.7359).\n\n"
        "| extent | method | wall cell | buildings | edges | edges < 5 m | shortest wall | narrowest gap | cells | "
        "snappyHexMesh s | checkMesh failed | max skewness | surface closed |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const Json& r : rows)
    os << row({text(r, "extent"), text(r, "method"), fmt(number(r, "wall_cell")) + " m", fmt(number(r, "buildings")),
               fmt(number(r, "edges")), fmt(number(r, "edges_lt_5m")), fmt(number(r, "shortest_wall"), 2) + " m",
               fmt(number(r, "narrowest_gap"), 2) + " m", fmt(number(r, "cells")), fmt(number(r, "snappy_seconds"), 1),
               fmt(number(r, "failed_checks")), fmt(number(r, "max_skewness"), 2), yes_no(r, "surface_closed")});
}

void heights_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Heights from an elevation survey\n\nnyc-osm-elevation's DSM and DTM against its truth (the "
        "footprints' own heights, 1,509 buildings): citymorph with `--height-source elevation`, and zonal statistics "
        "(a percentile of DSM - DTM at the pixel centres inside each footprint; its ground the DTM's median there). "
        "\"> 1 m\": the share of the buildings off by more than 1 m or without a height. Extra seconds: over the "
        "same run with the height attribute.\n\n| method | flat roofs MAE m | pitched roofs MAE m | > 1 m | "
        "ground MAE m | seconds | extra s | peak MB |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Json& r : rows)
    os << row({text(r, "method"), fmt(number(r, "flat_mae"), 3), fmt(number(r, "pitched_mae"), 3),
               fmt(100 * number(r, "share_off_1m"), 1) + "%", fmt(number(r, "ground_mae"), 3),
               fmt(number(r, "seconds"), 2), r.contains("extra_seconds") ? fmt(number(r, "extra_seconds"), 2) : "-",
               r.contains("peak_mb") ? fmt(number(r, "peak_mb")) : "-"});
}

void fluid_table(std::ostringstream& os, const Json& rows) {
  os << "\n## The fluid volume\n\n`--body fluid` as STEP against the buildings' STEP of the same run; then gmsh "
        "meshing our `fluid.geo` in 3D beside gmsh's own Boolean (the domain box less the buildings of `--body "
        "both`), at the same sizes.\n\n| dataset | solids | buildings STEP s | fluid STEP s | fluid faces | gmsh 3D "
        "of fluid.geo s | elements | gmsh Boolean + 3D s | elements |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto seconds = [](const Json& r, const char* key, const char* ok) {
    return fmt(number(r, key), 1) + (r.value(ok, true) ? "" : " (failed)");
  };
  for (const Json& r : rows)
    os << row({text(r, "dataset"), fmt(number(r, "solids")), fmt(number(r, "buildings_step_seconds"), 2),
               fmt(number(r, "fluid_step_seconds"), 2), fmt(number(r, "fluid_faces")),
               seconds(r, "ours_gmsh_seconds", "ours_gmsh_ok"), fmt(number(r, "ours_elements")),
               seconds(r, "boolean_gmsh_seconds", "boolean_gmsh_ok"), fmt(number(r, "boolean_elements"))});
}

void terrain_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Terrain\n\nnyc-osm on nyc-osm-elevation's DTM (`--terrain dtm --terrain-pad`: the DTM covers the "
        "footprints, not the whole domain), 16 m background and 4 m wall cells. The whole extract's TIN at the default "
        "tolerance (a sixteenth of the background cell) and at 0.25 m; then the 250 m around (-74.0041, 40.7359) "
        "meshed by blockMesh, surfaceFeatureExtract, snappyHexMesh and checkMesh, flat and on the terrain.\n\n"
        "| extent | ground | tolerance m | triangles | largest difference m | terrain stage s | run s | cells | "
        "snappyHexMesh s | Mesh OK |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const Json& r : rows)
    os << row({text(r, "extent"), text(r, "terrain"), r.contains("tolerance") ? fmt(number(r, "tolerance"), 2) : "-",
               r.contains("triangles") ? fmt(number(r, "triangles")) : "-",
               r.contains("max_error") ? fmt(number(r, "max_error"), 3) : "-",
               r.contains("terrain_seconds") ? fmt(number(r, "terrain_seconds"), 2) : "-", fmt(number(r, "seconds"), 2),
               r.contains("cells") ? fmt(number(r, "cells")) : "-",
               r.contains("snappy_seconds") ? fmt(number(r, "snappy_seconds"), 1) : "-",
               r.contains("mesh_ok") ? yes_no(r, "mesh_ok") : "-"});
}

void rose_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Wind rose\n\nA study of 12 wind directions (`--wind-directions 0:360:30`) on nyc-osm's 250 m around "
        "(-74.0041, 40.7359), 16 m background and 4 m wall cells: one round mesh (12 sectors) for every direction, "
        "against a box case per direction (one box meshed for 270 degrees, counted 12 times).\n\n"
        "| domain | meshes | cells | snappyHexMesh s | Mesh OK | the study's snappyHexMesh s |\n"
        "|---|---:|---:|---:|---|---:|\n";
  for (const Json& r : rows)
    os << row({text(r, "domain"), fmt(number(r, "meshes")), r.contains("cells") ? fmt(number(r, "cells")) : "-",
               r.contains("snappy_seconds") ? fmt(number(r, "snappy_seconds"), 1) : "-",
               r.contains("mesh_ok") ? yes_no(r, "mesh_ok") : "-", fmt(number(r, "study_snappy_seconds"), 1)});
}

void editor_table(std::ostringstream& os, const Json& rows) {
  os << "\n## Map editor\n\nAn editing session on the whole of nyc-osm (`citymorph edit`'s, in the benchmark's "
        "process): the time to open it, and each edit's until the page's new data is ready (the run of the pipeline "
        "with the clusters the edit did not change reused, and the page's data). A height change and a deletion of "
        "every 10th building kept. The page's own part (parsing and drawing) is the editor's browser test's: its "
        "median round trip is printed by `ctest -R Editor.browser_nyc-osm -V`.\n\n"
        "| edit | edits | median ms | 90th percentile ms | slowest ms | slowest edit's source |\n"
        "|---|---:|---:|---:|---:|---|\n";
  for (const Json& r : rows) {
    const std::string source = text(r, "max_source");
    os << row({text(r, "edit"), fmt(number(r, "edits")), fmt(number(r, "median_ms")), fmt(number(r, "p90_ms")),
               fmt(number(r, "max_ms")), source.empty() ? std::string("-") : std::string("`") + source + "`"});
  }
}

bool has_rows(const Json& run, const char* key) { return run.contains(key) && !run[key].empty(); }

}  // namespace

Json bench_provenance(int argc, char** argv, const std::string& commit) {
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::string command = "build/citymorph-bench";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  const std::string cpu = proc_value("/proc/cpuinfo", "model name");
  const std::string memory = proc_value("/proc/meminfo", "MemTotal");
  std::ostringstream machine;
  machine << std::thread::hardware_concurrency() << " cores" << (cpu.empty() ? "" : ", " + cpu)
          << (memory.empty() ? "" : ", " + memory + " memory");
  return {{"date", date}, {"machine", machine.str()}, {"commit", commit.empty() ? "unknown" : commit},
          {"command", command}};
}

std::string bench_markdown(const Json& run) {
  std::ostringstream os;
  os << "# Benchmarks\n\nMeasured by one run of the benchmark, which wrote this page:\n\n"
     << "- date: " << run.value("date", "unknown") << "\n- machine: " << run.value("machine", "unknown")
     << "\n- commit: " << run.value("commit", "unknown") << "\n- command: `" << run.value("command", "") << "`\n";
  if (run.contains("note")) os << "- note: " << run["note"].get<std::string>() << "\n";
  os << "\n"
     << "Inputs, with each dataset's options: tools/check/datasets.cpp. Earlier figures are in git and in "
        "CHANGELOG.md.\n\n";
  if (has_rows(run, "rows")) paper_table(os, run["rows"]);
  if (has_rows(run, "dp_matched_to_raster")) matched_table(os, run["dp_matched_to_raster"]);
  if (has_rows(run, "scaling_boston")) scaling_table(os, run["scaling_boston"]);
  if (has_rows(run, "speed")) speed_table(os, run["speed"]);
  if (has_rows(run, "openfoam_case")) case_table(os, run["openfoam_case"]);
  if (has_rows(run, "fluid")) fluid_table(os, run["fluid"]);
  if (has_rows(run, "heights")) heights_table(os, run["heights"]);
  if (has_rows(run, "terrain")) terrain_table(os, run["terrain"]);
  if (has_rows(run, "wind_rose")) rose_table(os, run["wind_rose"]);
  if (has_rows(run, "editor")) editor_table(os, run["editor"]);
  return os.str();
}

}  // namespace citymorph
