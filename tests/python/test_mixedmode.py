"""tools/sphfraclib/mixedmode.py (sphfrac predict --test brazilian): GMTS with the T-stress for the
centrally cracked Brazilian disc, and the directional window criterion of failure nonlocal/gmts."""

import math

import numpy as np
import pytest

from conftest import run_tool
from sphfraclib import mixedmode as mm

D, TWO_A, KIC, SIGT = 0.1, 0.03, 0.1e6, 1e6
BETAS = [0.0, 10.0, 15.0, 20.0, 25.0, 30.0]


def test_atkinson_factors_and_t():
    # small crack: N_I = 1 - 4 sin^2 beta (zero at 30 deg), N_II = 2 sin 2 beta
    n1, n2 = mm.atkinson_factors(30.0, 0.0)
    assert n1 == pytest.approx(0.0, abs=1e-15) and n2 == pytest.approx(math.sqrt(3.0))
    # a/R = 0.3 at 30 deg: N_I = 4 * 0.25 * (1 - 3) * 0.09, N_II = (2 + 0.09) sin 60
    n1, n2 = mm.atkinson_factors(30.0, 0.3)
    assert n1 == pytest.approx(-0.18) and n2 == pytest.approx(2.09 * math.sqrt(3.0) / 2.0)
    assert mm.brazilian_t_factor(0.0) == -4.0
    assert mm.brazilian_t_factor(45.0) == pytest.approx(0.0, abs=1e-15)


def test_tangential_stress_mode_i_and_ii():
    rc = 1e-3
    f = 1.0 / math.sqrt(2 * math.pi * rc)
    th, s = mm.gmts_max(1.0, 0.0, 0.0, rc)
    assert th == pytest.approx(0.0, abs=1e-6) and s == pytest.approx(f, rel=1e-9)
    # pure mode II (Erdogan & Sih): theta0 = -70.53 deg, K_eq = 2/sqrt(3) K_II
    th, s = mm.gmts_max(0.0, 1.0, 0.0, rc)
    assert math.degrees(th) == pytest.approx(-math.degrees(math.acos(1.0 / 3.0)), abs=0.01)
    assert s == pytest.approx(2.0 / math.sqrt(3.0) * f, rel=1e-7)
    # a closed crack (K_I < 0) counts as K_I = 0 unless asked otherwise
    assert mm.gmts_max(-0.3, 1.0, 0.0, rc)[1] == pytest.approx(s, rel=1e-9)
    assert mm.gmts_max(-0.3, 1.0, 0.0, rc, closed=False)[1] < s


def test_brazilian_gmts_reference_numbers():
    """The numbers of the issue: GMTS with T and the (a/R)^2 factors 0.98 / 0.74, kinks 25 / 55
    deg; plain MTS 0.59 / 0.48."""
    g = {r["beta"]: r for r in mm.brazilian_gmts(D, TWO_A, KIC, SIGT, BETAS)}
    assert round(g[15.0]["ratio"], 2) == 0.98 and round(g[30.0]["ratio"], 2) == 0.74
    assert abs(g[15.0]["kink_deg"] - 25.0) < 1.0 and abs(g[30.0]["kink_deg"] - 55.0) < 0.5
    assert g[0.0]["ratio"] == 1.0 and g[0.0]["kink_deg"] < 1e-3
    # load at beta = 0: sigma_tt(r_c, 0) = K_I/sqrt(2 pi r_c) = sigma_t (r_c = l/2): LEFM
    assert g[0.0]["load"] == pytest.approx(KIC * math.sqrt(math.pi) * 0.05 / math.sqrt(0.015), rel=1e-9)
    ratios = [g[b]["ratio"] for b in BETAS]
    kinks = [g[b]["kink_deg"] for b in BETAS]
    assert all(np.diff(ratios) < 0) and all(np.diff(kinks) > 0)
    m = {r["beta"]: r for r in mm.brazilian_gmts(D, TWO_A, KIC, SIGT, BETAS, with_t=False)}
    assert round(m[15.0]["ratio"], 2) == 0.59 and round(m[30.0]["ratio"], 2) == 0.48
    assert m[30.0]["kink_deg"] == pytest.approx(70.53, abs=0.05)    # K_I = 0: pure mode II


def test_window_criterion():
    # mode I: the calibrated window reproduces the point method at theta = 0
    ell = (KIC / SIGT) ** 2 / math.pi
    K = KIC
    th, s = mm.window_max(K, 0.0, 0.0, ell)
    assert th == pytest.approx(0.0, abs=1e-4) and s == pytest.approx(SIGT, rel=1e-6)
    # the window smooths the GMTS angular functions: pure mode II kinks near 72 deg, K_IIc/K_Ic
    # between MTS (0.866) and 1
    th, s = mm.window_max(0.0, K, 0.0, ell)
    assert -75.0 < math.degrees(th) < -70.0
    assert 0.866 < SIGT / s < 0.95
    # T enters as T sin^2 theta: a negative T lowers the maximum and the kink angle
    thT, sT = mm.window_max(0.0, K, -0.2 * SIGT, ell)
    assert s - 0.2 * SIGT * math.sin(th) ** 2 - 1e-6 * SIGT < sT < s and abs(thT) < abs(th)
    gi, gii = mm.window_angular(thT)
    scale = mm.RADIAL_FACTOR / math.sqrt(2 * math.pi * mm.window_radius_factor() * ell)
    assert sT == pytest.approx(scale * K * gii - 0.2 * SIGT * math.sin(thT) ** 2, rel=1e-9)
    assert mm.window_radius_factor() == pytest.approx(1.5792, abs=2e-4)
    # Brazilian disc: within 10 % of GMTS in load and 2 deg in kink
    g = mm.brazilian_gmts(D, TWO_A, KIC, SIGT, BETAS)
    w = mm.brazilian_window(D, TWO_A, KIC, SIGT, BETAS)
    for a, b in zip(g, w):
        assert abs(b["ratio"] / a["ratio"] - 1.0) < 0.1 and abs(b["kink_deg"] - a["kink_deg"]) < 2.0


