"""``sphfrac fissures``: random pre-existing fissures in a square-lattice specimen.

Implements the fissure generator of the paper (Sec. 3) with its two errors
fixed (see doc/tools_fissures.rst):

* normal deviates by the two-uniform Box-Muller transform (the paper's
  single-uniform Eq. 11 only with ``--paper-eq11``),
* endpoints x_{1,2} = x_c -/+ (l/2) cos(theta), y_{1,2} = y_c -/+ (l/2) sin(theta)
  (the paper's Eq. 12 has cos(theta) in both coordinates).

Outputs a LAMMPS data file (atom_style atomic, type 1 = intact, type 2 =
pre-failed fissure particle, plus a ``Kappa`` section for
``fix property/atom i_kappa``), a segment file, a CSV table and optionally a
PNG preview.
"""

import math
import re

import numpy as np

from .. import __version__
from .. import presets as presets_mod
from ..errors import UsageError, GenerationError  # noqa: F401
from ..lcg import LCG, LCG_SETS, DEFAULT_SET, check_parameters  # noqa: F401
from . import discs3d as dfn3d
from .datafile import (  # noqa: F401  (the names callers of this module use)
    FISSURE_FRACTION_WARN, comment_lines, fmt, fmt_exact, intact_problem, text_writer,
    write_atomically, write_texts)
from .parameters import FISSURE_DEFAULTS, fissure_parameters, random_settings  # noqa: F401
from .placement import PlacementBudget  # noqa: F401

PROG = "sphfrac fissures"


# ---------------------------------------------------------------------------
# geometry

def endpoints(xc, yc, length, angle_deg):
    """Corrected Eq. 12: theta measured from the x-axis (counter-clockwise)."""
    th = math.radians(angle_deg)
    hx = 0.5 * length * math.cos(th)
    hy = 0.5 * length * math.sin(th)
    return xc - hx, yc - hy, xc + hx, yc + hy


def clip_segment(x1, y1, x2, y2, xlo, xhi, ylo, yhi):
    """Liang-Barsky clipping of a segment to a rectangle.

    Returns the clipped (x1, y1, x2, y2) or None if the segment lies
    completely outside (segments only touching the boundary are kept)."""
    dx = x2 - x1
    dy = y2 - y1
    t0, t1 = 0.0, 1.0
    side0 = side1 = None        # boundary that produced t0 / t1: (axis, value)
    for p, q, side in ((-dx, x1 - xlo, (0, xlo)), (dx, xhi - x1, (0, xhi)),
                       (-dy, y1 - ylo, (1, ylo)), (dy, yhi - y1, (1, yhi))):
        if p == 0.0:
            if q < 0.0:
                return None
            continue
        t = q / p
        if p < 0.0:
            if t > t1:
                return None
            if t > t0:
                t0, side0 = t, side
        else:
            if t < t0:
                return None
            if t < t1:
                t1, side1 = t, side
    a = [x1, y1] if side0 is None else [x1 + t0 * dx, y1 + t0 * dy]
    b = [x2, y2] if side1 is None else [x1 + t1 * dx, y1 + t1 * dy]
    # put the cut endpoints exactly on the boundary they were cut at, and clamp
    # rounding noise of the other coordinate onto the rectangle
    if side0 is not None:
        a[side0[0]] = side0[1]
    if side1 is not None:
        b[side1[0]] = side1[1]
    for pt in (a, b):
        pt[0] = min(max(pt[0], xlo), xhi)
        pt[1] = min(max(pt[1], ylo), yhi)
    return a[0], a[1], b[0], b[1]


def point_segment_distance(px, py, seg):
    """Distance of point(s) (scalars or numpy arrays) to segment seg = (x1, y1, x2, y2)."""
    x1, y1, x2, y2 = seg
    dx = x2 - x1
    dy = y2 - y1
    l2 = dx * dx + dy * dy
    if l2 == 0.0:
        return np.hypot(px - x1, py - y1)
    t = ((px - x1) * dx + (py - y1) * dy) / l2
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(px - (x1 + t * dx), py - (y1 + t * dy))


def _orient(ax, ay, bx, by, cx, cy):
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (v > 0.0) - (v < 0.0)


def _on_segment(ax, ay, bx, by, cx, cy):
    return (min(ax, bx) <= cx <= max(ax, bx)) and (min(ay, by) <= cy <= max(ay, by))


