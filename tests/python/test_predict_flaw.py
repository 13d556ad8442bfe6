"""tools/sphfraclib/predict_flaw.py (sphfrac predict --closed-flaw): a closed frictional flaw in
uniaxial compression, LEFM with the maximum-tangential-stress criterion and the non-local
criterion of the toughness mode."""

import math

import numpy as np
import pytest

from conftest import run_tool
from sphfraclib import mixedmode as mm
from sphfraclib import predict_flaw as pf
from sphfraclib import toughness as tg

KIC, SIGT, A = 0.1e6, 1e6, 0.03
CASES = [(b, m) for b in (30.0, 45.0, 60.0) for m in (0.0, 0.5)]


@pytest.mark.parametrize("beta_deg,mu", CASES)
def test_lefm_formula(beta_deg, mu):
    b = math.radians(beta_deg)
    expect = KIC / (1.1547005383792515 * math.sqrt(math.pi * A)
                    * (math.sin(b) * math.cos(b) - mu * math.cos(b) ** 2))
    assert pf.lefm_initiation(KIC, A, b, mu) == pytest.approx(expect, rel=1e-14)
    # at that stress K_II (2/sqrt 3) = K_Ic
    s = pf.lefm_initiation(KIC, A, b, mu)
    assert pf.mode_ii_sif(s, b, mu, A) * 2.0 / math.sqrt(3.0) == pytest.approx(KIC, rel=1e-14)
    sn, tau = pf.resolved_stresses(s, b)
    assert (tau - mu * sn) * math.sqrt(math.pi * A) == pytest.approx(pf.mode_ii_sif(s, b, mu, A))


@pytest.mark.parametrize("beta_deg,mu", CASES)
def test_lefm_from_the_flaw_field(beta_deg, mu):
    """The flaw's elastic field (uniform stress + sliding crack) near the tip: K_I = 0, K_II =
    tau_eff sqrt(pi a); its tangential stress is largest at 70.5 deg from the flaw plane and
    reaches K_Ic/sqrt(2 pi r) at the formula's initiation stress."""
    b = math.radians(beta_deg)
    s = pf.lefm_initiation(KIC, A, b, mu)
    r = 1e-10 * A
    th = np.linspace(-math.pi + 1e-3, math.pi - 1e-3, 20001)
    sxx, syy, sxy = pf.flaw_stress(A + r * np.cos(th), r * np.sin(th), A, b, mu, s)
    c, sn = np.cos(th), np.sin(th)
    stt = sxx * sn * sn + syy * c * c - 2.0 * sxy * sn * c
    k = int(np.argmax(stt))
    assert math.degrees(th[k]) == pytest.approx(pf.mts_kink_angle_deg(), abs=0.05)
    assert stt[k] * math.sqrt(2.0 * math.pi * r) == pytest.approx(KIC, rel=2e-3)
    # ahead of the tip: no opening, shear = K_II / sqrt(2 pi r) (sign: the wings turn
    # counter-clockwise, K_II < 0 in the flaw's axes)
    s0 = pf.flaw_stress(np.array([A + r]), np.array([0.0]), A, b, mu, s)
    kII = pf.mode_ii_sif(s, b, mu, A)
    assert s0[2][0] * math.sqrt(2.0 * math.pi * r) == pytest.approx(-kII, rel=2e-3)
    assert abs(s0[1][0] * math.sqrt(2.0 * math.pi * r)) < 1e-3 * kII


def test_faces_on_the_flaw():
    """The closed flaw transmits the normal stress and mu sigma_n of shear; the faces stick when
    mu >= tan(beta): no initiation by this mechanism, and the field is the uniform one."""
    b, mu, s = math.radians(45.0), 0.3, 2.0
    x = np.array([-0.5, 0.0, 0.7]) * A
    sxx, syy, sxy = pf.flaw_stress(x, np.zeros(3), A, b, mu, s)
    sn, tau = pf.resolved_stresses(s, b)
    assert np.allclose(syy, -sn, rtol=1e-12)
    assert np.allclose(sxy, -mu * sn, rtol=1e-9)
    far = pf.flaw_stress(np.array([1e4 * A]), np.array([3e4 * A]), A, b, mu, s)
    assert far[1][0] == pytest.approx(-sn, rel=1e-6)
    assert far[2][0] == pytest.approx(-tau, rel=1e-6)
    for beta_deg, m in ((30.0, math.tan(math.radians(30.0))), (45.0, 1.0), (60.0, 2.0)):
        bb = math.radians(beta_deg)
        assert pf.lefm_initiation(KIC, A, bb, m) is None
        stuck = pf.flaw_stress(x, np.full(3, 1e-3 * A), A, bb, m, s)
        sn2, tau2 = pf.resolved_stresses(s, bb)
        assert np.allclose(stuck[2], -tau2, rtol=1e-9) and np.allclose(stuck[1], -sn2, rtol=1e-9)
        assert pf.predictions(KIC, SIGT, A, bb, m)["nonlocal"] is None


