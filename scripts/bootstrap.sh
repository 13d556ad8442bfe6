#!/usr/bin/env bash
# Install dependencies (apt, as root or via sudo), build (or reuse the cached) LAMMPS and build
# USER-SPHFRAC into ./build. Idempotent: a second run only rebuilds what changed.
#   SPHFRAC_LAMMPS_SOURCE_DIR=/path/to/lammps   use your own LAMMPS source tree
#   SPHFRAC_CACHE=/path                         cache for the LAMMPS source and build (default ~/.cache/sphfrac)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
lammps_build=$(bash scripts/build-lammps.sh | tail -n 1)
cmake -S . -B build -D LAMMPS_BUILD_DIR="$lammps_build" -D SPHFRAC_PYTHON=/usr/bin/python3 >build-configure.log 2>&1 || {
  cat build-configure.log >&2; echo "bootstrap: configuring USER-SPHFRAC failed" >&2; exit 1; }
cmake --build build -j "$(nproc)" >build-compile.log 2>&1 || {
  tail -n 40 build-compile.log >&2; echo "bootstrap: building USER-SPHFRAC failed (see build-compile.log)" >&2; exit 1; }
rm -f build-configure.log build-compile.log
echo "bootstrap: ready: build/lmp, build/sphfracplugin.so (LAMMPS in $lammps_build)"
