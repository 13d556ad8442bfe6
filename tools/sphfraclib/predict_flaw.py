"""Initiation stress of a closed frictional flaw in uniaxial compression: LEFM with the
maximum-tangential-stress criterion and the non-local criterion of ``pair_style sphfrac``'s
toughness mode.

SI units (Pa, m, Pa sqrt(m)).  A straight flaw of length 2a in an infinite plate, at the angle
beta from the horizontal; the load is a uniaxial compression of magnitude sigma (> 0) along the
vertical.  The flaw is closed: its faces carry the normal stress and slide against Coulomb
friction mu (no cohesion).

Resolved stresses on the flaw plane (magnitudes):

    sigma_n = sigma cos^2(beta)        (compressive)
    tau     = sigma sin(beta) cos(beta)

The faces slide once tau exceeds mu sigma_n; the crack then relieves the shear on its faces by
the effective shear tau_eff = tau - mu sigma_n = sigma (sin b cos b - mu cos^2 b), the normal
stress is transmitted unchanged, so K_I = 0 and (Horii & Nemat-Nasser 1986)

    K_II = tau_eff sqrt(pi a).

If tau_eff <= 0 (mu >= tan beta) the faces stick: the flaw is invisible to the elastic field and
no crack initiates at its tips by this mechanism.

* LEFM, maximum tangential stress (Erdogan & Sih 1963) for pure mode II: the tangential stress
  sigma_tt(theta) = K_II (-3/2) sin(theta) cos(theta/2) / sqrt(2 pi r) is largest at
  theta0 = 2 arctan(-1/sqrt(2)) = -70.53 deg (for K_II > 0; the sign follows -K_II), where
  sigma_tt sqrt(2 pi r) = (2/sqrt(3)) |K_II|; the crack kinks there when that reaches K_Ic:

      sigma_i = K_Ic / [(2/sqrt(3)) sqrt(pi a) (sin b cos b - mu cos^2 b)],   2/sqrt(3) = 1.1547.

  The far-field stress parallel to the flaw (the T-stress, -sigma sin^2 b) is left out, as in
  the classical criterion (a >> l).

* Non-local criterion (the model): the flaw's exact elastic field (the uniform field plus the
  Westergaard mode-II solution for the relieved shear tau_eff, Tada, Paris & Irwin) is averaged
  over a disc of physical radius R = c l with the weight of pair sphfrac (bell, (1 - r^2/R^2)^2),
  l = (K_Ic / sigma_t)^2 / pi, c calibrated on the mode-I crack-tip field exactly as for the
  centre crack (toughness.radius_factor: the mode-I table is reproduced and nothing is refitted
  here).  The largest principal stress of the averaged tensor, maximised over the disc centres
  around the tip (any direction, up to 2R from it), is linear in sigma; the applied stress at
  which it reaches sigma_t is the predicted initiation stress.  Everything the tip field does
  enters: the mode-II singularity, the far-field compression (which the average mixes in over
  R) and the T-stress, so for a >> R the result tends to the mode-II strength of the averaged
  K field, sigma_i -> K_IIc^model / (sqrt(pi a) tau_eff / sigma) with K_IIc^model = (g_I / g_II)
  K_Ic (g: the largest disc average of the unit K field of each mode), which is the model's own
  ratio K_IIc / K_Ic = 0.923 (MTS: sqrt(3)/2 = 0.866).  The direction of the initiated crack is reported
  two ways: the polar angle (from the flaw plane, ahead of the tip = 0) of the centre of the
  disc with the largest average, and the direction normal to the averaged largest principal
  stress there (the orientation of a tensile crack).  Local shear failure (the Mohr-Coulomb
  check that the toughness mode keeps) is not part of this prediction.

``sphfrac predict --closed-flaw`` prints these for lists of flaw angles and friction coefficients.
"""

import functools
import math

import numpy as np

from . import toughness as tg

#: 2 / sqrt(3): sigma_tt sqrt(2 pi r) / |K_II| at the MTS kink angle
MTS_MODE_II_FACTOR = 2.0 / math.sqrt(3.0)
#: |theta0| of pure mode II under MTS, radians (70.53 deg)
MTS_MODE_II_KINK = 2.0 * math.atan(1.0 / math.sqrt(2.0))


