// The run's report as one self-contained HTML page (no network): a map of the input and output footprints
// (pan, zoom, layers, fates, findings, click for a building's story), the stage table, edge-length histograms,
// the parameters, a filterable findings table and a 3D view of the result. The page is html_report.html with
// the run's data in it.
#pragma once

#include <string>

#include "core/city_model.h"
#include "core/report.h"
#include "io/report_json.h"

namespace citymorph::io {

// `input`: the model as read; `output`: the model at the end of the run. Throws std::runtime_error naming the
// file when it cannot be written.
void write_html_report(const Report& report, const RunInfo& run, const CityModel& input, const CityModel& output,
                       const std::string& path);

// The page with this data in it (the editor's page: the data with its "editor" part).
std::string html_report_page(const std::string& data_json);

// The page's data (JSON), as embedded in the page.
std::string html_report_data(const Report& report, const RunInfo& run, const CityModel& input,
                             const CityModel& output);

}  // namespace citymorph::io
