#!/usr/bin/python3
"""A hydraulic fracture meeting a natural fissure: cross, turn or arrest (sphfrac run --test hydrofrac).

The plate of in.hydrofrac (0.6 m, free edges, plane strain) with its central notch of half-length a0
and two natural fissures, one across each wing's path: centred on the notch line at x = +-d, length L,
at the approach angle beta to the fracture path (90 = orthogonal; the left one mirrored, so that the
case is symmetric), closed faces with Coulomb friction mu. In-situ stresses: sigma_H along the notch
(normal to an orthogonal fissure) and sigma_h normal to it (compression positive). Each case runs
through 'tools/sphfrac run --test hydrofrac --fissure-list ... --friction MU --insitu SH Sh'; the tool
classifies each wing (summary.json natural_fissures: crossed, crossed_offset, turned, arrested,
not_reached; tools/sphfraclib/hydrofrac.py classify_interaction). This script runs the grid (skips
cases that have a summary.json, unless --force), then writes the table, the map against the Renshaw
& Pollard (1995) criterion and picks pictures.

    /usr/bin/python3 examples/hydrofrac/crossing_study.py --out runs/crossing            # run + report
    /usr/bin/python3 examples/hydrofrac/crossing_study.py --out runs/crossing --report-only \\
        --results examples/hydrofrac/results

Renshaw & Pollard (1995), orthogonal approach, dry frictional interface without cohesion, stresses
tension positive: the fracture crosses if -sigma_xx / (T0 - sigma_yy) > (0.35 + 0.35/mu) / 1.06, with
sigma_xx the remote stress normal to the interface and sigma_yy the one parallel to it (normal to the
approaching fracture); here sigma_xx = -sigma_H, sigma_yy = -sigma_h, so the criterion reads
sigma_H / (T0 + sigma_h) > (0.35 + 0.35/mu) / 1.06 (rp_critical_sigma_H).
"""

import argparse
import csv
import gzip
import json
import math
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

OUTCOME_STYLE = {"crossed": ("o", "tab:green"), "crossed_offset": ("s", "tab:olive"),
                 "turned": ("^", "tab:blue"), "arrested": ("x", "tab:red"),
                 "not_reached": ("v", "0.6"), "prefailed": ("*", "0.4")}


def rp_ratio(mu):
    """Renshaw & Pollard (1995): the critical ratio (0.35 + 0.35/mu)/1.06 of sigma_H / (T0 + sigma_h)."""
    if not mu > 0:
        raise ValueError("the friction coefficient must be > 0 (a frictionless interface never lets "
                         "the fracture cross in this criterion), got %g" % mu)
    return (0.35 + 0.35 / mu) / 1.06


def rp_critical_sigma_H(T0, sigma_h, mu):
    """Least compression sigma_H normal to an orthogonal interface for crossing (compression
    positive): sigma_H > (T0 + sigma_h) (0.35 + 0.35/mu)/1.06."""
    return (T0 + sigma_h) * rp_ratio(mu)


def rp_crosses(sigma_H, sigma_h, T0, mu):
    return sigma_H > rp_critical_sigma_H(T0, sigma_h, mu)


def fissure_rows(angle, d, L):
    """CSV rows (xc, yc, length, angle_deg) of the two fissures: across the right wing at x = d at the
    angle `angle` to the x axis, and its mirror image across the left wing."""
    return [(d, 0.0, L, angle), (-d, 0.0, L, 180.0 - angle)]


def case_name(angle, sH, sh, mu):
    return "b%g_sH%g_sh%g_mu%g" % (angle, sH * 1e-6, sh * 1e-6, mu)


def cases_in(out):
    """(angle, sigma_H, sigma_h, mu) of every case directory of out (by its name, case_name)."""
    import re
    pat = re.compile(r"^b([0-9.]+)_sH([0-9.]+)_sh([0-9.]+)_mu([0-9.]+)$")
    found = []
    for d in sorted(os.listdir(out)):
        m = pat.match(d)
        if m and os.path.isfile(os.path.join(out, d, "summary.json")):
            b, sH, sh, mu = (float(v) for v in m.groups())
            found.append((b, sH * 1e6, sh * 1e6, mu))
    # sorted by friction, sigma_h, angle (90 first), sigma_H
    return sorted(found, key=lambda c: (c[3], c[2], -c[0], c[1]))


def parse_list(text, name, scale=1.0):
    try:
        vals = [float(v) * scale for v in text.split(",") if v.strip()]
    except ValueError:
        raise SystemExit("crossing_study: --%s must be comma-separated numbers, got %r" % (name, text))
    if not vals:
        raise SystemExit("crossing_study: --%s is empty" % name)
    return vals


