#!/usr/bin/env bash
# The sanitizer run CI makes after the tests: builds the tests and the fuzz targets with AddressSanitizer and
# UndefinedBehaviorSanitizer (scripts/setup.sh --sanitize), runs the synthetic and small-data tests under them, then
# every fuzz target for FUZZ_SECONDS (default 60). The tests left out are labelled external (they run OpenFOAM, gmsh
# or Chromium: not ours to sanitize) or slow (whole large datasets, minutes each under the sanitizers); the normal
# build runs them all.
#   scripts/check-sanitized.sh [FUZZ_SECONDS] [build-dir]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${2:-$here/build-sanitize}"
"$here/scripts/setup.sh" --sanitize "$build"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
# LeakSanitizer needs to stop the process's threads (ptrace); where the machine forbids it, leaks go unchecked
# rather than every test failing.
probe=$("$build/tests/test_core" --gtest_list_tests 2>&1 || true)
if grep -q "LeakSanitizer has encountered a fatal error" <<<"$probe"; then
  echo "check-sanitized: LeakSanitizer cannot run on this machine (ptrace not allowed): leaks are not checked" >&2
  export ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}"
fi
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/tests/lsan-suppressions.txt}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# By label (tests/CMakeLists.txt): not the tests that run other programs, nor the whole large datasets.
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure -LE 'external|slow'
"$here/scripts/fuzz.sh" "$seconds" "$build"
