#include "core/command_line.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

namespace citymorph {
namespace {

const char* kCommands[][2] = {
    {"convert", "IN [IN2 ...] -o OUT [-o OUT2 ...]  read, sanitise, suppress, repair, validate; write"},
    {"info", "IN [IN2 ...]  features, polygons, edges, CRS, bounds and heights of the inputs"},
    {"validate", "IN [IN2 ...]  check rings, polygons and the partition between buildings; exit 5 on errors"},
};

bool known_command(const std::string& c) {
  for (auto& k : kCommands)
    if (c == k[0]) return true;
  return false;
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
    if (argc > 2) cl.help = true, cl.command = argv[2];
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
    if (arg == "-h" || arg == "--help") {
      cl.help = true;
      continue;
    }
    if (arg == "--list-errors") {
      cl.list_errors = true;
      continue;
    }
    if (arg == "--force") {
      cl.force = true;
      continue;
    }
    if (arg == "--skip-failures") {  // like ogr2ogr's flag: without a value
      cl.settings.emplace_back(find_param("skip-failures"), "on");
      continue;
    }
    if (arg == "--quiet" || arg == "-q") {
      cl.quiet = true;
      continue;
    }
    if (arg == "--progress" || arg == "--no-progress") {
      cl.progress = arg == "--progress" ? CommandLine::ProgressMode::on : CommandLine::ProgressMode::off;
      continue;
    }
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

void apply_settings(const CommandLine& cl, Params& params) {
  for (const auto& [spec, text] : cl.settings) set_param(params, *spec, text);
}

std::string usage(const std::string& command) {
  std::ostringstream os;
  os << "citymorph: GIS building footprints to simplified, repaired CAD models for CFD\n\n";
  if (!known_command(command)) {
    os << "usage: citymorph COMMAND [options]\n\ncommands:\n";
    for (auto& k : kCommands) os << "  " << k[0] << ' ' << k[1] << '\n';
    os << "\n`citymorph COMMAND --help` lists the options of a command.\n";
  } else {
    for (auto& k : kCommands)
      if (command == k[0]) os << "usage: citymorph " << k[0] << ' ' << k[1] << "\n\n";
    os << "options:\n";
    if (command == "validate") os << "  --list-errors          print the table of finding codes\n";
    if (command == "convert")
      os << "  -o, --output FILE      footprints: .geojson .shp .gpkg (in the input's CRS); solids: .step .stp\n"
            "                         .igs .iges, meshes: .stl .obj (local frame, metres); several allowed\n"
            "  --force                write solids even when validation errors remain\n";
    os << "  --report FILE.json     parameters, counts, time per stage, the fate of every source feature, findings\n"
          "  --report FILE.html     the same as one self-contained page: a map of input and output footprints,\n"
          "                         findings, fates, histograms, a 3D view (--report may be given twice)\n"
          "  --config FILE.json     parameters as a JSON object {\"min-area\": 10, ...}; flags override it\n"
          "  --progress, --no-progress\n"
          "                         progress on stderr (default: on a terminal a live line per stage, else a line\n"
          "                         at each stage's end)\n"
          "  -q, --quiet            errors only\n";
    Params defaults;
    std::string group;
    for (const ParamSpec& spec : param_specs()) {
      if (spec.group != group) {
        group = spec.group;
        os << "\n" << group << ":\n";
      }
      std::string placeholder = is_numeric(spec) ? std::string(spec.unit) : "TEXT";
      std::transform(placeholder.begin(), placeholder.end(), placeholder.begin(), ::toupper);
      if (!spec.choices.empty()) placeholder = spec.choices;
      std::string flag = "  --" + std::string(spec.name) + " " + placeholder;
      os << flag << std::string(flag.size() < 25 ? 25 - flag.size() : 1, ' ') << spec.help;
      std::string def = param_text(defaults, spec);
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
