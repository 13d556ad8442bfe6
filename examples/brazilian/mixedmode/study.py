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
             [--contact no|FACTOR] [--loading platens|grips] [--lattice 0,30] [--friction MU]
             [--KIc K] [--flat DEG] [--astress 'EPS N'] [--fissure-width W] [--table-only]
    study.py --runs DIR --intact --loading grips --lattice 0,15,30,45 --nx 60   (intact disc)
    study.py --runs DIR --centre-stress --loading grips --lattice 0,45 --nx 40 [--astress '0 4']

The crack, the outline and the loading stay where they are for every --lattice angle (the particle
lattice is rotated about the disc centre); a rotated lattice needs --loading grips (the flats'
particles driven as rigid frictionless grips).
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(REPO, "tools"))
from sphfraclib import mixedmode as mm  # noqa: E402

D, TWO_A, KIC, SIGT = 0.1, 0.03, 0.1e6, 1e6
#: the intact disc of the lattice-orientation check: the tool's default diameter, flats 2 alpha = 20 deg
D_INTACT, FLAT_INTACT = 0.05, 20.0


class Opts:
    """How the cases of one invocation are run: criterion-independent settings."""

    def __init__(self, contact=None, loading="platens", friction=None, kic=KIC, flat=None, astress=None,
                 fissure_width=None):
        self.contact, self.loading, self.friction, self.kic, self.flat = contact, loading, friction, kic, flat
        self.fissure_width = fissure_width      # None: the tool's dx/2 band; 0: the pair cut alone
        self.astress = astress      # "EPS N" of pair sphfrac astress; None = the default (0.3 4)

    def tag(self, lattice):
        """Suffix of the case directory: empty for the settings of the first study (platens,
        aligned lattice, free or default faces, K_Ic 0.1 MPa sqrt(m)), so its runs are found."""
        t = ""
        if self.loading != "platens":
            t += "_" + self.loading
        if lattice:
            t += "_lat%g" % lattice
        if self.friction is not None:
            t += "_mu%g" % self.friction
        if self.kic != KIC:
            t += "_K%g" % self.kic
        if self.flat is not None:
            t += "_flat%g" % self.flat
        if self.astress is not None:
            t += "_as" + self.astress.split()[0]
        if self.fissure_width is not None:
            t += "_fw%g" % self.fissure_width
        return t


def case_dir(runs, crit, beta, nx, opts=None, lattice=0.0):
    tag = opts.tag(lattice) if opts else ""
    if beta is None:
        return os.path.join(runs, "intact_%s_nx%d%s" % (crit, nx, tag))
    return os.path.join(runs, "%s_b%g_nx%d%s" % (crit, beta, nx, tag))


def tool_command(out, nx, opts, lattice, diameter):
    cmd = [sys.executable, os.path.join(REPO, "tools", "sphfrac"), "run", "-q", "--test", "brazilian",
           "--diameter", str(diameter), "--nx", str(nx), "--out", out]
    if opts.loading != "platens":
        cmd += ["--loading", opts.loading]
    if lattice:
        cmd += ["--lattice-angle", "%g" % lattice]
    if opts.flat is not None:
        cmd += ["--flat-angle", "%g" % opts.flat]
    if opts.contact is not None:
        cmd += ["--var", "contact", opts.contact]
    return cmd


def run_case(runs, crit, beta, nx, opts, lattice=0.0):
    out = case_dir(runs, crit, beta, nx, opts, lattice)
    if os.path.exists(os.path.join(out, "summary.json")):
        return out
    os.makedirs(runs, exist_ok=True)
    fl = os.path.join(runs, "fissure_b%g.csv" % beta)
    with open(fl, "w") as fh:
        fh.write("xc,yc,length,angle_deg\n0,0,%g,%g\n" % (TWO_A, 90.0 - beta))
    cmd = tool_command(out, nx, opts, lattice, D) + ["--fissure-list", fl, "--var", "KIc", str(opts.kic)]
    if opts.fissure_width is not None:
        cmd += ["--fissure-width", "%g" % opts.fissure_width]
    extra = (["failure nonlocal/gmts"] if crit == "gmts" else []) + pair_extra(opts)
    if extra:
        cmd += ["--var", "pairextra", " ".join(extra)]
    if opts.friction is not None:
        cmd += ["--friction", "%g" % opts.friction]
    subprocess.run(cmd, check=True)
    return out


def pair_extra(opts):
    return ["astress " + opts.astress] if opts.astress is not None else []


