#include "io/html_report.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/finding_codes.h"
#include "io/html_report_template.h"  // generated from io/html_report.html (io/CMakeLists.txt)

namespace citymorph::io {
namespace {

// Inside a <script> element no text may close it.
std::string script_safe(const std::string& data) {
  std::string safe;
  safe.reserve(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i] == '<' && i + 1 < data.size() && data[i + 1] == '/') safe += "<\\";
    else safe += data[i];
  }
  return safe;
}

using Json = nlohmann::ordered_json;

// Edge lengths are binned at these bounds (metres); the last bin is open.
constexpr double kBins[] = {0.5, 1, 2, 5, 10, 20, 50};

std::vector<std::size_t> edge_histogram(const CityModel& m) {
  std::vector<std::size_t> counts(std::size(kBins) + 1, 0);
  auto add_ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Point& a = r[i];
      const Point& b = r[(i + 1) % r.size()];
      const double len = std::hypot(CGAL::to_double(b.x() - a.x()), CGAL::to_double(b.y() - a.y()));
      std::size_t k = 0;
      while (k < std::size(kBins) && len >= kBins[k]) ++k;
      ++counts[k];
    }
  };
  for (const Building& b : m.buildings) {
    for_each_ring(b.footprint, add_ring);
  }
  return counts;
}

// A ring as centimetre integers: the first vertex, then differences (short numbers keep big cities small).
void append_ring(std::string& out, const Ring& r) {
  out += '[';
  long long px = 0, py = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const long long x = std::llround(CGAL::to_double(r[i].x()) * 100), y = std::llround(CGAL::to_double(r[i].y()) * 100);
    if (i) out += ',';
    out += std::to_string(x - px);
    out += ',';
    out += std::to_string(y - py);
    px = x;
    py = y;
  }
  out += ']';
}

char fate_letter(const PartFate& f) {
  switch (f.kind) {
    case FateKind::kept: return 'k';
    case FateKind::merged: return f.rule == "feature-size" ? 'a' : 'm';
    case FateKind::suppressed: return 's';
    case FateKind::rejected: return 'r';
  }
  return 'k';
}

// The buildings as JSON text: [[id, height, [source indices], fate letters, [rings], [parts]], ...]; fates are the
// parts'; parts: each source's polygon part (the editor's vertex edits name it).
std::string buildings_text(const CityModel& m, const Report& report, const std::map<std::string, std::size_t>& index) {
  std::string out = "[";
  for (std::size_t i = 0; i < m.buildings.size(); ++i) {
    const Building& b = m.buildings[i];
    if (i) out += ",\n";
    std::ostringstream head;
    head.precision(10);
    head << '[' << b.id << ',' << b.height << ",[";
    std::string fates, parts;
    for (std::size_t k = 0; k < b.sources.size(); ++k) {
      if (k) parts += ',';
      parts += std::to_string(b.sources[k].part);
      const auto it = index.find(b.sources[k].feature);
      head << (k ? "," : "") << (it == index.end() ? -1 : static_cast<long long>(it->second));
      const SourceRecord& s = report.source(b.sources[k].feature);
      const std::size_t part = static_cast<std::size_t>(b.sources[k].part);
      fates += part < s.parts.size() ? fate_letter(s.parts[part]) : 'k';
    }
    head << "],\"" << fates << "\",[";
    out += head.str();
    append_ring(out, b.footprint.outer_boundary());
    for (const Ring& h : b.footprint.holes()) {
      out += ',';
      append_ring(out, h);
    }
    out += "],[";
    out += parts;
    out += "]]";
  }
  return out + "]";
}

}  // namespace

