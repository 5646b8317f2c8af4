#include "io/report_json.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/geometry_stats.h"
#include "core/wind_rose.h"
#include "io/frame.h"

namespace citymorph::io {
namespace {

using Json = nlohmann::ordered_json;

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json parameters(const Params& params) {
  Json out = Json::object();
  for (const ParamSpec& spec : param_specs()) {
    Json p;
    if (is_numeric(spec))
      p["value"] = optional_number(param_number(params, spec));
    else
      p["value"] = param_text(params, spec);
    if (const auto v = resolved(params, spec)) p["effective"] = *v;  // follows --cluster: the value the stage used
    if (!spec.symbol.empty()) p["symbol"] = spec.symbol;
    if (!spec.unit.empty()) p["unit"] = spec.unit;
    p["stage"] = spec.group;
    out[std::string(spec.name)] = p;
  }
  return out;
}

Json frame_json(const Frame& f) {
  Json j;
  j["source_crs"] = f.source_crs_name;
  j["crs_assumed"] = f.crs_assumed;
  j["geographic_input"] = f.geographic;
  j["projected_crs"] = f.projected_crs;
  if (f.geographic) {
    j["tm_centre_lon"] = f.lon0;
    j["tm_centre_lat"] = f.lat0;
  }
  if (f.unit_to_metre != 1) j["unit_to_metre"] = f.unit_to_metre;
  j["origin_offset"] = {f.origin_x, f.origin_y};
  j["note"] = "local = projected - origin_offset, in metres";
  j["source_crs_wkt"] = f.source_crs_wkt;
  return j;
}

// A study's round or polygonal domain: its centre and radius (local and input CRS), and per direction the frontal
// area, the blockage and the inlet sectors.
Json rose_json(const Rose& r, const FrameTransform& tf) {
  Json j;
  j["shape"] = r.round ? "round" : "polygon";
  j["sectors"] = r.sectors;
  j["facets_per_sector"] = r.facets;
  j["radius"] = r.radius;
  j["centre_local"] = {CGAL::to_double(r.centre.x()), CGAL::to_double(r.centre.y())};
  double sx = 0, sy = 0;
  tf.to_source(r.centre, sx, sy);
  j["centre_input_crs"] = {sx, sy};
  Json directions = Json::array();
  for (const RoseDirection& d : r.directions) {
    Json inlets = Json::array();
    for (int k : d.inlets) inlets.push_back(sector_name(k));
    directions.push_back({{"direction_deg", d.direction}, {"frontal_area_m2", d.frontal_area},
                          {"blockage_ratio", d.blockage}, {"inlets", inlets}});
  }
  j["directions"] = directions;
  return j;
}

Json domain_json(const Domain& d, const Frame& frame) {
  Json j;
  j["wind_direction_deg"] = d.frame.wind_direction;
  j["flow_direction_local"] = {d.frame.ux, d.frame.uy};
  j["case_frame"] =
      "the wind frame: x along the flow, y to its left, z up; x = ux*e + uy*n, y = -uy*e + ux*n for local east e and "
      "north n (local = projected - origin_offset)";
  j["h_max"] = d.h_max;
  j["box"] = {{"x", {d.x0, d.x1}}, {"y", {d.y0, d.y1}}, {"z", {d.z0, d.z1}}};
  j["buildings_extent"] = {{"x", {d.buildings[0], d.buildings[2]}}, {"y", {d.buildings[1], d.buildings[3]}}};
  const FrameTransform tf(frame);
  Json local = Json::array(), source = Json::array();
  for (auto [x, y] : {std::pair{d.x0, d.y0}, {d.x1, d.y0}, {d.x1, d.y1}, {d.x0, d.y1}}) {
    const Point p = d.frame.to_local(Point(x, y));
    local.push_back({p.x(), p.y()});
    double sx = 0, sy = 0;
    tf.to_source(p, sx, sy);
    source.push_back({sx, sy});
  }
  j["corners_local"] = local;
  j["corners_input_crs"] = source;
  j["frontal_area_m2"] = d.frontal_area;
  j["blockage_ratio"] = d.blockage;
  if (d.rose) j["rose"] = rose_json(*d.rose, tf);
  Json rules = Json::object();
  for (const auto& [size, rule] : d.rules) rules[size] = rule;
  j["rules"] = rules;
  const MeshSizes& m = d.mesh;
  j["mesh"] = {{"cell", m.cell},
               {"wall_cell", m.wall_cell},
               {"wall_level", m.wall_level},
               {"background_cells", m.cells},
               {"refinement_box", m.refinement_box},
               {"estimated_cells", m.estimated_cells},
               {"location_in_mesh", m.location_in_mesh}};
  return j;
}

Json stats_json(const ModelStats& s) {
  return Json{{"buildings", s.buildings}, {"edges", s.edges}, {"edges_lt_5m", s.short_edges}, {"area_m2", s.area}};
}

Json finding_json(const Finding& f) {
  Json j;
  j["code"] = static_cast<int>(f.code);
  j["name"] = code_info(f.code).name;
  j["severity"] = severity_name(f.severity);
  if (!f.file.empty()) j["file"] = f.file;
  if (!f.sources.empty()) j["sources"] = f.sources;
  if (!f.buildings.empty()) j["buildings"] = f.buildings;
  if (f.location) j["location"] = {CGAL::to_double(f.location->x()), CGAL::to_double(f.location->y())};
  if (f.measured) j["measured"] = *f.measured;
  if (f.tolerance) j["tolerance"] = *f.tolerance;
  j["message"] = f.message;
  return j;
}

Json source_json(const SourceRecord& s) {
  Json j;
  j["id"] = s.id;
  j["file"] = s.file;
  j["fid"] = s.fid;
  j["fate"] = fate_name(s.overall());
  Json parts = Json::array();
  for (const PartFate& p : s.parts) {
    Json pj;
    pj["fate"] = fate_name(p.kind);
    if (p.building) pj["building"] = *p.building;
    if (!p.rule.empty()) pj["rule"] = p.rule;
    if (p.value) pj["value"] = *p.value;
    if (p.threshold) pj["threshold"] = *p.threshold;
    if (!p.reason.empty()) pj["reason"] = p.reason;
    if (const std::size_t k = parts.size(); k < s.heights.size() && !s.heights[k].source.empty()) {
      const HeightRecord& h = s.heights[k];
      Json hj{{"source", h.source}};
      if (h.metres) hj["metres"] = *h.metres;
      if (h.survey) hj["survey"] = *h.survey;
      if (h.ground) hj["ground"] = *h.ground;
      if (!h.roof.empty()) hj["roof"] = h.roof;
      if (h.samples) hj["samples"] = h.samples, hj["spread"] = h.spread;
      pj["height"] = hj;
    }
    parts.push_back(pj);
  }
  j["parts"] = parts;
  return j;
}

}  // namespace

std::string report_json(const Report& report, const RunInfo& run) {
  Json j;
  j["tool"] = "citymorph";
  j["command"] = run.command;
  Json inputs = Json::array();
  for (const InputRecord& in : report.inputs)
    inputs.push_back({{"path", in.path}, {"layer", in.layer}, {"driver", in.driver}, {"features", in.features},
                      {"crs", in.crs_name}});
  j["inputs"] = inputs;
  Json written = Json::array(), not_written = Json::array();
  for (const OutputRecord& out : report.outputs)
    (out.written ? written : not_written).push_back(out.written ? Json(out.path) : Json{{"path", out.path}, {"why", out.note}});
  j["outputs"] = written;
  if (!not_written.empty()) j["not_written"] = not_written;
  j["parameters"] = parameters(report.params);
  j["frame"] = frame_json(report.frame);
  if (report.domain) j["domain"] = domain_json(*report.domain, report.frame);
  j["counts"] = {{"source_features", report.sources().size()},
                 {"kept", report.count(FateKind::kept)},
                 {"merged", report.count(FateKind::merged)},
                 {"suppressed", report.count(FateKind::suppressed)},
                 {"rejected", report.count(FateKind::rejected)},
                 {"errors", report.error_count()},
                 {"findings", report.findings.size()}};
  Json stages = Json::array();
  for (const StageRecord& s : report.stages) {
    Json sj{{"name", s.name}, {"seconds", s.seconds}, {"after", stats_json(s.after)}};
    if (!s.counts.empty()) sj["counts"] = s.counts;
    if (!s.parts.empty()) sj["parts"] = s.parts;
    stages.push_back(sj);
  }
  j["stages"] = stages;
  if (!report.edits.empty()) {
    Json edits = Json::array();
    for (const EditRecord& e : report.edits)
      edits.push_back({{"edit", e.index},
                       {"op", e.op},
                       {"sources", e.sources},
                       {"fate", std::string(edit_fate_name(e.fate))},
                       {"note", e.note}});
    j["edits"] = edits;
  }
  j["seconds"] = run.seconds;
  if (run.peak_memory_mb > 0) j["peak_memory_mb"] = run.peak_memory_mb;
  std::map<int, std::size_t> by_code;
  for (const Finding& f : report.findings) ++by_code[static_cast<int>(f.code)];
  Json codes = Json::object();
  for (auto [code, n] : by_code)
    codes[std::to_string(code)] = {{"name", code_info(static_cast<Code>(code)).name}, {"count", n}};
  j["findings_by_code"] = codes;
  Json findings = Json::array();
  for (const Finding& f : report.findings) findings.push_back(finding_json(f));
  j["findings"] = findings;
  if (!report.solids.empty()) {
    Json solids = Json::array();
    for (const SolidRecord& s : report.solids) solids.push_back({{"name", s.name}, {"buildings", s.buildings}});
    j["solids"] = solids;
  }
  Json sources = Json::array();
  for (const SourceRecord& s : report.sources()) sources.push_back(source_json(s));
  j["sources"] = sources;
  return j.dump(1);
}

void write_report(const Report& report, const RunInfo& run, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the report");
  out << report_json(report, run) << '\n';
  if (!out) throw std::runtime_error(path + ": writing the report failed");
}

std::vector<std::string> read_config(const std::string& path, Params& params) {
  std::ifstream in(path);
  if (!in) throw ParamError(path + ": cannot read the config file");
  Json j;
  try {
    j = Json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const Json::parse_error& e) {
    throw ParamError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw ParamError(path + ": the config must be a JSON object of parameter names to values");
  std::vector<std::string> problems, set;
  for (const auto& [key, value] : j.items()) {
    const ParamSpec* spec = find_param(key);
    try {
      if (!spec) throw ParamError("unknown parameter '" + key + "'");
      if (value.is_number())
        set_param(params, *spec, value.get<double>());
      else if (value.is_string())
        set_param(params, *spec, value.get<std::string>());
      else
        throw ParamError("'" + key + "' must be a number or a string");
      set.push_back(key);
    } catch (const ParamError& e) {
      problems.push_back(e.what());
    }
  }
  if (!problems.empty()) {
    std::string all = path + ": ";
    for (std::size_t i = 0; i < problems.size(); ++i) all += (i ? "; " : "") + problems[i];
    throw ParamError(all);
  }
  return set;
}

}  // namespace citymorph::io
