// citymorph-bench: the paper's tables on the shared datasets. For each dataset, the full convert pipeline
// (read, sanitise, suppress, simplify, repair, validate, IGES + STEP) with --simplify none (the input),
// dp and raster (clustering on and off), each run as its own process (its peak memory is the VmHWM it reports).
// Prints the rows and writes them as JSON; then a Douglas-Peucker tolerance matched to the raster result's
// symmetric difference, a scaling run on boston, and the speed targets (--only speed).
// Then the OpenFOAM case of nyc-osm for the input, DP and the raster stage, meshed by OpenFOAM (--only case: that alone),
// and the fluid volume of nyc-osm and boston against gmsh's own Boolean (--only fluid); the terrain (--only terrain);
// a wind rose's one round mesh against a box mesh per direction (--only rose); the map editor's edits (--only edit).
//   usage: citymorph-bench [--data DIR] [--out DIR] [--only NAME|scaling|speed|case|fluid|heights|terrain|rose|edit]
//          [--no-scaling]
//          [--no-match] [--try LABEL=ARGS]... [--markdown FILE] [--note TEXT]
//   --markdown FILE writes the run's tables as Markdown (docs/benchmarks.md); citymorph-bench --markdown-from
//   BENCH.json FILE writes them from an earlier run's JSON without running anything. --note TEXT (the JSON's
//   "note") says what the figures need said, such as other work that shared the machine; the page prints it.
#include <ogrsf_frmts.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <memory>
#include <thread>
#include <tuple>
#include <iterator>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/bench_edit.h"
#include "tools/bench_heights.h"
#include "tools/bench_markdown.h"
#include "tools/check/datasets.h"
#include "tools/check/geos_oracle.h"  // the same GEOS symmetric difference the tests use
#include "tools/check/program_run.h"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

using citymorph::check::Dataset;

struct Result {
  std::string dataset, method;
  int exit_code = -1;
  double seconds = 0, peak_mb = 0;
  Json report;
  std::uintmax_t iges_bytes = 0, step_bytes = 0;
  double symdiff = NAN;
};

std::string citymorph_binary;

// Runs citymorph with `args`, its output dropped; returns the exit code, the wall time and the peak resident memory.
int spawn(const std::vector<std::string>& args, double& seconds, double& peak_mb) {
  std::vector<std::string> argv{citymorph_binary};
  argv.insert(argv.end(), args.begin(), args.end());
  const citymorph::check::ProgramRun program = citymorph::check::run_program(argv, "/dev/null");
  seconds = program.seconds, peak_mb = program.peak_mb;
  return program.exit_code;
}

std::vector<std::unique_ptr<OGRPolygon>> read_polygons(const fs::path& path) {
  std::vector<std::unique_ptr<OGRPolygon>> out;
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr));
  if (!ds) return out;
  for (auto& feature : ds->GetLayer(0)) {
    const OGRGeometry* g = feature->GetGeometryRef();
    if (!g || wkbFlatten(g->getGeometryType()) != wkbPolygon) continue;
    // The unsimplified reference still has the input's defects: make each polygon valid for GEOS.
    std::unique_ptr<OGRGeometry> valid(g->MakeValid());
    if (!valid) continue;
    if (wkbFlatten(valid->getGeometryType()) == wkbPolygon) {
      out.emplace_back(valid.release()->toPolygon());
    } else if (auto* c = dynamic_cast<OGRGeometryCollection*>(valid.get())) {
      for (auto* part : c)
        if (wkbFlatten(part->getGeometryType()) == wkbPolygon) out.emplace_back(part->clone()->toPolygon());
    }
  }
  GDALClose(ds);
  return out;
}

double symmetric_difference_ratio(const fs::path& reference, const fs::path& result) {
  const auto d = citymorph::check::symmetric_difference(read_polygons(reference), read_polygons(result));
  return d.area / d.first_area;
}

