"""Launching LAMMPS: finding the executable and mpirun, the command line, the child process
(its own process group, an environment without the caller's MPI job), the progress line, the
stop signals, and the summary JSON files with paths relative to the case directory.

Nothing here knows a load case: the cases (tension in run.py, the rock tests in rocktests.py)
build the deck variables and read the results; this module runs the deck and records it.
"""

import datetime
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import threading
import time

from . import __version__, catch_stop_signals
from .errors import Interrupted, RunError, UsageError

TOOLS_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(TOOLS_DIR)
DECK = os.path.join(REPO, "examples", "tension", "in.tension")
DEFAULT_LMP = os.path.join(REPO, "build", "lmp")
try:        # installed by 'cmake --install': the lmp and deck of the install prefix
    from ._installed import DECK, DEFAULT_LMP  # noqa: F811
except ImportError:
    pass
DEFAULT_LMP = os.environ.get("SPHFRAC_LMP") or DEFAULT_LMP     # e.g. the lmp of another build
BUILD_HINT = ("build first with the README command: cmake -S . -B build && cmake --build build "
              "(run from the repository root; scripts/install-deps.sh fetches LAMMPS once)")


def deck_defaults(deck=DECK):
    """{name: default} of the deck's 'variable NAME index VALUE' lines."""
    out = {}
    try:
        with open(deck) as fh:
            for line in fh:
                m = re.match(r"\s*variable\s+(\S+)\s+index\s+(\S+)", line)
                if m:
                    out[m.group(1)] = m.group(2)
    except OSError:
        pass
    return out


def machine_info():
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"nproc": os.cpu_count() or 1, "cpu_model": model, "hostname": platform.node()}


def find_lmp(path):
    if not path:
        path = DEFAULT_LMP
    if os.sep not in path:
        found = shutil.which(path)
        if found:
            return found
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise RunError("LAMMPS executable %s not found or not executable; %s" % (path, BUILD_HINT))
    return os.path.abspath(path)


def mpi_prefix(np_, mpirun="mpirun"):
    if np_ <= 1:
        return []
    exe = shutil.which(mpirun)
    if exe is None:
        raise RunError("--np %d needs %s on PATH (or --mpirun PATH)" % (np_, mpirun))
    cmd = [exe, "--oversubscribe"]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + ["-np", str(np_)]


def last_error(*paths):
    """Last 'ERROR' line (with the next line if it is 'Last command:') of the files; a deck's own
    explanation ('in.NAME: ERROR: ...', printed before the deck stops itself with a jump to a
    missing label) is preferred to the LAMMPS error of that jump."""
    for p in paths:
        try:
            with open(p, errors="replace") as fh:
                lines = fh.read().splitlines()
        except OSError:
            continue
        own = [l.strip() for l in lines if re.match(r"^in\.\w+: ERROR", l)]
        if own:
            return own[-1]
        for k in range(len(lines) - 1, -1, -1):
            if "ERROR" in lines[k]:
                msg = lines[k].strip()
                if k + 1 < len(lines) and lines[k + 1].startswith("Last command:"):
                    msg += " | " + lines[k + 1].strip()
                return msg
    return None


