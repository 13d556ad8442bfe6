#!/usr/bin/python3
"""Cost of pair sphfrac's toughness mode (failure nonlocal, optionally with crackcut) per
particle-step, relative to the paper mode, measured in ONE process: the example deck is set up in
three LAMMPS instances (paper, nonlocal, nonlocal + crackcut) of the same specimen, and the
instances are advanced alternately in chunks of --chunk steps, each chunk timed, so that the load
of a shared machine hits all modes alike.  All run the same number of steps (--steps; the deck's
stop-at-failure is switched off), i.e. through loading, cracking and the broken plate.

Prints per phase (chunks where the paper mode has no failure yet / later) and in total the time
per particle-step of each mode and its ratio to the paper mode.  Runs through LAMMPS' Python
module of the build (build/python/lammps, doc/python.rst): the library with the package built in
(lammps(name="sphfrac")), or with --plugin SO the plain library and 'plugin load SO'.
"""

import argparse
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "build", "python"))
from lammps import lammps  # noqa: E402


def setup_deck(tmp):
    """the example deck without its final run: everything up to 'run ${nmax} upto'"""
    src = open(os.path.join(REPO, "examples", "tension", "in.tension")).read().splitlines()
    out = []
    for line in src:
        if line.startswith("run ") and "nmax" in line:
            break
        out.append(line)
    path = os.path.join(tmp, "in.setup")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default="none", help="data file from 'tools/sphfrac fissures' (default: intact plate)")
    ap.add_argument("--nx", type=int, default=100, help="intact plate: particles across (default 100)")
    ap.add_argument("--KIc", default="3e5", help="K_Ic of the toughness mode (Pa sqrt(m), default 3e5)")
    ap.add_argument("--steps", type=int, default=7000, help="steps per mode (default 7000)")
    ap.add_argument("--chunk", type=int, default=250, help="steps per timed chunk (default 250)")
    ap.add_argument("--plugin", metavar="SO", help="plain LAMMPS library and 'plugin load SO' "
                    "(default: the library with the package built in)")
    args = ap.parse_args()
    if args.plugin and not os.path.isfile(args.plugin):
        sys.exit("toughness_cost: plugin %s not found (build first)" % args.plugin)

    modes = [("paper", "none", "no"), ("nonlocal", args.KIc, "no"), ("nonlocal+crackcut", args.KIc, "yes")]
    tmp = tempfile.mkdtemp(prefix="sphfrac_cost_")
    deck = setup_deck(tmp)
    inst = []
    for name, kic, cut in modes:
        d = os.path.join(tmp, name.replace("+", "_"))
        os.makedirs(d)
        os.chdir(d)
        vars_ = ["-var", "data", os.path.abspath(args.data) if args.data != "none" else "none",
                 "-var", "nx", str(args.nx), "-var", "KIc", kic, "-var", "crackcut", cut,
                 "-var", "dumpevery", "0", "-var", "thermoevery", "1000000"]
        cmdargs = ["-log", "none", "-screen", "none", "-nocite"] + vars_
        if args.plugin:
            lmp = lammps(cmdargs=cmdargs)
            if inst:
                # the plugin registry is global to the process: re-register the styles in this instance
                for style in ("pair sphfrac", "fix sphfrac/pull", "fix sphfrac/print", "compute sphfrac/status"):
                    lmp.command("plugin unload %s" % style)
            lmp.command("plugin load %s" % args.plugin)
        else:
            # the styles are in the tables of each instance
            lmp = lammps(name="sphfrac", cmdargs=cmdargs)
        lmp.command("include %s" % deck)
        lmp.command("unfix stop")
        lmp.command("run 0")
        inst.append((name, lmp))
    natoms = int(inst[0][1].get_natoms())
    t = {name: [0.0, 0.0] for name, _ in inst}    # before / after the paper mode's first failure
    steps = {name: [0, 0] for name, _ in inst}
    phase = 0
    done = 0
    while done < args.steps:
        n = min(args.chunk, args.steps - done)
        for name, lmp in inst:
            t0 = time.perf_counter()
            lmp.command("run %d pre no post no" % n)
            t[name][phase] += time.perf_counter() - t0
            steps[name][phase] += n
        done += n
        if phase == 0 and inst[0][1].extract_variable("nf") > 0:
            phase = 1
    print("specimen %s, %d atoms, %d steps per mode, K_Ic %s" % (
        args.data if args.data != "none" else "intact nx %d" % args.nx, natoms, args.steps, args.KIc))
    for name, lmp in inst:
        print("  %-18s failed %6d" % (name, lmp.extract_variable("nf")))
    for ph, label in ((0, "before the first failure (paper mode)"), (1, "from the first failure on"), (None, "total")):
        print(label + ":")
        for name, _ in inst:
            tt = sum(t[name]) if ph is None else t[name][ph]
            ss = sum(steps[name]) if ph is None else steps[name][ph]
            tp = sum(t["paper"]) if ph is None else t["paper"][ph]
            if ss == 0:
                continue
            print("  %-18s %8.3f us per particle-step   ratio to paper %.3f" % (
                name, 1e6 * tt / (ss * natoms), tt / tp if tp > 0 else float("nan")))
    print("inside the pair style (compute sphfrac/status entries 7-9, same run):")
    for name, lmp in inst:
        lmp.command("variable tpair equal c_st[7]")
        lmp.command("variable tnl equal c_st[8]")
        lmp.command("variable tcut equal c_st[9]")
        tp, tn, tc = (lmp.extract_variable(v) for v in ("tpair", "tnl", "tcut"))
        print("  %-18s pair %8.2f s, non-local checks %7.2f s (%5.1f %%), crack cuts %6.2f s (%5.1f %%)" % (
            name, tp, tn, 100 * tn / tp, tc, 100 * tc / tp))
    for _, lmp in inst:
        lmp.close()


if __name__ == "__main__":
    main()
