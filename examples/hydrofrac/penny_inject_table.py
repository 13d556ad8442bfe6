#!/usr/bin/env python3
"""Breakdown and toughness-dominated growth of the penny-shaped hydraulic fracture (in.penny_inject).

    penny_inject_table.py RUN_DIR [RUN_DIR ...] [--png penny_inject.png]

Each RUN_DIR holds penny_inject_nR<n>.csv and log.penny_inject of one run (the deck's settings are
read from its PENNY_INJECT SETUP line). Printed per run: the pressure at the first failure and the
peak against p_c = (K_Ic/2) sqrt(pi/R0); over the samples from the first failure on with V >= Vmin
(default 1.3 V_c): the mean and largest error of the radius from the volume, R = (3 E' V/(16 p))^(1/3), and of
the failed-particle radius against R(V) = (3 E' V/(8 sqrt(pi) K_Ic))^(2/5), and of p against
p(V) = (pi^3 K_Ic^6/(12 E' V))^(1/5). No in-situ stress (sigma_n = 0).

--k K: the free cube's compliance term of penny_table.py, V(R, L) = V_S(R) (1 + K (R/L)^3); by
Irwin-Kies (G = (p^2/2) dC/dA, C = V/p) the cube raises K_I by sqrt(1 + 2 K (R/L)^3), so the breakdown
in the cube is p_c / sqrt(1 + 2 K (R0/L)^3) (column "p_c cube"; an estimate, not an exact solution).
"""
import argparse
import glob
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from sphfraclib import hydrofrac as hf  # noqa: E402


def setup_of(log):
    with open(log) as f:
        for line in f:
            if line.startswith("PENNY_INJECT SETUP"):
                w = line.split()
                return {w[k]: float(w[k + 1]) for k in range(2, len(w) - 1, 2)}
    raise SystemExit("%s: no PENNY_INJECT SETUP line" % log)


def variable_of(log, name, default):
    pat = re.compile(r"^variable\s+%s\s+index\s+(\S+)" % name)
    with open(log) as f:
        for line in f:
            m = pat.match(line)
            if m:
                return float(m.group(1))
    return default


