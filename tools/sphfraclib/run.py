"""``sphfrac run`` (one tension case) and ``sphfrac plot`` (re-draw a case's images).

``run`` generates the specimen with the fissure generator (in-process), runs
examples/tension/in.tension with the project's LAMMPS (serial or under
mpirun), shows progress with an ETA parsed from the thermo output and writes
into the case directory::

    specimen, specimen.fissures, specimen.csv   the data file (sphfrac fissures)
    log.lammps, lammps.screen                    LAMMPS log and screen output
    stress_strain.csv                            written by the deck
    dump.tension.final.gz (+ dump.tension.N.gz)  OVITO-readable dumps
    stress_strain.png                            MPa vs strain, peak and E-fit range
    pattern_<stage>.png, patterns.png            damage patterns at the load stages
    summary.json                                 results and every parameter (written last)

The data file is called ``specimen`` and LAMMPS runs in the case directory, so
that every case directory has the same layout.
"""

import argparse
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
from . import analysis as an
from . import presets as presets_mod
from . import rocktests
from .errors import UsageError, RunError, NoPeak, Interrupted  # noqa: F401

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
SPECIMEN = "specimen"
NX_MIN = 16
NX_MAX = 4000


#: exit code of 'sphfrac run' for a case without a peak (status no_peak)
EXIT_NO_PEAK = 3


# ---------------------------------------------------------------- helpers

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


def default_every(nx):
    """stress_strain.csv interval: about 500 samples up to the peak at any nx."""
    return max(1, int(round(nx / 20.0)))


def check_scheme(name):
    if name not in presets_mod.NAMES:
        raise UsageError("unknown scheme %r (choose from %s)" % (name, ", ".join(presets_mod.NAMES)))
    return name


def default_nx(nx, dim=2):
    """--nx not given: 200 across the 2D plate (paper resolution), 30 across the 3D cube."""
    if nx is not None:
        return nx
    from . import dfn3d
    return dfn3d.NX3D if dim == 3 else 200


def check_nx(nx, dim=2):
    if dim == 3:
        from . import dfn3d
        return dfn3d.check_nx3d(nx, UsageError)
    if not (NX_MIN <= nx <= NX_MAX):
        raise UsageError("--nx must be between %d and %d (the deck needs %d grip + buffer rows per "
                         "end), got %d" % (NX_MIN, NX_MAX, 6, nx))
    return nx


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


# ---------------------------------------------------------------- specimen

def toughness_mode(pairs):
    """True when the deck variables (list of (name, value)) select the toughness mode
    (-var KIc VALUE, read as the rock tests read it: a positive number)."""
    kic = dict((str(k), str(v)) for k, v in (pairs or [])).get("KIc", "none")
    return rocktests.input_toughness(kic) is not None


def fissure_width_rule(value, pairs):
    """The width of the preset fissures' band of pre-failed particles for 'sphfrac run/sweep'
    --fissure-width VALUE: a number [m] >= 0, or 'auto' (None) = dx/2 in the paper mode (the
    paper's fissures: particles flagged failed) and 0 in the toughness mode (the fissures are
    the pair cuts of their segments / discs alone, so the flaw geometry does not change with
    dx).  Returns (width or None for dx/2, rule text)."""
    if value is None or str(value).strip().lower() == "auto":
        if toughness_mode(pairs):
            return 0.0, "auto: 0 (toughness mode: fissures are pair cuts only)"
        return None, "auto: dx/2 (paper mode: the particles within dx/2 of a fissure start failed)"
    try:
        w = float(value)
    except ValueError:
        raise UsageError("--fissure-width must be a length in m (>= 0) or 'auto', got %r" % value) from None
    if not math.isfinite(w) or w < 0.0:
        raise UsageError("--fissure-width must be a length in m (>= 0) or 'auto', got %r" % value)
    return w, "given: %s m" % repr(w)


