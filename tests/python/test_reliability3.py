"""Reliability III (issue 24), the run / deck side: no strength without a peak (status no_peak,
exit code 3, left out by analyze), hard stops that scale with the specimen and the material, one
peak definition (the DONE line = the CSV), every LAMMPS warning reported, SCB geometry checked,
the step count of a run checked, and toughness-mode specimens too small for the material length
warned about."""

import json
import os
import subprocess

import numpy as np
import pytest

from conftest import REPO, run_tool, LMP, HAVE_LMP, need_lmp
from sphfraclib import analysis as an
from sphfraclib import rocktests as rt
from sphfraclib import run as runmod
from sphfraclib import sweep as sweepmod



def summary(d):
    with open(os.path.join(str(d), "summary.json")) as fh:
        return json.load(fh)


# ---------------------------------------------------------------- 1. the peak guard (unit)

def test_peak_check_needs_the_deck_stop_or_a_real_drop():
    rising = np.linspace(0.0, 1.0, 50)
    assert an.peak_check(rising, 10, 0.5, "limit") == "rising"
    dip = np.concatenate([rising, [0.84, 0.9]])        # a failure burst, then the load rises again
    assert an.peak_check(dip, 10, 0.5, "limit") == "plateau"
    assert an.peak_check(dip, 0, 0.5, "drop") == "no_failure"
    assert an.peak_check(rising, 0, 0.5, "limit") == "rising"
    assert an.peak_check(dip, 10, 0.5, "drop") is None
    fell = np.concatenate([rising, [0.6, 0.3]])
    assert an.peak_check(fell, 10, 0.5, None) is None  # a deck that does not say: the samples
    assert an.peak_check(dip, 10, 0.5, None) == "plateau"
    why = an.no_peak_reason("rising", 1.0, 1.0, "the hard stop maxstrain = 0.003 (gauge strain; "
                            "set with --var maxstrain)", 0.5)
    assert "still rising" in why and "not a strength" in why and "maxstrain = 0.003" in why


# ---------------------------------------------------------------- 1. tension without a peak

@pytest.fixture(scope="module")
def tension_cases(tmp_path_factory):
    """An intact plate stopped by the hard stop below its peak strain (sigt/E = 5.9e-5), and a
    normal run, in one sweep-like directory."""
    need_lmp()
    root = tmp_path_factory.mktemp("np")
    rs = {}
    for name, extra in (("nopeak", ["--var", "maxstrain", "2e-5"]), ("ok", [])):
        rs[name] = run_tool("run", "--scheme", "intact", "--nx", "16", "--out", root / name, *extra)
    return root, rs


def test_tension_hard_stop_before_the_peak_is_no_peak(tension_cases):
    root, rs = tension_cases
    r = rs["nopeak"]
    assert r.returncode == runmod.EXIT_NO_PEAK == 3, r.stderr
    assert "WARNING: no peak: the hard stop maxstrain = 2e-05" in r.stderr
    assert "still rising" in r.stderr and "NO PEAK" in r.stderr
    s = summary(root / "nopeak")
    assert s["status"] == "no_peak" and "still rising" in s["no_peak_reason"]
    assert s["peak_stress_Pa"] is None and s["peak_stress_MPa"] is None
    assert s["largest_value_not_a_strength"] > 0
    assert any(w.startswith("no peak:") for w in s["warnings"])
    assert s["lammps_done"]["stopped"] == "limit"
    assert rs["ok"].returncode == 0, rs["ok"].stderr
    assert summary(root / "ok")["status"] == "ok"
    assert summary(root / "ok")["lammps_done"]["stopped"] == "drop"


def test_analyze_leaves_no_peak_cases_out_and_says_so(tension_cases, capsys):
    import io
    root, _ = tension_cases
    out = io.StringIO()
    rows, _ = sweepmod.analyze(str(root), out_stream=out, figures=False)
    assert [r["case"] for r in rows] == ["ok"]
    assert "left out 1 case(s) without a peak" in out.getvalue() and "nopeak" in out.getvalue()


def test_tension_done_peak_is_the_csv_peak(tension_cases):
    """One peak: the DONE line's peak_stress is the largest mean grip stress of stress_strain.csv
    (it was the top grip's own running peak: A2 nx 60 2.9948e5 against 2.9772e5 Pa)."""
    root, _ = tension_cases
    s = summary(root / "ok")
    assert s["lammps_done"]["peak_stress"] == pytest.approx(s["peak_stress_Pa"], rel=2e-6)


