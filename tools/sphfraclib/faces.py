"""Crack faces for 'sphfrac run' / 'sphfrac sweep': closed fissures and flaws that carry compression
and Coulomb friction (pair style keyword ``faces K``, per-type ``pair_coeff ... friction MU``).

The options become the decks' ``pairextra`` (``faces K``) and ``coeffextra`` (``friction MU``)
variables; ``pair_coeff * *`` of the decks gives every type of the specimen the same friction, so
the friction acts on every cut of the specimen (the flaw, the fissures of --fissure-list / --scheme,
and the crack planes of failed particles with --var crackcut yes).

--flaw-aperture of --test ucs --flaw: the specimen generator cuts the flaw as a line of zero width
(a pair cut), it cannot make a slot of finite width. The aperture is therefore a state of the faces:
*open* (default, as before: faces off, the cut pairs do not act on each other except through the
deck's compression-only ``contact`` of non-interacting pairs, which has no friction and no face
frame) or *closed* (faces on: the faces transmit the normal stress in compression and a tangential
stress capped by Coulomb friction, see doc/pair_sphfrac.rst, "Crack faces").
"""

import math
import os

from .errors import UsageError

APERTURES = ("open", "closed")
#: stiffness factor K of the faces (k_n = K E / dx): stable up to about 2 at the default cfl
DEFAULT_FACE_STIFFNESS = 1.0


def add_face_options(p):
    g = p.add_argument_group(
        "crack faces",
        "Closed cuts carry compression and Coulomb friction (pair_style sphfrac ... faces K, "
        "pair_coeff ... friction MU on every type of the specimen); off by default.")
    g.add_argument("--friction", type=float, metavar="MU",
                   help="tension (fissures of --scheme / --data), ucs (--fissure-list, --scheme) and "
                        "brazilian (--fissure-list): switch the crack faces on with Coulomb friction "
                        "MU >= 0 on every cut; hydrofrac (faces always on): the friction MU of every "
                        "cut (default 0)")
    g.add_argument("--flaw-friction", type=float, metavar="MU",
                   help="ucs --flaw: close the flaw (faces on) with Coulomb friction MU >= 0; "
                        "implies --flaw-aperture closed")
    g.add_argument("--flaw-aperture", choices=APERTURES,
                   help="ucs --flaw: open (default: a zero-width pair cut without face contact, as "
                        "before) or closed (faces on; friction --flaw-friction, default 0). The "
                        "generator cuts the flaw as a line: there is no slot of finite width")
    g.add_argument("--face-stiffness", type=float, metavar="K",
                   help="stiffness factor of the faces, k_n = K E/dx (default %g; K up to about 2 "
                        "is stable at the default cfl)" % DEFAULT_FACE_STIFFNESS)


def _check_mu(opt, mu):
    if not (math.isfinite(mu) and mu >= 0.0):
        raise UsageError("%s: the friction coefficient must be a finite number >= 0, got %g" % (opt, mu))


def _has_fissures(args):
    """Whether the tension specimen of args has fissures: a scheme other than 'intact', or a data
    file with its FILE.fissures segment file (the deck reads it as fissures auto)."""
    if getattr(args, "data", None):
        return os.path.isfile(args.data + ".fissures")
    return getattr(args, "scheme", None) not in (None, "intact")