def test_mode_ii_near_tip_field():
    """The mode-II Westergaard perturbation tends to the K_II field (plus the shed shear)."""
    a, r = 0.05, 1e-6
    for th in (0.3, 1.2, -2.0, 2.9):
        w = pf.mode_ii_westergaard(a + r * math.cos(th), r * math.sin(th), a, 1.0)
        k = pf.k2_field_stress(r, th, math.sqrt(math.pi * a))
        assert w[0] == pytest.approx(k[0], rel=1e-3)
        assert w[1] == pytest.approx(k[1], rel=1e-3)
        assert w[2] + 1.0 == pytest.approx(k[2], rel=1e-3)


def test_disc_average_quadratures():
    """A uniform field averages to itself with both quadratures; a disc containing the tip and
    its neighbour just outside give nearly the same average of the singular field."""
    u = lambda r, T: (np.full_like(r, 2.0), np.full_like(r, -3.0), np.full_like(r, 0.5))
    for cx, cy in ((0.3, 0.2), (1.5, -0.4)):
        assert pf.disc_average(u, 1.0, cx, cy) == pytest.approx((2.0, -3.0, 0.5), rel=1e-12)
    f = lambda r, T: pf.k2_field_stress(r, T, -1.0)
    inside = pf.disc_average(f, 1.0, 0.0, 0.999, n_theta=400, n_r=60)
    outside = pf.disc_average(f, 1.0, 0.0, 1.001, n_theta=400, n_r=60)
    assert inside == pytest.approx(outside, rel=5e-3, abs=2e-3)


def test_model_mode_ii_factor():
    """The averaged mode-II K field: its largest s1 lies above the crack plane (wings at positive
    polar angles for K_II < 0) and the model's K_IIc/K_Ic is below one."""
    g, rho, psi = pf.mode_ii_tip_factor()
    assert 0.0 < rho < pf.SEARCH_RHO[1]
    assert 0.0 < psi < math.pi
    ratio = pf.model_mode_ratio()
    assert ratio == pytest.approx(tg.tip_factor()[0] / g)
    assert 0.5 < ratio < 1.0


def test_nonlocal_initiation_is_the_largest_average():
    """At the predicted stress the largest averaged s1 equals sigma_t, and no disc centre on a
    grid around the tip exceeds it."""
    b, mu = math.radians(45.0), 0.5
    nl = pf.nonlocal_initiation(KIC, SIGT, A, b, mu)
    s, R = nl["strength"], nl["R"]
    field = lambda r, T: pf.flaw_stress(A + r * np.cos(T), r * np.sin(T), A, b, mu, s)
    best = pf.principal_max(*pf.disc_average(field, R, nl["rho"] * R * math.cos(nl["psi"]),
                                             nl["rho"] * R * math.sin(nl["psi"])))[0]
    assert best == pytest.approx(SIGT, rel=1e-9)
    for rho in (0.2, 0.6, 1.0, 1.0 + 1e-12, 1.6):
        for psi in np.linspace(-math.pi, math.pi, 24, endpoint=False):
            v = pf.principal_max(*pf.disc_average(field, R, rho * R * math.cos(psi),
                                                  rho * R * math.sin(psi)))[0]
            assert v <= SIGT * (1 + 1e-6)
    # stronger than LEFM at this a/l (the average mixes in the far-field compression), and the
    # crack leaves the tip towards the loading axis
    assert s > pf.lefm_initiation(KIC, A, b, mu)
    assert 30.0 < math.degrees(nl["crack_dir"]) < 90.0


