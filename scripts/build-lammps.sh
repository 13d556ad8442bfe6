#!/usr/bin/env bash
# Build (once) the LAMMPS library + executable that USER-SPHFRAC runs with:
# shared libs, MPI, OpenMP, PLUGIN, MACHDYN (the benchmark baseline), exceptions on.
# The build is cached in $SPHFRAC_CACHE keyed by LAMMPS version, source path and
# configuration, so every clone on this machine reuses it. Prints the build dir last.
#   SPHFRAC_LAMMPS_SOURCE_DIR=/path/to/lammps   use your own LAMMPS tree
#   SPHFRAC_JOBS=N                              parallel compile jobs (default: nproc)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
. "$here/common.sh"

src=$(lammps_source_dir)
if [ ! -f "$src/src/version.h" ] || [ ! -f "$src/cmake/CMakeLists.txt" ]; then
  echo "build-lammps: no LAMMPS source tree at '$src' (expected src/version.h and cmake/CMakeLists.txt)." >&2
  echo "build-lammps: run scripts/install-deps.sh, or set SPHFRAC_LAMMPS_SOURCE_DIR to your LAMMPS tree." >&2
  exit 1
fi
src=$(cd "$src" && pwd)

OPTS=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=on
      -DLAMMPS_EXCEPTIONS=on -DPKG_PLUGIN=on -DPKG_OPENMP=on -DPKG_MACHDYN=on
      -DDOWNLOAD_EIGEN3=off -DWITH_JPEG=off -DWITH_PNG=on -DWITH_FFMPEG=off -DWITH_GZIP=on
      -DPKG_PYTHON=off -DBUILD_TOOLS=off -DENABLE_TESTING=off -DLAMMPS_SIZES=smallbig)
ver=$(sed -n 's/^#define LAMMPS_VERSION "\(.*\)"/\1/p' "$src/src/version.h" | tr -d ' ')
key=$(printf '%s\n' "$src" "${OPTS[*]}" "$(cat "$src/src/version.h")" | sha1sum | cut -c1-10)
bdir="$SPHFRAC_CACHE/lammps-build-$ver-$key"
stamp="$bdir/.sphfrac-complete"

if [ ! -f "$stamp" ] || [ ! -e "$bdir/liblammps.so" ] || [ ! -x "$bdir/lmp" ]; then
  echo "build-lammps: building LAMMPS $ver from $src into $bdir (about 5 min on 2 cores)" >&2
  mkdir -p "$bdir"
  jobs=${SPHFRAC_JOBS:-$(nproc)}
  log="$bdir/build.log"
  { cmake -S "$src/cmake" -B "$bdir" "${OPTS[@]}" && cmake --build "$bdir" -j "$jobs"; } >"$log" 2>&1 || {
    echo "build-lammps: LAMMPS build failed; last lines of $log:" >&2; tail -n 30 "$log" >&2; exit 1; }
  printf '%s\n' "$src" > "$stamp"
fi
echo "$bdir"