def segments_intersect(s, t):
    ax, ay, bx, by = s
    cx, cy, dx, dy = t
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    if o1 != o2 and o3 != o4:
        return True
    if o1 == 0 and _on_segment(ax, ay, bx, by, cx, cy):
        return True
    if o2 == 0 and _on_segment(ax, ay, bx, by, dx, dy):
        return True
    if o3 == 0 and _on_segment(cx, cy, dx, dy, ax, ay):
        return True
    if o4 == 0 and _on_segment(cx, cy, dx, dy, bx, by):
        return True
    return False


def segment_distance(s, t):
    """Minimum distance between two segments (0 if they intersect)."""
    if segments_intersect(s, t):
        return 0.0
    return float(min(point_segment_distance(s[0], s[1], t),
                     point_segment_distance(s[2], s[3], t),
                     point_segment_distance(t[0], t[1], s),
                     point_segment_distance(t[2], t[3], s)))


def edge_distance(seg, xlo, xhi, ylo, yhi):
    """Distance of a segment inside the rectangle to the rectangle's boundary
    (attained at an endpoint, since the distance to each side is linear)."""
    d = float("inf")
    for x, y in ((seg[0], seg[1]), (seg[2], seg[3])):
        d = min(d, x - xlo, xhi - x, y - ylo, yhi - y)
    return d


# ---------------------------------------------------------------------------
# lattice


def lattice(nx, ny, dx, nz=None):
    """Particle coordinates, x fastest, then y, then z; atom id = index + 1."""
    xs = (np.arange(nx) + 0.5) * dx
    ys = (np.arange(ny) + 0.5) * dx
    if nz is None:
        X, Y = np.meshgrid(xs, ys, indexing="xy")
        return X.ravel(), Y.ravel(), np.zeros(nx * ny)
    zs = (np.arange(nz) + 0.5) * dx
    Z, Y, X = np.meshgrid(zs, ys, xs, indexing="ij")
    return X.ravel(), Y.ravel(), Z.ravel()


def flag_fissure_particles(px, py, segments, width):
    """Boolean mask: particle within `width` (point-to-segment distance) of any segment."""
    mask = np.zeros(px.shape, dtype=bool)
    for seg in segments:
        mask |= point_segment_distance(px, py, seg) <= width
    return mask


# ---------------------------------------------------------------------------
# random fissures

class Fissure:
    __slots__ = ("xc", "yc", "length", "angle", "raw", "seg")

    def __init__(self, xc, yc, length, angle, raw, seg):
        self.xc, self.yc, self.length, self.angle = xc, yc, length, angle
        self.raw = raw      # unclipped endpoints
        self.seg = seg      # endpoints clipped to the specimen


def _bounded_normal(rng, mu, sigma, lo, hi, max_tries, what, eq11):
    for _ in range(max_tries):
        v = rng.normal(mu, sigma, eq11)
        if lo <= v <= hi:
            return v
    raise GenerationError("%s: no sample of the normal distribution (mean %s, sigma %s) fell "
                          "in [%s, %s] within --max-tries %d draws"
                          % (what, fmt(mu), fmt(sigma), fmt(lo), fmt(hi), max_tries))


class SegmentIndex:
    """Bounding boxes of the placed segments: the exact --min-dist test runs only for segments
    whose boxes are closer than min_dist (the box gap is a lower bound of the segment distance,
    so the accept/reject decisions are those of testing every segment)."""

    def __init__(self):
        self.segs = []
        self.box = np.empty((0, 4))

    def add(self, seg):
        self.segs.append(seg)
        x1, y1, x2, y2 = seg
        self.box = np.vstack([self.box, [min(x1, x2), min(y1, y2), max(x1, x2), max(y1, y2)]])

    def too_close(self, seg, dmin):
        if not self.segs:
            return False
        x1, y1, x2, y2 = seg
        b = self.box
        gx = np.maximum(0.0, np.maximum(b[:, 0] - max(x1, x2), min(x1, x2) - b[:, 2]))
        gy = np.maximum(0.0, np.maximum(b[:, 1] - max(y1, y2), min(y1, y2) - b[:, 3]))
        near = np.nonzero(gx * gx + gy * gy < (dmin * (1.0 + 1e-9)) ** 2)[0]    # margin: round-off
        return any(segment_distance(seg, self.segs[i]) < dmin for i in near)


#: default --max-total-tries of the 2D segment generator
MAX_TOTAL_TRIES = 1000000