def make_specimen(out_dir, scheme, seed, nx, generator=None, dim=2, fissure_width=None):
    """Write out_dir/specimen(.fissures,.csv) with the fissure generator; returns its parameters.
    fissure_width: None = the generator's default dx/2, else the width [m] (0 = pair cuts only)."""
    from . import fissures
    p = argparse.ArgumentParser(add_help=False)
    sub = p.add_subparsers(dest="command")
    fissures.add_parser(sub)
    path = os.path.join(out_dir, SPECIMEN)
    argv = ["fissures", "--preset", scheme, "--seed", str(seed), "--nx", str(nx), "-o", path]
    if dim == 3:
        argv[1:1] = ["--dim", "3"]
    if generator:
        argv += ["--generator", generator]
    if fissure_width is not None:
        argv += ["--fissure-width", repr(float(fissure_width))]
    args = p.parse_args(argv)
    try:
        cfg = fissures.resolve(args)
    except fissures.UsageError as e:
        raise UsageError(str(e)) from None
    try:
        result, texts = fissures.build(cfg)
        fissures.write_atomically([(path + suf, fissures._text_writer(text))
                                   for suf, text in texts.items()])
    except fissures.GenerationError as e:
        raise RunError("specimen generation failed: %s" % e) from None
    keep = ("preset", "generator", "a", "c", "M", "seed", "paper_eq11", "nx", "ny", "dx",
            "width", "height", "rho", "fissure_width", "number", "length_mean", "length_sigma",
            "length_min", "length_max", "angle_dist", "angle_mean", "angle_sigma", "min_dist",
            "edge_dist", "gen_margin", "center_dist")
    if dim == 3:
        from . import dfn3d
        keep = dfn3d.SPECIMEN_KEYS
    info = {k: cfg[k] for k in keep if k in cfg}
    for k in ("p32_specimen", "p32_generation"):
        if k in result:
            info[k] = result[k]
    info.update(natoms=result["natoms"], nfissures=result["nfissures"],
                nfissure_particles=result["nfissure_particles"], dropped=result["dropped"],
                tool="sphfrac fissures %s" % __version__, argv=portable_argv(argv[1:], out_dir))
    return info


def copy_specimen(src, out_dir):
    """Copy a user data file (and FILE.fissures / FILE.csv) to out_dir/specimen."""
    if not os.path.isfile(src):
        raise UsageError("--data %s: no such file" % src)
    dst = os.path.join(out_dir, SPECIMEN)
    for suf in ("", ".fissures", ".csv"):
        s = src + suf
        if os.path.isfile(s) and os.path.abspath(s) != os.path.abspath(dst + suf):
            shutil.copyfile(s, dst + suf)
        elif suf and not os.path.isfile(s) and os.path.isfile(dst + suf) \
                and os.path.abspath(src) != os.path.abspath(dst):
            os.unlink(dst + suf)        # stale segment file of an earlier specimen
    from .check import header_fields
    with open(dst, errors="replace") as fh:
        next(fh, None)                  # the title line
        header = header_fields(fh)
    info = {"source": rel_path(src, out_dir), "header": header}
    for k in ("nx", "ny", "seed", "natoms", "nfissures", "nfissure_particles"):
        if k in header:
            try:
                info[k] = int(header[k])
            except ValueError:
                pass
    for k in ("preset", "generator"):
        if k in header:
            info[k] = header[k]
    return info


# ---------------------------------------------------------------- progress

