#!/usr/bin/env python3
"""Centrally cracked Brazilian disc in mixed mode: failure nonlocal/gmts against GMTS.

D = 0.1 m, crack 2a = 0.03 m at beta from the loading diameter (a pair cut plus the band of
particles within dx/2, as 'sphfrac run --test brazilian --fissure-list' draws it), K_Ic = 0.1 MPa
sqrt(m), sigma_t = 1 MPa (l = 3.18 mm, r_c = l/2 = 1.59 mm).  Runs the cases one after the other
(skipping those already done) and prints the table of results.md: peak load, P(beta)/P(0), the
initiation load (the load at the first failure) and the kink angle of the wings
(tools/sphfraclib/mixedmode.py wing_kinks) beside the GMTS prediction (sphfrac predict --test
brazilian).

    study.py --runs DIR [--crit gmts,nonlocal] [--nx 60,80,100] [--beta 0,10,15,20,25,30]
             [--contact no|FACTOR] [--table-only]
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "tools"))
from sphfraclib import mixedmode as mm  # noqa: E402

D, TWO_A, KIC, SIGT = 0.1, 0.03, 0.1e6, 1e6


def case_dir(runs, crit, beta, nx):
    return os.path.join(runs, "%s_b%g_nx%d" % (crit, beta, nx))


def run_case(runs, crit, beta, nx, contact):
    out = case_dir(runs, crit, beta, nx)
    if os.path.exists(os.path.join(out, "summary.json")):
        return out
    os.makedirs(runs, exist_ok=True)
    fl = os.path.join(runs, "fissure_b%g.csv" % beta)
    with open(fl, "w") as fh:
        fh.write("xc,yc,length,angle_deg\n0,0,%g,%g\n" % (TWO_A, 90.0 - beta))
    cmd = [sys.executable, os.path.join(REPO, "tools", "sphfrac"), "run", "-q", "--test", "brazilian",
           "--diameter", str(D), "--nx", str(nx), "--fissure-list", fl, "--var", "KIc", str(KIC),
           "--out", out]
    if crit == "gmts":
        cmd += ["--var", "pairextra", "failure nonlocal/gmts"]
    if contact is not None:
        cmd += ["--var", "contact", contact]
    subprocess.run(cmd, check=True)
    return out


def measure(out):
    s = json.load(open(os.path.join(out, "summary.json")))
    L = np.genfromtxt(os.path.join(out, "load.csv"), delimiter=",", names=True)
    t1 = s["first_failure"]["time_s"]
    k1, k2 = mm.wing_kinks(out)
    return {"peak": s["peak_load_N_per_m"], "init": float(np.interp(t1, L["time"], L["load"])),
            "kinks": (k1, k2)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", required=True)
    ap.add_argument("--crit", default="gmts")
    ap.add_argument("--nx", default="60,80,100")
    ap.add_argument("--beta", default="0,10,15,20,25,30")
    ap.add_argument("--contact", default=None, help="contact of the deck (default: the deck's 0.5)")
    ap.add_argument("--table-only", action="store_true")
    args = ap.parse_args()
    betas = [float(b) for b in args.beta.split(",")]
    ref = {r["beta"]: r for r in mm.brazilian_gmts(D, TWO_A, KIC, SIGT, betas)}
    print("| criterion | nx | beta | peak [kN/m] | P/P(0) | initiation [kN/m] | GMTS P/P(0) | "
          "model / GMTS | kink tips [deg] | GMTS kink |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for crit in args.crit.split(","):
        for nx in (int(n) for n in args.nx.split(",")):
            p0 = None
            for b in betas:
                out = case_dir(args.runs, crit, b, nx)
                if not args.table_only:
                    run_case(args.runs, crit, b, nx, args.contact)
                if not os.path.exists(os.path.join(out, "summary.json")):
                    continue
                m = measure(out)
                if b == 0.0:
                    p0 = m["peak"]
                ratio = m["peak"] / p0 if p0 else float("nan")
                print("| %s | %d | %g | %.1f | %.3f | %.1f | %.3f | %+.0f %% | %.0f / %.0f | %.0f |"
                      % (crit, nx, b, m["peak"] * 1e-3, ratio, m["init"] * 1e-3, ref[b]["ratio"],
                         100.0 * (ratio / ref[b]["ratio"] - 1.0), m["kinks"][0], m["kinks"][1],
                         ref[b]["kink_deg"]))


if __name__ == "__main__":
    main()
