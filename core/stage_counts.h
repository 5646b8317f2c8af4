// Typed counts, for a stage that tallies its counts across its functions: a struct of numbers whose member `each(f)`
// names every one once, as f(name, value), and skips those that do not apply to the run (an optional left empty).
// The stage adds to the fields as it works and writes them all at the end with record_counts; the names are the
// report's keys (StageRecord::counts). A stage that computes its one to three counts at the end of run() writes
// them by name there.
#pragma once

#include "core/report.h"

namespace citymorph {

template <typename Counts>
void record_counts(StageRecord& record, const Counts& counts) {
  counts.each([&record](const char* name, double value) { record.counts[name] = value; });
}

}  // namespace citymorph
