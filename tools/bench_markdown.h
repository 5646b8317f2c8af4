// docs/benchmarks.md from one run of citymorph-bench: its JSON (the rows of every table that ran, and where and
// when it ran) as Markdown tables, headed by the date, the machine, the commit and the command.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace citymorph {

// Where and when the bench runs: "date" (UTC), "machine" (cores, memory, processor), "commit" (as given: git
// describe of the source; "unknown" when empty), "command".
nlohmann::json bench_provenance(int argc, char** argv, const std::string& commit);

// Every table the run holds, in the order the bench runs them; tables it did not run are left out.
std::string bench_markdown(const nlohmann::json& run);

}  // namespace citymorph