def _deck(cwd, *extra):
    p = subprocess.run([LMP, "-in", runmod.DECK, "-var", "nx", "30", "-var", "dumpevery", "0", "-var", "every",
                        "25", "-var", "thermoevery", "100000", "-log", "none"] + list(extra), cwd=str(cwd),
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=300)
    assert p.returncode == 0, p.stdout[-2000:]
    done = [l for l in p.stdout.splitlines() if l.startswith("SPHFRAC DONE")]
    assert done, p.stdout[-2000:]
    return runmod.parse_done(done[0]), p.stdout


def test_resumed_done_peak_counts_the_samples_before_the_restart(tmp_path):
    """A run resumed from a restart written after the peak reports the same DONE peak (the record
    in restart.tension.peaks); without the record it warns."""
    need_lmp()
    full, _ = _deck(tmp_path, "-var", "restartevery", "25")
    ss = an.read_stress_strain(str(tmp_path / "stress_strain.csv"))
    csv_peak = float(np.max(ss["stress"]))
    assert full["peak_stress"] == pytest.approx(csv_peak, rel=2e-6)
    ip, last = int(ss["step"][np.argmax(ss["stress"])]), int(ss["step"][-1])
    after = [st for st in range(ip + 25, last, 25) if (tmp_path / ("restart.tension.%d" % st)).is_file()]
    assert after, "no restart between the peak (step %d) and the end (step %d)" % (ip, last)
    resumed, _ = _deck(tmp_path, "-var", "resume", "restart.tension.%d" % after[0])
    assert resumed["peak_stress"] == pytest.approx(csv_peak, rel=2e-6)
    os.unlink(str(tmp_path / "restart.tension.peaks"))
    lost, out = _deck(tmp_path, "-var", "resume", "restart.tension.%d" % after[0])
    assert "in.tension: WARNING: no record of the peak at step %d" % after[0] in out
    assert lost["peak_stress"] < csv_peak


def test_tension_default_hard_stop_keeps_the_curve(tmp_path):
    """maxstrain auto (20 sigt/E = 1.18e-3 for the defaults) gives the same stress_strain.csv as
    the former fixed 1e-3 when the stop criterion ends the run (all released tension cases end
    below strain 1.1e-4)."""
    need_lmp()
    r = run_tool("fissures", "--preset", "A2", "--nx", "20", "-o", tmp_path / "a2.data")
    assert r.returncode == 0, r.stderr
    csv = {}
    for tag, extra in (("auto", []), ("old", ["-var", "maxstrain", "1e-3"])):
        d = tmp_path / tag
        d.mkdir()
        p = subprocess.run([LMP, "-in", runmod.DECK, "-var", "data", str(tmp_path / "a2.data"),
                            "-var", "every", "5", "-var", "thermoevery", "1000", "-var", "dumpevery", "0",
                            "-log", "none"] + extra, cwd=str(d), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, universal_newlines=True, timeout=300)
        assert p.returncode == 0 and "stopped=drop" in p.stdout, p.stdout[-2000:]
        csv[tag] = (d / "stress_strain.csv").read_text()
    assert csv["auto"] == csv["old"]


# ---------------------------------------------------------------- 1. rock tests