def generate(cfg, rng):
    """Draw cfg['number'] fissures.  Returns (kept, ndropped).

    Per attempt the random numbers are drawn in the order: centre x, centre y,
    length (resampled into [l_min, l_max]), angle.  Fissures lying completely
    outside the specimen are dropped (they count towards N, which refers to
    the generation domain).  A fissure that violates --edge-dist or --min-dist
    is redrawn, at most --max-tries times."""
    W, H = cfg["box_x"], cfg["box_y"]
    gx0, gx1, gy0, gy1 = cfg["gen_domain"]
    eq11 = cfg["paper_eq11"]
    max_tries = cfg["max_tries"]
    kept = []
    ndropped = 0
    budget = PlacementBudget(cfg["number"], cfg.get("max_total_tries", MAX_TOTAL_TRIES), cfg.get("progress"))
    index = SegmentIndex()
    for k in range(cfg["number"]):
        for _attempt in range(max_tries):
            budget.attempt(k, len(kept))
            if cfg["center_dist"] == "uniform":
                xc = rng.uniform_range(gx0, gx1)
                yc = rng.uniform_range(gy0, gy1)
            else:
                xc = _bounded_normal(rng, 0.5 * (gx0 + gx1), cfg["center_sigma_x"], gx0, gx1,
                                     max_tries, "centre x", eq11)
                yc = _bounded_normal(rng, 0.5 * (gy0 + gy1), cfg["center_sigma_y"], gy0, gy1,
                                     max_tries, "centre y", eq11)
            length = _bounded_normal(rng, cfg["length_mean"], cfg["length_sigma"],
                                     cfg["length_min"], cfg["length_max"], max_tries,
                                     "fissure length", eq11)
            if cfg["angle_dist"] == "normal":
                angle = rng.normal(cfg["angle_mean"], cfg["angle_sigma"], eq11)
            else:
                angle = rng.uniform_range(cfg["angle_min"], cfg["angle_max"])
            raw = endpoints(xc, yc, length, angle)
            seg = clip_segment(*raw, 0.0, W, 0.0, H)
            if seg is None:
                ndropped += 1
                break
            if cfg["edge_dist"] > 0.0 and edge_distance(seg, 0.0, W, 0.0, H) < cfg["edge_dist"]:
                continue
            if cfg["min_dist"] > 0.0 and index.too_close(seg, cfg["min_dist"]):
                continue
            kept.append(Fissure(xc, yc, length, angle, raw, seg))
            index.add(seg)
            break
        else:
            raise GenerationError(
                "could not place fissure %d of %d with --min-dist %s and --edge-dist %s "
                "within --max-tries %d attempts (too many or too long fissures for the "
                "specimen?)" % (k + 1, cfg["number"], fmt(cfg["min_dist"]),
                                fmt(cfg["edge_dist"]), max_tries))
    return kept, ndropped


# ---------------------------------------------------------------------------
# fissures from a list (--fissure-list FILE.csv)

#: columns --fissure-list needs, in the order of a file without a header row
LIST_COLUMNS = ("xc", "yc", "length", "angle_deg")
#: random-generation options that --fissure-list replaces: (attribute, value when not given)
LIST_EXCLUSIVE = (("preset", None), ("number", None), ("density", None), ("gen_margin", 0.0),
                  ("center_dist", "uniform"), ("center_sigma", None), ("length_mean", None),
                  ("length_sigma", None), ("length_min", None), ("length_max", None),
                  ("angle_dist", "normal"), ("angle_mean", None), ("angle_sigma", None),
                  ("angle_min", 0.0), ("angle_max", 180.0), ("min_dist", 0.0),
                  ("edge_dist", 0.0), ("paper_eq11", False))


#: a number as the fissure list takes it: decimal, optional exponent, ASCII only (Python's float()
#: also reads '1_0' as 10 and non-ASCII digits, which no other reader of the file would)
_PLAIN_NUMBER = re.compile(r"^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$")


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def duplicate_rows_warning(rows, path):
    """A warning naming the lines of --fissure-list rows that give the same fissure as an earlier
    row (same centre and length, angle equal modulo 180 deg), or None."""
    first, dups = {}, []
    for n, xc, yc, length, angle in rows:
        key = (xc, yc, length, round(math.fmod(angle, 180.0) % 180.0, 9) % 180.0)
        if key in first:
            dups.append("line %d = line %d" % (n, first[key]))
        else:
            first[key] = n
    if not dups:
        return None
    return ("--fissure-list %s: %d row(s) repeat an earlier fissure (%s%s); each is drawn once "
            "more on the same place" % (path, len(dups), ", ".join(dups[:8]),
                                        ", ..." if len(dups) > 8 else ""))


