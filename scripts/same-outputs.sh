#!/usr/bin/env bash
# Proves a refactor: converts the same inputs with the citymorph of an earlier revision and with the current build,
# and compares every output byte for byte (STEP, IGES, STL, OBJ, GeoJSON; on nyc-osm also on terrain, the fluid
# volume, its gmsh script and every file of the OpenFOAM case; the sample with manual edits), and the reports'
# accounting (sources, findings, edits, every stage's counts; timings and memory differ by nature); and validates a
# STEP file and a CityJSON file with both. Exit 0 when everything is identical.
#   usage: scripts/same-outputs.sh BASE_REV [quick]    (quick: the sample and nyc-osm only, no boston)
# The base revision is built in a temporary git worktree (only the `citymorph` and `sample` targets). To prove
# several steps against one base, BASE_BUILD=DIR reuses that revision's build (the folder holding its `citymorph`;
# each run prints where its build is). The current build is build/, or NEW_BUILD=DIR.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
base_rev="${1:?usage: scripts/same-outputs.sh BASE_REV [quick]}"
quick="${2:-}"
data="${CITYMORPH_SHARED_DATA:-$here/../shared/data}"
work="$(mktemp -d /tmp/citymorph-same.XXXXXX)"
trap 'git -C "$here" worktree remove --force "$work/src" >/dev/null 2>&1 || true' EXIT

if [ -n "${BASE_BUILD:-}" ]; then
  [ -x "$BASE_BUILD/citymorph" ] || { echo "same-outputs: no citymorph in BASE_BUILD=$BASE_BUILD" >&2; exit 2; }
  echo "using the build of $base_rev in $BASE_BUILD"
  old="$BASE_BUILD/citymorph"
else
  git -C "$here" worktree add --detach "$work/src" "$base_rev" >/dev/null
  echo "building $base_rev in $work/build"
  cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release >"$work/build.log" 2>&1
  cmake --build "$work/build" -j "$(nproc)" --target citymorph sample >>"$work/build.log" 2>&1 ||
    { tail -20 "$work/build.log"; exit 2; }
  old="$work/build/citymorph"
fi
new_build="${NEW_BUILD:-$here/build}"
new="$new_build/citymorph"
sample="$new_build/sample/district.shp"
nyc="$data/nyc-osm-valhalla/derived/nyc_osm_buildings.shp"
dtm="$data/nyc-osm-elevation/dtm.tif"
boston="$data/boston-osgearth/boston_buildings_utm19.shp"

# name | inputs and options (the outputs are added below)
cases=(
  "sample|$sample"
  "sample-raw-group|$sample --simplify none --solids group"
  "nyc|$nyc --height-field height_m"
  "nyc-group|$nyc --height-field height_m --solids group"
  "nyc-dp|$nyc --height-field height_m --simplify dp"
  "nyc-plain|$nyc --height-field height_m --walls plain --step-schema ap203"
  "nyc-terrain|$nyc --height-field height_m --region-center=-74.0041,40.7359 --region-radius 150 --cell-size 16
    --building-cell-size 4 --terrain dtm --dtm $dtm --terrain-pad=on"
  "sample-edits|$sample --edits $work/edits.json"
)
# Manual edits of every kind on the sample, one of a source it does not have.
mkdir -p "$work"
cat >"$work/edits.json" <<'EDITS'
{
  "citymorph_edits": 1,
  "edits": [
    {"op":"delete","source":"district:17"},
    {"op":"height","source":"district:4","height":47.5},
    {"op":"keep","source":"district:30"},
    {"op":"merge","sources":["district:8","district:9"]},
    {"op":"apart","sources":["district:10","district:11"]},
    {"op":"delete-vertex","source":"district:12","part":0,"ring":0,"vertex":1},
    {"op":"delete","source":"district:9999"}
  ]
}
EDITS
if [ "$quick" != quick ]; then
  cases+=(
    "boston|$boston --where STORY_HT_>0 --floors-field STORY_HT_ --floor-height 3"
    "boston-raw|$boston --where STORY_HT_>0 --floors-field STORY_HT_ --floor-height 3 --simplify none"
  )
fi

# The report without what differs by nature (timings, memory): the accounting, and each stage's counts and the
# model's statistics after it.
accounting() {
  jq -S 'def steady: with_entries(select(.key | test("seconds|_mb$") | not));
         {counts, frame, findings, sources, solids, edits,
          stages: [.stages[] | {name: (.name | sub("/(old|new)/"; "/SIDE/")), after,
                                counts: ((.counts // {}) | steady), parts: [(.parts // [])[] | steady]}]}' "$1"
}

# Runs `citymorph COMMAND ARGS...` with each build, into the case's folder of each side: the outputs named (a list
# of file names, may be empty) are written there, with the report and what the command printed.
run_both() {
  local name="$1" outputs="$2" side bin dir out
  shift 2
  for side in old new; do
    dir="$work/$side/$name"
    mkdir -p "$dir"
    bin="$old"; [ "$side" = new ] && bin="$new"
    local flags=()
    for out in $outputs; do flags+=(-o "$dir/$out"); done
    "$bin" "$@" "${flags[@]}" --report "$dir/report.json" >"$dir/stdout" 2>&1 ||
      echo "$name ($side): exit $?" >>"$dir/stdout"
  done
}

# Every file the two sides wrote for a case (a case folder's too), byte for byte, and the reports' accounting.
files() { (cd "$1" && find . -type f ! -name report.json ! -name stdout | sort); }
compare_both() {
  local name="$1" f
  if ! diff <(files "$work/old/$name") <(files "$work/new/$name") >/dev/null; then
    echo "DIFFERENT $name: not the same files"
    status=1
  fi
  for f in $(files "$work/new/$name"); do
    if cmp -s "$work/old/$name/$f" "$work/new/$name/$f"; then
      echo "same      $name/${f#./} ($(stat -c %s "$work/new/$name/$f") bytes)"
    else
      echo "DIFFERENT $name/${f#./}"
      status=1
    fi
  done
  if diff <(accounting "$work/old/$name/report.json") <(accounting "$work/new/$name/report.json") >"$work/$name.report.diff"; then
    echo "same      $name/report accounting"
  else
    echo "DIFFERENT $name/report accounting: $work/$name.report.diff"
    status=1
  fi
}

status=0
for c in "${cases[@]}"; do
  name="${c%%|*}"
  # shellcheck disable=SC2086
  run_both "$name" "city.step city.igs city.stl city.obj city.geojson" convert ${c#*|} --force
  compare_both "$name"
done
# The CFD side on nyc-osm: the fluid volume (STEP, IGES and its gmsh script) and the OpenFOAM case, every file.
run_both nyc-cfd "fluid.step fluid.igs case.foam" convert "$nyc" --height-field height_m --body fluid --force
compare_both nyc-cfd

# The checks of files read back, by both builds: the STEP written above (OpenCASCADE: the solids and their
# partition) and a CityJSON file's solids.
run_both nyc-validate-step "" validate "$work/new/nyc/city.step"
compare_both nyc-validate-step
run_both validate-cityjson "" validate "$data/cityjson/zurich_subset_lod2.json"
compare_both validate-cityjson
if [ "$status" = 0 ]; then
  rm -rf "$work/old" "$work/new" "$work"/*.report.diff  # all the same: nothing to look at
  if [ -d "$work/build" ]; then
    echo "the base build stays in $work/build (BASE_BUILD=$work/build)"
  else
    rm -rf "$work"
  fi
else
  echo "outputs in $work"
fi
exit $status
