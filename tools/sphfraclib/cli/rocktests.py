"""The rock tests on the command line: 'sphfrac specimen', the options of 'sphfrac run --test
brazilian|ucs|scb' (and of 'sphfrac sweep --test'), and that run (rocktests.py does the work)."""

import os
import sys

from .. import analysis as an
from .. import presets
from .. import lammps
from .. import runoptions
from ..caseparams import DEFAULTS, TESTS, deck_path
from ..errors import Interrupted, NoPeak, RunError, UsageError
from ..rocktests import (GRIP_DEPTH, LOADINGS, brazilian_loading_vars, build_specimen, check_args,
                         headline, run_case)
from .. import hydrofrac


def add_test_options(p):
    """Options of the rock tests, added to 'sphfrac run' (and 'specimen', 'sweep')."""
    g = p.add_argument_group("rock tests (--test brazilian|ucs|scb)")
    g.add_argument("--diameter", type=float, help="brazilian: disc diameter D [m] (default 0.05)")
    g.add_argument("--flat-angle", type=float, help="brazilian: loading angle 2 alpha of the two flats "
                                                    "[deg] (default 10; 0 = round disc)")
    g.add_argument("--lattice-angle", type=float, metavar="DEG",
                   help="brazilian: rotate the particle lattice by DEG in [0, 90) about the disc "
                        "centre against the loading axis (the outline, flats and fissures stay); "
                        "needs --loading grips (default 0)")
    g.add_argument("--loading", choices=LOADINGS,
                   help="brazilian: platens (default: rigid platens in compression-only contact "
                        "with the outermost particles) or grips (the particles of the two flats, "
                        "within the chord and %g spacings of the flat's plane, driven as rigid "
                        "frictionless grips; works on any lattice orientation)" % GRIP_DEPTH)
    g.add_argument("--width", type=float, help="ucs: specimen width [m] (default 0.6)")
    g.add_argument("--height", type=float, help="ucs: specimen height [m] (default 0.6)")
    g.add_argument("--flaw", type=float, nargs=2, metavar=("LENGTH", "ANGLE"),
                   help="ucs: one flaw of this length [m] and angle [deg from x] at the centre")
    g.add_argument("--fissure-list", metavar="FILE", help="fissures as CSV rows xc,yc,length,angle_deg "
                   "[m, m, m, deg from x] as for 'sphfrac fissures --fissure-list', in specimen "
                   "coordinates (ucs: origin at the lower left corner; brazilian and scb: origin at "
                   "the disc centre)")
    g.add_argument("--radius", type=float, help="scb: radius R [m] (default 0.05)")
    g.add_argument("--notch", type=float, help="scb: notch length a [m] (default 0.5 R); hydrofrac: "
                   "notch half-length A0 [m] (default 0.05)")
    g.add_argument("--span", type=float, help="scb: half support span s [m] (default 0.8 R)")
    g.add_argument("--roller", type=float, help="scb: roller radius [m] (default 0.1 R)")
    g.add_argument("--rho", type=float, default=2600.0, help="density of the specimen [kg/m^3]")
    h = p.add_argument_group("hydraulic fracture (--test hydrofrac; plate side --width, default 0.6 m)")
    h.add_argument("--rate", type=float, help="injection rate Q0 [m^2/s per unit thickness] (default: "
                   "the notch reaches its breakdown volume in %g P-wave transits of the plate)"
                   % hydrofrac.BREAKDOWN_TRANSITS)
    h.add_argument("--fluid-modulus", type=float, help="fluid bulk modulus K_f [Pa] (default 2.2e9)")
    h.add_argument("--storage", type=float, help="storage volume V_s [m^2] (default 2 pi a0^2 K_f/E')")
    h.add_argument("--insitu", type=float, nargs=2, metavar=("SXX", "SYY"),
                   help="in-situ stresses along and normal to the notch [Pa, compression positive] "
                        "(default none)")