def run_intact(runs, nx, opts, lattice):
    """The intact disc (D_INTACT, the paper's local criterion: the deck's default)."""
    out = case_dir(runs, "paper", None, nx, opts, lattice)
    if not os.path.exists(os.path.join(out, "summary.json")):
        cmd = tool_command(out, nx, opts, lattice, D_INTACT)
        if pair_extra(opts):
            cmd += ["--var", "pairextra", " ".join(pair_extra(opts))]
        subprocess.run(cmd, check=True)
    return out


def measure(out):
    s = json.load(open(os.path.join(out, "summary.json")))
    L = np.genfromtxt(os.path.join(out, "load.csv"), delimiter=",", names=True)
    t1 = s["first_failure"]["time_s"]
    k1, k2 = mm.wing_kinks(out)
    return {"peak": s["peak_load_N_per_m"], "init": float(np.interp(t1, L["time"], L["load"])),
            "kinks": (k1, k2)}


def centre_stress(out):
    """(load P, sxx/s0, syy/s0) at the centre of the disc (particles within 0.06 D) in the last
    dump before the first failure, s0 = 2P/(pi D t): the elastic field, which for an isotropic
    disc does not depend on E or nu (plane problem with tractions only)."""
    s = json.load(open(os.path.join(out, "summary.json")))
    D_ = s["specimen"]["diameter"]
    L = np.genfromtxt(os.path.join(out, "load.csv"), delimiter=",", names=True)
    steps = sorted(int(f.split(".")[-2]) for f in os.listdir(out)
                   if f.startswith("dump.brazilian.") and f.split(".")[-2].isdigit())
    steps = [st for st in steps if st > 0 and np.interp(st, L["step"], L["n_failed"]) == 0]
    d = mm._read_final_dump(os.path.join(out, "dump.brazilian.%d.gz" % steps[-1]))
    P = float(np.interp(steps[-1], L["step"], L["load"]))
    s0 = 2.0 * P / (math.pi * D_)
    c = np.hypot(d["x"], d["y"]) < 0.06 * D_
    return P, float(d["d_sxx"][c].mean() / s0), float(d["d_syy"][c].mean() / s0)


def centre_stress_table(args, opts, lattices):
    """Short elastic runs (up to about half the aligned peak displacement) of the intact disc."""
    print("| loading | astress | nx | lattice [deg] | P [kN/m] | sxx/s0 at the centre | syy/s0 at the centre |")
    print("|---|---|---|---|---|---|---|")
    for nx in (int(n) for n in args.nx.split(",")):
        for lat in lattices:
            out = case_dir(args.runs, "elastic", None, nx, opts, lat)
            if not args.table_only and not os.path.exists(os.path.join(out, "summary.json")):
                cmd = tool_command(out, nx, opts, lat, D_INTACT) + [
                    "--dumpevery", "1000", "--var", "maxdisp", "%g" % (2.5 * D_INTACT * SIGT / 17e9)]
                if pair_extra(opts):
                    cmd += ["--var", "pairextra", " ".join(pair_extra(opts))]
                subprocess.run(cmd, check=False)     # no peak by design: the run stops at maxdisp
            if not os.path.exists(os.path.join(out, "summary.json")):
                continue
            P, rx, ry = centre_stress(out)
            print("| %s | %s | %d | %g | %.1f | %.3f | %.3f |"
                  % (opts.loading, opts.astress or "0.3 4", nx, lat, P * 1e-3, rx, ry))


