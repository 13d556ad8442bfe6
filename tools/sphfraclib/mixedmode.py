"""Mixed-mode (I/II) fracture predictions: the generalized maximum-tangential-stress criterion
with the T-stress (GMTS) for the centrally cracked Brazilian disc, and the model's own
directional (window) criterion of ``failure nonlocal/gmts``.

SI units (Pa, m, N per m of thickness).  Crack of length 2a through the centre of a disc of
radius R, at beta from the loading diameter, point loads P per unit thickness t = 1.

* K factors (Atkinson, Smelser & Sanchez 1982, to (a/R)^2):
      K_I  = N_I  P sqrt(a) / (sqrt(pi) R t),  N_I  = 1 - 4 s^2 + 4 s^2 (1 - 4 c^2) (a/R)^2
      K_II = N_II P sqrt(a) / (sqrt(pi) R t),  N_II = [2 + (8 c^2 - 5) (a/R)^2] sin 2 beta
  (s = sin beta, c = cos beta).  N_I < 0 means the faces close: a closed frictionless crack has
  K_I = 0 (the default here, ``closed=True``).
* T-stress: the far field at the disc centre (sigma = P/(pi R t) across the loading diameter,
  -3 P/(pi R t) along it) resolved on the crack: T = -4 cos 2 beta P / (pi R t).
* GMTS (Smith, Ayatollahi & Pavier 2001): the tangential stress at r_c from the tip,
      sigma_tt(theta) = [K_I cos^3(theta/2) - 1.5 K_II cos(theta/2) sin(theta)] / sqrt(2 pi r_c)
                        + T sin^2(theta),
  maximised over theta; fracture when the maximum reaches K_Ic / sqrt(2 pi r_c).  With
  r_c = l/2 (l = (K_Ic/sigma_t)^2/pi, the point method of the Theory of Critical Distances)
  that is sigma_t.  theta0 < 0 for K_II > 0; reported here as |theta0| from the crack plane.
  Without T (``with_t=False``) this is Erdogan & Sih's MTS, independent of r_c.

* The model's criterion (``failure nonlocal/gmts``, sphfrac_failure_gmts.h): for a particle and
  a direction e(theta), the stress normal to e, sigma_nn = n.sigma.n (n perpendicular to e),
  averaged over the half disc of radius R_w ahead of the particle with the weight
  (1 - r^2/R_w^2)^2 cos^m(phi - theta) (phi: polar angle of the point seen from the particle),
  maximised over theta.  For the singular near-tip field the average separates into a radial
  factor and angular functions g_I(theta), g_II(theta) (the GMTS functions smoothed by the window);
  R_w is calibrated so that the mode-I average ahead of a tip reaches sigma_t at K_I = K_Ic.
"""

import functools
import math

import numpy as np

#: exponent m of the angular window cos^m of the model's directional average (pair sphfrac)
WINDOW_POWER = 6


# ---------------------------------------------------------------- cracked Brazilian disc

def atkinson_factors(beta_deg, a_over_R):
    """(N_I, N_II) of the centrally cracked Brazilian disc to (a/R)^2 (Atkinson et al. 1982)."""
    b = math.radians(beta_deg)
    s2, c2 = math.sin(b) ** 2, math.cos(b) ** 2
    q = a_over_R ** 2
    n1 = 1.0 - 4.0 * s2 + 4.0 * s2 * (1.0 - 4.0 * c2) * q
    n2 = (2.0 + (8.0 * c2 - 5.0) * q) * math.sin(2.0 * b)
    return n1, n2


def brazilian_t_factor(beta_deg):
    """T / (P/(pi R t)) of the centrally cracked Brazilian disc: -4 cos 2 beta."""
    return -4.0 * math.cos(2.0 * math.radians(beta_deg))


def tangential_stress(theta, KI, KII, T, rc):
    """GMTS tangential stress at (r_c, theta) about the tip (theta in radians, array or float)."""
    th = np.asarray(theta, dtype=float)
    h = 0.5 * th
    sing = (KI * np.cos(h) ** 3 - 1.5 * KII * np.cos(h) * np.sin(th)) / math.sqrt(2.0 * math.pi * rc)
    return sing + T * np.sin(th) ** 2


