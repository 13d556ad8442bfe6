#!/usr/bin/python3
"""3D validation studies of USER-SPHFRAC (results in examples/tension3d/results/):

  intact    the intact 0.3 m cube pulled along y at several resolutions: E (nominal: grip strain;
            gauge: the deck's extensometer) and peak vs sigma_t; --dim 2: the 0.6 m plate
  penny     one penny-shaped crack normal to the load at the centre of the cube, radii a at fixed
            dx: peak stress vs a (LEFM for a stress criterion at fixed dx: peak ~ a^-1/2); with
            --var KIc K (toughness mode): first failure and peak vs LEFM sigma_c = K sqrt(pi)/(2
            sqrt(a)) (infinite body and with a finite-size factor) and vs the point method of the
            theory of critical distances on Sneddon's exact field (what the non-local criterion
            approximates)

  /usr/bin/python3 examples/tension3d/validate3d.py intact --nx 20,30 --out DIR
  /usr/bin/python3 examples/tension3d/validate3d.py intact --nx 16,20,30 --var correct full --out DIR
  /usr/bin/python3 examples/tension3d/validate3d.py intact --dim 2 --nx 50,100 --out DIR
  /usr/bin/python3 examples/tension3d/validate3d.py penny --nx 30 --radii 2,3,4.5,6 --out DIR
  /usr/bin/python3 examples/tension3d/validate3d.py penny --nx 46 --radii 9 --var KIc 226322 --out DIR

Each case runs 'tools/sphfrac run' (serial) in DIR/<study>_<case>/; a case with a summary.json is
not run again.  A table (markdown) is printed and written to DIR/<study>.md.
"""

import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))

from sphfraclib import dfn3d  # noqa: E402

TOOL = os.path.join(REPO, "tools", "sphfrac")
DECK = [None]    # --deck: a frozen copy of the tension deck for long studies
LMP = [None]     # --lmp: a frozen copy of the LAMMPS executable
E, SIGT, NU = 17e9, 1e6, 0.2


def run_case(d, argv, extra=()):
    if not os.path.isfile(os.path.join(d, "summary.json")):
        cmd = [sys.executable, TOOL, "run", "--out", d, "-q"] + list(argv) + list(extra)
        if DECK[0]:
            cmd += ["--deck", DECK[0]]
        if LMP[0]:
            cmd += ["--lmp", LMP[0]]
        subprocess.run(cmd, check=True)
    with open(os.path.join(d, "summary.json")) as fh:
        return json.load(fh)