def read_fissure_list(path):
    """Read fissures from a CSV file: rows xc,yc,length,angle_deg [m, m, m, deg from the x-axis].

    Blank lines and lines starting with '#' are skipped.  The first other row may be a header
    naming the columns (it must contain xc, yc, length and angle_deg; other columns, e.g. the
    id and clipped endpoints of the CSV this tool writes, are ignored); without a header every
    row has exactly these four columns.  Returns [(line number, xc, yc, length, angle_deg)];
    raises UsageError naming the file and line of the first bad row."""
    try:
        with open(path, encoding="utf-8-sig", errors="strict") as fh:
            lines = fh.read().splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise UsageError("--fissure-list %s: cannot read: %s"
                         % (path, getattr(e, "strerror", None) or e)) from None
    where = lambda n: "--fissure-list %s line %d" % (path, n)
    cols = None
    ncols = len(LIST_COLUMNS)
    rows = []
    for n, raw in enumerate(lines, start=1):
        s = raw.strip()
        if not s or s.startswith("#"):
            continue
        fields = [f.strip() for f in s.split(",")]
        if cols is None:
            if not any(_is_number(f) for f in fields):
                names = [f.lower() for f in fields]
                dup = sorted({f for f in names if names.count(f) > 1})
                if dup:
                    raise UsageError("%s: header repeats column %s" % (where(n), ", ".join(dup)))
                missing = [c for c in LIST_COLUMNS if c not in names]
                if missing:
                    raise UsageError("%s: header (%s) lacks column %s; needed: %s"
                                     % (where(n), s, ", ".join(missing), ",".join(LIST_COLUMNS)))
                cols = [names.index(c) for c in LIST_COLUMNS]
                ncols = len(names)
                continue
            cols = list(range(ncols))
        if len(fields) != ncols:
            raise UsageError("%s: %d columns, expected %d (%s)"
                             % (where(n), len(fields), ncols,
                                ",".join(LIST_COLUMNS) if ncols == 4 else "as in the header"))
        vals = []
        for c, name in zip(cols, LIST_COLUMNS):
            try:
                if not _PLAIN_NUMBER.match(fields[c]) and fields[c].lower().lstrip("+-") not in \
                        ("inf", "infinity", "nan"):
                    raise ValueError(fields[c])
                v = float(fields[c])
            except ValueError:
                raise UsageError("%s: %s = %r is not a number (plain decimal numbers only, e.g. "
                                 "0.3, -2, 1.5e-2)" % (where(n), name, fields[c])) from None
            if not math.isfinite(v):
                raise UsageError("%s: %s = %s is not finite" % (where(n), name, fields[c]))
            vals.append(v)
        if vals[2] <= 0.0:
            raise UsageError("%s: length = %s must be > 0" % (where(n), fields[cols[2]]))
        rows.append((n,) + tuple(vals))
    if not rows:
        raise UsageError("--fissure-list %s: no fissure rows (for an intact specimen use "
                         "--number 0)" % path)
    return rows


def list_fissures(cfg):
    """Fissure objects of cfg['fissure_rows'], clipped to the specimen (refuses a fissure that
    lies completely outside it, naming its line)."""
    kept = []
    for n, xc, yc, length, angle in cfg["fissure_rows"]:
        raw = endpoints(xc, yc, length, angle)
        seg = clip_segment(*raw, 0.0, cfg["box_x"], 0.0, cfg["box_y"])
        if seg is None:
            raise UsageError("--fissure-list %s line %d: the fissure (centre %s, %s, length %s) "
                             "lies completely outside the %s x %s specimen"
                             % (cfg["fissure_list"], n, fmt(xc), fmt(yc), fmt(length),
                                fmt(cfg["box_x"]), fmt(cfg["box_y"])))
        kept.append(Fissure(xc, yc, length, angle, raw, seg))
    return kept


# ---------------------------------------------------------------------------
# checks of the parameters

def _check(cond, message):
    if not cond:
        raise UsageError(message)


def _finite(name, value):
    _check(value is None or math.isfinite(value), "%s must be a finite number" % name)


# bytes per particle: data file (Atoms + Kappa lines) and memory while generating (lattice
# arrays, mask and the text lines)
BYTES_PER_ATOM_FILE = 60
BYTES_PER_ATOM_MEMORY = 250


