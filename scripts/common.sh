# Shared settings for the USER-SPHFRAC scripts (sourced, not run).
# Cache for the LAMMPS source and build, outside the source tree, reused by every clone.
SPHFRAC_CACHE=${SPHFRAC_CACHE:-${XDG_CACHE_HOME:-${HOME:-/var/tmp}/.cache}/sphfrac}
SPHFRAC_LAMMPS_SRC_CACHE="$SPHFRAC_CACHE/lammps-src-29Sep2021"
# The Python interpreter that sees Debian's python3-numpy/-matplotlib/-pytest.
SPHFRAC_PYTHON=${SPHFRAC_PYTHON:-/usr/bin/python3}
export SPHFRAC_CACHE SPHFRAC_PYTHON
lammps_source_dir() {
  if [ -n "${SPHFRAC_LAMMPS_SOURCE_DIR:-}" ]; then echo "$SPHFRAC_LAMMPS_SOURCE_DIR"
  else echo "$SPHFRAC_LAMMPS_SRC_CACHE"; fi
}