# ---------------------------------------------------------------- closed forms

def resolved_stresses(sigma, beta):
    """(sigma_n, tau): magnitudes of the normal (compressive) and shear stress on a plane at beta
    [rad] from the horizontal under a vertical uniaxial compression sigma."""
    c, s = math.cos(beta), math.sin(beta)
    return sigma * c * c, sigma * s * c


def effective_shear_factor(beta, mu):
    """tau_eff / sigma = sin b cos b - mu cos^2 b (<= 0: the faces stick)."""
    c, s = math.cos(beta), math.sin(beta)
    return s * c - mu * c * c


def mode_ii_sif(sigma, beta, mu, a):
    """K_II = (tau - mu sigma_n) sqrt(pi a) of the closed flaw (0 if the faces stick)."""
    return max(effective_shear_factor(beta, mu), 0.0) * sigma * math.sqrt(math.pi * a)


def lefm_initiation(KIc, a, beta, mu):
    """Applied compression at which MTS initiates a kink at the flaw tips; None when
    sin b cos b - mu cos^2 b <= 0 (no sliding, no initiation by this mechanism)."""
    f = effective_shear_factor(beta, mu)
    if not f > 0.0:
        return None
    return KIc / (MTS_MODE_II_FACTOR * math.sqrt(math.pi * a) * f)


def mts_kink_angle_deg():
    """|theta0| of pure mode II under MTS [deg] (70.53)."""
    return math.degrees(MTS_MODE_II_KINK)


def wing_angle_from_axis_deg(beta, kink):
    """Angle [deg] between the loading axis (vertical) and a straight crack leaving the flaw at
    the polar angle kink [rad] from the flaw plane (counter-clockwise, the sense of the wings
    of a flaw at beta from the horizontal, see flaw_stress), folded to [0, 90]."""
    ang = math.degrees(beta + kink) % 180.0
    return abs(ang - 90.0)


# ---------------------------------------------------------------- elastic fields

def mode_ii_westergaard(x, y, a, tau=1.0):
    """Plane field (sxx, syy, sxy) of a crack [-a, a] on the x-axis whose faces are free of shear,
    under remote shear tau, MINUS the uniform remote shear: the perturbation a sliding flaw adds
    to the uniform field when its faces shed the shear tau.  Points on the faces take y -> 0+."""
    z = np.asarray(x, dtype=float) + 1j * np.asarray(y, dtype=float)
    sq = np.sqrt(z - a) * np.sqrt(z + a)        # branch cut on the crack, ~ z at infinity
    Z = tau * z / sq
    dZ = -tau * a * a / sq ** 3
    yy = np.asarray(y, dtype=float)
    sxx = 2.0 * Z.imag + yy * dZ.real
    syy = -yy * dZ.real
    sxy = Z.real - yy * dZ.imag - tau
    return sxx, syy, sxy


def k2_field_stress(r, theta, K=1.0):
    """Mode-II crack-tip field (sxx, syy, sxy) at polar (r, theta) about the tip."""
    f = K / np.sqrt(2.0 * math.pi * r)
    c, s = np.cos(0.5 * theta), np.sin(0.5 * theta)
    s3, c3 = np.sin(1.5 * theta), np.cos(1.5 * theta)
    return -f * s * (2.0 + c * c3), f * s * c * c3, f * c * (1.0 - s * s3)


def flaw_stress(x, y, a, beta, mu, sigma=1.0):
    """Stress (sxx, syy, sxy) in the flaw's axes (x along the flaw, origin at its centre, the
    right tip at (a, 0)) around a closed flaw at beta from the horizontal under a vertical
    compression sigma with face friction mu.  The horizontal axis is rotated by beta
    counter-clockwise onto the flaw, so the flaw rises to the right; the wings then leave the
    right tip at positive polar angles."""
    c, s = math.cos(beta), math.sin(beta)
    # the uniform field: global syy = -sigma rotated into the flaw axes
    sxx0, syy0, sxy0 = -sigma * s * s, -sigma * c * c, -sigma * s * c
    shed = max(effective_shear_factor(beta, mu), 0.0) * sigma      # |shear the faces shed|
    px, py, pxy = mode_ii_westergaard(x, y, a, math.copysign(shed, sxy0))
    return sxx0 + px, syy0 + py, sxy0 + pxy


