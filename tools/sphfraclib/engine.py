"""The run/sweep engine that every load case shares: the case directories of a sweep and their
status, which cases are done (same settings) and which run, the settings check before a table,
the lock of a sweep directory, the pool that runs the cases, the whole sweep (run_sweep: resume,
sweep.json, a scheduler or the local pool, the tables), the table cells, and the tension sweep's
tables and figures (summary.csv, summary.md).

Used by the cases (cases.py: tension, brazilian, ucs, scb), slurm and the sweep command; it
imports none of them: what runs a case and what tabulates a directory are given as functions.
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
from . import lammps
from . import presets as presets_mod
from .caseparams import scheme_descriptions
from .errors import AnalysisError, Interrupted, RunError, SettingsConflict, UsageError

FAMILIES = ("A", "B", "C")

#: trend name -> (varied preset key, axis label, preset values the other two keys must have)
TRENDS = {
    "length": ("length_mean", "mean fissure length [m]", {"number": 18, "angle_mean": 45.0}, "A"),
    "angle": ("angle_mean", "mean fissure angle [deg]", {"number": 18, "length_mean": 0.04}, "B"),
    "number": ("number", "number of fissures N", {"length_mean": 0.04, "angle_mean": 45.0}, "C"),
}

CSV_FIELDS = ["scheme", "seed", "nx", "np", "E_GPa", "peak_MPa", "strain_at_peak",
              "E_fit_npoints", "n_tensile", "n_shear", "n_fissure_particles", "nfissures",
              "final_strain", "wall_time_s", "case"]


def case_status(d):
    """'ok', 'failed', 'interrupted', ... of a case directory; None without a readable summary.json."""
    path = os.path.join(d, "summary.json")
    if not os.path.isfile(path):
        return None
    try:
        return lammps.read_json(path).get("status", "ok")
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
    summ = lammps.read_json(os.path.join(d, "summary.json"))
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


def cell(v):
    """A value as a CSV / markdown table cell: '' for None and non-finite numbers."""
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not math.isfinite(v) else "%.6g" % v
    return str(v)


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
            w.writerow([cell(r[k]) for k in CSV_FIELDS])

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
            meta = lammps.read_json(mp)
        except (OSError, ValueError):
            meta = {}
    mach = meta.get("machine") or lammps.machine_info()
    case_wall = sum(r["wall_time_s"] or 0.0 for r in rows)
    L = ["# USER-SPHFRAC tension sweep%s: %s" % (" (3D, disc fissures)" if dim3 else "",
                                                os.path.basename(os.path.abspath(root))), ""]
    descriptions = scheme_descriptions(3 if dim3 else 2)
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


def run_cases(todo, run_one, label, jobs, stream=None):
    """Run run_one(item) for every item of todo, `jobs` at a time (threads; each case runs its
    LAMMPS as a child process of its own), with one line per finished case on stream (default
    stderr): '[k/n] MESSAGE  (elapsed T, ETA T)'.  run_one returns the message of a finished case;
    a case that raises RunError, UsageError or AnalysisError is FAILED, Interrupted INTERRUPTED
    (label(item) names it).  Returns (failed [(item, error text)], interrupted): on Ctrl-C or a
    stop signal (lammps.Terminated) every running LAMMPS is stopped, the queued cases are dropped
    and interrupted is True."""
    stream = stream or sys.stderr
    t0 = time.time()
    lock = threading.Lock()
    failed = []
    ndone = [0]

    def one(item):
        try:
            msg = run_one(item)
        except Interrupted as e:
            msg = "%s: INTERRUPTED: %s" % (label(item), e)
        except (RunError, UsageError, AnalysisError) as e:
            msg = "%s: FAILED: %s" % (label(item), e)
            with lock:
                failed.append((item, str(e)))
        with lock:
            ndone[0] += 1
            el = time.time() - t0
            left = len(todo) - ndone[0]
            eta = lammps.fmt_seconds(el / ndone[0] * left) if left else "0s"
            stream.write("[%d/%d] %s  (elapsed %s, ETA %s)\n"
                         % (ndone[0], len(todo), msg, lammps.fmt_seconds(el), eta))
            stream.flush()

    ex = concurrent.futures.ThreadPoolExecutor(max_workers=jobs)
    futures = []
    try:
        futures = [ex.submit(one, item) for item in todo]
        for f in futures:
            f.result()
    except (KeyboardInterrupt, lammps.Terminated):
        # stop every running LAMMPS (its process group), mark those cases interrupted
        lammps.interrupted_flag.set()
        for f in futures:
            f.cancel()
        lammps.stop_all_children()
        ex.shutdown(wait=True)
        return failed, True
    ex.shutdown(wait=True)
    return failed, False


def run_sweep(out, cases, run_one, label, tabulate, jobs, meta, rerun_changed=False, submit=None,
              describe="", np=1, stream=None):
    """One sweep into the directory out (its lock held by the caller).

    cases: [(case directory, its settings record, its config)]; a case done already with the same
    settings is skipped (split_done: a changed one is refused unless rerun_changed).  meta is
    sweep.json's dict (command, the case list, ...); the time of earlier calls is kept in it.
    submit(todo configs, skipped directories, meta, sweep.json path): a scheduler takes the cases
    left and returns the exit code; without it they run here, `jobs` at a time, each by
    run_one(config) (returns its line; RunError: failed), and tabulate() writes the tables
    (AnalysisError: exit 1).  describe: what the sweep is, for its first line; np: MPI ranks
    per case.  Returns the exit code: 0 all ok, 1 failed cases or no table, 2 a settings
    conflict, the signal's code when interrupted."""
    stream = stream or sys.stderr
    try:
        todo, skipped = split_done(cases, out, rerun_changed)
    except SettingsConflict as e:
        stream.write("sphfrac sweep: error: %s\n" % e)
        return 2
    meta_path = os.path.join(out, "sweep.json")
    prev = {}
    if os.path.isfile(meta_path):
        try:
            prev = lammps.read_json(meta_path)
        except (OSError, ValueError):
            prev = {}
    meta = dict(meta)
    meta.setdefault("started", datetime.datetime.now().isoformat(timespec="seconds"))
    meta["previous_elapsed_s"] = (prev.get("elapsed_s") or 0.0) + (prev.get("previous_elapsed_s") or 0.0)
    if submit is not None:
        return submit(todo, skipped, meta, meta_path)
    lammps.write_json(meta_path, meta)
    stream.write("sphfrac sweep: %d cases%s, %d done already, %d to run, %d at a time x %d MPI rank(s)\n"
                 % (len(todo) + len(skipped), describe and " (%s)" % describe, len(skipped), len(todo),
                    jobs, np))
    t0 = time.time()
    lammps.install_signal_handlers()
    failed, interrupted = run_cases(todo, run_one, label, jobs, stream)
    if interrupted:
        stream.write("sphfrac sweep: interrupted (%s); running cases stopped and marked interrupted; "
                     "run the same command again to resume\n" % lammps.interrupt_name[0])
        return lammps.exit_code_of(None)
    meta["elapsed_s"] = time.time() - t0
    meta["finished"] = datetime.datetime.now().isoformat(timespec="seconds")
    meta["failed"] = [cfg["out"] for cfg, _ in failed]
    lammps.write_json(meta_path, meta)
    try:
        tabulate()
    except AnalysisError as e:
        stream.write("sphfrac sweep: error: %s\n" % e)
        return 1
    if failed:
        stream.write("sphfrac sweep: %d case(s) failed:\n" % len(failed))
        for cfg, e in failed:
            stream.write("  %s: %s\n" % (cfg["out"], e.splitlines()[0]))
        return 1
    stream.write("sphfrac sweep: done in %s\n" % lammps.fmt_seconds(meta["elapsed_s"]))
    return 0