def test_predict_brazilian_cli():
    r = run_tool("predict", "--test", "brazilian", "--KIc", "1e5", "--beta", "0,15,30", "--csv")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    head = lines[0].split(",")
    rows = [dict(zip(head, (float(v) for v in ln.split(",")))) for ln in lines[1:]]
    assert [row["beta"] for row in rows] == [0.0, 15.0, 30.0]
    assert round(rows[1]["gmts_ratio"], 2) == 0.98 and round(rows[2]["gmts_ratio"], 2) == 0.74
    assert round(rows[1]["mts_ratio"], 2) == 0.59 and round(rows[2]["mts_ratio"], 2) == 0.48
    r = run_tool("predict", "--test", "brazilian", "--KIc", "1e5")
    assert r.returncode == 0 and "GMTS" in r.stdout and "r_c = l/2" in r.stdout


@pytest.mark.parametrize("args,msg", [
    (["--beta", "0,x"], "--beta must be a comma-separated list"),
    (["--beta", "95"], "--beta: angles must lie in [0, 90]"),
    (["--two-a", "0.2"], "between 0 and the diameter"),
    (["--two-a", "0.02,0.03"], "takes one crack length"),
    (["--diameter", "-1"], "--diameter must be > 0"),
    (["--closed-flaw"], "does not apply to --test brazilian"),
])
def test_predict_brazilian_bad_input(args, msg):
    r = run_tool("predict", "--test", "brazilian", "--KIc", "1e5", *args)
    assert r.returncode == 2 and msg in r.stderr and "Traceback" not in r.stderr


def test_cracked_disc_mixed_mode_reduced(tmp_path):
    """Reduced validation of failure nonlocal/gmts (examples/brazilian/mixedmode/results.md has the
    full table): the cracked disc of the issue at nx 60 (l/dx = 1.9), faces free (contact no, the
    stress-free crack of GMTS), beta = 0 and 30 deg: the load ratio within 15 % of GMTS (0.74) and
    the kink within 10 deg of 55 deg; the wing at beta = 0 runs along the crack."""
    from test_rocktests import need_lmp
    need_lmp()
    loads, kinks = {}, {}
    for beta in (0, 30):
        fl = tmp_path / ("F%d.csv" % beta)
        fl.write_text("xc,yc,length,angle_deg\n0,0,0.03,%d\n" % (90 - beta))
        out = tmp_path / ("b%d" % beta)
        r = run_tool("run", "--test", "brazilian", "--diameter", "0.1", "--nx", "60", "--fissure-list",
                     str(fl), "--var", "KIc", "0.1e6", "--var", "contact", "no", "--var", "pairextra",
                     "failure nonlocal/gmts", "--out", str(out), "-q")
        assert r.returncode == 0, r.stdout + r.stderr
        import json
        loads[beta] = json.loads((out / "summary.json").read_text())["peak_load_N_per_m"]
        kinks[beta] = mm.wing_kinks(str(out))
    ratio = loads[30] / loads[0]
    ref = {r["beta"]: r for r in mm.brazilian_gmts(D, TWO_A, KIC, SIGT, [30.0])}[30.0]
    print("gmts nx 60: P(30)/P(0) = %.3f (GMTS %.3f), kinks %s / %s"
          % (ratio, ref["ratio"], kinks[0], kinks[30]))
    assert abs(ratio / ref["ratio"] - 1.0) < 0.15
    for k in kinks[30]:
        assert abs(k - ref["kink_deg"]) < 10.0
    for k in kinks[0]:
        assert abs(k) < 10.0


def test_centre_crack_mode_i_of_the_window():
    """Mode I of failure nonlocal/gmts on the centre crack: LEFM for a >> l, and within 5 % of the
    non-local prediction of the 0.6 m plate (K_Ic 0.3 MPa sqrt(m)), between it and the TCD point
    method (GMTS with r_c = l/2 is the point method)."""
    from sphfraclib import toughness as tg
    a = 5.0
    assert mm.centre_crack_window_strength(0.3e6, 1e6, a) == pytest.approx(tg.lefm_strength(0.3e6, a), rel=0.01)
    for two_a in (0.06, 0.12, 0.24):
        g = mm.centre_crack_window_strength(0.3e6, 1e6, 0.5 * two_a, 0.6)
        n = tg.nonlocal_strength(0.3e6, 1e6, 0.5 * two_a, 0.6)["strength"]
        assert 0.95 < g / n < 1.0
