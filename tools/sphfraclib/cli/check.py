"""'sphfrac check': the check of a specimen data file (check.py) on the command line."""

import sys

from ..check import PROG, CheckError, check_data, format_problems


def add_parser(subparsers):
    p = subparsers.add_parser(
        "check", prog=PROG, help="check a specimen data file (atoms, masses, Kappa section, fissures)",
        description="Check a LAMMPS data file of a specimen (from 'sphfrac fissures' or elsewhere) "
                    "before LAMMPS reads it: header counts and box, masses, the Atoms section, the "
                    "Kappa section (one line per atom, values 0 or 1) and FILE.fissures if present. "
                    "Exit code 0 if the file is fine, 1 with the list of problems otherwise.")
    p.add_argument("file", metavar="FILE", help="LAMMPS data file")
    p.set_defaults(handler=handle, subparser=p)
    return p


def handle(args, parser):
    try:
        info, problems = check_data(args.file)
    except CheckError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return 1
    if problems:
        sys.stderr.write("%s: %s has %d problem(s):\n%s\n" % (PROG, args.file, len(problems),
                                                             format_problems(problems)))
        return 1
    sys.stdout.write("%s: %s is fine: %d atoms, %d types, kappa 1: %d, kappa 0: %d, %s\n"
                     % (PROG, args.file, info["natoms"], info["ntypes"], info["nkappa1"], info["nkappa0"],
                        "%d fissure %s in %s" % (info["nsegments"], info.get("fissure_kind", "segments"),
                                                  info["fissure_file"])
                        if info["fissure_file"] else "no fissure file"))
    return 0
