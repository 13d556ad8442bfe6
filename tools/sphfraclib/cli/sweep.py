"""``sphfrac sweep`` (schemes x seeds) and ``sphfrac analyze`` (re-build its tables and figures).

Each case runs in DIR/<case>/ with the code of ``sphfrac run`` (tension:
DIR/<scheme>_s<seed>_nx<nx>/; --test brazilian|ucs|scb: the rock test's case
name) on the engine's sweep (engine.run_sweep): a case done with the same
settings is skipped, so an interrupted sweep is resumed by running the same
command again.  Up to --jobs cases run side by side, or --scheduler slurm
submits them as one job array.  ``analyze`` (also called at the end of a sweep)
writes DIR/summary.csv, DIR/summary.md and the figures::

    fig_curves_{A,B,C}.png     stress-strain curves per family, intact as reference
    fig_trend_length.png       E and peak strength vs fissure length  (N 18, 45 deg)
    fig_trend_angle.png        ... vs fissure angle                   (N 18, 0.04 m)
    fig_trend_number.png       ... vs number of fissures               (0.04 m, 45 deg; intact = 0)
    fig_patterns_{A,B,C}.png   damage patterns of the first seed of each scheme at the load stages
"""

import os
import sys

from .. import analysis as an
from .. import caseparams
from .. import cases as casesmod
from .. import casesettings
from .. import engine
from .. import lammps
from .. import presets as presets_mod
from .. import rocktests
from .. import run as runmod
from .. import runoptions
from .. import slurm
from . import rocktests as rock_cli
from . import slurm as slurm_cli
from ..engine import (  # noqa: F401
    FAMILIES, TRENDS, CSV_FIELDS, case_status, find_cases, report_no_peak_cases, load_case, cell,
    analyze, write_markdown, write_figures, split_done, check_settings, lock_out, run_cases)
from ..errors import Interrupted, RunError, SettingsConflict, UsageError  # noqa: F401

DEFAULT_SCHEMES = ["intact"] + [n for n in presets_mod.NAMES if n != "intact"]


# ---------------------------------------------------------------- helpers

def parse_list(text, what):
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise UsageError("%s: empty list" % what)
    return items


def parse_seeds(args):
    if args.seeds is not None and args.nseeds is not None:
        raise UsageError("give either --seeds or --nseeds, not both")
    if args.seeds is not None:
        try:
            seeds = [int(s) for s in parse_list(args.seeds, "--seeds")]
        except ValueError:
            raise UsageError("--seeds must be a comma-separated list of integers, got %r"
                                    % args.seeds) from None
    else:
        n = 5 if args.nseeds is None else args.nseeds
        if n < 1:
            raise UsageError("--nseeds must be >= 1, got %d" % n)
        seeds = list(range(1, n + 1))
    if len(set(seeds)) != len(seeds):
        raise UsageError("--seeds has duplicates: %s" % args.seeds)
    return seeds


# ---------------------------------------------------------------- sweep

def add_parser(subparsers):
    p = subparsers.add_parser(
        "sweep", prog="sphfrac sweep", help="run schemes x seeds (resumable) and analyze them",
        description="Run every scheme x seed as DIR/<scheme>_s<seed>_nx<nx>/ with the code of "
                    "'sphfrac run' (cases with a summary.json are skipped), then write "
                    "DIR/summary.csv, DIR/summary.md and the figures (see 'sphfrac analyze').")
    p.add_argument("--schemes", default=",".join(DEFAULT_SCHEMES),
                   help="comma-separated schemes (default: %s)" % ",".join(DEFAULT_SCHEMES))
    p.add_argument("--seeds", help="comma-separated seeds, e.g. 1,2,3,4,5")
    p.add_argument("--nseeds", type=int, help="seeds 1..N (default 5)")
    runoptions.add_test_argument(p)
    runoptions.add_common_run_options(p)
    rock_cli.add_test_options(p)
    slurm_cli.add_options(p)
    p.add_argument("--jobs", type=int, help="cases side by side (default: cores // np)")
    p.add_argument("--out", metavar="DIR", help="sweep directory (required)")
    p.add_argument("--intact-all-seeds", action="store_true",
                   help="run the intact plate for every seed (default: only the first seed, "
                        "since its specimen does not depend on the seed)")
    p.add_argument("--no-figures", action="store_true", help="only summary.csv and summary.md")
    p.add_argument("--rerun-changed", action="store_true",
                   help="run again the finished cases of DIR that were run with other settings "
                        "(default: refuse, naming the setting that differs)")
    p.add_argument("--wait", action="store_true",
                   help="if another sweep is writing into DIR, wait for it to end (default: refuse)")
    p.set_defaults(handler=handle, subparser=p, nx=None)

    q = subparsers.add_parser(
        "analyze", prog="sphfrac analyze",
        help="re-build summary.csv/md and figures of a sweep directory (runs nothing)",
        description="Re-build DIR/summary.csv, DIR/summary.md and the fig_*.png figures from "
                    "the case directories of a sweep (each with summary.json, "
                    "stress_strain.csv and dump.tension.final.gz); runs nothing.")
    q.add_argument("dir", metavar="DIR")
    runoptions.add_test_argument(q)
    q.add_argument("--no-figures", action="store_true", help="only summary.csv and summary.md")
    q.set_defaults(handler=handle_analyze, subparser=q)


