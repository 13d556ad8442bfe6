#!/usr/bin/python3
"""Intact UCS prism with heterogeneous strength at two particle spacings and the same correlation
length, beside the homogeneous material: the strength field, its distribution and the failure
patterns (results: examples/ucs/results/hetero.md).

    examples/ucs/hetero_study.py [--nx 30,60] [--width 0.05 --height 0.1] [--m 3] [--corr 0.005]
                                 [--seed 1] [--work DIR]

Each case is 'tools/sphfrac run --test ucs --nx NX --width W --height H [--hetero-m M
--hetero-corr L --hetero-seed S]' in WORK/<name>; the per-particle strength factor at the start is read back with a zero-step LAMMPS
run on the case's own specimen (pair sphfrac draws it; nothing is recomputed here).
"""

import argparse
import csv
import gzip
import json
import math
import os
import subprocess
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "sphfrac")
LMP = os.path.join(ROOT, "build", "lmp")
RESULTS = os.path.join(HERE, "results")

FACTOR_DECK = """units si
dimension 2
boundary f f p
atom_style atomic
atom_modify map array
comm_modify vel yes
fix kappa all property/atom i_kappa
read_data specimen fix kappa NULL Kappa
variable DX equal $(sqrt(mass[1]/2600))
pair_style sphfrac h $(1.2*v_DX) failure no {hetero}
pair_coeff * * 2600 17e9 0.2 1e6 3e6 30
timestep 1e-9
run 0
write_dump all custom fstrength.txt id x y d_fstrength modify sort id
"""


def run_case(work, name, nx, size, hetero, kic=None, test="ucs", stopfrac=None):
    out = os.path.join(work, name)
    if not os.path.isfile(os.path.join(out, "summary.json")):
        cmd = [sys.executable, TOOL, "run", "--test", test, "--nx", str(nx), "--out", out, "-q"]
        if test == "ucs":
            cmd += ["--width", str(size[0]), "--height", str(size[1])]
        else:
            cmd += ["--scheme", "intact"]
        if kic:
            cmd += ["--var", "KIc", "%g" % kic]
        if stopfrac is not None:
            cmd += ["--var", "stopfrac", "%g" % stopfrac]
        if hetero:
            m, corr, seed = hetero
            cmd += ["--hetero-m", str(m), "--hetero-corr", str(corr), "--hetero-seed", str(seed)]
        subprocess.run(cmd, check=True)
    with open(os.path.join(out, "summary.json")) as fh:
        return out, json.load(fh)


def strength_factors(case_dir, hetero):
    m, corr, seed = hetero
    path = os.path.join(case_dir, "fstrength.txt")
    if not os.path.isfile(path):
        deck = FACTOR_DECK.format(hetero="hetero weibull %g corr %g seed %d" % (m, corr, seed))
        with open(os.path.join(case_dir, "in.fstrength"), "w") as fh:
            fh.write(deck)
        subprocess.run([LMP, "-in", "in.fstrength", "-log", "log.fstrength", "-screen", "none"],
                       cwd=case_dir, check=True)
    rows = np.loadtxt(path, skiprows=9)
    return rows[:, 1], rows[:, 2], rows[:, 3]


def final_dump(case_dir):
    name = "dump.ucs.final.gz" if os.path.isfile(os.path.join(case_dir, "dump.ucs.final.gz")) \
        else "dump.tension.final.gz"
    with gzip.open(os.path.join(case_dir, name), "rt") as fh:
        lines = fh.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[k + 1:]])
    return {c: data[:, j] for j, c in enumerate(cols)}


def weibull_pdf(x, m):
    return m * x ** (m - 1) * np.exp(-x ** m)


