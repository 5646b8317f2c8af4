// Reads building footprints from any OGR vector source into a CityModel in a local metric frame.
#pragma once

#include <string>
#include <vector>

#include "core/pipeline.h"

namespace citymorph::io {

enum class HeightPolicy {
  required,  // a building without a usable height is rejected (unless --default-height)
  optional,  // heights are read where usable, nothing is rejected for lack of one (`info`)
};

// Reads every input into one model. Per-feature problems become findings and rejected fates in
// `report`; problems with a whole input throw InputError (core/errors.h).
CityModel read_footprints(const std::vector<std::string>& paths, const Params& params, Report& report,
                          HeightPolicy heights = HeightPolicy::required, const Ticker& tick = {});

}  // namespace citymorph::io
