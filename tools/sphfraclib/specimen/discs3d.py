"""Three-dimensional rock with random disc fissures (Baecher discrete fracture network).

``sphfrac fissures --dim 3`` (without ``--extrude``) builds a block W x H x T
(x, y, z) on a simple cubic lattice of spacing dx and places circular discs:

* centres uniform (a Poisson process conditioned on the number) over a
  generation domain that may extend ``--gen-margin`` beyond every face,
* diameters from a normal distribution with bounds (as the 2D trace
  lengths), a lognormal with bounds, or a truncated power law
  (density ~ D^-a on [D_min, D_max]),
* orientation as the pole (unit normal) from a Fisher distribution about a
  mean pole with concentration kappa_F, uniform on the sphere, or fixed,
* intensity as a number N, a density P30 (discs per m^3) or an area
  intensity P32 (disc area per m^3 of the generation domain).

Orientation convention (also in doc/tools_fissures.rst).  y is the load
axis and plays the part of the geological vertical: the *dip* delta of a
disc is the angle between its normal and the y axis (0 = the disc lies in
the x-z plane, normal to the load), the *dip direction* alpha is the
azimuth of the normal's x-z projection, measured from +x towards +z::

    n = (sin delta cos alpha, cos delta, sin delta sin alpha)

So a 2D fissure at angle theta from the x-axis is the section z = const of a
disc with dip theta and dip direction 0 (or 180).

Random numbers (LCG of lcg.py, the same sets and seeds as 2D) are drawn per
attempt in the order: centre x, y, z; diameter (resampled into the bounds);
pole (Fisher/uniform: two uniforms; fixed: none).  Everything else (file
formats, numbers with '%.10g') is deterministic, so files are byte-identical
for the same arguments.
"""

import math

import numpy as np

from .. import __version__
from ..errors import GenerationError, UsageError
from .datafile import comment_lines, fmt, intact_problem, write_texts
from .parameters import fissure_parameters, random_settings
from .placement import PlacementBudget

# ------------------------------------------------------------------ presets

#: 3D analogue of the paper's Table 1 in a 0.3 m cube pulled along y (see presets3d_doc())
BASE3D = {"number": 43, "diameter_mean": 0.04, "dip": 45.0}
KAPPA_F = 131.3            # 1 / (5 deg in rad)^2: angular spread as the 2D sigma = 5 deg
DIAM_SIGMA_REL, DIAM_MIN_REL, DIAM_MAX_REL = 0.1, 0.5, 1.5
CUBE = 0.3                 # default specimen edge [m]
NX3D = 30                  # default particles along x (dx = 1 cm)

_TABLE3D = [
    ("intact", "-", "no fissures", {"number": 0}),
    ("A1", "diameter", "disc diameter 0.02 m", {"diameter_mean": 0.02}),
    ("A2", "diameter", "disc diameter 0.04 m", {"diameter_mean": 0.04}),
    ("A3", "diameter", "disc diameter 0.06 m", {"diameter_mean": 0.06}),
    ("A4", "diameter", "disc diameter 0.08 m", {"diameter_mean": 0.08}),
    ("B1", "dip", "disc normal 30 deg from the load axis", {"dip": 30.0}),
    ("B2", "dip", "disc normal 60 deg from the load axis", {"dip": 60.0}),
    ("B3", "dip", "disc normal 75 deg from the load axis", {"dip": 75.0}),
    ("C1", "number", "29 discs (P32 = 1.35 /m)", {"number": 29}),
    ("C2", "number", "43 discs (P32 = 2 /m)", {"number": 43}),
    ("C3", "number", "86 discs (P32 = 4 /m)", {"number": 86}),
]


def _expand3d(ov):
    p = dict(BASE3D)
    p.update(ov)
    d = p["diameter_mean"]
    p.update(diameter_sigma=DIAM_SIGMA_REL * d, diameter_min=DIAM_MIN_REL * d,
             diameter_max=DIAM_MAX_REL * d, dipdir=0.0, kappa_f=KAPPA_F)
    return p


PRESETS3D = {name: _expand3d(ov) for name, _, _, ov in _TABLE3D}
DESCRIPTIONS3D = {name: desc for name, _, desc, _ in _TABLE3D}
NAMES3D = [row[0] for row in _TABLE3D]


#: keys of the generator config recorded in summary.json by 'sphfrac run --dim 3'
SPECIMEN_KEYS = ("preset", "generator", "a", "c", "M", "seed", "dim", "nx", "ny", "nz", "dx",
                 "box_x", "box_y", "box_z", "rho", "fissure_width", "number", "p32",
                 "diameter_dist", "diameter_mean", "diameter_sigma", "diameter_min",
                 "diameter_max", "powerlaw_exponent", "orientation", "pole_dip", "pole_dipdir",
                 "kappa_f", "min_dist", "edge_dist", "gen_margin")
NX3D_MIN, NX3D_MAX = 16, 400


def check_nx3d(nx, usage_error=UsageError):
    if not (NX3D_MIN <= nx <= NX3D_MAX):
        raise usage_error("--nx must be between %d and %d in 3D (the deck needs 6 grip + buffer "
                          "layers per end; %d^3 particles at most), got %d"
                          % (NX3D_MIN, NX3D_MAX, NX3D_MAX, nx))
    return nx


def get_preset(name):
    try:
        return dict(PRESETS3D[name])
    except KeyError:
        raise ValueError("unknown 3D preset %r (choose from %s)"
                         % (name, ", ".join(NAMES3D))) from None


