"""The fissure file of a specimen (``FILE.fissures``, read by ``pair_style sphfrac ... fissures FILE``)
and the lines that show it in the pictures (numpy only, no plotting).

File format (doc/pair_sphfrac.rst): one fissure per line, either a 2D segment ``x1 y1 x2 y2`` (in 3D
an extruded slab through the full z extent) or, in 3D only, a disc ``xc yc zc nx ny nz R`` (centre,
normal, radius); ``#`` starts a comment; segments and discs are not mixed in one file.

* :func:`parse` / :func:`read` -- rows and the problems of each bad line (used by ``sphfrac check``)
* :func:`load` -- the fissures for a picture, or None (missing / unreadable / bad file: no lines)
* :func:`case_fissure_path` -- the fissure file of a run's case directory
* :func:`disc_slice_chord` -- plane z = const cut with a disc (the chord, or the rim if coplanar)
* :func:`slice_lines`, :func:`rim_polylines` -- the lines drawn in the 2D / slice / 3D pictures
"""

import math
import os
import re

import numpy as np

SEGMENT, DISC = 4, 7


#: a number of the file: decimal with an optional exponent, ASCII only (float() alone would also
#: take '1_0' as 10 and non-ASCII digits; inf and nan pass here and are refused as not finite)
_NUMBER = re.compile(r"^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$|^[+-]?(inf|infinity|nan)$",
                     re.IGNORECASE)


def _num(tok):
    if not _NUMBER.match(tok):
        return None
    try:
        return float(tok)
    except ValueError:
        return None


def parse(lines, dim=3, name="FILE"):
    """Rows of a fissure file given as an iterable of text lines.

    dim 2 allows only segments (4 numbers), dim 3 also discs (7 numbers).  Returns
    (kind, rows, problems): kind SEGMENT (4), DISC (7) or None (no fissure line), rows the lists of
    floats of the good lines, problems one message 'name:line: what' per bad line."""
    allowed = (SEGMENT, DISC) if dim == 3 else (SEGMENT,)
    kind = None
    rows = []
    problems = []
    for lineno, ln in enumerate(lines, 1):
        tok = ln.split("#", 1)[0].split()
        if not tok:
            continue
        vals = [_num(t) for t in tok]
        if len(tok) not in allowed or any(v is None or not math.isfinite(v) for v in vals):
            problems.append("%s:%d: expected 4 finite numbers 'x1 y1 x2 y2'%s"
                            % (name, lineno, " or 7 'xc yc zc nx ny nz R' (3D disc)" if dim == 3 else ""))
        elif kind is not None and len(tok) != kind:
            problems.append("%s:%d: %d numbers after lines with %d: segments and discs "
                            "cannot be mixed" % (name, lineno, len(tok), kind))
        elif len(tok) == DISC and not (vals[6] > 0.0 and any(v != 0.0 for v in vals[3:6])):
            problems.append("%s:%d: disc needs a non-zero normal and a radius > 0" % (name, lineno))
        else:
            kind = len(tok)
            rows.append(vals)
    return kind, rows, problems


def read(path, dim=3):
    """parse() of the file at path (OSError if it cannot be read)."""
    with open(path, errors="replace") as fh:
        return parse(fh, dim, path)


def load(path, dim=3):
    """The fissures of the file at path for drawing: {"kind": SEGMENT or DISC, "rows": array (n, 4 or
    7)}, or (None, why) where nothing can be drawn: no file, unreadable, a bad line, no fissure.
    Returns (fissures or None, None or a one-line reason)."""
    if not path:
        return None, "no fissure file"
    if not os.path.exists(path):
        return None, "no fissure file %s" % path
    if not os.path.isfile(path):
        return None, "%s is not a file" % path
    try:
        kind, rows, problems = read(path, dim)
    except (OSError, UnicodeError) as e:
        return None, "cannot read %s: %s" % (path, getattr(e, "strerror", None) or e)
    if problems:
        return None, "%s (%d bad line(s))" % (problems[0], len(problems))
    if not rows:
        return None, None                       # an intact specimen: nothing to draw, nothing wrong
    return {"kind": kind, "rows": np.asarray(rows, dtype=float)}, None