def test_brazilian_hard_stop_scales_with_the_diameter(tmp_path):
    """D = 1 m: the former fixed maxdisp 2e-4 m stopped the disc before any failure and reported
    sigma_t = 0.730 MPa as status ok; auto = 70 D sigt/E lets it fail.  With the old limit given
    explicitly the case is no_peak (exit code 3, no strength)."""
    need_lmp()
    r = run_tool("run", "--test", "brazilian", "--nx", "24", "--diameter", "1.0", "-q",
                 "--out", tmp_path / "auto")
    assert r.returncode == 0, r.stderr
    s = summary(tmp_path / "auto")
    assert s["status"] == "ok" and s["n_tensile"] > 0
    assert s["tensile_strength_Pa"] == pytest.approx(1e6, rel=0.2)
    assert s["lammps_done"]["maxdisp"] == pytest.approx(70 * 1.0 * 1e6 / 17e9, rel=1e-5)
    # one peak: the DONE line's peak load is the largest load of load.csv
    assert s["lammps_done"]["peak_load"] == pytest.approx(s["peak_load_N_per_m"], rel=2e-6)
    r = run_tool("run", "--test", "brazilian", "--nx", "24", "--diameter", "1.0", "-q",
                 "--var", "maxdisp", "2e-4", "--out", tmp_path / "old")
    assert r.returncode == 3, r.stderr
    assert "WARNING: no peak: the hard stop maxdisp = 0.0002" in r.stderr
    assert "while the load was still rising" in r.stderr
    s = summary(tmp_path / "old")
    assert s["status"] == "no_peak" and s["tensile_strength_Pa"] is None
    assert s["tensile_strength_error"] is None and s["largest_value_not_a_strength"] > 0


def test_rock_test_vars_are_checked_against_their_own_deck(tmp_path):
    r = run_tool("run", "--test", "ucs", "--var", "maxdisp", "1e-4", "--out", tmp_path / "u")
    assert r.returncode == 2
    assert "--var maxdisp: not a setting of" in r.stderr and "in.ucs" in r.stderr


def test_rock_analyze_leaves_no_peak_out(tmp_path):
    """summary_<test>.md names the cases left out (here made by hand: no LAMMPS needed)."""
    for name, status in (("brazilian_nx24", "ok"), ("brazilian_nx30", "no_peak")):
        d = tmp_path / name
        d.mkdir()
        (d / "summary.json").write_text(json.dumps({
            "status": status, "test": "brazilian", "scheme": "intact", "seed": 1, "nx": 24, "np": 1,
            "tensile_strength_Pa": 1e6 if status == "ok" else None, "tensile_strength_error": 0.0,
            "n_tensile": 3, "n_shear": 0, "wall_time_s": 1.0}))
    import io
    out = io.StringIO()
    rows = rt.analyze_dir(str(tmp_path), "brazilian", stream=out)
    assert [r["case"] for r in rows] == ["brazilian_nx24"]
    assert "brazilian_nx30" in out.getvalue()
    assert "Left out (status no_peak" in (tmp_path / "summary_brazilian.md").read_text()


# ---------------------------------------------------------------- 4. LAMMPS warnings

def test_lammps_warnings_reach_the_user_and_the_summary(tmp_path):
    """Toughness mode at a coarse spacing: LAMMPS warns that the averaging radius is not
    resolved; the warning is printed (also with -q) and recorded (it was lost: warnings [])."""
    need_lmp()
    r = run_tool("run", "--scheme", "A2", "--nx", "24", "--var", "KIc", "0.3e6", "-q",
                 "--out", tmp_path / "k")
    assert r.returncode in (0, 3), r.stderr
    shown = [l for l in r.stderr.splitlines() if "WARNING: LAMMPS: WARNING" in l]
    assert shown and any("averaging radius" in l for l in shown), r.stderr
    s = summary(tmp_path / "k")
    assert any(w.startswith("LAMMPS: WARNING") and "averaging radius" in w for w in s["warnings"])


def test_warning_lines_are_collected_once_with_a_count():
    lines = ["WARNING: a (src/x.cpp:1)", "WARNING: b", "WARNING: a (src/x.cpp:1)"]
    got = []
    import io
    out = io.StringIO()
    runmod.report_lammps_warnings(lines, got, out)
    assert got == ["LAMMPS: WARNING: a (src/x.cpp:1) (2 times)", "LAMMPS: WARNING: b"]
    assert out.getvalue().count("sphfrac run: WARNING: LAMMPS:") == 2
    assert runmod.lammps_warning('print "WARNING: x"') is None
    assert runmod.lammps_warning("in.tension: WARNING: y\n") == "in.tension: WARNING: y"


# ---------------------------------------------------------------- 7. SCB geometry

@pytest.mark.parametrize("args,expect", [
    (["--roller", "0.5"], "overlap each other and the notch mouth"),
    (["--roller", "0.012"], "reach past the corners of the half disc"),
    (["--roller", "0.015", "--span", "0.025"], "allowed roller radius <= 0.25 R"),
])
def test_scb_geometry_outside_the_isrm_formula_is_refused(tmp_path, args, expect):
    for cmd in (["specimen", "--test", "scb", "-o", tmp_path / "s.data"],
                ["run", "--test", "scb", "--out", tmp_path / "r"]):
        r = run_tool(*(cmd + args))
        assert r.returncode == 2, r.stdout
        assert expect in r.stderr, r.stderr


