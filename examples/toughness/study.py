#!/usr/bin/python3
"""Validation studies of the toughness mode of pair_style sphfrac.

    examples/toughness/study.py run   [--cases centre,refine] [--nx 100,200] [--modes paper,toughness]
    examples/toughness/study.py table                         # rebuild results/ from the runs

Cases (each run with ``tools/sphfrac run``, one directory per case under --runs, default
runs/toughness; a case whose summary.json exists is skipped, so an interrupted study resumes):

* ``centre``: a straight centre crack 2a (default 0.06, 0.12, 0.24 m) normal to the load in the
  0.6 m plate, given to ``tools/sphfrac fissures --fissure-list`` as one row
  ``0.3,0.3,2a,0``.  The crack lies between two particle rows; ``--fissure-width 0`` flags no
  particle, so the crack is the pair cut of the segment file alone (a sharp crack of exactly
  the given length at every dx).
* ``refine``: scheme A2, seed 1.

Modes: ``paper`` (the deck's default, KIc none: the paper's local criterion), ``toughness``
(``--var KIc VALUE``, default 0.3e6 Pa sqrt(m); the A2 fissures are then pair cuts only, the
default of 'sphfrac run' in the toughness mode), ``toughband`` (the toughness mode with the A2
fissures drawn as in the paper mode, a band of failed particles within dx/2: the refine case
only), ``toughcut`` (toughness mode with ``--var crackcut yes``) and ``papercut`` (paper
criterion with crack cuts).  Runs go through ``nice -n 10`` with at most
--jobs (default 2) at once.  ``table`` writes results/centre_crack.{md,csv},
results/refinement.{md,csv} and the figures, with the predictions of
``tools/sphfraclib/toughness.py`` (sphfrac predict).
"""

import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(REPO, "tools", "sphfrac")
sys.path.insert(0, os.path.join(REPO, "tools"))
from sphfraclib import toughness as tg      # noqa: E402

W = 0.6
SIGT = 1e6
#: mode -> deck variables (KIc is filled in from --KIc)
MODES = {"paper": [], "toughness": [("KIc", None)],
         "toughcut": [("KIc", None), ("crackcut", "yes")], "papercut": [("crackcut", "yes")],
         "toughband": [("KIc", None)]}
#: modes whose preset fissures are drawn as a band of failed particles dx/2 either side (the
#: paper's drawing; 'sphfrac run' draws them so in the paper mode, and as pair cuts only in the
#: toughness mode unless --fissure-width is given)
BAND_MODES = ("toughband",)


def case_dir(runs, kind, mode, nx, two_a=None):
    if kind == "centre":
        return os.path.join(runs, "centre_%s_2a%.3f_nx%d" % (mode, two_a, nx))
    return os.path.join(runs, "A2s1_%s_nx%d" % (mode, nx))


def find_case(runs, kind, mode, nx, two_a=None):
    """table: the case's directory in the first of the comma-separated run directories that
    holds it (e.g. new toughness-mode runs beside older paper-mode runs); else the first."""
    dirs = [r for r in runs.split(",") if r]
    for r in dirs:
        d = case_dir(r, kind, mode, nx, two_a)
        if os.path.isfile(os.path.join(d, "summary.json")) or os.path.isfile(
                os.path.join(d, "stress_strain.csv")):
            return d
    return case_dir(dirs[0], kind, mode, nx, two_a)


def build_cases(args):
    cases = []
    for nx in args.nx:
        for mode in args.modes:
            if "centre" in args.cases and mode not in BAND_MODES:
                for two_a in args.two_a:
                    cases.append(("centre", mode, nx, two_a))
            if "refine" in args.cases:
                cases.append(("refine", mode, nx, None))
    return cases