def pattern(ax, d, title):
    mode = d["i_mode"]
    ax.scatter(d["x"][mode == 1], d["y"][mode == 1], s=1, c="0.85", lw=0)
    ax.scatter(d["x"][mode == 3], d["y"][mode == 3], s=2, c="tab:red", lw=0, label="tensile")
    ax.scatter(d["x"][mode == 4], d["y"][mode == 4], s=2, c="tab:blue", lw=0, label="shear")
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=8)
    ax.set_xticks([])
    ax.set_yticks([])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--nx", default="30,60")
    ap.add_argument("--width", type=float, default=0.05)
    ap.add_argument("--height", type=float, default=0.1)
    ap.add_argument("--m", type=float, default=3.0)
    ap.add_argument("--corr", type=float, default=0.005)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--KIc", type=float, help="toughness mode (--var KIc), Pa sqrt(m)")
    ap.add_argument("--test", choices=("ucs", "tension"), default="ucs",
                    help="ucs: the W x H prism; tension: the paper's 0.6 m plate between grips, intact")
    ap.add_argument("--stopfrac", type=float,
                    help="stop once the stress fell below this fraction of the peak (--var stopfrac)")
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "ucs_hetero"))
    args = ap.parse_args()
    nxs = [int(v) for v in args.nx.split(",")]
    het = (args.m, args.corr, args.seed)
    os.makedirs(args.work, exist_ok=True)
    os.makedirs(RESULTS, exist_ok=True)
    rows = []
    fig, axes = plt.subplots(len(nxs), 3, figsize=(8, 5.2 * len(nxs)), squeeze=False)
    fig_h, ax_h = plt.subplots(figsize=(5, 3.5))
    for r, nx in enumerate(nxs):
        size = (args.width, args.height)
        mode = "_KIc%g" % args.KIc if args.KIc else ""
        mode = ("_tension" if args.test == "tension" else "") + mode
        if args.stopfrac is not None:
            mode += "_stop%g" % args.stopfrac
        hom_dir, hom = run_case(args.work, "homog%s_nx%d" % (mode, nx), nx, size, None, args.KIc, args.test,
                                args.stopfrac)
        het_dir, hs = run_case(args.work, "hetero_m%g_L%g_s%d%s_nx%d" % (args.m, args.corr, args.seed, mode, nx),
                               nx, size, het, args.KIc, args.test, args.stopfrac)
        key = "ucs_Pa" if args.test == "ucs" else "peak_stress_Pa"
        hom["peak"], hs["peak"] = hom[key], hs[key]
        x, y, f = strength_factors(het_dir, het)
        dx = hs["specimen"].get("dx")
        rows.append({"nx": nx, "KIc": args.KIc or "none", "dx_m": dx, "L_over_dx": args.corr / dx if dx else float("nan"),
                     "test": args.test, "peak_homogeneous_MPa": hom["peak"] * 1e-6, "peak_hetero_MPa": hs["peak"] * 1e-6,
                     "strain_at_peak_homog": hom["strain_at_peak"], "strain_at_peak_hetero": hs["strain_at_peak"],
                     "n_tensile_homog": hom["n_tensile"], "n_shear_homog": hom["n_shear"],
                     "n_tensile_hetero": hs["n_tensile"], "n_shear_hetero": hs["n_shear"],
                     "factor_mean": hs["hetero_factor_mean"], "factor_std": hs["hetero_factor_std"],
                     "factor_min": hs["hetero_factor_min"], "particles": hs["hetero_particles"]})
        ax = axes[r, 0]
        sc = ax.scatter(x, y, c=f, s=2, cmap="viridis", lw=0, vmin=0.2, vmax=1.6)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title("strength factor f (sigma_t f, c f)\nnx %d, dx %.3g mm, L/dx %.1f"
                     % (nx, dx * 1e3, args.corr / dx), fontsize=8)
        fig.colorbar(sc, ax=ax, fraction=0.05)
        pattern(axes[r, 1], final_dump(het_dir), "heterogeneous m %g, L %g mm: peak %.2f MPa\n"
                "%d tensile / %d shear" % (args.m, args.corr * 1e3, hs["peak"] * 1e-6,
                                          hs["n_tensile"], hs["n_shear"]))
        pattern(axes[r, 2], final_dump(hom_dir), "homogeneous: peak %.2f MPa\n%d tensile / %d shear"
                % (hom["peak"] * 1e-6, hom["n_tensile"], hom["n_shear"]))
        ax_h.hist(f, bins=40, density=True, histtype="step", lw=1.2,
                  label="nx %d (%d particles): mean %.3f std %.3f" % (nx, len(f), f.mean(), f.std()))
    xs = np.linspace(0.01, 2.2, 300)
    ax_h.plot(xs, weibull_pdf(xs, args.m), "k--", lw=1,
              label="Weibull m %g: mean %.3f std %.3f" % (args.m, math.gamma(1 + 1 / args.m),
                                                           math.sqrt(math.gamma(1 + 2 / args.m)
                                                                     - math.gamma(1 + 1 / args.m) ** 2)))
    ax_h.set_xlabel("strength factor f = sigma_t / u0")
    ax_h.set_ylabel("density")
    ax_h.legend(fontsize=7)
    ax_h.set_title("strength distribution, L = %g mm at two spacings" % (args.corr * 1e3), fontsize=9)
    tag = "%s_hetero_m%g_L%gmm" % (args.test, args.m, args.corr * 1e3) + ("_KIc%g" % args.KIc if args.KIc else "")
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "%s_patterns.png" % tag), dpi=75)
    fig_h.tight_layout()
    fig_h.savefig(os.path.join(RESULTS, "%s_distribution.png" % tag), dpi=110)
    with open(os.path.join(RESULTS, "%s.csv" % tag), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for row in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in row.items()})
    for row in rows:
        print(row)


if __name__ == "__main__":
    main()
