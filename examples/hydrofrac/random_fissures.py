#!/usr/bin/python3
"""Injection into a plate with random natural fissures under a differential stress (sphfrac run --test
hydrofrac --scheme PRESET --seed S): the stimulated network, the pressure history, several seeds.

Each seed runs 'tools/sphfrac run --test hydrofrac --scheme PRESET --seed S --insitu SH Sh --friction
MU' (the preset drawn over the plate by the fissure generator, plate-centred; the notch is the
injected fissure); this script then draws all seeds side by side (the failed particles, wet ones in
blue, the fissures the fluid dilated thick and blue, the others thin orange) and their p(t) and V(t),
and writes a table of the summary keys.

    /usr/bin/python3 examples/hydrofrac/random_fissures.py --out runs/random --seeds 1,2,3 \\
        --results examples/hydrofrac/results
"""

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))

import numpy as np  # noqa: E402

from sphfraclib import analysis as an  # noqa: E402
from sphfraclib import hydrofrac as hf  # noqa: E402


def case_dir(a, seed):
    return os.path.join(a.out, "%s_s%d" % (a.scheme, seed))


def run_seed(a, seed):
    out = case_dir(a, seed)
    if os.path.isfile(os.path.join(out, "summary.json")) and not a.force:
        return None
    cmd = [os.path.join(REPO, "tools", "sphfrac"), "run", "--test", "hydrofrac", "--nx", str(a.nx),
           "--notch", repr(a.notch), "--var", "KIc", repr(a.KIc), "--var", "sigt", repr(a.sigt),
           "--scheme", a.scheme, "--seed", str(seed), "--friction", repr(a.mu),
           "--insitu", repr(a.sigma_H * 1e6), repr(a.sigma_h * 1e6), "--var", "vend", repr(a.vend),
           "--out", out, "-q"]
    if a.contact > 0:
        cmd[-3:-3] = ["--var", "pairextra", "contact %g" % a.contact]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write("random_fissures: seed %d failed:\n%s\n" % (seed, r.stderr[-2000:]))
    return time.time() - t0


def row_of(a, seed):
    out = case_dir(a, seed)
    s = json.load(open(os.path.join(out, "summary.json")))
    nf = s.get("natural_fissures") or {"number": 0, "fissures": [], "n_dilated": 0}
    dump = an.read_dump(os.path.join(out, hf.DUMP))
    c = dump["columns"]
    failed = c["i_mode"].astype(int) >= an.MODE_TENSILE
    wet = failed & (c["f_fluid"] > 0)
    x, y = c["f_x0[1]"][wet], c["f_x0[2]"][wet]
    return {"seed": seed, "n_fissures": nf["number"], "breakdown_MPa": s["breakdown_pressure_Pa"] * 1e-6,
            "final_p_MPa": s["final_pressure_Pa"] * 1e-6, "V_inj_m2": s["injected_volume_m3"],
            "V_crack_m2": s["crack_volume_m3"], "n_failed": s["n_failed"], "n_wet_failed": int(wet.sum()),
            "n_wet_natural_fissures": (s["n_wet_fissures"] - 1) if s.get("n_wet_fissures") is not None else None,
            "n_dilated_fissures": nf["n_dilated"],
            "extent_x_m": float(x.max() - x.min()) if x.size else 0.0,
            "extent_y_m": float(y.max() - y.min()) if y.size else 0.0,
            "final_half_length_failed_m": s["final_half_length_failed_m"],
            "ke_over_elastic_max": s.get("ke_over_elastic_max"), "wall_s": s.get("wall_time_s")}


