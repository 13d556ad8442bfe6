#!/usr/bin/env python3
"""Table of the penny-crack runs (in.penny): the volume against Sneddon's, the finite cube removed.

    penny_table.py results/penny_nR*_L*.csv

Each csv is in.penny's output (step,time,p,V,V_sneddon) of one run, named penny_nR<R/dx>_L<L/R>.csv;
the last row is the state at rest. The free cube of side L opens more than an infinite body; to
leading order (the crack's far field decays as a force dipole's) V(L) = V_inf (1 + k (R/L)^3).
For every R/dx run in two or more cube sizes, V_inf and k are fitted (least squares); for an R/dx
run in one cube only, k is interpolated linearly in dx/R between the fitted ones (or taken from the
nearest). Printed: V/V_S per run, the fitted V_inf/V_S and k per R/dx, the effective radius
R_eff = R (V_inf/V_S)^(1/3) as R + c dx, and V_inf against Sneddon's volume of a disc of radius
R + dx/2 (the 2D tip model) and R + dx/4.
"""
import re
import sys

import numpy as np


def main(paths):
    runs = {}
    for p in paths:
        m = re.search(r"nR(\d+)_L(\d+)", p)
        if not m:
            raise SystemExit("%s: the name must contain nR<n>_L<m>" % p)
        d = np.genfromtxt(p, delimiter=",", names=True)
        runs.setdefault(int(m.group(1)), {})[int(m.group(2))] = float(d["V"][-1] / d["V_sneddon"][-1])
    print("| R/dx | L/R | V/V_S |")
    print("|---|---|---|")
    for n in sorted(runs):
        for L in sorted(runs[n]):
            print("| %d | %d | %.4f |" % (n, L, runs[n][L]))
    fits = {}
    for n, byL in runs.items():
        if len(byL) >= 2:
            L = np.array(sorted(byL), float)
            V = np.array([byL[int(x)] for x in L])
            A = np.vstack([np.ones_like(L), L ** -3.0]).T
            c = np.linalg.lstsq(A, V, rcond=None)[0]
            fits[n] = (c[0], c[1] / c[0], float(np.max(np.abs(A @ c - V))))
    known = sorted(fits)
    print()
    print("| R/dx | V_inf/V_S | k (V(L) = V_inf (1 + k (R/L)^3)) | from | R_eff = R + c dx: c | "
          "V_inf / V_S(R + dx/2) | V_inf / V_S(R + dx/4) |")
    print("|---|---|---|---|---|---|---|")
    for n in sorted(runs):
        if n in fits:
            Vinf, k, res = fits[n]
            how = "fit over L/R = %s (largest residual %.1e)" % (", ".join(str(x) for x in sorted(runs[n])), res)
        else:
            if not known:
                continue
            x = np.array([1.0 / m for m in known])
            ks = np.array([fits[m][1] for m in known])
            order = np.argsort(x)
            k = float(np.interp(1.0 / n, x[order], ks[order]))
            L, V = min(runs[n]), runs[n][min(runs[n])]
            Vinf = V / (1 + k / L ** 3)
            how = "L/R = %d, k interpolated" % L
        c = (Vinf ** (1.0 / 3.0) - 1.0) * n
        print("| %d | %.4f | %.2f | %s | %.3f | %.4f | %.4f |" % (
            n, Vinf, k, how, c, Vinf / (1 + 0.5 / n) ** 3, Vinf / (1 + 0.25 / n) ** 3))


if __name__ == "__main__":
    main(sys.argv[1:])