// `citymorph convert` of the dataset's inputs with its own options, then `extra`.
std::vector<std::string> convert_args(const fs::path& data, const Dataset& d, const std::vector<std::string>& extra) {
  std::vector<std::string> args{"convert"};
  for (const std::string& in : d.inputs) args.push_back((data / in).string());
  const std::vector<std::string> options = citymorph::param_args(d.params);
  args.insert(args.end(), options.begin(), options.end());
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

Result run(const fs::path& data, const fs::path& out, const Dataset& d, const std::string& method,
           const std::vector<std::string>& extra, const fs::path* reference) {
  Result r;
  r.dataset = d.name;
  r.method = method;
  const fs::path dir = out / d.name / method;
  fs::create_directories(dir);
  std::vector<std::string> args = convert_args(data, d, extra);
  for (const char* f : {"city.geojson", "city.igs", "city.step"}) args.insert(args.end(), {"-o", (dir / f).string()});
  args.insert(args.end(), {"--force", "--report", (dir / "report.json").string()});
  r.exit_code = spawn(args, r.seconds, r.peak_mb);
  std::ifstream in(dir / "report.json");
  if (in) r.report = Json::parse(in, nullptr, false);
  // The child's own high-water mark: wait4's figure would include this process's image from before exec.
  if (r.report.is_object() && r.report.contains("peak_memory_mb")) r.peak_mb = r.report["peak_memory_mb"];
  if (fs::exists(dir / "city.igs")) r.iges_bytes = fs::file_size(dir / "city.igs");
  if (fs::exists(dir / "city.step")) r.step_bytes = fs::file_size(dir / "city.step");
  if (reference) r.symdiff = symmetric_difference_ratio(*reference / "city.geojson", dir / "city.geojson");
  return r;
}

Json stats_after(const Result& r, const std::string& stage) {
  if (!r.report.is_object()) return Json::object();
  for (const auto& s : r.report["stages"])
    if (s["name"] == stage) return s["after"];
  return Json::object();
}

Json row(const Result& r) {
  Json j{{"dataset", r.dataset}, {"method", r.method}, {"exit_code", r.exit_code}, {"seconds", r.seconds},
         {"peak_mb", r.peak_mb}, {"iges_bytes", r.iges_bytes}, {"step_bytes", r.step_bytes}};
  const Json out = stats_after(r, "validate");
  j["buildings"] = out.value("buildings", 0);
  j["edges"] = out.value("edges", 0);
  j["edges_lt_5m"] = out.value("edges_lt_5m", 0);
  j["symmetric_difference_ratio"] = std::isnan(r.symdiff) ? Json() : Json(r.symdiff);
  Json stages = Json::object();
  if (r.report.is_object()) {
    for (const auto& s : r.report["stages"]) {
      stages[s["name"].get<std::string>()] = s["seconds"];
      if (s["name"] == "simplify" && s.contains("counts") && s["counts"].contains("hausdorff")) {
        j["hausdorff_m"] = s["counts"]["hausdorff"];
        j["hausdorff_p95_m"] = s["counts"]["hausdorff_p95"];
      }
      if (s["name"] == "validate" && s.contains("counts")) j["defects"] = s["counts"].value("errors", Json());
    }
  }
  j["stage_seconds"] = stages;
  return j;
}

void print_header() {
  std::printf("%-20s %-16s %9s %8s %9s %10s %10s %8s %7s %8s %8s %7s\n", "dataset", "method", "buildings", "edges",
              "edges<5m", "IGES kB", "STEP kB", "symdiff", "defects", "seconds", "peak MB", "exit");
}

void print_row(const Json& j) {
  const double sd = j["symmetric_difference_ratio"].is_null() ? NAN : j["symmetric_difference_ratio"].get<double>();
  std::printf("%-20s %-16s %9d %8d %9d %10.0f %10.0f %7.2f%% %7s %8.2f %8.0f %7d\n",
              j["dataset"].get<std::string>().c_str(), j["method"].get<std::string>().c_str(), j["buildings"].get<int>(),
              j["edges"].get<int>(), j["edges_lt_5m"].get<int>(), j["iges_bytes"].get<double>() / 1024,
              j["step_bytes"].get<double>() / 1024, 100 * sd,
              j.contains("defects") && !j["defects"].is_null() ? std::to_string(j["defects"].get<int>()).c_str() : "-",
              j["seconds"].get<double>(), j["peak_mb"].get<double>(), j["exit_code"].get<int>());
  std::fflush(stdout);
}

// The table: each dataset as the input (--simplify none), DP at 1 m and the raster stage with clustering on and off;
// then, on nyc-osm and boston, DP at the tolerance that matches each raster run's symmetric difference.
// Extra rows asked for with --try "LABEL=ARGS" (ARGS split at spaces), run after each dataset's own.
std::vector<std::pair<std::string, std::vector<std::string>>> tries;
bool match_dp = true;  // --no-match: no Douglas-Peucker bisection

void run_table(const fs::path& data, const fs::path& out, const std::string& only, Json& rows, Json& matched) {
  for (const Dataset& d : citymorph::check::shared_datasets()) {
    if (!only.empty() && d.name != only) continue;  // --only scaling: none of them
    const Result input = run(data, out, d, "input", {"--simplify", "none"}, nullptr);
    const fs::path reference = out / d.name / "input";
    std::vector<Result> results{input};
    results.push_back(run(data, out, d, "dp", {"--simplify", "dp", "--dp-tolerance", "1"}, &reference));
    results.push_back(run(data, out, d, "raster", {}, &reference));
    results.push_back(run(data, out, d, "raster-cluster-off", {"--cluster", "off"}, &reference));
    for (const auto& [label, args] : tries) results.push_back(run(data, out, d, label, args, &reference));
    for (const Result& r : results) {
      rows.push_back(row(r));
      print_row(rows.back());
    }
    if (!match_dp || (d.name != "nyc-osm-valhalla" && d.name != "boston-osgearth")) continue;
    for (std::size_t against : {std::size_t{2}, std::size_t{3}}) {  // bisection on the tolerance
      const Result& raster = results[against];
      double lo = 0.25, hi = 12;
      Result best;
      for (int step = 0; step < 6; ++step) {
        const double mid = std::sqrt(lo * hi);
        char tol[32];
        std::snprintf(tol, sizeof tol, "%.3f", mid);
        best = run(data, out, d, std::string("dp-") + tol, {"--simplify", "dp", "--dp-tolerance", tol}, &reference);
        (best.symdiff < raster.symdiff ? lo : hi) = mid;
      }
      Json m = row(best);
      m["matched_to"] = raster.method;
      m["raster_symmetric_difference_ratio"] = raster.symdiff;
      m["raster_edges_lt_5m"] = row(raster)["edges_lt_5m"];
      matched.push_back(m);
      print_row(m);
    }
  }
}

// Seconds a shell command takes (its output to `log`), and whether it exited 0.
std::pair<double, bool> timed_shell(const std::string& command, const fs::path& log) {
  const citymorph::check::ProgramRun program = citymorph::check::run_shell(command, log.string());
  return {program.seconds, program.exit_code == 0};
}

// Seconds a shell command takes in `dir`, with OpenFOAM's environment; its output to log.<name>.
double foam_step(const fs::path& dir, const std::string& command) {
  const std::string name = command.substr(0, command.find(' '));
  const auto [seconds, ok] =
      timed_shell("cd '" + dir.string() + "' && WM_PROJECT_DIR=/usr/share/openfoam " + command, dir / ("log." + name));
  if (!ok) std::fprintf(stderr, "bench: %s failed in %s\n", command.c_str(), dir.c_str());
  return seconds;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

double number_after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  return at == std::string::npos ? NAN : std::strtod(text.c_str() + at + key.size(), nullptr);
}

// Meshes a written case (blockMesh, surfaceFeatureExtract, snappyHexMesh, checkMesh): `row` gets snappy_seconds,
// cells and mesh_ok; returns checkMesh's log.
std::string mesh_case(const fs::path& cas, Json& row) {
  foam_step(cas, "blockMesh");
  foam_step(cas, "surfaceFeatureExtract");
  row["snappy_seconds"] = foam_step(cas, "snappyHexMesh -overwrite");
  foam_step(cas, "checkMesh");
  const std::string check = slurp(cas / "log.checkMesh");
  row["cells"] = number_after(check, "cells:");
  row["mesh_ok"] = check.find("\nMesh OK.") != std::string::npos;
  return check;
}

// The OpenFOAM case of nyc-osm for the input (--simplify none), DP at 1 m and the raster stage, at the same mesh
// settings: the case written, then meshed by OpenFOAM (blockMesh, surfaceFeatureExtract, snappyHexMesh, checkMesh)
// and its building surface checked by surfaceCheck. Rows: the geometry (edges, shortest wall, narrowest gap), the
// mesh (cells, snappyHexMesh seconds, checkMesh's failed checks, skewness, non-orthogonality), surface closed or not.
Json run_case_table(const fs::path& data, const fs::path& out) {
  std::printf("\nOpenFOAM case on nyc-osm (16 m background cells; wall cells 4 m on the whole extract, 4 and 2 m on "
              "the 250 m around its densest part)\n%-12s %-8s %5s %9s %6s %9s %8s %8s %10s %10s %9s %7s %6s %7s %7s\n",
              "extent", "method", "wall", "buildings", "edges", "edges<5m", "shortest", "gap", "est. cells", "cells",
              "snappy s", "failed", "skew", "nonorth", "closed");
  Json rows = Json::array();
  const Dataset nyc = citymorph::check::shared_dataset("nyc-osm-valhalla");
  const std::vector<std::pair<std::string, std::vector<std::string>>> methods = {
      {"input", {"--simplify", "none"}}, {"dp", {"--simplify", "dp", "--dp-tolerance", "1"}}, {"raster", {}}};
  const std::vector<std::tuple<std::string, std::vector<std::string>, std::string>> settings = {
      {"whole", {}, "4"},
      {"r250", {"--region-center", "-74.0041,40.7359", "--region-radius", "250"}, "4"},
      {"r250", {"--region-center", "-74.0041,40.7359", "--region-radius", "250"}, "2"}};
  for (const auto& [extent, region, wall] : settings)
    for (const auto& [method, flags] : methods) {
      const fs::path dir = out / "case" / (extent + "-" + method + "-" + wall);
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::vector<std::string> args = convert_args(data, nyc, flags);
      args.insert(args.end(), region.begin(), region.end());
      for (const std::string& a : {std::string("--cell-size"), std::string("16"), std::string("--building-cell-size"),
                                   wall, std::string("--force"), std::string("-o"), (dir / "nyc.foam").string(),
                                   std::string("--report"), (dir / "report.json").string()})
        args.push_back(a);
      double seconds = 0, peak = 0;
      const int code = spawn(args, seconds, peak);
      const Json report = Json::parse(slurp(dir / "report.json"), nullptr, false);
      const fs::path cas = dir / "nyc";
      Json row{{"extent", extent}, {"method", method}, {"wall_cell", std::stod(wall)}, {"exit_code", code}};
      if (report.is_object() && report.contains("domain")) {
        for (const auto& st : report["stages"])
          if (st["name"] == "validate") {
            row["buildings"] = st["after"]["buildings"];
            row["edges"] = st["after"]["edges"];
            row["edges_lt_5m"] = st["after"]["edges_lt_5m"];
          } else if (st["name"] == "domain") {
            row["shortest_wall"] = st["counts"]["shortest_wall"];
            row["narrowest_gap"] = st["counts"]["narrowest_gap"];
            row["estimated_cells"] = st["counts"]["estimated_cells"];
          }
        const std::string check = mesh_case(cas, row);
        row["failed_checks"] = check.find("Failed ") == std::string::npos ? 0.0 : number_after(check, "Failed ");
        row["max_skewness"] = number_after(check, "Max skewness = ");
        row["max_non_orthogonality"] = number_after(check, "non-orthogonality Max: ");
        foam_step(cas, "surfaceCheck constant/triSurface/buildings.stl");
        row["surface_closed"] = slurp(cas / "log.surfaceCheck").find("Surface is closed") != std::string::npos;
      }
      auto n = [&](const char* k) { return row.contains(k) && row[k].is_number() ? row[k].get<double>() : NAN; };
      std::printf("%-12s %-8s %5s %9.0f %6.0f %9.0f %8.2f %8.2f %10.0f %10.0f %9.1f %7.0f %6.2f %7.1f %7s\n",
                  extent.c_str(), method.c_str(), wall.c_str(), n("buildings"), n("edges"), n("edges_lt_5m"),
                  n("shortest_wall"), n("narrowest_gap"), n("estimated_cells"), n("cells"), n("snappy_seconds"),
                  n("failed_checks"), n("max_skewness"), n("max_non_orthogonality"),
                  row.value("surface_closed", false) ? "yes" : "no");
      std::fflush(stdout);
      rows.push_back(row);
    }
  return rows;
}

// The fluid volume (--body fluid) against the buildings' STEP of the same run, on nyc-osm and boston: the seconds
// each conversion takes, the fluid's faces; then gmsh meshing our fluid.geo in 3D, beside gmsh's own OpenCASCADE
// Boolean (the domain box less the buildings' solids of --body both) meshed at the same sizes: every point at the
// largest size, so that the geometry alone refines. The mesh is coarse, a CAD check, not a CFD mesh; each gmsh run is
// stopped after `gmsh_limit` seconds.
// One function: the two conversions, the gmsh script written for the Boolean and both gmsh runs share one
// dataset's folder, sizes and report; each step is a few lines.
Json run_fluid_table(const fs::path& data, const fs::path& out) {
  struct Setting {
    std::string dataset;
    double size_min, size_max;
    int gmsh_limit;
  };
  const std::vector<Setting> settings = {{"nyc-osm-valhalla", 5, 50, 1200}, {"boston-osgearth", 10, 200, 1200}};
  std::printf("\nfluid volume (STEP, westerly wind, domain 5,5,15,6 H) and gmsh (3D, sizes min-max m, stopped after "
              "%d s)\n%-18s %6s %10s %9s %7s %9s %8s %10s %10s %10s\n",
              settings[0].gmsh_limit, "dataset", "solids", "bldg STEP", "fluid s", "faces", "sizes", "ours s",
              "ours tets", "Boolean s", "Bool tets");
  Json rows = Json::array();
  for (const Setting& st : settings) {
    const Dataset d = citymorph::check::shared_dataset(st.dataset);
    const fs::path dir = out / "fluid" / d.name;
    fs::remove_all(dir);
    fs::create_directories(dir / "both");
    auto convert = [&](const std::vector<std::string>& extra, double& seconds) {
      double peak = 0;
      return spawn(convert_args(data, d, extra), seconds, peak);
    };
    double buildings_s = 0, fluid_s = 0, both_s = 0;
    Json row{{"dataset", d.name}};
    row["buildings_exit"] = convert({"-o", (dir / "buildings.step").string()}, buildings_s);
    row["fluid_exit"] = convert({"--body", "fluid", "-o", (dir / "fluid.step").string(), "--report",
                                 (dir / "fluid.json").string()},
                                fluid_s);
    convert({"--body", "both", "-o", (dir / "both" / "both.step").string()}, both_s);
    row["buildings_step_seconds"] = buildings_s;
    row["fluid_step_seconds"] = fluid_s;
    const Json report = Json::parse(slurp(dir / "fluid.json"), nullptr, false);
    double faces = NAN, solids = NAN;
    if (report.is_object())
      for (const auto& stage : report["stages"]) {
        if (stage["name"] == "write " + (dir / "fluid.step").string()) faces = stage["counts"].value("fluid_faces", NAN);
        if (stage["name"] == "solids") solids = stage["counts"].value("solids", NAN);
      }
    row["fluid_faces"] = faces;
    row["solids"] = solids;
    const std::string sizes = "Mesh.MeshSizeMin = " + std::to_string(st.size_min) +
                              ";\nMesh.MeshSizeMax = " + std::to_string(st.size_max) + ";\n";
    const std::string limit = "timeout " + std::to_string(st.gmsh_limit) + " gmsh ";
    // Ours: the script written beside the fluid, its sizes overridden.
    std::ofstream(dir / "ours.geo") << "Include \"fluid.geo\";\n"
                                    << sizes << "MeshSize{ PointsOf{ Volume{fluid}; } } = " << st.size_max << ";\n";
    const auto [ours_s, ours_ok] = timed_shell("cd '" + dir.string() + "' && " + limit + "ours.geo -3 -o ours.msh",
                                               dir / "log.ours");
    // gmsh's Boolean: the domain box less the buildings of --body both (the same wind frame; the fluid, last, dropped).
    if (report.is_object() && report.contains("domain")) {
      const Json& box = report["domain"]["box"];
      std::ofstream(dir / "both" / "boolean.geo")
          << "SetFactory(\"OpenCASCADE\");\nGeometry.OCCScaling = 0.001;\nv() = ShapeFromFile(\"both.step\");\n"
          << "Recursive Delete{ Volume{v(#v() - 1)}; }\nb() = v({0 : #v() - 2});\n"
          << "box = newv;\nBox(box) = {" << box["x"][0] << ", " << box["y"][0] << ", " << box["z"][0] << ", "
          << box["x"][1].get<double>() - box["x"][0].get<double>() << ", "
          << box["y"][1].get<double>() - box["y"][0].get<double>() << ", "
          << box["z"][1].get<double>() - box["z"][0].get<double>() << "};\n"
          << "f() = BooleanDifference{ Volume{box}; Delete; }{ Volume{b()}; Delete; };\n"
          << "Printf(\"citymorph boolean volumes: %g\", #f());\n"
          << sizes << "MeshSize{ PointsOf{ Volume{f()}; } } = " << st.size_max << ";\n";
    }
    const auto [bool_s, bool_ok] = timed_shell(
        "cd '" + (dir / "both").string() + "' && " + limit + "boolean.geo -3 -o boolean.msh", dir / "log.boolean");
    auto mesh_tets = [&](const fs::path& log, bool ok) -> double {
      // gmsh 4.8 ends with "Info    : N nodes M elements"; NAN when it did not finish.
      const std::string text = slurp(log);
      const auto at = text.rfind(" elements");
      if (!ok || at == std::string::npos) return NAN;
      const auto start = text.rfind(' ', at - 1);
      return std::strtod(text.c_str() + start + 1, nullptr);
    };
    row["gmsh_sizes"] = {st.size_min, st.size_max};
    row["ours_gmsh_seconds"] = ours_s;
    row["ours_gmsh_ok"] = ours_ok && slurp(dir / "log.ours").find("Error") == std::string::npos;
    row["ours_elements"] = mesh_tets(dir / "log.ours", ours_ok);
    row["boolean_gmsh_seconds"] = bool_s;
    row["boolean_gmsh_ok"] = bool_ok && slurp(dir / "log.boolean").find("Error") == std::string::npos;
    row["boolean_elements"] = mesh_tets(dir / "log.boolean", bool_ok);
    const std::string sizes_text = std::to_string(int(st.size_min)) + "-" + std::to_string(int(st.size_max));
    std::printf("%-18s %6.0f %10.2f %9.2f %7.0f %9s %8.1f%s %10.0f %10.1f%s %10.0f\n", d.name.c_str(), solids,
                buildings_s, fluid_s, faces, sizes_text.c_str(), ours_s, row["ours_gmsh_ok"].get<bool>() ? " " : "!",
                row["ours_elements"].get<double>(), bool_s, row["boolean_gmsh_ok"].get<bool>() ? " " : "!",
                row["boolean_elements"].get<double>());
    std::fflush(stdout);
    rows.push_back(row);
  }
  return rows;
}

// A wind-rose study of nyc-osm's 250 m around its densest part, 12 directions, 16 m background and 4 m wall cells:
// one round mesh for all of them against one box mesh (for 270 degrees), which a study of box cases makes 12 times.
Json run_rose_table(const fs::path& data, const fs::path& out) {
  std::printf("\nwind rose on nyc-osm r250 (12 directions; 16 m background cells, 4 m wall cells)\n%-8s %10s %10s %9s "
              "%8s %14s\n", "domain", "meshes", "cells", "snappy s", "Mesh OK", "study mesh s");
  Json rows = Json::array();
  const Dataset nyc = citymorph::check::shared_dataset("nyc-osm-valhalla");
  for (const std::string& shape : {std::string("round"), std::string("box")}) {
    const fs::path dir = out / "rose" / shape;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::vector<std::string> args = convert_args(data, nyc, {});
    for (const char* a : {"--region-center", "-74.0041,40.7359", "--region-radius", "250", "--cell-size", "16",
                          "--building-cell-size", "4", "--force", "--domain-shape"})
      args.push_back(a);
    args.push_back(shape);
    if (shape == "round") args.insert(args.end(), {"--wind-directions", "0:360:30"});
    args.insert(args.end(), {"-o", (dir / "nyc.foam").string()});
    double seconds = 0, peak = 0;
    const int code = spawn(args, seconds, peak);
    Json row{{"domain", shape}, {"exit_code", code}, {"meshes", shape == "round" ? 1 : 12}};
    if (code == 0) mesh_case(dir / "nyc", row);
    auto n = [&](const char* k) { return row.contains(k) && row[k].is_number() ? row[k].get<double>() : NAN; };
    row["study_snappy_seconds"] = n("snappy_seconds") * row["meshes"].get<double>();
    std::printf("%-8s %10.0f %10.0f %9.1f %8s %14.1f\n", shape.c_str(), n("meshes"), n("cells"), n("snappy_seconds"),
                row.contains("mesh_ok") ? (row["mesh_ok"].get<bool>() ? "yes" : "NO") : "-", n("study_snappy_seconds"));
    std::fflush(stdout);
    rows.push_back(row);
  }
  return rows;
}

// The terrain (nyc-osm on nyc-osm-elevation's DTM, padded beyond it): the whole extract's TIN at two tolerances
// (triangles, the terrain stage's seconds, the largest difference left), then the 250 m around its densest part
// meshed by OpenFOAM at 16 m background and 4 m wall cells, flat and on the terrain.
Json run_terrain_table(const fs::path& data, const fs::path& out) {
  std::printf("\nterrain on nyc-osm (its DTM; 16 m background cells, 4 m wall cells)\n%-8s %-10s %10s %10s %9s %9s "
              "%10s %9s %8s\n", "extent", "terrain", "tolerance", "triangles", "stage s", "max err", "cells",
              "snappy s", "Mesh OK");
  Json rows = Json::array();
  const Dataset nyc = citymorph::check::shared_dataset("nyc-osm-valhalla");
  const std::string dtm = (data / "nyc-osm-elevation/dtm.tif").string();
  const std::vector<std::string> region{"--region-center", "-74.0041,40.7359", "--region-radius", "250"};
  struct Setting {
    std::string extent, terrain, tolerance;  // tolerance "": the default
    bool mesh;
  };
  for (const Setting& st : {Setting{"whole", "dtm", "", false}, Setting{"whole", "dtm", "0.25", false},
                            Setting{"r250", "flat", "", true}, Setting{"r250", "dtm", "", true}}) {
    const fs::path dir = out / "terrain" / (st.extent + "-" + st.terrain + "-" + (st.tolerance.empty() ? "default" : st.tolerance));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::vector<std::string> args = convert_args(data, nyc, {});
    if (st.extent == "r250") args.insert(args.end(), region.begin(), region.end());
    for (const std::string& a : {std::string("--cell-size"), std::string("16"), std::string("--building-cell-size"),
                                 std::string("4"), std::string("--force"), std::string("--report"),
                                 (dir / "report.json").string()})
      args.push_back(a);
    if (st.terrain == "dtm")
      for (const std::string& a : {std::string("--terrain"), std::string("dtm"), std::string("--dtm"), dtm,
                                   std::string("--terrain-pad")})
        args.push_back(a);
    if (!st.tolerance.empty()) args.insert(args.end(), {std::string("--terrain-tolerance"), st.tolerance});
    args.insert(args.end(), {std::string("-o"), (dir / (st.mesh ? "nyc.foam" : "nyc.stl")).string()});
    double seconds = 0, peak = 0;
    const int code = spawn(args, seconds, peak);
    const Json report = Json::parse(slurp(dir / "report.json"), nullptr, false);
    Json row{{"extent", st.extent}, {"terrain", st.terrain}, {"exit_code", code}, {"seconds", seconds}};
    if (report.is_object())
      for (const auto& stage : report["stages"])
        if (stage["name"] == "terrain") {
          row["triangles"] = stage["counts"]["triangles"];
          row["tolerance"] = stage["counts"]["tolerance"];
          row["max_error"] = stage["counts"]["max_error"];
          row["relief"] = stage["counts"]["relief"];
          row["terrain_seconds"] = stage["seconds"];
        }
    if (st.mesh && code == 0) {
      mesh_case(dir / "nyc", row);
    }
    auto n = [&](const char* k) { return row.contains(k) && row[k].is_number() ? row[k].get<double>() : NAN; };
    std::printf("%-8s %-10s %10.3f %10.0f %9.2f %9.3f %10.0f %9.1f %8s\n", st.extent.c_str(), st.terrain.c_str(),
                n("tolerance"), n("triangles"), n("terrain_seconds"), n("max_error"), n("cells"), n("snappy_seconds"),
                row.contains("mesh_ok") ? (row["mesh_ok"].get<bool>() ? "yes" : "NO") : "-");
    std::fflush(stdout);
    rows.push_back(row);
  }
  return rows;
}

// Issue 18's targets: the runs users make most, each the faster of two processes, against its time and memory.
// The raw boston STEP the last run validates is the one the raw boston run wrote.
Json run_speed_table(const fs::path& data, const fs::path& out) {
  std::printf("\nspeed targets (faster of 2 runs; peak MB from the run's own report)\n");
  std::printf("%-44s %9s %9s %9s %9s %8s %8s\n", "run", "seconds", "2nd run", "target s", "peak MB", "target", "met");
  struct Target {
    std::string name, dataset, method;
    std::vector<std::string> extra;
    double seconds, mb;  // mb 0: no memory target
  };
  const std::vector<Target> targets{
      {"nyc-osm full pipeline, IGES + STEP + GeoJSON", "nyc-osm-valhalla", "speed-raster", {}, 1.0, 0},
      {"boston (STORY_HT_ > 0)", "boston-osgearth", "speed-raster", {}, 5.0, 500},
      {"hancock, 4 tiles", "hancock-ms", "speed-raster", {}, 8.0, 0},
      {"raw boston --simplify none", "boston-osgearth", "speed-input", {"--simplify", "none"}, 8.0, 0},
  };
  Json table = Json::array();
  auto report = [&](const std::string& name, double seconds, double second, double target_s, double peak_mb,
                    double target_mb, int exit_code) {
    const bool met = exit_code == 0 && seconds <= target_s && (target_mb <= 0 || peak_mb <= target_mb);
    std::printf("%-44s %9.2f %9.2f %9.1f %9.0f %8s %8s\n", name.c_str(), seconds, second, target_s, peak_mb,
                target_mb > 0 ? std::to_string(static_cast<int>(target_mb)).c_str() : "-", met ? "yes" : "NO");
    std::fflush(stdout);
    table.push_back({{"run", name}, {"seconds", seconds}, {"other_run_seconds", second}, {"target_seconds", target_s},
                     {"peak_mb", peak_mb}, {"target_mb", target_mb > 0 ? Json(target_mb) : Json()},
                     {"exit_code", exit_code}, {"met", met}});
  };
  for (const Target& t : targets) {
    const Dataset d = citymorph::check::shared_dataset(t.dataset);
    Result a = run(data, out, d, t.method, t.extra, nullptr);
    Result b = run(data, out, d, t.method, t.extra, nullptr);
    if (b.seconds < a.seconds) std::swap(a, b);
    report(t.name, a.seconds, b.seconds, t.seconds, a.peak_mb, t.mb, std::max(a.exit_code, b.exit_code));
  }
  // `citymorph validate` of the raw boston STEP just written.
  const fs::path step = out / "boston-osgearth" / "speed-input" / "city.step";
  const fs::path json = out / "boston-osgearth" / "speed-validate.json";
  double best = INFINITY, second = INFINITY, best_mb = 0;
  int worst_exit = 0;
  for (int k = 0; k < 2; ++k) {
    double seconds = 0, peak = 0;
    const int code = spawn({"validate", step.string(), "--report", json.string()}, seconds, peak);
    std::ifstream in(json);
    const Json rep = in ? Json::parse(in, nullptr, false) : Json();
    if (rep.is_object() && rep.contains("peak_memory_mb")) peak = rep["peak_memory_mb"];
    worst_exit = std::max(worst_exit, code);
    if (seconds < best) second = best, best = seconds, best_mb = peak;
    else second = std::min(second, seconds);
  }
  report("validate raw boston's STEP", best, second, 60, best_mb, 1000, worst_exit);
  return table;
}

// Boston's first N features (1/8, 1/4, 1/2, all) with the raster stage, the faster of two runs each, and the
// exponent of time ~ buildings^k fitted to them.
Json run_scaling(const fs::path& data, const fs::path& out) {
  std::printf("\nscaling on boston (first N features with STORY_HT_ > 0, raster, IGES + STEP, faster of 2 runs)\n");
  Json scale = Json::array();
  std::vector<double> xs, ys;
  for (int part : {8, 4, 2, 1}) {
    Dataset d = citymorph::check::shared_dataset("boston-osgearth");
    d.name = "boston-1of" + std::to_string(part);
    d.params.where = "STORY_HT_ > 0 AND FID < " + std::to_string(22192 / part);
    // The faster of two runs: the machine's own noise is not the code's scaling.
    Result r = run(data, out, d, "raster", {}, nullptr);
    if (const Result again = run(data, out, d, "raster", {}, nullptr); again.seconds < r.seconds) r = again;
    Json j = row(r);
    j["fraction"] = 1.0 / part;
    const Json read = stats_after(r, "read");
    j["buildings_in"] = read.value("buildings", 0);
    scale.push_back(j);
    xs.push_back(std::log(read.value("buildings", 1)));
    ys.push_back(std::log(r.seconds));
    std::printf("  1/%d: %d buildings in, %.2f s, %.0f MB\n", part, read.value("buildings", 0), r.seconds, r.peak_mb);
  }
  const double n = static_cast<double>(xs.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) sx += xs[i], sy += ys[i], sxx += xs[i] * xs[i], sxy += xs[i] * ys[i];
  const double exponent = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("  fitted exponent (time ~ buildings^k): k = %.2f\n", exponent);
  scale.push_back({{"exponent", exponent}});
  return scale;
}

}  // namespace