def analyse(d, vmin_over_vc, kcube=None):
    log = os.path.join(d, "log.penny_inject")
    csv = glob.glob(os.path.join(d, "penny_inject_nR*.csv"))[0]
    s = setup_of(log)
    E, nu = variable_of(log, "E", 17e9), variable_of(log, "nu", 0.2)
    R0 = variable_of(log, "R0", 0.05)
    Ep = E / (1 - nu * nu)
    KIc = s["KIc"]
    t = np.genfromtxt(csv, delimiter=",", names=True)
    p, V = t["p"], t["V_crack"]
    pc = hf.penny_breakdown_pressure(KIc, R0)
    Vc = hf.penny_critical_volume(KIc, R0, Ep)
    failed = np.nonzero(t["n_failed"] > 0)[0]
    ip = int(np.argmax(p))
    first = failed[0] if failed.size else p.size
    sel = (np.arange(p.size) >= first) & (V >= vmin_over_vc * Vc)
    pc_cube = pc / math.sqrt(1 + 2 * kcube * (R0 / s["L"]) ** 3) if kcube is not None else float("nan")
    res = {"dir": d, "dx": s["dx"], "L": s["L"], "R0": R0, "l": s["l"], "pc": pc, "Vc": Vc, "pc_cube": pc_cube,
           "p_first": float(p[failed[0]]) if failed.size else float("nan"), "p_peak": float(p[ip]),
           "V_end_over_Vc": float(V[-1] / Vc), "R_failed_end": float(t["R_failed"][-1]),
           "n_failed": int(t["n_failed"][-1]), "n_samples": int(sel.sum()), "t": t, "Ep": Ep, "KIc": KIc}
    if sel.any():
        RK = hf.penny_radius(V[sel], KIc, Ep)
        Rv = hf.penny_radius_from_volume(V[sel], p[sel], Ep)
        er, ef = Rv / RK - 1, t["R_failed"][sel] / RK - 1
        epp = p[sel] / hf.penny_pressure(V[sel], KIc, Ep) - 1
        res.update(R_vol_err_mean=float(np.mean(er)), R_vol_err_max=float(np.max(np.abs(er))),
                   R_failed_err_mean=float(np.mean(ef)), R_failed_err_max=float(np.max(np.abs(ef))), p_err_mean=float(np.mean(epp)),
                   p_err_max=float(np.max(np.abs(epp))), R_end_formula=float(RK[-1]))
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--vmin", type=float, default=1.3, help="growth samples from this V/V_c on (default 1.3)")
    ap.add_argument("--png", default=None)
    ap.add_argument("--k", type=float, nargs="+", default=None,
                    help="the cube's compliance term k of each run (penny_table.py), one value or one per run")
    a = ap.parse_args()
    ks = a.k if a.k is None or len(a.k) == len(a.dirs) else a.k * len(a.dirs)
    rows = [analyse(d, a.vmin, ks[i] if ks else None) for i, d in enumerate(a.dirs)]
    print("| run | dx mm | R0/dx | l/dx | L/R0 | p_c MPa | p_c cube MPa | p first failure (err; err cube) | "
          "p peak (err) | V_end/V_c | samples | R from V err mean (max) | R failed err mean (max) | "
          "p(V) err mean (max) |")
    print("|" + "---|" * 14)
    f = lambda v: "%+.1f %%" % (100 * v)
    for r in rows:
        g = lambda k: r.get(k, float("nan"))
        print("| %s | %.2f | %.0f | %.2f | %.0f | %.4f | %.4f | %.4f (%s; %s) | %.4f (%s) | %.2f | %d | %s (%.1f %%) | %s (%.1f %%) | %s (%.1f %%) |" % (
            os.path.basename(os.path.normpath(r["dir"])), r["dx"] * 1e3, r["R0"] / r["dx"], r["l"] / r["dx"],
            r["L"] / r["R0"], r["pc"] * 1e-6, r["pc_cube"] * 1e-6, r["p_first"] * 1e-6, f(r["p_first"] / r["pc"] - 1),
            f(r["p_first"] / r["pc_cube"] - 1),
            r["p_peak"] * 1e-6, f(r["p_peak"] / r["pc"] - 1), r["V_end_over_Vc"], r["n_samples"],
            f(g("R_vol_err_mean")), 100 * g("R_vol_err_max"), f(g("R_failed_err_mean")),
            100 * g("R_failed_err_max"), f(g("p_err_mean")),
            100 * g("p_err_max")))
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
        for r in rows:
            t, Vc, Ep, KIc = r["t"], r["Vc"], r["Ep"], r["KIc"]
            lab = "R0/dx = %.0f, l/dx = %.2f" % (r["R0"] / r["dx"], r["l"] / r["dx"])
            line, = ax1.plot(t["V_crack"] / Vc, t["p"] / r["pc"], "-", lw=1, label=lab)
            Rv = hf.penny_radius_from_volume(t["V_crack"], t["p"], Ep)
            ax2.plot(t["V_crack"] / Vc, Rv / r["R0"], "-", lw=1, color=line.get_color(), label=lab + ": from V, p")
            ax2.plot(t["V_crack"] / Vc, t["R_failed"] / r["R0"], ":", lw=1, color=line.get_color(),
                     label=lab + ": failed particles")
        Vg = np.linspace(1.0, max(max(r["V_end_over_Vc"] for r in rows), 1.5), 100)
        r0 = rows[0]
        ax1.plot(Vg, hf.penny_pressure(Vg * r0["Vc"], r0["KIc"], r0["Ep"]) / r0["pc"], "k--", lw=1,
                 label="toughness-dominated p(V)")
        ax2.plot(Vg, hf.penny_radius(Vg * r0["Vc"], r0["KIc"], r0["Ep"]) / r0["R0"], "k--", lw=1,
                 label="R(V) = (3E'V/(8 sqrt(pi) K_Ic))^(2/5)")
        ax1.set_xlabel("V_crack / V_c")
        ax1.set_ylabel("p / p_c")
        ax2.set_xlabel("V_crack / V_c")
        ax2.set_ylabel("R / R0")
        ax2.set_ylim(0.8, None)
        for ax in (ax1, ax2):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6)
        fig.suptitle("Penny-shaped hydraulic fracture, toughness-dominated (in.penny_inject)", fontsize=9)
        fig.tight_layout()
        fig.savefig(a.png, dpi=110)


if __name__ == "__main__":
    main()
