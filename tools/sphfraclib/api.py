"""The Python API of sphfraclib: build a specimen, run a load case, sweep, analyse and plot
without the command line (doc/python_api.rst; example: examples/python/api_example.py).

    import sys; sys.path.insert(0, "tools")          # the directory that holds sphfraclib
    from sphfraclib import api

    spec = api.make_specimen("runs/A2.data", preset="A2", seed=1, nx=60)
    summ = api.run_case("runs/A2_s1", data=spec.path)            # tension (the default test)
    files = api.plot("runs/A2_s1")

Each function takes the options of the matching ``sphfrac`` sub-command as keywords (the option's
name with ``_`` for ``-``: ``--fissure-width`` is ``fissure_width``, ``--var sigt 2e6`` is
``vars=[("sigt", "2e6")]``) and checks them as the command line does.  Everything the library
refuses or cannot do is a :class:`~sphfraclib.errors.SphfracError` (bad input: ``UsageError``; a
failed run: ``RunError``, a run without a peak: ``NoPeak`` after summary.json is written).

The functions write the same files as the command line (byte-identical data files, the same
summary.json keys) and call the same library functions as the CLI handlers do: fissures.resolve /
build for the specimen, run.run_case (tension) and rocktests.run_case (brazilian, ucs, scb) for a
case, engine.split_done / engine.analyze for a sweep.
"""

import os
import sys
import types
from dataclasses import dataclass, field

from . import analysis
from . import cases as casesmod
from . import presets
from . import casesettings
from . import engine
from .specimen import fissures2d as fissures
from . import lammps
from . import rocktests
from . import run as tension
from .caseparams import TESTS, check_nx, check_scheme, default_nx, fissure_width_rule
from .errors import Interrupted, UsageError
from .specimen.datafile import text_writer, write_atomically

__all__ = ["Specimen", "make_specimen", "run_case", "sweep", "analyze", "plot", "read_case",
           "rock_options", "ALL_TESTS"]

#: the load cases: the tension plate and the rock tests
ALL_TESTS = ("tension",) + TESTS

#: options of 'sphfrac run --test brazilian|ucs|scb' and their defaults (the rock-test options,
#: the fissures of a ucs prism, and the LAMMPS options besides the ones run_case names)
ROCK_DEFAULTS = {
    "scheme": None, "seed": 1, "nx": None, "generator": None, "fissure_list": None,
    "diameter": None, "flat_angle": None, "lattice_angle": None, "loading": None, "width": None,
    "height": None, "flaw": None,
    "radius": None, "notch": None, "span": None, "roller": None, "rho": 2600.0,
}


@dataclass
class Specimen:
    """A specimen written by make_specimen: its data file and what the generator reports."""
    path: str                   #: the LAMMPS data file (FILE.fissures and FILE.csv beside it)
    test: str                   #: tension (the fissure generator) or the rock test
    natoms: int
    nfissures: int
    nfissure_particles: int
    warnings: list = field(default_factory=list)
    config: dict = field(default_factory=dict)   #: the generator's parameters, resolved


def rock_options(test, **given):
    """The namespace of rock-test options that rocktests.build_specimen / run_case read: the
    defaults of ROCK_DEFAULTS updated with `given`, checked like 'sphfrac run --test TEST'."""
    if test not in TESTS:
        raise UsageError("unknown rock test %r (choose from %s)" % (test, ", ".join(TESTS)))
    unknown = sorted(set(given) - set(ROCK_DEFAULTS) - {"np", "lmp", "mpirun", "var",
                                                          "dumpevery", "deck", "out"})
    if unknown:
        raise UsageError("unknown option%s of --test %s: %s" % ("s" if len(unknown) > 1 else "",
                                                              test, ", ".join(unknown)))
    opts = dict(ROCK_DEFAULTS, test=test, np=1, lmp=None, mpirun="mpirun", var=[], dumpevery=0)
    opts.update(given)
    ns = types.SimpleNamespace(**opts)
    rocktests.check_args(test, ns)
    if ns.scheme:
        check_scheme(ns.scheme)
    return ns


