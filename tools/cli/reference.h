// The reference as Markdown, made from the tables the tool runs on: the commands and their options, the parameter
// table (core/params.cpp) and the finding codes (core/finding_codes.cpp). docs/reference.md is
// `citymorph --help --markdown`; a test fails when the two differ.
#pragma once

#include <string>

namespace citymorph {

// The whole reference: commands, options, every parameter by stage, exit codes, finding codes.
std::string reference_markdown();
// The finding codes as a Markdown table (`citymorph validate --list-errors --markdown`).
std::string finding_codes_markdown();
// The finding codes as plain text (`citymorph validate --list-errors`).
std::string finding_codes_text();

}  // namespace citymorph
