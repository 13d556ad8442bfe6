"""The settings of a case (summary.json ``"settings"``) and the lock of a sweep directory.

A case's settings are everything the tool knows before the run that decides its result: the test,
scheme, seed, resolution, fissure generation options (generator, fissure width), every variable of
the deck (its defaults with each --var applied), the deck's and the LAMMPS executable's content
(SHA-256) and the number of MPI ranks.  ``sphfrac run`` records them in summary.json; ``sphfrac
sweep`` computes them for each case it would run and counts a case as done only if its record is
the same (otherwise it refuses, naming the setting that differs, or runs the case again with
--rerun-changed); ``sphfrac analyze`` refuses a directory whose cases differ in a setting other
than scheme, seed and nx (the columns of its tables).

The lock: ``sphfrac sweep`` (and ``analyze``) hold an exclusive ``flock`` on DIR/.sphfrac.lock
while they write into DIR.  The kernel drops the lock when its process ends, however it ends, so a
lock file left by a dead process blocks nothing; the file records the holder's PID, host, start
time and command for the message of a second sweep.
"""

import datetime
import hashlib
import json
import math
import os
import platform
import re

from . import caseparams
from . import lammps
from .errors import LockError  # noqa: F401

SETTINGS_VERSION = 1

#: keys of the record that identify a case within a sweep (not compared by analyze)
CASE_KEYS = ("scheme", "seed", "nx")
#: keys only for the reader (the identity of a file is its size and SHA-256)
INFO_KEYS = ("path", "mtime")

LABELS = {"test": "test", "dim": "dimension (--dim)", "scheme": "scheme", "seed": "seed",
          "nx": "resolution (--nx)", "np": "MPI ranks (--np)", "generator": "fissure generator "
          "(--generator)", "fissure_width": "fissure width (--fissure-width)",
          "deck": "deck file", "lmp": "LAMMPS executable (--lmp)", "data": "data file (--data)",
          "fissure_list": "fissure list (--fissure-list)", "geometry": "specimen geometry",
          "variables": "deck variable", "version": "settings record version"}

_NUMBER = re.compile(r"^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$")
_hash_cache = {}


# ---------------------------------------------------------------- file identity