def check_size(nx, ny, nz, max_atoms):
    """Refuse a lattice larger than max_atoms particles with an estimate of its size."""
    natoms = nx * ny * (nz or 1)
    if natoms > max_atoms:
        raise UsageError("the lattice would have %d x %d%s = %.3g particles (data file about %s, "
                         "memory about %s while generating), more than --max-atoms %d; use a "
                         "coarser --nx/--dx or raise --max-atoms"
                         % (nx, ny, " x %d" % nz if nz else "", natoms,
                            _human(natoms * BYTES_PER_ATOM_FILE), _human(natoms * BYTES_PER_ATOM_MEMORY),
                            max_atoms))


def _human(nbytes):
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if nbytes < 1000.0 or unit == "PB":
            return "%.3g %s" % (nbytes, unit)
        nbytes /= 1000.0


def resolve(args):
    """Validate the arguments and merge them with the preset.  Returns the config dict."""
    for name in ("width", "height", "dx", "rho", "fissure_width", "density", "gen_margin",
                 "center_sigma", "length_mean", "length_sigma", "length_min", "length_max",
                 "angle_mean", "angle_sigma", "angle_min", "angle_max", "min_dist", "edge_dist"):
        _finite("--" + name.replace("_", "-"), getattr(args, name))
    fissure_list = getattr(args, "fissure_list", None)
    if fissure_list is not None:
        given = ["--" + k.replace("_", "-") for k, unset in LIST_EXCLUSIVE
                 if getattr(args, k) != unset]
        _check(not given, "--fissure-list gives the fissures; it cannot be combined with the "
               "random-fissure option%s %s" % ("s" if len(given) > 1 else "", ", ".join(given)))
    cfg = random_settings(args)
    if args.dim == 3 and not args.extrude:
        _check(fissure_list is None, "--fissure-list gives 2D fissure traces (xc,yc,length,angle_deg): "
               "with --dim 3 add --extrude (traces extruded through a slab); a list of 3D discs is "
               "not supported")
        return dfn3d.resolve(args, cfg)
    dfn3d.reject_3d_only(args)
    _check(not args.extrude or args.dim == 3, "--extrude needs --dim 3")

    # preset
    if args.preset is not None:
        try:
            pre = presets_mod.get(args.preset)
        except ValueError as e:
            raise UsageError(str(e)) from None
        cfg["preset"] = args.preset
    else:
        pre = presets_mod.get("C2")     # the base values (N=18, l=0.04 m, theta=45 deg)
        cfg["preset"] = "none"

    # specimen and lattice
    W = 0.6 if args.width is None else args.width
    H = 0.6 if args.height is None else args.height
    _check(W > 0.0, "--width must be > 0, got %s" % fmt(W))
    _check(H > 0.0, "--height must be > 0, got %s" % fmt(H))
    _check(args.nx is None or args.dx is None, "give either --nx or --dx, not both")
    if args.dx is not None:
        dx = args.dx
        _check(dx > 0.0, "--dx must be > 0, got %s" % fmt(dx))
        _check(dx <= W and dx <= H, "lattice spacing dx = %s is larger than the specimen "
               "(%s x %s)" % (fmt(dx), fmt(W), fmt(H)))
        nx = int(math.floor(W / dx + 0.5))
    else:
        nx = 200 if args.nx is None else args.nx
        _check(nx >= 1, "--nx must be >= 1, got %d" % nx)
        dx = W / nx
        _check(dx <= H, "lattice spacing dx = W/nx = %s is larger than the specimen height %s"
               % (fmt(dx), fmt(H)))
    ny = int(math.floor(H / dx + 0.5))
    _check(nx >= 1 and ny >= 1, "specimen smaller than one lattice spacing")
    check_size(nx, ny, args.nz if args.dim == 3 else None, args.max_atoms)
    if args.dim == 3:
        _check(args.nz is not None, "--dim 3 --extrude needs --nz")
        _check(args.nz >= 1, "--nz must be >= 1, got %d" % args.nz)
        nz = args.nz
    else:
        _check(args.nz is None, "--nz needs --dim 3")
        nz = None
    _check(args.rho > 0.0, "--rho must be > 0, got %s" % fmt(args.rho))
    box_x, box_y = nx * dx, ny * dx
    warnings = []
    if abs(box_x - W) > 1e-9 * W or abs(box_y - H) > 1e-9 * H:
        warnings.append("specimen %s x %s is not a multiple of dx = %s; using %s x %s"
                        % (fmt(W), fmt(H), fmt(dx), fmt(box_x), fmt(box_y)))
    fw = 0.5 * dx if args.fissure_width is None else args.fissure_width
    _check(fw >= 0.0, "--fissure-width must be >= 0, got %s" % fmt(fw))
    cfg.update(width=W, height=H, nx=nx, ny=ny, nz=nz, dx=dx, dim=args.dim, rho=args.rho,
               box_x=box_x, box_y=box_y, fissure_width=fw,
               mass=args.rho * dx ** args.dim)

    # generation domain and number of fissures
    _check(args.gen_margin >= 0.0, "--gen-margin must be >= 0, got %s" % fmt(args.gen_margin))
    gm = args.gen_margin
    gen_domain = (-gm, box_x + gm, -gm, box_y + gm)
    area = (box_x + 2 * gm) * (box_y + 2 * gm)
    _check(args.number is None or args.density is None, "give either --number or --density, not both")
    if args.density is not None:
        _check(args.density >= 0.0, "--density must be >= 0, got %s" % fmt(args.density))
        number = int(math.floor(args.density * area + 0.5))
    else:
        number = pre["number"] if args.number is None else args.number
        _check(number >= 0, "--number must be >= 0, got %d" % number)
    cfg.update(gen_margin=gm, gen_domain=gen_domain, gen_area=area, number=number,
               density=args.density)
    cfg["center_dist"] = args.center_dist
    if args.center_sigma is not None:
        _check(args.center_sigma >= 0.0, "--center-sigma must be >= 0, got %s" % fmt(args.center_sigma))
        sx = sy = args.center_sigma
    else:
        sx, sy = (box_x + 2 * gm) / 6.0, (box_y + 2 * gm) / 6.0
    cfg.update(center_sigma_x=sx, center_sigma_y=sy)

    # length: an explicit --length-mean re-derives sigma/min/max unless given
    if args.length_mean is not None:
        lp = {"length_mean": args.length_mean}
        lp.update(presets_mod.length_defaults(args.length_mean))
    else:
        lp = {k: pre[k] for k in ("length_mean", "length_sigma", "length_min", "length_max")}
    for key in ("length_sigma", "length_min", "length_max"):
        if getattr(args, key) is not None:
            lp[key] = getattr(args, key)
    _check(lp["length_mean"] > 0.0, "--length-mean must be > 0, got %s" % fmt(lp["length_mean"]))
    _check(lp["length_sigma"] >= 0.0, "--length-sigma must be >= 0, got %s" % fmt(lp["length_sigma"]))
    _check(lp["length_min"] > 0.0, "--length-min must be > 0, got %s" % fmt(lp["length_min"]))
    _check(lp["length_min"] < lp["length_max"], "--length-min (%s) must be smaller than "
           "--length-max (%s)" % (fmt(lp["length_min"]), fmt(lp["length_max"])))
    cfg.update(lp)

    # angle
    cfg["angle_dist"] = args.angle_dist
    cfg["angle_mean"] = pre["angle_mean"] if args.angle_mean is None else args.angle_mean
    cfg["angle_sigma"] = pre["angle_sigma"] if args.angle_sigma is None else args.angle_sigma
    _check(cfg["angle_sigma"] >= 0.0, "--angle-sigma must be >= 0, got %s" % fmt(cfg["angle_sigma"]))
    cfg["angle_min"], cfg["angle_max"] = args.angle_min, args.angle_max
    if args.angle_dist == "uniform":
        _check(args.angle_min < args.angle_max, "--angle-min must be smaller than --angle-max")

    # spacing constraints
    _check(args.min_dist >= 0.0, "--min-dist must be >= 0, got %s" % fmt(args.min_dist))
    _check(args.edge_dist >= 0.0, "--edge-dist must be >= 0, got %s" % fmt(args.edge_dist))
    _check(args.max_tries >= 1, "--max-tries must be >= 1, got %d" % args.max_tries)
    mtt = MAX_TOTAL_TRIES if args.max_total_tries is None else args.max_total_tries
    _check(mtt >= 1, "--max-total-tries must be >= 1, got %d" % mtt)
    cfg.update(min_dist=args.min_dist, edge_dist=args.edge_dist, max_tries=args.max_tries,
               max_total_tries=mtt)
    cfg["warnings"] = warnings
    if fissure_list is not None:
        cfg.update(fissure_list=fissure_list, fissure_rows=read_fissure_list(fissure_list),
                   preset="list")
        dup = duplicate_rows_warning(cfg["fissure_rows"], fissure_list)
        if dup:
            warnings.append(dup)
        cfg["fissure_objs"] = list_fissures(cfg)
        cfg["number"] = len(cfg["fissure_objs"])
    return cfg