def run_one(args, case):
    kind, mode, nx, two_a = case
    d = case_dir(args.runs, kind, mode, nx, two_a)
    if os.path.isfile(os.path.join(d, "summary.json")):
        return d, "skipped (done)", 0.0
    os.makedirs(d, exist_ok=True)
    nice = ["nice", "-n", str(args.nice)] if args.nice else []
    cmd = nice + [sys.executable, TOOL, "run", "-q", "--out", d, "--nx", str(nx)]
    if kind == "centre":
        spec = os.path.join(d, "crack")
        with open(spec + ".list.csv", "w") as fh:
            fh.write("# centre crack 2a = %g m normal to the load\nxc,yc,length,angle_deg\n"
                     "%r,%r,%r,0\n" % (two_a, W / 2, W / 2, two_a))
        gen = [sys.executable, TOOL, "fissures", "--nx", str(nx), "--fissure-width", "0",
               "--fissure-list", spec + ".list.csv", "-o", spec]
        r = subprocess.run(gen, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           universal_newlines=True)
        if r.returncode != 0:
            return d, "FAILED to generate: " + r.stdout.strip(), 0.0
        cmd += ["--data", spec]
    else:
        cmd += ["--scheme", "A2", "--seed", "1"]
        if mode in BAND_MODES:
            cmd += ["--fissure-width", repr(0.5 * W / nx)]
    for name, value in MODES[mode]:
        cmd += ["--var", name, repr(args.KIc) if value is None else value]
    for name, value in args.var:
        cmd += ["--var", name, value]
    if args.lmp:
        cmd += ["--lmp", args.lmp]
    if args.deck:
        cmd += ["--deck", args.deck]
    t0 = time.time()
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       universal_newlines=True)
    dt = time.time() - t0
    if r.returncode != 0:
        return d, "FAILED: " + r.stdout.strip()[-400:], dt
    return d, r.stdout.strip().splitlines()[-1], dt