def file_identity(path, base=None):
    """{"path", "size", "mtime", "sha256"} of a file (path relative to base when given; sha256
    cached per process by path, size and mtime); None when there is no such file."""
    if not path:
        return None
    real = os.path.realpath(path)
    try:
        st = os.stat(real)
    except OSError:
        return None
    key = (real, st.st_size, st.st_mtime_ns)
    digest = _hash_cache.get(key)
    if digest is None:
        h = hashlib.sha256()
        with open(real, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        digest = h.hexdigest()
        _hash_cache[key] = digest
    shown = os.path.relpath(os.path.abspath(path), os.path.abspath(base)) if base else path
    return {"path": shown, "size": st.st_size,
            "mtime": datetime.datetime.fromtimestamp(st.st_mtime).isoformat(timespec="seconds"),
            "sha256": digest}


# ---------------------------------------------------------------- the records

#: deck variables that the tool sets from its other settings (recorded there, not here)
TENSION_TOOL_VARS = ("data", "nx", "dim", "dumpevery", "every", "thermoevery")
ROCK_TOOL_VARS = ("data", "dumpevery", "span", "rroll", "ramp")


def _variables(defaults, tool_vars, pairs):
    """The deck's variables as the case runs them: its defaults with every --var applied, less
    those the tool derives from its other settings (unless a --var gives them)."""
    out = {k: v for k, v in defaults.items() if k not in tool_vars}
    out.update((str(k), str(v)) for k, v in (pairs or []))
    return out


def tension_settings(cfg, base=None):
    """Settings of a 'sphfrac run' tension case from its cfg (the dict given to run.run_case)."""
    deck = os.path.abspath(cfg.get("deck") or lammps.DECK)
    lmp = lammps.find_lmp(cfg.get("lmp"))
    dim = int(cfg.get("dim") or 2)
    variables = _variables(lammps.deck_defaults(deck), TENSION_TOOL_VARS, cfg.get("vars"))
    s = {"version": SETTINGS_VERSION, "test": "tension", "dim": dim, "np": int(cfg.get("np") or 1)}
    if cfg.get("data"):
        s["data"] = file_identity(cfg["data"], base)
        s["data_fissures"] = file_identity(cfg["data"] + ".fissures", base)
        s.update(scheme=None, seed=None, nx=None)
    else:
        fw, _rule = caseparams.fissure_width_rule(cfg.get("fissure_width"), cfg.get("vars"))
        s.update(scheme=cfg.get("scheme"), seed=int(cfg["seed"]),
                 nx=int(caseparams.default_nx(cfg.get("nx"), dim)), generator=cfg.get("generator"),
                 fissure_width="dx/2" if fw is None else fw)
    s.update(variables=variables, deck=file_identity(deck, base), lmp=file_identity(lmp, base))
    return s


#: the options of the rock tests that shape their specimen
ROCK_GEOMETRY = ("diameter", "flat_angle", "width", "height", "flaw", "radius", "notch", "span",
                 "roller", "rho")


def rock_settings(test, args, base=None):
    """Settings of a 'sphfrac run --test brazilian|ucs|scb' case from its arguments."""
    deck = caseparams.deck_path(test)
    lmp = lammps.find_lmp(args.lmp)
    variables = _variables(lammps.deck_defaults(deck), ROCK_TOOL_VARS, args.var)
    geometry = {}
    for k in ROCK_GEOMETRY:
        v = getattr(args, k, None)
        geometry[k] = list(v) if isinstance(v, (list, tuple)) else v
    # the defaults as the specimen uses them, so that giving a default value changes nothing
    d = caseparams.DEFAULTS[test]
    if test == "brazilian":
        geometry["diameter"] = geometry["diameter"] or d["diameter"]
        if geometry["flat_angle"] is None:
            geometry["flat_angle"] = d["flat_angle"]
        # recorded only where they differ from the default, so that cases run before these
        # options existed keep their settings
        angle = getattr(args, "lattice_angle", None)
        if angle:
            geometry["lattice_angle"] = angle
        if getattr(args, "loading", None) not in (None, "platens"):
            geometry["loading"] = args.loading
        fw = getattr(args, "fissure_width", None)
        if fw is not None and str(fw).strip().lower() != "auto":
            geometry["fissure_width"] = float(fw)
    elif test == "ucs":
        geometry["width"] = geometry["width"] or d["width"]
        geometry["height"] = geometry["height"] or d["height"]
    else:
        R = geometry["radius"] = geometry["radius"] or d["radius"]
        for k, ratio in (("notch", "notch_ratio"), ("span", "span_ratio"), ("roller", "roller_ratio")):
            if geometry[k] is None:
                geometry[k] = d[ratio] * R
    flist = getattr(args, "fissure_list", None)
    return {"version": SETTINGS_VERSION, "test": test, "dim": 2, "np": int(args.np or 1),
            "scheme": args.scheme or "intact", "seed": args.seed,
            "nx": args.nx or caseparams.DEFAULTS[test]["nx"],
            "generator": getattr(args, "generator", None), "geometry": geometry,
            "fissure_list": file_identity(flist, base) if flist else None,
            "variables": variables, "deck": file_identity(deck, base),
            "lmp": file_identity(lmp, base)}


# ---------------------------------------------------------------- comparing

def _same(a, b):
    if a == b:
        return True
    if isinstance(a, (int, float, str)) and isinstance(b, (int, float, str)) \
            and not isinstance(a, bool) and not isinstance(b, bool):
        ta, tb = str(a).strip(), str(b).strip()
        if _NUMBER.match(ta) and _NUMBER.match(tb):    # the same number (to round-off)
            fa, fb = float(ta), float(tb)
            return fa == fb or abs(fa - fb) <= 1e-12 * max(abs(fa), abs(fb))
    return False


def _show(v):
    if v is None:
        return "(not set)"
    if isinstance(v, dict) and "sha256" in v:
        return "%s (%d bytes, sha256 %s..., %s)" % (v.get("path"), v.get("size", 0),
                                                   v["sha256"][:12], v.get("mtime"))
    if isinstance(v, float) and math.isfinite(v):
        return "%.12g" % v
    return json.dumps(v) if not isinstance(v, str) else v


def differences(old, new, skip=()):
    """Settings that differ between two records, as 'what: OLD -> NEW' lines (empty: the same).
    old None: the case has no record (written before the tool recorded its settings)."""
    if old is None:
        return ["settings: not recorded (the case was written by an older sphfrac, so it cannot "
                "be told whether it was run with these settings)"]
    out = []
    for k in sorted(set(old) | set(new), key=lambda k: (k != "version", str(k))):
        if k in skip:
            continue
        a, b = old.get(k), new.get(k)
        label = LABELS.get(k, k)
        if k in ("variables", "geometry") and isinstance(a, dict) and isinstance(b, dict):
            for name in sorted(set(a) | set(b)):
                if not _same(a.get(name), b.get(name)):
                    out.append("%s %s: %s -> %s" % (label, name, _show(a.get(name)),
                                                    _show(b.get(name))))
        elif isinstance(a, dict) and isinstance(b, dict) and "sha256" in a and "sha256" in b:
            if a["sha256"] != b["sha256"] or a.get("size") != b.get("size"):
                out.append("%s: %s -> %s" % (label, _show(a), _show(b)))
        elif not _same(a, b):
            out.append("%s: %s -> %s" % (label, _show(a), _show(b)))
    return out


def recorded(case_dir):
    """The settings record of a case directory's summary.json (None: none or unreadable)."""
    try:
        with open(os.path.join(case_dir, "summary.json")) as fh:
            s = json.load(fh).get("settings")
    except (OSError, ValueError, AttributeError):
        return None
    return s if isinstance(s, dict) else None


def conflicts_message(conflicts, out, nmax=4):
    """Refusal of a sweep whose directory holds cases run with other settings.
    conflicts: [(case directory, [difference lines])]."""
    lines = ["%d finished case(s) in %s were run with other settings than this sweep's (a case "
             "counts as done only when run with the same settings):" % (len(conflicts), out)]
    for d, diffs in conflicts[:nmax]:
        lines.append("  %s: %s" % (os.path.basename(d), "; ".join(diffs[:6])
                                  + ("; ..." if len(diffs) > 6 else "")))
    if len(conflicts) > nmax:
        lines.append("  ... and %d more" % (len(conflicts) - nmax))
    lines.append("(shown as recorded -> now); use another --out for these settings, or "
                 "--rerun-changed to run these cases again with them (their results are replaced)")
    return "\n".join(lines)


def check_consistent(case_dirs, what="analyze"):
    """Refuse (ValueError) a set of case directories whose records differ in a setting other
    than CASE_KEYS; returns the list of cases without a record (for a warning)."""
    groups = []         # [(common record, [dirs])]
    missing = []
    for d in case_dirs:
        s = recorded(d)
        if s is None:
            missing.append(d)
            continue
        common = {k: v for k, v in s.items() if k not in CASE_KEYS}
        for g in groups:
            if not differences(g[0], common):
                g[1].append(d)
                break
        else:
            groups.append((common, [d]))
    if len(groups) > 1:
        a, b = groups[0], groups[1]
        diffs = differences(a[0], b[0])
        raise ValueError(
            "the cases were run with different settings and cannot share one table: %s (%s%s) "
            "vs %s (%s%s) differ in %s; analyze them in separate directories"
            % (os.path.basename(a[1][0]), len(a[1]), " cases" if len(a[1]) > 1 else " case",
               os.path.basename(b[1][0]), len(b[1]), " cases" if len(b[1]) > 1 else " case",
               "; ".join(diffs[:6]) + ("; ..." if len(diffs) > 6 else "")))
    return missing if groups else []


# ---------------------------------------------------------------- the directory lock

LOCK_NAME = ".sphfrac.lock"


def _holder(path):
    try:
        with open(path) as fh:
            return json.load(fh)
    except (OSError, ValueError):
        return {}


def lock_directory(directory, command=None, wait=False, stream=None):
    """Take the exclusive lock of directory (DIR/.sphfrac.lock) and return its open file (keep
    it open while writing into DIR; closing it or the process ending releases it).  Held by
    another process: LockError naming it, or with wait, wait for it (a line on stream)."""
    import fcntl
    path = os.path.join(directory, LOCK_NAME)
    try:
        fh = open(path, "a+")
    except OSError as e:
        raise LockError("cannot create the lock file %s: %s" % (path, e.strerror or e)) from None
    try:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        h = _holder(path)
        who = ("PID %s on %s (started %s: %s)" % (h.get("pid", "?"), h.get("host", "?"),
                                                  h.get("started", "?"),
                                                  " ".join(h.get("command") or []) or "?"))
        if not wait:
            fh.close()
            raise LockError("%s is in use by another sphfrac process, %s; two sweeps writing into "
                            "one directory would overwrite each other's files: wait for it to "
                            "end, use another --out, or give --wait to wait for it"
                            % (directory, who)) from None
        if stream is not None:
            stream.write("sphfrac: %s is in use by %s; waiting for it to end (--wait)\n"
                         % (directory, who))
            stream.flush()
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        except BaseException:
            fh.close()
            raise
    except OSError as e:
        fh.close()
        raise LockError("cannot lock %s: %s" % (path, e.strerror or e)) from None
    fh.seek(0)
    fh.truncate()
    json.dump({"pid": os.getpid(), "host": platform.node(),
               "started": datetime.datetime.now().isoformat(timespec="seconds"),
               "command": list(command or [])}, fh)
    fh.write("\n")
    fh.flush()
    return fh
