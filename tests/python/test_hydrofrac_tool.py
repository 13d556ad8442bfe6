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
    (["--scheme", "C2"], "does not apply to --test hydrofrac"),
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