def face_settings(args):
    """(stiffness K or None, friction MU or None) that the options of args ask for, after checking
    them; (None, None) where the faces stay off."""
    test = getattr(args, "test", "tension")
    mu = getattr(args, "friction", None)
    fmu = getattr(args, "flaw_friction", None)
    aperture = getattr(args, "flaw_aperture", None)
    k = getattr(args, "face_stiffness", None)
    flaw = getattr(args, "flaw", None)
    if mu is not None:
        _check_mu("--friction", mu)
        if test == "hydrofrac":
            if k is not None:
                raise UsageError("--face-stiffness does not apply to --test hydrofrac (its deck "
                                 "keeps the faces of every cut on, faces 10); give --friction MU only")
            return None, mu
        if test not in ("tension", "ucs", "brazilian"):
            raise UsageError("--friction applies to --test tension, ucs, brazilian and hydrofrac (their "
                             "decks take the friction), not to --test %s" % test)
        if test == "brazilian" and not getattr(args, "fissure_list", None):
            raise UsageError("--friction needs fissures: --test brazilian --fissure-list FILE")
        if test == "tension" and not _has_fissures(args):
            raise UsageError("--friction needs fissures: a --scheme other than intact, or --data FILE "
                             "with its FILE.fissures")
        if test == "ucs" and flaw is not None:
            raise UsageError("--friction and --flaw: give the friction of the flaw as --flaw-friction MU")
        if test == "ucs" and not (getattr(args, "fissure_list", None) or getattr(args, "scheme", None)):
            raise UsageError("--friction needs fissures (--fissure-list or --scheme); for one flaw use "
                             "--flaw LEN ANGLE --flaw-friction MU")
    if fmu is not None or aperture is not None:
        opt = "--flaw-friction" if fmu is not None else "--flaw-aperture"
        if test != "ucs":
            raise UsageError("%s applies to --test ucs --flaw LEN ANGLE, not to --test %s" % (opt, test))
        if flaw is None:
            raise UsageError("%s needs --flaw LEN ANGLE" % opt)
    if fmu is not None:
        _check_mu("--flaw-friction", fmu)
        if aperture == "open":
            raise UsageError("--flaw-friction with --flaw-aperture open: an open flaw has no face "
                             "contact, so no friction (use --flaw-aperture closed or leave it out)")
        mu = fmu
    elif aperture == "closed":
        mu = 0.0
    if mu is None:
        if k is not None:
            raise UsageError("--face-stiffness needs the faces on: --friction MU, --flaw-friction MU "
                             "or --flaw-aperture closed")
        return None, None
    if k is None:
        k = DEFAULT_FACE_STIFFNESS
    if not (math.isfinite(k) and k > 0.0):
        raise UsageError("--face-stiffness must be > 0, got %g" % k)
    return k, mu


def apply_face_options(args):
    """Check the options and append 'faces K' to pairextra and 'friction MU' to coeffextra (--var)."""
    if getattr(args, "faces_applied", False):
        return
    k, mu = face_settings(args)
    args.faces_applied = True
    if getattr(args, "test", "tension") == "hydrofrac":
        # the hydrofrac deck has the faces on and takes the friction as its variable 'friction'
        if mu is not None:
            if any(n == "friction" for n, _ in args.var):
                raise UsageError("--friction and --var friction: give one of them")
            args.var = list(args.var) + [("friction", "%.10g" % mu)]
        return
    if k is None:
        return
    pextra = [v for n, v in args.var if n == "pairextra"]
    cextra = [v for n, v in args.var if n == "coeffextra"]
    if any("faces" in v.split() for v in pextra):
        raise UsageError("a face option and a 'faces' keyword in --var pairextra: give one of them")
    if any("friction" in v.split() for v in cextra):
        raise UsageError("a face option and a 'friction' keyword in --var coeffextra: give one of them")
    rest = [(n, v) for n, v in args.var if n not in ("pairextra", "coeffextra")]
    args.var = rest + [("pairextra", " ".join(pextra + ["faces %.10g" % k])),
                       ("coeffextra", " ".join(cextra + ["friction %.10g" % mu]))]


def _keyword_value(text, kw):
    words = (text or "").split()
    for i, w in enumerate(words[:-1]):
        if w == kw:
            return words[i + 1]
    return None


def summary_keys(allvars, flaw=None):
    """Summary keys of the crack faces from the deck variables the case ran with: faces_stiffness
    (None = off) and face_friction; with a ucs flaw also flaw_faces, flaw_friction, flaw_aperture."""
    allvars = allvars or {}
    k = _keyword_value(allvars.get("pairextra"), "faces")
    k = None if k in (None, "no") else float(k)
    mu = _keyword_value(allvars.get("coeffextra"), "friction")
    mu = float(mu) if mu is not None else (0.0 if k is not None else None)
    keys = {"faces_stiffness": k, "face_friction": mu if k is not None else None}
    if flaw:
        keys.update(flaw_faces=k is not None, flaw_friction=mu if k is not None else None,
                    flaw_aperture="closed" if k is not None else "open")
    return keys
