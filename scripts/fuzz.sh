#!/usr/bin/env bash
# Runs every libFuzzer target (tests/fuzz) at once, each for SECONDS (default 60), from its seed corpus in the repo
# (copied: the repo's seeds are never changed), and prints per target the executions, the coverage and the crashes.
# Needs the sanitizer build: scripts/setup.sh --sanitize [build-dir]. Exits 1 when any target found a crash, a
# timeout or a memory limit; the inputs that caused them are kept in BUILD/fuzz/artifacts/TARGET/ (replay one with
# BUILD/fuzz/TARGET FILE, and make it a regression test).
#   scripts/fuzz.sh [SECONDS] [build-dir]
set -euo pipefail
seconds="${1:-60}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${2:-$here/build-sanitize}"
targets=(geojson_pipeline_fuzz footprints_repair_fuzz polygonize_fuzz)
declare -A max_len=([geojson_pipeline_fuzz]=4096 [footprints_repair_fuzz]=512 [polygonize_fuzz]=2048)

for t in "${targets[@]}"; do
  [ -x "$build/fuzz/$t" ] || { echo "fuzz: $build/fuzz/$t is missing: run scripts/setup.sh --sanitize first" >&2; exit 2; }
done
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/tests/lsan-suppressions.txt}"
pids=()
for t in "${targets[@]}"; do
  work="$build/fuzz/work/$t" artifacts="$build/fuzz/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  cp -n "$here/tests/fuzz/corpus/$t/"* "$work/"
  # Fork mode with the ignore flags: a crash is saved and fuzzing goes on for the whole time (without them the
  # first crash would end the target's run).
  "$build/fuzz/$t" "$work" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 -max_len="${max_len[$t]}" \
    -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -artifact_prefix="$artifacts/" \
    >"$build/fuzz/$t.log" 2>&1 &
  pids+=($!)
done
status=0
for i in "${!targets[@]}"; do wait "${pids[$i]}" || status=1; done

printf "%-24s %12s %8s %8s %8s %8s\n" target executions exec/s coverage features crashes
for t in "${targets[@]}"; do
  log="$build/fuzz/$t.log"
  # The last status line of the fork mode: "#RUNS: cov: C ft: F corp: N exec/s R oom/timeout/crash: O/T/X time: S".
  last=$( (grep -E '^#[0-9]+: cov:' "$log" || true) | tail -1)
  runs=$(sed -E 's/^#([0-9]+):.*/\1/' <<<"$last")
  cov=$(sed -E 's/.* cov: ([0-9]+).*/\1/' <<<"$last")
  ft=$(sed -E 's/.* ft: ([0-9]+).*/\1/' <<<"$last")
  rate=$(sed -E 's/.* exec\/s ([0-9]+).*/\1/' <<<"$last")
  crashes=$(find "$build/fuzz/artifacts/$t" -type f \( -name "crash-*" -o -name "timeout-*" -o -name "oom-*" -o -name "leak-*" \) | wc -l)
  printf "%-24s %12s %8s %8s %8s %8s\n" "$t" "${runs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$crashes"
  if ((crashes)); then
    status=1
    echo "  $t: see $log; inputs in $build/fuzz/artifacts/$t/"
    grep -m3 -E "ERROR: |invariant broken|runtime error" "$log" | sed 's/^/  /' || true
  fi
done
exit $status
