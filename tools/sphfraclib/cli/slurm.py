"""The scheduler options of 'sphfrac sweep' (--scheduler, the sbatch options, --status,
--run-task) and their checks; the scheduler itself is sphfraclib.slurm."""

import argparse
import os

from .. import slurm


def add_options(p):
    """The scheduler options of 'sphfrac sweep'."""
    g = p.add_argument_group("scheduler (see doc/tools_cluster.rst)")
    g.add_argument("--scheduler", choices=("local", "slurm"), default="local",
                   help="local: run the cases on this machine (default); slurm: submit one "
                        "job array (one array task per case) with sbatch and return")
    g.add_argument("--partition", metavar="P", help="Slurm partition (sbatch --partition)")
    g.add_argument("--time", metavar="T", help="time limit per case (sbatch --time, e.g. 2:00:00)")
    g.add_argument("--ranks-per-case", type=int, metavar="N",
                   help="MPI ranks of each case's LAMMPS (sbatch --ntasks N; the same as --np)")
    g.add_argument("--sbatch-arg", action="append", default=[], metavar="ARG",
                   help="extra sbatch option written into the script (repeatable; give options "
                        "with '=', e.g. --sbatch-arg=--account=rock --sbatch-arg=--mem=4G)")
    g.add_argument("--dry-run", action="store_true",
                   help="with --scheduler slurm: print the job script, write and submit nothing")
    g.add_argument("--follow", action="store_true",
                   help="with --scheduler slurm: wait until the array's tasks left the queue, "
                        "then report like --status and analyze like a local sweep")
    g.add_argument("--status", metavar="DIR",
                   help="list the cases of the sweep directory DIR (done, failed, cancelled, "
                        "pending or running in Slurm, missing) and exit: 0 all done, "
                        "3 some still queued, 1 otherwise")
    g.add_argument("--run-task", nargs=2, metavar=("SUBMISSION_DIR", "INDEX"),
                   help=argparse.SUPPRESS)     # what an array task runs


def early(args, parser):
    """Called first by 'sphfrac sweep': --status and --run-task run here (their exit code is
    returned); the Slurm options are checked; None means: go on with the sweep."""
    if args.run_task:
        sub, index = args.run_task
        try:
            index = int(index)
        except ValueError:
            parser.error("--run-task: INDEX must be an integer, got %r" % index)
        return slurm.run_task(sub, index)
    if args.status:
        if not os.path.isdir(args.status):
            parser.error("--status: %s is not a directory" % args.status)
        return slurm.print_status(args.status)
    on = args.scheduler == "slurm"
    for opt, val in (("--partition", args.partition), ("--time", args.time),
                     ("--ranks-per-case", args.ranks_per_case), ("--sbatch-arg", args.sbatch_arg),
                     ("--dry-run", args.dry_run), ("--follow", args.follow)):
        if val and not on:
            parser.error("%s goes with --scheduler slurm" % opt)
    if not on:
        return None
    if args.ranks_per_case is not None:
        if args.ranks_per_case < 1:
            parser.error("--ranks-per-case must be >= 1, got %d" % args.ranks_per_case)
        if args.np not in (1, args.ranks_per_case):
            parser.error("--np %d and --ranks-per-case %d differ (they are the same setting: "
                         "give one)" % (args.np, args.ranks_per_case))
        args.np = args.ranks_per_case
    for a in args.sbatch_arg:
        if "\n" in a:
            parser.error("--sbatch-arg: no newlines, got %r" % a)
    return None


def options(args):
    """The slurm.Options of the checked arguments (early() first)."""
    return slurm.Options(partition=args.partition, time=args.time, sbatch_args=list(args.sbatch_arg),
                         ranks=args.np, throttle=args.jobs, dry_run=args.dry_run, follow=args.follow)
