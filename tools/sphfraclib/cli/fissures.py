"""'sphfrac fissures': the command line of the fissure generator (specimen/fissures2d.py for 2D
segments and slabs, specimen/discs3d.py for 3D discs).  The options and their defaults
(specimen.parameters.FISSURE_DEFAULTS) are those of the Python API's make_specimen."""

import signal
import sys

from .. import catch_stop_signals, restore_signals
from .. import presets as presets_mod
from ..errors import GenerationError, UsageError
from ..lcg import DEFAULT_SET, LCG_SETS
from ..specimen import discs3d as dfn3d
from ..specimen.datafile import text_writer, write_atomically
from ..specimen.fissures2d import PROG, _write_png, build, resolve
from ..specimen.parameters import FISSURE_DEFAULTS


def add_parser(subparsers):
    p = subparsers.add_parser(
        "fissures", prog=PROG,
        help="generate a specimen with random pre-existing fissures (LAMMPS data file)",
        description="Generate a square-lattice specimen with random pre-existing fissures "
                    "(paper Sec. 3, with corrected Box-Muller and endpoint equations) and "
                    "write a LAMMPS data file (type 1 intact, type 2 fissure particles, "
                    "Kappa section) plus FILE.fissures and FILE.csv.  Lengths in metres, "
                    "angles in degrees from the x-axis.  --dim 3: a block on a cubic lattice "
                    "with random disc fissures (see the 3D group below and "
                    "--dim 3 --list-presets).",
        epilog="Read the data file in LAMMPS with: atom_style atomic; atom_modify map array; "
               "fix kappa all property/atom i_kappa ghost yes; "
               "read_data FILE fix kappa NULL Kappa")
    g = p.add_argument_group("output")
    g.add_argument("-o", "--output", metavar="FILE",
                   help="LAMMPS data file to write; FILE.fissures and FILE.csv are written next to it")
    g.add_argument("--png", metavar="FILE.png", help="also write a PNG preview (needs matplotlib)")
    g.add_argument("--list-presets", action="store_true", help="print the preset table and exit")
    g.add_argument("--preset", metavar="NAME",
                   help="named scheme: %s (explicit options override)" % ", ".join(presets_mod.NAMES))

    g = p.add_argument_group("random numbers")
    g.add_argument("--generator", metavar="NAME",
                   help="LCG constant set: %s (default %s) or custom"
                        % (", ".join(LCG_SETS), DEFAULT_SET))
    g.add_argument("--lcg-a", type=int, metavar="A", help="custom LCG multiplier, 1 <= a < M")
    g.add_argument("--lcg-c", type=int, metavar="C", help="custom LCG increment, 0 <= c < M (default 0)")
    g.add_argument("--lcg-m", type=int, metavar="M", help="custom LCG modulus M > 1")
    g.add_argument("--seed", type=int, default=1, help="LCG seed x0 (default 1)")
    g.add_argument("--paper-eq11", action="store_true",
                   help="use the paper's single-uniform Eq. 11 instead of Box-Muller "
                        "(NOT a normal distribution; for reproducing the paper only)")

    g = p.add_argument_group("specimen")
    g.add_argument("--width", type=float, help="specimen width W [m] (default 0.6; 3D 0.3)")
    g.add_argument("--height", type=float, help="specimen height H [m] (default 0.6; 3D 0.3)")
    g.add_argument("--nx", type=int, help="particles along x (default 200; 3D 30); dx = W/nx")
    g.add_argument("--dx", type=float, help="lattice spacing [m] instead of --nx (nx = round(W/dx))")
    g.add_argument("--dim", type=int, default=2, choices=(2, 3),
                   help="2 (default) or 3 (a block with disc fissures; see --extrude)")
    g.add_argument("--nz", type=int, help="layers along z for --dim 3 (default T/dx)")
    g.add_argument("--rho", type=float, default=2600.0, help="density [kg/m^3] (default 2600)")
    g.add_argument("--fissure-width", type=float,
                   help="particles within this distance of a fissure are type 2 [m] (default dx/2)")

    g = p.add_argument_group("fissures")
    g.add_argument("--fissure-list", metavar="FILE.csv",
                   help="read the fissures from a CSV file (rows xc,yc,length,angle_deg; header "
                        "and '#' comments allowed; the FILE.csv this tool writes reads back) "
                        "instead of drawing them")
    g.add_argument("--number", type=int, metavar="N", help="number of fissures (default 18)")
    g.add_argument("--density", type=float, metavar="Q",
                   help="fissures per m^2 of the generation domain, N = round(Q*S)")
    g.add_argument("--gen-margin", type=float, default=0.0,
                   help="generation domain extends this far beyond each side [m] (default 0)")
    g.add_argument("--center-dist", choices=("uniform", "normal"), default="uniform",
                   help="centre distribution over the generation domain (default uniform)")
    g.add_argument("--center-sigma", type=float,
                   help="sigma of --center-dist normal [m] (default: domain extent / 6 per axis)")
    g.add_argument("--length-mean", type=float, help="trace length mean [m] (default 0.04)")
    g.add_argument("--length-sigma", type=float, help="trace length sigma [m] (default 0.1*mean)")
    g.add_argument("--length-min", type=float, help="minimum length, > 0 [m] (default 0.5*mean)")
    g.add_argument("--length-max", type=float, help="maximum length [m] (default 1.5*mean)")
    g.add_argument("--angle-dist", choices=("normal", "uniform"), default="normal",
                   help="orientation distribution (default normal)")
    g.add_argument("--angle-mean", type=float, help="angle mean [deg from x-axis] (default 45)")
    g.add_argument("--angle-sigma", type=float, help="angle sigma [deg] (default 5)")
    g.add_argument("--angle-min", type=float, default=0.0, help="--angle-dist uniform lower bound [deg]")
    g.add_argument("--angle-max", type=float, default=180.0, help="--angle-dist uniform upper bound [deg]")
    g.add_argument("--min-dist", type=float, default=0.0,
                   help="minimum segment-segment distance between fissures [m] (default 0)")
    g.add_argument("--edge-dist", type=float, default=0.0,
                   help="minimum distance of a fissure from the specimen edge [m] (default 0)")
    g.add_argument("--max-tries", type=int, default=10000,
                   help="attempts per fissure / per bounded sample (default 10000)")
    g.add_argument("--max-total-tries", type=int,
                   help="attempts for all fissures together before giving up (default 1000000; "
                        "3D discs: redraws after a --min-dist/--edge-dist rejection, default %d)"
                        % dfn3d.MAX_TOTAL_TRIES_3D)
    g.add_argument("--max-atoms", type=int, default=20000000,
                   help="refuse lattices with more particles than this (default 2e7)")
    add_disc_arguments(p)
    p.set_defaults(handler=handle, subparser=p, **FISSURE_DEFAULTS)
    return p


