"""``sphfrac sweep`` (schemes x seeds) and ``sphfrac analyze`` (re-build its tables and figures).

Each case runs in DIR/<scheme>_s<seed>_nx<nx>/ through :func:`run.run_case`
(the code of ``sphfrac run``); a case whose summary.json exists is skipped, so
an interrupted sweep is resumed by running the same command again.  Up to
--jobs cases run side by side.  ``analyze`` (also called at the end of a sweep)
writes DIR/summary.csv, DIR/summary.md and the figures::

    fig_curves_{A,B,C}.png     stress-strain curves per family, intact as reference
    fig_trend_length.png       E and peak strength vs fissure length  (N 18, 45 deg)
    fig_trend_angle.png        ... vs fissure angle                   (N 18, 0.04 m)
    fig_trend_number.png       ... vs number of fissures               (0.04 m, 45 deg; intact = 0)
    fig_patterns_{A,B,C}.png   damage patterns of the first seed of each scheme at the load stages
"""

import concurrent.futures
import csv
import datetime
import math
import os
import sys
import threading
import time

from . import analysis as an
from . import casesettings
from . import presets as presets_mod
from . import rocktests
from . import run as runmod
from . import slurm
from .errors import SettingsConflict  # noqa: F401

FAMILIES = ("A", "B", "C")
DEFAULT_SCHEMES = ["intact"] + [n for n in presets_mod.NAMES if n != "intact"]

#: trend name -> (varied preset key, axis label, preset values the other two keys must have)
TRENDS = {
    "length": ("length_mean", "mean fissure length [m]", {"number": 18, "angle_mean": 45.0}, "A"),
    "angle": ("angle_mean", "mean fissure angle [deg]", {"number": 18, "length_mean": 0.04}, "B"),
    "number": ("number", "number of fissures N", {"length_mean": 0.04, "angle_mean": 45.0}, "C"),
}

CSV_FIELDS = ["scheme", "seed", "nx", "np", "E_GPa", "peak_MPa", "strain_at_peak",
              "E_fit_npoints", "n_tensile", "n_shear", "n_fissure_particles", "nfissures",
              "final_strain", "wall_time_s", "case"]


# ---------------------------------------------------------------- helpers

def parse_list(text, what):
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise runmod.UsageError("%s: empty list" % what)
    return items


def parse_seeds(args):
    if args.seeds is not None and args.nseeds is not None:
        raise runmod.UsageError("give either --seeds or --nseeds, not both")
    if args.seeds is not None:
        try:
            seeds = [int(s) for s in parse_list(args.seeds, "--seeds")]
        except ValueError:
            raise runmod.UsageError("--seeds must be a comma-separated list of integers, got %r"
                                    % args.seeds) from None
    else:
        n = 5 if args.nseeds is None else args.nseeds
        if n < 1:
            raise runmod.UsageError("--nseeds must be >= 1, got %d" % n)
        seeds = list(range(1, n + 1))
    if len(set(seeds)) != len(seeds):
        raise runmod.UsageError("--seeds has duplicates: %s" % args.seeds)
    return seeds


def case_status(d):
    """'ok', 'failed', 'interrupted', ... of a case directory; None without a readable summary.json."""
    path = os.path.join(d, "summary.json")
    if not os.path.isfile(path):
        return None
    try:
        return runmod.read_json(path).get("status", "ok")
    except (OSError, ValueError):
        return "unreadable"


def find_cases(root):
    """Case directories (sub-directories of root with a summary.json of status 'ok'), sorted by
    name; failed (no load carried) and interrupted cases are left out."""
    out = []
    try:
        names = sorted(os.listdir(root))
    except OSError as e:
        raise an.AnalysisError("cannot list %s: %s" % (root, e.strerror or e)) from None
    for n in names:
        d = os.path.join(root, n)
        if case_status(d) == "ok":
            out.append(d)
    return out


def report_no_peak_cases(root, stream):
    """Say which case directories of root analyze leaves out because their load did not pass
    its peak (status no_peak: no strength); returns their names."""
    try:
        names = sorted(n for n in os.listdir(root) if case_status(os.path.join(root, n)) == "no_peak")
    except OSError:
        return []
    if names:
        stream.write("sphfrac analyze: left out %d case(s) without a peak (status no_peak: the hard "
                     "stop ended the run before the load passed its peak, so they have no strength): "
                     "%s\n" % (len(names), ", ".join(names)))
    return names


