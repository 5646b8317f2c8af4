#include "tools/cli/command_line.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <string_view>

namespace citymorph {
namespace {

bool known_command(const std::string& c) {
  for (const CommandInfo& k : commands())
    if (c == k.name) return true;
  return false;
}

// A flag without a value: set in `cl`, true; anything else, false.
bool take_switch(const std::string& arg, CommandLine& cl) {
  if (arg == "-h" || arg == "--help") cl.help = true;
  else if (arg == "--list-errors") cl.list_errors = true;
  else if (arg == "--markdown") cl.markdown = true;
  else if (arg == "--force") cl.force = true;
  else if (arg == "--skip-failures") cl.settings.emplace_back(find_param("skip-failures"), "on");  // as ogr2ogr's
  else if (arg == "--terrain-pad") cl.settings.emplace_back(find_param("terrain-pad"), "on");
  else if (arg == "--flat-bases") cl.settings.emplace_back(find_param("flat-bases"), "on");
  else if (arg == "--quiet" || arg == "-q") cl.quiet = true;
  else if (arg == "--progress") cl.progress = CommandLine::ProgressMode::on;
  else if (arg == "--no-progress") cl.progress = CommandLine::ProgressMode::off;
  else return false;
  return true;
}

}  // namespace

CommandLine parse_command_line(int argc, const char* const* argv) {
  CommandLine cl;
  if (argc < 2) {
    cl.command = "help";
    return cl;
  }
  cl.command = argv[1];
  if (cl.command == "-h" || cl.command == "--help" || cl.command == "help") {
    cl.command = "help";
    for (int i = 2; i < argc; ++i) {
      if (std::string(argv[i]) == "--markdown") cl.markdown = true;
      else cl.help = true, cl.command = argv[i];
    }
    return cl;
  }
  if (cl.command == "--version" || cl.command == "version") {
    cl.command = "version";
    return cl;
  }
  if (!known_command(cl.command)) throw ParamError("unknown command '" + cl.command + "' (see citymorph --help)");

  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      cl.inputs.push_back(arg);
      continue;
    }
    if (take_switch(arg, cl)) continue;
    std::string name = arg, value;
    bool has_value = false;
    if (auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      has_value = true;
    }
    auto take_value = [&]() -> std::string {
      if (has_value) return value;
      if (i + 1 >= argc) throw ParamError(name + " needs a value");
      return argv[++i];
    };
    if (name == "-o" || name == "--output") {
      cl.outputs.push_back(take_value());
    } else if (name == "--report") {
      cl.reports.push_back(take_value());
      const std::string ext = std::filesystem::path(cl.reports.back()).extension().string();
      if (ext != ".json" && ext != ".html")
        throw ParamError("--report " + cl.reports.back() + ": the report is .json or .html");
    } else if (name == "--port" && cl.command == "edit") {
      const std::string v = take_value();
      if (v.empty() || v.size() > 5 || !std::all_of(v.begin(), v.end(), ::isdigit) || std::stoi(v) > 65535)
        throw ParamError("--port " + v + ": a port is a whole number from 0 to 65535");
      cl.port = std::stoi(v);
    } else if (name == "--out-dir" && cl.command == "edit") {
      cl.out_dir = take_value();
    } else if (name == "--config") {
      cl.config_path = take_value();
    } else if (const ParamSpec* spec = name.rfind("--", 0) == 0 ? find_param(name.substr(2)) : nullptr) {
      cl.settings.emplace_back(spec, take_value());
    } else {
      throw ParamError("unknown option " + name + " (see citymorph " + cl.command + " --help)");
    }
  }
  return cl;
}

