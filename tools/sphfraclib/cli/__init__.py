"""Top-level ``sphfrac`` command: argparse with one module per subcommand.

Each module named in SUBCOMMANDS (relative to sphfraclib: ``cli.fissures`` is this package's
fissures.py; every one is a module of this package, which holds the command line and nothing
else) provides

* ``add_parser(subparsers)`` -- create its sub-parser and call
  ``parser.set_defaults(handler=function)``, where ``function(args, parser)``
  returns the process exit code.

To add a subcommand (``run``, ``sweep``, ``analyze``, ``plot``, ...) write the
module and append its name to ``SUBCOMMANDS``.
"""

import argparse
import importlib
import sys

from .. import __version__

#: modules (relative to sphfraclib) that register a subcommand, in --help order
SUBCOMMANDS = ["cli.fissures", "cli.rocktests", "cli.run", "cli.sweep", "cli.toughness", "cli.check"]


def build_parser():
    parser = argparse.ArgumentParser(
        prog="sphfrac",
        description="Helper tools of the LAMMPS package USER-SPHFRAC "
                    "(solid SPH with kappa-kernel rock fracture).")
    parser.add_argument("--version", action="version",
                        version="sphfrac %s" % __version__)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND",
                                       title="subcommands")
    for name in SUBCOMMANDS:
        module = importlib.import_module("." + name, __package__.rpartition(".")[0])
        module.add_parser(subparsers)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help(sys.stderr)
        return 2
    return handler(args, args.subparser)