def test_scb_deck_refuses_overlapping_rollers(tmp_path):
    need_lmp()
    r = run_tool("specimen", "--test", "scb", "--nx", "16", "-o", tmp_path / "scb.data")
    assert r.returncode == 0, r.stderr
    p = subprocess.run([LMP, "-in", rt.deck_path("scb"), "-var", "data", "scb.data", "-var", "rroll",
                        "0.5", "-log", "none"], cwd=str(tmp_path), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
    assert "in.scb: ERROR: rroll = 0.5 m >= span = 0.04 m" in p.stdout
    assert not any(l.startswith("SPHFRAC DONE") for l in p.stdout.splitlines())


# ---------------------------------------------------------------- 11. step count, small specimens

def test_too_many_steps_are_refused_with_the_reason(tmp_path):
    """D = 1 um with the former fixed approach 2e-4 m: about 3e9 steps; LAMMPS said only 'Invalid
    run command upto value'."""
    need_lmp()
    r = run_tool("run", "--test", "brazilian", "--nx", "16", "--diameter", "1e-6", "--var", "maxdisp",
                 "2e-4", "-q", "--out", tmp_path / "b")
    assert r.returncode == 1
    assert "in.brazilian: ERROR: the run would need" in r.stderr, r.stderr
    assert "steps (more than LAMMPS can run)" in r.stderr and "time step" in r.stderr


def test_small_disc_with_auto_hard_stop_runs(tmp_path):
    """The same micro disc with the default hard stop (relative to D) is an ordinary run."""
    need_lmp()
    r = run_tool("run", "--test", "brazilian", "--nx", "16", "--diameter", "1e-6", "-q",
                 "--out", tmp_path / "b")
    assert r.returncode == 0, r.stderr
    assert summary(tmp_path / "b")["status"] == "ok"


def test_toughness_mode_small_specimen_warning():
    spec = {"diameter": 0.05}
    w = rt.small_specimen_warning("brazilian", spec, {"KIc": "0.3e6", "sigt": "1e6"})
    assert "too small for the material length" in w and "is 1.75 l" in w
    assert rt.small_specimen_warning("brazilian", spec, {"KIc": "none", "sigt": "1e6"}) is None
    assert rt.small_specimen_warning("scb", {"radius": 0.6}, {"KIc": "0.3e6", "sigt": "1e6"}) is None
    w = rt.small_specimen_warning("scb", {"radius": 0.05}, {"KIc": "0.3e6", "sigt": "1e6"})
    assert "radius R = 0.05 m is 1.75 l" in w
    assert "smaller side" in rt.small_specimen_warning("ucs", {"width": 0.076, "height": 0.152},
                                                       {"KIc": "0.3e6", "sigt": "1e6"})
    # the tension plate (0.6 m = 21 l at K_Ic 0.3 MPa m^0.5) and the 3D cube (0.3 m = 10.5 l) pass
    assert rt.small_specimen_warning("tension", {"width": 0.6, "height": 0.6},
                                     {"KIc": "0.3e6", "sigt": "1e6"}) is None
    assert rt.small_specimen_warning("tension", {"box_x": 0.3, "box_y": 0.3, "box_z": 0.3},
                                     {"KIc": "0.3e6", "sigt": "1e6"}) is None
    assert "0.6 m is 1.88 l" in rt.small_specimen_warning("tension", {"width": 0.6, "height": 0.6},
                                                          {"KIc": "1e6", "sigt": "1e6"})


def test_toughness_mode_small_specimen_warning_in_the_summary(tmp_path):
    need_lmp()
    r = run_tool("run", "--test", "brazilian", "--nx", "16", "--var", "KIc", "0.3e6", "-q",
                 "--out", tmp_path / "b")
    assert r.returncode in (0, 3), r.stderr
    assert "WARNING: toughness mode: the specimen is too small" in r.stderr
    assert any("too small for the material length" in w for w in summary(tmp_path / "b")["warnings"])
