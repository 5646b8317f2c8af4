// Typed counts, for a stage whose counts are fixed: a struct of numbers whose member `each(f)` names every one once,
// as f(name, value). The stage adds to the fields as it works and writes them all at the end with record_counts; the
// names are the report's keys (StageRecord::counts).
#pragma once

#include "core/report.h"

namespace citymorph {

template <typename Counts>
void record_counts(StageRecord& record, const Counts& counts) {
  counts.each([&record](const char* name, double value) { record.counts[name] = value; });
}

}  // namespace citymorph