def header_tokens(cfg):
    """key=value tokens of all parameters, in a fixed order."""
    if cfg.get("fissure_list") is not None:
        return _list_header_tokens(cfg)
    t = ["preset=%s" % cfg["preset"], "generator=%s" % cfg["generator"], "a=%d" % cfg["a"],
         "c=%d" % cfg["c"], "M=%d" % cfg["M"], "seed=%d" % cfg["seed"],
         "normal=%s" % ("paper-eq11(NOT-normal)" if cfg["paper_eq11"] else "box-muller")]
    t += _lattice_tokens(cfg)
    t += ["density=%s" % ("none" if cfg["density"] is None else fmt(cfg["density"])),
          "gen_margin=%s" % fmt(cfg["gen_margin"]),
          "gen_area=%s" % fmt(cfg["gen_area"]), "center_dist=%s" % cfg["center_dist"]]
    if cfg["center_dist"] == "normal":
        t += ["center_sigma_x=%s" % fmt(cfg["center_sigma_x"]),
              "center_sigma_y=%s" % fmt(cfg["center_sigma_y"])]
    t += ["length_mean=%s" % fmt(cfg["length_mean"]), "length_sigma=%s" % fmt(cfg["length_sigma"]),
          "length_min=%s" % fmt(cfg["length_min"]), "length_max=%s" % fmt(cfg["length_max"]),
          "angle_dist=%s" % cfg["angle_dist"]]
    if cfg["angle_dist"] == "normal":
        t += ["angle_mean=%s" % fmt(cfg["angle_mean"]), "angle_sigma=%s" % fmt(cfg["angle_sigma"])]
    else:
        t += ["angle_min=%s" % fmt(cfg["angle_min"]), "angle_max=%s" % fmt(cfg["angle_max"])]
    t += ["min_dist=%s" % fmt(cfg["min_dist"]), "edge_dist=%s" % fmt(cfg["edge_dist"]),
          "max_tries=%d" % cfg["max_tries"]]
    return t


