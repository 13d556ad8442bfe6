"""'sphfrac run --test hydrofrac': the LEFM / KGD formulas (the issue's worked case), the rejected
input, and one small run through LAMMPS (files, summary keys, pressure history)."""

import json
import math
import os

import numpy as np
import pytest

from conftest import need_lmp, run_tool
from sphfraclib import hydrofrac as hf


E, NU, KIC = 17e9, 0.2, 0.3e6
EP = E / (1 - NU * NU)


def test_worked_case_of_the_issue():
    # a0 = 0.1 m, K_Ic = 0.3 MPa m^0.5, E' = 17.71 GPa: p_c = 0.535 MPa, V_c = 1.90e-6 m^2;
    # at a = 0.4 m: V = 1.52e-5 m^2, p = 0.268 MPa
    assert EP == pytest.approx(17.708e9, rel=1e-4)
    assert hf.breakdown_pressure(KIC, 0.1) == pytest.approx(0.535e6, rel=2e-3)
    assert hf.critical_volume(KIC, 0.1, EP) == pytest.approx(1.90e-6, rel=3e-3)
    V = 2 * math.sqrt(math.pi) * KIC * 0.4 ** 1.5 / EP
    assert V == pytest.approx(1.52e-5, rel=3e-3)
    assert float(hf.kgd_half_length(V, KIC, EP)) == pytest.approx(0.4, rel=1e-9)
    assert float(hf.kgd_pressure(V, KIC, EP)) == pytest.approx(0.268e6, rel=2e-3)
    assert hf.material_length(KIC, 1e6) == pytest.approx(0.0286, rel=2e-3)


def test_formulas_are_consistent():
    # on the KGD curve the crack is critical (p - sigma_n = K_Ic/sqrt(pi a)) and Sneddon's volume holds
    for V in (2e-6, 1e-5, 5e-5):
        for sn in (0.0, 2e6):
            a = float(hf.kgd_half_length(V, KIC, EP))
            p = float(hf.kgd_pressure(V, KIC, EP, sn))
            assert p == pytest.approx(hf.breakdown_pressure(KIC, a, sn), rel=1e-12)
            assert hf.sneddon_volume(p - sn, a, EP) == pytest.approx(V, rel=1e-12)
            assert float(hf.half_length_from_volume(V, p - sn, EP)) == pytest.approx(a, rel=1e-12)
    assert np.isnan(hf.half_length_from_volume(1e-6, 0.0, EP))
    # Feddersen's factor: 1 for a small crack, larger for a long one, refused at a >= W/2
    assert hf.finite_width_factor(1e-6, 1.0) == pytest.approx(1.0, abs=1e-9)
    assert hf.finite_width_factor(0.1, 0.6) == pytest.approx(math.sqrt(1 / math.cos(math.pi / 6)))
    with pytest.raises(ValueError):
        hf.finite_width_factor(0.3, 0.6)
    assert hf.default_storage(0.05, 2.2e9, EP) == pytest.approx(2 * math.pi * 0.0025 * 2.2e9 / EP)


def test_penny_formulas_are_consistent():
    # on the toughness-dominated penny curve the disc is critical (K_I = 2 p_net sqrt(R/pi) = K_Ic)
    # and Sneddon's volume holds; the volume is the integral of the opening
    for V in (1e-8, 1e-7, 1e-6):
        for sn in (0.0, 2e6):
            R = float(hf.penny_radius(V, KIC, EP))
            p = float(hf.penny_pressure(V, KIC, EP, sn))
            assert p == pytest.approx(hf.penny_breakdown_pressure(KIC, R, sn), rel=1e-12)
            assert 2 * (p - sn) * math.sqrt(R / math.pi) == pytest.approx(KIC, rel=1e-12)
            assert hf.penny_volume(p - sn, R, EP) == pytest.approx(V, rel=1e-12)
            assert float(hf.penny_radius_from_volume(V, p - sn, EP)) == pytest.approx(R, rel=1e-12)
    R0 = 0.05
    assert hf.penny_critical_volume(KIC, R0, EP) == pytest.approx(
        hf.penny_volume(hf.penny_breakdown_pressure(KIC, R0), R0, EP), rel=1e-12)
    r = np.linspace(0.0, R0, 20001)
    w = hf.penny_opening(r, 1e6, R0, EP)
    assert np.trapz(2 * math.pi * r * w, r) == pytest.approx(hf.penny_volume(1e6, R0, EP), rel=1e-4)
    assert float(hf.penny_opening(1.5 * R0, 1e6, R0, EP)) == 0.0
    assert np.isnan(hf.penny_radius_from_volume(1e-8, 0.0, EP))
    assert hf.penny_storage(R0, 2.2e9, EP) == pytest.approx(
        2.2e9 * hf.penny_volume(1.0, R0, EP), rel=1e-12)


