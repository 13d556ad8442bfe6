"""'sphfrac run' (tension; --test brazilian|ucs|scb goes to cli/rocktests.py) and 'sphfrac plot'
on the command line; run.py and rocktests.py do the work."""

import os
import sys

from .. import analysis as an
from .. import presets as presets_mod
from .. import rocktests
from ..caseparams import TESTS, check_nx, check_scheme
from ..errors import Interrupted, NoPeak, RunError, UsageError
from ..lammps import exit_code_of, install_signal_handlers, read_json
from ..run import plot_case_any, run_case
from ..runoptions import add_common_run_options, add_test_argument, report_no_peak, validate_common
from . import rocktests as rock_cli


def add_parser(subparsers):
    p = subparsers.add_parser(
        "run", prog="sphfrac run",
        help="generate a specimen, run the tension deck, write curves, patterns, summary.json",
        description="Generate a specimen (fissure scheme + seed, or --data FILE), run "
                    "examples/tension/in.tension with the project's LAMMPS and write into "
                    "--out DIR: specimen, stress_strain.csv, dumps, stress_strain.png, "
                    "pattern_*.png, patterns.png and summary.json.")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--scheme", help="fissure scheme: %s" % ", ".join(presets_mod.NAMES))
    src.add_argument("--data", metavar="FILE",
                     help="use this data file (from 'sphfrac fissures') instead of a scheme")
    p.add_argument("--seed", type=int, default=1, help="generator seed (default 1)")
    add_test_argument(p)
    add_common_run_options(p)
    p.add_argument("--out", metavar="DIR", help="case directory (required)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress line")
    rock_cli.add_test_options(p)
    p.set_defaults(handler=handle, subparser=p, nx=None)

    q = subparsers.add_parser(
        "plot", prog="sphfrac plot", help="re-draw the images of one case directory",
        description="Re-draw stress_strain.png, pattern_*.png and patterns.png of a case "
                    "directory from its stress_strain.csv and dump.tension.final.gz.")
    q.add_argument("case_dir", metavar="CASE_DIR")
    q.set_defaults(handler=handle_plot, subparser=q)


def handle(args, parser):
    if args.test != "tension":
        return rock_cli.handle_run(args, parser)
    if args.nx is None:
        args.nx = 200
    try:
        if not args.out:
            raise UsageError("--out DIR is required")
        if not args.scheme and not args.data:
            raise UsageError("give --scheme NAME (%s) or --data FILE" % ", ".join(presets_mod.NAMES))
        validate_common(args)
        if args.scheme:
            check_scheme(args.scheme)
            check_nx(args.nx, args.dim)
    except UsageError as e:
        parser.error(str(e))
    cfg = {"out": args.out, "scheme": args.scheme, "data": args.data, "seed": args.seed,
           "nx": args.nx, "np": args.np, "lmp": args.lmp, "mpirun": args.mpirun,
           "deck": args.deck, "generator": args.generator, "dumpevery": args.dumpevery,
           "vars": args.var, "command": ["sphfrac"] + sys.argv[1:], "dim": args.dim,
           "fissure_width": args.fissure_width}
    install_signal_handlers()
    try:
        s = run_case(cfg, progress=not args.quiet)
    except UsageError as e:
        parser.error(str(e))
    except Interrupted as e:
        sys.stderr.write("sphfrac run: %s\n" % e)
        return exit_code_of(e)
    except NoPeak as e:
        return report_no_peak(args.out, e)
    except (RunError, an.AnalysisError) as e:
        sys.stderr.write("sphfrac run: error: %s\n" % e)
        return 1
    eg = s.get("E_gauge_GPa")
    sys.stdout.write("sphfrac run: %s done in %.1f s: E = %.3f GPa (fit %d samples%s), peak %.4f MPa "
                     "at strain %.4g, %d tensile / %d shear failures -> %s\n"
                     % (os.path.basename(os.path.abspath(args.out)), s["wall_time_s"],
                        s["E_GPa"] if s["E_GPa"] is not None else float("nan"),
                        s["E_fit_range"]["npoints"],
                        "; gauge E = %.3f GPa" % eg if eg is not None else "",
                        s["peak_stress_MPa"], s["strain_at_peak"],
                        s["n_tensile"], s["n_shear"], os.path.join(args.out, "summary.json")))
    for w in s.get("warnings") or []:
        sys.stdout.write("sphfrac run: WARNING: %s\n" % w)
    return 0


def handle_plot(args, parser):
    d = args.case_dir
    if not os.path.isdir(d):
        parser.error("%s is not a directory" % d)
    summ = {}
    if os.path.isfile(os.path.join(d, "summary.json")):
        try:
            summ = read_json(os.path.join(d, "summary.json"))
        except (OSError, ValueError):
            summ = {}
    try:
        if summ.get("test") in TESTS:
            files = rocktests.replot_case(d)
        else:
            files = plot_case_any(d, None, summ)
    except an.AnalysisError as e:
        sys.stderr.write("sphfrac plot: error: %s\n" % e)
        return 1
    sys.stdout.write("sphfrac plot: wrote %s\n" % ", ".join(os.path.basename(f) for f in files))
    return 0