def run_case(a, angle, sH, sh, mu, force):
    out = os.path.join(a.out, case_name(angle, sH, sh, mu))
    if os.path.isfile(os.path.join(out, "summary.json")) and not force:
        return out, None
    os.makedirs(out, exist_ok=True)
    flist = os.path.join(out, "natural.csv")
    with open(flist, "w") as fh:
        fh.write("xc,yc,length,angle_deg\n")
        for r in fissure_rows(angle, a.distance, a.length):
            fh.write("%.10g,%.10g,%.10g,%.10g\n" % r)
    cmd = [os.path.join(REPO, "tools", "sphfrac"), "run", "--test", "hydrofrac", "--nx", str(a.nx),
           "--notch", repr(a.notch), "--var", "KIc", repr(a.KIc), "--var", "sigt", repr(a.sigt),
           "--fissure-list", flist, "--friction", repr(mu), "--var", "vend", repr(a.vend),
           "--out", out, "-q"]
    if a.contact > 0:
        cmd[-3:-3] = ["--var", "pairextra", "contact %g" % a.contact]
    if sH > 0 or sh > 0:
        cmd[cmd.index("--out"):cmd.index("--out")] = ["--insitu", repr(sH), repr(sh)]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write("crossing_study: %s failed:\n%s\n" % (out, r.stderr[-2000:]))
    return out, time.time() - t0


def reclassify(case, summ):
    """The natural_fissures analysis of a finished case, computed again from its final dump with the
    tool's current rules (hydrofrac.analyze_fissures), so that the table follows the library."""
    dump = an.read_dump(os.path.join(case, "dump.hydrofrac.final.gz"))
    d = {"dx": summ["specimen"]["dx_m"], "a0": summ["specimen"]["notch_half_length_m"],
         "natural_fissures": [f["segment"] for f in summ["natural_fissures"]["fissures"]]}
    return hf.analyze_fissures(dump, d)


def early_failures(case, summ):
    """Failed particles whose failure came while the cluster pressure was below 10 % of the
    breakdown pressure (before the injection loaded anything: failures of the in-situ stress
    alone, e.g. wing cracks of a fissure that slips under it)."""
    dump = an.read_dump(os.path.join(case, "dump.hydrofrac.final.gz"))
    c = dump["columns"]
    failed = c["i_mode"].astype(int) >= an.MODE_TENSILE
    ts = np.genfromtxt(os.path.join(case, "hydrofrac.csv"), delimiter=",", names=True)
    tf = c["d_tfail"][failed]
    p_at = np.interp(tf, ts["time"], ts["p"])
    return int(np.sum(p_at < 0.1 * summ["breakdown_pressure_Pa"]))


def collect(a, cases):
    rows = []
    for angle, sH, sh, mu in cases:
        case = os.path.join(a.out, case_name(angle, sH, sh, mu))
        sp = os.path.join(case, "summary.json")
        if not os.path.isfile(sp):
            continue
        s = json.load(open(sp))
        nf = reclassify(case, s)
        wings = [f["interaction"] for f in nf.get("fissures", []) if f.get("interaction")]
        wmax = [f.get("opening_mean_m") for f in nf.get("fissures", [])]
        row = {"case": os.path.basename(case), "angle": angle, "sigma_H_MPa": sH * 1e-6,
               "sigma_h_MPa": sh * 1e-6, "mu": mu,
               "sigma_n_fissure_MPa": (sH * math.sin(math.radians(angle)) ** 2
                                       + sh * math.cos(math.radians(angle)) ** 2) * 1e-6,
               "first_failure_MPa": (s["pressure_at_first_failure_Pa"] or float("nan")) * 1e-6,
               "breakdown_MPa": s["breakdown_pressure_Pa"] * 1e-6,
               "final_p_MPa": s["final_pressure_Pa"] * 1e-6,
               "V_inj_m2": s["injected_volume_m3"], "n_failed": s["n_failed"],
               "n_wet_fissures": s.get("n_wet_fissures"),
               "early_failures": early_failures(case, s),
               "right": wings[0]["outcome"] if wings else None,
               "left": wings[1]["outcome"] if len(wings) > 1 else None,
               "far_depth_mm": [round(w["far_depth_m"] * 1e3, 1) for w in wings],
               "far_offset_mm": [None if w["far_offset_m"] is None else round(w["far_offset_m"] * 1e3, 1)
                                 for w in wings],
               "tip_branch": [w.get("tip_branch") for w in wings],
               "fracture_reached": [bool(w.get("failed_near") or w["far_depth_m"] > 0) for w in wings],
               "fissure_opening_um": [None if w is None else round(w * 1e6, 2) for w in wmax],
               "notch_opening_um": round(nf.get("notch_opening_mean_m", float("nan")) * 1e6, 2),
               "wall_s": round(s.get("wall_time_s", float("nan")), 1)}
        row["outcome"] = case_outcome([row["right"], row["left"]])
        if row["early_failures"] > 0:
            # the in-situ stress alone broke the plate (wing cracks of slipping fissures) before the
            # injection loaded it: no hydraulic outcome
            row["outcome"] = "prefailed"
        if angle == 90:
            row["rp_crosses"] = rp_crosses(sH, sh, a.sigt, mu)
        rows.append(row)
    return rows