def format_table3d():
    head = ("preset", "N", "D_mu[m]", "D_sigma[m]", "D_min[m]", "D_max[m]", "dip[deg]",
            "dipdir[deg]", "kappa_F", "P32[1/m]", "description")
    rows = [head]
    vol = CUBE ** 3
    for name in NAMES3D:
        p = PRESETS3D[name]
        p32 = p["number"] * math.pi * p["diameter_mean"] ** 2 / 4.0 / vol
        rows.append((name, "%d" % p["number"], "%.4g" % p["diameter_mean"],
                     "%.4g" % p["diameter_sigma"], "%.4g" % p["diameter_min"],
                     "%.4g" % p["diameter_max"], "%.4g" % p["dip"], "%.4g" % p["dipdir"],
                     "%.4g" % p["kappa_f"], "%.3g" % p32, DESCRIPTIONS3D[name]))
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    lines += ["", "3D presets (--dim 3): 0.3 m cube pulled along y, diameters normal with "
              "sigma 0.1 mu in [0.5 mu, 1.5 mu], poles Fisher about (dip, dipdir) with kappa_F "
              "131.3 (5 deg spread), centres uniform over the cube; P32 at the mean diameter"]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ orientation

def pole_vector(dip_deg, dipdir_deg):
    """Unit normal of a disc with the given dip (from +y) and dip direction (from +x to +z)."""
    d, a = math.radians(dip_deg), math.radians(dipdir_deg)
    return np.array([math.sin(d) * math.cos(a), math.cos(d), math.sin(d) * math.sin(a)])


def dip_dipdir(n):
    """(dip, dip direction) in degrees of a normal (sign ignored: dip in [0, 90])."""
    n = np.asarray(n, dtype=float)
    n = n / np.linalg.norm(n)
    if n[1] < 0.0 or (n[1] == 0.0 and (n[2] < 0.0 or (n[2] == 0.0 and n[0] < 0.0))):
        n = -n
    dip = math.degrees(math.acos(min(1.0, max(-1.0, n[1]))))
    dd = math.degrees(math.atan2(n[2], n[0])) % 360.0
    if dip == 0.0:
        dd = 0.0
    return dip, dd