@pytest.mark.parametrize("args,msg", [
    (["--nx", "41"], "--nx must be even"),
    (["--notch", "0.2"], "notch half-length must lie in"),
    (["--notch", "0.01", "--nx", "40"], "shorter than two particle spacings"),
    (["--rate", "-1"], "--rate must be > 0"),
    (["--fluid-modulus", "0"], "--fluid-modulus must be > 0"),
    (["--storage", "-1"], "--storage must be >= 0"),
    (["--insitu", "1e6", "nan"], "compressive in-situ stresses"),
    (["--flaw", "0.05", "30"], "does not apply to --test hydrofrac"),
    (["--face-stiffness", "2", "--friction", "0.5"], "--face-stiffness does not apply to --test hydrofrac"),
    (["--friction", "-0.1"], "friction coefficient must be a finite number >= 0"),
    (["--scheme", "Z9"], "Z9"),
    (["--diameter", "0.05"], "does not apply to --test hydrofrac"),
    (["--var", "Q", "1"], "set by sphfrac run --test hydrofrac"),
    (["--dim", "3"], "the 3D penny-shaped fracture is the deck examples/hydrofrac/in.penny_inject"),
])
def test_rejected_input(tmp_path, args, msg):
    if args[0] == "--var":
        need_lmp()
    r = run_tool("run", "--test", "hydrofrac", "--out", tmp_path / "c", *args)
    assert r.returncode != 0
    assert msg in r.stderr, r.stderr


def test_hydrofrac_options_refused_by_other_tests(tmp_path):
    r = run_tool("run", "--test", "brazilian", "--out", tmp_path / "c", "--rate", "1e-3")
    assert r.returncode != 0 and "applies to --test hydrofrac only" in r.stderr


def test_small_injection_run(tmp_path):
    need_lmp()
    out = tmp_path / "hf"
    r = run_tool("run", "--test", "hydrofrac", "--nx", "40", "--notch", "0.06", "--var", "KIc", "0.2e6",
                 "--var", "sigt", "1e6", "--out", out, "-q")
    assert r.returncode == 0, r.stderr + r.stdout
    s = json.load(open(out / "summary.json"))
    for k in ("breakdown_pressure_Pa", "injected_volume_m3", "final_half_length_m",
              "final_half_length_failed_m", "breakdown_pressure_lefm_Pa", "critical_volume_m3",
              "ke_over_elastic_max", "kgd"):
        assert k in s
    for f in ("hydrofrac.csv", "pressure.png", "fracture.png", "dump.hydrofrac.final.gz"):
        assert (out / f).is_file()
    ts = hf.read_csv(str(out / "hydrofrac.csv"))
    # the pressure rises, the crack breaks down (failures, wet cracked particles) and the pressure drops
    assert s["n_failed"] > 0 and s["n_wet"] > 0
    assert s["breakdown_pressure_Pa"] > ts["p"][-1]
    assert s["final_half_length_failed_m"] > 0.1 and s["kgd"]["n_samples"] > 0
    # the fluid balance: injected = crack volume + fluid compressed in the storage
    Vs, Kf = s["fluid"]["storage_m2"], s["fluid"]["modulus_Pa"]
    assert ts["V_injected"][-1] == pytest.approx(ts["V_crack"][-1] + (Vs + ts["V_crack"][-1]) * ts["p"][-1] / Kf,
                                                 rel=1e-3)
    # breakdown of the right order at this coarse spacing (l = 12.7 mm, dx = 15 mm)
    assert 0.5 < s["breakdown_pressure_Pa"] / s["breakdown_pressure_lefm_Pa"] < 2.0


# ---------------------------------------------------------------- natural fissures


def _lattice(n=40, dx=0.01):
    c = (np.arange(n) + 0.5) * dx - 0.5 * n * dx
    x, y = np.meshgrid(c, c)
    return x.ravel(), y.ravel()


def test_segment_opening_of_a_displacement_jump():
    # a vertical cut at x = 0.1 (between the lattice columns 0.095 and 0.105) opened by w: every bin
    # along it reads w; the strain of a uniform field does not add to it beyond its 1-spacing span
    dx = 0.01
    x, y = _lattice(dx=dx)
    w = 3e-6
    ux = np.where(x > 0.1, 0.5 * w, -0.5 * w) + 1e-5 * x
    uy = np.zeros_like(x)
    t, op = hf.segment_opening(x, y, ux, uy, (0.1, -0.1, 0.1, 0.1), dx)
    assert t.size == 18
    assert np.allclose(op, w + 1e-5 * dx, rtol=1e-9)
    # the sign does not depend on the direction of the segment; masked particles do not count
    _, op2 = hf.segment_opening(x, y, ux, uy, (0.1, 0.1, 0.1, -0.1), dx)
    assert np.allclose(op2, op)
    mask = ~((np.abs(x - 0.095) < 1e-9) & (np.abs(y - 0.005) < 1e-9))
    ux2 = ux.copy()
    ux2[~mask] = -1e-3
    _, op3 = hf.segment_opening(x, y, ux2, uy, (0.1, -0.1, 0.1, 0.1), dx, mask)
    assert op3.size == 17 and np.allclose(op3, w + 1e-5 * dx, rtol=1e-9)   # that bin is left out
    # too short for a bin
    assert hf.segment_opening(x, y, ux, uy, (0.1, 0, 0.1, 0.015), dx)[0].size == 0