# ---------------------------------------------------------------- non-local average

def _tip_disc_quadrature(R, cx, cy, n_theta, n_r):
    """(r, theta, w) about the tip covering the disc of radius R centred at (cx, cy) relative to
    the tip, which it must contain: rays from the tip, r = r_max u^2 (the r^(-1/2) singularity is
    integrated exactly); theta in (-pi, pi), the rays at +-pi along the crack faces."""
    gt, wt = tg._gauss(n_theta)
    theta = math.pi * gt
    wth = math.pi * wt
    gu, wu = tg._gauss(n_r)
    u = 0.5 * (gu + 1.0)
    wuu = 0.5 * wu
    ce = cx * np.cos(theta) + cy * np.sin(theta)
    # (clipped at 0: a disc through the tip, |c| = R to rounding)
    rmax = ce + np.sqrt(np.maximum(R * R - cx * cx - cy * cy + ce * ce, 0.0))
    T, U = np.meshgrid(theta, u, indexing="ij")
    RM = np.repeat(rmax[:, None], n_r, axis=1)
    r = RM * U ** 2
    w = (wth[:, None] * wuu[None, :]) * (2.0 * RM * U) * r
    return r, T, w


def _centre_disc_quadrature(R, cx, cy, n_theta, n_r):
    """(r, theta, w) about the tip for the disc of radius R centred at (cx, cy), polar about the
    centre (the disc does not contain the tip)."""
    gt, wt = tg._gauss(n_theta)
    phi = math.pi * gt
    gu, wu = tg._gauss(n_r)
    rho = 0.5 * R * (gu + 1.0)
    P, RH = np.meshgrid(phi, rho, indexing="ij")
    w = (math.pi * wt)[:, None] * (0.5 * R * wu)[None, :] * RH
    px = cx + RH * np.cos(P)
    py = cy + RH * np.sin(P)
    return np.hypot(px, py), np.arctan2(py, px), w


def disc_average(field, R, cx, cy, kind="bell", n_theta=240, n_r=40):
    """Weighted average (sxx, syy, sxy) of field(r, theta) (polar about the tip) over the disc
    of radius R centred at (cx, cy) from the tip."""
    if math.hypot(cx, cy) < R:
        r, T, w = _tip_disc_quadrature(R, cx, cy, n_theta, n_r)
    else:
        r, T, w = _centre_disc_quadrature(R, cx, cy, n_theta, n_r)
    keep = w > 0.0              # rays of zero length (a disc through the tip) sit on the tip
    r, T, w = r[keep], T[keep], w[keep]
    q = np.minimum(np.hypot(r * np.cos(T) - cx, r * np.sin(T) - cy) / R, 1.0)
    ww = tg.weight(q, kind) * w
    wsum = np.sum(ww)
    return tuple(float(np.sum(v * ww) / wsum) for v in field(r, T))


def principal_max(sxx, syy, sxy):
    """(s1, angle [rad] of its direction from the x-axis)."""
    s1 = 0.5 * (sxx + syy) + math.sqrt(0.25 * (sxx - syy) ** 2 + sxy ** 2)
    return s1, 0.5 * math.atan2(2.0 * sxy, sxx - syy)


#: disc centres searched, distance from the tip in units of R
SEARCH_RHO = (0.0, 2.0)


def _maximise_polar(f, n_rho=9, n_psi=48):
    """(rho, psi, f) of the maximum of f(rho, psi) over rho in SEARCH_RHO (units of R), psi in
    (-pi, pi]: a grid, then a shrinking pattern search around the best node."""
    best = None
    for rho in np.linspace(SEARCH_RHO[0] + 0.05, SEARCH_RHO[1], n_rho):
        for psi in np.linspace(-math.pi, math.pi, n_psi, endpoint=False):
            v = f(rho, psi)
            if best is None or v > best[2]:
                best = (float(rho), float(psi), v)
    rho, psi, v = best
    drho, dpsi = (SEARCH_RHO[1] - SEARCH_RHO[0]) / (n_rho - 1), 2.0 * math.pi / n_psi
    while drho > 1e-4:
        moved = False
        for dr, dp in ((drho, 0.0), (-drho, 0.0), (0.0, dpsi), (0.0, -dpsi)):
            r2 = min(max(rho + dr, 1e-3), SEARCH_RHO[1])
            p2 = psi + dp
            v2 = f(r2, p2)
            if v2 > v:
                rho, psi, v, moved = r2, p2, v2, True
                break
        if not moved:
            drho *= 0.5
            dpsi *= 0.5
    psi = math.atan2(math.sin(psi), math.cos(psi))
    return rho, psi, v


