// citymorph-bench's heights table: heights from the nyc-osm-elevation survey, by citymorph (DSM + DTM, and the DSM
// alone) and by zonal statistics (percentiles 50, 70 and 90 of DSM - DTM at the pixel centres inside each
// footprint, computed here with GDAL as QGIS's zonal statistics would), against the survey's truth.
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace citymorph {

// Runs citymorph with the arguments; returns the exit code and sets the wall time and peak memory (MB).
using RunCitymorph = std::function<int(const std::vector<std::string>&, double&, double&)>;

// The table's rows: method, flat_mae, pitched_mae, share_off_1m (of the buildings with a truth, off by more than
// 1 m or without a height), ground_mae, seconds (citymorph: the run's; extra_seconds over the same run without the
// survey), peak_mb.
nlohmann::json run_heights_table(const std::filesystem::path& data, const std::filesystem::path& out,
                                 const RunCitymorph& run);

}  // namespace citymorph
