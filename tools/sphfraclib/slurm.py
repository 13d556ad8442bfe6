"""``sphfrac sweep --scheduler slurm``: a sweep as one Slurm job array, and ``sweep --status``.

A submission writes DIR/slurm/NNN/ (NNN = 001, 002, ... one per submission)::

    sweep.sbatch     the job-array script (``--dry-run`` prints it instead of submitting)
    tasks.json       array index -> the case's config (the dict a local sweep runs with
                     cases.run_config), with absolute paths
    job.json         the job id that sbatch returned, when, and the sbatch command
    task-<i>.out     Slurm's output of array task i
    task-<i>.json    what task i did: running, ok, failed (with the error) or cancelled

Array task i runs ``sphfrac sweep --run-task DIR/slurm/NNN i``, which calls cases.run_config, the
code of ``sphfrac run`` (any --test) and of a local sweep's cases, on ``--ranks-per-case`` MPI ranks
(``mpirun -np N`` inside the task's allocation of N Slurm tasks).  The case directories,
summary.json included, are those of a local sweep, so ``sphfrac analyze DIR`` collects them the
same way.  A task that Slurm stops (scancel, its time limit, preemption: SIGTERM) stops LAMMPS
and writes summary.json with status "cancelled".  Running the same sweep command again submits
only the cases that are neither done (status ok) nor still pending or running in the queue.

``sphfrac sweep --status DIR`` lists every case of a sweep directory (local or Slurm) with its
state, from the case's summary.json, the task records and ``squeue`` (Slurm keeps no job
history without slurmdbd, so finished tasks are known from the files they wrote).

The options of the command line are read by cli/slurm.py into :class:`Options`.
"""

import datetime
import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field

from . import __version__
from . import analysis as an
from . import cases as casesmod
from . import lammps
from . import run as runmod
from .errors import Interrupted, RunError, SlurmError, UsageError  # noqa: F401

SUBDIR = "slurm"
#: squeue states of a task that will still run or is running
QUEUED = ("PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
          "REQUEUE_HOLD", "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED")
#: exit codes of --status
EXIT_ALL_OK, EXIT_NOT_OK, EXIT_QUEUED = 0, 1, 3


@dataclass
class Options:
    """What a submission is given: sbatch's partition and time limit, extra sbatch options, MPI
    ranks per case, the array throttle (at most this many tasks at a time; None: no limit),
    dry_run (print the script, submit nothing), follow (wait for the tasks, then collect)."""
    partition: str = None
    time: str = None
    sbatch_args: list = field(default_factory=list)
    ranks: int = 1
    throttle: int = None
    dry_run: bool = False
    follow: bool = False


# ---------------------------------------------------------------- helpers

def _now():
    return datetime.datetime.now().isoformat(timespec="seconds")


def submissions(root):
    """[(number, directory)] of the Slurm submissions of the sweep directory root, oldest first."""
    base = os.path.join(root, SUBDIR)
    out = []
    try:
        names = os.listdir(base)
    except OSError:
        return out
    for n in names:
        if re.match(r"^\d{3,}$", n) and os.path.isfile(os.path.join(base, n, "tasks.json")):
            out.append((int(n), os.path.join(base, n)))
    return sorted(out)


def _read(path):
    try:
        return lammps.read_json(path)
    except (OSError, ValueError):
        return None