def test_nonlocal_rejects_a_short_flaw():
    with pytest.raises(ValueError, match="must exceed 3R"):
        pf.nonlocal_initiation(KIC, SIGT, 0.002, math.radians(45.0), 0.0)


def test_cli_closed_flaw():
    p = run_tool("predict", "--closed-flaw", "--KIc", KIC, "--two-a", 2 * A, "--beta", "45",
                 "--mu", "0.5,1.5", "--csv")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    head = lines[0].split(",")
    row = dict(zip(head, lines[1].split(",")))
    assert float(row["lefm"]) == pytest.approx(pf.lefm_initiation(KIC, A, math.radians(45), 0.5),
                                               rel=1e-5)
    assert float(row["lefm_kink_deg"]) == pytest.approx(70.5288, rel=1e-5)
    w = pf.window_initiation(KIC, SIGT, A, math.radians(45), 0.5)
    assert float(row["window"]) == pytest.approx(w["strength"], rel=1e-5)
    assert float(row["window_kink_deg"]) == pytest.approx(math.degrees(w["kink"]), rel=1e-5)
    stuck = dict(zip(head, lines[2].split(",")))
    assert stuck["lefm"] == "" and stuck["nonlocal"] == "" and stuck["window"] == ""
    for bad, msg in ((["--beta", "90"], "between 0 and 90"), (["--mu", "-1"], ">= 0"),
                     (["--beta", "x"], "comma-separated"), (["--two-a", "0.002"], "exceed 3R")):
        p = run_tool("predict", "--closed-flaw", "--KIc", KIC, *bad)
        assert p.returncode == 2 and msg in p.stderr, (bad, p.stderr)


def test_window_tends_to_the_k_field_window():
    """The directional window of failure nonlocal/gmts on the flaw's exact field: for a >> l it
    tends to the window on the mode-II K field (mixedmode.window_max: kink 71.7 deg, K_IIc/K_Ic
    0.902); the far-field compression over R_w adds a term of relative size sqrt(l/a), removed by
    extrapolating from a/l = 256 and 1024."""
    th, v = mm.window_max(0.0, -1.0, 0.0, 1.0)
    k_only = (1.0 / math.sqrt(math.pi)) / v          # K_IIc / K_Ic of the K-field window
    ell = tg.material_length(KIC, SIGT)
    b = math.radians(45.0)
    ratio = {}
    for aol in (256, 1024):
        a = aol * ell
        w = pf.window_initiation(KIC, SIGT, a, b, 0.0, n_dir=181)
        ratio[aol] = pf.mode_ii_sif(w["strength"], b, 0.0, a) / KIC
        if aol == 1024:
            assert math.degrees(w["kink"]) == pytest.approx(math.degrees(th), abs=0.5)
    assert ratio[256] > ratio[1024] > k_only
    assert 2.0 * ratio[1024] - ratio[256] == pytest.approx(k_only, rel=0.01)


def test_window_at_finite_flaw_and_sticking_faces():
    """At a/l = 4 the compression that the closed faces transmit lowers the window's kink below
    the K-field value and raises the strength above LEFM (more so with friction, which leaves
    less shear to shed); faces that stick (mu >= tan beta) give no initiation."""
    ell = tg.material_length(KIC, SIGT)
    a = 4.0 * ell
    b = math.radians(45.0)
    w0 = pf.window_initiation(KIC, SIGT, a, b, 0.0, n_dir=181)
    w5 = pf.window_initiation(KIC, SIGT, a, b, 0.5, n_dir=181)
    assert 50.0 < math.degrees(w5["kink"]) < math.degrees(w0["kink"]) < 70.0
    assert w0["strength"] > pf.lefm_initiation(KIC, a, b, 0.0)
    assert w5["strength"] / pf.lefm_initiation(KIC, a, b, 0.5) > w0["strength"] / pf.lefm_initiation(KIC, a, b, 0.0)
    assert pf.window_initiation(KIC, SIGT, a, b, 1.0)["strength"] is None
    with pytest.raises(ValueError):
        pf.window_initiation(KIC, SIGT, 0.5 * ell, b, 0.0)