def _order_key(scheme):
    return (presets_mod.NAMES.index(scheme) if scheme in presets_mod.NAMES else len(presets_mod.NAMES),
            str(scheme))


def load_case(d):
    """(row for summary.csv, curve dict, analysis result, summary.json dict) of one case;
    E, peak and strain at peak are recomputed from stress_strain.csv."""
    summ = runmod.read_json(os.path.join(d, "summary.json"))
    ss = None
    res = None
    csv_path = os.path.join(d, "stress_strain.csv")
    if os.path.isfile(csv_path):
        ss = an.read_stress_strain(csv_path)
        res = an.analyze_curve(ss)
    src = res if res is not None else summ

    def g(key):
        v = src.get(key)
        return float("nan") if v is None else v
    E_Pa = g("E_Pa")
    row = {
        "scheme": summ.get("scheme") or os.path.basename(d),
        "seed": summ.get("seed"),
        "nx": summ.get("nx"),
        "np": summ.get("np"),
        "E_GPa": E_Pa * 1e-9,
        "peak_MPa": g("peak_stress_Pa") * 1e-6,
        "strain_at_peak": g("strain_at_peak"),
        "E_fit_npoints": (src.get("E_fit_range") or {}).get("npoints"),
        "n_tensile": src.get("n_tensile", summ.get("n_tensile")),
        "n_shear": src.get("n_shear", summ.get("n_shear")),
        "n_fissure_particles": summ.get("n_fissure_particles", src.get("n_fissure")),
        "nfissures": (summ.get("specimen") or {}).get("nfissures"),
        "final_strain": g("final_strain"),
        "wall_time_s": summ.get("wall_time_s"),
        "case": os.path.basename(d),
    }
    return row, ss, res, summ


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not math.isfinite(v) else "%.6g" % v
    return str(v)


# ---------------------------------------------------------------- analyze

