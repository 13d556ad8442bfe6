"""Crack-face options of 'sphfrac run': --friction (tension / ucs fissures), --flaw-friction and
--flaw-aperture (ucs --flaw), --face-stiffness; their rejections, the deck variables they set and a
reduced ucs run whose log shows the keywords the pair style got."""

import argparse
import json
import os
import re
import shutil

import pytest

from conftest import REPO, run_tool
from sphfraclib import faces
from sphfraclib.errors import UsageError

LMP = os.path.join(REPO, "build", "lmp")
HAVE_LMP = os.path.isfile(LMP) and os.access(LMP, os.X_OK)


def need_lmp():
    if HAVE_LMP:
        return
    if os.environ.get("CI"):
        pytest.fail("build/lmp is missing but CI is set")
    pytest.skip("build/lmp is missing")


def _ns(**kw):
    base = dict(test="tension", friction=None, flaw_friction=None, flaw_aperture=None,
                face_stiffness=None, flaw=None, scheme=None, data=None, fissure_list=None, var=[])
    base.update(kw)
    return argparse.Namespace(**base)


def test_flaw_friction_sets_deck_variables():
    a = _ns(test="ucs", flaw=[0.0127, 45], flaw_friction=0.5, var=[("pairextra", "hetero weibull 3 corr 0.01 seed 1")])
    faces.apply_face_options(a)
    v = dict(a.var)
    assert v["pairextra"] == "hetero weibull 3 corr 0.01 seed 1 faces 1"
    assert v["coeffextra"] == "friction 0.5"
    keys = faces.summary_keys(v, flaw=[0, 0, 1, 1])
    assert keys == {"faces_stiffness": 1.0, "face_friction": 0.5, "flaw_faces": True,
                    "flaw_friction": 0.5, "flaw_aperture": "closed"}


def test_closed_aperture_without_friction_and_open_default():
    a = _ns(test="ucs", flaw=[0.0127, 45], flaw_aperture="closed", face_stiffness=2.0)
    faces.apply_face_options(a)
    assert dict(a.var) == {"pairextra": "faces 2", "coeffextra": "friction 0"}
    b = _ns(test="ucs", flaw=[0.0127, 45], flaw_aperture="open")
    faces.apply_face_options(b)
    assert b.var == []
    assert faces.summary_keys({}, flaw=[0, 0, 1, 1]) == {
        "faces_stiffness": None, "face_friction": None, "flaw_faces": False, "flaw_friction": None,
        "flaw_aperture": "open"}


def test_tension_friction_with_scheme():
    a = _ns(scheme="A2", friction=0.3)
    faces.apply_face_options(a)
    assert dict(a.var) == {"pairextra": "faces 1", "coeffextra": "friction 0.3"}
    assert faces.summary_keys(dict(a.var)) == {"faces_stiffness": 1.0, "face_friction": 0.3}


def test_hydrofrac_friction_is_the_deck_variable():
    # the hydrofrac deck has its faces on; --friction becomes its variable 'friction'
    a = _ns(test="hydrofrac", friction=0.3)
    faces.apply_face_options(a)
    assert dict(a.var) == {"friction": "0.3"}


