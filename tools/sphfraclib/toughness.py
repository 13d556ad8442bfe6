"""Strength predictions for a centre crack: LEFM, the Theory of Critical Distances and the
non-local (averaged-stress) criterion of ``pair_style sphfrac``'s toughness mode.

All in SI units (Pa, m, Pa sqrt(m)).  The plate is loaded in uniaxial tension sigma normal to a
straight crack of length 2a (mode I); W is the plate width (finite-width factor
F = sqrt(sec(pi a / W)), Feddersen).

* material length      l = (K_Ic / sigma_t)^2 / pi
* LEFM                 sigma_c = K_Ic / (sqrt(pi a) F)
* TCD point method     sigma_c = sigma_t sqrt(1 - (a / (a + l/2))^2) / F     (Taylor 2007)
* TCD line method      sigma_c = sigma_t sqrt(l / (a + l)) / F
* non-local criterion  fails where the stress averaged over a disc of physical radius R,
  sigma_bar = int w(|x - x_i|) sigma dA / int w dA, reaches sigma_t.  R = c l, with c fixed
  by the crack-tip field: for sigma = K r^(-1/2) f(theta) / sqrt(2 pi) the average at the
  tip is sigma_bar = g K / sqrt(R), so sigma_bar = sigma_t at K = K_Ic gives c = pi g^2.
  For the centre crack the exact (Westergaard) elastic field is averaged numerically
  (quadrature in polar coordinates about the crack tip, which removes the r^(-1/2)
  singularity), and the applied stress at which sigma_bar first reaches sigma_t anywhere on
  the crack line ahead of or behind the tip is the predicted strength (the crack then grows
  unstably in load control: K rises with a).  The finite-width factor divides the
  infinite-plate result, as for LEFM.

``sphfrac predict`` prints these for a list of crack lengths.
"""

import functools
import math

import numpy as np
from .errors import UsageError  # noqa: F401

WEIGHTS = ("bell", "uniform", "cubic", "wendland")
#: s1avg: largest principal stress of the averaged tensor (pair sphfrac's nonlocal model);
#: syy: the averaged stress normal to the crack; s1: the average of the point s1
COMPONENTS = ("s1avg", "syy", "s1")


# ---------------------------------------------------------------- closed forms

def material_length(KIc, sigt):
    """l = (K_Ic/sigma_t)^2 / pi [m]."""
    return (KIc / sigt) ** 2 / math.pi


def width_factor(a, W):
    """Feddersen's finite-width factor sqrt(sec(pi a/W)) of a centre crack 2a in width W
    (1 for W = None or inf)."""
    if W is None or not math.isfinite(W):
        return 1.0
    if not 0.0 < 2.0 * a < W:
        raise ValueError("crack length 2a = %g must be between 0 and the width %g" % (2 * a, W))
    return 1.0 / math.sqrt(math.cos(math.pi * a / W))


def lefm_strength(KIc, a, W=None):
    """Applied stress at which K_I = sigma sqrt(pi a) F reaches K_Ic."""
    return KIc / (math.sqrt(math.pi * a) * width_factor(a, W))


def tcd_point_strength(KIc, sigt, a, W=None):
    """Point method: the Westergaard stress at l/2 ahead of the tip reaches sigma_t."""
    L = material_length(KIc, sigt)
    return sigt * math.sqrt(1.0 - (a / (a + 0.5 * L)) ** 2) / width_factor(a, W)


def tcd_line_strength(KIc, sigt, a, W=None):
    """Line method: the Westergaard stress averaged over 2l ahead of the tip reaches sigma_t."""
    L = material_length(KIc, sigt)
    return sigt * math.sqrt(L / (a + L)) / width_factor(a, W)


def implied_toughness(sigma_peak, a, W=None):
    """K = sigma_peak sqrt(pi a) F: the toughness a measured peak stress implies."""
    return sigma_peak * math.sqrt(math.pi * a) * width_factor(a, W)


# ---------------------------------------------------------------- elastic fields

def westergaard_stress(x, y, a, sigma=1.0):
    """Exact plane stress field (sxx, syy, sxy) of a centre crack [-a, a] on the x-axis of an
    infinite plate under uniaxial tension sigma along y (Westergaard's biaxial solution minus
    the uniform sxx = sigma).  x, y: arrays, origin at the crack centre; points on the crack
    faces take the limit y -> 0+ (|x| < a gives syy = 0)."""
    z = np.asarray(x, dtype=float) + 1j * np.asarray(y, dtype=float)
    sq = np.sqrt(z - a) * np.sqrt(z + a)        # branch cut on the crack, ~ z at infinity
    Z = sigma * z / sq
    dZ = -sigma * a * a / sq ** 3
    yy = np.asarray(y, dtype=float)
    sxx = Z.real - yy * dZ.imag - sigma
    syy = Z.real + yy * dZ.imag
    sxy = -yy * dZ.real
    return sxx, syy, sxy


