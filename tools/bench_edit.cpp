#include "tools/bench_edit.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "tools/check/datasets.h"
#include "tools/edit/edit_session.h"

namespace citymorph {
namespace {

using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// One edit, then the page's data: what the editor does for a request.
double timed_edit(EditSession& session, const std::string& edit) {
  const auto t0 = Clock::now();
  session.add(edit);
  const std::string data = session.page_data();
  return data.empty() ? -1 : ms_since(t0);
}

Json row(const std::string& what, std::vector<std::pair<double, std::string>> times) {
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) { return times[std::min(times.size() - 1, static_cast<std::size_t>(q * times.size()))].first; };
  Json r{{"edit", what}, {"edits", times.size()}, {"median_ms", at(0.5)}, {"p90_ms", at(0.9)},
         {"max_ms", times.back().first}, {"max_source", times.back().second}};
  std::printf("%-8s %6zu %10.0f %8.0f %8.0f  %s\n", what.c_str(), times.size(), at(0.5), at(0.9), times.back().first,
              times.back().second.c_str());
  std::fflush(stdout);
  return r;
}

}  // namespace

Json run_edit_table(const std::filesystem::path& data, const std::filesystem::path& out) {
  std::printf("\nmap editor on nyc-osm (each edit until the page's data is ready)\n%-8s %6s %10s %8s %8s  %s\n", "edit",
              "edits", "median ms", "p90 ms", "max ms", "slowest");
  const check::Dataset& nyc = check::shared_dataset("nyc-osm-valhalla");
  std::vector<std::string> inputs;
  for (const std::string& in : nyc.inputs) inputs.push_back((data / in).string());
  const std::filesystem::path dir = out / "edit";
  std::filesystem::remove_all(dir);
  const auto t0 = Clock::now();
  EditSession session({inputs, nyc.params, dir.string()});
  const std::string first = session.page_data();
  Json rows = Json::array();
  rows.push_back(row("open", {{ms_since(t0), ""}}));
  std::vector<std::string> kept;
  const Report opened = session.report();
  for (const SourceRecord& s : opened.sources())
    if (s.overall() == FateKind::kept) kept.push_back(s.id);
  std::vector<std::pair<double, std::string>> heights, deletions;
  for (std::size_t i = 0; i < kept.size(); i += 10) {
    heights.emplace_back(timed_edit(session, R"({"op": "height", "source": ")" + kept[i] + R"(", "height": 33})"), kept[i]);
    deletions.emplace_back(timed_edit(session, R"({"op": "delete", "source": ")" + kept[i] + R"("})"), kept[i]);
  }
  rows.push_back(row("height", heights));
  rows.push_back(row("delete", deletions));
  return rows;
}

}  // namespace citymorph
