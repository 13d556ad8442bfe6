"""Specimens of the standard rock tests on the square particle lattice (numpy only).

* :func:`disc` -- Brazilian disc of diameter D, optionally with two flats (loading angle 2 alpha)
* :func:`rectangle` -- prism W x H (uniaxial compression), with fissure segments
* :func:`semidisc` -- semi-circular bend (SCB) specimen of radius R with a straight notch
* :func:`write_specimen` -- LAMMPS data file (+ .fissures segment file) as read by the decks

Lattice: spacing dx = (width or diameter) / nx, particles at the cell centres of a grid
aligned with the specimen's bounding box; a particle belongs to the specimen when its centre
lies inside the outline.  Particles within ``fissure_width`` of a fissure segment start failed
(type 2, Kappa 0), and the segments go to FILE.fissures so that pair sphfrac cuts the pairs that
cross them (the same convention as ``sphfrac fissures``).  The box has a margin around the
specimen so that the specimen can bulge and fragments move without leaving it.
"""

import math

import numpy as np

from ..errors import SpecimenError  # noqa: F401
from .datafile import fmt, intact_problem
from .fissures2d import clip_segment, flag_fissure_particles, point_segment_distance

#: box margin around the specimen, as a fraction of its largest dimension
BOX_MARGIN = 0.25


def _check(cond, msg):
    if not cond:
        raise SpecimenError(msg)


def _grid(x0, x1, y0, y1, dx):
    """Cell centres of the grid of spacing dx covering [x0, x1] x [y0, y1] from (x0, y0)."""
    nx = int(math.floor((x1 - x0) / dx + 0.5))
    ny = int(math.floor((y1 - y0) / dx + 0.5))
    xs = x0 + (np.arange(nx) + 0.5) * dx
    ys = y0 + (np.arange(ny) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys, indexing="xy")
    return X.ravel(), Y.ravel()


#: lattice angles of the disc: a square lattice repeats itself every 90 degrees
LATTICE_ANGLE_RANGE = (0.0, 90.0)


def rotated_grid(R, dx, angle_deg):
    """Cell centres of the square lattice of spacing dx covering the disc of radius R about the
    origin, rotated by angle_deg about the origin.  angle 0 gives the lattice of _grid(-R, R, -R, R,
    dx) (the same phase: a lattice point of the unrotated grid rotates about the disc centre)."""
    n = int(math.floor(2 * R / dx + 0.5))
    # indices reaching beyond the disc's circumscribed square in the rotated frame
    extra = int(math.ceil(0.5 * n * (math.sqrt(2.0) - 1.0))) + 2
    us = -R + (np.arange(-extra, n + extra) + 0.5) * dx
    U, V = np.meshgrid(us, us, indexing="xy")
    U, V = U.ravel(), V.ravel()
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return c * U - s * V, s * U + c * V


def disc(diameter, nx, flat_angle=0.0, lattice_angle=0.0):
    """Brazilian disc centred at the origin.  flat_angle: loading angle 2*alpha in degrees of two
    flats at y = +-R cos(alpha) (0 = round disc).  lattice_angle: the particle lattice rotated by
    this angle [deg, 0 <= angle < 90] about the disc centre against the loading axis (the outline,
    the flats and any fissure stay where they are).  Returns (x, y, info)."""
    _check(diameter > 0, "disc diameter must be > 0, got %s" % fmt(diameter))
    _check(nx >= 8, "nx must be >= 8 across the disc, got %d" % nx)
    _check(0.0 <= flat_angle < 60.0, "flat loading angle 2 alpha must lie in [0, 60) degrees, got %s"
           % fmt(flat_angle))
    lo, hi = LATTICE_ANGLE_RANGE
    _check(math.isfinite(lattice_angle) and lo <= lattice_angle < hi,
           "lattice angle must lie in [0, 90) degrees (a square lattice repeats every 90 degrees), "
           "got %s" % fmt(lattice_angle))
    R = 0.5 * diameter
    dx = diameter / nx
    if lattice_angle == 0.0:
        x, y = _grid(-R, R, -R, R, dx)
    else:
        x, y = rotated_grid(R, dx, lattice_angle)
    keep = x * x + y * y <= R * R
    alpha = math.radians(0.5 * flat_angle)
    yflat = R * math.cos(alpha)
    if flat_angle > 0:
        keep &= np.abs(y) <= yflat
    x, y = x[keep], y[keep]
    info = {"shape": "disc", "diameter": diameter, "radius": R, "dx": dx, "nx": nx,
            "flat_angle_deg": flat_angle, "contact_width": 2 * R * math.sin(alpha),
            "y_top": float(y.max()), "y_bottom": float(y.min()), "thickness": 1.0}
    if lattice_angle != 0.0:
        info["lattice_angle_deg"] = lattice_angle
    return x, y, info