def test_path_intersection():
    assert hf.path_intersection((0.1, -0.1, 0.1, 0.1), 0.05) == (pytest.approx(0.1), 1)
    assert hf.path_intersection((-0.2, -0.1, -0.1, 0.1), 0.05) == (pytest.approx(-0.15), -1)
    assert hf.path_intersection((0.0, -0.1, 0.0, 0.1), 0.05) is None     # across the notch
    assert hf.path_intersection((0.1, 0.01, 0.2, 0.05), 0.05) is None    # above the path
    assert hf.path_intersection((0.1, 0.02, 0.2, 0.02), 0.05) is None    # parallel


@pytest.mark.parametrize("far,opened,expect", [
    ("none", False, "arrested"),
    ("none", True, "turned"),
    ("straight", False, "crossed"),
    ("straight", True, "crossed"),
    ("offset", False, "turned"),          # re-initiated at the end of the fissure
    ("offset", True, "turned"),
    ("midway", False, "crossed_offset"),
    ("short", False, "not_reached"),
])
def test_classify_interaction(far, opened, expect):
    # notch a0 = 0.05, fissure at x = 0.1 at 60 deg (length 0.2), the wing failed along y = -0.005
    dx = 0.01
    x, y = _lattice(dx=dx)
    import sphfraclib.specimen.fissures2d as f2
    seg = f2.endpoints(0.1, 0.0, 0.2, 60.0)
    row = np.abs(y + 0.005) < 1e-9
    xmax = 0.07 if far == "short" else 0.1
    # distance of each lattice point from the fissure line, positive away from the notch centre
    n = np.array([math.sin(math.radians(60)), -math.cos(math.radians(60))])
    s = (x - 0.1) * n[0] + y * n[1]
    failed = row & (x > 0.05) & (s < 0) & (x < xmax)
    if far == "straight":
        failed |= row & (s > 0) & (x < 0.16)
    elif far == "offset":
        # a crack from the upper end of the fissure (0.15, 0.087), going on along +x
        failed |= (np.abs(y - 0.085) < 1e-9) & (x > 0.15) & (x < 0.21)
    elif far == "midway":
        # from a point halfway along the upper half of the fissure (0.125, 0.043)
        failed |= (np.abs(y - 0.045) < 1e-9) & (x > 0.127) & (x < 0.19)
    r = hf.classify_interaction(x, y, failed, seg, 0.05, dx, opened)
    assert r["outcome"] == expect, r
    assert r["wing"] == 1 and r["intersection"][0] == pytest.approx(0.1)
    if far == "offset":
        assert r["tip_branch"] and r["far_offset_m"] > 0.05
    if far == "straight":
        assert r["far_offset_m"] <= 3 * dx and r["far_depth_m"] >= 2.5 * dx
    # a fissure off the path is not classified
    assert hf.classify_interaction(x, y, failed, (0.1, 0.02, 0.2, 0.1), 0.05, dx, opened) is None


def test_natural_fissures_from_a_list_and_a_preset(tmp_path):
    import argparse
    f = tmp_path / "nat.csv"
    f.write_text("xc,yc,length,angle_deg\n0.09,0,0.2,90\n-0.09,0,0.2,120\n")
    args = argparse.Namespace(scheme=None, seed=1, generator=None, fissure_list=str(f))
    segs = hf.natural_fissures(args, 0.6, 100)
    assert len(segs) == 2
    assert segs[0] == pytest.approx((0.09, -0.1, 0.09, 0.1), abs=1e-12)
    text = hf.fissure_file_text(0.06, segs)
    rows = [ln.split() for ln in text.splitlines() if not ln.startswith("#")]
    assert [float(v) for v in rows[0]] == [-0.06, 0.0, 0.06, 0.0]      # the notch is fissure 1
    assert len(rows) == 3
    # a preset: the generator's fissures of the W x W plate, moved to plate-centred coordinates
    args = argparse.Namespace(scheme="C2", seed=3, generator=None, fissure_list=None)
    segs = hf.natural_fissures(args, 0.6, 100)
    assert 10 <= len(segs) <= 18
    mid = np.array([[(s[0] + s[2]) / 2, (s[1] + s[3]) / 2] for s in segs])
    assert np.all(np.abs(mid) <= 0.3 + 1e-9) and np.any(mid < 0)
    assert hf.natural_fissures(argparse.Namespace(scheme="intact", seed=1, generator=None,
                                                  fissure_list=None), 0.6, 100) == []
    # a fissure wholly outside the plate, a zero length
    f.write_text("0.5,0.5,0.1,0\n")
    with pytest.raises(hf.UsageError, match="completely outside the plate"):
        hf.natural_fissures(argparse.Namespace(scheme=None, seed=1, generator=None, fissure_list=str(f)),
                            0.6, 100)
    f.write_text("0.1,0.1,0,0\n")
    with pytest.raises(hf.UsageError, match="must be > 0"):
        hf.natural_fissures(argparse.Namespace(scheme=None, seed=1, generator=None, fissure_list=str(f)),
                            0.6, 100)