def intact_table(args, opts, lattices):
    print("| loading | astress | nx | lattice [deg] | peak [kN/m] | sigma_t = 2P/(pi D) [MPa] | vs lattice %g | "
          "first failure r/D | split coverage | tensile / shear |" % lattices[0])
    print("|---|---|---|---|---|---|---|---|---|---|")
    for nx in (int(n) for n in args.nx.split(",")):
        p_ref = None
        for lat in lattices:
            out = case_dir(args.runs, "paper", None, nx, opts, lat)
            if not args.table_only:
                run_intact(args.runs, nx, opts, lat)
            if not os.path.exists(os.path.join(out, "summary.json")):
                continue
            s = json.load(open(os.path.join(out, "summary.json")))
            P = s["peak_load_N_per_m"]
            p_ref = P if p_ref is None else p_ref
            print("| %s | %s | %d | %g | %.1f | %.3f | %+.1f %% | %.3f | %.2f | %d / %d |"
                  % (opts.loading, opts.astress or "0.3 4", nx, lat, P * 1e-3, s["tensile_strength_Pa"] * 1e-6,
                     100.0 * (P / p_ref - 1.0), s["first_failure"]["distance_from_centre_over_D"],
                     s["split_coverage"], s["n_tensile"], s["n_shear"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", required=True)
    ap.add_argument("--crit", default="gmts")
    ap.add_argument("--nx", default="60,80,100")
    ap.add_argument("--beta", default="0,10,15,20,25,30")
    ap.add_argument("--contact", default=None, help="contact of the deck (default: the deck's 0.5)")
    ap.add_argument("--loading", default="platens", choices=("platens", "grips"),
                    help="sphfrac run --loading (default platens, as the first study)")
    ap.add_argument("--lattice", default="0", help="lattice angles [deg] (sphfrac run --lattice-angle)")
    ap.add_argument("--friction", type=float, default=None,
                    help="crack faces on with this Coulomb friction (sphfrac run --friction)")
    ap.add_argument("--KIc", type=float, default=KIC, help="fracture toughness [Pa sqrt(m)] (default 0.1e6)")
    ap.add_argument("--flat", type=float, default=None, help="flat angle 2 alpha [deg] (default: the tool's 10; "
                    "--intact: %g)" % FLAT_INTACT)
    ap.add_argument("--astress", default=None, metavar="'EPS N'",
                    help="pair sphfrac astress EPS N (default: the pair style's 0.3 4; '0 4' = off)")
    ap.add_argument("--fissure-width", type=float, default=None,
                    help="sphfrac run --fissure-width (default: the dx/2 band; 0 = the pair cut alone)")
    ap.add_argument("--intact", action="store_true",
                    help="the intact disc D = %g m (the paper's criterion) at each --lattice angle" % D_INTACT)
    ap.add_argument("--centre-stress", action="store_true",
                    help="the elastic stress at the centre of the intact disc (short runs, no failure)")
    ap.add_argument("--table-only", action="store_true")
    args = ap.parse_args()
    lattices = [float(a) for a in args.lattice.split(",")]
    opts = Opts(args.contact, args.loading, args.friction, args.KIc,
                FLAT_INTACT if ((args.intact or args.centre_stress) and args.flat is None) else args.flat, args.astress,
                args.fissure_width)
    if args.centre_stress:
        return centre_stress_table(args, opts, lattices)
    if args.intact:
        return intact_table(args, opts, lattices)
    betas = [float(b) for b in args.beta.split(",")]
    ref = {r["beta"]: r for r in mm.brazilian_gmts(D, TWO_A, args.KIc, SIGT, betas)}
    ell = (args.KIc / SIGT) ** 2 / math.pi
    print("| criterion | loading | astress | lattice | faces | nx | l/dx | beta | peak [kN/m] | P/P(0) | "
          "initiation [kN/m] | GMTS P/P(0) | model / GMTS | kink tips [deg] | GMTS kink |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    faces = "" if args.fissure_width is None else (
        "cut only, " if args.fissure_width == 0 else "band %g m, " % args.fissure_width)
    faces += "free" if args.contact == "no" and args.friction is None else (
        "mu %g" % args.friction if args.friction is not None else "contact %s" % (args.contact or "0.5"))
    for crit in args.crit.split(","):
        for lat in lattices:
            for nx in (int(n) for n in args.nx.split(",")):
                p0 = None
                for b in betas:
                    out = case_dir(args.runs, crit, b, nx, opts, lat)
                    if not args.table_only:
                        run_case(args.runs, crit, b, nx, opts, lat)
                    if not os.path.exists(os.path.join(out, "summary.json")):
                        continue
                    m = measure(out)
                    if b == 0.0:
                        p0 = m["peak"]
                    if p0 is None:      # beta 0 from the run without faces (a closed crack needs none at 0)
                        base = case_dir(args.runs, crit, 0.0, nx, Opts(args.contact, args.loading, None,
                                                                       args.KIc, args.flat, args.astress,
                                                                       args.fissure_width), lat)
                        if os.path.exists(os.path.join(base, "summary.json")):
                            p0 = measure(base)["peak"]
                    ratio = m["peak"] / p0 if p0 else float("nan")
                    print("| %s | %s | %s | %g | %s | %d | %.1f | %g | %.1f | %.3f | %.1f | %.3f | %+.0f %% | "
                          "%.0f / %.0f | %.0f |"
                          % (crit, args.loading, args.astress or "0.3 4", lat, faces, nx, ell * nx / D, b, m["peak"] * 1e-3, ratio,
                             m["init"] * 1e-3, ref[b]["ratio"], 100.0 * (ratio / ref[b]["ratio"] - 1.0),
                             m["kinks"][0], m["kinks"][1], ref[b]["kink_deg"]))


if __name__ == "__main__":
    main()
