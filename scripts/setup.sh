#!/usr/bin/env bash
# Installs the Debian 12 packages citymorph needs, then configures and builds it. Idempotent: packages already
# present are skipped, the build is incremental.
#   scripts/setup.sh [build-dir]           the tool: `citymorph` and the sample district (what command 1 needs)
#   scripts/setup.sh --python [build-dir]  also the Python module and the QGIS plugin (pybind11, geopandas, QGIS)
#   scripts/setup.sh --tests [build-dir]   also what the tests and the benchmark need (the Python ones too), and
#                                          builds everything
#   scripts/setup.sh --sanitize [build-dir]  the tests and the fuzz targets built by clang 14 with AddressSanitizer,
#                                          UndefinedBehaviorSanitizer and libFuzzer (default build-dir: build-sanitize)
set -euo pipefail

tests=0 sanitize=0 python=0
if [ "${1:-}" = "--python" ]; then python=1; shift; fi
if [ "${1:-}" = "--tests" ]; then tests=1 python=1; shift; fi
if [ "${1:-}" = "--sanitize" ]; then tests=1 sanitize=1; shift; fi

PACKAGES=(
  build-essential cmake pkg-config
  libcgal-dev libgmp-dev libmpfr-dev           # exact geometry
  libgeographiclib-dev                         # projection to a local metric frame
  libgdal-dev                                  # OGR vector I/O
  libopencv-core-dev libopencv-imgproc-dev     # raster simplification (morphology)
  nlohmann-json3-dev                           # config and report JSON
  libjemalloc-dev                              # the tool's allocator (faster for many small allocations)
  libocct-data-exchange-dev libocct-modeling-algorithms-dev  # `citymorph validate` reads STEP/IGES back with OpenCASCADE
  libcpp-httplib-dev                           # `citymorph edit`: the map editor's server on 127.0.0.1
)
TEST_PACKAGES=(
  libgeos-dev                                  # tests and benchmark: GEOS as an independent validity oracle
  gmsh                                         # tests mesh the written solids
  openfoam                                     # tests mesh the OpenFOAM case (blockMesh, snappyHexMesh, checkMesh, simpleFoam)
  chromium                                     # tests open the HTML report and drive the editor's page headless
  libgtest-dev googletest                      # tests
  python3 python3-jsonschema                   # tests check CityJSON outputs against the CityJSON schemas
)
PYTHON_PACKAGES=(
  python3-dev pybind11-dev                     # the Python module (tools/python), for Debian's python3
  python3-numpy python3-geopandas              # meshes as arrays; footprints from and to GeoDataFrames
  python3-pytest                               # the Python tests
  qgis python3-qgis                            # the QGIS plugin (tools/qgis) and its headless test (qgis_process)
)
SANITIZE_PACKAGES=(
  clang-14 libclang-rt-14-dev                  # the sanitizer build: clang, its sanitizer runtimes and libFuzzer
)
# The editor's browser test drives Chromium with puppeteer-core from npm: Node.js and npm as the machine has them,
# else Debian's.
((tests)) && ! command -v npm >/dev/null && TEST_PACKAGES+=(nodejs npm)
((tests)) && PACKAGES+=("${TEST_PACKAGES[@]}")
((python)) && PACKAGES+=("${PYTHON_PACKAGES[@]}")
((sanitize)) && PACKAGES+=("${SANITIZE_PACKAGES[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if ((sanitize)); then
  build="${1:-$here/build-sanitize}"
  # -O1: the sanitizers' usual level (fast enough to run the tests, far quicker to compile than -O2); line tables
  # only: the sanitizers' reports name file and line, and the build is lighter than with full debug information.
  CXX=clang++-14 cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DCITYMORPH_TESTS=ON -DCITYMORPH_FUZZ=ON >/dev/null
  cmake --build "$build" -j "$(nproc)"
  exit 0
fi
build="${1:-$here/build}"
if ((tests)); then
  # The browser test's one dependency, pinned by its lock file; it downloads no browser (Debian's chromium is used).
  browser_test="$here/tests/tools/edit/browser"
  if [ ! -d "$browser_test/node_modules/puppeteer-core" ] || [ "$browser_test/package-lock.json" -nt "$browser_test/node_modules" ]; then
    PUPPETEER_SKIP_DOWNLOAD=1 npm ci --prefix "$browser_test" --ignore-scripts --no-audit --no-fund --loglevel=error
  fi
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCITYMORPH_TESTS=ON -DCITYMORPH_PYTHON=ON >/dev/null
  cmake --build "$build" -j "$(nproc)"
else
  # The tests stay as they were configured (on only where their packages are installed); only the tool is built.
  python_option=()
  ((python)) && python_option=(-DCITYMORPH_PYTHON=ON)
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "${python_option[@]}" >/dev/null
  targets=(citymorph sample)
  ((python)) && targets+=(citymorph_python)
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
fi