def _list_header_tokens(cfg):
    """Header of a specimen whose fissures come from --fissure-list: the lattice only."""
    t = ["preset=list", "fissure_list=%s" % "".join(ch if ch.isprintable() and not ch.isspace()
                                                    else "?" for ch in cfg["fissure_list"])]
    return t + _lattice_tokens(cfg)


def _lattice_tokens(cfg):
    """The tokens of the lattice, the material and the fissure count (both headers)."""
    t = ["dim=%d" % cfg["dim"], "nx=%d" % cfg["nx"], "ny=%d" % cfg["ny"]]
    if cfg["nz"] is not None:
        t.append("nz=%d" % cfg["nz"])
    t += ["dx=%s" % fmt(cfg["dx"]), "width=%s" % fmt(cfg["box_x"]),
          "height=%s" % fmt(cfg["box_y"]), "rho=%s" % fmt(cfg["rho"]),
          "mass=%s" % fmt(cfg["mass"]), "fissure_width=%s" % fmt(cfg["fissure_width"]),
          "number=%d" % cfg["number"]]
    return t


def header_lines(cfg, result):
    lines = comment_lines(header_tokens(cfg))
    lines.append("# natoms=%d nfissure_particles=%d nfissures=%d dropped=%d"
                 % (result["natoms"], result["nfissure_particles"], result["nfissures"],
                    result["dropped"]))
    return lines