def _frame(m):
    """Two unit vectors perpendicular to the unit vector m (right-handed with m)."""
    m = np.asarray(m, dtype=float)
    a = np.array([1.0, 0.0, 0.0]) if abs(m[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    e1 = np.cross(m, a)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(m, e1)
    return e1, e2


def fisher_cos(u, kappa):
    """cos of the angle from the mean pole for a uniform u in (0, 1): inverse of the Fisher CDF
    F(theta) = (1 - exp(-kappa (1 - cos theta))) / (1 - exp(-2 kappa)), in a form that does not
    overflow for large kappa.  kappa = 0 gives the uniform sphere."""
    if kappa == 0.0:
        return 2.0 * u - 1.0
    w = 1.0 + math.log(u + (1.0 - u) * math.exp(-2.0 * kappa)) / kappa
    return min(1.0, max(-1.0, w))


def sample_pole(rng, mode, mean, kappa, frame=None):
    """One pole from the LCG: mode 'fisher' (about the unit vector mean), 'uniform' or 'fixed'.
    Two uniforms: u1 gives the angle from the mean pole (inverse CDF), u2 the azimuth about it."""
    if mode == "fixed":
        return np.array(mean, dtype=float)
    u1 = rng.uniform()
    u2 = rng.uniform()
    w = fisher_cos(u1, kappa if mode == "fisher" else 0.0)
    s = math.sqrt(max(0.0, 1.0 - w * w))
    phi = 2.0 * math.pi * u2
    e1, e2 = frame if frame is not None else _frame(mean)
    a, b = s * math.cos(phi), s * math.sin(phi)
    v = [w * float(mean[k]) + a * float(e1[k]) + b * float(e2[k]) for k in range(3)]
    ln = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return np.array([v[0] / ln, v[1] / ln, v[2] / ln])


def fisher_mean_resultant(kappa):
    """Expected mean resultant length of the Fisher distribution: coth(kappa) - 1/kappa."""
    if kappa < 1e-6:
        return kappa / 3.0
    return 1.0 / math.tanh(kappa) - 1.0 / kappa


def fisher_cdf(theta, kappa):
    """P(angle from the mean pole <= theta) for the Fisher distribution (theta in radians)."""
    theta = np.asarray(theta, dtype=float)
    if kappa == 0.0:
        return 0.5 * (1.0 - np.cos(theta))
    return -np.expm1(-kappa * (1.0 - np.cos(theta))) / -math.expm1(-2.0 * kappa)


# ------------------------------------------------------------------ diameters

def sample_diameter(rng, cfg, generation_error=GenerationError):
    """Diameter from cfg['diameter_dist']: normal or lognormal resampled into [min, max], or a
    truncated power law (inverse CDF, one uniform)."""
    dist = cfg["diameter_dist"]
    lo, hi = cfg["diameter_min"], cfg["diameter_max"]
    if dist == "powerlaw":
        a = cfg["powerlaw_exponent"]
        u = rng.uniform()
        if abs(a - 1.0) < 1e-12:
            return lo * (hi / lo) ** u
        e = 1.0 - a
        return (lo ** e + u * (hi ** e - lo ** e)) ** (1.0 / e)
    mu, sigma = cfg["diameter_mean"], cfg["diameter_sigma"]
    if dist == "lognormal":
        s2 = math.log(1.0 + (sigma / mu) ** 2)
        m_ln, s_ln = math.log(mu) - 0.5 * s2, math.sqrt(s2)
    for _ in range(cfg["max_tries"]):
        if dist == "normal":
            v = rng.normal(mu, sigma)
        else:
            v = math.exp(rng.normal(m_ln, s_ln))
        if lo <= v <= hi:
            return v
    raise generation_error("disc diameter: no sample of the %s distribution (mean %.6g, sigma "
                           "%.6g) fell in [%.6g, %.6g] within --max-tries %d draws"
                           % (dist, mu, sigma, lo, hi, cfg["max_tries"]))


def mean_disc_area(cfg):
    """E[pi D^2 / 4] of the (bounded) diameter distribution, by quadrature."""
    lo, hi = cfg["diameter_min"], cfg["diameter_max"]
    d = np.linspace(lo, hi, 20001)
    if cfg["diameter_dist"] == "powerlaw":
        pdf = d ** (-cfg["powerlaw_exponent"])
    elif cfg["diameter_dist"] == "normal":
        s = max(cfg["diameter_sigma"], 1e-300)
        pdf = np.exp(-0.5 * ((d - cfg["diameter_mean"]) / s) ** 2)
    else:
        mu, sigma = cfg["diameter_mean"], cfg["diameter_sigma"]
        s2 = math.log(1.0 + (sigma / mu) ** 2)
        m, s = math.log(mu) - 0.5 * s2, max(math.sqrt(s2), 1e-300)
        pdf = np.exp(-0.5 * ((np.log(d) - m) / s) ** 2) / d
    if not np.any(pdf > 0.0):          # sigma -> 0: all mass at the mean
        return math.pi * cfg["diameter_mean"] ** 2 / 4.0
    w = np.trapz(pdf, d)
    return float(np.trapz(pdf * math.pi * d * d / 4.0, d) / w)


# ------------------------------------------------------------------ geometry

def point_disc_distance(px, py, pz, centre, normal, radius):
    """Distance of points (numpy arrays) to the disc (centre, unit normal, radius)."""
    wx, wy, wz = px - centre[0], py - centre[1], pz - centre[2]
    dn = wx * normal[0] + wy * normal[1] + wz * normal[2]
    rho2 = np.maximum(wx * wx + wy * wy + wz * wz - dn * dn, 0.0)
    out = np.sqrt(np.maximum(np.sqrt(rho2) - radius, 0.0) ** 2 + dn * dn)
    return out


def segment_crosses_disc(p, q, centre, normal, radius):
    """Python twin of sphfrac_geometry.h segment_crosses_disc (used by the tests)."""
    d1 = float(np.dot(np.subtract(p, centre), normal))
    d2 = float(np.dot(np.subtract(q, centre), normal))
    if d1 * d2 > 0.0 or (d1 == 0.0 and d2 == 0.0):
        return False
    t = d1 / (d1 - d2)
    x = np.asarray(p, dtype=float) + t * (np.asarray(q, dtype=float) - np.asarray(p, dtype=float))
    return float(np.sum((x - centre) ** 2)) <= radius * radius


def disc_polygon(centre, normal, radius, nvert=256):
    """Vertices (nvert x 3) of a regular polygon inscribed in the disc."""
    e1, e2 = _frame(normal)
    t = 2.0 * math.pi * np.arange(nvert) / nvert
    return (np.asarray(centre)[None, :] + radius * (np.cos(t)[:, None] * e1[None, :]
                                                  + np.sin(t)[:, None] * e2[None, :]))


def _clip_polygon(poly, axis, value, keep_below):
    """Sutherland-Hodgman: keep the part of a planar 3D polygon with x[axis] <= value
    (keep_below) or >= value."""
    if len(poly) == 0:
        return poly
    out = []
    n = len(poly)
    for k in range(n):
        a, b = poly[k], poly[(k + 1) % n]
        fa = (value - a[axis]) if keep_below else (a[axis] - value)
        fb = (value - b[axis]) if keep_below else (b[axis] - value)
        if fa >= 0.0:
            out.append(a)
        if (fa >= 0.0) != (fb >= 0.0):
            t = fa / (fa - fb)
            p = a + t * (b - a)
            p[axis] = value
            out.append(p)
    return np.array(out)


def _polygon_area(poly, normal):
    if len(poly) < 3:
        return 0.0
    c = np.cross(poly, np.roll(poly, -1, axis=0)).sum(axis=0)
    return 0.5 * abs(float(np.dot(c, normal)))


def disc_area_in_box(centre, normal, radius, box, nvert=256):
    """Area of the disc inside box = (xlo, xhi, ylo, yhi, zlo, zhi): a 256-gon clipped at the six
    faces, scaled by circle/polygon area (exact for a disc wholly inside; relative error of a cut
    disc below 1e-4)."""
    centre = np.asarray(centre, dtype=float)
    ext = radius * np.sqrt(np.maximum(1.0 - np.asarray(normal) ** 2, 0.0))
    full = math.pi * radius * radius
    lo = np.array(box[0::2])
    hi = np.array(box[1::2])
    if np.all(centre - ext >= lo) and np.all(centre + ext <= hi):
        return full
    if np.any(centre + ext < lo) or np.any(centre - ext > hi):
        return 0.0
    poly = disc_polygon(centre, normal, radius, nvert)
    pfull = _polygon_area(poly, normal)
    for axis in range(3):
        poly = _clip_polygon(poly, axis, lo[axis], keep_below=False)
        poly = _clip_polygon(poly, axis, hi[axis], keep_below=True)
    return _polygon_area(poly, normal) * full / pfull


def edge_distance(centre, normal, radius, box):
    """Smallest distance of the disc from a face of the box (negative if it sticks out):
    the disc's extent along axis e is r sqrt(1 - n_e^2) about the centre."""
    ext = radius * np.sqrt(np.maximum(1.0 - np.asarray(normal) ** 2, 0.0))
    d = float("inf")
    for e in range(3):
        d = min(d, centre[e] - ext[e] - box[2 * e], box[2 * e + 1] - centre[e] - ext[e])
    return d


def _interval_on_line(c, n, r, p0, u):
    """Parameter interval of the line p0 + s u (u unit, in the disc's plane) inside the disc."""
    w = np.asarray(p0) - c
    b = float(np.dot(w, u))
    cc = float(np.dot(w, w)) - r * r
    disc = b * b - cc
    if disc < 0.0:
        return None
    s = math.sqrt(disc)
    return -b - s, -b + s


def discs_intersect(a, b):
    """Exact test: two discs (centre, normal, radius) share a point."""
    ca, na, ra = a
    cb, nb, rb = b
    u = np.cross(na, nb)
    nu = np.linalg.norm(u)
    if nu < 1e-12:          # parallel planes: only coplanar discs can meet
        if abs(float(np.dot(np.subtract(cb, ca), na))) > 1e-12 * max(ra, rb):
            return False
        return float(np.linalg.norm(np.subtract(cb, ca))) <= ra + rb
    u = u / nu
    # a point on both planes: solve n_a.p = n_a.c_a, n_b.p = n_b.c_b, u.p = u.c_a
    A = np.array([na, nb, u])
    rhs = np.array([np.dot(na, ca), np.dot(nb, cb), np.dot(u, ca)])
    p0 = np.linalg.solve(A, rhs)
    ia = _interval_on_line(np.asarray(ca), na, ra, p0, u)
    ib = _interval_on_line(np.asarray(cb), nb, rb, p0, u)
    if ia is None or ib is None:
        return False
    return ia[0] <= ib[1] and ib[0] <= ia[1]


def _rim_to_disc(a, b, nsample=360):
    """Minimum distance from the rim of disc a to disc b: sampled, then refined by golden-section
    search around the best sample."""
    ca, na, ra = a
    cb, nb, rb = b
    e1, e2 = _frame(na)

    def rim(t):
        t = np.atleast_1d(t)
        return (np.asarray(ca)[None, :] + ra * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2))

    def f(t):
        p = rim(t)
        return point_disc_distance(p[:, 0], p[:, 1], p[:, 2], cb, nb, rb)

    t = 2.0 * math.pi * np.arange(nsample) / nsample
    vals = f(t)
    k = int(np.argmin(vals))
    lo, hi = t[k] - 2.0 * math.pi / nsample, t[k] + 2.0 * math.pi / nsample
    g = (math.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = float(f(x1)[0]), float(f(x2)[0])
    for _ in range(40):
        if f1 < f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = float(f(x1)[0])
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = float(f(x2)[0])
    return min(float(vals[k]), f1, f2)


def disc_distance(a, b):
    """Minimum distance between two discs (0 if they intersect).  Without an intersection the
    minimum is attained on the rim of one of them (interior-interior minima need parallel
    discs, where a rim point attains it too)."""
    if discs_intersect(a, b):
        return 0.0
    return min(_rim_to_disc(a, b), _rim_to_disc(b, a))


def closer_than(a, b, dist):
    """disc_distance(a, b) < dist, skipping the exact distance where the bounding spheres are
    far enough apart."""
    if float(np.linalg.norm(np.subtract(a[0], b[0]))) - a[2] - b[2] >= dist:
        return False
    return disc_distance(a, b) < dist


# ------------------------------------------------------------------ generation

#: default --max-total-tries of the disc generator, which counts the redraws of discs refused by
#: --min-dist/--edge-dist (not the discs placed: --p32 may need up to 1e6): a redraw tests the
#: new disc against every kept one (disc distances), far dearer than a 2D segment test
MAX_TOTAL_TRIES_3D = 5000

class Disc:
    __slots__ = ("centre", "normal", "radius", "dip", "dipdir", "area_in")

    def __init__(self, centre, normal, radius, area_in):
        self.centre = np.asarray(centre, dtype=float)
        nn = np.asarray(normal, dtype=float)
        dip, dd = dip_dipdir(nn)
        self.normal = _canonical(nn)
        self.radius = radius
        self.dip, self.dipdir = dip, dd
        self.area_in = area_in       # area inside the specimen

    def tuple(self):
        return (self.centre, self.normal, self.radius)


def _canonical(n):
    n = np.asarray(n, dtype=float)
    n = n / np.linalg.norm(n)
    if n[1] < 0.0 or (n[1] == 0.0 and (n[2] < 0.0 or (n[2] == 0.0 and n[0] < 0.0))):
        n = -n
    return n


def generate(cfg, rng, generation_error=GenerationError):
    """Draw the discs.  Returns (kept discs, number dropped outside the specimen, total area of
    all drawn discs in the generation domain).

    Intensity: cfg['number'] discs, or (cfg['p32'] set) discs are drawn until their total area
    reaches p32 * V_gen (the last disc is kept if that brings the total closer to the target).
    Discs that do not reach into the specimen are dropped (they count towards the intensity of
    the generation domain).  A disc that violates --edge-dist or --min-dist is redrawn, at most
    --max-tries times."""
    gx0, gx1, gy0, gy1, gz0, gz1 = cfg["gen_domain"]
    box = cfg["box"]
    mean = pole_vector(cfg["pole_dip"], cfg["pole_dipdir"])
    frame = _frame(mean)
    kept = []
    ndropped = 0
    total_area = 0.0
    target = cfg["p32"] * cfg["gen_volume"] if cfg["p32"] is not None else None
    budget = PlacementBudget(cfg["number"], cfg.get("max_total_tries", MAX_TOTAL_TRIES_3D),
                             cfg.get("progress"), cfg.get("progress_every_s", 2.0), what="disc",
                             unit="redraws (discs refused by --min-dist/--edge-dist)",
                             short_unit="redraws")
    centres, radii = np.zeros((0, 3)), np.zeros(0)      # of the kept discs (grown in blocks)
    k = 0
    while True:
        if target is None:
            if k >= cfg["number"]:
                break
        elif total_area >= target:
            break
        for _attempt in range(cfg["max_tries"]):
            if target is not None:
                budget.target = "P32 %.4g of %.4g 1/m reached" % (total_area / cfg["gen_volume"],
                                                                 cfg["p32"])
            budget.attempt(k, len(kept), count=_attempt > 0)   # the bound counts redraws
            c = np.array([rng.uniform_range(gx0, gx1), rng.uniform_range(gy0, gy1),
                          rng.uniform_range(gz0, gz1)])
            d = sample_diameter(rng, cfg, generation_error)
            n = sample_pole(rng, cfg["orientation"], mean, cfg["kappa_f"], frame)
            r = 0.5 * d
            area_in = disc_area_in_box(c, n, r, box)
            if cfg["edge_dist"] > 0.0 and area_in > 0.0 and \
                    edge_distance(c, n, r, box) < cfg["edge_dist"]:
                continue
            if cfg["min_dist"] > 0.0 and area_in > 0.0 and kept:
                # bounding spheres first, for all kept discs at once (the same test as
                # closer_than's first line); the exact distance only for those that pass it
                # (with a margin for round-off: closer_than decides those near the limit)
                gap = np.linalg.norm(centres[:len(kept)] - c, axis=1) - radii[:len(kept)] - r
                near = np.nonzero(gap < cfg["min_dist"] * (1.0 + 1e-9) + 1e-12 * r)[0]
                if any(closer_than((c, n, r), kept[i].tuple(), cfg["min_dist"]) for i in near):
                    continue
            break
        else:
            raise generation_error(
                "could not place disc %d with --min-dist %.6g and --edge-dist %.6g within "
                "--max-tries %d attempts (too many or too large discs for the specimen?)"
                % (k + 1, cfg["min_dist"], cfg["edge_dist"], cfg["max_tries"]))
        a = math.pi * r * r
        if target is not None and total_area + a - target > target - total_area:
            break               # this disc would overshoot more than stopping undershoots
        total_area += a
        k += 1
        if area_in > 0.0:
            if len(kept) == len(radii):
                centres = np.vstack([centres, np.zeros((len(radii) + 16, 3))])
                radii = np.concatenate([radii, np.zeros(len(radii) + 16)])
            centres[len(kept)] = c
            radii[len(kept)] = r
            kept.append(Disc(c, n, r, area_in))
        else:
            ndropped += 1
        if k > 10000000:
            raise generation_error("more than 10^7 discs: P32 too large for the domain")
    return kept, ndropped, total_area


def flag_disc_particles(px, py, pz, discs, width, dx, dims):
    """Boolean mask over the lattice (x fastest): particle within `width` of a disc.  Only the
    lattice block around each disc's bounding box is tested."""
    nx, ny, nz = dims
    mask = np.zeros(nx * ny * nz, dtype=bool)
    m3 = mask.reshape(nz, ny, nx)
    X = px.reshape(nz, ny, nx)
    Y = py.reshape(nz, ny, nx)
    Z = pz.reshape(nz, ny, nx)
    for f in discs:
        ext = f.radius * np.sqrt(np.maximum(1.0 - f.normal ** 2, 0.0)) + width
        lo = np.floor((f.centre - ext) / dx - 0.5).astype(int)
        hi = np.ceil((f.centre + ext) / dx - 0.5).astype(int)
        i0, j0, k0 = max(lo[0], 0), max(lo[1], 0), max(lo[2], 0)
        i1, j1, k1 = min(hi[0], nx - 1), min(hi[1], ny - 1), min(hi[2], nz - 1)
        if i0 > i1 or j0 > j1 or k0 > k1:
            continue
        sl = (slice(k0, k1 + 1), slice(j0, j1 + 1), slice(i0, i1 + 1))
        dist = point_disc_distance(X[sl], Y[sl], Z[sl], f.centre, f.normal, f.radius)
        m3[sl] |= dist <= width
    return mask


# ------------------------------------------------------------------ command line

#: options that only the disc generator uses (rejected in 2D and with --extrude)
OPTS3D = ("thickness", "diameter_dist", "diameter_mean", "diameter_sigma", "diameter_min",
          "diameter_max", "powerlaw_exponent", "orientation", "pole_dip", "pole_dipdir",
          "kappa_f", "p32")
#: 2D options without meaning for discs, with the 3D option to use instead
OPTS2D_ONLY = {"length_mean": "--diameter-mean", "length_sigma": "--diameter-sigma",
               "length_min": "--diameter-min", "length_max": "--diameter-max",
               "angle_mean": "--pole-dip", "angle_sigma": "--kappa-f",
               "center_sigma": None}


def _check(cond, message):
    if not cond:
        raise UsageError(message)


def _given(args, name):
    return getattr(args, name, None) is not None


def reject_3d_only(args):
    """2D and --extrude: the disc options are errors."""
    check = _check
    for name in OPTS3D:
        check(not _given(args, name),
              "--%s applies to 3D disc fissures only (--dim 3 without --extrude)"
              % name.replace("_", "-"))


def resolve(args, cfg):
    """Validate the --dim 3 disc arguments (a UsageError for the first bad one); cfg holds the
    random-number settings already (specimen.parameters.random_settings)."""
    check = _check
    for name in OPTS3D + ("width", "height", "dx", "rho", "fissure_width", "density",
                          "gen_margin", "min_dist", "edge_dist"):
        v = getattr(args, name, None)
        check(v is None or isinstance(v, str) or math.isfinite(v),
              "--%s must be a finite number" % name.replace("_", "-"))
    for name, instead in OPTS2D_ONLY.items():
        check(not _given(args, name), "--%s is a 2D option; for discs use %s"
              % (name.replace("_", "-"), instead or "uniform centres (no sigma)"))
    check(args.center_dist == "uniform", "--center-dist normal is 2D only: disc centres are "
          "uniform (Poisson) over the generation domain")
    check(args.angle_dist == "normal", "--angle-dist is 2D only: use --orientation for discs")
    check(not args.paper_eq11, "--paper-eq11 reproduces the 2D paper only; discs use Box-Muller")

    if args.preset is not None:
        try:
            pre = get_preset(args.preset)
        except ValueError as e:
            raise UsageError(str(e)) from None
        cfg["preset"] = args.preset
    else:
        pre = get_preset("C2")
        cfg["preset"] = "none"

    # block and lattice
    W = CUBE if args.width is None else args.width
    H = CUBE if args.height is None else args.height
    check(W > 0.0, "--width must be > 0, got %s" % fmt(W))
    check(H > 0.0, "--height must be > 0, got %s" % fmt(H))
    check(not (_given(args, "thickness") and _given(args, "nz")),
          "give either --thickness or --nz, not both")
    check(args.nx is None or args.dx is None, "give either --nx or --dx, not both")
    if args.dx is not None:
        dx = args.dx
        check(dx > 0.0, "--dx must be > 0, got %s" % fmt(dx))
        nx = int(math.floor(W / dx + 0.5))
    else:
        nx = NX3D if args.nx is None else args.nx
        check(nx >= 1, "--nx must be >= 1, got %d" % nx)
        dx = W / nx
    if _given(args, "nz"):
        check(args.nz >= 1, "--nz must be >= 1, got %d" % args.nz)
        nz = args.nz
        T = nz * dx
    else:
        T = CUBE if args.thickness is None else args.thickness
        check(T > 0.0, "--thickness must be > 0, got %s" % fmt(T))
        nz = int(math.floor(T / dx + 0.5))
    ny = int(math.floor(H / dx + 0.5))
    check(nx >= 1 and ny >= 1 and nz >= 1 and dx <= min(W, H, T),
          "lattice spacing dx = %s is larger than the block (%s x %s x %s)"
          % (fmt(dx), fmt(W), fmt(H), fmt(T)))
    check(args.rho > 0.0, "--rho must be > 0, got %s" % fmt(args.rho))
    check(nx * ny * nz <= 50000000, "%d x %d x %d = %d particles: more than 5e7 is not supported"
          % (nx, ny, nz, nx * ny * nz))
    bx, by, bz = nx * dx, ny * dx, nz * dx
    warnings = []
    if abs(bx - W) > 1e-9 * W or abs(by - H) > 1e-9 * H or abs(bz - T) > 1e-9 * T:
        warnings.append("block %s x %s x %s is not a multiple of dx = %s; using %s x %s x %s"
                        % (fmt(W), fmt(H), fmt(T), fmt(dx), fmt(bx), fmt(by), fmt(bz)))
    fw = 0.5 * dx if args.fissure_width is None else args.fissure_width
    check(fw >= 0.0, "--fissure-width must be >= 0, got %s" % fmt(fw))
    cfg.update(discs3d=True, dim=3, width=W, height=H, thickness=T, nx=nx, ny=ny, nz=nz, dx=dx,
               rho=args.rho, box_x=bx, box_y=by, box_z=bz, box=(0.0, bx, 0.0, by, 0.0, bz),
               fissure_width=fw, mass=args.rho * dx ** 3)

    # generation domain and intensity
    check(args.gen_margin >= 0.0, "--gen-margin must be >= 0, got %s" % fmt(args.gen_margin))
    gm = args.gen_margin
    cfg["gen_margin"] = gm
    cfg["gen_domain"] = (-gm, bx + gm, -gm, by + gm, -gm, bz + gm)
    cfg["gen_volume"] = (bx + 2 * gm) * (by + 2 * gm) * (bz + 2 * gm)
    nint = sum(_given(args, k) for k in ("number", "density", "p32"))
    check(nint <= 1, "give one of --number, --density, --p32")
    cfg["density"] = args.density
    cfg["p32"] = None
    if _given(args, "density"):
        check(args.density >= 0.0, "--density must be >= 0, got %s" % fmt(args.density))
        cfg["number"] = int(math.floor(args.density * cfg["gen_volume"] + 0.5))
    elif _given(args, "p32"):
        check(args.p32 >= 0.0, "--p32 must be >= 0, got %s" % fmt(args.p32))
        cfg["p32"] = args.p32
        cfg["number"] = None
    else:
        cfg["number"] = pre["number"] if args.number is None else args.number
        check(cfg["number"] >= 0, "--number must be >= 0, got %d" % cfg["number"])

    # diameters
    dist = args.diameter_dist or "normal"
    cfg["diameter_dist"] = dist
    if _given(args, "diameter_mean"):
        dp = {"diameter_mean": args.diameter_mean, "diameter_sigma": DIAM_SIGMA_REL * args.diameter_mean,
              "diameter_min": DIAM_MIN_REL * args.diameter_mean,
              "diameter_max": DIAM_MAX_REL * args.diameter_mean}
    else:
        dp = {k: pre[k] for k in ("diameter_mean", "diameter_sigma", "diameter_min", "diameter_max")}
    for k in ("diameter_sigma", "diameter_min", "diameter_max"):
        if _given(args, k):
            dp[k] = getattr(args, k)
    if dist == "powerlaw":
        check(not _given(args, "diameter_mean") and not _given(args, "diameter_sigma"),
              "--diameter-dist powerlaw takes --diameter-min, --diameter-max and "
              "--powerlaw-exponent (no mean or sigma)")
        a = 3.0 if args.powerlaw_exponent is None else args.powerlaw_exponent
        check(a > 0.0, "--powerlaw-exponent must be > 0, got %s" % fmt(a))
        cfg["powerlaw_exponent"] = a
    else:
        check(not _given(args, "powerlaw_exponent"),
              "--powerlaw-exponent needs --diameter-dist powerlaw")
        check(dp["diameter_mean"] > 0.0, "--diameter-mean must be > 0, got %s"
              % fmt(dp["diameter_mean"]))
        check(dp["diameter_sigma"] >= 0.0, "--diameter-sigma must be >= 0, got %s"
              % fmt(dp["diameter_sigma"]))
        cfg["powerlaw_exponent"] = None
    check(dp["diameter_min"] > 0.0, "--diameter-min must be > 0, got %s" % fmt(dp["diameter_min"]))
    check(dp["diameter_min"] < dp["diameter_max"], "--diameter-min (%s) must be smaller than "
          "--diameter-max (%s)" % (fmt(dp["diameter_min"]), fmt(dp["diameter_max"])))
    if dist != "powerlaw":
        check(dp["diameter_min"] <= dp["diameter_mean"] <= dp["diameter_max"] or
              dp["diameter_sigma"] > 0.0,
              "--diameter-mean %s outside [--diameter-min, --diameter-max] with sigma 0"
              % fmt(dp["diameter_mean"]))
    cfg.update(dp)
    if cfg["p32"] is not None and cfg["p32"] > 0.0:
        ea = mean_disc_area(cfg)
        check(cfg["p32"] * cfg["gen_volume"] / ea <= 1e6,
              "--p32 %s needs about %.3g discs in the generation domain (more than 1e6)"
              % (fmt(cfg["p32"]), cfg["p32"] * cfg["gen_volume"] / ea))

    # orientation
    cfg["orientation"] = args.orientation or "fisher"
    cfg["pole_dip"] = pre["dip"] if args.pole_dip is None else args.pole_dip
    cfg["pole_dipdir"] = pre["dipdir"] if args.pole_dipdir is None else args.pole_dipdir
    check(0.0 <= cfg["pole_dip"] <= 180.0, "--pole-dip must be in [0, 180] deg, got %s"
          % fmt(cfg["pole_dip"]))
    if cfg["orientation"] == "fisher":
        cfg["kappa_f"] = pre["kappa_f"] if args.kappa_f is None else args.kappa_f
        check(cfg["kappa_f"] > 0.0, "--kappa-f must be > 0 (use --orientation uniform for "
              "kappa 0), got %s" % fmt(cfg["kappa_f"]))
    else:
        check(args.kappa_f is None, "--kappa-f needs --orientation fisher")
        cfg["kappa_f"] = 0.0
        if cfg["orientation"] == "uniform":
            check(args.pole_dip is None and args.pole_dipdir is None,
                  "--pole-dip/--pole-dipdir have no meaning with --orientation uniform")

    check(args.min_dist >= 0.0, "--min-dist must be >= 0, got %s" % fmt(args.min_dist))
    check(args.edge_dist >= 0.0, "--edge-dist must be >= 0, got %s" % fmt(args.edge_dist))
    check(args.max_tries >= 1, "--max-tries must be >= 1, got %d" % args.max_tries)
    mtt = getattr(args, "max_total_tries", None)
    mtt = MAX_TOTAL_TRIES_3D if mtt is None else mtt
    check(mtt >= 1, "--max-total-tries must be >= 1, got %d" % mtt)
    cfg.update(min_dist=args.min_dist, edge_dist=args.edge_dist, max_tries=args.max_tries,
               max_total_tries=mtt)
    cfg["warnings"] = warnings
    return cfg


def header_tokens(cfg):
    t = ["preset=%s" % cfg["preset"], "generator=%s" % cfg["generator"], "a=%d" % cfg["a"],
         "c=%d" % cfg["c"], "M=%d" % cfg["M"], "seed=%d" % cfg["seed"], "normal=box-muller",
         "dim=3", "fissure_shape=disc", "nx=%d" % cfg["nx"], "ny=%d" % cfg["ny"],
         "nz=%d" % cfg["nz"], "dx=%s" % fmt(cfg["dx"]), "width=%s" % fmt(cfg["box_x"]),
         "height=%s" % fmt(cfg["box_y"]), "thickness=%s" % fmt(cfg["box_z"]),
         "rho=%s" % fmt(cfg["rho"]), "mass=%s" % fmt(cfg["mass"]),
         "fissure_width=%s" % fmt(cfg["fissure_width"])]
    if cfg["p32"] is not None:
        t.append("p32=%s" % fmt(cfg["p32"]))
    else:
        t.append("number=%d" % cfg["number"])
        t.append("density=%s" % ("none" if cfg["density"] is None else fmt(cfg["density"])))
    t += ["gen_margin=%s" % fmt(cfg["gen_margin"]), "gen_volume=%s" % fmt(cfg["gen_volume"]),
          "center_dist=uniform", "diameter_dist=%s" % cfg["diameter_dist"]]
    if cfg["diameter_dist"] == "powerlaw":
        t.append("powerlaw_exponent=%s" % fmt(cfg["powerlaw_exponent"]))
    else:
        t += ["diameter_mean=%s" % fmt(cfg["diameter_mean"]),
              "diameter_sigma=%s" % fmt(cfg["diameter_sigma"])]
    t += ["diameter_min=%s" % fmt(cfg["diameter_min"]),
          "diameter_max=%s" % fmt(cfg["diameter_max"]), "orientation=%s" % cfg["orientation"]]
    if cfg["orientation"] != "uniform":
        t += ["pole_dip=%s" % fmt(cfg["pole_dip"]), "pole_dipdir=%s" % fmt(cfg["pole_dipdir"])]
    if cfg["orientation"] == "fisher":
        t.append("kappa_f=%s" % fmt(cfg["kappa_f"]))
    t += ["min_dist=%s" % fmt(cfg["min_dist"]), "edge_dist=%s" % fmt(cfg["edge_dist"]),
          "max_tries=%d" % cfg["max_tries"]]
    return t


def build(cfg, rng, given=None, generation_error=GenerationError):
    """Generate the block in memory.  Returns (result dict, {suffix: text}).  given: a list of
    Disc to use instead of random ones (then rng is not used)."""
    if given is None:
        kept, ndropped, total_area = generate(cfg, rng, generation_error)
    else:
        kept, ndropped = list(given), 0
        total_area = sum(math.pi * f.radius ** 2 for f in kept)
    nx, ny, nz, dx = cfg["nx"], cfg["ny"], cfg["nz"], cfg["dx"]
    xs = (np.arange(nx) + 0.5) * dx
    ys = (np.arange(ny) + 0.5) * dx
    zs = (np.arange(nz) + 0.5) * dx
    Z, Y, X = np.meshgrid(zs, ys, xs, indexing="ij")
    px, py, pz = X.ravel(), Y.ravel(), Z.ravel()
    mask = flag_disc_particles(px, py, pz, kept, cfg["fissure_width"], dx, (nx, ny, nz))
    natoms = px.size
    vol = cfg["box_x"] * cfg["box_y"] * cfg["box_z"]
    p32_spec = sum(f.area_in for f in kept) / vol
    p32_gen = total_area / cfg["gen_volume"]
    result = {"natoms": natoms, "nfissure_particles": int(mask.sum()), "nfissures": len(kept),
              "dropped": ndropped, "fissures": kept, "mask": mask, "p32_specimen": p32_spec,
              "p32_generation": p32_gen, "lattice": (px, py, pz)}
    err, warn = intact_problem(natoms, result["nfissure_particles"], cfg["fissure_width"])
    if err:
        raise generation_error(err)
    result["warnings"] = [warn] if warn else []
    head = comment_lines(header_tokens(cfg))
    head.append("# natoms=%d nfissure_particles=%d nfissures=%d dropped=%d p32_specimen=%s "
                "p32_generation=%s" % (natoms, result["nfissure_particles"], len(kept), ndropped,
                                       fmt(p32_spec), fmt(p32_gen)))

    out = ["LAMMPS data file: USER-SPHFRAC 3D specimen with disc fissures (sphfrac fissures %s)"
           % __version__]
    out += head
    out += ["", "%d atoms" % natoms, "2 atom types", "",
            "%s %s xlo xhi" % (fmt(0.0), fmt(cfg["box_x"])),
            "%s %s ylo yhi" % (fmt(0.0), fmt(cfg["box_y"])),
            "%s %s zlo zhi" % (fmt(0.0), fmt(cfg["box_z"]))]
    m = fmt(cfg["mass"])
    out += ["", "Masses", "", "1 " + m, "2 " + m, "", "Atoms # atomic", ""]
    fx = [fmt(v) for v in xs]
    fy = [fmt(v) for v in ys]
    fz = [fmt(v) for v in zs]
    tl = np.where(mask, 2, 1).tolist()
    idx = 0
    for k in range(nz):
        zk = fz[k]
        for j in range(ny):
            tail = " %s %s" % (fy[j], zk)
            for i in range(nx):
                out.append("%d %d %s%s" % (idx + 1, tl[idx], fx[i], tail))
                idx += 1
    out += ["", "Kappa", ""]
    out += ["%d %d" % (n + 1, 1 if t == 1 else 0) for n, t in enumerate(tl)]
    texts = {"": "\n".join(out) + "\n"}

    lines = ["# sphfrac fissures %s: 3D disc fissures (dim=3), one per line: "
             "xc yc zc nx ny nz radius [m] (centre, unit normal, radius; whole discs, also where "
             "they reach out of the block)" % __version__] + head
    for f in kept:
        lines.append(" ".join(fmt(v) for v in (tuple(f.centre) + tuple(f.normal) + (f.radius,))))
    texts[".fissures"] = "\n".join(lines) + "\n"

    csv = ["id,xc,yc,zc,diameter,radius,dip_deg,dipdir_deg,nx,ny,nz,area_in_specimen"]
    for n, f in enumerate(kept):
        csv.append(",".join(["%d" % (n + 1)] + [fmt(v) for v in (
            tuple(f.centre) + (2.0 * f.radius, f.radius, f.dip, f.dipdir) + tuple(f.normal)
            + (f.area_in,))]))
    texts[".csv"] = "\n".join(csv) + "\n"
    return result, texts


def write_png(path, cfg, result):
    """Preview: the pre-failed particles in a 3D view and in the three mid-plane projections."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    px, py, pz = result["lattice"]
    m = result["mask"]
    fig = plt.figure(figsize=(10, 3.4))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    ax.scatter(px[m], pz[m], py[m], s=1, c="tab:red", depthshade=False)
    ax.set_xlim(0, cfg["box_x"])
    ax.set_ylim(0, cfg["box_z"])
    ax.set_zlim(0, cfg["box_y"])
    ax.set_xlabel("x [m]", fontsize=7)
    ax.set_ylabel("z [m]", fontsize=7)
    ax.set_zlabel("y (load) [m]", fontsize=7)
    ax.tick_params(labelsize=6)
    for k, (a, b, la, lb, wa, wb) in enumerate(((px, py, "x", "y", cfg["box_x"], cfg["box_y"]),
                                                (pz, py, "z", "y", cfg["box_z"], cfg["box_y"]))):
        axp = fig.add_subplot(1, 3, 2 + k)
        axp.scatter(a[m], b[m], s=1, c="tab:red", alpha=0.3, edgecolors="none")
        axp.set_xlim(0, wa)
        axp.set_ylim(0, wb)
        axp.set_aspect("equal")
        axp.set_xlabel(la + " [m]", fontsize=7)
        axp.set_ylabel(lb + " [m]", fontsize=7)
        axp.tick_params(labelsize=6)
        axp.set_title("projection on the %s-%s plane" % (la, lb), fontsize=8)
    fig.suptitle("preset %s, seed %d: %d discs, %d fissure particles (type 2), P32 in block %.3g /m"
                 % (cfg["preset"], cfg["seed"], result["nfissures"],
                    result["nfissure_particles"], result["p32_specimen"]), fontsize=9)
    fig.savefig(path, format="png", dpi=110)
    plt.close(fig)


def specimen_with_discs(path, discs, width=CUBE, height=CUBE, thickness=CUBE, nx=NX3D,
                        rho=2600.0, fissure_width=None):
    """Write a block (data file, .fissures, .csv) with the given discs instead of random ones:
    discs = [(centre, normal, radius), ...] (e.g. one penny crack for a validation).  The files
    have the format of 'sphfrac fissures --dim 3' (header preset=none number=<len(discs)>)."""
    args = fissure_parameters(dim=3, width=float(width), height=float(height),
                              thickness=float(thickness), nx=int(nx), rho=float(rho),
                              number=len(discs), output=path,
                              fissure_width=None if fissure_width is None else float(fissure_width))
    cfg = resolve(args, random_settings(args))
    kept = [Disc(c, n, r, disc_area_in_box(c, _canonical(n), r, cfg["box"])) for c, n, r in discs]
    result, texts = build(cfg, None, given=kept)
    write_texts(path, texts)
    return cfg, result