def case_fissure_path(case_dir, summ=None):
    """The fissure file of a case directory: summary.json's 'fissure_file' (relative to the case
    directory), else <data_file>.fissures, else specimen.fissures; None if the summary says the run
    had none."""
    summ = summ or {}
    if "fissure_file" in summ:
        f = summ["fissure_file"]
        if not f:
            return None
        return f if os.path.isabs(f) else os.path.join(case_dir, f)
    data = summ.get("data_file") or "specimen"
    data = data if os.path.isabs(data) else os.path.join(case_dir, data)
    return data + ".fissures"


# ---------------------------------------------------------------- geometry of the lines

def disc_slice_chord(centre, normal, radius, z, tol=1e-12):
    """The part of a disc (centre, normal (any length > 0), radius) in the plane z = const.

    Returns None if the plane misses the disc (or only touches its rim), an array [[x1, y1], [x2,
    y2]] (the chord) if it cuts it, or, for a disc lying in the plane (|z - zc| <= tol * radius), the
    closed rim polygon (25 x 2: 24 vertices and the first again)."""
    c = np.asarray(centre, dtype=float)
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    dz = float(z) - c[2]
    s = math.hypot(n[0], n[1])                  # sin of the angle between the disc and the plane
    if s <= tol:                                # disc parallel to the plane
        if abs(dz) > tol * radius:
            return None
        t = 2.0 * math.pi * np.arange(25) / 24
        return np.column_stack((c[0] + radius * np.cos(t), c[1] + radius * np.sin(t)))
    # the line (disc plane) ∩ (z = const): direction d = n x e_z / s; its point nearest the centre
    # lies at t * u, u = (e_z - n_z n) / s the in-plane direction of steepest z ascent (du_z = s)
    t = dz / s
    if abs(t) >= radius:
        return None
    half = math.sqrt(radius * radius - t * t)
    d = np.array([n[1], -n[0]]) / s
    u = np.array([-n[2] * n[0], -n[2] * n[1]]) / s
    m = c[:2] + t * u
    return np.array([m - half * d, m + half * d])


def slice_lines(fissures, z=None):
    """Polylines (each an array (k, 2) of x, y) of the fissures in a 2D picture or in the 3D slice
    z = const: segments as they are (2D, or the slab of an extruded segment in 3D), discs as their
    chord with the slice (see disc_slice_chord)."""
    if not fissures:
        return []
    rows = fissures["rows"]
    if fissures["kind"] == SEGMENT:
        return [np.array([[r[0], r[1]], [r[2], r[3]]]) for r in rows]
    if z is None:
        return []
    out = []
    for r in rows:
        p = disc_slice_chord(r[0:3], r[3:6], r[6], z)
        if p is not None:
            out.append(p)
    return out


def rim_polylines(fissures, box, nvert=24):
    """3D polylines (arrays (k, 3) of x, y, z) outlining the fissures in a 3D view: each disc's rim
    (a closed polygon of nvert vertices), each extruded segment's rectangle through the box's z
    extent.  Vertices outside box ([[x0, x1], [y0, y1], [z0, z1]]) are NaN (the line breaks there)."""
    if not fissures:
        return []
    lo = np.array([b[0] for b in box], dtype=float)
    hi = np.array([b[1] for b in box], dtype=float)
    eps = 1e-9 * float(np.max(hi - lo))
    out = []
    for r in fissures["rows"]:
        if fissures["kind"] == SEGMENT:
            z0, z1 = lo[2], hi[2]
            p = np.array([[r[0], r[1], z0], [r[2], r[3], z0], [r[2], r[3], z1], [r[0], r[1], z1],
                          [r[0], r[1], z0]])
        else:
            c = r[0:3]
            n = r[3:6] / np.linalg.norm(r[3:6])
            # an orthonormal pair in the disc plane (any one: the polygon is only drawn)
            a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
            e1 = np.cross(n, a)
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(n, e1)
            t = 2.0 * math.pi * np.arange(nvert + 1) / nvert
            p = c[None, :] + r[6] * (np.cos(t)[:, None] * e1[None, :] + np.sin(t)[:, None] * e2[None, :])
        outside = np.any((p < lo - eps) | (p > hi + eps), axis=1)
        if outside.all():
            continue
        p = p.copy()
        p[outside] = np.nan
        out.append(p)
    return out