def draw(a, seeds, path):
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    n = len(seeds)
    fig = Figure(figsize=(3.3 * n, 6.6))
    FigureCanvasAgg(fig)
    for k, seed in enumerate(seeds):
        out = case_dir(a, seed)
        s = json.load(open(os.path.join(out, "summary.json")))
        c = an.read_dump(os.path.join(out, hf.DUMP))["columns"]
        x, y = c["f_x0[1]"], c["f_x0[2]"]
        failed = c["i_mode"].astype(int) >= an.MODE_TENSILE
        wet = c["f_fluid"] > 0
        ax = fig.add_subplot(2, n, k + 1)
        ax.set_aspect("equal")
        ax.scatter(x[failed & ~wet], y[failed & ~wet], s=3, c="r", marker="s", linewidths=0, label="failed, dry")
        ax.scatter(x[failed & wet], y[failed & wet], s=3, c="b", marker="s", linewidths=0, label="failed, wet")
        a0 = s["specimen"]["notch_half_length_m"]
        ax.plot([-a0, a0], [0, 0], "k-", lw=1.5)
        nf = s.get("natural_fissures") or {"fissures": []}
        for f in nf["fissures"]:
            g = f["segment"]
            if f["dilated"]:
                ax.plot([g[0], g[2]], [g[1], g[3]], "-", color="tab:blue", lw=2.0)
            else:
                ax.plot([g[0], g[2]], [g[1], g[3]], "-", color="darkorange", lw=0.7)
        W = s["specimen"]["width_m"]
        ax.set_xlim(-0.5 * W, 0.5 * W)
        ax.set_ylim(-0.5 * W, 0.5 * W)
        ax.tick_params(labelsize=6)
        ax.set_title("%s seed %d: %d fissures, %d dilated\n%d failed (%d wet)"
                     % (a.scheme, seed, len(nf["fissures"]), nf.get("n_dilated", 0), s["n_failed"],
                        int(np.sum(failed & wet))), fontsize=7)
        if k == 0:
            ax.legend(fontsize=5, loc="lower left")
        ts = hf.read_csv(os.path.join(out, hf.CSV))
        ax2 = fig.add_subplot(2, n, n + k + 1)
        ax2.plot(ts["time"] * 1e3, ts["p"] * 1e-6, "k-", lw=1)
        ax2.set_xlabel("t [ms]", fontsize=7)
        ax2.set_ylabel("p [MPa]", fontsize=7)
        ax2.tick_params(labelsize=6)
        ax3 = ax2.twinx()
        ax3.plot(ts["time"] * 1e3, ts["V_injected"] * 1e6, "b-", lw=0.8)
        ax3.plot(ts["time"] * 1e3, ts["V_crack"] * 1e6, "b:", lw=0.8)
        ax3.tick_params(labelsize=6, colors="b")
        if k == n - 1:
            ax3.set_ylabel(r"$V_{inj}$ (solid), $V_{crack}$ (dotted) [mm$^2$]", color="b", fontsize=7)
    fig.suptitle("%s, sigma_H %g MPa (x), sigma_h %g MPa (y), mu %g, nx %d"
                 % (a.scheme, a.sigma_H, a.sigma_h, a.mu, a.nx), fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(path, dpi=120)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", required=True)
    p.add_argument("--scheme", default="C2", help="fissure preset (default C2)")
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--sigma-H", type=float, default=2.0, help="sigma_H along the notch [MPa] (default 2)")
    p.add_argument("--sigma-h", type=float, default=0.0, help="sigma_h normal to it [MPa] (default 0)")
    p.add_argument("--mu", type=float, default=0.5, help="friction of every cut (default 0.5)")
    p.add_argument("--nx", type=int, default=100)
    p.add_argument("--notch", type=float, default=0.06)
    p.add_argument("--KIc", type=float, default=137300.0)
    p.add_argument("--sigt", type=float, default=1e6)
    p.add_argument("--vend", type=float, default=3e-6, help="stop at this crack volume [m^2]")
    p.add_argument("--contact", type=float, default=1.0,
                   help="compression-only contact of failed particles (x E; default 1, 0 = off)")
    p.add_argument("--force", action="store_true")
    p.add_argument("--report-only", action="store_true")
    p.add_argument("--results", help="also write random_<scheme>.png and random_<scheme>.md here")
    a = p.parse_args(argv)
    try:
        seeds = [int(v) for v in a.seeds.split(",") if v.strip()]
    except ValueError:
        raise SystemExit("random_fissures: --seeds must be comma-separated integers, got %r" % a.seeds)
    if not seeds:
        raise SystemExit("random_fissures: no seed")
    os.makedirs(a.out, exist_ok=True)
    if not a.report_only:
        for seed in seeds:
            w = run_seed(a, seed)
            if w is not None:
                print("seed %d: %.0f s" % (seed, w), flush=True)
    done = [s for s in seeds if os.path.isfile(os.path.join(case_dir(a, s), "summary.json"))]
    if not done:
        raise SystemExit("random_fissures: no finished seed in %s" % a.out)
    rows = [row_of(a, s) for s in done]
    keys = list(rows[0].keys())
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    for r in rows:
        lines.append("| " + " | ".join(("%.4g" % v) if isinstance(v, float) else str(v) for v in r.values()) + " |")
    for dst in [a.out] + ([a.results] if a.results else []):
        os.makedirs(dst, exist_ok=True)
        with open(os.path.join(dst, "random_%s.md" % a.scheme), "w") as fh:
            fh.write("\n".join(lines) + "\n")
        draw(a, done, os.path.join(dst, "random_%s.png" % a.scheme))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