// One function: the options read, then each table run in turn and written to the one JSON and Markdown.
int main(int argc, char** argv) {
  citymorph_binary = (fs::canonical("/proc/self/exe").parent_path() / "citymorph").string();
  fs::path data = citymorph::check::shared_data_dir();
  fs::path out = fs::temp_directory_path() / "citymorph-bench";
  std::string only;
  bool scaling = true;
  fs::path markdown;
  std::string note;
  if (argc == 4 && std::string(argv[1]) == "--markdown-from") {
    std::ifstream in(argv[2]);
    const Json run = Json::parse(in, nullptr, false);
    if (!in || run.is_discarded()) return std::fprintf(stderr, "bench: cannot read %s as JSON\n", argv[2]), 2;
    std::ofstream(argv[3]) << citymorph::bench_markdown(run);
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) data = argv[++i];
    else if (a == "--markdown" && i + 1 < argc) markdown = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else if (a == "--note" && i + 1 < argc) note = argv[++i];
    else if (a == "--no-scaling") scaling = false;
    else if (a == "--no-match") match_dp = false;
    else if (a == "--try" && i + 1 < argc && std::string(argv[i + 1]).find('=') != std::string::npos) {
      const std::string t = argv[++i];
      std::vector<std::string> args;
      std::istringstream words(t.substr(t.find('=') + 1));
      for (std::string w; words >> w;) args.push_back(w);
      tries.emplace_back(t.substr(0, t.find('=')), args);
    } else {
      std::fprintf(stderr, "usage: citymorph-bench [--data DIR] [--out DIR] [--only NAME|scaling|speed|case|fluid|heights|terrain|rose|edit]\n"
                           "       [--no-scaling]\n"
                           "       [--no-match] (no DP tolerance bisection)\n"
                           "       [--try LABEL=ARGS]...  (rows run with these convert arguments after each dataset's own)\n"
                           "       [--markdown FILE]  (the tables as Markdown, e.g. docs/benchmarks.md)\n"
                           "       [--note TEXT]  (printed under the page's header: what shared the machine, ...)\n"
                           "   or: citymorph-bench --markdown-from BENCH.json FILE\n");
      return 2;
    }
  }
  // The commit measured: git describe of the source tree the bench was built from.
  fs::create_directories(out);
  timed_shell("git -C '" CITYMORPH_SOURCE_DIR "' describe --always --dirty", out / "commit.log");
  std::string commit = slurp(out / "commit.log");
  commit = commit.substr(0, commit.find('\n'));
  Json provenance = citymorph::bench_provenance(argc, argv, commit);
  if (!note.empty()) provenance["note"] = note;
  GDALAllRegister();
  Json rows = Json::array(), matched = Json::array(), scale = Json::array(), cases = Json::array();
  if (only != "case" && only != "fluid" && only != "speed" && only != "heights" && only != "terrain" && only != "rose" &&
      only != "edit") {
    print_header();
    run_table(data, out, only, rows, matched);
  }
  if (scaling && (only.empty() || only == "boston-osgearth" || only == "scaling")) scale = run_scaling(data, out);
  Json speed = Json::array();
  if (only.empty() || only == "speed") speed = run_speed_table(data, out);
  if (only.empty() || only == "case") cases = run_case_table(data, out);
  Json fluid = Json::array();
  if (only.empty() || only == "fluid") fluid = run_fluid_table(data, out);
  Json heights = Json::array();
  if (only.empty() || only == "heights") heights = citymorph::run_heights_table(data, out, spawn);
  Json terrain = Json::array();
  if (only.empty() || only == "terrain") terrain = run_terrain_table(data, out);
  Json rose = Json::array();
  if (only.empty() || only == "rose") rose = run_rose_table(data, out);
  Json editor = Json::array();
  if (only.empty() || only == "edit") editor = citymorph::run_edit_table(data, out);
  Json all{{"rows", rows}, {"dp_matched_to_raster", matched}, {"scaling_boston", scale}, {"speed", speed},
                 {"openfoam_case", cases},
                 {"fluid", fluid},
                 {"heights", heights},
                 {"terrain", terrain},
                 {"wind_rose", rose},
                 {"editor", editor},
                 {"cores", std::thread::hardware_concurrency()}};
  all.update(provenance);
  std::ofstream(out / "bench.json") << all.dump(2) << "\n";
  std::printf("\nJSON: %s\n", (out / "bench.json").c_str());
  if (!markdown.empty()) {
    std::ofstream(markdown) << citymorph::bench_markdown(all);
    std::printf("Markdown: %s\n", markdown.c_str());
  }
  return 0;
}