def _argmax_angle(f, lo=-0.5 * math.pi, hi=0.5 * math.pi, n=721):
    """(theta, f(theta)) of the largest value of f on [lo, hi]: grid, then golden section."""
    ts = np.linspace(lo, hi, n)
    vs = np.asarray(f(ts), dtype=float)
    k = int(np.argmax(vs))
    a, b = ts[max(k - 1, 0)], ts[min(k + 1, n - 1)]
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    for _ in range(60):
        c, d = b - g * (b - a), a + g * (b - a)
        if float(f(c)) >= float(f(d)):
            b = d
        else:
            a = c
    t = 0.5 * (a + b)
    v = float(f(t))
    if v < vs[k]:
        return float(ts[k]), float(vs[k])
    return float(t), v


def gmts_max(KI, KII, T, rc, closed=True):
    """(largest tangential stress, its angle theta0 in radians) of GMTS; closed: K_I < 0 -> 0."""
    if closed:
        KI = max(KI, 0.0)
    # the maximum lies within 90 degrees of the crack plane for any K_I >= 0 and T <= 0; search
    # the whole front half for other T
    return _argmax_angle(lambda t: tangential_stress(t, KI, KII, T, rc), -0.95 * math.pi, 0.95 * math.pi)


def brazilian_gmts(diameter, two_a, KIc, sigt, betas, rc=None, with_t=True, corrections=True,
                   closed=True):
    """GMTS prediction of the centrally cracked Brazilian disc per beta (degrees): rows with
    beta, N_I, N_II, T/(P/(pi R)), load P [N/m], P/P(0), kink |theta0| [deg].  rc: critical
    distance (default l/2); with_t False: MTS; corrections False: a/R -> 0 in N_I, N_II."""
    R = 0.5 * diameter
    a = 0.5 * two_a
    if not 0.0 < a < R:
        raise ValueError("crack length 2a = %g must be between 0 and the diameter %g" % (two_a, diameter))
    ell = (KIc / sigt) ** 2 / math.pi
    if rc is None:
        rc = 0.5 * ell
    rows = []
    unit = math.sqrt(a) / (math.sqrt(math.pi) * R)      # K per unit P (t = 1)
    sref = 1.0 / (math.pi * R)                           # P/(pi R t) per unit P
    for beta in [0.0] + list(betas):
        n1, n2 = atkinson_factors(beta, a / R if corrections else 0.0)
        tf = brazilian_t_factor(beta) if with_t else 0.0
        th, smax = gmts_max(n1 * unit, n2 * unit, tf * sref, rc, closed)
        load = (KIc / math.sqrt(2.0 * math.pi * rc)) / smax
        rows.append({"beta": beta, "N_I": n1, "N_II": n2, "T_factor": tf, "load": load,
                     "kink_deg": abs(math.degrees(th)), "theta0_deg": math.degrees(th)})
    return _relative_to_beta0(rows)



def _relative_to_beta0(rows):
    """The rows after the first (beta = 0), each with its load over the first row's as "ratio"."""
    p0 = rows[0]["load"]
    rows = rows[1:]
    for r in rows:
        r["ratio"] = r["load"] / p0
    return rows

# ---------------------------------------------------------------- the model's window criterion

def williams_mode_i(phi):
    """Mode-I angular functions (sxx, syy, sxy) per K/sqrt(2 pi r)."""
    c, s = np.cos(0.5 * phi), np.sin(0.5 * phi)
    return c * (1 - s * np.sin(1.5 * phi)), c * (1 + s * np.sin(1.5 * phi)), c * s * np.cos(1.5 * phi)


def williams_mode_ii(phi):
    """Mode-II angular functions (sxx, syy, sxy) per K/sqrt(2 pi r)."""
    c, s = np.cos(0.5 * phi), np.sin(0.5 * phi)
    return -s * (2 + c * np.cos(1.5 * phi)), s * c * np.cos(1.5 * phi), c * (1 - s * np.sin(1.5 * phi))