def intact(args):
    rows = ["| dim | nx | particles | dx [m] | E nominal [GPa] | error | E gauge [GPa] | error | peak [MPa] | "
            "peak / sigma_t | LAMMPS wall [s] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    size = 0.3 if args.dim == 3 else 0.6
    for nx in args.nx:
        s = run_case(os.path.join(args.out, "intact_%dd_nx%d" % (args.dim, nx)),
                     ["--dim", str(args.dim), "--scheme", "intact", "--nx", str(nx)], args.extra)
        eg = s.get("E_gauge_Pa")
        eg = float("nan") if eg is None else eg
        rows.append("| %d | %d | %d | %.4g | %.4f | %+.2f %% | %.4f | %+.2f %% | %.4f | %.3f | %.0f |"
                    % (args.dim, nx, nx ** args.dim, size / nx, s["E_GPa"], 100 * (s["E_Pa"] / E - 1),
                       eg * 1e-9, 100 * (eg / E - 1), s["peak_stress_MPa"], s["peak_stress_Pa"] / SIGT,
                       s["lammps"]["wall_time_s"]))
    return rows


def first_failure_stress(csv_path):
    """Nominal stress [Pa] at the first stress_strain.csv sample with a tensile failure."""
    import csv
    with open(csv_path, newline="") as fh:
        for r in csv.DictReader(fh):
            if int(float(r["n_tensile"])) > 0:
                return float(r["stress"])
    return float("nan")


def tada_penny_factor(lam):
    """Finite-size factor F(a/b) of a penny crack of radius a in a round bar of radius b under
    tension, K = 2 sigma sqrt(a/pi) F (Tada's handbook approximation)."""
    return (1 - 0.5 * lam + 0.148 * lam ** 3) / math.sqrt(1 - lam)


def penny_predictions(a, kic, sigt=SIGT, width=0.3):
    """LEFM strength of a penny crack (infinite body; finite-size F for the inscribed and the
    equal-area bar radius of the square section) and the point method (TCD): the exact in-plane
    stress of a penny crack (Sneddon) sigma_yy(rho) = sigma (1 + 2/pi (a/sqrt(rho^2-a^2) -
    asin(a/rho))) reaches sigma_t at rho = a + l/2, l = (K/sigma_t)^2/pi."""
    l = (kic / sigt) ** 2 / math.pi
    lefm = kic * math.sqrt(math.pi) / (2 * math.sqrt(a))
    f_in = tada_penny_factor(a / (width / 2))
    f_eq = tada_penny_factor(a / (width / math.sqrt(math.pi)))
    rho = a + l / 2
    g = 1 + 2 / math.pi * (a / math.sqrt(rho ** 2 - a ** 2) - math.asin(a / rho))
    return {"l": l, "R": 1.233279 * l, "lefm": lefm, "F_inscribed": f_in, "F_equal_area": f_eq,
            "lefm_finite": (lefm / f_in, lefm / f_eq), "tcd_point": sigt / g}


def penny(args):
    nx = args.nx[0]
    dx = 0.3 / nx
    kic = dict(args.var).get("KIc")
    kic = float(kic) if kic not in (None, "none") else None
    rows = ["| a [dx] | a [m] | a / W | prefailed particles | first failure [MPa] | peak [MPa] | LEFM K_I = 2 "
            "sigma sqrt(a/pi) at peak [MPa m^0.5] | wall [s] |", "|---|---|---|---|---|---|---|---|"]
    pts = []
    notes = []
    for ar in args.radii:
        a = ar * dx
        d = os.path.join(args.out, "penny_nx%d_a%gdx%s" % (nx, ar, "" if args.fissure_width is None
                                                             else "_fw%g" % args.fissure_width))
        os.makedirs(d, exist_ok=True)
        data = os.path.join(d, "penny.data")
        if not os.path.isfile(os.path.join(d, "summary.json")):
            if args.fissure_width == 0.0:
                # a pair cut only: the crack plane between two particle layers (y = 15 dx at nx 30),
                # no particle pre-failed, so the crack is the disc of radius a at every dx
                yc = (nx // 2) * dx
            else:
                # the crack plane on a particle layer (y = 15.5 dx at nx 30): the particles within
                # --fissure-width (default dx/2) of the disc pre-failed
                yc = (nx // 2 + 0.5) * dx
            dfn3d.specimen_with_discs(data, [((0.15, yc, 0.15), (0.0, 1.0, 0.0), a)], nx=nx,
                                      fissure_width=args.fissure_width)
        s = run_case(os.path.join(d, "run"), ["--data", data], args.extra)
        peak = s["peak_stress_Pa"]
        first = first_failure_stress(os.path.join(d, "run", "stress_strain.csv"))
        pts.append((a, peak))
        rows.append("| %g | %.4g | %.3f | %d | %.4f | %.4f | %.4f | %.0f |"
                    % (ar, a, a / 0.3, s["specimen"].get("nfissure_particles", -1), first * 1e-6, peak * 1e-6,
                       2 * peak * math.sqrt(a / math.pi) * 1e-6, s["wall_time_s"]))
        if kic:
            pr = penny_predictions(a, kic)
            lo, hi = sorted(pr["lefm_finite"])
            notes.append("a = %g dx: K_Ic %.6g Pa m^0.5, l = %.4g m = %.3f dx, R = %.4g m = %.3f dx (2h = 2.4 dx), "
                         "a / l = %.3f; LEFM %.4f MPa (infinite body), %.4f-%.4f MPa with F = %.4f-%.4f (Tada, "
                         "bar radius W/2 and W/sqrt(pi)); point method (TCD) %.4f MPa. First failure / peak vs "
                         "LEFM infinite %+.1f / %+.1f %%, vs LEFM finite %+.1f..%+.1f / %+.1f..%+.1f %%, vs the "
                         "point method %+.1f / %+.1f %%"
                         % (ar, kic, pr["l"], pr["l"] / dx, pr["R"], pr["R"] / dx, a / pr["l"], pr["lefm"] * 1e-6,
                            lo * 1e-6, hi * 1e-6, pr["F_equal_area"], pr["F_inscribed"], pr["tcd_point"] * 1e-6,
                            100 * (first / pr["lefm"] - 1), 100 * (peak / pr["lefm"] - 1),
                            100 * (first / hi - 1), 100 * (first / lo - 1), 100 * (peak / hi - 1),
                            100 * (peak / lo - 1), 100 * (first / pr["tcd_point"] - 1),
                            100 * (peak / pr["tcd_point"] - 1)))
    if notes:
        rows.append("")
        rows.extend(notes)
    if len(pts) >= 2:
        import numpy as np
        la = np.log([p[0] for p in pts])
        lp = np.log([p[1] for p in pts])
        slope, icpt = np.polyfit(la, lp, 1)
        rows.append("")
        rows.append("least-squares fit peak ~ a^m over all radii: m = %.3f (LEFM -0.5)" % slope)
        if len(pts) >= 3:
            s2, _ = np.polyfit(la[1:], lp[1:], 1)
            rows.append("fit without the smallest radius: m = %.3f" % s2)
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", choices=("intact", "penny"))
    p.add_argument("--nx", default="30", help="comma-separated resolutions (penny: the first)")
    p.add_argument("--radii", default="2,3,4.5,6", help="penny radii in units of dx")
    p.add_argument("--out", required=True)
    p.add_argument("--fissure-width", type=float,
                   help="penny: pre-fail the particles within this distance of the disc [m] (default "
                        "dx/2, the disc on a particle layer); 0 = a pair cut only, the disc between "
                        "two layers")
    p.add_argument("--dim", type=int, choices=(2, 3), default=3, help="intact: 3 (cube) or 2 (plate)")
    p.add_argument("--deck", help="tension deck (default: the tool's); use a frozen copy for long studies")
    p.add_argument("--lmp", help="LAMMPS executable (default: the tool's); a frozen copy for long studies")
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                   help="forwarded to 'sphfrac run --var'")
    args = p.parse_args()
    args.nx = [int(v) for v in args.nx.split(",")]
    args.radii = [float(v) for v in args.radii.split(",")]
    args.extra = [x for nv in args.var for x in ("--var",) + tuple(nv)]
    DECK[0] = os.path.abspath(args.deck) if args.deck else None
    LMP[0] = os.path.abspath(args.lmp) if args.lmp else None
    os.makedirs(args.out, exist_ok=True)
    rows = intact(args) if args.study == "intact" else penny(args)
    text = "\n".join(rows) + "\n"
    sys.stdout.write(text)
    with open(os.path.join(args.out, "%s.md" % args.study), "w") as fh:
        fh.write(text)


if __name__ == "__main__":
    main()
