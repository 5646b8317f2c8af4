// Every source feature accounted for, as the tests and the fuzz targets check it: each part of each source is kept
// or merged into a building that is in the model, or suppressed or rejected with a reason. Plain (no GoogleTest),
// so that the fuzz targets share it.
#pragma once

#include <string>
#include <vector>

#include "core/city_model.h"
#include "core/report.h"

namespace citymorph::test {

// What is wrong with the accounting, one line per problem; empty when every source is accounted for.
inline std::vector<std::string> accounting_problems(const CityModel& model, const Report& report) {
  std::vector<std::string> out;
  for (const SourceRecord& s : report.sources()) {
    if (s.parts.empty()) out.push_back(s.id + " has no fate");
    for (const PartFate& f : s.parts) {
      if (f.kind == FateKind::kept || f.kind == FateKind::merged) {
        if (!f.building) {
          out.push_back(s.id + " is kept without a building");
          continue;
        }
        bool found = false;
        for (const Building& b : model.buildings) found = found || b.id == *f.building;
        if (!found) out.push_back(s.id + " points at building " + std::to_string(*f.building) + ", which is not in the model");
      } else if (f.reason.empty()) {
        out.push_back(s.id + " is suppressed or rejected without a reason");
      }
    }
  }
  return out;
}

}  // namespace citymorph::test