def normal_stress(sxx, syy, sxy, theta):
    """Stress normal to the plane that contains the direction theta (normal n = (-sin, cos))."""
    s, c = np.sin(theta), np.cos(theta)
    return sxx * s * s + syy * c * c - 2.0 * sxy * s * c


def window_weight(dphi, m=WINDOW_POWER):
    """Angular window cos^m(dphi) on |dphi| < pi/2, 0 behind."""
    c = np.cos(dphi)
    return np.where(c > 0.0, c, 0.0) ** m


@functools.lru_cache(maxsize=None)
def _phi_rule(n=2000):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * math.pi * x, 0.5 * math.pi * w       # dphi in (-pi/2, pi/2)


def window_angular(theta, m=WINDOW_POWER):
    """(g_I, g_II): window averages of sigma_nn(theta) of the mode-I / mode-II angular functions
    seen from the tip (the field's polar angle phi stays within (-pi, pi): the crack faces)."""
    d, w = _phi_rule()
    phi = theta + d
    inside = (phi > -math.pi) & (phi < math.pi)
    ww = window_weight(d, m) * w * inside
    gI = np.sum(ww * normal_stress(*williams_mode_i(phi), theta)) / np.sum(ww)
    gII = np.sum(ww * normal_stress(*williams_mode_ii(phi), theta)) / np.sum(ww)
    return float(gI), float(gII)


#: radial factor of the bell weight for an r^(-1/2) field: int r^(1/2) (1-r^2)^2 dr / int r (1-r^2)^2 dr
RADIAL_FACTOR = (2.0 / 3.0 - 4.0 / 7.0 + 2.0 / 11.0) * 6.0


@functools.lru_cache(maxsize=None)
def window_radius_factor(m=WINDOW_POWER):
    """R_w / l: the window average of the mode-I field ahead of the tip (theta = 0),
    RADIAL_FACTOR g_I(0) K / sqrt(2 pi R_w), reaches sigma_t at K_Ic: R_w = (RADIAL_FACTOR g_I(0))^2 l / 2."""
    gI0 = window_angular(0.0, m)[0]
    return 0.5 * (RADIAL_FACTOR * gI0) ** 2


def window_max(KI, KII, T, ell, m=WINDOW_POWER, closed=True):
    """(largest window average, theta0 in radians) of the model's criterion for a tip field
    K_I, K_II, T (the singular terms averaged over the calibrated window, T exactly)."""
    if closed:
        KI = max(KI, 0.0)
    Rw = window_radius_factor(m) * ell
    scale = RADIAL_FACTOR / math.sqrt(2.0 * math.pi * Rw)
    ts = np.linspace(-0.95 * math.pi, 0.95 * math.pi, 381)
    g = np.array([window_angular(t, m) for t in ts])

    def f(t):
        t = np.asarray(t, dtype=float)
        if t.ndim:
            gi = np.interp(t, ts, g[:, 0])
            gii = np.interp(t, ts, g[:, 1])
        else:
            gi, gii = window_angular(float(t), m)
        return scale * (KI * gi + KII * gii) + T * np.sin(t) ** 2
    return _argmax_angle(f, -0.95 * math.pi, 0.95 * math.pi, 381)


def brazilian_window(diameter, two_a, KIc, sigt, betas, m=WINDOW_POWER, corrections=True,
                     closed=True):
    """The model's own prediction (window criterion on the K + T near-tip field) per beta, rows as
    brazilian_gmts."""
    R = 0.5 * diameter
    a = 0.5 * two_a
    ell = (KIc / sigt) ** 2 / math.pi
    unit = math.sqrt(a) / (math.sqrt(math.pi) * R)
    sref = 1.0 / (math.pi * R)
    rows = []
    for beta in [0.0] + list(betas):
        n1, n2 = atkinson_factors(beta, a / R if corrections else 0.0)
        tf = brazilian_t_factor(beta)
        th, smax = window_max(n1 * unit, n2 * unit, tf * sref, ell, m, closed)
        rows.append({"beta": beta, "load": sigt / smax, "kink_deg": abs(math.degrees(th)),
                     "theta0_deg": math.degrees(th), "Rw_factor": window_radius_factor(m)})
    return _relative_to_beta0(rows)