def rectangle(width, height, nx):
    """Prism [0, W] x [0, H].  Returns (x, y, info)."""
    _check(width > 0 and height > 0, "width and height must be > 0")
    _check(nx >= 8, "nx must be >= 8 across the specimen, got %d" % nx)
    dx = width / nx
    x, y = _grid(0.0, width, 0.0, height, dx)
    info = {"shape": "rectangle", "width": width, "height": height, "dx": dx, "nx": nx,
            "ny": int(round(height / dx)), "y_top": float(y.max()), "y_bottom": float(y.min()),
            "thickness": 1.0}
    return x, y, info


def semidisc(radius, nx, notch_length, notch_angle=0.0):
    """SCB specimen: half disc y >= 0 of radius R centred at the origin (flat face on y = 0) with
    a straight notch from (0, 0) of length a, at notch_angle degrees from the y axis (0 = mode I).
    nx counts the particles across the diameter 2R.  The lattice columns straddle x = 0, so a
    vertical notch runs between two columns.  Returns (x, y, info) with info["notch"] the
    notch segment."""
    _check(radius > 0, "radius must be > 0, got %s" % fmt(radius))
    _check(nx >= 16, "nx must be >= 16 across the diameter, got %d" % nx)
    _check(0.0 < notch_length < radius, "notch length a must lie in (0, R), got %s" % fmt(notch_length))
    dx = 2 * radius / nx
    x, y = _grid(-radius, radius, 0.0, radius, dx)
    keep = x * x + y * y <= radius * radius
    x, y = x[keep], y[keep]
    th = math.radians(notch_angle)
    notch = (0.0, 0.0, notch_length * math.sin(th), notch_length * math.cos(th))
    info = {"shape": "semidisc", "radius": radius, "diameter": 2 * radius, "dx": dx, "nx": nx,
            "notch_length": notch_length, "notch_angle_deg": notch_angle, "notch": notch,
            "y_top": float(y.max()), "y_bottom": float(y.min()), "thickness": 1.0}
    return x, y, info


def outline_text(info):
    """The specimen of info (from disc, rectangle, semidisc) in words, with its coordinates."""
    f = fmt
    if info["shape"] == "disc":
        R = info["radius"]
        flats = ""
        if info.get("flat_angle_deg"):
            flats = ", flats at y = +-%.4g m" % (R * math.cos(math.radians(0.5 * info["flat_angle_deg"])))
        return ("the disc of diameter %s m, whose origin is its centre (x, y within +-%s m%s)"
                % (f(info["diameter"]), f(R), flats))
    if info["shape"] == "semidisc":
        R = info["radius"]
        return ("the half disc of radius %s m, whose origin is the centre of its flat face "
                "(x within +-%s m, 0 <= y <= %s m)" % (f(R), f(R), f(R)))
    return ("the %s x %s m prism, whose origin is its lower-left corner (0 <= x <= %s m, "
            "0 <= y <= %s m)" % (f(info["width"]), f(info["height"]), f(info["width"]),
                                 f(info["height"])))


def segment_in_specimen(info, seg):
    """True if the segment (x1, y1, x2, y2) reaches into the specimen of info (disc, rectangle
    or semidisc; the particles' outline, not the box)."""
    if info["shape"] == "rectangle":
        return clip_segment(*seg, 0.0, info["width"], 0.0, info["height"]) is not None
    R = info["radius"]
    if info["shape"] == "disc":
        yb = R * math.cos(math.radians(0.5 * info.get("flat_angle_deg") or 0.0))
        part = clip_segment(*seg, -R, R, -yb, yb)
    else:
        part = clip_segment(*seg, -R, R, 0.0, R)
    return part is not None and point_segment_distance(0.0, 0.0, part) < R