def add_disc_arguments(p):
    """The --dim 3 disc options of 'sphfrac fissures' (a group of its parser)."""
    g = p.add_argument_group(
        "3D disc fissures (--dim 3; y is the load axis, dip is measured from +y)")
    g.add_argument("--extrude", action="store_true",
                   help="--dim 3 with the 2D segments extruded through --nz layers (a slab) "
                        "instead of discs")
    g.add_argument("--thickness", type=float,
                   help="block thickness T along z [m] (default 0.3; the default block is a "
                        "0.3 m cube); or give --nz")
    g.add_argument("--diameter-dist", choices=("normal", "lognormal", "powerlaw"),
                   help="disc diameter distribution (default normal, bounded like the 2D "
                        "lengths)")
    g.add_argument("--diameter-mean", type=float,
                   help="diameter mean [m] (default 0.04; normal/lognormal)")
    g.add_argument("--diameter-sigma", type=float,
                   help="diameter standard deviation [m] (default 0.1*mean; normal/lognormal)")
    g.add_argument("--diameter-min", type=float, help="smallest diameter, > 0 [m] (default 0.5*mean)")
    g.add_argument("--diameter-max", type=float, help="largest diameter [m] (default 1.5*mean)")
    g.add_argument("--powerlaw-exponent", type=float,
                   help="exponent a of the truncated power law, density ~ D^-a on "
                        "[D_min, D_max] (default 3)")
    g.add_argument("--orientation", choices=("fisher", "uniform", "fixed"),
                   help="pole distribution: Fisher about the mean pole (default), uniform on "
                        "the sphere, or every disc with the mean pole")
    g.add_argument("--pole-dip", type=float,
                   help="mean pole: angle of the disc normal from the load axis y [deg] "
                        "(default 45)")
    g.add_argument("--pole-dipdir", type=float,
                   help="mean pole: azimuth of the normal in the x-z plane, from +x towards +z "
                        "[deg] (default 0)")
    g.add_argument("--kappa-f", type=float,
                   help="Fisher concentration kappa_F > 0 (default 131.3: 5 deg spread)")
    g.add_argument("--p32", type=float,
                   help="area intensity: disc area per m^3 of the generation domain [1/m] "
                        "(instead of --number/--density)")


class _Signalled(Exception):
    """SIGTERM/SIGHUP arrived while writing: unwind so that temporaries are removed."""


def _exit_on_signals():
    def handler(signum, _frame):
        raise _Signalled(signal.Signals(signum).name)
    return catch_stop_signals(handler)


def handle(args, parser):
    if args.list_presets:
        sys.stdout.write(dfn3d.format_table3d() if args.dim == 3 and not args.extrude
                         else presets_mod.format_table())
        return 0
    try:
        if not args.output:
            raise UsageError("-o FILE is required (or --list-presets)")
        cfg = resolve(args)
    except UsageError as e:
        parser.error(str(e))        # prints usage + 'sphfrac fissures: error: ...', exit 2
    for w in cfg["warnings"]:
        sys.stderr.write("%s: warning: %s\n" % (PROG, w))
    if cfg["paper_eq11"]:
        sys.stderr.write("%s: warning: --paper-eq11 uses one uniform in both Box-Muller factors "
                         "(paper Eq. 11); the result is NOT a normal distribution "
                         "(it never goes below about -1.21)\n" % PROG)
    cfg["progress"] = sys.stderr
    old_handlers = _exit_on_signals()
    try:
        result, texts = build(cfg)
        outputs = [(args.output + suffix, text_writer(text)) for suffix, text in texts.items()]
        if args.png:
            png = dfn3d.write_png if cfg.get("discs3d") else _write_png
            outputs.append((args.png, lambda p: png(p, cfg, result)))
        write_atomically(outputs)
    except GenerationError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return 1
    except (KeyboardInterrupt, _Signalled) as e:
        # write_atomically has removed its temporary files on the way out
        sys.stderr.write("%s: interrupted (%s); no output written\n" % (PROG, e or "SIGINT"))
        return 143 if str(e) == "SIGTERM" else 130
    finally:
        restore_signals(old_handlers)
    for w in result.get("warnings") or []:
        sys.stderr.write("%s: warning: %s\n" % (PROG, w))
    sys.stdout.write("%s: wrote %s (+ .fissures, .csv%s): %d atoms, %d fissure particles "
                     "(type 2), %d fissures, %d dropped outside the specimen\n"
                     % (PROG, args.output, ", " + args.png if args.png else "", result["natoms"],
                        result["nfissure_particles"], result["nfissures"], result["dropped"]))
    return 0