def cmd_run(args):
    cases = build_cases(args)
    print("study: %d cases, jobs %d" % (len(cases), args.jobs), flush=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        futs = {ex.submit(run_one, args, c): c for c in cases}
        for f in concurrent.futures.as_completed(futs):
            d, msg, dt = f.result()
            print("%s [%.0f s]: %s" % (os.path.basename(d), dt, msg), flush=True)
    return 0


# ---------------------------------------------------------------- tables

def peak_from_csv(d):
    """Peak of a run stopped after its peak (no summary.json): the largest stress of
    stress_strain.csv, accepted only if the curve has since fallen below half of it (the peak is
    behind).  Returns a minimal summary dict or None."""
    try:
        with open(os.path.join(d, "stress_strain.csv"), newline="") as fh:
            rows = [(float(r["strain"]), float(r["stress"]), int(r["n_tensile"]),
                     int(r["n_shear"])) for r in csv.DictReader(fh)]
    except (OSError, ValueError, KeyError):
        return None
    if not rows:
        return None
    k = max(range(len(rows)), key=lambda i: rows[i][1])
    if min(r[1] for r in rows[k:]) > 0.5 * rows[k][1]:
        return None
    return {"peak_stress_Pa": rows[k][1], "strain_at_peak": rows[k][0], "E_GPa": None,
            "n_tensile": rows[k][2], "n_shear": rows[k][3], "_from_csv": True}


def load(d):
    p = os.path.join(d, "summary.json")
    if not os.path.isfile(p):
        s = peak_from_csv(d)
        if s is not None:
            s["_loop"] = s["_cpu"] = None
        return s
    with open(p) as fh:
        s = json.load(fh)
    if s.get("peak_stress_Pa") is None:
        # an interrupted or failed case (sphfrac run marks it in summary.json): what its CSV shows
        s = peak_from_csv(d)
        if s is not None:
            s["_loop"] = s["_cpu"] = None
        return s
    loop = None
    cpu = None
    try:        # LAMMPS 'Loop time of T on P procs for N steps with A atoms', 'X% CPU use ...'
        with open(os.path.join(d, "log.lammps")) as fh:
            for line in fh:
                if line.startswith("Loop time of"):
                    t = line.split()
                    loop = (float(t[3]), int(t[5]), int(t[8]), int(t[11]))
                elif "% CPU use" in line:
                    cpu = float(line.split("%")[0]) / 100.0
    except (OSError, ValueError):
        pass
    s["_loop"] = loop
    s["_cpu"] = cpu
    return s


def first_failure(d):
    """Nominal stress [Pa] at the first stress_strain.csv sample with a failed particle."""
    try:
        with open(os.path.join(d, "stress_strain.csv"), newline="") as fh:
            for r in csv.DictReader(fh):
                if int(r["n_tensile"]) + int(r["n_shear"]) > 0:
                    return float(r["stress"])
    except (OSError, ValueError, KeyError):
        return None
    return None


def cost(s):
    """CPU seconds per particle-step: loop time x procs x LAMMPS' CPU-use fraction / (steps x
    atoms) (the CPU time, not the wall time: the machine is shared)."""
    if not s or not s.get("_loop") or not s.get("_cpu"):
        return None
    t, p, n, a = s["_loop"]
    return t * p * s["_cpu"] / (n * a) if n and a else None


def fmt(v, f="%.4f"):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f % v


def cmd_table(args):
    res = args.results
    os.makedirs(res, exist_ok=True)
    nxs = args.centre_nx or args.nx
    preds = {two_a: tg.predictions(args.KIc, SIGT, 0.5 * two_a, W) for two_a in args.two_a}
    l = tg.material_length(args.KIc, SIGT)
    rows = []
    for two_a in args.two_a:
        p = preds[two_a]
        for nx in nxs:
            dx = W / nx
            for mode in args.modes:
                s = load(find_case(args.runs, "centre", mode, nx, two_a))
                peak = s["peak_stress_Pa"] if s else None
                first = first_failure(find_case(args.runs, "centre", mode, nx, two_a)) if s else None
                pred = p["nonlocal"] if mode.startswith("tough") else None
                rows.append({
                    "two_a_m": two_a, "nx": nx, "dx_mm": 1e3 * dx, "l_over_dx": l / dx,
                    "mode": mode, "peak_MPa": peak * 1e-6 if peak else None,
                    "pred_MPa": pred * 1e-6 if pred else None,
                    "err_pred_pct": 100 * (peak / pred - 1) if peak and pred else None,
                    "first_failure_MPa": first * 1e-6 if first else None,
                    "err_first_pct": 100 * (first / pred - 1) if first and pred else None,
                    "lefm_MPa": p["lefm"] * 1e-6,
                    "err_lefm_pct": 100 * (peak / p["lefm"] - 1) if peak else None,
                    "tcd_pm_MPa": p["tcd_point"] * 1e-6,
                    "K_implied_MPa_sqrtm": tg.implied_toughness(peak, 0.5 * two_a, W) * 1e-6
                    if peak else None,
                    "E_GPa": s["E_GPa"] if s else None,
                    "n_tensile": s["n_tensile"] if s else None,
                    "n_shear": s["n_shear"] if s else None,
                    "cost_us": cost(s) * 1e6 if cost(s) else None,
                    "run": ("stopped after the peak (peak from stress_strain.csv)"
                            if s and s.get("_from_csv") else "yes") if s else "NOT RUN"})
    keys = list(rows[0].keys())
    with open(os.path.join(res, "centre_crack.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if v is None else (("%.6g" % v) if isinstance(v, float) else v))
                        for k, v in r.items()})
    L = ["# Centre crack 2a in the 0.6 m x 0.6 m plate: predicted vs measured peak", "",
         "sigma_t = 1 MPa, K_Ic = %g MPa sqrt(m) (toughness mode), l = (K_Ic/sigma_t)^2/pi = "
         "%.2f mm, averaging radius R = %.4f l = %.2f mm; plane stress, E = 17 GPa, nu = 0.2. "
         "Prediction of the toughness mode: `tools/sphfrac predict --KIc %g` (bell-weighted "
         "average of the exact Westergaard field, largest principal stress, divided by the "
         "finite-width factor sqrt(sec(pi a/W))); LEFM K_Ic/(sqrt(pi a) sqrt(sec(pi a/W))); "
         "TCD point method. K implied = peak sqrt(pi a) sqrt(sec(pi a/W))."
         % (args.KIc * 1e-6, 1e3 * l, preds[args.two_a[0]]["c"], 1e3 * preds[args.two_a[0]]["R"],
            args.KIc), "",
         "| 2a [m] | a/l | dx [mm] | l/dx | mode | peak [MPa] | model prediction [MPa] | "
         "vs prediction | first failure [MPa] (vs prediction) | LEFM [MPa] | vs LEFM | "
         "TCD-PM [MPa] | K implied [MPa√m] | tensile / shear | CPU µs per particle-step |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["peak_MPa"] is None and r["mode"] not in ("paper", "toughness"):
            continue        # optional modes: only the cases that were run
        L.append("| %.2f | %.2f | %.0f | %.1f | %s | %s | %s | %s | %s | %.4f | %s | %.4f | %s | %s | %s |"
                 % (r["two_a_m"], 0.5 * r["two_a_m"] / l, r["dx_mm"], r["l_over_dx"], r["mode"],
                    (fmt(r["peak_MPa"]) + ("*" if r["run"].startswith("stopped") else ""))
                    if r["peak_MPa"] else "not run",
                    fmt(r["pred_MPa"]), fmt(r["err_pred_pct"], "%+.1f %%"),
                    (fmt(r["first_failure_MPa"]) + (" (%+.1f %%)" % r["err_first_pct"]
                                                    if r["err_first_pct"] is not None else ""))
                    if r["first_failure_MPa"] else "–", r["lefm_MPa"],
                    fmt(r["err_lefm_pct"], "%+.1f %%"), r["tcd_pm_MPa"],
                    fmt(r["K_implied_MPa_sqrtm"], "%.3f"),
                    "%s / %s" % (r["n_tensile"], r["n_shear"]) if r["peak_MPa"] else "–",
                    fmt(r["cost_us"], "%.3f")))
    L.append("")
    L.append("\\* the run ended after its peak (the stress had fallen below half of it) without "
             "the deck's final summary (stopped, or its post-run commands failed); the peak, the "
             "first failure and the counts are read from stress_strain.csv.")
    L.append("")
    with open(os.path.join(res, "centre_crack.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")

    # refinement: A2 seed 1 and the 2a = 0.24 m crack, both modes
    nxs = args.nx
    R = ["# Resolution study: peak [MPa] at dx = %s mm" % " / ".join("%.0f" % (600.0 / n) for n in nxs),
         "", "| specimen | mode | " + " | ".join("nx %d (dx %.0f mm)" % (n, 600.0 / n) for n in nxs)
         + " | change between successive spacings |", "|---|---|" + "---|" * len(nxs) + "---|"]
    rrows = []
    label_mark = False
    for label, kind, two_a in (("A2 seed 1", "refine", None), ("centre crack 2a = 0.24 m",
                                                                "centre", 0.24)):
        if kind == "centre" and 0.24 not in args.two_a:
            continue
        for mode in args.modes:
            peaks = []
            marks = []
            for nx in nxs:
                s = load(find_case(args.runs, kind, mode, nx, two_a))
                peaks.append(s["peak_stress_Pa"] * 1e-6 if s else None)
                marks.append("*" if s and s.get("_from_csv") else "")
                if s and s.get("_from_csv"):
                    label_mark = True
                rrows.append({"specimen": label, "mode": mode, "nx": nx,
                              "peak_MPa": peaks[-1], "E_GPa": s["E_GPa"] if s else None,
                              "cost_us": cost(s) * 1e6 if cost(s) else None})
            ch = []
            have = [(600.0 / n, p) for n, p in zip(nxs, peaks) if p]
            for (d0, p0), (d1, p1) in zip(have, have[1:]):
                ch.append("%.0f → %.0f mm: %+.1f %%" % (d0, d1, 100 * (p1 / p0 - 1)))
            if not ch:
                ch.append("–")
            if not any(peaks) and mode not in ("paper", "toughness"):
                continue
            R.append("| %s | %s | %s | %s |" % (label, mode, " | ".join(
                (fmt(p) + m) if p else "not run" for p, m in zip(peaks, marks)), ", ".join(ch)))
    R.append("")
    if label_mark:
        R.append("A value marked * comes from a run stopped after its peak (stress_strain.csv).")
        R.append("")
    with open(os.path.join(res, "refinement.md"), "w") as fh:
        fh.write("\n".join(R) + "\n")
    with open(os.path.join(res, "refinement.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, ["specimen", "mode", "nx", "peak_MPa", "E_GPa", "cost_us"])
        w.writeheader()
        for r in rrows:
            w.writerow({k: ("" if v is None else (("%.6g" % v) if isinstance(v, float) else v))
                        for k, v in r.items()})
    figures(args, rows, rrows, preds, res)
    print("study: wrote %s" % ", ".join(os.path.join(res, f) for f in
                                       ("centre_crack.md", "centre_crack.csv", "refinement.md",
                                        "refinement.csv", "fig_centre_crack.png",
                                        "fig_refinement.png")))
    return 0


def figures(args, rows, rrows, preds, res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    a = np.linspace(0.01, 0.15, 60)
    ax.plot(2 * a, [tg.lefm_strength(args.KIc, x, W) * 1e-6 for x in a], "k--", label="LEFM")
    ax.plot(2 * a, [tg.tcd_point_strength(args.KIc, SIGT, x, W) * 1e-6 for x in a], "k:",
            label="TCD point method")
    ta = sorted(preds)
    ax.plot(ta, [preds[t]["nonlocal"] * 1e-6 for t in ta], "ks-", mfc="none",
            label="toughness-mode prediction")
    marks = {100: "o", 200: "^", 300: "D"}
    colors = {"paper": "tab:red", "toughness": "tab:blue", "toughcut": "tab:green",
              "papercut": "tab:orange", "toughband": "tab:purple"}
    for mode in args.modes:
        col = colors[mode]
        for nx in args.nx:
            pts = [(r["two_a_m"], r["peak_MPa"]) for r in rows
                   if r["mode"] == mode and r["nx"] == nx and r["peak_MPa"]]
            if pts:
                x, y = zip(*pts)
                ax.plot(x, y, marks.get(nx, "x"), color=col, ls="-", lw=0.8,
                        label="%s mode, dx = %.0f mm" % (mode, 600.0 / nx))
    ax.set_xlabel("crack length 2a [m]")
    ax.set_ylabel("peak stress [MPa]")
    ax.set_ylim(0, 1.05)
    ax.set_title("Centre crack, sigma_t = 1 MPa, K_Ic = %g MPa sqrt(m)" % (args.KIc * 1e-6),
                 fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(res, "fig_centre_crack.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for spec, ls in (("A2 seed 1", "-"), ("centre crack 2a = 0.24 m", "--")):
        for mode in args.modes:
            col = colors[mode]
            pts = [(600.0 / r["nx"], r["peak_MPa"]) for r in rrows
                   if r["specimen"] == spec and r["mode"] == mode and r["peak_MPa"]]
            if pts:
                x, y = zip(*pts)
                ax.plot(x, y, "o", color=col, ls=ls, label="%s, %s mode" % (spec, mode))
    ax.set_xlabel("particle spacing dx [mm]")
    ax.set_ylabel("peak stress [MPa]")
    ax.set_xlim(0, 7)
    ax.set_ylim(0, None)
    ax.legend(fontsize=7)
    ax.set_title("Resolution dependence of the peak", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(res, "fig_refinement.png"), dpi=120)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("action", choices=("run", "table"))
    p.add_argument("--cases", default="centre,refine", help="centre, refine (comma-separated)")
    p.add_argument("--modes", default="paper,toughness")
    p.add_argument("--nx", default="100,200", help="comma-separated nx (default 100,200)")
    p.add_argument("--two-a", default="0.06,0.12,0.24", help="centre crack lengths 2a [m]")
    p.add_argument("--centre-nx", help="table: nx of the centre-crack table (default --nx)")
    p.add_argument("--KIc", type=float, default=0.3e6, help="toughness mode K_Ic [Pa sqrt(m)]")
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                   help="further deck variables for every case")
    p.add_argument("--lmp", help="LAMMPS executable (default: the tool's; give a frozen copy for long studies)")
    p.add_argument("--deck", help="deck (default examples/tension/in.tension; give a frozen copy for long studies)")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--nice", type=int, default=10)
    p.add_argument("--runs", default=os.path.join(REPO, "runs", "toughness"),
                   help="run directory (table: a comma-separated list, searched in order)")
    p.add_argument("--results", default=os.path.join(HERE, "results"))
    args = p.parse_args(argv)
    args.cases = [c for c in args.cases.split(",") if c]
    args.modes = [m for m in args.modes.split(",") if m]
    args.nx = [int(v) for v in args.nx.split(",") if v]
    args.two_a = [float(v) for v in args.two_a.split(",") if v]
    args.centre_nx = [int(v) for v in args.centre_nx.split(",") if v] if args.centre_nx else None
    for c in args.cases:
        if c not in ("centre", "refine"):
            p.error("unknown case %r" % c)
    for m in args.modes:
        if m not in MODES:
            p.error("unknown mode %r (choose from %s)" % (m, ", ".join(MODES)))
    return cmd_run(args) if args.action == "run" else cmd_table(args)


if __name__ == "__main__":
    sys.exit(main())