class Progress:
    """Parses thermo lines (Step Time v_strain v_stress v_peak v_nt v_ns CPULeft) and shows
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
        peak = vals.get("v_peak", stress)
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


# ---------------------------------------------------------------- one case

def case_name(scheme, seed, nx):
    return "%s_s%d_nx%d" % (scheme, seed, nx)


def run_case(cfg, progress=True, stream=None):
    """Run one case.  cfg keys: out, scheme | data, seed, nx, np, lmp, mpirun, vars (list of
    (name, value)), dumpevery, generator, deck, command (argv of the tool, for the record).
    Returns the summary dict (also written to out/summary.json)."""
    t_start = time.time()
    stream = stream or sys.stderr
    if interrupted_flag.is_set():
        raise Interrupted("interrupted (%s) before the case started" % interrupt_name[0])
    out = os.path.abspath(cfg["out"])
    deck = os.path.abspath(cfg.get("deck") or DECK)
    if not os.path.isfile(deck):
        raise RunError("deck %s not found" % deck)
    lmp = find_lmp(cfg.get("lmp"))
    np_ = int(cfg.get("np") or 1)
    if np_ < 1:
        raise UsageError("--np must be >= 1, got %d" % np_)
    prefix = mpi_prefix(np_, cfg.get("mpirun") or "mpirun")
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise RunError("cannot create output directory %s: %s" % (out, e.strerror or e)) from None
    # stale results of an earlier attempt
    for f in os.listdir(out):
        if f in ("summary.json", "stress_strain.csv", "log.lammps", "lammps.screen") or \
                (f.startswith("dump.tension.") and f.endswith(".gz")) or \
                (f.startswith("pattern") and f.endswith(".png")):
            os.unlink(os.path.join(out, f))

    scheme = cfg.get("scheme")
    dim = int(cfg.get("dim") or 2)
    if cfg.get("data"):
        spec = copy_specimen(cfg["data"], out)
        if spec["header"].get("dim") == "3":
            dim = 3         # the data file says so (discs or an extruded slab)
        nx = spec.get("nx", cfg.get("nx") or default_nx(None, dim))
        seed = spec.get("seed")
    else:
        check_scheme(scheme)
        nx = check_nx(int(default_nx(cfg.get("nx"), dim)), dim)
        seed = int(cfg["seed"])
        fw, fw_rule = fissure_width_rule(cfg.get("fissure_width"), cfg.get("vars"))
        spec = make_specimen(out, scheme, seed, nx, cfg.get("generator"), dim, fissure_width=fw)
        spec["fissure_width_rule"] = fw_rule

    # the specimen is checked before LAMMPS reads it (LAMMPS crashes on a cut Kappa section)
    from . import check as checkmod
    try:
        spec_info, problems = checkmod.check_data(os.path.join(out, SPECIMEN))
    except checkmod.CheckError as e:
        raise RunError(str(e)) from None
    if problems:
        raise RunError("the specimen data file has %d problem(s) (see 'sphfrac check'):\n%s"
                       % (len(problems), checkmod.format_problems(problems)))
    warnings = []
    if cfg.get("data") and spec_info["fissure_file"] is None:
        w = ("no fissure segment file %s.fissures next to --data %s: the run has no pair cuts "
             "(fissures act only through their kappa-0 particles; results differ from a run with "
             "the segment file)" % (rel_path(cfg["data"], out), rel_path(cfg["data"], out)))
        warnings.append(w)
        stream.write("sphfrac run: WARNING: %s\n" % w)
        stream.flush()

    defaults = deck_defaults(deck)
    try:
        check_var_names(cfg.get("vars") or [], deck)
    except UsageError:
        raise
    dumpevery = int(cfg.get("dumpevery") or 0)
    every = default_every(nx)
    dvars = {"data": SPECIMEN, "nx": str(nx), "dumpevery": str(dumpevery), "every": str(every),
             "thermoevery": str(10 * every)}
    if dim == 3:
        dvars["dim"] = "3"
    user_vars = [(str(k), str(v)) for k, v in (cfg.get("vars") or [])]
    for k, v in user_vars:
        dvars[k] = v
    if dvars["data"] != SPECIMEN:
        raise UsageError("--var data is set by sphfrac run (use --data FILE)")
    allvars = dict(defaults)
    allvars.update(dvars)

    cmd, cmd_str = lammps_command(prefix, lmp, deck, dvars)
    small = rocktests.small_specimen_warning("tension", spec, allvars)
    if small:
        warnings.append(small)
        stream.write("sphfrac run: WARNING: %s\n" % small)
        stream.flush()

    def _num(name, fallback):
        try:
            return float(allvars.get(name, fallback))
        except ValueError:
            return fallback
    eps_peak = _num("sigt", 1e6) / _num("E", 17e9)
    label = case_name(scheme, seed, nx) if not cfg.get("data") else os.path.basename(cfg["data"])
    prog = Progress(label, eps_peak, _num("stopfrac", 0.05), stream=stream, enabled=progress)

    lmp_warnings = []
    rc, done_line, lmp_wall = launch_lammps(cmd, out, prog, lambda why: mark_interrupted(out, cfg, why),
                                            warnings=lmp_warnings)
    report_lammps_warnings(lmp_warnings, warnings, stream)
    if rc != 0 or done_line is None:
        raise lammps_failure(rc, out, cmd_str)

    done = parse_done(done_line)
    ss = an.read_stress_strain(os.path.join(out, "stress_strain.csv"))
    res = an.analyze_curve(ss)
    no_load = no_load_reason(res)
    no_peak = None
    if not no_load:
        nnew = res.get("n_tensile", int(done.get("tensile", 0))) + res.get("n_shear", int(done.get("shear", 0)))
        stopfrac = _num("stopfrac", 0.05)
        kind = an.peak_check(ss["stress"], nnew, stopfrac, done.get("stopped"))
        if kind:
            lim = done.get("maxstrain", allvars.get("maxstrain"))
            no_peak = an.no_peak_reason(kind, float(ss["stress"][-1]), res["peak_stress_Pa"],
                                        hard_stop_text("maxstrain", lim, allvars.get("maxstrain"),
                                                       "grip strain", "20 sigt/E"), stopfrac)
            warnings.append("no peak: " + no_peak)
            stream.write("sphfrac run: WARNING: no peak: %s\n" % no_peak)
            stream.flush()

    summ = {
        "tool": "sphfrac run %s" % __version__,
        "status": "failed" if no_load else ("no_peak" if no_peak else "ok"),
        "failure_reason": no_load,
        "no_peak_reason": no_peak,
        "warnings": warnings,
        "fissure_file": rel_path(spec_info["fissure_file"], out) if spec_info["fissure_file"] else None,
        "scheme": scheme if not cfg.get("data") else spec.get("preset"),
        "scheme_description": (scheme_descriptions(dim).get(scheme) if not cfg.get("data")
                               else None),
        "dim": dim,
        "seed": seed,
        "nx": nx,
        "np": np_,
        "generator": spec.get("generator"),
        "data_file": SPECIMEN,
        "specimen": spec,
    }
    summ.update({k: res[k] for k in ("E_Pa", "E_GPa", "E_fit_range", "peak_stress_Pa",
                                     "peak_stress_MPa", "strain_at_peak", "time_at_peak_s",
                                     "final_strain", "final_time_s", "nsamples")})
    if "E_gauge_Pa" in res:    # decks that write the extensometer column
        summ["E_gauge_Pa"] = res["E_gauge_Pa"]
        summ["E_gauge_GPa"] = res["E_gauge_GPa"]
    summ["n_tensile"] = res.get("n_tensile", int(done.get("tensile", 0)))
    summ["n_shear"] = res.get("n_shear", int(done.get("shear", 0)))
    summ["n_failed"] = res.get("n_failed")
    summ["n_fissure_particles"] = res.get("n_fissure")
    summ["stages"] = res["stages"]
    summ["lammps_done"] = done
    # paths as seen from the case directory (where LAMMPS ran): no absolute paths in the record
    rec = {lmp: rel_path(cfg.get("lmp") or lmp, out, keep_bare=True), deck: rel_path(deck, out)}
    if prefix:
        rec[prefix[0]] = rel_path(cfg.get("mpirun") or "mpirun", out, keep_bare=True)
    rec_cmd = [rec.get(c, c) for c in cmd]
    summ["lammps"] = {"executable": rec[lmp], "deck": rec[deck], "command": rec_cmd,
                      "command_line": " ".join(_quote(c) for c in rec_cmd),
                      "cwd": ".", "var_overrides": dict(user_vars), "variables": allvars,
                      "wall_time_s": lmp_wall}
    summ["command"] = portable_argv(cfg.get("command"), out)
    summ["machine"] = machine_info()
    summ["date"] = datetime.datetime.now().isoformat(timespec="seconds")
    summ["images"] = [os.path.basename(p) for p in plot_case_any(out, res, summ)]
    if no_peak:
        withhold_strength(summ, TENSION_STRENGTH_KEYS, res["peak_stress_Pa"])
    summ["wall_time_s"] = time.time() - t_start
    from . import casesettings      # what sweep compares before it counts the case as done
    summ["settings"] = casesettings.tension_settings(cfg, out)
    write_json(os.path.join(out, "summary.json"), summ)
    if no_load:
        raise RunError("the run carried no load (%s); marked failed in %s"
                       % (no_load, os.path.join(out, "summary.json")))
    if no_peak:
        raise NoPeak("no peak: %s; marked no_peak in %s" % (no_peak, os.path.join(out, "summary.json")))
    return summ


#: the results of a tension case that are its strength (withheld without a peak)
TENSION_STRENGTH_KEYS = ("peak_stress_Pa", "peak_stress_MPa", "strain_at_peak", "time_at_peak_s")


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


def no_load_reason(res):
    """None if the specimen carried load, else why not (an all-failed specimen, a data file
    without kappa, ...): peak stress not above zero, or no finite modulus."""
    peak = res.get("peak_stress_Pa")
    E = res.get("E_Pa")
    if peak is None or not math.isfinite(peak) or peak <= 0.0:
        return "peak stress %s Pa" % peak
    if E is None or not math.isfinite(E) or E <= 0.0:
        return "no finite Young's modulus from the stress-strain curve (E = %s)" % E
    return None


# ---------------------------------------------------------------- interrupts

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
    return cmd, " ".join(_quote(c) for c in cmd)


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


def scheme_descriptions(dim):
    if dim == 3:
        from . import dfn3d
        return dfn3d.DESCRIPTIONS3D
    return presets_mod.DESCRIPTIONS


def plot_case_any(case_dir, res, summ):
    """2D or 3D images of a case (3D: summary dim 3, or a final dump with a z column)."""
    from . import plotting
    dim = (summ or {}).get("dim")
    if dim is None:
        dpath = os.path.join(case_dir, "dump.tension.final.gz")
        try:
            import gzip
            with gzip.open(dpath, "rt") as fh:
                for line in fh:
                    if line.startswith("ITEM: ATOMS"):
                        dim = 3 if " z " in line + " " else 2
                        break
        except (OSError, EOFError):
            dim = 2
    if dim == 3:
        from . import plot3d
        return plot3d.plot_case3d(case_dir, res, summ)
    return plotting.plot_case(case_dir, res, summ)


def _quote(s):
    if re.match(r"^[\w@%+=:,./-]+$", s):
        return s
    return "'" + s.replace("'", "'\"'\"'") + "'"


# ---------------------------------------------------------------- command line

def add_common_run_options(p):
    p.add_argument("--dim", type=int, choices=(2, 3), default=2,
                   help="2: the 0.6 m plate (default); 3: the 0.3 m cube with disc fissures "
                        "(3D presets, see 'sphfrac fissures --dim 3 --list-presets')")
    p.add_argument("--nx", type=int,
                   help="particles across the 0.6 m plate (default 200 = paper resolution) or "
                        "the 0.3 m cube (default 30)")
    p.add_argument("--np", type=int, default=1, metavar="P",
                   help="MPI ranks per run (default 1 = serial, no mpirun)")
    p.add_argument("--lmp", default=DEFAULT_LMP,
                   help="LAMMPS executable (default %s)" % DEFAULT_LMP)
    p.add_argument("--mpirun", default="mpirun", help="MPI launcher for --np > 1 (default mpirun)")
    p.add_argument("--deck", default=DECK, help="LAMMPS input (default examples/tension/in.tension)")
    p.add_argument("--generator", help="LCG constant set for the fissure generator "
                                       "(default: the generator's default)")
    p.add_argument("--dumpevery", type=int, default=0, metavar="N",
                   help="also dump every N steps (default 0: only dump.tension.final.gz, from "
                        "which the patterns at all load stages are drawn)")
    p.add_argument("--var", nargs=2, action="append", metavar=("NAME", "VALUE"), default=[],
                   help="forward '-var NAME VALUE' to the deck (repeatable), e.g. --var sigt 2e6")
    p.add_argument("--fissure-width", metavar="W|auto", default="auto",
                   help="tension presets: particles within W [m] of a fissure start failed; 0 = "
                        "the fissures are pair cuts only (default auto: dx/2 in the paper mode, "
                        "0 in the toughness mode --var KIc VALUE, so that the flaws do not "
                        "change with dx; see doc/toughness.rst)")


def add_parser(subparsers):
    p = subparsers.add_parser(
        "run", prog="sphfrac run",
        help="generate a specimen, run the tension deck, write curves, patterns, summary.json",
        description="Generate a specimen (fissure scheme + seed, or --data FILE), run "
                    "examples/tension/in.tension with the project's LAMMPS and write into "
                    "--out DIR: specimen, stress_strain.csv, dumps, stress_strain.png, "
                    "pattern_*.png, patterns.png and summary.json.")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--scheme", help="fissure scheme: %s" % ", ".join(presets_mod.NAMES))
    src.add_argument("--data", metavar="FILE",
                     help="use this data file (from 'sphfrac fissures') instead of a scheme")
    p.add_argument("--seed", type=int, default=1, help="generator seed (default 1)")
    add_test_argument(p)
    add_common_run_options(p)
    p.add_argument("--out", metavar="DIR", help="case directory (required)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress line")
    rocktests.add_test_options(p)
    p.set_defaults(handler=handle, subparser=p, nx=None)

    q = subparsers.add_parser(
        "plot", prog="sphfrac plot", help="re-draw the images of one case directory",
        description="Re-draw stress_strain.png, pattern_*.png and patterns.png of a case "
                    "directory from its stress_strain.csv and dump.tension.final.gz.")
    q.add_argument("case_dir", metavar="CASE_DIR")
    q.set_defaults(handler=handle_plot, subparser=q)


def add_test_argument(p):
    p.add_argument("--test", choices=("tension",) + rocktests.TESTS, default="tension",
                   help="tension (default: the paper's plate between grips), brazilian (disc), "
                        "ucs (uniaxial compression), scb (semi-circular bend); see doc/tools_run.rst")


def check_fissure_width_args(args):
    """--fissure-width of run / sweep: a valid value, and only where a preset is drawn."""
    fw = getattr(args, "fissure_width", "auto")
    fissure_width_rule(fw, args.var)      # refuses a bad value before anything runs
    if str(fw).strip().lower() != "auto":
        if getattr(args, "data", None):
            raise UsageError("--fissure-width applies to --scheme presets; the data file of --data "
                             "already fixes its fissure particles (give --fissure-width to "
                             "'sphfrac fissures' instead)")
        if getattr(args, "test", "tension") != "tension":
            raise UsageError("--fissure-width applies to --test tension presets, not to --test %s"
                             % args.test)


def validate_common(args):
    args.nx = default_nx(args.nx, args.dim)
    if args.np < 1:
        raise UsageError("--np must be >= 1, got %d" % args.np)
    if args.dumpevery < 0:
        raise UsageError("--dumpevery must be >= 0, got %d" % args.dumpevery)
    check_fissure_width_args(args)
    for name, _ in args.var:
        if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
            raise UsageError("--var: bad variable name %r" % name)
        if name == "data":
            raise UsageError("--var data is set by sphfrac run (use --data FILE)")
    check_var_names(args.var, getattr(args, "deck", None) or DECK)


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


def handle(args, parser):
    if args.test != "tension":
        return rocktests.handle_run(args, parser)
    if args.nx is None:
        args.nx = 200
    try:
        if not args.out:
            raise UsageError("--out DIR is required")
        if not args.scheme and not args.data:
            raise UsageError("give --scheme NAME (%s) or --data FILE" % ", ".join(presets_mod.NAMES))
        validate_common(args)
        if args.scheme:
            check_scheme(args.scheme)
            check_nx(args.nx, args.dim)
    except UsageError as e:
        parser.error(str(e))
    cfg = {"out": args.out, "scheme": args.scheme, "data": args.data, "seed": args.seed,
           "nx": args.nx, "np": args.np, "lmp": args.lmp, "mpirun": args.mpirun,
           "deck": args.deck, "generator": args.generator, "dumpevery": args.dumpevery,
           "vars": args.var, "command": ["sphfrac"] + sys.argv[1:], "dim": args.dim,
           "fissure_width": args.fissure_width}
    install_signal_handlers()
    try:
        s = run_case(cfg, progress=not args.quiet)
    except UsageError as e:
        parser.error(str(e))
    except Interrupted as e:
        sys.stderr.write("sphfrac run: %s\n" % e)
        return exit_code_of(e)
    except NoPeak as e:
        return report_no_peak(args.out, e)
    except (RunError, an.AnalysisError) as e:
        sys.stderr.write("sphfrac run: error: %s\n" % e)
        return 1
    eg = s.get("E_gauge_GPa")
    sys.stdout.write("sphfrac run: %s done in %.1f s: E = %.3f GPa (fit %d samples%s), peak %.4f MPa "
                     "at strain %.4g, %d tensile / %d shear failures -> %s\n"
                     % (os.path.basename(os.path.abspath(args.out)), s["wall_time_s"],
                        s["E_GPa"] if s["E_GPa"] is not None else float("nan"),
                        s["E_fit_range"]["npoints"],
                        "; gauge E = %.3f GPa" % eg if eg is not None else "",
                        s["peak_stress_MPa"], s["strain_at_peak"],
                        s["n_tensile"], s["n_shear"], os.path.join(args.out, "summary.json")))
    for w in s.get("warnings") or []:
        sys.stdout.write("sphfrac run: WARNING: %s\n" % w)
    return 0


def report_no_peak(out, exc):
    """'sphfrac run' of a case without a peak: the message on stderr, exit code EXIT_NO_PEAK."""
    sys.stderr.write("sphfrac run: %s: NO PEAK (status no_peak, exit code %d): the run ended before "
                     "the load passed its peak, so no strength is reported (the warning above says "
                     "why; %s)\n" % (os.path.basename(os.path.abspath(out)), EXIT_NO_PEAK,
                                      os.path.join(out, "summary.json")))
    return EXIT_NO_PEAK


def handle_plot(args, parser):
    d = args.case_dir
    if not os.path.isdir(d):
        parser.error("%s is not a directory" % d)
    summ = {}
    if os.path.isfile(os.path.join(d, "summary.json")):
        try:
            summ = read_json(os.path.join(d, "summary.json"))
        except (OSError, ValueError):
            summ = {}
    try:
        if summ.get("test") in rocktests.TESTS:
            files = rocktests.replot_case(d)
        else:
            files = plot_case_any(d, None, summ)
    except an.AnalysisError as e:
        sys.stderr.write("sphfrac plot: error: %s\n" % e)
        return 1
    sys.stdout.write("sphfrac plot: wrote %s\n" % ", ".join(os.path.basename(f) for f in files))
    return 0