def k_field_stress(r, theta, K=1.0):
    """Mode-I crack-tip field (sxx, syy, sxy) at polar (r, theta) about the tip."""
    f = K / np.sqrt(2.0 * math.pi * r)
    c, s = np.cos(0.5 * theta), np.sin(0.5 * theta)
    s3, c3 = np.sin(1.5 * theta), np.cos(1.5 * theta)
    return f * c * (1.0 - s * s3), f * c * (1.0 + s * s3), f * c * s * c3


def component(sxx, syy, sxy, which):
    if which in ("s1", "s1avg"):
        return 0.5 * (sxx + syy) + np.sqrt(0.25 * (sxx - syy) ** 2 + sxy ** 2)
    if which == "syy":
        return syy
    raise ValueError("unknown stress component %r (choose from %s)" % (which, ", ".join(COMPONENTS)))


def weight(q, kind):
    """Radial weight w(q), q = distance / R in [0, 1] (unnormalised)."""
    q = np.asarray(q, dtype=float)
    if kind == "bell":          # (1 - q^2)^2, Pijaudier-Cabot & Bazant 1987 (pair sphfrac)
        return np.where(q < 1.0, (1.0 - q * q) ** 2, 0.0)
    if kind == "uniform":
        return np.ones_like(q)
    if kind == "cubic":         # cubic spline with support R (q = 2 s, s = r/h)
        s = 2.0 * q
        return np.where(s < 1.0, 1.0 - 1.5 * s ** 2 + 0.75 * s ** 3,
                        np.where(s < 2.0, 0.25 * (2.0 - s) ** 3, 0.0))
    if kind == "wendland":      # Wendland C2 with support R
        return np.where(q < 1.0, (1.0 - q) ** 4 * (1.0 + 4.0 * q), 0.0)
    raise ValueError("unknown weight %r (choose from %s)" % (kind, ", ".join(WEIGHTS)))


# ---------------------------------------------------------------- non-local average

@functools.lru_cache(maxsize=None)
def _gauss(n):
    x, w = np.polynomial.legendre.leggauss(n)
    x.flags.writeable = False
    w.flags.writeable = False
    return x, w


def _disc_quadrature(R, d, n_theta, n_r):
    """Points (r, theta about the tip) and weights covering the disc of radius R centred at
    (d, 0) relative to the tip (|d| < R): r from 0 to the circle along each ray, r = r_max u^2
    (so r dr ~ u^3 du removes the r^(-1/2) singularity).  theta in (-pi, pi): the rays at
    +-pi run along the crack faces, where the field is discontinuous."""
    if not abs(d) < R:
        raise ValueError("the disc must contain the crack tip (|d| < R)")
    gt, wt = _gauss(n_theta)
    theta = math.pi * gt
    wth = math.pi * wt
    gu, wu = _gauss(n_r)
    u = 0.5 * (gu + 1.0)
    wuu = 0.5 * wu
    rmax = d * np.cos(theta) + np.sqrt(R * R - (d * np.sin(theta)) ** 2)
    T, U = np.meshgrid(theta, u, indexing="ij")
    RM = np.repeat(rmax[:, None], n_r, axis=1)
    r = RM * U ** 2
    w = (wth[:, None] * wuu[None, :]) * (2.0 * RM * U) * r     # dr = 2 rmax u du, dA = r dr dth
    return r, T, w


def _centre_quadrature(R, d, n_theta, n_r):
    """Points (r, theta about the tip) and weights of the disc of radius R centred at (d, 0),
    d >= R (the disc lies ahead of the tip, where the field is smooth): polar about the centre."""
    gt, wt = _gauss(n_theta)
    phi = math.pi * gt
    gu, wu = _gauss(n_r)
    rho = 0.5 * R * (gu + 1.0)
    P, RH = np.meshgrid(phi, rho, indexing="ij")
    w = (math.pi * wt)[:, None] * (0.5 * R * wu)[None, :] * RH
    px = d + RH * np.cos(P)
    py = RH * np.sin(P)
    return np.hypot(px, py), np.arctan2(py, px), w