#: the order in which a case's two wings decide its outcome (the wing that got farthest)
_RANK = ("crossed", "crossed_offset", "turned", "arrested", "not_reached")
#: early failures: failed while the cluster pressure was below 10 % of the peak (see early_failures)


def case_outcome(wing_outcomes):
    """The outcome of the case: the first of crossed, crossed_offset, turned, arrested among its
    wings (not_reached only if no wing reached its fissure)."""
    ws = [w for w in wing_outcomes if w]
    if not ws:
        return None
    return min(ws, key=_RANK.index)


def write_table(rows, path_csv, path_md, a):
    keys = list(rows[0].keys()) if rows else []
    keys = [k for k in keys if k != "rp_crosses"] + ["rp_crosses"]
    with open(path_csv, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in keys})
    lines = ["| beta deg | sigma_H MPa | sigma_h MPa | mu | sigma_n on fissure MPa | p first failure MPa | "
             "p peak MPa | final p MPa | outcome (right, left wing) | far-side depth mm | far-side start from "
             "intersection mm | fissure opening um (right, left) | fracture reached (right, left) | early failures | "
             "R&P (90 deg) | wall s |",
             "|" + "---|" * 16]
    for r in rows:
        rp = "" if "rp_crosses" not in r else ("cross" if r["rp_crosses"] else "no cross")
        lines.append("| %g | %g | %g | %g | %.3g | %.3f | %.3f | %.3f | **%s** (%s, %s) | %s | %s | %s | %s | %d | %s | %.0f |"
                     % (r["angle"], r["sigma_H_MPa"], r["sigma_h_MPa"], r["mu"], r["sigma_n_fissure_MPa"],
                        r["first_failure_MPa"], r["breakdown_MPa"], r["final_p_MPa"], r["outcome"], r["right"], r["left"],
                        r["far_depth_mm"], r["far_offset_mm"], r["fissure_opening_um"],
                        ", ".join("yes" if v else "no" for v in r["fracture_reached"]),
                        r["early_failures"], rp, r["wall_s"]))
    with open(path_md, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def plot_map(rows, path, a):
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    fig = Figure(figsize=(9.5, 4.2))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(121)
    # the left panel: the main series (the smallest sigma_h, the first friction); all orthogonal
    # cases are on the right, where Renshaw & Pollard's criterion is one curve
    sh0 = min(r["sigma_h_MPa"] for r in rows)
    mu0 = rows[0]["mu"]
    main_rows = [r for r in rows if r["sigma_h_MPa"] == sh0 and r["mu"] == mu0]
    mus = [mu0]
    seen = set()
    for r in main_rows:
        for k, wing in ((-1, r["left"]), (1, r["right"])):
            if wing is None:
                continue
            if r["outcome"] == "prefailed":
                wing = "prefailed"
            m, col = OUTCOME_STYLE[wing]
            dx = 1.2 * k + (0 if len(mus) == 1 else 4 * (mus.index(r["mu"]) - 0.5 * (len(mus) - 1)))
            ax.scatter([r["angle"] + dx], [r["sigma_H_MPa"] - r["sigma_h_MPa"]], marker=m, c=col, s=40,
                       label=wing if wing not in seen else None)
            seen.add(wing)
    for mu in mus:
        sh = sh0
        crit = rp_critical_sigma_H(a.sigt, sh * 1e6, mu) * 1e-6 - sh
        ax.plot([84, 96], [crit, crit], "k--", lw=1)
        ax.text(96.5, crit, "R&P, mu %g" % mu, fontsize=6, va="center")
    ax.set_xlabel("approach angle beta [deg] (markers: left wing, right wing)")
    ax.set_ylabel(r"differential stress $\sigma_H - \sigma_h$ [MPa]")
    ax.set_xticks(sorted({r["angle"] for r in main_rows}))
    ax.set_xlim(38, 104)
    ax.legend(fontsize=6, loc="upper left")
    ax.set_title("outcome per wing: sigma_h = %g MPa, mu = %g (T0 = %g MPa)" % (sh0, mu0, a.sigt * 1e-6),
                 fontsize=8)
    ax2 = fig.add_subplot(122)
    r90 = [r for r in rows if r["angle"] == 90]
    seen2 = set()
    for r in r90:
        x = r["sigma_H_MPa"] / (a.sigt * 1e-6 + r["sigma_h_MPa"])
        y = r["mu"] + (0.03 if r["sigma_h_MPa"] > sh0 else 0.0)
        m, col = OUTCOME_STYLE[r["outcome"]]
        ax2.scatter([x], [y], marker=m, c=col, s=50, edgecolors="k" if r["sigma_h_MPa"] > sh0 and m != "x" else None,
                    label=r["outcome"] if r["outcome"] not in seen2 else None)
        seen2.add(r["outcome"])
    mu_g = np.linspace(0.15, 1.5, 200)
    ax2.plot([rp_ratio(m) for m in mu_g], mu_g, "k--", lw=1, label="Renshaw & Pollard (1995)")
    ax2.set_xlabel(r"$\sigma_H / (T_0 + \sigma_h)$")
    ax2.set_ylabel(r"friction $\mu$ of the fissure")
    ax2.set_xlim(0, max([3.2] + [r["sigma_H_MPa"] / (a.sigt * 1e-6 + r["sigma_h_MPa"]) + 0.2 for r in r90]))
    ax2.set_ylim(0, 1.6)
    ax2.text(0.05, 1.45, "arrest / turn (R&P)", fontsize=7)
    ax2.text(2.0, 0.1, "cross (R&P)", fontsize=7)
    ax2.legend(fontsize=6, loc="center right")
    ax2.set_title("orthogonal approach (beta = 90 deg): case outcome\n(black edge, raised 0.03: "
                  "sigma_h > %g MPa)" % sh0, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def draw_case(ax, case, title):
    """The fracture of a case on its initial positions (the central 0.4 m): failed particles, wet
    ones blue, the notch, the fissures (thick where the fluid dilated them)."""
    s = json.load(open(os.path.join(case, "summary.json")))
    dump = an.read_dump(os.path.join(case, "dump.hydrofrac.final.gz"))
    c = dump["columns"]
    x, y = c["f_x0[1]"], c["f_x0[2]"]
    failed = c["i_mode"].astype(int) >= an.MODE_TENSILE
    wet = c["f_fluid"] > 0
    nf = reclassify(case, s)
    ax.set_aspect("equal")
    lim = 0.2
    v = (np.abs(x) < lim) & (np.abs(y) < lim)
    ax.scatter(x[v & ~failed], y[v & ~failed], s=2, c="0.88", marker="s", linewidths=0)
    ax.scatter(x[v & failed & ~wet], y[v & failed & ~wet], s=5, c="r", marker="s", linewidths=0,
               label="failed, dry")
    ax.scatter(x[v & failed & wet], y[v & failed & wet], s=5, c="b", marker="s", linewidths=0,
               label="failed, wet")
    a0 = s["specimen"]["notch_half_length_m"]
    ax.plot([-a0, a0], [0, 0], "k-", lw=1.5)
    for f in nf["fissures"]:
        g = f["segment"]
        ax.plot([g[0], g[2]], [g[1], g[3]], "-", color="darkorange", lw=2.0 if f["dilated"] else 0.8)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.tick_params(labelsize=5)
    ax.set_title(title, fontsize=6)


def picture_grid(cases_titles, dest, ncol=3):
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    n = len(cases_titles)
    nrow = (n + ncol - 1) // ncol
    fig = Figure(figsize=(3.0 * ncol, 3.1 * nrow))
    FigureCanvasAgg(fig)
    for k, (case, title) in enumerate(cases_titles):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        draw_case(ax, case, title)
        if k == 0:
            ax.legend(fontsize=5, loc="lower right")
    fig.tight_layout()
    fig.savefig(dest, dpi=120)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", required=True, help="directory of the cases")
    p.add_argument("--angles", default="90,60,45", help="approach angles beta [deg] (default 90,60,45)")
    p.add_argument("--sigma-H", default="0,0.5,1,1.5,2,3",
                   help="sigma_H values along the notch [MPa, compression positive] (default 0,0.5,1,1.5,2,3)")
    p.add_argument("--sigma-h", type=float, default=0.0, help="sigma_h normal to the notch [MPa] (default 0)")
    p.add_argument("--mu", default="0.5", help="friction coefficients of the fissures (default 0.5)")
    p.add_argument("--nx", type=int, default=100, help="particles across the 0.6 m plate (default 100)")
    p.add_argument("--notch", type=float, default=0.06, help="notch half-length a0 [m] (default 0.06)")
    p.add_argument("--distance", type=float, default=0.09, help="fissure centre from the plate centre d [m]")
    p.add_argument("--length", type=float, default=0.2, help="fissure length L [m] (default 0.2)")
    p.add_argument("--KIc", type=float, default=137300.0, help="K_Ic [Pa m^0.5] (default 137300: l = 6 mm)")
    p.add_argument("--sigt", type=float, default=1e6, help="tensile strength T0 [Pa] (default 1e6)")
    p.add_argument("--vend", type=float, default=2e-6, help="stop at this crack volume [m^2] (default 2e-6)")
    p.add_argument("--contact", type=float, default=1.0,
                   help="compression-only contact of the failed particles, stiffness factor x E "
                        "(pair_style sphfrac contact; default 1; 0 = off). Failed particles carry no "
                        "stress: without contact the failed row of the fracture does not carry sigma_H "
                        "along it")
    p.add_argument("--force", action="store_true", help="rerun cases that have a summary.json")
    p.add_argument("--report-only", action="store_true", help="run nothing, only tabulate and draw")
    p.add_argument("--all", action="store_true",
                   help="tabulate and draw every case directory of --out (not only this grid)")
    p.add_argument("--pictures", help="comma-separated case names for crossing_cases.png (default all)")
    p.add_argument("--results", help="also write the table, map and pictures here (crossing_*)")
    a = p.parse_args(argv)
    angles = parse_list(a.angles, "angles")
    if any(not 0 < b <= 90 for b in angles):
        raise SystemExit("crossing_study: --angles must lie in (0, 90], got %s" % a.angles)
    sHs = parse_list(a.sigma_H, "sigma-H", 1e6)
    mus = parse_list(a.mu, "mu")
    if any(v < 0 for v in sHs) or a.sigma_h < 0 or any(m < 0 for m in mus):
        raise SystemExit("crossing_study: stresses (compression positive) and mu must be >= 0")
    if not a.notch < a.distance - 0.5 * a.length * 0 - 2 * 0.6 / a.nx:
        raise SystemExit("crossing_study: the fissure centre d = %g m must lie beyond the notch tip a0 = %g m "
                         "by more than two spacings" % (a.distance, a.notch))
    sh = a.sigma_h * 1e6
    cases = [(b, sH, sh, mu) for mu in mus for b in angles for sH in sHs]
    os.makedirs(a.out, exist_ok=True)
    if not a.report_only:
        for k, (b, sH, sh_, mu) in enumerate(cases):
            out, wall = run_case(a, b, sH, sh_, mu, a.force)
            if wall is not None:
                print("[%d/%d] %s: %.0f s" % (k + 1, len(cases), os.path.basename(out), wall), flush=True)
    if a.all:
        cases = cases_in(a.out)
    rows = collect(a, cases)
    if not rows:
        raise SystemExit("crossing_study: no finished case in %s" % a.out)
    dests = [a.out] + ([a.results] if a.results else [])
    for dst in dests:
        os.makedirs(dst, exist_ok=True)
        write_table(rows, os.path.join(dst, "crossing_table.csv"), os.path.join(dst, "crossing_table.md"), a)
        plot_map(rows, os.path.join(dst, "crossing_map.png"), a)
    pick = [r for r in rows if r["case"] in a.pictures.split(",")] if a.pictures else rows
    if pick:
        titles = [(os.path.join(a.out, r["case"]),
                   "beta %g, sigma_H %g, sigma_h %g MPa, mu %g:\n%s"
                   % (r["angle"], r["sigma_H_MPa"], r["sigma_h_MPa"], r["mu"], r["outcome"])) for r in pick]
        for dst in dests:
            picture_grid(titles, os.path.join(dst, "crossing_cases.png"))
    for r in rows:
        print("%-28s %-15s right %-14s left %-14s p_b %.3f MPa  early %d" % (
            r["case"], r["outcome"], r["right"], r["left"], r["breakdown_MPa"], r["early_failures"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
