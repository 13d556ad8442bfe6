#!/usr/bin/env bash
# The main job on the default example: set-up, then scheme A2 (fissure length 0.04 m, 18 fissures,
# 45 degrees), seed 1, end to end: specimen, LAMMPS run, stress-strain curve, crack images, summary.
# Output in runs/A2_s1/. Options are passed to 'tools/sphfrac run' (e.g. --nx 100, --np 2).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/bootstrap.sh
exec /usr/bin/python3 tools/sphfrac run --scheme A2 --seed 1 --out runs/A2_s1 "$@"