def nonlocal_average_tip(field, R, d=0.0, kind="bell", which="s1avg", n_theta=240, n_r=40):
    """Average of `which` of field(r, theta) -> (sxx, syy, sxy) (polar about the tip) over the
    disc of radius R centred d ahead of the tip (d < 0: behind it, over the crack faces)."""
    if d >= R:
        r, T, w = _centre_quadrature(R, d, n_theta, n_r)
    else:
        r, T, w = _disc_quadrature(R, d, n_theta, n_r)
    px = r * np.cos(T) - d
    py = r * np.sin(T)
    q = np.minimum(np.hypot(px, py) / R, 1.0)
    ww = weight(q, kind) * w
    sxx, syy, sxy = field(r, T)
    wsum = np.sum(ww)
    if which == "s1avg":
        ax, ay, axy = (float(np.sum(v * ww) / wsum) for v in (sxx, syy, sxy))
        return float(component(ax, ay, axy, "s1"))
    return float(np.sum(component(sxx, syy, sxy, which) * ww) / wsum)


def _maximise(f, lo, hi, n=25):
    """(x, f(x)) of the maximum of f on [lo, hi]: grid, then golden-section refinement."""
    xs = np.linspace(lo, hi, n)
    vs = [f(x) for x in xs]
    k = int(np.argmax(vs))
    a, b = xs[max(k - 1, 0)], xs[min(k + 1, n - 1)]
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(28):
        if fc < fd:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = f(d)
        else:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = f(c)
    x = 0.5 * (a + b)
    v = f(x)
    if v < vs[k]:
        return float(xs[k]), float(vs[k])
    return float(x), float(v)


#: range of disc centres searched for the maximum of the average, in units of R
SEARCH = (-0.95, 2.0)


def tip_factor(kind="bell", which="s1avg", d_over_R=None):
    """g of sigma_bar = g K / sqrt(R) for the K field (R = 1, K = 1): at the disc centre
    d_over_R, or (None) the maximum over the centres on the crack line.  Returns (g, d/R)."""
    f = lambda d: nonlocal_average_tip(k_field_stress, 1.0, d, kind, which)
    if d_over_R is not None:
        return f(d_over_R), float(d_over_R)
    d, g = _maximise(f, *SEARCH)
    return g, d


@functools.lru_cache(maxsize=None)
def radius_factor(kind="bell", which="s1avg", d_over_R=None):
    """c in R = c l such that the largest average of the K field (or the average at d_over_R)
    reaches sigma_t at K = K_Ic: c = pi g^2."""
    return math.pi * tip_factor(kind, which, d_over_R)[0] ** 2


def centre_crack_average(a, R, d=0.0, kind="bell", which="s1avg", sigma=1.0, n_theta=400,
                         n_r=60):
    """Non-local average of the Westergaard field of a centre crack 2a over the disc of radius R
    centred d ahead of the right tip (infinite plate, applied stress sigma)."""
    def field(r, T):
        # Gauss points never lie on theta = +-pi; y = r sin(theta) has the sign of the face,
        # which selects the side of the branch cut
        return westergaard_stress(a + r * np.cos(T), r * np.sin(T), a, sigma)
    return nonlocal_average_tip(field, R, d, kind, which, n_theta, n_r)


def nonlocal_strength(KIc, sigt, a, W=None, kind="bell", which="s1avg", c=None,
                      d_over_R=None):
    """Applied stress at which the averaged stress first reaches sigma_t on the crack line
    (infinite-plate field divided by the finite-width factor).  c: R = c l (default: the
    calibrated radius_factor).  d_over_R None: the criterion is checked at every disc centre
    on the crack line (the largest average fires first; the calibration uses the same rule);
    a number: only at that centre.  Returns a dict with l, c, R, the centre d of the largest
    average, that average per unit applied stress and the strength."""
    if c is None:
        c = radius_factor(kind, which, d_over_R)
    L = material_length(KIc, sigt)
    R = c * L
    f = lambda d: centre_crack_average(a, R, d, kind, which)
    if d_over_R is None:
        # behind the tip the disc may not reach past the crack centre's mirror image
        lo = max(SEARCH[0] * R, -a)
        dbest, vbest = _maximise(f, lo, SEARCH[1] * R)
    else:
        dbest = d_over_R * R
        vbest = f(dbest)
    F = width_factor(a, W)
    return {"l": L, "c": c, "R": R, "d_max": dbest, "avg_max": vbest,
            "strength": sigt / (vbest * F), "F": F}


def predictions(KIc, sigt, a, W=None, kind="bell", which="s1avg", c=None):
    """All predictions for one crack (dict)."""
    nl = nonlocal_strength(KIc, sigt, a, W, kind, which, c)
    out = {"a": a, "two_a": 2 * a, "W": W, "KIc": KIc, "sigt": sigt, "l": nl["l"],
           "F": nl["F"], "lefm": lefm_strength(KIc, a, W),
           "tcd_point": tcd_point_strength(KIc, sigt, a, W),
           "tcd_line": tcd_line_strength(KIc, sigt, a, W),
           "nonlocal": nl["strength"],
           "R": nl["R"], "c": nl["c"], "d_max": nl["d_max"], "a_over_l": a / nl["l"]}
    return out
