"""The options that 'sphfrac run' and 'sphfrac sweep' share, for every load case (argparse), and
their checks: the LAMMPS executable, MPI ranks, deck, --var, --fissure-width, --test.
"""

import os
import re
import sys

from .caseparams import TESTS, default_nx, fissure_width_rule
from .errors import UsageError
from .faces import add_face_options, apply_face_options
from .hetero import add_hetero_options, apply_hetero_options
from .lammps import DECK, DEFAULT_LMP, check_var_names

#: exit code of 'sphfrac run' for a case without a peak (status no_peak)
EXIT_NO_PEAK = 3


def add_common_run_options(p):
    p.add_argument("--dim", type=int, choices=(2, 3), default=2,
                   help="2: the 0.6 m plate (default); 3: the 0.3 m cube with disc fissures "
                        "(3D presets, see 'sphfrac fissures --dim 3 --list-presets')")
    p.add_argument("--nx", type=int,
                   help="particles across the 0.6 m plate (default 200 = paper resolution) or "
                        "the 0.3 m cube (default 30)")
    p.add_argument("--np", type=int, default=1, metavar="P",
                   help="MPI ranks per run (default 1 = serial, no mpirun)")
    p.add_argument("--lmp", default=DEFAULT_LMP,
                   help="LAMMPS executable (default %s)" % DEFAULT_LMP)
    p.add_argument("--mpirun", default="mpirun", help="MPI launcher for --np > 1 (default mpirun)")
    p.add_argument("--deck", default=DECK, help="LAMMPS input (default examples/tension/in.tension)")
    p.add_argument("--generator", help="LCG constant set for the fissure generator "
                                       "(default: the generator's default)")
    p.add_argument("--dumpevery", type=int, default=0, metavar="N",
                   help="also dump every N steps (default 0: only dump.tension.final.gz, from "
                        "which the patterns at all load stages are drawn)")
    p.add_argument("--var", nargs=2, action="append", metavar=("NAME", "VALUE"), default=[],
                   help="forward '-var NAME VALUE' to the deck (repeatable), e.g. --var sigt 2e6")
    p.add_argument("--fissure-width", metavar="W|auto", default="auto",
                   help="tension presets and brazilian --fissure-list: particles within W [m] of "
                        "a fissure start failed; 0 = "
                        "the fissures are pair cuts only (default auto: dx/2 in the paper mode, "
                        "0 in the toughness mode --var KIc VALUE, so that the flaws do not "
                        "change with dx; see doc/toughness.rst; brazilian: auto = dx/2 in both "
                        "modes, as before)")
    add_hetero_options(p)
    add_face_options(p)


def add_test_argument(p):
    p.add_argument("--test", choices=("tension",) + TESTS + ("hydrofrac",), default="tension",
                   help="tension (default: the paper's plate between grips), brazilian (disc), "
                        "ucs (uniaxial compression), scb (semi-circular bend), hydrofrac (injection into a notch); see doc/tools_run.rst")


def check_fissure_width_args(args):
    """--fissure-width of run / sweep: a valid value, and only where a preset is drawn."""
    fw = getattr(args, "fissure_width", "auto")
    fissure_width_rule(fw, args.var)      # refuses a bad value before anything runs
    if str(fw).strip().lower() != "auto":
        if getattr(args, "data", None):
            raise UsageError("--fissure-width applies to --scheme presets; the data file of --data "
                             "already fixes its fissure particles (give --fissure-width to "
                             "'sphfrac fissures' instead)")
        test = getattr(args, "test", "tension")
        if test == "brazilian":
            if not getattr(args, "fissure_list", None):
                raise UsageError("--fissure-width with --test brazilian applies to the cracks of "
                                 "--fissure-list FILE")
        elif test != "tension":
            raise UsageError("--fissure-width applies to --test tension presets and --test "
                             "brazilian --fissure-list, not to --test %s" % test)


def validate_common(args):
    args.nx = default_nx(args.nx, args.dim)
    if args.np < 1:
        raise UsageError("--np must be >= 1, got %d" % args.np)
    if args.dumpevery < 0:
        raise UsageError("--dumpevery must be >= 0, got %d" % args.dumpevery)
    check_fissure_width_args(args)
    apply_hetero_options(args)
    apply_face_options(args)
    for name, _ in args.var:
        if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
            raise UsageError("--var: bad variable name %r" % name)
        if name == "data":
            raise UsageError("--var data is set by sphfrac run (use --data FILE)")
    check_var_names(args.var, getattr(args, "deck", None) or DECK)


def report_no_peak(out, exc):
    """'sphfrac run' of a case without a peak: the message on stderr, exit code EXIT_NO_PEAK."""
    sys.stderr.write("sphfrac run: %s: NO PEAK (status no_peak, exit code %d): the run ended before "
                     "the load passed its peak, so no strength is reported (the warning above says "
                     "why; %s)\n" % (os.path.basename(os.path.abspath(out)), EXIT_NO_PEAK,
                                      os.path.join(out, "summary.json")))
    return EXIT_NO_PEAK
