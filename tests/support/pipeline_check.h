// The convert pipeline as the tool runs it (tools/pipeline/convert_pipeline.h), and the check that its result is
// clean: the project's validator, GEOS, and every source accounted for.
#pragma once

#include <gtest/gtest.h>

#include "repair/validate/validate_stage.h"
#include "tests/support/accounting.h"
#include "tests/support/test_support.h"
#include "tools/check/datasets.h"
#include "tools/check/geos_oracle.h"
#include "tools/pipeline/convert_pipeline.h"

namespace citymorph::test {

struct Converted {
  CityModel model;
  Report report;
  ModelStats read, out;  // after the read stage, after validation
};

// Runs `citymorph convert` on the inputs with the parameters, writing `outputs` (none: up to validation).
inline Converted convert(const std::vector<std::string>& paths, const Params& p,
                         const std::vector<std::string>& outputs = {}, bool force = false) {
  Converted r;
  convert_pipeline(p, {paths, outputs, force}).run(r.model, r.report);
  for (const StageRecord& s : r.report.stages) {
    if (s.name == "read") r.read = s.after;
    if (s.name == "validate") r.out = s.after;
  }
  return r;
}

// A dataset of ../shared/data through the convert pipeline with its own options, changed by `change`.
template <typename Change>
Converted convert_dataset(const std::string& name, Change change, const std::vector<std::string>& outputs = {}) {
  const check::Dataset& d = check::shared_dataset(name);
  Params p = d.params;
  change(p);
  std::vector<std::string> paths;
  for (const std::string& in : d.inputs) paths.push_back(shared_data(in));
  return convert(paths, p, outputs);
}

// The embedded sample as `citymorph convert --simplify none` makes it: read, sanitised, suppressed, repaired.
inline CityModel repaired_sample() {
  Params p;
  p.simplify = "none";
  return convert({CITYMORPH_SAMPLE}, p).model;
}

// The project's validator finds no error in the result at the gap tolerance (a fresh report: the run's own also
// holds the input's errors, the rejected features).
inline void expect_validates(const Converted& r, double gap_tolerance) {
  Report check;
  for (const SourceRecord& s : r.report.sources()) check.add_source(s.id, s.file, s.fid);
  EXPECT_EQ(validate::validate_model(r.model, check, gap_tolerance), 0u);
  for (const Finding& f : check.findings)
    if (f.severity == Severity::error) ADD_FAILURE() << f.message;
}

// The result validates clean (project validator and GEOS) and every source is accounted for.
inline void expect_clean(const Converted& r, const std::string& name) {
  expect_validates(r, 1.5);
  // GEOS.
  const check::OracleCounts g = check::geos_check(r.model, 1.5);
  std::printf("%s GEOS: %zu invalid, %zu overlaps, %zu corner contacts, %zu gaps < 1.5 m\n", name.c_str(), g.invalid,
              g.overlaps, g.corner_contacts, g.narrow_gaps);
  EXPECT_EQ(g.invalid, 0u);
  EXPECT_EQ(g.overlaps, 0u);
  EXPECT_EQ(g.corner_contacts, 0u);
  EXPECT_EQ(g.narrow_gaps, 0u);
  for (const std::string& gap : g.gap_details) ADD_FAILURE() << "GEOS narrow gap: " << gap;
  // Every source accounted for.
  for (const std::string& problem : accounting_problems(r.model, r.report)) ADD_FAILURE() << problem;
}

// The names of the shared datasets, as test parameters; `dataset_name` makes a test name of one.
inline std::vector<std::string> dataset_names() {
  std::vector<std::string> names;
  for (const check::Dataset& d : check::shared_datasets()) names.push_back(d.name);
  return names;
}
inline std::string dataset_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

}  // namespace citymorph::test