def _json_clean(obj):
    """NaN/inf -> None so that summary.json is strict JSON."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _json_clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_clean(v) for v in obj]
    return obj


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        json.dump(_json_clean(obj), fh, indent=2, sort_keys=False)
        fh.write("\n")
    os.replace(tmp, path)


def read_json(path):
    with open(path) as fh:
        return json.load(fh)


class Progress:
    """Parses thermo lines (Step Time v_strain v_stress v_peak|v_gpeak v_nt v_ns CPULeft) and shows
    one updating status line on stderr: strain vs the expected peak strain sigma_t/E before
    the failure, stress drop towards the stop criterion after it."""

    def __init__(self, label, eps_peak, stopfrac, stream=None, enabled=True):
        self.label = label
        self.eps_peak = eps_peak
        self.stopfrac = stopfrac
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.cols = None
        self.t0 = time.time()
        self.last_decile = -1
        self.width = 0
        self.shown = False

    def fraction(self, strain, stress, peak, nfail):
        pre = 0.85 * min(max(strain / self.eps_peak, 0.0), 1.0) if self.eps_peak > 0 else 0.0
        if nfail > 0 and peak > 0 and stress < 0.9 * peak:
            drop = (peak - stress) / max((1.0 - self.stopfrac) * peak, 1e-300)
            return max(pre, 0.85 + 0.15 * min(max(drop, 0.0), 1.0))
        return pre

    def feed(self, line):
        tok = line.split()
        if not tok:
            return
        if tok[0] == "Step" and "v_strain" in tok:
            self.cols = tok
            return
        if self.cols is None or len(tok) != len(self.cols):
            return
        try:
            vals = dict(zip(self.cols, (float(t) for t in tok)))
        except ValueError:
            return
        strain, stress = vals.get("v_strain", 0.0), vals.get("v_stress", 0.0)
        peak = vals.get("v_peak", vals.get("v_gpeak", stress))
        nfail = vals.get("v_nt", 0.0) + vals.get("v_ns", 0.0)
        f = self.fraction(strain, stress, peak, nfail)
        el = time.time() - self.t0
        eta = "ETA %s" % fmt_seconds(el * (1.0 - f) / f) if f > 0.02 else "ETA ?"
        msg = ("%s: step %d  strain %.3e  stress %.3f MPa  peak %.3f MPa  failed %d  %3.0f%%  %s"
               % (self.label, int(vals.get("Step", 0)), strain, stress * 1e-6, peak * 1e-6,
                  int(nfail), 100 * f, eta))
        self.show(msg, f)

    def show(self, msg, f):
        if not self.enabled:
            return
        if self.tty:
            pad = max(self.width - len(msg), 0)
            self.stream.write("\r" + msg + " " * pad)
            self.width = len(msg)
            self.stream.flush()
            self.shown = True
        else:
            dec = int(10 * f)
            if dec > self.last_decile:
                self.last_decile = dec
                self.stream.write(msg + "\n")
                self.stream.flush()

    def done(self, msg=None):
        if not self.enabled:
            return
        if self.tty and self.shown:
            self.stream.write("\r" + " " * self.width + "\r")
        if msg:
            self.stream.write(msg + "\n")
        self.stream.flush()


def fmt_seconds(s):
    if not math.isfinite(s):
        return "?"
    s = int(round(s))
    if s < 60:
        return "%ds" % s
    if s < 3600:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%dh%02dm" % (s // 3600, (s % 3600) // 60)


def withhold_strength(summ, keys, largest):
    """A case without a peak: its strength results become null and the largest load is kept as
    largest_value_not_a_strength (in the unit of the first key)."""
    for k in keys:
        if k in summ:
            summ[k] = None
    summ["largest_value_not_a_strength"] = largest


def parse_done(done_line):
    """{key: value} of the deck's 'SPHFRAC DONE key=value ...' line (numbers as floats)."""
    done = {}
    for tok in (done_line or "").split()[2:]:
        if "=" in tok:
            k, v = tok.split("=", 1)
            try:
                done[k] = float(v)
            except ValueError:
                done[k] = v
    return done


def hard_stop_text(name, value, setting, unit, auto_rule):
    """'the hard stop maxstrain = 0.003 (grip strain; set with --var maxstrain)', or with
    '(...; auto = RULE)' when the deck's setting is auto."""
    try:
        v = "%.4g" % float(value)
    except (TypeError, ValueError):
        v = str(value)
    how = "auto = %s" % auto_rule if str(setting) == "auto" else "set with --var %s" % name
    return "the hard stop %s = %s (%s; %s)" % (name, v, unit, how)


