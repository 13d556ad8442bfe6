"""Parameters of the load cases that the cases, their settings record and the command line
share: the tension plate's resolution and fissure-width rule, the rock tests' default specimens
and decks, the toughness mode, and the small-specimen warning.

Pure functions and constants (no LAMMPS, no files written), so that every stage may use them.
"""

import math
import os

from .specimen import discs3d as dfn3d
from . import presets as presets_mod
from .errors import UsageError


#: the data file of every case directory
SPECIMEN = "specimen"
#: the rock tests besides tension
TESTS = ("brazilian", "ucs", "scb")
TOOLS_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REPO = os.path.dirname(TOOLS_DIR)


# ---------------------------------------------------------------- tension (the plate between grips)

NX_MIN = 16
NX_MAX = 4000


def default_every(nx):
    """stress_strain.csv interval: about 500 samples up to the peak at any nx."""
    return max(1, int(round(nx / 20.0)))


def check_scheme(name):
    if name not in presets_mod.NAMES:
        raise UsageError("unknown scheme %r (choose from %s)" % (name, ", ".join(presets_mod.NAMES)))
    return name


def default_nx(nx, dim=2):
    """--nx not given: 200 across the 2D plate (paper resolution), 30 across the 3D cube."""
    if nx is not None:
        return nx
    return dfn3d.NX3D if dim == 3 else 200


def check_nx(nx, dim=2):
    if dim == 3:
        return dfn3d.check_nx3d(nx)
    if not (NX_MIN <= nx <= NX_MAX):
        raise UsageError("--nx must be between %d and %d (the deck needs %d grip + buffer rows per "
                         "end), got %d" % (NX_MIN, NX_MAX, 6, nx))
    return nx


def toughness_mode(pairs):
    """True when the deck variables (list of (name, value)) select the toughness mode
    (-var KIc VALUE, read as the rock tests read it: a positive number)."""
    kic = dict((str(k), str(v)) for k, v in (pairs or [])).get("KIc", "none")
    return input_toughness(kic) is not None


def fissure_width_rule(value, pairs):
    """The width of the preset fissures' band of pre-failed particles for 'sphfrac run/sweep'
    --fissure-width VALUE: a number [m] >= 0, or 'auto' (None) = dx/2 in the paper mode (the
    paper's fissures: particles flagged failed) and 0 in the toughness mode (the fissures are
    the pair cuts of their segments / discs alone, so the flaw geometry does not change with
    dx).  Returns (width or None for dx/2, rule text)."""
    if value is None or str(value).strip().lower() == "auto":
        if toughness_mode(pairs):
            return 0.0, "auto: 0 (toughness mode: fissures are pair cuts only)"
        return None, "auto: dx/2 (paper mode: the particles within dx/2 of a fissure start failed)"
    try:
        w = float(value)
    except ValueError:
        raise UsageError("--fissure-width must be a length in m (>= 0) or 'auto', got %r" % value) from None
    if not math.isfinite(w) or w < 0.0:
        raise UsageError("--fissure-width must be a length in m (>= 0) or 'auto', got %r" % value)
    return w, "given: %s m" % repr(w)


def scheme_descriptions(dim):
    if dim == 3:
        return dfn3d.DESCRIPTIONS3D
    return presets_mod.DESCRIPTIONS


# ---------------------------------------------------------------- rock tests


#: geometry defaults per test (metres)
DEFAULTS = {
    "brazilian": {"diameter": 0.05, "flat_angle": 10.0, "nx": 100},
    "ucs": {"width": 0.6, "height": 0.6, "nx": 100},
    "scb": {"radius": 0.05, "notch_ratio": 0.5, "span_ratio": 0.8, "roller_ratio": 0.1, "nx": 80},
}


#: velocity ramp of the platens in wave transits of D (brazilian), H (ucs), R (scb)
RAMP_TRANSITS = {"brazilian": 10.0, "ucs": 10.0, "scb": 60.0}


def deck_path(test):
    return os.path.join(REPO, "examples", test, "in." + test)


def input_toughness(value):
    """The deck's KIc variable as a number (toughness mode), or None ('none': the paper's criterion)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if v > 0 and math.isfinite(v) else None


#: toughness mode: the specimen size (D, the smaller side, R) should be at least this many material
#: lengths l = (K_Ic/sigma_t)^2/pi, else a warning
SIZE_OVER_ELL_MIN = 10.0


def small_specimen_warning(test, spec, allvars):
    """Toughness mode (--var KIc VALUE) on a specimen not much larger than the material length
    l = (K_Ic/sigma_t)^2/pi: the warning text, else None.  The non-local criterion averages the
    stress over 1.156 l, so a specimen of a few l measures the averaging, not the strength or the
    toughness (the default Brazilian disc at K_Ic 0.3 MPa m^0.5: D = 1.7 l, 1.6 MPa without a
    tensile failure; SCB R = 0.3 m = 10.5 l: K_Ic +33 %, R = 21 l: +17 %)."""
    kic = input_toughness(allvars.get("KIc", "none"))
    try:
        sigt = float(allvars.get("sigt", 1e6))
    except (TypeError, ValueError):
        return None
    if kic is None or not (sigt > 0):
        return None
    ell = (kic / sigt) ** 2 / math.pi
    if test in ("ucs", "tension"):      # the plate or prism (2D), the block (3D: box_x/y/z)
        sides = [spec.get(k) for k in ("width", "height", "box_x", "box_y", "box_z")]
        sides = [float(v) for v in sides if isinstance(v, (int, float)) and v > 0]
        size, what = (min(sides) if sides else None), "smaller side"
    else:
        size, what = {"brazilian": (spec.get("diameter"), "diameter D"),
                      "scb": (spec.get("radius"), "radius R")}[test]
    if not size or size >= SIZE_OVER_ELL_MIN * ell:
        return None
    return ("toughness mode: the specimen is too small for the material length l = (KIc/sigt)^2/pi "
            "= %.4g m: %s = %.4g m is %.2f l (want >= %g l; the non-local criterion averages the "
            "stress over 1.156 l = %.4g m, so the result measures the averaging radius, not the "
            "material): use a larger specimen or the paper mode (KIc none)"
            % (ell, what, size, size / ell, SIZE_OVER_ELL_MIN, 1.1562 * ell))