std::string html_report_data(const Report& report, const RunInfo& run, const CityModel& input,
                             const CityModel& output) {
  Json meta;
  meta["command"] = run.command;
  meta["seconds"] = run.seconds;
  meta["peak_memory_mb"] = run.peak_memory_mb;
  meta["crs"] = report.frame.source_crs_name;
  meta["origin_offset"] = {report.frame.origin_x, report.frame.origin_y};
  Json files = Json::array();
  for (const InputRecord& in : report.inputs) files.push_back({{"path", in.path}, {"layer", in.layer}, {"driver", in.driver}, {"features", in.features}});
  meta["inputs"] = files;
  Json outputs = Json::array();
  for (const OutputRecord& o : report.outputs)
    outputs.push_back({{"path", o.path}, {"written", o.written}, {"bytes", o.bytes}, {"solids", o.solids}, {"note", o.note}});
  meta["outputs"] = outputs;
  Json edits = Json::array();
  for (const EditRecord& e : report.edits)
    edits.push_back({e.index, e.op, e.sources, std::string(edit_fate_name(e.fate)), e.note});
  meta["edits"] = edits;
  meta["counts"] = {{"sources", report.sources().size()},      {"kept", report.count(FateKind::kept)},
                    {"merged", report.count(FateKind::merged)}, {"suppressed", report.count(FateKind::suppressed)},
                    {"rejected", report.count(FateKind::rejected)}};

  Json params = Json::array();
  for (const ParamSpec& spec : param_specs()) {
    std::string value = param_text(report.params, spec);
    if (const auto v = resolved(report.params, spec); value.empty() && v)
      value = format_number(*v);  // the value the stage used, by --cluster
    params.push_back({spec.name, value, spec.symbol, spec.unit, spec.help});
  }

  for (const StageRecord& s : report.stages)
    if (s.name == "terrain")
      meta["terrain"] = {{"triangles", s.counts.at("triangles")}, {"relief", s.counts.at("relief")},
                         {"tolerance", s.counts.at("tolerance")}, {"buffer", s.counts.at("buffer")}};
  Json stages = Json::array();
  for (const StageRecord& s : report.stages)
    stages.push_back({s.name, s.seconds, s.after.buildings, s.after.edges, s.after.short_edges, s.after.area});

  // Sources: [id, fate of the whole feature, [per part: fate letter, building or -1, rule, reason, height]]; the
  // height is null or [source, metres, the survey's, ground, roof kind, samples] (null where unknown).
  std::map<std::string, std::size_t> index;
  Json sources = Json::array();
  auto optional = [](const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); };
  for (const SourceRecord& s : report.sources()) {
    index[s.id] = sources.size();
    Json parts = Json::array();
    for (const PartFate& f : s.parts) {
      const std::size_t k = parts.size();
      Json height(nullptr);
      if (k < s.heights.size() && !s.heights[k].source.empty()) {
        const HeightRecord& h = s.heights[k];
        height = {h.source, optional(h.metres), optional(h.survey), optional(h.ground), h.roof, h.samples};
      }
      parts.push_back({std::string(1, fate_letter(f)), f.building ? *f.building : -1, f.rule, f.reason, height});
    }
    sources.push_back({s.id, std::string(fate_name(s.overall())), parts});
  }

  Json findings = Json::array();
  for (const Finding& f : report.findings) {
    Json where = f.location ? Json{CGAL::to_double(f.location->x()), CGAL::to_double(f.location->y())} : Json(nullptr);
    findings.push_back({static_cast<int>(f.code), std::string(code_info(f.code).name), std::string(severity_name(f.severity)),
                        f.message, where, f.buildings, f.sources, f.file});
  }

  Json hist;
  hist["bounds"] = Json(std::vector<double>(std::begin(kBins), std::end(kBins)));
  hist["input"] = edge_histogram(input);
  hist["output"] = edge_histogram(output);

  std::string data = "{\"meta\":" + meta.dump() + ",\n\"params\":" + params.dump() + ",\n\"stages\":" + stages.dump() +
                     ",\n\"sources\":" + sources.dump() + ",\n\"findings\":" + findings.dump() +
                     ",\n\"hist\":" + hist.dump() + ",\n\"input\":" + buildings_text(input, report, index) +
                     ",\n\"output\":" + buildings_text(output, report, index) + "}";
  return script_safe(data);
}

std::string html_report_page(const std::string& data_json) {
  const std::string_view page = kHtmlReportTemplate;
  const std::string_view marker = "/*CITYMORPH_DATA*/";
  const std::size_t at = page.find(marker);
  if (at == std::string_view::npos) throw std::logic_error("html_report.html has no data marker");
  std::string out(page.substr(0, at));
  out += script_safe(data_json);
  out += page.substr(at + marker.size());
  return out;
}

void write_html_report(const Report& report, const RunInfo& run, const CityModel& input, const CityModel& output,
                       const std::string& path) {
  const std::string page = html_report_page(html_report_data(report, run, input, output));
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  out << page;
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace citymorph::io