@pytest.mark.parametrize("kw,text", [
    (dict(scheme="A2", friction=-0.1), "--friction: the friction coefficient must be a finite number >= 0"),
    (dict(scheme="A2", friction=float("nan")), "must be a finite number >= 0"),
    (dict(scheme="intact", friction=0.5), "--friction needs fissures"),
    (dict(data="/nonexistent/x.data", friction=0.5), "--friction needs fissures"),
    (dict(test="scb", friction=0.5), "--friction applies to --test tension, ucs, brazilian and hydrofrac"),
    (dict(test="brazilian", friction=0.5), "--friction needs fissures: --test brazilian --fissure-list"),
    (dict(test="hydrofrac", friction=0.5, face_stiffness=2.0), "--face-stiffness does not apply to --test hydrofrac"),
    (dict(test="hydrofrac", friction=0.5, var=[("friction", "0.1")]), "--friction and --var friction"),
    (dict(test="ucs", friction=0.5), "--friction needs fissures (--fissure-list or --scheme)"),
    (dict(test="ucs", flaw=[0.01, 45], friction=0.5), "give the friction of the flaw as --flaw-friction"),
    (dict(test="ucs", flaw_friction=0.5), "--flaw-friction needs --flaw LEN ANGLE"),
    (dict(test="ucs", flaw_aperture="closed"), "--flaw-aperture needs --flaw LEN ANGLE"),
    (dict(scheme="A2", flaw_friction=0.5), "--flaw-friction applies to --test ucs --flaw"),
    (dict(test="ucs", flaw=[0.01, 45], flaw_friction=-1.0), "--flaw-friction: the friction coefficient"),
    (dict(test="ucs", flaw=[0.01, 45], flaw_friction=0.5, flaw_aperture="open"), "an open flaw has no face"),
    (dict(test="ucs", flaw=[0.01, 45], face_stiffness=1.0), "--face-stiffness needs the faces on"),
    (dict(test="ucs", flaw=[0.01, 45], flaw_friction=0.5, face_stiffness=0.0), "--face-stiffness must be > 0"),
    (dict(test="ucs", flaw=[0.01, 45], flaw_friction=0.5, var=[("pairextra", "faces 2")]),
     "'faces' keyword in --var pairextra"),
    (dict(test="ucs", flaw=[0.01, 45], flaw_friction=0.5, var=[("coeffextra", "friction 0.1")]),
     "'friction' keyword in --var coeffextra"),
])
def test_face_options_reject(kw, text):
    with pytest.raises(UsageError) as e:
        faces.apply_face_options(_ns(**kw))
    assert text in str(e.value)


@pytest.mark.parametrize("args,text", [
    (["--test", "ucs", "--flaw-friction", "0.5"], "--flaw-friction needs --flaw LEN ANGLE"),
    (["--test", "ucs", "--flaw", "0.1", "45", "--flaw-friction", "-0.5"], "must be a finite number >= 0"),
    (["--test", "ucs", "--flaw", "0.1", "45", "--flaw-aperture", "wide"], "invalid choice: 'wide'"),
    (["--scheme", "A2", "--friction", "-1"], "--friction: the friction coefficient"),
    (["--scheme", "intact", "--friction", "0.5"], "--friction needs fissures"),
])
def test_run_rejects_face_options(tmp_path, args, text):
    r = run_tool("run", *args, "--out", str(tmp_path / "c"))
    assert r.returncode == 2, r.stdout + r.stderr
    assert text in r.stderr


def test_ucs_closed_flaw_run_reaches_the_deck(tmp_path):
    need_lmp()
    out = tmp_path / "u"
    r = run_tool("run", "--test", "ucs", "--nx", "20", "--flaw", "0.12", "45", "--flaw-friction", "0.5",
                 "--var", "maxstrain", "3e-4", "--out", str(out), "-q")
    # a few hundred steps: the run stops at maxstrain before the peak (exit code 3, no_peak)
    assert r.returncode in (0, 3), r.stdout + r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["flaw_faces"] is True and s["flaw_friction"] == 0.5 and s["flaw_aperture"] == "closed"
    assert s["faces_stiffness"] == 1.0 and s["face_friction"] == 0.5
    log = (out / "log.lammps").read_text()
    ps = [l for l in log.splitlines() if l.startswith("pair_style")]
    pc = [l for l in log.splitlines() if l.startswith("pair_coeff")]
    assert ps and re.search(r"\bfaces 1\b", ps[-1]), ps
    assert pc and re.search(r"\bfriction 0.5\b", pc[-1]), pc
    nsteps = [int(m) for m in re.findall(r"Loop time of \S+ on \d+ procs for (\d+) steps", log)]
    assert nsteps and 100 <= sum(nsteps) <= 5000, nsteps


def test_tension_friction_run_reaches_the_deck(tmp_path):
    need_lmp()
    out = tmp_path / "t"
    r = run_tool("run", "--scheme", "A2", "--nx", "40", "--friction", "0.25", "--out", str(out), "-q")
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["faces_stiffness"] == 1.0 and s["face_friction"] == 0.25
    assert "flaw_faces" not in s
    log = (out / "log.lammps").read_text().splitlines()
    assert re.search(r"\bfaces 1\b", [l for l in log if l.startswith("pair_style")][-1])
    assert re.search(r"\bfriction 0.25\b", [l for l in log if l.startswith("pair_coeff")][-1])