def handle_run(args, parser):
    """'sphfrac run --test brazilian|ucs|scb|hydrofrac'."""
    test = args.test
    if test == hydrofrac.TEST:
        return handle_hydrofrac(args, parser)
    for name in ("rate", "fluid_modulus", "storage", "insitu"):
        if getattr(args, name, None) is not None:
            parser.error("--%s applies to --test hydrofrac only" % name.replace("_", "-"))
    try:
        if not args.out:
            raise UsageError("--out DIR is required")
        check_args(test, args)
        if os.path.abspath(args.deck or lammps.DECK) == os.path.abspath(lammps.DECK):
            args.deck = deck_path(test)     # --var names are those of the test's own deck
        runoptions.validate_common(args)
        if args.data:
            raise UsageError("--data applies to --test tension only (the rock tests generate their "
                             "specimen; use --fissure-list for fissures)")
    except UsageError as e:
        parser.error(str(e))
    lammps.install_signal_handlers()
    try:
        s = run_case(test, args, args.out, progress=not args.quiet, command=["sphfrac"] + sys.argv[1:])
    except UsageError as e:
        parser.error(str(e))
    except Interrupted as e:
        sys.stderr.write("sphfrac run: %s\n" % e)
        return lammps.exit_code_of(e)
    except NoPeak as e:
        return runoptions.report_no_peak(args.out, e)
    except (RunError, an.AnalysisError) as e:
        sys.stderr.write("sphfrac run: error: %s\n" % e)
        return 1
    sys.stdout.write("sphfrac run --test %s: %s done in %.1f s: %s; %d tensile / %d shear failures -> %s\n"
                     % (test, os.path.basename(os.path.abspath(args.out)), s["wall_time_s"], headline(s),
                        s["n_tensile"], s["n_shear"], os.path.join(args.out, "summary.json")))
    return 0


def handle_hydrofrac(args, parser):
    """'sphfrac run --test hydrofrac'."""
    try:
        if not args.out:
            raise UsageError("--out DIR is required")
        for name in ("diameter", "flat_angle", "lattice_angle", "loading", "height", "radius", "span",
                     "roller"):
            if getattr(args, name, None) is not None:
                raise UsageError("--%s does not apply to --test hydrofrac" % name.replace("_", "-"))
        if args.nx is None:
            args.nx = hydrofrac.DEFAULTS["nx"]
        hydrofrac.check_args(args)
        args.deck = hydrofrac.deck_path()
        runoptions.validate_common(args)
    except UsageError as e:
        parser.error(str(e))
    lammps.install_signal_handlers()
    try:
        s = hydrofrac.run_case(args, args.out, progress=not args.quiet, command=["sphfrac"] + sys.argv[1:])
    except UsageError as e:
        parser.error(str(e))
    except Interrupted as e:
        sys.stderr.write("sphfrac run: %s\n" % e)
        return lammps.exit_code_of(e)
    except (RunError, an.AnalysisError) as e:
        sys.stderr.write("sphfrac run: error: %s\n" % e)
        return 1
    sys.stdout.write("sphfrac run --test hydrofrac: %s done in %.1f s: %s -> %s\n"
                     % (os.path.basename(os.path.abspath(args.out)), s["wall_time_s"],
                        hydrofrac.headline(s), os.path.join(args.out, "summary.json")))
    return 0


def add_parser(subparsers):
    p = subparsers.add_parser(
        "specimen", prog="sphfrac specimen",
        help="write the specimen of a rock test (disc, prism, notched semi-disc) as a data file",
        description="Write the specimen of --test brazilian|ucs|scb as a LAMMPS data file (+ "
                    "FILE.fissures) for examples/<test>/in.<test>.")
    p.add_argument("--test", choices=TESTS, required=True)
    p.add_argument("--nx", type=int, help="particles across the width / diameter")
    p.add_argument("--scheme", help="ucs: fissure preset (see 'sphfrac fissures --list-presets')")
    p.add_argument("--seed", type=int, default=1, help="fissure generator seed (default 1)")
    p.add_argument("--generator", help="LCG constant set for the fissure generator")
    add_test_options(p)
    p.add_argument("-o", "--output", metavar="FILE", required=True)
    p.set_defaults(handler=handle_specimen, subparser=p)


def handle_specimen(args, parser):
    try:
        check_args(args.test, args)
        if args.scheme:
            if args.scheme not in presets.NAMES:
                raise UsageError("unknown scheme %r (choose from %s)" % (args.scheme, ", ".join(presets.NAMES)))
        info = build_specimen(args.test, args, args.output)
    except UsageError as e:
        parser.error(str(e))
    except OSError as e:
        sys.stderr.write("sphfrac specimen: error: %s\n" % e)
        return 1
    extra = ""
    if args.test == "scb":
        extra = " (deck: -var span %g -var rroll %g)" % (info["span"], info["roller_radius"])
    elif args.test == "brazilian":
        dv = brazilian_loading_vars(args, info)
        if dv:
            extra = " (deck: %s)" % " ".join("-var %s %s" % kv for kv in dv.items())
    sys.stdout.write("sphfrac specimen: wrote %s (+ .fissures): %s, %d particles, dx = %g m, "
                     "%d fissure segments%s\n" % (args.output, info["shape"], info["natoms"], info["dx"],
                                                  info["nfissures"], extra))
    return 0
