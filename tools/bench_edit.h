// citymorph-bench's map-editor table: an editing session on the whole of nyc-osm (in this process, as `citymorph
// edit` holds it), the time to open it, and each edit's time until the page's new data is ready: a height change
// and a deletion of every 10th building kept, each re-running the clusters it changed.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace citymorph {

// Rows: edit ("open", "height", "delete"), edits, median_ms, p90_ms, max_ms, max_source.
nlohmann::json run_edit_table(const std::filesystem::path& data, const std::filesystem::path& out);

}  // namespace citymorph
