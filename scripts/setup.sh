#!/usr/bin/env bash
# Installs every Debian 12 package citymorph needs to build and test, then configures and builds it.
# Idempotent: packages already present are skipped by apt-get, the build is incremental.
# Usage: scripts/setup.sh [build-dir]   (default: build)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libcgal-dev libgmp-dev libmpfr-dev           # exact geometry
  libgeographiclib-dev                         # projection to a local metric frame
  libgdal-dev                                  # OGR vector I/O
  libgeos-dev                                  # tests and benchmark: GEOS as an independent validity oracle
  libopencv-core-dev libopencv-imgproc-dev     # raster simplification (morphology)
  nlohmann-json3-dev                           # config and report JSON
  libocct-data-exchange-dev libocct-modeling-algorithms-dev  # tests read STEP/IGES back with OpenCASCADE
  gmsh                                         # tests mesh the written solids
  openfoam                                     # tests mesh the OpenFOAM case (blockMesh, snappyHexMesh, checkMesh, simpleFoam)
  libgtest-dev googletest                      # tests
)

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
build="${1:-$here/build}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
