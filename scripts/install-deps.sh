#!/usr/bin/env bash
# Install everything USER-SPHFRAC needs on Debian 12 (bookworm). Idempotent.
# Runs apt as root, or through sudo when not root.
#   - compiler, CMake, Open MPI, Eigen, GoogleTest
#   - Debian's Python packages used by tools/ and tests/ (run under /usr/bin/python3)
#   - Sphinx and a local MathJax for the HTML docs (scripts/build-docs.sh)
#   - Slurm and munge for the cluster-sweep test (tests/python/test_slurm.py starts its own
#     single-node Slurm in a temporary directory; it uses no /etc/slurm and no system daemon)
#   - the LAMMPS 29Sep2021 source from Debian's *source* package (needs a deb-src entry)
# Skip the LAMMPS source download with SPHFRAC_LAMMPS_SOURCE_DIR=/your/lammps (your own tree).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=scripts/common.sh
. "$here/common.sh"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: not root and no sudo: install the packages listed in $0 by hand" >&2; exit 1; fi
fi
export DEBIAN_FRONTEND=noninteractive

PKGS=(build-essential cmake git pkg-config dpkg-dev
      openmpi-bin libopenmpi-dev libeigen3-dev libgtest-dev googletest
      libjpeg-dev libpng-dev zlib1g-dev
      python3-numpy python3-matplotlib python3-pytest
      python3-sphinx libjs-mathjax
      slurmctld slurmd slurm-client munge)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

need_src=1
if [ -n "${SPHFRAC_LAMMPS_SOURCE_DIR:-}" ]; then need_src=0; fi
if [ -f "$SPHFRAC_LAMMPS_SRC_CACHE/src/version.h" ]; then need_src=0; fi

# deb-src entry for the same suites as the binary entries, so `apt-get source lammps` works
srcfile=/etc/apt/sources.list.d/sphfrac-deb-src.sources
added_src=0
if [ "$need_src" = 1 ] && ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && \
   ! grep -qs '^deb-src' /etc/apt/sources.list; then
  echo "install-deps: adding deb-src entry $srcfile"
  $SUDO tee "$srcfile" >/dev/null <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  added_src=1
fi

if [ "${#missing[@]}" -gt 0 ] || [ "$added_src" = 1 ] || { [ "$need_src" = 1 ] && ! apt-cache showsrc lammps >/dev/null 2>&1; }; then
  echo "install-deps: apt-get update"
  $SUDO apt-get update -q
fi
if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ "$need_src" = 1 ]; then
  echo "install-deps: fetching LAMMPS source (apt-get source lammps) into $SPHFRAC_CACHE"
  mkdir -p "$SPHFRAC_CACHE/dl"
  ( cd "$SPHFRAC_CACHE/dl" && apt-get source --download-only lammps )
  dsc=$(ls "$SPHFRAC_CACHE"/dl/lammps_*.dsc | head -n 1)
  rm -rf "$SPHFRAC_LAMMPS_SRC_CACHE.tmp"
  dpkg-source --no-check -x "$dsc" "$SPHFRAC_LAMMPS_SRC_CACHE.tmp" >/dev/null
  [ -f "$SPHFRAC_LAMMPS_SRC_CACHE.tmp/src/version.h" ] || { echo "install-deps: unpacked LAMMPS source has no src/version.h" >&2; exit 1; }
  rm -rf "$SPHFRAC_LAMMPS_SRC_CACHE"
  mv "$SPHFRAC_LAMMPS_SRC_CACHE.tmp" "$SPHFRAC_LAMMPS_SRC_CACHE"
  rm -rf "$SPHFRAC_CACHE/dl"
fi
echo "install-deps: done (LAMMPS source: $(lammps_source_dir))"
