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

import math
import os
import shutil
import sys
import time

from . import __version__
from . import analysis as an
from . import check as checkmod
from .specimen import discs3d as dfn3d
from .specimen import fissures2d as fissures
from .faces import summary_keys as face_summary_keys
from .hetero import summary_keys as hetero_summary_keys
from .runoptions import (  # noqa: F401
    EXIT_NO_PEAK, add_common_run_options, add_test_argument, check_fissure_width_args,
    validate_common, report_no_peak)
from .caseparams import (  # noqa: F401
    SPECIMEN, NX_MIN, NX_MAX, default_every, check_scheme, default_nx, check_nx, toughness_mode,
    fissure_width_rule, scheme_descriptions, small_specimen_warning)
from .errors import GenerationError, Interrupted, NoPeak, RunError, UsageError  # noqa: F401
from .specimen.datafile import write_texts
# the launching layer, re-exported here under the names the callers of run used
from .lammps import (  # noqa: F401
    TOOLS_DIR, REPO, DECK, DEFAULT_LMP, BUILD_HINT, deck_defaults, machine_info, find_lmp,
    mpi_prefix, last_error, write_json, read_json, Progress, fmt_seconds, withhold_strength,
    parse_done, hard_stop_text, Terminated, interrupted_flag, interrupt_name, register_child,
    unregister_child, stop_child, stop_all_children, MPI_JOB_PREFIXES, MPI_JOB_NAMES,
    child_environment, lammps_command, lammps_warning, report_lammps_warnings, launch_lammps,
    lammps_failure, mark_interrupted, install_signal_handlers, exit_code_of, PATH_OPTIONS,
    rel_path, portable_argv, quote, check_var_names, run_deck, lammps_record, run_keys)


# ---------------------------------------------------------------- helpers


# ---------------------------------------------------------------- specimen


def make_specimen(out_dir, scheme, seed, nx, generator=None, dim=2, fissure_width=None):
    """Write out_dir/specimen(.fissures,.csv) with the fissure generator; returns its parameters.
    fissure_width: None = the generator's default dx/2, else the width [m] (0 = pair cuts only)."""
    path = os.path.join(out_dir, SPECIMEN)
    params = {"preset": scheme, "seed": int(seed), "nx": int(nx), "output": path}
    # the same specimen from the command line (recorded in summary.json)
    argv = ["fissures", "--preset", scheme, "--seed", str(seed), "--nx", str(nx), "-o", path]
    if dim == 3:
        argv[1:1] = ["--dim", "3"]
        params["dim"] = 3
    if generator:
        argv += ["--generator", generator]
        params["generator"] = generator
    if fissure_width is not None:
        argv += ["--fissure-width", repr(float(fissure_width))]
        params["fissure_width"] = float(fissure_width)
    cfg = fissures.config(**params)
    try:
        result, texts = fissures.build(cfg)
        write_texts(path, texts)
    except GenerationError as e:
        raise RunError("specimen generation failed: %s" % e) from None
    keep = ("preset", "generator", "a", "c", "M", "seed", "paper_eq11", "nx", "ny", "dx",
            "width", "height", "rho", "fissure_width", "number", "length_mean", "length_sigma",
            "length_min", "length_max", "angle_dist", "angle_mean", "angle_sigma", "min_dist",
            "edge_dist", "gen_margin", "center_dist")
    if dim == 3:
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
    with open(dst, errors="replace") as fh:
        next(fh, None)                  # the title line
        header = checkmod.header_fields(fh)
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
    small = small_specimen_warning("tension", spec, allvars)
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

    done, lmp_wall = run_deck(cmd, cmd_str, out, prog, lambda why: mark_interrupted(out, cfg, why),
                              warnings, stream)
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
    summ.update(hetero_summary_keys(out, allvars))
    summ.update(face_summary_keys(allvars))
    # paths as seen from the case directory (where LAMMPS ran): no absolute paths in the record
    summ.update(run_keys(done, cmd, lmp, deck, prefix, out, cfg.get("lmp"), cfg.get("mpirun"), user_vars,
                         allvars, lmp_wall, cfg.get("command")))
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
