#include "tools/cli/reference.h"

#include <cstdio>
#include <sstream>
#include <string_view>

#include "core/finding_codes.h"
#include "core/params.h"
#include "tools/cli/command_line.h"

namespace citymorph {
namespace {

// Text for a Markdown table cell: a '|' would end the cell.
std::string cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string finding_codes_markdown() {
  std::ostringstream os;
  os << "| code | name | severity | meaning |\n|---:|---|---|---|\n";
  for (const CodeInfo& c : all_codes())
    os << "| " << static_cast<int>(c.code) << " | `" << c.name << "` | " << severity_name(c.severity) << " | "
       << cell(c.description) << " |\n";
  return os.str();
}

std::string finding_codes_text() {
  std::string out;
  char line[64];
  std::snprintf(line, sizeof line, "%-5s %-30s %-8s ", "code", "name", "severity");
  out += line;
  out += "meaning\n";
  for (const CodeInfo& c : all_codes()) {
    std::snprintf(line, sizeof line, "%-5d %-30s %-8s ", static_cast<int>(c.code), std::string(c.name).c_str(),
                  std::string(severity_name(c.severity)).c_str());
    out += line;
    out += c.description;
    out += '\n';
  }
  return out;
}

std::string reference_markdown() {
  std::ostringstream os;
  os << "# citymorph reference\n\n"
        "Every command, option, parameter and finding code. This page is generated: `build/citymorph --help "
        "--markdown > docs/reference.md` writes it from the tables the tool itself runs on, and a test fails when "
        "the two differ. How to use them is in [the guide](guide.md).\n\n";
  os << "## Commands\n\n| command | arguments | what it does |\n|---|---|---|\n";
  for (const CommandInfo& c : commands())
    os << "| `citymorph " << c.name << "` | `" << c.arguments << "` | " << cell(c.summary) << " |\n";
  os << "\n`citymorph --help` and `citymorph COMMAND --help` print this as text; `citymorph --version` the "
        "version.\n\n";
  os << "## Options\n\n| option | command | meaning |\n|---|---|---|\n";
  for (const GeneralOption& o : general_options()) {
    std::string flag(o.flag);
    if (!o.value.empty()) flag.append(" ").append(o.value);
    os << "| `" << cell(flag) << "` | " << (o.command.empty() ? "all" : std::string(o.command)) << " | "
       << cell(o.help) << " |\n";
  }
  os << "\n## Parameters\n\nEach parameter is a flag (`--NAME VALUE` or `--NAME=VALUE`), a key of the `--config` "
        "file, and an entry of the report's `parameters`. The paper's symbols are those of Chong & Su.\n";
  std::string_view group;
  for (const ParamSpec& spec : param_specs()) {
    if (spec.group != group) {
      group = spec.group;
      os << "\n### " << group << "\n\n| flag | paper | default | unit | meaning |\n|---|---|---|---|---|\n";
    }
    const std::string def = default_text(spec);
    os << "| `--" << spec.name << " " << cell(flag_placeholder(spec)) << "` | " << spec.symbol << " | ";
    if (!def.empty()) os << '`' << cell(def) << '`';
    os << " | " << spec.unit << " | " << cell(spec.help) << " |\n";
  }
  os << "\n## Exit codes\n\n| code | meaning |\n|---:|---|\n"
        "| 0 | ok |\n| 1 | internal error |\n| 2 | usage error (command, flag, parameter, config) |\n"
        "| 3 | input error (an input cannot be read, or no building is usable) |\n| 4 | output error |\n"
        "| 5 | validation errors remain (`convert`: footprints written, solids only with `--force`; `validate`: "
        "the file is not clean) |\n";
  os << "\n## Finding codes\n\n`citymorph validate --list-errors` prints this table (`--markdown` as here). A "
        "finding about a problem that was fixed carries the problem's code with severity `warning`.\n\n"
     << finding_codes_markdown();
  return os.str();
}

}  // namespace citymorph
