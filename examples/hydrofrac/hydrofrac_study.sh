#!/bin/bash
# Breakdown and KGD study of results.md: notch a0 = 0.06 m in the 0.6 m plate, l = (K_Ic/sigma_t)^2/pi
# = 6 mm (K_Ic = 0.1373 MPa m^0.5, sigma_t = 1 MPa: a0/l = 10), four spacings, without and with an
# in-situ stress of 1 MPa normal to the notch (and 2 MPa along it, so that the normal stress is the
# minimum and the crack stays in its plane). Run from a scratch directory:
#   bash /path/to/examples/hydrofrac/hydrofrac_study.sh && python3 /path/to/examples/hydrofrac/hydrofrac_table.py
T=$(cd "$(dirname "$0")/../.." && pwd)/tools/sphfrac
for nx in 50 76 100 130; do
  for sn in 0 1e6; do
    d=nx${nx}_sn${sn}
    [ -f $d/summary.json ] && continue
    if [ $sn = 0 ]; then ins=""; else ins="--insitu 2e6 $sn"; fi
    /usr/bin/python3 $T run --test hydrofrac --nx $nx --notch 0.06 --var KIc 137300 --var sigt 1e6 $ins --out $d -q
  done
done
# The issue's worked material (K_Ic = 0.3 MPa m^0.5, sigma_t = 1 MPa: l = 28.6 mm) with a0 = 0.1 m
# (a0/l = 3.5) in a 1.5 m plate (6 times the KGD half-length at 4 V_c) at l/dx = 3.0 (nx 158,
# 25,000 particles; about 5 minutes on 2 cores)
d=w1.5_nx158_a0.1
[ -f $d/summary.json ] || /usr/bin/python3 $T run --test hydrofrac --width 1.5 --nx 158 --notch 0.1 --var KIc 0.3e6 --var sigt 1e6 --out $d -q