def box_of(x, y, dx):
    """Simulation box around the particles with the margin BOX_MARGIN."""
    size = max(x.max() - x.min(), y.max() - y.min()) + dx
    m = BOX_MARGIN * size
    return (x.min() - 0.5 * dx - m, x.max() + 0.5 * dx + m, y.min() - 0.5 * dx - m,
            y.max() + 0.5 * dx + m)


def write_specimen(path, x, y, dx, rho, segments=(), fissure_width=None, header=()):
    """Write the data file `path` (types: 1 rock, 2 pre-failed fissure particle; Kappa section)
    and `path`.fissures (the segments, possibly none).  Returns the number of fissure particles."""
    _check(rho > 0, "density must be > 0")
    fw = 0.5 * dx if fissure_width is None else fissure_width
    segs = [tuple(float(v) for v in s) for s in segments]
    for s in segs:
        _check(len(s) == 4 and all(math.isfinite(v) for v in s),
               "a fissure segment needs 4 finite numbers x1 y1 x2 y2, got %r" % (s,))
    mask = flag_fissure_particles(x, y, segs, fw) if segs else np.zeros(x.shape, dtype=bool)
    err, _warn = intact_problem(x.size, int(mask.sum()), fw)
    _check(err is None, err)
    xlo, xhi, ylo, yhi = box_of(x, y, dx)
    lines = ["LAMMPS data file: USER-SPHFRAC rock-test specimen (sphfrac specimens)"]
    lines += ["# " + h for h in header]
    lines += ["# dx=%s rho=%s fissure_width=%s nfissures=%d" % (fmt(dx), fmt(rho), fmt(fw), len(segs)),
              "", "%d atoms" % x.size, "2 atom types", "",
              "%s %s xlo xhi" % (fmt(xlo), fmt(xhi)), "%s %s ylo yhi" % (fmt(ylo), fmt(yhi)),
              "%s %s zlo zhi" % (fmt(-0.5 * dx), fmt(0.5 * dx)), "", "Masses", "",
              "1 " + fmt(rho * dx * dx), "2 " + fmt(rho * dx * dx), "", "Atoms # atomic", ""]
    types = np.where(mask, 2, 1)
    for i in range(x.size):
        lines.append("%d %d %s %s 0" % (i + 1, types[i], fmt(x[i]), fmt(y[i])))
    lines += ["", "Kappa", ""]
    lines += ["%d %d" % (i + 1, 0 if mask[i] else 1) for i in range(x.size)]
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    with open(path + ".fissures", "w") as fh:
        fh.write("# fissure segments x1 y1 x2 y2 [m] (sphfrac specimens)\n")
        for s in segs:
            fh.write("%s %s %s %s\n" % tuple(fmt(v) for v in s))
    return int(mask.sum())


def read_fissure_list(path):
    """Segments 'x1 y1 x2 y2' (one per line, '#' comments) of a fissure list file."""
    segs = []
    try:
        with open(path) as fh:
            for n, line in enumerate(fh, 1):
                t = line.split("#", 1)[0].split()
                if not t:
                    continue
                try:
                    v = [float(a) for a in t]
                except ValueError:
                    raise SpecimenError("%s line %d: expected 4 numbers x1 y1 x2 y2, got %r"
                                        % (path, n, line.strip())) from None
                if len(v) != 4 or not all(math.isfinite(a) for a in v):
                    raise SpecimenError("%s line %d: expected 4 finite numbers x1 y1 x2 y2, got %r"
                                        % (path, n, line.strip()))
                segs.append(tuple(v))
    except OSError as e:
        raise SpecimenError("cannot read fissure list %s: %s" % (path, e.strerror or e)) from None
    return segs


def centred_flaw(cx, cy, length, angle_deg):
    """Segment of a single flaw of the given length centred at (cx, cy), angle from the x axis."""
    _check(length > 0, "flaw length must be > 0, got %s" % fmt(length))
    th = math.radians(angle_deg)
    hx, hy = 0.5 * length * math.cos(th), 0.5 * length * math.sin(th)
    return (cx - hx, cy - hy, cx + hx, cy + hy)