class Terminated(Exception):
    """SIGTERM (or SIGHUP) arrived: handled like Ctrl-C."""


_children = set()
_children_lock = threading.Lock()
interrupted_flag = threading.Event()
interrupt_name = ["SIGINT"]


def register_child(proc):
    with _children_lock:
        _children.add(proc)


def unregister_child(proc):
    with _children_lock:
        _children.discard(proc)


def stop_child(proc, grace=5.0):
    """SIGTERM to the child's process group (LAMMPS, or mpirun and its ranks), SIGKILL after
    grace seconds."""
    import signal
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, grace)):
        try:
            os.killpg(proc.pid, sig)
        except (ProcessLookupError, PermissionError, OSError):
            pass
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def stop_all_children():
    with _children_lock:
        procs = list(_children)
    for p in procs:
        stop_child(p)


MPI_JOB_PREFIXES = ("PMIX_", "ORTE_", "PRTE_", "OMPI_MCA_orte_", "OMPI_COMM_WORLD", "OMPI_APP_CTX",
                    "OMPI_UNIVERSE_SIZE", "OMPI_FIRST_RANKS", "OMPI_NUM_APP_CTX", "OMPI_ARGV",
                    "OMPI_FILE_LOCATION")
MPI_JOB_NAMES = ("OMPI_MCA_ess", "OMPI_MCA_pmix", "OMPI_COMMAND", "OMPI_MCA_initial_wdir")


def child_environment(environ=None):
    """Environment for LAMMPS (or mpirun) as a job of its own: the caller's, without the variables of
    the caller's own MPI job (user settings such as OMPI_ALLOW_RUN_AS_ROOT or OMPI_MCA_btl stay)."""
    environ = os.environ if environ is None else environ
    return {k: v for k, v in environ.items()
            if not (k.startswith(MPI_JOB_PREFIXES) or k in MPI_JOB_NAMES)}


def lammps_command(prefix, lmp, deck, dvars):
    """The command line (list, and as one quoted string) that runs deck with '-var NAME VALUE'
    for each item of dvars, logging to log.lammps; prefix is the mpirun part (or [])."""
    cmd = prefix + [lmp, "-in", deck]
    for k, v in dvars.items():
        cmd += ["-var", k, v]
    cmd += ["-log", "log.lammps"]
    return cmd, " ".join(quote(c) for c in cmd)


def lammps_warning(line):
    """The text of a LAMMPS (or deck) warning line of the screen output, or None."""
    t = line.strip()
    k = t.find("WARNING")
    if k < 0 or t.startswith(("print ", "if ", "variable ")) or '"' in t[:k]:
        return None         # an echoed input line that merely contains the word
    return t


def report_lammps_warnings(lines, warnings, stream, prefix="sphfrac run"):
    """Add the distinct LAMMPS warnings (in order; a repeated one once, with its count) to the
    list warnings and print each on stream."""
    counts = {}
    for w in lines:
        counts[w] = counts.get(w, 0) + 1
    for w, n in counts.items():
        text = "LAMMPS: %s%s" % (w, " (%d times)" % n if n > 1 else "")
        warnings.append(text)
        stream.write("%s: WARNING: %s\n" % (prefix, text))
    if counts:
        stream.flush()