def build(cfg):
    """Generate everything in memory.  Returns (result dict, {suffix: text})."""
    rng = LCG(cfg["a"], cfg["c"], cfg["M"], cfg["seed"], name=cfg["generator"])
    if cfg.get("discs3d"):
        return dfn3d.build(cfg, rng)
    if cfg.get("fissure_list") is not None:
        kept, ndropped = list(cfg["fissure_objs"]), 0
    else:
        kept, ndropped = generate(cfg, rng)
    segments = [f.seg for f in kept]
    px, py, pz = lattice(cfg["nx"], cfg["ny"], cfg["dx"], cfg["nz"])
    mask = flag_fissure_particles(px, py, segments, cfg["fissure_width"])
    natoms = px.size
    result = {"natoms": natoms, "nfissure_particles": int(mask.sum()), "nfissures": len(kept),
              "dropped": ndropped, "fissures": kept, "mask": mask}
    err, warn = intact_problem(natoms, result["nfissure_particles"], cfg["fissure_width"])
    if err:
        raise GenerationError(err)
    result["warnings"] = [warn] if warn else []
    head = header_lines(cfg, result)
    dx = cfg["dx"]

    # data file
    out = ["LAMMPS data file: USER-SPHFRAC specimen (sphfrac fissures %s)" % __version__]
    out += head
    out += ["", "%d atoms" % natoms, "2 atom types", "",
            "%s %s xlo xhi" % (fmt(0.0), fmt(cfg["box_x"])),
            "%s %s ylo yhi" % (fmt(0.0), fmt(cfg["box_y"]))]
    if cfg["nz"] is None:
        out.append("%s %s zlo zhi" % (fmt(-0.5 * dx), fmt(0.5 * dx)))
    else:
        out.append("%s %s zlo zhi" % (fmt(0.0), fmt(cfg["nz"] * dx)))
    m = fmt(cfg["mass"])
    out += ["", "Masses", "", "1 " + m, "2 " + m, "", "Atoms # atomic", ""]
    types = np.where(mask, 2, 1)
    xs = [fmt(v) for v in (np.arange(cfg["nx"]) + 0.5) * dx]
    ys = [fmt(v) for v in (np.arange(cfg["ny"]) + 0.5) * dx]
    if cfg["nz"] is None:
        zs = [fmt(0.0)]
    else:
        zs = [fmt(v) for v in (np.arange(cfg["nz"]) + 0.5) * dx]
    nx, ny = cfg["nx"], cfg["ny"]
    idx = 0
    tl = types.tolist()
    for k in range(len(zs)):
        zk = zs[k]
        for j in range(ny):
            yj = ys[j]
            for i in range(nx):
                out.append("%d %d %s %s %s" % (idx + 1, tl[idx], xs[i], yj, zk))
                idx += 1
    out += ["", "Kappa", ""]
    out += ["%d %d" % (n + 1, 1 if t == 1 else 0) for n, t in enumerate(tl)]
    texts = {"": "\n".join(out) + "\n"}

    # segment file
    seg_lines = ["# sphfrac fissures %s: fissure segments clipped to the specimen, "
                 "x1 y1 x2 y2 [m]" % __version__] + head
    seg_lines += ["%s %s %s %s" % tuple(fmt(v) for v in f.seg) for f in kept]
    texts[".fissures"] = "\n".join(seg_lines) + "\n"

    # CSV (centre, length and angle as drawn; endpoints clipped to the specimen), full precision
    csv = ["id,xc,yc,length,angle_deg,x1,y1,x2,y2"]
    for n, f in enumerate(kept):
        csv.append(",".join(["%d" % (n + 1)] + [fmt_exact(v) for v in
                                                 (f.xc, f.yc, f.length, f.angle) + tuple(f.seg)]))
    texts[".csv"] = "\n".join(csv) + "\n"
    result["lattice"] = (px, py, pz)
    return result, texts


def _write_png(path, cfg, result):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    px, py, _ = result["lattice"]
    mask = result["mask"]
    n2 = cfg["nx"] * cfg["ny"]
    fig, ax = plt.subplots(figsize=(6, 6 * cfg["box_y"] / cfg["box_x"]))
    ax.scatter(px[:n2][mask[:n2]], py[:n2][mask[:n2]], s=1, c="tab:red", label="type 2 (kappa 0)")
    for f in result["fissures"]:
        ax.plot([f.seg[0], f.seg[2]], [f.seg[1], f.seg[3]], "k-", lw=0.8)
    ax.set_xlim(0, cfg["box_x"])
    ax.set_ylim(0, cfg["box_y"])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("preset %s, seed %d: %d fissures, %d fissure particles"
                 % (cfg["preset"], cfg["seed"], result["nfissures"], result["nfissure_particles"]),
                 fontsize=9)
    fig.savefig(path, format="png", dpi=120)
    plt.close(fig)


def write_png(path, cfg, result):
    """The PNG preview of a generated specimen (2D plate or slab, or the block with discs)."""
    (dfn3d.write_png if cfg.get("discs3d") else _write_png)(path, cfg, result)


#: specimen.datafile.text_writer under the name that sphfraclib.fissures exports
_text_writer = text_writer


def config(**params):
    """The generator's config dict for the parameters of 'sphfrac fissures' given as keywords
    (specimen.parameters.fissure_parameters), checked like the command line: UsageError."""
    return resolve(fissure_parameters(**params))