# ---------------------------------------------------------------- measured kink of a run

def _read_final_dump(path):
    import gzip
    with gzip.open(path, "rt") as fh:
        lines = fh.read().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.array([[float(v) for v in ln.split()] for ln in lines[k + 1:] if ln.strip()])
    return {c: data[:, j] for j, c in enumerate(cols)}


def wing_kinks(case_dir):
    """Kink angles [deg] of the wings of a cracked-disc run (sphfrac run --test brazilian with one
    fissure): per crack tip, the failed particles (type 1, tfail >= 0) within a (the half crack
    length) of the tip, the earliest round(a/dx) of them by time of failure (the wing before later
    damage); the kink is the angle between the outward crack direction and the direction from the
    tip to their centroid, positive when the wing turns towards the loading (y) axis.  Returns
    (kink of the tip at the segment's end, kink at its start), nan where no particle failed."""
    import json
    import os
    summ = json.load(open(os.path.join(case_dir, "summary.json")))
    spec = summ["specimen"]
    x1, y1, x2, y2 = spec["segments"][0]
    a = 0.5 * math.hypot(x2 - x1, y2 - y1)
    d = _read_final_dump(os.path.join(case_dir, "dump.brazilian.final.gz"))
    failed = (d["type"] == 1) & (d["d_tfail"] >= 0)
    out = []
    for tx, ty, sx, sy in ((x2, y2, x2 - x1, y2 - y1), (x1, y1, x1 - x2, y1 - y2)):
        t = np.array([sx, sy]) / math.hypot(sx, sy)
        px, py = d["x"] - tx, d["y"] - ty
        idx = np.nonzero(failed & (np.hypot(px, py) <= a))[0]
        if idx.size == 0:
            out.append(float("nan"))
            continue
        idx = idx[np.argsort(d["d_tfail"][idx], kind="stable")][:max(1, int(round(a / spec["dx"])))]
        c = np.array([px[idx].mean(), py[idx].mean()])
        ang = math.degrees(math.atan2(t[0] * c[1] - t[1] * c[0], float(t @ c)))
        towards = math.copysign(1.0, t[0] * t[1]) if t[0] * t[1] != 0 else 1.0
        out.append(ang * towards)
    return tuple(out)


# ---------------------------------------------------------------- mode I: centre crack

def centre_crack_window_strength(KIc, sigt, a, W=None, m=WINDOW_POWER, n_phi=200, n_r=60):
    """Applied stress at which the window average of failure nonlocal/gmts, vertex at the tip of a
    centre crack 2a (Westergaard field, infinite plate, divided by the finite-width factor as in
    toughness.nonlocal_strength), direction along the crack line, reaches sigma_t: the mode-I
    prediction of the mixed-mode criterion, to compare with the non-local one."""
    from .toughness import westergaard_stress, width_factor
    ell = (KIc / sigt) ** 2 / math.pi
    Rw = window_radius_factor(m) * ell
    gp, wp = np.polynomial.legendre.leggauss(n_phi)
    gu, wu = np.polynomial.legendre.leggauss(n_r)
    phi = 0.5 * math.pi * gp
    u = 0.5 * (gu + 1.0)
    P, U = np.meshgrid(phi, u, indexing="ij")
    r = Rw * U ** 2                                   # r = R u^2: r dr = 2 R^2 u^3 du
    w = (0.5 * math.pi * wp)[:, None] * (0.5 * wu)[None, :] * 2.0 * Rw * U * r
    w = w * (1.0 - (r / Rw) ** 2) ** 2 * np.cos(P) ** m
    _, syy, _ = westergaard_stress(a + r * np.cos(P), r * np.sin(P), a, 1.0)
    avg = float(np.sum(w * syy) / np.sum(w))
    return sigt / (avg * width_factor(a, W))