def queue_states():
    """{(array job id, task index): squeue state} of this user's jobs (squeue -u USER), or a
    string saying why squeue gave nothing."""
    exe = shutil.which("squeue")
    if exe is None:
        return "squeue is not on PATH"
    try:
        import pwd
        user = pwd.getpwuid(os.getuid()).pw_name
        p = subprocess.run([exe, "-u", user, "-h", "-r", "-o", "%F|%K|%T"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        return "squeue failed: %s" % e
    if p.returncode != 0:
        return "squeue failed (exit code %d): %s" % (p.returncode, p.stderr.strip())
    out = {}
    for line in p.stdout.splitlines():
        f = line.strip().split("|")
        if len(f) == 3 and f[1].isdigit():
            out[(f[0], int(f[1]))] = f[2]
    return out


_case_label = casesmod.case_label


# ---------------------------------------------------------------- the case list

def case_entries(root):
    """{case name: info} of a sweep directory: the cases that sweep.json and the Slurm
    submissions name, and every sub-directory with a summary.json; info has 'summary'
    (status or None), 'sub' (latest submission number), 'index', 'job', 'task'."""
    names = {}
    meta = _read(os.path.join(root, "sweep.json")) or {}
    if meta.get("cases"):
        for n in meta["cases"]:
            names.setdefault(n, {})
    elif meta.get("schemes") and meta.get("seeds") and meta.get("nx"):
        # a sweep.json without its case list: the tension sweep's names
        for s in meta["schemes"]:
            every = meta.get("intact_all_seeds") or s != "intact"
            for seed in (meta["seeds"] if every else meta["seeds"][:1]):
                names.setdefault(runmod.case_name(s, int(seed), int(meta["nx"])), {})
    for num, d in submissions(root):
        tasks = _read(os.path.join(d, "tasks.json")) or {}
        job = (_read(os.path.join(d, "job.json")) or {}).get("job_id")
        for i, cfg in enumerate(tasks.get("cases") or []):
            info = names.setdefault(_case_label(cfg), {})
            info.update(sub=num, subdir=d, index=i, job=job,
                        task=_read(os.path.join(d, "task-%d.json" % i)))
    try:
        for n in os.listdir(root):
            if os.path.isfile(os.path.join(root, n, "summary.json")):
                names.setdefault(n, {})
    except OSError:
        pass
    for n, info in names.items():
        info["summary"] = _summary_status(os.path.join(root, n))
        info["dir_exists"] = os.path.isdir(os.path.join(root, n))
    return names


def _summary_status(d):
    s = _read(os.path.join(d, "summary.json"))
    if s is None:
        return "unreadable" if os.path.exists(os.path.join(d, "summary.json")) else None
    return s.get("status", "ok")


def case_state(info, queue):
    """(state, detail) of one case: ok, failed, interrupted, cancelled, pending, running,
    unknown (queue not readable), lost, incomplete, missing."""
    job = info.get("job")
    task_rec = info.get("task") or {}
    if job is not None and isinstance(queue, dict):
        q = queue.get((str(job), info["index"]))
        if q in QUEUED:
            state = "pending" if q == "PENDING" else "running"
            return state, "Slurm job %s_%d (%s)" % (job, info["index"], q)
    summ = info.get("summary")
    where = (" (Slurm job %s_%d)" % (job, info["index"])) if job is not None else ""
    if summ is not None:
        detail = where
        if summ != "ok" and task_rec.get("error"):
            detail = "%s: %s" % (where, task_rec["error"].splitlines()[0])
        return summ, detail.strip()
    if task_rec.get("state") == "failed":       # the task ended (LAMMPS did not start, ...)
        return "failed", "%s: %s" % (where.strip(), (task_rec.get("error") or "").splitlines()[0]
                                     if task_rec.get("error") else "")
    if job is not None and not isinstance(queue, dict):
        return "unknown", "Slurm job %s_%d; %s" % (job, info["index"], queue)
    if task_rec.get("state") == "running":
        return "lost", "the task%s ended without a result (killed?)" % where
    if job is not None:
        return "missing", "not run: no longer queued%s and no result (cancelled before it started?)" % where
    if info.get("dir_exists"):
        return "incomplete", "no summary.json (running in a local sweep, or stopped hard)"
    return "missing", "not run yet"


def print_status(root, stream=None):
    """'sphfrac sweep --status DIR'."""
    stream = stream or sys.stdout
    entries = case_entries(root)
    if not entries:
        sys.stderr.write("sphfrac sweep --status: no cases in %s (no sweep.json, no case "
                         "directories)\n" % root)
        return EXIT_NOT_OK
    needs_queue = any(i.get("job") is not None for i in entries.values())
    queue = queue_states() if needs_queue else {}
    counts = {}
    rows = []
    for n in sorted(entries):
        st, detail = case_state(entries[n], queue)
        counts[st] = counts.get(st, 0) + 1
        rows.append((n, st, detail))
    w = max(len(r[0]) for r in rows)
    for n, st, detail in rows:
        stream.write("  %-*s  %-11s %s\n" % (w, n, st, detail))
    order = ["ok", "running", "pending", "failed", "cancelled", "interrupted", "lost", "unknown",
             "incomplete", "missing", "unreadable"]
    parts = ["%d %s" % (counts[k], k) for k in order if k in counts]
    stream.write("sphfrac sweep --status %s: %d cases: %s\n" % (root, len(rows), ", ".join(parts)))
    if not isinstance(queue, dict):
        stream.write("sphfrac sweep --status: the Slurm queue could not be read (%s)\n" % queue)
    if counts.get("ok", 0) == len(rows):
        stream.write("sphfrac sweep --status: all done; tables and figures: sphfrac analyze %s\n" % root)
        return EXIT_ALL_OK
    if counts.get("running") or counts.get("pending") or counts.get("unknown"):
        return EXIT_QUEUED
    stream.write("sphfrac sweep --status: run the sweep command again to run the cases that "
                 "are not ok (with --scheduler slurm: a new job array of those alone)\n")
    return EXIT_NOT_OK


# ---------------------------------------------------------------- the job script

def task_config(cfg):
    """A local sweep's case settings with absolute paths (the task may start elsewhere)."""
    c = dict(cfg)
    c["out"] = os.path.abspath(c["out"])
    for k in ("deck", "data", "fissure_list"):
        if c.get(k):
            c[k] = os.path.abspath(c[k])
    for k in ("lmp", "mpirun"):
        if c.get(k) and os.sep in c[k]:
            c[k] = os.path.abspath(c[k])
    c["vars"] = [list(v) for v in (c.get("vars") or [])]
    return c


def job_script(opts, root, subdir, labels):
    """Text of the job-array script: one array task per case."""
    pkg_parent = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    py = sys.executable or "python3"
    name = "sphfrac-" + re.sub(r"[^\w.-]", "_", os.path.basename(os.path.abspath(root)))
    L = ["#!/bin/bash",
         "# USER-SPHFRAC sweep %s as one Slurm job array, written by 'sphfrac sweep --scheduler "
         "slurm' (sphfrac %s, %s)." % (os.path.abspath(root), __version__, _now()),
         "# Array task i runs case i of %s with 'sphfrac sweep --run-task'," % os.path.join(subdir, "tasks.json"),
         "# the code of a local sweep's case (sphfrac run), LAMMPS on %d MPI rank(s):" % opts.ranks]
    for i, lab in enumerate(labels):
        L.append("#   %4d  %s" % (i, lab))
    arr = "0-%d" % (len(labels) - 1)
    if opts.throttle:
        arr += "%%%d" % opts.throttle
    L += ["#SBATCH --job-name=%s" % name,
          "#SBATCH --array=%s" % arr,
          "#SBATCH --nodes=1",
          "#SBATCH --ntasks=%d" % opts.ranks,
          "#SBATCH --output=%s" % os.path.join(subdir, "task-%a.out"),
          "#SBATCH --chdir=%s" % os.getcwd()]
    if opts.partition:
        L.append("#SBATCH --partition=%s" % opts.partition)
    if opts.time:
        L.append("#SBATCH --time=%s" % opts.time)
    for a in opts.sbatch_args:
        L.append("#SBATCH %s" % a)
    L += ["",
          "# OpenMP threads per rank: one per CPU of a Slurm task (sbatch --cpus-per-task)",
          "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}",
          "export PYTHONPATH=%s${PYTHONPATH:+:$PYTHONPATH}" % shlex.quote(pkg_parent),
          "exec %s -m sphfraclib sweep --run-task %s \"$SLURM_ARRAY_TASK_ID\""
          % (shlex.quote(py), shlex.quote(subdir)),
          ""]
    return "\n".join(L)


def queued_cases(entries, queue, todo_labels):
    """{case name: detail} of the cases among todo_labels (the cases not done) that an earlier
    submission still has pending or running in queue (queue_states()).  A done case is never
    queued: its task may still be listed by squeue for a moment after it wrote its results."""
    todo = set(todo_labels)
    out = {}
    for n, info in entries.items():
        if n not in todo:
            continue
        st, detail = case_state(info, queue)
        if st in ("pending", "running"):
            out[n] = detail
    return out


# ---------------------------------------------------------------- submit

def submit(opts, root, todo, skipped, meta, meta_path, tabulate, describe=""):
    """The Slurm branch of 'sphfrac sweep' (engine.run_sweep's submit): todo = the configs of
    the cases not done (cases.run_config runs one), skipped = the case directories done; meta is
    sweep.json's dict; tabulate() writes the tables once every case is done (AnalysisError: the
    exit code is 1); describe: what the sweep is, for its first line.  Returns the exit code."""
    entries = case_entries(root) if not opts.dry_run else {}
    queued = {}
    if any(i.get("job") is not None for i in entries.values()):
        queue = queue_states()
        if not isinstance(queue, dict):
            sys.stderr.write("sphfrac sweep: error: cannot tell which cases of earlier submissions "
                             "are still queued: %s\n" % queue)
            return 1
        queued = queued_cases(entries, queue, [_case_label(c) for c in todo])
    cfgs = [task_config(c) for c in todo if _case_label(c) not in queued]
    labels = [_case_label(c) for c in cfgs]
    ranks = opts.ranks
    num = (submissions(root)[-1][0] + 1) if submissions(root) else 1
    subdir = os.path.abspath(os.path.join(root, SUBDIR, "%03d" % num))
    sys.stderr.write("sphfrac sweep: %d cases%s, %d done already, %d still queued, %d to "
                     "submit as one Slurm job array x %d MPI rank(s)\n"
                     % (len(todo) + len(skipped), describe and " (%s)" % describe, len(skipped),
                        len(queued), len(cfgs), ranks))
    if opts.dry_run:
        if not cfgs:
            sys.stderr.write("sphfrac sweep: --dry-run: nothing to submit\n")
            return 0
        sys.stdout.write(job_script(opts, root, subdir, labels))
        return 0
    if not cfgs:
        if queued:
            sys.stderr.write("sphfrac sweep: nothing to submit; follow the queued cases with "
                             "'sphfrac sweep --status %s'\n" % root)
            return wait_and_collect(root, None, tabulate) if opts.follow else 0
        sys.stderr.write("sphfrac sweep: every case is done; analyzing\n")
        return _tabulate(tabulate)
    os.makedirs(subdir)
    lammps.write_json(os.path.join(subdir, "tasks.json"),
                      {"tool": "sphfrac sweep %s" % __version__, "created": _now(),
                       "sweep": os.path.abspath(root), "ranks_per_case": ranks, "cases": cfgs})
    script = os.path.join(subdir, "sweep.sbatch")
    with open(script, "w") as fh:
        fh.write(job_script(opts, root, subdir, labels))
    cmd = ["sbatch", "--parsable", script]
    exe = shutil.which(cmd[0])
    if exe is None:
        sys.stderr.write("sphfrac sweep: error: %s is not on PATH (a Slurm client is needed; the "
                         "script is %s, submit it by hand with 'sbatch %s')\n" % (cmd[0], script, script))
        return 1
    try:
        p = subprocess.run([exe] + cmd[1:], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           universal_newlines=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        sys.stderr.write("sphfrac sweep: error: sbatch failed: %s\n" % e)
        return 1
    m = re.match(r"^\s*(\d+)", p.stdout or "")
    if p.returncode != 0 or not m:
        sys.stderr.write("sphfrac sweep: error: sbatch %s failed (exit code %d):\n%s%s"
                         % (script, p.returncode, p.stdout, p.stderr))
        return 1
    job = m.group(1)
    lammps.write_json(os.path.join(subdir, "job.json"),
                      {"job_id": job, "submitted": _now(), "command": [exe] + cmd[1:],
                       "array": "0-%d" % (len(cfgs) - 1), "cases": labels})
    prev = _read(meta_path) or {}
    subs = list(((prev.get("scheduler") or {}).get("submissions")) or []) + \
        [{"dir": lammps.rel_path(subdir, root), "job_id": job, "cases": len(cfgs),
          "submitted": _now()}]
    meta["scheduler"] = {"type": "slurm", "ranks_per_case": ranks, "partition": opts.partition,
                         "time": opts.time, "sbatch_args": opts.sbatch_args, "submissions": subs}
    meta["jobs"] = opts.throttle          # the array throttle (None: as many as Slurm starts)
    meta.pop("elapsed_s", None)
    lammps.write_json(meta_path, meta)
    shown = ", ".join(labels[:6]) + (", ... %d more" % (len(labels) - 6) if len(labels) > 6 else "")
    sys.stderr.write("sphfrac sweep: submitted Slurm job %s: array 0-%d (%s), script %s\n"
                     % (job, len(cfgs) - 1, shown, script))
    if not opts.follow:
        sys.stderr.write("sphfrac sweep: follow with 'sphfrac sweep --status %s', collect with "
                         "'sphfrac analyze %s'; run this command again to resubmit the cases "
                         "that did not end ok\n" % (root, root))
        return 0
    return wait_and_collect(root, job, tabulate)


def wait_and_collect(root, job, tabulate):
    """--follow: until no case of root is pending or running in Slurm; then the status and, if
    every case is ok, tabulate().  squeue is asked every 2 s at first, every 30 s after 10 min."""
    t0 = time.time()
    seen = {}
    while True:
        entries = case_entries(root)
        queue = queue_states()
        if not isinstance(queue, dict):
            sys.stderr.write("sphfrac sweep: error: %s\n" % queue)
            return 1
        busy = 0
        for n in sorted(entries):
            st, detail = case_state(entries[n], queue)
            if st in ("pending", "running"):
                busy += 1
            if job is not None and entries[n].get("job") == job and seen.get(n, "pending") != st:
                sys.stderr.write("sphfrac sweep: [%s] %s: %s %s\n"
                                 % (lammps.fmt_seconds(time.time() - t0), n, st, detail))
            seen[n] = st
        if busy == 0:
            break
        time.sleep(min(30.0, 2.0 + (time.time() - t0) / 20.0))
    rc = print_status(root, stream=sys.stderr)
    if rc != EXIT_ALL_OK:
        return 1
    return _tabulate(tabulate)


def _tabulate(tabulate):
    try:
        tabulate()
    except an.AnalysisError as e:
        sys.stderr.write("sphfrac sweep: error: %s\n" % e)
        return 1
    return 0


# ---------------------------------------------------------------- one array task

def run_task(subdir, index):
    """'sphfrac sweep --run-task SUBMISSION_DIR INDEX': case INDEX of SUBMISSION_DIR/tasks.json,
    run by cases.run_config like a local sweep's case; writes SUBMISSION_DIR/task-INDEX.json."""
    lammps.install_signal_handlers()     # first: a SIGTERM from now on marks the case cancelled
    tasks = _read(os.path.join(subdir, "tasks.json"))
    if tasks is None:
        sys.stderr.write("sphfrac sweep --run-task: cannot read %s\n" % os.path.join(subdir, "tasks.json"))
        return 1
    cases = tasks.get("cases") or []
    if not 0 <= index < len(cases):
        sys.stderr.write("sphfrac sweep --run-task: index %d out of range (%d cases)\n"
                         % (index, len(cases)))
        return 1
    cfg = dict(cases[index])
    cfg["vars"] = [tuple(v) for v in cfg.get("vars") or []]
    label = _case_label(cfg)
    job = os.environ.get("SLURM_ARRAY_JOB_ID") or os.environ.get("SLURM_JOB_ID")
    rec_path = os.path.join(subdir, "task-%d.json" % index)
    rec = {"case": label, "index": index, "state": "running", "job": job,
           "slurm_job_id": os.environ.get("SLURM_JOB_ID"), "node": os.environ.get("SLURMD_NODENAME"),
           "started": _now()}
    lammps.write_json(rec_path, rec)
    sys.stdout.write("sphfrac sweep task %s_%d: %s on %s MPI rank(s) in %s\n"
                     % (job, index, label, cfg.get("np"), cfg["out"]))
    sys.stdout.flush()
    t0 = time.time()
    state, error, rc = "ok", None, 0
    try:
        try:
            summ = casesmod.run_config(cfg, progress=False)
            msg = casesmod.case_message(cfg, summ)
        except (RunError, UsageError, an.AnalysisError) as e:
            if lammps.interrupted_flag.is_set() or isinstance(e, Interrupted):
                raise lammps.Terminated(lammps.interrupt_name[0]) from None
            state, error, rc = "failed", str(e), 1
            msg = "%s: FAILED: %s" % (label, e)
    except (lammps.Terminated, KeyboardInterrupt):
        lammps.stop_all_children()
        sig = lammps.interrupt_name[0]
        state, error, rc = "cancelled", "stopped by %s" % sig, lammps.exit_code_of(None)
        mark_cancelled(cfg, sig, job, index)
        msg = ("%s: CANCELLED (%s: scancel, the time limit or preemption); summary.json says "
               "status cancelled; a resubmission runs it again" % (label, sig))
    rec.update(state=state, error=error, finished=_now(), wall_time_s=time.time() - t0)
    lammps.write_json(rec_path, rec)
    sys.stdout.write("sphfrac sweep task %s_%d: %s\n" % (job, index, msg))
    sys.stdout.flush()
    return rc


def mark_cancelled(cfg, sig, job, index):
    """summary.json of a case that Slurm stopped: status 'cancelled' (a sweep runs it again)."""
    try:
        os.makedirs(cfg["out"], exist_ok=True)
        lammps.write_json(os.path.join(cfg["out"], "summary.json"),
                          {"tool": "sphfrac run %s" % __version__, "status": "cancelled",
                           "signal": sig, "test": casesmod.test_of(cfg), "scheme": cfg.get("scheme"),
                           "seed": cfg.get("seed"), "nx": cfg.get("nx"), "np": cfg.get("np"),
                           "scheduler": {"type": "slurm", "job": "%s_%d" % (job, index)},
                           "command": lammps.portable_argv(cfg.get("command"), cfg["out"]),
                           "date": _now()})
    except OSError:
        pass