def launch_lammps(cmd, out, prog, on_interrupt, warnings=None):
    """Run the LAMMPS command line cmd (mpirun prefix included) in the case directory out, in a
    process group of its own and with an environment without the caller's MPI job; the output
    goes to out/lammps.screen and through prog (a Progress).  On SIGINT, SIGTERM or SIGHUP the
    whole process group is stopped, on_interrupt(signal name) records the case and Interrupted
    is raised.  Returns (exit code, the 'SPHFRAC DONE' line or None, wall seconds); the WARNING
    lines of the output are appended to the list warnings (if given) as they come."""
    env = child_environment()
    env.setdefault("OMP_NUM_THREADS", "1")
    screen_path = os.path.join(out, "lammps.screen")
    done_line = None
    t_lmp = time.time()
    try:
        # own process group: an interrupt stops LAMMPS and, under mpirun, all its ranks
        proc = subprocess.Popen(cmd, cwd=out, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env=env, universal_newlines=True,
                                bufsize=1, errors="replace", start_new_session=True)
    except OSError as e:
        raise RunError("cannot start %s: %s" % (cmd[0], e.strerror or e)) from None
    register_child(proc)
    try:
        with open(screen_path, "w") as scr:
            for line in proc.stdout:
                scr.write(line)
                prog.feed(line)
                if warnings is not None and "WARNING" in line:
                    w = lammps_warning(line)
                    if w:
                        warnings.append(w)
                if line.startswith("SPHFRAC DONE"):
                    done_line = line.strip()
        rc = proc.wait()
    except (KeyboardInterrupt, Terminated) as e:
        stop_child(proc)
        prog.done()
        on_interrupt(str(e) or "SIGINT")
        raise Interrupted("interrupted (%s); LAMMPS stopped, case marked interrupted in %s"
                          % (str(e) or "SIGINT", os.path.join(out, "summary.json"))) from None
    finally:
        unregister_child(proc)
    prog.done()
    if interrupted_flag.is_set():
        on_interrupt(interrupt_name[0])
        raise Interrupted("interrupted (%s); LAMMPS stopped, case marked interrupted" % interrupt_name[0])
    return rc, done_line, time.time() - t_lmp


def run_deck(cmd, cmd_str, out, prog, on_interrupt, warnings, stream):
    """Run the LAMMPS command line cmd in the case directory out (launch_lammps), add its
    warnings to the list warnings (printed on stream) and return (the deck's 'SPHFRAC DONE'
    values as parse_done gives them, LAMMPS wall seconds); a failed run or one without its DONE
    line is a RunError (lammps_failure)."""
    lmp_warnings = []
    rc, done_line, wall = launch_lammps(cmd, out, prog, on_interrupt, warnings=lmp_warnings)
    report_lammps_warnings(lmp_warnings, warnings, stream)
    if rc != 0 or done_line is None:
        raise lammps_failure(rc, out, cmd_str)
    return parse_done(done_line), wall


def lammps_record(cmd, lmp, deck, prefix, out, lmp_given, mpirun_given, var_overrides, variables,
                  wall):
    """summary.json's "lammps" entry of a run: the executable, deck and command line with paths
    relative to the case directory out (a bare lmp or mpirun name as given), the variables."""
    rec = {lmp: rel_path(lmp_given or lmp, out, keep_bare=True), deck: rel_path(deck, out)}
    if prefix:
        rec[prefix[0]] = rel_path(mpirun_given or "mpirun", out, keep_bare=True)
    rec_cmd = [rec.get(c, c) for c in cmd]
    return {"executable": rec[lmp], "deck": rec[deck], "command": rec_cmd,
            "command_line": " ".join(quote(c) for c in rec_cmd), "cwd": ".",
            "var_overrides": dict(var_overrides), "variables": variables, "wall_time_s": wall}


def lammps_failure(rc, out, cmd_str):
    """RunError for a LAMMPS run that failed or ended without its 'SPHFRAC DONE' line: the ERROR
    line of its log or screen, else the end of the screen output (e.g. mpirun could not start)."""
    screen = os.path.join(out, "lammps.screen")
    err = last_error(os.path.join(out, "log.lammps"), screen)
    if not err:
        try:
            with open(screen, errors="replace") as fh:
                tail = fh.read().splitlines()[-8:]
        except OSError:
            tail = []
        err = "no ERROR line; the end of %s:\n    %s" % (screen, "\n    ".join(tail))
    return RunError("LAMMPS failed (exit code %d) in %s: %s\n  command: %s" % (rc, out, err, cmd_str))