std::span<const GeneralOption> general_options() {
  static const GeneralOption options[] = {
      {"--list-errors", "", "validate", "print the table of finding codes"},
      {"-o, --output", "FILE", "convert",
       "footprints: .geojson .shp .gpkg (in the input's CRS); solids: .step .stp .igs .iges; meshes: .stl .obj "
       "(local frame, metres); an OpenFOAM case: NAME.foam; several allowed"},
      {"--force", "", "convert", "write solids even when validation errors remain"},
      {"--report", "FILE.json", "", "parameters, counts, time per stage, the fate of every source feature, findings"},
      {"--report", "FILE.html",  "",
       "the same as one self-contained page: a map of input and output footprints, findings, fates, histograms, a "
       "3D view (--report may be given twice)"},
      {"--config", "FILE.json", "", "parameters as a JSON object {\"min-area\": 10, ...}; flags override it"},
      {"--progress, --no-progress", "", "",
       "progress on stderr (default: on a terminal a live line per stage, else a line at each stage's end)"},
      {"--port", "N", "edit", "the editor's port on 127.0.0.1 (default: a free one)"},
      {"--out-dir", "DIR", "edit",
       "the folder the editor exports to and keeps edits.json in (default: the current folder; --edits names "
       "another edits file)"},
      {"-q, --quiet", "", "", "errors only"},
  };
  return options;
}

std::span<const CommandInfo> commands() {
  static const CommandInfo list[] = {
      {"convert", "IN [IN2 ...] -o OUT [-o OUT2 ...]", "read, sanitise, suppress, repair, validate; write"},
      {"info", "IN [IN2 ...]", "features, polygons, edges, CRS, bounds and heights of the inputs"},
      {"validate", "IN [IN2 ...]", "check rings, polygons and the partition between buildings; exit 5 on errors"},
      {"edit", "IN [IN2 ...] [--out-dir DIR] [--port N]",
       "the map editor in a browser: fix what automation got wrong, every edit saved to edits.json (docs/editor.md)"},
  };
  return list;
}

std::string flag_placeholder(const ParamSpec& spec) {
  if (!spec.choices.empty()) return std::string(spec.choices);
  std::string placeholder = is_numeric(spec) ? std::string(spec.unit) : "TEXT";
  std::transform(placeholder.begin(), placeholder.end(), placeholder.begin(), ::toupper);
  return placeholder;
}

std::string usage(const std::string& command) {
  std::ostringstream os;
  os << "citymorph: GIS building footprints to simplified, repaired CAD models for CFD\n\n";
  if (!known_command(command)) {
    os << "usage: citymorph COMMAND [options]\n\ncommands:\n";
    for (const CommandInfo& c : commands()) os << "  " << c.name << ' ' << c.arguments << "  " << c.summary << '\n';
    os << "\n`citymorph COMMAND --help` lists the options of a command.\n";
  } else {
    for (const CommandInfo& c : commands())
      if (command == c.name) os << "usage: citymorph " << c.name << ' ' << c.arguments << "  " << c.summary << "\n\n";
    os << "options:\n";
    for (const GeneralOption& o : general_options()) {
      if (!o.command.empty() && o.command != command) continue;
      std::string flag = "  ";
      flag.append(o.flag);
      if (!o.value.empty()) flag.append(" ").append(o.value);
      os << flag;
      if (flag.size() < 25) os << std::string(25 - flag.size(), ' ');
      else os << '\n' << std::string(25, ' ');
      os << o.help << '\n';
    }
    std::string group;
    for (const ParamSpec& spec : param_specs()) {
      if (spec.group != group) {
        group = spec.group;
        os << "\n" << group << ":\n";
      }
      std::string flag = "  --" + std::string(spec.name) + " " + flag_placeholder(spec);
      os << flag << std::string(flag.size() < 25 ? 25 - flag.size() : 1, ' ') << spec.help;
      std::string def = default_text(spec);
      if (!spec.symbol.empty() || !def.empty()) {
        os << " [";
        if (!spec.symbol.empty()) os << spec.symbol << (def.empty() ? "" : ", ");
        if (!def.empty()) os << "default " << def;
        os << "]";
      }
      os << '\n';
    }
  }
  os << "\nexit codes: 0 ok, 1 internal error, 2 usage error, 3 input error (unreadable or nothing usable), "
        "4 output error, 5 validation errors remain\n";
  return os.str();
}

}  // namespace citymorph