@functools.lru_cache(maxsize=None)
def mode_ii_tip_factor(kind="bell"):
    """g_II of max s1avg = g_II |K_II| / sqrt(R) for the unit mode-II K field (R = 1), over the
    disc centres around the tip; returns (g_II, rho/R, psi [rad]) for K_II < 0 (wings at
    positive polar angles, the sense of flaw_stress)."""
    field = lambda r, T: k2_field_stress(r, T, -1.0)
    f = lambda rho, psi: principal_max(*disc_average(field, 1.0, rho * math.cos(psi),
                                                     rho * math.sin(psi), kind))[0]
    rho, psi, g = _maximise_polar(f)
    return g, rho, psi


def model_mode_ratio(kind="bell"):
    """K_IIc / K_Ic of the non-local criterion for the averaged K fields (MTS: 0.866).  The
    mode-I factor is the centre-crack calibration's, searched on the crack line; a search over
    all directions finds the same maximum (on the crack line, d = 0.37 R)."""
    gI = tg.tip_factor(kind, "s1avg")[0]
    return gI / mode_ii_tip_factor(kind)[0]


def nonlocal_initiation(KIc, sigt, a, beta, mu, kind="bell", c=None, n_theta=240, n_r=40):
    """The model's initiation stress of the closed flaw (dict): l, c, R, the largest average of
    s1 per unit applied compression, the centre (rho, psi) of that disc, the crack direction
    normal to the averaged s1 there, and the strength (None when the faces stick)."""
    if c is None:
        c = tg.radius_factor(kind, "s1avg")
    L = tg.material_length(KIc, sigt)
    R = c * L
    if 3.0 * R >= 2.0 * a:
        raise ValueError("the searched discs (up to 3R = %.4g m from the tip) reach the other "
                         "tip of the flaw: its length 2a = %.4g m must exceed 3R" % (3 * R, 2 * a))
    out = {"l": L, "c": c, "R": R, "strength": None, "avg_max": None, "rho": None, "psi": None,
           "crack_dir": None}
    if not effective_shear_factor(beta, mu) > 0.0:
        return out

    def field(r, T):
        return flaw_stress(a + r * np.cos(T), r * np.sin(T), a, beta, mu, 1.0)

    def f(rho, psi):
        return principal_max(*disc_average(field, R, rho * R * math.cos(psi),
                                           rho * R * math.sin(psi), kind, n_theta, n_r))[0]

    rho, psi, v = _maximise_polar(f)
    s1, ang = principal_max(*disc_average(field, R, rho * R * math.cos(psi),
                                          rho * R * math.sin(psi), kind, n_theta, n_r))
    crack = ang + 0.5 * math.pi        # a tensile crack runs normal to s1
    crack = math.atan2(math.sin(crack), math.cos(crack))
    if crack < -0.5 * math.pi:          # the half-line leaving the tip forwards-ish: (-90, 90]
        crack += math.pi
    elif crack > 0.5 * math.pi:
        crack -= math.pi
    out.update(avg_max=v, rho=rho, psi=psi, crack_dir=crack,
               strength=(sigt / v) if v > 0.0 else None)
    return out