def mark_interrupted(out, cfg, why):
    """summary.json with status 'interrupted' (sweep runs such a case again)."""
    try:
        write_json(os.path.join(out, "summary.json"),
                   {"tool": "sphfrac run %s" % __version__, "status": "interrupted", "signal": why,
                    "test": cfg.get("test", "tension"), "scheme": cfg.get("scheme"), "seed": cfg.get("seed"),
                    "nx": cfg.get("nx"),
                    "command": cfg.get("command"),
                    "date": datetime.datetime.now().isoformat(timespec="seconds")})
    except OSError:
        pass


def install_signal_handlers():
    """SIGTERM and SIGHUP (what timeout, batch schedulers and closed terminals send) raise
    Terminated in the main thread, so that runs stop their LAMMPS like on Ctrl-C. Returns the
    previous handlers."""
    import signal

    def handler(signum, _frame):
        interrupt_name[0] = signal.Signals(signum).name
        interrupted_flag.set()
        raise Terminated(interrupt_name[0])
    return catch_stop_signals(handler)


def exit_code_of(exc):
    return {"SIGTERM": 143, "SIGHUP": 129}.get(interrupt_name[0], 130)


#: options of the tool whose values are paths ("exe": a bare name is looked up on PATH)
PATH_OPTIONS = {"--out": "path", "--data": "path", "--deck": "path", "--lmp": "exe", "--mpirun": "exe",
                "-o": "path", "--output": "path"}


def rel_path(path, base, keep_bare=False):
    """path relative to the directory base, as result files record it: they carry no absolute
    path of the machine that made them.  With keep_bare, a name without '/' (a program looked up
    on PATH) is kept as it is."""
    if not path or (keep_bare and os.sep not in path):
        return path
    return os.path.relpath(os.path.abspath(path), os.path.abspath(base))


def run_keys(done, cmd, lmp, deck, prefix, out, lmp_given, mpirun_given, var_overrides, variables, wall,
             command):
    """The keys of summary.json that record how a case ran, in their order: whether LAMMPS finished
    ("lammps_done"), its record (lammps_record: paths relative to the case directory out), the tool's
    command line (portable_argv), the machine and the date."""
    return {"lammps_done": done,
            "lammps": lammps_record(cmd, lmp, deck, prefix, out, lmp_given, mpirun_given, var_overrides,
                                    variables, wall),
            "command": portable_argv(command, out),
            "machine": machine_info(),
            "date": datetime.datetime.now().isoformat(timespec="seconds")}


def portable_argv(argv, base):
    """Command line (list) with the values of PATH_OPTIONS relative to the directory base."""
    if not argv:
        return argv
    out, kind = [], None
    for a in argv:
        if kind:
            out.append(rel_path(a, base, keep_bare=(kind == "exe")))
            kind = None
            continue
        opt, eq, val = a.partition("=")
        if eq and opt in PATH_OPTIONS:
            out.append(opt + "=" + rel_path(val, base, keep_bare=(PATH_OPTIONS[opt] == "exe")))
        else:
            out.append(a)
            kind = PATH_OPTIONS.get(a)
    return out


def quote(s):
    """s quoted for a POSIX shell where it needs it (for the recorded command line)."""
    if re.match(r"^[\w@%+=:,./-]+$", s):
        return s
    return "'" + s.replace("'", "'\"'\"'") + "'"


def check_var_names(pairs, deck=DECK):
    """Every --var NAME must be one of the deck's own 'variable NAME index ...' settings
    (parsed from the deck, so a new deck variable needs no list here)."""
    known = deck_defaults(deck)
    if not known:
        return      # the deck is checked (and reported) when the run starts
    unknown = [n for n, _ in pairs if n not in known]
    if unknown:
        raise UsageError("--var %s: not a setting of %s (a typo?); the deck's settings are: %s"
                         % (", ".join(unknown), deck, " ".join(sorted(known))))