def make_specimen(path, test="tension", png=None, **params):
    """Write a specimen and return its :class:`Specimen`.

    test "tension" (default): the fissure generator of 'sphfrac fissures' with its options as
    keywords (``preset``, ``seed``, ``nx``, ``dim=3`` for discs, ``fissure_list``, ...; see
    specimen.parameters.FISSURE_DEFAULTS); png: also a preview image.  test "brazilian", "ucs"
    or "scb": the rock-test specimen of 'sphfrac specimen' (options of rock_options)."""
    if test != "tension":
        if png is not None:
            raise UsageError("png: a preview is drawn for the fissure generator's specimens only")
        args = rock_options(test, **params)
        info = rocktests.build_specimen(test, args, path)
        return Specimen(path=path, test=test, natoms=info["natoms"], nfissures=info["nfissures"],
                        nfissure_particles=info["nfissure_particles"], config=info)
    cfg = fissures.config(output=path, png=png, **params)
    result, texts = fissures.build(cfg)
    outputs = [(path + suffix, text_writer(text)) for suffix, text in texts.items()]
    if png:
        outputs.append((png, lambda p: fissures.write_png(p, cfg, result)))
    write_atomically(outputs)
    return Specimen(path=path, test=test, natoms=result["natoms"], nfissures=result["nfissures"],
                    nfissure_particles=result["nfissure_particles"],
                    warnings=list(cfg.get("warnings") or []) + list(result.get("warnings") or []),
                    config=cfg)


def _tension_config(out, scheme, data, seed, nx, dim, np, lmp, mpirun, deck, generator,
                    dumpevery, vars, fissure_width, command):
    if (scheme is None) == (data is None):
        raise UsageError("give a scheme (%s) or data (a data file), not both"
                         % ", ".join(presets.NAMES))
    vars = [(str(k), str(v)) for k, v in (vars or [])]
    nx = default_nx(nx, dim)
    if scheme is not None:
        check_scheme(scheme)
        check_nx(int(nx), dim)
    elif str(fissure_width).strip().lower() != "auto":
        raise UsageError("fissure_width applies to scheme presets; a data file already fixes its "
                         "fissure particles")
    fissure_width_rule(fissure_width, vars)
    lammps.check_var_names(vars, deck or lammps.DECK)
    return {"out": out, "scheme": scheme, "data": data, "seed": seed, "nx": nx, "np": np,
            "lmp": lmp, "mpirun": mpirun, "deck": deck, "generator": generator,
            "dumpevery": dumpevery, "vars": vars, "command": command, "dim": dim,
            "fissure_width": fissure_width}


def run_case(out, test="tension", scheme=None, data=None, seed=1, nx=None, dim=2, np=1, lmp=None,
             mpirun="mpirun", deck=None, generator=None, dumpevery=0, vars=None,
             fissure_width="auto", progress=True, command=None, **rock):
    """Run one case into the directory out (generate or copy the specimen, run LAMMPS, analyse,
    plot) and return its summary.json as a dict.

    tension: scheme (a fissure preset, generated with seed and nx; dim 3: the cube with discs) or
    data (a data file of make_specimen / 'sphfrac fissures').  brazilian, ucs, scb: the rock
    test's options as keywords (rock_options; scheme only for ucs).  vars: [(name, value)] deck
    variables; progress: the status line on stderr; command: the command line to record."""
    if test == "tension":
        if rock:
            raise UsageError("rock-test options %s apply to brazilian, ucs or scb"
                             % ", ".join(sorted(rock)))
        cfg = _tension_config(out, scheme, data, seed, nx, dim, np, lmp, mpirun, deck, generator,
                              dumpevery, vars, fissure_width, command)
        return tension.run_case(cfg, progress=progress)
    if data is not None or dim != 2 or str(fissure_width).strip().lower() != "auto":
        raise UsageError("data, dim and fissure_width apply to the tension test only")
    args = rock_options(test, scheme=scheme, seed=seed, nx=nx, np=np, lmp=lmp, mpirun=mpirun,
                        generator=generator, dumpevery=dumpevery,
                        var=[(str(k), str(v)) for k, v in (vars or [])], **rock)
    lammps.check_var_names(args.var, deck or rocktests.deck_path(test))
    return rocktests.run_case(test, args, out, progress=progress, command=command)