def test_friction_given_twice_is_refused(tmp_path):
    need_lmp()
    r = run_tool("run", "--test", "hydrofrac", "--out", tmp_path / "c", "--friction", "0.5",
                 "--var", "friction", "0.3")
    assert r.returncode != 0 and "--friction and --var friction" in r.stderr, r.stderr


def test_injection_reaches_a_natural_fissure(tmp_path):
    # nx 40 (dx = 15 mm), a notch of 0.06 m, an orthogonal fissure across each wing 2 spacings past
    # the tips: the fracture reaches both (the cluster takes them in), the tool writes the fissure
    # file (notch first), classifies each wing and draws the fissures
    need_lmp()
    out = tmp_path / "hf"
    f = tmp_path / "nat.csv"
    f.write_text("xc,yc,length,angle_deg\n0.09,0,0.2,90\n-0.09,0,0.2,90\n")
    r = run_tool("run", "--test", "hydrofrac", "--nx", "40", "--notch", "0.06", "--var", "KIc", "0.2e6",
                 "--var", "sigt", "1e6", "--fissure-list", f, "--friction", "0.5", "--var", "vend", "3e-6",
                 "--out", out, "-q")
    assert r.returncode == 0, r.stderr + r.stdout
    s = json.load(open(out / "summary.json"))
    assert s["face_friction"] == 0.5 and s["lammps"]["variables"]["friction"] == "0.5"
    lines = [ln for ln in open(out / "hydrofrac.fissures") if not ln.startswith("#")]
    assert len(lines) == 3 and [float(v) for v in lines[0].split()] == [-0.06, 0, 0.06, 0]
    nf = s["natural_fissures"]
    assert nf["number"] == 2 and len(nf["outcomes"]) == 2
    assert all(o in hf.OUTCOMES for o in nf["outcomes"])
    # the wet fissures: the notch and at least one natural fissure; the wings reached them
    assert s["n_wet_fissures"] >= 2
    assert any(fi["interaction"]["reached"] for fi in nf["fissures"])
    ts = hf.read_csv(str(out / "hydrofrac.csv"))
    assert ts["n_wet_fissures"][0] == 1 and ts["n_wet_fissures"][-1] == s["n_wet_fissures"]


def _crossing_study():
    import importlib.util
    path = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                        "examples", "hydrofrac", "crossing_study.py")
    spec = importlib.util.spec_from_file_location("crossing_study", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_renshaw_pollard_criterion_of_the_crossing_study():
    cs = _crossing_study()
    # (0.35 + 0.35/mu)/1.06: 0.9906 at mu = 0.5, 0.6604 at mu = 1
    assert cs.rp_ratio(0.5) == pytest.approx(1.05 / 1.06, rel=1e-12)
    assert cs.rp_ratio(1.0) == pytest.approx(0.70 / 1.06, rel=1e-12)
    # sigma_H / (T0 + sigma_h) against the ratio (compression positive)
    assert cs.rp_critical_sigma_H(1e6, 0.0, 0.5) == pytest.approx(0.9906e6, rel=1e-4)
    assert cs.rp_critical_sigma_H(1e6, 1e6, 0.5) == pytest.approx(1.9811e6, rel=1e-4)
    assert cs.rp_crosses(1.0e6, 0.0, 1e6, 0.5) and not cs.rp_crosses(0.98e6, 0.0, 1e6, 0.5)
    with pytest.raises(ValueError):
        cs.rp_ratio(0.0)
    # the two fissures are mirror images across the y axis
    assert cs.fissure_rows(60, 0.09, 0.2) == [(0.09, 0.0, 0.2, 60), (-0.09, 0.0, 0.2, 120.0)]
    # a case's outcome is its farthest-going wing
    assert cs.case_outcome(["arrested", "crossed"]) == "crossed"
    assert cs.case_outcome(["not_reached", "turned"]) == "turned"
    assert cs.case_outcome([None, None]) is None
