#!/usr/bin/env python3
"""Uniaxial tension of a fissured rock plate, driven from Python through LAMMPS' own module.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/tension_from_python.py --out DIR
    ... --scheme A2 --seed 1 --nx 60      specimen (tools/sphfrac fissures preset and seed, particles across)
    ... --plugin                          plain LAMMPS library + 'plugin load build/sphfracplugin.so'
                                          instead of the library with the package built in

1. makes the specimen with 'tools/sphfrac fissures' (a data file with fissure particles),
2. opens LAMMPS with lammps(name="sphfrac") (build/python/lammps/liblammps_sphfrac.so: the
   project's LAMMPS with USER-SPHFRAC built in) and runs examples/tension/in.tension on it with
   lmp.file(); the deck stops by itself after the peak,
3. reads the result: the deck's peak (lmp.extract_variable) and, through LAMMPS' numpy
   interface, the global vectors of fix top (sphfrac/pull: the grip's running peak) and
   compute st (sphfrac/status: failure counts) with
   lmp.numpy.extract_fix / extract_compute, the per-atom positions, failure modes (i_mode),
   failure times (d_tfail) and stresses (d_sxx, d_syy, d_sxy) as numpy arrays with
   lmp.numpy.extract_atom,
4. prints the numbers, writes them to DIR/summary.json and draws the crack pattern and the
   stress-strain curve (DIR/stress_strain.csv, written by the deck) into DIR/crack_pattern.png.

Serial: extract_atom views the atoms of the calling rank, which are all atoms with one rank.
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DECK = os.path.join(REPO, "examples", "tension", "in.tension")
TOOL = os.path.join(REPO, "tools", "sphfrac")

try:
    import lammps
except ImportError:
    # not on PYTHONPATH: the module staged by this project's build (cmake puts it in build/python)
    sys.path.insert(0, os.path.join(REPO, "build", "python"))
    import lammps
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

# pair sphfrac's failure modes (i_mode), src/USER-SPHFRAC/sphfrac_physics.h
MODE_INTACT, MODE_FISSURE, MODE_TENSILE, MODE_SHEAR = 1, 2, 3, 4


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheme", default="A2", help="fissure preset of 'tools/sphfrac fissures' (default A2)")
    ap.add_argument("--seed", type=int, default=1, help="fissure seed (default 1)")
    ap.add_argument("--nx", type=int, default=60, help="particles across the 0.6 m plate (default 60)")
    ap.add_argument("--out", default="tension_from_python", help="output directory (default ./tension_from_python)")
    ap.add_argument("--plugin", nargs="?", const=os.path.join(REPO, "build", "sphfracplugin.so"),
                    metavar="SO", help="plain LAMMPS library and 'plugin load SO' (default build/sphfracplugin.so)")
    ap.add_argument("--no-png", action="store_true", help="skip the picture")
    return ap.parse_args(argv)


def make_specimen(args, out):
    """the data file, made by the project's tool before LAMMPS is opened in this process (an
    Open MPI singleton started by LAMMPS would leave variables in the environment of children)"""
    data = os.path.join(out, "specimen.data")
    subprocess.run([sys.executable, TOOL, "fissures", "--preset", args.scheme, "--seed", str(args.seed),
                    "--nx", str(args.nx), "-o", data], check=True, stdout=subprocess.DEVNULL)
    return data


def open_lammps(args, data):
    """in the output directory (paths relative to it: the log names no absolute path)"""
    cmdargs = ["-log", "log.lammps", "-screen", "none", "-nocite",
               "-var", "data", data, "-var", "dumpevery", "0", "-var", "thermoevery", "500"]
    if args.plugin:
        if not os.path.isfile(args.plugin):
            sys.exit("tension_from_python: plugin %s not found (build the project first, or give "
                     "--plugin PATH)" % args.plugin)
        lmp = lammps.lammps(cmdargs=cmdargs)
        lmp.command("plugin load %s" % os.path.abspath(args.plugin))
    else:
        lmp = lammps.lammps(name="sphfrac", cmdargs=cmdargs)
    return lmp


def run(args):
    out = os.path.abspath(args.out)
    if args.plugin:
        args.plugin = os.path.abspath(args.plugin)    # before the working directory changes
    os.makedirs(out, exist_ok=True)
    make_specimen(args, out)
    cwd = os.getcwd()
    os.chdir(out)          # the deck writes log.lammps and stress_strain.csv into the working directory
    try:
        summary = run_in(args, out)
    finally:
        os.chdir(cwd)
    return summary


def run_in(args, out):
    lmp = open_lammps(args, "specimen.data")
    if lmp.extract_setting("world_size") != 1:
        sys.exit("tension_from_python: run it serially (extract_atom views the atoms of one rank)")
    for style, name in (("pair", "sphfrac"), ("fix", "sphfrac/pull"), ("compute", "sphfrac/status")):
        assert lmp.has_style(style, name), "%s style %s missing" % (style, name)

    t0 = time.time()
    lmp.file(DECK)
    wall = time.time() - t0

    # the deck's peak (equal-style variable: the largest mean stress of both grips over the
    # stress_strain.csv samples, the peak of the DONE line and of tools/sphfrac); global vectors
    # through the numpy interface: fix sphfrac/pull (element 8 = the top grip's own running peak,
    # every step) and compute sphfrac/status (intact, fissure, tensile, shear, failed, ...)
    peak = lmp.extract_variable("peak")
    peak_top = lmp.numpy.extract_fix("top", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, nrow=7)
    # a view of the compute's own vector: copied, it goes with the instance
    status = lmp.numpy.extract_compute("st", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR).copy()
    strain = lmp.extract_variable("strain")
    stress = lmp.extract_variable("stress")
    step = lmp.extract_global("ntimestep")

    # per-atom arrays: numpy views of LAMMPS' own memory (copied here: they are only valid until
    # the next command that changes the atoms)
    nlocal = lmp.extract_global("nlocal")
    x = lmp.numpy.extract_atom("x")[:nlocal, :2].copy()
    mode = lmp.numpy.extract_atom("i_mode")[:nlocal].copy()
    tfail = lmp.numpy.extract_atom("d_tfail")[:nlocal].copy()
    sxx, syy, sxy = (lmp.numpy.extract_atom(n)[:nlocal].copy() for n in ("d_sxx", "d_syy", "d_sxy"))
    version = lmp.version()
    lib = lmp.lib._name
    lmp.close()

    failed = (mode == MODE_TENSILE) | (mode == MODE_SHEAR)
    intact = mode == MODE_INTACT
    # maximum principal stress of the intact particles at the end (2D, tension positive)
    s1 = 0.5 * (sxx + syy) + np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)
    summary = {
        "scheme": args.scheme, "seed": args.seed, "nx": args.nx, "natoms": int(nlocal),
        "library": os.path.basename(lib), "lammps_version": version,
        "final_step": int(step), "final_strain": strain, "final_stress_Pa": stress,
        "peak_stress_Pa": float(peak), "peak_stress_top_grip_Pa": float(peak_top),
        "n_fissure": int(np.sum(mode == MODE_FISSURE)),
        "n_tensile": int(np.sum(mode == MODE_TENSILE)), "n_shear": int(np.sum(mode == MODE_SHEAR)),
        "n_failed": int(np.sum(failed)),
        "compute_status": {k: int(v) for k, v in
                           zip(("intact", "fissure", "tensile", "shear", "failed"), status[:5])},
        "first_failure_s": float(tfail[failed].min()) if failed.any() else None,
        "last_failure_s": float(tfail[failed].max()) if failed.any() else None,
        "max_s1_intact_Pa": float(s1[intact].max()),
        "wall_s": round(wall, 2),
    }
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1, sort_keys=True)
        fh.write("\n")

    print("tension_from_python: %s, LAMMPS %d, scheme %s seed %d, nx %d: %d particles"
          % (summary["library"], version, args.scheme, args.seed, args.nx, nlocal))
    print("  run: %d steps, %.1f s; final strain %.4e, stress %.4e Pa"
          % (step, wall, strain, stress))
    print("  peak stress (deck, mean of grips): %.6e Pa" % peak)
    print("  top grip's running peak (fix top): %.6e Pa" % peak_top)
    print("  failed particles from i_mode:      %d (%d tensile, %d shear); %d fissure particles"
          % (summary["n_failed"], summary["n_tensile"], summary["n_shear"], summary["n_fissure"]))
    print("  compute st (sphfrac/status):       %d intact, %d fissure, %d tensile, %d shear"
          % tuple(int(v) for v in status[:4]))
    if failed.any():
        print("  failure times from d_tfail:        %.4e .. %.4e s" % (summary["first_failure_s"],
                                                                  summary["last_failure_s"]))
    print("  max principal stress, intact:      %.4e Pa" % summary["max_s1_intact_Pa"])

    if not args.no_png:
        plot(out, x, mode, tfail, failed, summary)
        print("  picture: %s" % os.path.join(args.out, "crack_pattern.png"))
    return summary


def plot(out, x, mode, tfail, failed, summary):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve = np.genfromtxt(os.path.join(out, "stress_strain.csv"), delimiter=",", names=True)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 5), gridspec_kw={"width_ratios": [1.1, 1]})
    size = max(1.0, 12000.0 / len(mode))
    rest = ~failed & (mode != MODE_FISSURE)
    ax.scatter(x[rest, 0], x[rest, 1], s=size, c="0.85", marker="s", linewidths=0)
    fis = mode == MODE_FISSURE
    ax.scatter(x[fis, 0], x[fis, 1], s=size, c="k", marker="s", linewidths=0, label="fissure particles")
    sc = ax.scatter(x[failed, 0], x[failed, 1], s=2 * size, c=tfail[failed] * 1e3, cmap="plasma",
                    marker="s", linewidths=0)
    fig.colorbar(sc, ax=ax, label="failure time d_tfail [ms]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("%s seed %d, nx %d: %d failed (%d tensile, %d shear)"
                 % (summary["scheme"], summary["seed"], summary["nx"], summary["n_failed"],
                    summary["n_tensile"], summary["n_shear"]), fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    bx.plot(curve["strain"] * 1e6, curve["stress"] / 1e6, "-", lw=1.2)
    bx.axhline(summary["peak_stress_Pa"] / 1e6, color="0.5", ls=":", lw=1,
               label="peak %.4f MPa" % (summary["peak_stress_Pa"] / 1e6))
    bx.set_xlabel("strain [1e-6]")
    bx.set_ylabel("nominal stress [MPa]")
    bx.set_title("stress_strain.csv (fix sphfrac/print)", fontsize=10)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crack_pattern.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    run(parse_args())