def window_initiation(KIc, sigt, a, beta, mu, n_phi=160, n_r=40, n_dir=181):
    """The initiation stress of the closed flaw under the directional criterion of ``failure
    nonlocal/gmts`` (and nonlocal/gmts/shear), its vertex at the tip (dict): l, R_w, the largest
    window average of the normal stress per unit applied compression, its direction theta0 (polar
    angle from the flaw plane ahead of the tip, the kink) and the strength (None when the faces
    stick).  The window of the pair style on the flaw's exact elastic field (flaw_stress): for a
    direction theta, the stress normal to it, n.sigma.n with n = (-sin theta, cos theta), averaged
    with the weight (1 - r^2/R_w^2)^2 cos^6(phi - theta) r dr dphi over |phi - theta| < pi/2,
    r < R_w = mixedmode.window_radius_factor() l (r = R_w u^2: the r^(-1/2) singularity is
    integrated exactly); maximised over theta (n_dir directions, then a parabola).  Unlike the
    K + T near-tip form (mixedmode.window_max) it keeps the compression normal to the flaw that
    the closed faces transmit."""
    from . import mixedmode as mm
    L = tg.material_length(KIc, sigt)
    Rw = mm.window_radius_factor() * L
    out = {"l": L, "Rw": Rw, "strength": None, "avg_max": None, "kink": None}
    if 2.0 * Rw >= 2.0 * a:
        raise ValueError("the window (R_w = %.4g m) reaches the other tip of the flaw: its length "
                         "2a = %.4g m must exceed 2 R_w" % (Rw, 2 * a))
    if not effective_shear_factor(beta, mu) > 0.0:
        return out
    gd, wd = tg._gauss(n_phi)
    d = 0.5 * math.pi * gd
    wphi = 0.5 * math.pi * wd * np.cos(d) ** mm.WINDOW_POWER
    gu, wu = tg._gauss(n_r)
    u = 0.5 * (gu + 1.0)
    r = Rw * u * u
    wr = 0.5 * wu * (1.0 - u ** 4) ** 2 * r * (2.0 * Rw * u)
    W = wphi[:, None] * wr[None, :]
    wsum = float(np.sum(W))

    def avg(theta):
        phi = theta + d[:, None]
        sxx, syy, sxy = flaw_stress(a + r[None, :] * np.cos(phi), r[None, :] * np.sin(phi), a, beta, mu, 1.0)
        return float(np.sum(W * mm.normal_stress(sxx, syy, sxy, theta))) / wsum

    ths = np.linspace(-math.pi, math.pi, n_dir, endpoint=False)
    vals = np.array([avg(t) for t in ths])
    k = int(np.argmax(vals))
    vm, v0, vp = vals[(k - 1) % n_dir], vals[k], vals[(k + 1) % n_dir]
    h = ths[1] - ths[0]
    curv = vm - 2.0 * v0 + vp
    off = 0.5 * (vm - vp) / curv if curv < 0.0 else 0.0
    theta0 = ths[k] + off * h
    v = avg(theta0)
    out.update(avg_max=v, kink=math.atan2(math.sin(theta0), math.cos(theta0)),
               strength=(sigt / v) if v > 0.0 else None)
    return out


def predictions(KIc, sigt, a, beta, mu, kind="bell", c=None):
    """LEFM and non-local predictions for one flaw (dict; angles in degrees)."""
    nl = nonlocal_initiation(KIc, sigt, a, beta, mu, kind, c)
    lefm = lefm_initiation(KIc, a, beta, mu)
    deg = lambda v: None if v is None else math.degrees(v)
    win = window_initiation(KIc, sigt, a, beta, mu)
    out = {"a": a, "two_a": 2 * a, "beta_deg": math.degrees(beta), "mu": mu, "KIc": KIc,
           "sigt": sigt, "l": nl["l"], "a_over_l": a / nl["l"], "R": nl["R"], "c": nl["c"],
           "tau_eff_factor": effective_shear_factor(beta, mu),
           "lefm": lefm, "lefm_kink_deg": mts_kink_angle_deg() if lefm else None,
           "lefm_wing_from_axis_deg": (wing_angle_from_axis_deg(beta, MTS_MODE_II_KINK)
                                       if lefm else None),
           "nonlocal": nl["strength"], "nonlocal_centre_deg": deg(nl["psi"]),
           "nonlocal_centre_rho_over_R": nl["rho"], "nonlocal_crack_deg": deg(nl["crack_dir"]),
           "nonlocal_over_lefm": (nl["strength"] / lefm) if (lefm and nl["strength"]) else None,
           "window": win["strength"], "window_kink_deg": deg(win["kink"]), "Rw": win["Rw"],
           "window_over_lefm": (win["strength"] / lefm) if (lefm and win["strength"]) else None}
    return out
