"""sphfraclib by stage: the Python API (sphfraclib.api) writes what the command line writes, the
library has one error hierarchy and no import circles."""

import argparse
import filecmp
import json
import os

import pytest

from conftest import REPO, TOOLS, run_tool
from dev import import_graph
from sphfraclib import api, errors, fissures
from sphfraclib.specimen.parameters import FISSURE_DEFAULTS, fissure_parameters

LMP = os.environ.get("SPHFRAC_LMP") or os.path.join(REPO, "build", "lmp")
PKG = os.path.join(TOOLS, "sphfraclib")


def test_fissure_parameters_are_the_parsers_defaults():
    p = argparse.ArgumentParser(add_help=False)
    fissures.add_parser(p.add_subparsers(dest="command"))
    parsed = vars(p.parse_args(["fissures"]))
    for k in ("command", "handler", "subparser"):
        parsed.pop(k)
    assert parsed == FISSURE_DEFAULTS
    assert vars(fissure_parameters()) == FISSURE_DEFAULTS
    with pytest.raises(errors.UsageError, match="unknown fissure generator parameter lenght"):
        fissure_parameters(lenght=1.0)


@pytest.mark.parametrize("argv,params", [
    (["--preset", "A2", "--seed", "3", "--nx", "60"], {"preset": "A2", "seed": 3, "nx": 60}),
    (["--dim", "3", "--nx", "16", "--number", "4"], {"dim": 3, "nx": 16, "number": 4}),
])
def test_make_specimen_writes_what_the_command_line_writes(tmp_path, argv, params):
    r = run_tool("fissures", *argv, "-o", tmp_path / "cli.data")
    assert r.returncode == 0, r.stderr
    spec = api.make_specimen(str(tmp_path / "api.data"), **params)
    for suffix in ("", ".fissures", ".csv"):
        assert filecmp.cmp(tmp_path / ("cli.data" + suffix), tmp_path / ("api.data" + suffix),
                           shallow=False), suffix
    assert spec.natoms == (60 * 60 if params.get("dim", 2) == 2 else 16 ** 3)


def test_rock_specimen_and_bad_options(tmp_path):
    r = run_tool("specimen", "--test", "scb", "--nx", "32", "-o", tmp_path / "cli.data")
    assert r.returncode == 0, r.stderr
    spec = api.make_specimen(str(tmp_path / "api.data"), test="scb", nx=32)
    assert filecmp.cmp(tmp_path / "cli.data", tmp_path / "api.data", shallow=False)
    assert spec.nfissures == 1          # the notch
    with pytest.raises(errors.UsageError, match="applies to --test brazilian"):
        api.make_specimen(str(tmp_path / "x.data"), test="ucs", diameter=0.05)
    with pytest.raises(errors.UsageError, match="unknown option of --test ucs: diametre"):
        api.run_case(str(tmp_path / "x"), test="ucs", diametre=0.05)
    with pytest.raises(errors.UsageError, match="give a scheme"):
        api.run_case(str(tmp_path / "x"))
    with pytest.raises(errors.UsageError, match="not a setting"):
        api.run_case(str(tmp_path / "x"), scheme="intact", nx=16, vars=[("sigtt", "1e6")])


@pytest.mark.skipif(not os.access(LMP, os.X_OK), reason="needs build/lmp")
def test_run_case_plot_and_analyze(tmp_path):
    spec = api.make_specimen(str(tmp_path / "A1.data"), preset="A1", seed=2, nx=24)
    summ = api.run_case(str(tmp_path / "sw" / "A1_data"), data=spec.path, lmp=LMP,
                        progress=False)
    with open(tmp_path / "sw" / "A1_data" / "summary.json") as fh:
        assert json.load(fh)["peak_stress_Pa"] == summ["peak_stress_Pa"]
    rec, curve = api.read_case(str(tmp_path / "sw" / "A1_data"))
    assert rec["status"] == "ok" and curve["stress"].max() == pytest.approx(summ["peak_stress_Pa"])
    files = api.plot(str(tmp_path / "sw" / "A1_data"))
    assert os.path.basename(files[0]) == "stress_strain.png"
    rows, table = api.analyze(str(tmp_path / "sw"), figures=False)
    assert [r["case"] for r in rows] == ["A1_data"]


def test_one_error_hierarchy():
    from sphfraclib import analysis, casesettings, check, rocktests, run, slurm, specimens, toughness
    assert fissures.UsageError is run.UsageError is rocktests.UsageError is toughness.UsageError \
        is errors.UsageError
    for cls in (fissures.GenerationError, run.RunError, run.NoPeak, run.Interrupted,
                analysis.AnalysisError, check.CheckError, casesettings.LockError, slurm.SlurmError,
                specimens.SpecimenError):
        assert issubclass(cls, errors.SphfracError), cls
    assert issubclass(specimens.SpecimenError, ValueError)
    assert errors.UsageError.exit_code == 2 and run.NoPeak.exit_code == 3


def test_no_import_circles():
    assert import_graph.circles(import_graph.module_graph(PKG)) == []


def test_import_circles_are_found(tmp_path):
    """The circle finder sees a circle through a function-level import and a chain of three."""
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    for name, text in {"__init__.py": "", "a.py": "from . import b\n",
                       "b.py": "def f():\n    from .sub import c\n", "sub/__init__.py": "",
                       "sub/c.py": "from ..a import g\n", "d.py": "import pkg.a\n"}.items():
        (pkg / name).write_text(text)
    graph = import_graph.module_graph(str(pkg))
    assert graph["pkg.d"] == {"pkg.a"}
    assert import_graph.circles(graph) == [["pkg.a", "pkg.b", "pkg.sub.c"]]


@pytest.mark.skipif(not os.access(LMP, os.X_OK), reason="needs build/lmp")
def test_sweep_resumes(tmp_path, capsys):
    out = str(tmp_path / "sw")
    rows, table = api.sweep(out, schemes=["intact"], seeds=[1, 2], nx=16, lmp=LMP, figures=False)
    assert [r["case"] for r in rows] == ["intact_s1_nx16"] and table[0]["n"] == 1
    assert "[1/1] intact_s1_nx16: ok" in capsys.readouterr().err
    rows2, _ = api.sweep(out, schemes=["intact"], seeds=[1, 2], nx=16, lmp=LMP, figures=False)
    assert rows2 == rows and "[1/1]" not in capsys.readouterr().err     # done: nothing runs


@pytest.mark.skipif(not os.access(LMP, os.X_OK), reason="needs build/lmp")
def test_rock_sweep_resumes_and_refuses_changed_settings(tmp_path, capsys):
    out = str(tmp_path / "bz")
    rows = api.sweep(out, test="brazilian", nx=12, lmp=LMP)
    assert [r["case"] for r in rows] == ["brazilian_nx12"]
    assert "[1/1] brazilian_nx12: ok" in capsys.readouterr().err
    assert api.sweep(out, test="brazilian", nx=12, lmp=LMP) == rows
    assert "[1/1]" not in capsys.readouterr().err     # done: nothing runs
    with pytest.raises(errors.SettingsConflict, match="sigt"):
        api.sweep(out, test="brazilian", nx=12, lmp=LMP, vars=[("sigt", "2e6")])