def handle_analyze(args, parser):
    if not os.path.isdir(args.dir):
        parser.error("%s is not a directory" % args.dir)
    try:
        dir_lock = casesettings.lock_directory(args.dir, ["sphfrac"] + sys.argv[1:])
    except casesettings.LockError as e:
        if os.access(args.dir, os.W_OK):
            sys.stderr.write("sphfrac analyze: error: %s\n" % e)
            return 1
        dir_lock = None     # a read-only directory: nothing to lock (writing the tables fails anyway)
    try:
        if args.test != "tension":
            rocktests.analyze_dir(args.dir, args.test)
        else:
            analyze(args.dir, figures=not args.no_figures)
    except an.AnalysisError as e:
        sys.stderr.write("sphfrac analyze: error: %s\n" % e)
        return 1
    return 0


def case_config(args, s, seed, d, command):
    """The config of one tension case (scheme s, seed, directory d) for run.run_case: a local
    sweep's thread and a Slurm array task (slurm.py) run the same dict."""
    return {"out": d, "scheme": s, "seed": seed, "nx": args.nx, "np": args.np,
            "lmp": args.lmp, "mpirun": args.mpirun, "deck": args.deck,
            "generator": args.generator, "dumpevery": args.dumpevery, "vars": args.var,
            "command": command, "dim": args.dim, "fissure_width": args.fissure_width}


def tension_cases(args, schemes, seeds, command):
    """[(case directory, settings record, config)] of a tension sweep."""
    cases = []
    for s in schemes:
        # the intact plate does not depend on the seed: one run (the first seed) is enough
        for seed in (seeds[:1] if s == "intact" and not args.intact_all_seeds else seeds):
            d = os.path.join(args.out, runmod.case_name(s, seed, args.nx))
            cases.append((d, tension_case_settings(args, s, seed, d), case_config(args, s, seed, d, command)))
    return cases


def handle(args, parser):
    done = slurm_cli.early(args, parser)     # --status, --run-task; the --scheduler options
    if done is not None:
        return done
    tension = args.test == "tension"
    try:
        if not args.out:
            raise UsageError("--out DIR is required")
        schemes = [caseparams.check_scheme(s) for s in parse_list(args.schemes, "--schemes")]
        seeds = parse_seeds(args)
        if tension:
            runoptions.validate_common(args)
            caseparams.check_nx(args.nx, args.dim)
        else:
            runoptions.check_fissure_width_args(args)     # rock tests do not take it
            rocktests.check_args(args.test, args)
        jobs = args.jobs if args.jobs is not None else max(1, (os.cpu_count() or 1) // args.np)
        if jobs < 1:
            raise UsageError("--jobs must be >= 1, got %d" % jobs)
    except UsageError as e:
        parser.error(str(e))
    try:
        lammps.find_lmp(args.lmp)
        lammps.mpi_prefix(args.np, args.mpirun)
        os.makedirs(args.out, exist_ok=True)
    except RunError as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 1
    except OSError as e:
        sys.stderr.write("sphfrac sweep: error: cannot create %s: %s\n" % (args.out, e))
        return 1

    dir_lock = lock_out(args)
    if not hasattr(dir_lock, "fileno"):
        return dir_lock
    command = ["sphfrac"] + sys.argv[1:]
    try:
        if tension:
            cases = tension_cases(args, schemes, seeds, command)
        else:
            cases = rocktests.sweep_cases(args.test, args, schemes, seeds, args.out, command)
    except UsageError as e:
        parser.error(str(e))
    except RunError as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 1
    nx = args.nx if tension else (args.nx or caseparams.DEFAULTS[args.test]["nx"])
    meta = {"command": lammps.portable_argv(command, args.out), "test": args.test, "schemes": schemes,
            "seeds": seeds, "nx": nx, "dim": args.dim, "np": args.np, "jobs": jobs, "vars": args.var,
            "intact_all_seeds": bool(args.intact_all_seeds),
            "cases": [os.path.basename(d) for d, _s, _c in cases],
            "lmp": lammps.rel_path(args.lmp, args.out, keep_bare=True), "machine": lammps.machine_info()}
    if tension:
        meta["fissure_width"] = caseparams.fissure_width_rule(args.fissure_width, args.var)[1]
        describe = "%d schemes x %d seeds, nx %d" % (len(schemes), len(seeds), args.nx)
    else:
        describe = "--test %s, nx %d" % (args.test, nx)

    def tabulate():
        # tension: the tables and figures; a rock test: its table, the rows on stderr
        return casesmod.tabulate(args.out, args.test, figures=not args.no_figures,
                                 stream=None if tension else sys.stderr)

    def run_one(cfg):
        return casesmod.case_message(cfg, casesmod.run_config(cfg, progress=False))

    submit = None
    if args.scheduler == "slurm":
        def submit(todo, skipped, meta, meta_path):
            return slurm.submit(slurm_cli.options(args), args.out, todo, skipped, meta, meta_path,
                                tabulate, describe)
    return engine.run_sweep(args.out, cases, run_one, casesmod.case_label, tabulate, jobs, meta,
                            rerun_changed=args.rerun_changed, submit=submit, describe=describe,
                            np=args.np)


# ---------------------------------------------------------------- settings of the cases, lock of DIR


def tension_case_settings(args, scheme, seed, d):
    """The settings record (casesettings) that case directory d of this tension sweep gets."""
    cfg = {"scheme": scheme, "seed": seed, "nx": args.nx, "np": args.np, "lmp": args.lmp,
           "deck": args.deck, "generator": args.generator, "vars": args.var, "dim": args.dim,
           "fissure_width": args.fissure_width}
    return casesettings.tension_settings(cfg, d)


