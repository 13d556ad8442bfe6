"""The load cases on the sweep engine: for each test how the config of one case runs, the line
of a finished case, and the tables of a sweep directory.  The engine (engine.py) and the
scheduler (slurm.py) take these as functions; this module joins them to the cases: tension
(run.py) and the rock tests brazilian, ucs, scb (rocktests.py).
"""

import os

from . import engine
from . import rocktests
from . import run as tension


def test_of(cfg):
    """The test of a case config ('tension' for the configs of tension cases, which name none)."""
    return cfg.get("test") or "tension"


def run_config(cfg, progress=False):
    """Run one case from its config (run.run_case's dict or rocktests.case_config); returns its
    summary.json dict."""
    if test_of(cfg) == "tension":
        return tension.run_case(cfg, progress=progress)
    return rocktests.run_config(cfg, progress=progress)


def case_label(cfg):
    """The name of a case: its directory's."""
    return os.path.basename(os.path.normpath(cfg["out"]))


def case_message(cfg, summ):
    """'CASE: ...' of a finished case in a sweep."""
    if test_of(cfg) == "tension":
        text = "%.1f s, E %.3f GPa, peak %.4f MPa" % (
            summ["wall_time_s"], summ["E_GPa"] if summ["E_GPa"] is not None else float("nan"),
            summ["peak_stress_MPa"])
    else:
        text = rocktests.case_message(summ)
    return "%s: %s" % (case_label(cfg), text)


def tabulate(root, test="tension", figures=True, stream=None):
    """The tables (and for tension the figures) of the finished cases of `test` under root:
    engine.analyze for tension, rocktests.analyze_dir for a rock test."""
    if test == "tension":
        return engine.analyze(root, out_stream=stream, figures=figures)
    return rocktests.analyze_dir(root, test, stream=stream)
