// What every fuzz target checks after a run: no internal error, and every source feature accounted for. A broken
// invariant aborts with a message, which libFuzzer reports as a crash and saves the input that caused it.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/city_model.h"
#include "core/report.h"
#include "tests/support/accounting.h"

namespace citymorph::fuzz {

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "citymorph fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

// What became of an input (refused, and why; or what was written), printed when CITYMORPH_FUZZ_VERBOSE is set:
// replaying one input shows what it does.
inline void note(const std::string& what) {
  static const bool verbose = std::getenv("CITYMORPH_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s\n", what.c_str());
}

// Every source accounted for (tests/support/accounting.h).
inline void expect_accounted(const CityModel& model, const Report& report) {
  const std::vector<std::string> problems = test::accounting_problems(model, report);
  if (!problems.empty()) fail(problems.front());
}

// The run's result validates clean: the validate stage found no error.
inline void expect_valid(const Report& report) {
  if (!report.validation_errors) fail("the validate stage did not run");
  if (*report.validation_errors == 0) return;
  std::string last;  // the validate stage's findings come last
  for (const Finding& f : report.findings)
    if (f.severity == Severity::error) last = f.message;
  fail(std::to_string(*report.validation_errors) + " validation errors remain, the last: " + last);
}

}  // namespace citymorph::fuzz