def sweep(out, schemes=("intact",), seeds=(1,), test="tension", nx=None, jobs=1, figures=True,
          rerun_changed=False, progress=False, stream=None, **options):
    """Run every scheme x seed (intact: the first seed only; brazilian and scb: one specimen)
    into out/<case>/, `jobs` cases at a time, skipping the cases done already with the same
    settings, on the engine of 'sphfrac sweep' (engine.split_done, engine.run_cases), then
    analyse the directory.  options: those of run_case.  A case that fails or has no peak is
    reported on stream ('[k/n] CASE: FAILED: ...') and left out of the tables.  Returns
    analyze(out, test)."""
    stream = stream or sys.stderr
    os.makedirs(out, exist_ok=True)
    cases = []
    if test == "tension":
        nx = default_nx(nx, options.get("dim", 2))
        for s in schemes:
            for seed in (list(seeds)[:1] if s == "intact" else seeds):
                d = os.path.join(out, tension.case_name(s, seed, nx))
                cfg = _tension_config(d, s, None, seed, nx, options.get("dim", 2),
                                      options.get("np", 1), options.get("lmp"),
                                      options.get("mpirun", "mpirun"), options.get("deck"),
                                      options.get("generator"), options.get("dumpevery", 0),
                                      options.get("vars"), options.get("fissure_width", "auto"),
                                      options.get("command"))
                cases.append((d, casesettings.tension_settings(cfg, d), cfg))
    else:
        rock = {k: v for k, v in options.items() if k in ROCK_DEFAULTS}
        for s in schemes:
            if s and test == "ucs":
                check_scheme(s)
        args = rock_options(test, nx=nx, np=options.get("np", 1), lmp=options.get("lmp"),
                            mpirun=options.get("mpirun", "mpirun"),
                            var=[(str(k), str(v)) for k, v in (options.get("vars") or [])],
                            dumpevery=options.get("dumpevery", 0), **rock)
        cases = rocktests.sweep_cases(test, args, list(schemes), list(seeds), out, options.get("command"))
    todo, _done = engine.split_done(cases, out, rerun_changed)

    def run_one(cfg):
        return "%s: %s" % (casesmod.case_label(cfg), casesmod.run_config(cfg, progress=progress)["status"])

    _failed, interrupted = engine.run_cases(todo, run_one, casesmod.case_label, jobs, stream)
    if interrupted:
        raise Interrupted("sweep %s interrupted; the running cases are marked interrupted" % out)
    return analyze(out, test, figures=figures, stream=stream)


def analyze(root, test="tension", figures=True, stream=None):
    """Tables of the finished cases under root, as 'sphfrac analyze' writes them.  tension:
    (rows, table) and DIR/summary.csv, summary.md and the figures; a rock test: the rows of
    DIR/summary_<test>.csv and .md."""
    stream = stream or sys.stdout
    if test == "tension":
        return engine.analyze(root, out_stream=stream, figures=figures)
    if test not in TESTS:
        raise UsageError("unknown test %r (choose from %s)" % (test, ", ".join(ALL_TESTS)))
    return rocktests.analyze_dir(root, test, stream=stream)


def read_case(case_dir):
    """(summary.json dict, curve) of a finished case: the curve is the dict of stress_strain.csv
    columns (tension) or load.csv (rock tests) as numpy arrays."""
    summ = lammps.read_json(os.path.join(case_dir, "summary.json"))
    name = "load.csv" if summ.get("test") in TESTS else "stress_strain.csv"
    return summ, analysis.read_stress_strain(os.path.join(case_dir, name))


def plot(case_dir):
    """Re-draw the images of a finished case directory (as 'sphfrac plot'); returns their paths."""
    summ = {}
    path = os.path.join(case_dir, "summary.json")
    if os.path.isfile(path):
        try:
            summ = lammps.read_json(path)
        except (OSError, ValueError):
            summ = {}
    if summ.get("test") in TESTS:
        return rocktests.replot_case(case_dir)
    return tension.plot_case_any(case_dir, None, summ)