def analyze(root, out_stream=None, figures=True):
    """Re-build DIR/summary.csv, DIR/summary.md and the figures.  Returns (rows, table)."""
    out_stream = out_stream or sys.stdout
    cases = find_cases(root)
    report_no_peak_cases(root, out_stream)
    if not cases:
        raise an.AnalysisError("no case directories with summary.json in %s" % root)
    check_settings(root, cases, out_stream)
    loaded = []
    for d in cases:
        try:
            loaded.append(load_case(d))
        except (an.AnalysisError, ValueError, OSError) as e:
            sys.stderr.write("sphfrac analyze: warning: skipping %s: %s\n" % (d, e))
    if not loaded:
        raise an.AnalysisError("no usable case in %s" % root)
    loaded.sort(key=lambda t: (_order_key(t[0]["scheme"]), t[0]["nx"] or 0, t[0]["seed"] or 0))
    nxs = sorted({t[0]["nx"] for t in loaded if t[0]["nx"] is not None})
    if len(nxs) > 1:        # several resolutions in one directory: keep them apart
        for t in loaded:
            t[0]["scheme"] = "%s@nx%s" % (t[0]["scheme"], t[0]["nx"])
    rows = [t[0] for t in loaded]

    with open(os.path.join(root, "summary.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_FIELDS)
        for r in rows:
            w.writerow([_cell(r[k]) for k in CSV_FIELDS])

    order = []
    for r in rows:
        if r["scheme"] not in order:
            order.append(r["scheme"])
    table = an.scheme_table(rows, order)
    dims = {(t[3] or {}).get("dim") or 2 for t in loaded}
    if len(dims) > 1:
        raise an.AnalysisError("%s mixes 2D and 3D cases; analyze them in separate directories"
                               % root)
    dim3 = dims == {3}
    write_markdown(root, rows, table, dim3)
    if figures:
        if dim3:
            from . import plot3d
            plot3d.write_sweep_figures3d(root, loaded)
        else:
            write_figures(root, loaded)
    out_stream.write("sphfrac analyze: %d cases, %d schemes -> %s, %s and figures\n"
                     % (len(rows), len(table), os.path.join(root, "summary.csv"),
                        os.path.join(root, "summary.md")))
    return rows, table


def write_markdown(root, rows, table, dim3=False):
    meta = {}
    mp = os.path.join(root, "sweep.json")
    if os.path.isfile(mp):
        try:
            meta = runmod.read_json(mp)
        except (OSError, ValueError):
            meta = {}
    mach = meta.get("machine") or runmod.machine_info()
    case_wall = sum(r["wall_time_s"] or 0.0 for r in rows)
    L = ["# USER-SPHFRAC tension sweep%s: %s" % (" (3D, disc fissures)" if dim3 else "",
                                                os.path.basename(os.path.abspath(root))), ""]
    descriptions = runmod.scheme_descriptions(3 if dim3 else 2)
    L.append("- command (paths relative to this directory): `%s`"
             % (" ".join(meta["command"]) if meta.get("command") else "sphfrac analyze ."))
    L.append("- machine: %s, nproc %s, CPU %s" % (mach.get("hostname", "?"), mach.get("nproc"),
                                                 mach.get("cpu_model")))
    if meta.get("elapsed_s") is not None:
        total = meta["elapsed_s"] + (meta.get("previous_elapsed_s") or 0.0)
        L.append("- total wall time: %.1f s (sweep, all calls, jobs %s, np %s); sum over the "
                 "cases %.1f s" % (total, meta.get("jobs"), meta.get("np"), case_wall))
    else:
        L.append("- total wall time: sum over the cases %.1f s" % case_wall)
    L.append("- %d cases; nx %s; written %s" % (len(rows), ", ".join(sorted({str(r["nx"]) for r in rows})),
                                               datetime.datetime.now().isoformat(timespec="seconds")))
    L.append("- E: least-squares slope of the pre-peak curve between 20 % and 60 % of the peak "
             "stress; mean ± sample standard deviation over the seeds")
    L.append("")
    L.append("| scheme | description | n | seeds | E [GPa] | peak strength [MPa] | strain at peak [1e-6] |")
    L.append("|---|---|---|---|---|---|---|")
    for t in table:
        base = t["scheme"].split("@")[0]
        L.append("| %s | %s | %d | %s | %s | %s | %s |" % (
            t["scheme"], descriptions.get(base, ""), t["n"],
            ",".join(str(s) for s in t["seeds"]),
            an.fmt_pm(*t["E_GPa"], digits=4), an.fmt_pm(*t["peak_MPa"], digits=4),
            an.fmt_pm(t["strain_at_peak"][0] * 1e6, t["strain_at_peak"][1] * 1e6, digits=4)))
    L.append("")
    with open(os.path.join(root, "summary.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")


def write_figures(root, loaded):
    from . import plotting
    plotting.sweep_figures(root, loaded, presets_mod.NAMES, presets_mod.PRESETS, presets_mod.DESCRIPTIONS,
                           TRENDS, plotting.patterns_grid_png)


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
    runmod.add_test_argument(p)
    runmod.add_common_run_options(p)
    rocktests.add_test_options(p)
    slurm.add_options(p)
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
    runmod.add_test_argument(q)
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
    """The settings of one case (scheme s, seed, directory d) for run.run_case: a local
    sweep's thread and a Slurm array task (slurm.py) run the same dict."""
    return {"out": d, "scheme": s, "seed": seed, "nx": args.nx, "np": args.np,
            "lmp": args.lmp, "mpirun": args.mpirun, "deck": args.deck,
            "generator": args.generator, "dumpevery": args.dumpevery, "vars": args.var,
            "command": command, "dim": args.dim, "fissure_width": args.fissure_width}


def handle(args, parser):
    done = slurm.early(args, parser)     # --status, --run-task; the --scheduler options
    if done is not None:
        return done
    try:
        if not args.out:
            raise runmod.UsageError("--out DIR is required")
        schemes = [runmod.check_scheme(s) for s in parse_list(args.schemes, "--schemes")]
        seeds = parse_seeds(args)
        if args.test != "tension":
            runmod.check_fissure_width_args(args)     # rock tests do not take it
            os.makedirs(args.out, exist_ok=True)
            runmod.install_signal_handlers()
            dir_lock = lock_out(args)
            if not hasattr(dir_lock, "fileno"):
                return dir_lock
            try:
                return rocktests.sweep(args, schemes, seeds)
            except SettingsConflict as e:
                sys.stderr.write("sphfrac sweep: error: %s\n" % e)
                return 2
        runmod.validate_common(args)
        runmod.check_nx(args.nx, args.dim)
        jobs = args.jobs if args.jobs is not None else max(1, (os.cpu_count() or 1) // args.np)
        if jobs < 1:
            raise runmod.UsageError("--jobs must be >= 1, got %d" % jobs)
    except (runmod.UsageError, rocktests.UsageError) as e:
        parser.error(str(e))
    try:
        runmod.find_lmp(args.lmp)
        runmod.mpi_prefix(args.np, args.mpirun)
        os.makedirs(args.out, exist_ok=True)
    except runmod.RunError as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 1
    except OSError as e:
        sys.stderr.write("sphfrac sweep: error: cannot create %s: %s\n" % (args.out, e))
        return 1

    dir_lock = lock_out(args)
    if not hasattr(dir_lock, "fileno"):
        return dir_lock
    command = ["sphfrac"] + sys.argv[1:]
    cases = []
    for s in schemes:
        # the intact plate does not depend on the seed: one run (the first seed) is enough
        for seed in (seeds[:1] if s == "intact" and not args.intact_all_seeds else seeds):
            d = os.path.join(args.out, runmod.case_name(s, seed, args.nx))
            cases.append((d, tension_case_settings(args, s, seed, d), (s, seed, d)))
    try:
        todo, skipped = split_done(cases, args.out, args.rerun_changed)
    except SettingsConflict as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 2
    meta_path = os.path.join(args.out, "sweep.json")
    prev = {}
    if os.path.isfile(meta_path):
        try:
            prev = runmod.read_json(meta_path)
        except (OSError, ValueError):
            prev = {}
    meta = {"command": runmod.portable_argv(command, args.out), "schemes": schemes, "seeds": seeds,
            "nx": args.nx, "dim": args.dim, "np": args.np, "jobs": jobs, "vars": args.var,
            "fissure_width": runmod.fissure_width_rule(args.fissure_width, args.var)[1],
            "lmp": runmod.rel_path(args.lmp, args.out, keep_bare=True), "machine": runmod.machine_info(),
            "started": datetime.datetime.now().isoformat(timespec="seconds"),
            "previous_elapsed_s": (prev.get("elapsed_s") or 0.0) + (prev.get("previous_elapsed_s") or 0.0)}
    if args.scheduler == "slurm":
        return slurm.submit(args, todo, skipped, meta, meta_path,
                            lambda s, seed, d: case_config(args, s, seed, d, command))
    runmod.write_json(meta_path, meta)
    sys.stderr.write("sphfrac sweep: %d cases (%d schemes x %d seeds, nx %d), %d done already, "
                     "%d to run, %d at a time x %d MPI rank(s)\n"
                     % (len(todo) + len(skipped), len(schemes), len(seeds), args.nx,
                        len(skipped), len(todo), jobs, args.np))
    t0 = time.time()
    lock = threading.Lock()
    failed = []
    ndone = [0]

    def one(item):
        s, seed, d = item
        cfg = case_config(args, s, seed, d, command)
        try:
            summ = runmod.run_case(cfg, progress=False)
            msg = ("%s: %.1f s, E %.3f GPa, peak %.4f MPa"
                   % (os.path.basename(d), summ["wall_time_s"],
                      (summ["E_GPa"] if summ["E_GPa"] is not None else float("nan")),
                      summ["peak_stress_MPa"]))
        except runmod.Interrupted as e:
            msg = "%s: INTERRUPTED: %s" % (os.path.basename(d), e)
        except (runmod.RunError, runmod.UsageError, an.AnalysisError) as e:
            msg = "%s: FAILED: %s" % (os.path.basename(d), e)
            with lock:
                failed.append((d, str(e)))
        with lock:
            ndone[0] += 1
            el = time.time() - t0
            left = len(todo) - ndone[0]
            eta = runmod.fmt_seconds(el / ndone[0] * left) if left else "0s"
            sys.stderr.write("[%d/%d] %s  (elapsed %s, ETA %s)\n"
                             % (ndone[0], len(todo), msg, runmod.fmt_seconds(el), eta))
            sys.stderr.flush()

    runmod.install_signal_handlers()
    ex = concurrent.futures.ThreadPoolExecutor(max_workers=jobs)
    futures = []
    try:
        futures = [ex.submit(one, item) for item in todo]
        for f in futures:
            f.result()
    except (KeyboardInterrupt, runmod.Terminated):
        # stop every running LAMMPS (its process group), mark those cases interrupted
        runmod.interrupted_flag.set()
        for f in futures:
            f.cancel()
        runmod.stop_all_children()
        ex.shutdown(wait=True)
        sys.stderr.write("sphfrac sweep: interrupted (%s); running cases stopped and marked interrupted; "
                         "run the same command again to resume\n" % runmod.interrupt_name[0])
        return runmod.exit_code_of(None)
    ex.shutdown(wait=True)
    meta["elapsed_s"] = time.time() - t0
    meta["finished"] = datetime.datetime.now().isoformat(timespec="seconds")
    meta["failed"] = [d for d, _ in failed]
    runmod.write_json(meta_path, meta)
    try:
        analyze(args.out, figures=not args.no_figures)
    except an.AnalysisError as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 1
    if failed:
        sys.stderr.write("sphfrac sweep: %d case(s) failed:\n" % len(failed))
        for d, e in failed:
            sys.stderr.write("  %s: %s\n" % (d, e.splitlines()[0]))
        return 1
    sys.stderr.write("sphfrac sweep: done in %s\n" % runmod.fmt_seconds(meta["elapsed_s"]))
    return 0


# ---------------------------------------------------------------- settings of the cases, lock of DIR


def tension_case_settings(args, scheme, seed, d):
    """The settings record (casesettings) that case directory d of this tension sweep gets."""
    cfg = {"scheme": scheme, "seed": seed, "nx": args.nx, "np": args.np, "lmp": args.lmp,
           "deck": args.deck, "generator": args.generator, "vars": args.var, "dim": args.dim,
           "fissure_width": args.fissure_width}
    return casesettings.tension_settings(cfg, d)


def split_done(cases, out, rerun_changed=False):
    """cases: [(case directory, its settings for this sweep, item)].  Returns (items to run, case
    directories done already): a case is done when its summary.json has status ok and the same
    settings; new, failed and interrupted cases run.  A finished case with other settings, or a
    finished case of another sweep in `out` whose settings differ in more than scheme, seed and nx
    (analyze could not put both in one table), raises SettingsConflict -- unless rerun_changed,
    which runs the cases of this sweep again (the other cases still conflict)."""
    todo, skipped, conflicts = [], [], []
    for d, want, item in cases:
        if case_status(d) != "ok":
            todo.append(item)
            continue
        diffs = casesettings.differences(casesettings.recorded(d), want)
        if not diffs:
            skipped.append(d)
        elif rerun_changed:
            todo.append(item)
        else:
            conflicts.append((d, diffs))
    if conflicts:
        raise SettingsConflict(casesettings.conflicts_message(conflicts, out))
    if cases:
        mine = {os.path.abspath(d) for d, _w, _i in cases}
        want = cases[0][1]
        common = {k: v for k, v in want.items() if k not in casesettings.CASE_KEYS}
        others = []
        for d in find_cases(out):
            if os.path.abspath(d) in mine:
                continue
            rec = casesettings.recorded(d)
            if rec is not None and rec.get("test") != want.get("test"):
                continue        # a case of another test: tables of its own (analyze --test)
            diffs = casesettings.differences(rec, common, skip=casesettings.CASE_KEYS)
            if diffs:
                others.append((d, diffs))
        if others:
            raise SettingsConflict(
                "%s holds %d finished case(s) of another sweep with other settings, which "
                "analyze cannot put in one table with this sweep's cases; first: %s: %s; use "
                "another --out for these settings" % (out, len(others), os.path.basename(others[0][0]),
                                                      "; ".join(others[0][1][:6])))
    return todo, skipped


def check_settings(root, cases, stream):
    """analyze: refuse cases of different settings (other than scheme, seed, nx); warn about
    cases without a settings record."""
    try:
        missing = casesettings.check_consistent(cases)
    except ValueError as e:
        raise an.AnalysisError("%s: %s" % (root, e)) from None
    if missing:
        sys.stderr.write("sphfrac analyze: warning: %d case(s) have no settings record (written by an "
                         "older sphfrac), so it cannot be checked that they were run with the "
                         "settings of the others: %s\n"
                         % (len(missing), ", ".join(os.path.basename(d) for d in missing[:6])
                            + (", ..." if len(missing) > 6 else "")))


def lock_out(args):
    """Take the lock of the sweep directory args.out; returns the open lock file (held until the
    process ends) or, when another process holds it, an exit code after the message."""
    try:
        return casesettings.lock_directory(args.out, ["sphfrac"] + sys.argv[1:],
                                           wait=getattr(args, "wait", False), stream=sys.stderr)
    except casesettings.LockError as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 1
