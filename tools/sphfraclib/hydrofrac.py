"""Hydraulic fracture from a central notch: ``sphfrac run --test hydrofrac``.

The plate (side W, default 0.6 m) with a central horizontal notch of half-length a0 (a pair cut) is
filled at the rate Q through examples/hydrofrac/in.hydrofrac (fix sphfrac/fluid inject, toughness
mode, optional in-situ stress). The case directory gets hydrofrac.csv (p, crack volume, injected
volume, kinetic and elastic energy, crack half-length from the failed particles against time),
pressure.png, fracture.png (the fracture with the wet cluster) and summary.json.

Plane-strain LEFM references (E' = E/(1 - nu^2), sigma_n the in-situ stress normal to the crack,
compression positive), pure functions below (tests/python/test_hydrofrac_tool.py):

* breakdown of a crack of half-length a: p_c = sigma_n + K_Ic / (F sqrt(pi a)), F = 1 in an infinite
  plate, F = sqrt(sec(pi a / W)) (Feddersen) for the central crack in a plate of width W;
* Sneddon: V = 2 pi (p - sigma_n) a^2 / E', hence a = sqrt(E' V / (2 pi (p - sigma_n)));
* KGD, toughness-dominated, zero viscosity: a(V) = (E'^2 V^2 / (4 pi K_Ic^2))^(1/3),
  p(V) = sigma_n + (2 K_Ic^4 / (pi E' V))^(1/3), from V_c = 2 sqrt(pi) K_Ic a0^(3/2) / E' on.

The penny-shaped crack (3D) has the same set (penny_*): breakdown sigma_n + (K_Ic/2) sqrt(pi/R0),
Sneddon's V = 16 p_net R^3/(3 E') and R(V) = (3 E' V/(8 sqrt(pi) K_Ic))^(2/5).
"""

import math
import os
import sys
import time

import numpy as np

from . import __version__
from . import analysis as an
from . import lammps
from .caseparams import REPO
from .errors import AnalysisError, UsageError

TEST = "hydrofrac"
CSV = "hydrofrac.csv"
DUMP = "dump.hydrofrac.final.gz"
FISSURES = "hydrofrac.fissures"
DEFAULTS = {"width": 0.6, "nx": 60, "notch": 0.05}
#: the default rate fills the notch to its breakdown volume in this many P-wave transits of the plate
BREAKDOWN_TRANSITS = 10.0
#: the default run ends at this many times the critical crack volume V_c
VEND_OVER_VC = 4.0


def deck_path():
    return os.path.join(REPO, "examples", "hydrofrac", "in.hydrofrac")


# ---------------------------------------------------------------- formulas

def plane_strain_modulus(E, nu):
    return E / (1.0 - nu * nu)


def material_length(KIc, sigt):
    """Irwin's length l = (K_Ic / sigma_t)^2 / pi."""
    return (KIc / sigt) ** 2 / math.pi


def finite_width_factor(a, W):
    """Feddersen's sqrt(sec(pi a / W)) for a central crack of half-length a in a plate of width W
    (1 for W = None: infinite plate)."""
    if W is None:
        return 1.0
    if not 0 <= a < 0.5 * W:
        raise ValueError("crack half-length %g must lie in [0, W/2 = %g)" % (a, 0.5 * W))
    return math.sqrt(1.0 / math.cos(math.pi * a / W))


def breakdown_pressure(KIc, a, sigma_n=0.0, W=None):
    """p_c = sigma_n + K_Ic / (F sqrt(pi a))."""
    return sigma_n + KIc / (finite_width_factor(a, W) * math.sqrt(math.pi * a))


def sneddon_volume(p_net, a, Ep):
    """Volume (per unit thickness, both wings) of a 2D crack under the net pressure p_net."""
    return 2.0 * math.pi * p_net * a * a / Ep


def half_length_from_volume(V, p_net, Ep):
    """a = sqrt(E' V / (2 pi p_net)) (Sneddon inverted); NaN where p_net <= 0."""
    V, p_net = np.asarray(V, float), np.asarray(p_net, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.sqrt(Ep * V / (2.0 * math.pi * p_net))
    return np.where(p_net > 0, a, np.nan)


def critical_volume(KIc, a0, Ep):
    """V_c = 2 sqrt(pi) K_Ic a0^(3/2) / E': the crack volume at breakdown (infinite plate)."""
    return 2.0 * math.sqrt(math.pi) * KIc * a0 ** 1.5 / Ep


def kgd_half_length(V, KIc, Ep):
    """a(V) = (E'^2 V^2 / (4 pi K_Ic^2))^(1/3)."""
    return (Ep * Ep * np.asarray(V, float) ** 2 / (4.0 * math.pi * KIc * KIc)) ** (1.0 / 3.0)


def kgd_pressure(V, KIc, Ep, sigma_n=0.0):
    """p(V) = sigma_n + (2 K_Ic^4 / (pi E' V))^(1/3)."""
    return sigma_n + (2.0 * KIc ** 4 / (math.pi * Ep * np.asarray(V, float))) ** (1.0 / 3.0)


def default_storage(a0, Kf, Ep):
    """Storage volume 2 pi a0^2 K_f / E': the compliance of the well equals the notch's, which keeps
    the explicit volume-pressure coupling stable (doc/fix_sphfrac_fluid_inject.rst)."""
    return 2.0 * math.pi * a0 * a0 * Kf / Ep


# ---------------------------------------------------------------- penny-shaped crack (3D)
# Sneddon's disc of radius R under the net pressure p_net: opening w(r) = 8 p_net R sqrt(1 - r^2/R^2)
# / (pi E'), volume V = 16 p_net R^3 / (3 E'), K_I = 2 p_net sqrt(R / pi) (examples/hydrofrac/in.penny,
# in.penny_inject)

def penny_volume(p_net, R, Ep):
    """Sneddon's volume of a penny crack, 16 p_net R^3 / (3 E')."""
    return 16.0 * p_net * R ** 3 / (3.0 * Ep)


def penny_opening(r, p_net, R, Ep):
    """Sneddon's opening w(r) = 8 p_net R sqrt(1 - r^2/R^2) / (pi E'), 0 beyond the rim."""
    x = 1.0 - (np.asarray(r, float) / R) ** 2
    return 8.0 * p_net * R / (math.pi * Ep) * np.sqrt(np.clip(x, 0.0, None))


def penny_breakdown_pressure(KIc, R, sigma_n=0.0):
    """p_c = sigma_n + (K_Ic / 2) sqrt(pi / R)."""
    return sigma_n + 0.5 * KIc * math.sqrt(math.pi / R)


def penny_critical_volume(KIc, R0, Ep):
    """V_c = (8/3) sqrt(pi) K_Ic R0^(5/2) / E': the volume at breakdown (infinite body)."""
    return 8.0 / 3.0 * math.sqrt(math.pi) * KIc * R0 ** 2.5 / Ep


def penny_radius(V, KIc, Ep):
    """Toughness-dominated penny, zero viscosity: R(V) = (3 E' V / (8 sqrt(pi) K_Ic))^(2/5)."""
    return (3.0 * Ep * np.asarray(V, float) / (8.0 * math.sqrt(math.pi) * KIc)) ** 0.4


def penny_pressure(V, KIc, Ep, sigma_n=0.0):
    """p(V) = sigma_n + (pi^3 K_Ic^6 / (12 E' V))^(1/5)."""
    return sigma_n + (math.pi ** 3 * KIc ** 6 / (12.0 * Ep * np.asarray(V, float))) ** 0.2


def penny_radius_from_volume(V, p_net, Ep):
    """R = (3 E' V / (16 p_net))^(1/3) (Sneddon inverted); NaN where p_net <= 0."""
    V, p_net = np.asarray(V, float), np.asarray(p_net, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        R = np.cbrt(3.0 * Ep * V / (16.0 * p_net))
    return np.where(p_net > 0, R, np.nan)


def penny_storage(R0, Kf, Ep):
    """Storage volume 16 R0^3 K_f / (3 E'): the compliance of the well equals the disc notch's."""
    return 16.0 * R0 ** 3 * Kf / (3.0 * Ep)


# ---------------------------------------------------------------- settings

def material(allvars):
    g = lambda k, d: float(allvars.get(k, d))
    return {"E": g("E", 17e9), "nu": g("nu", 0.2), "rho": g("rho", 2600.0), "sigt": g("sigt", 1e6),
            "KIc": g("KIc", 0.3e6)}


def check_args(args):
    """Reject settings the test cannot run (clear messages)."""
    W = args.width if args.width is not None else DEFAULTS["width"]
    nx = args.nx if args.nx is not None else DEFAULTS["nx"]
    a0 = args.notch if args.notch is not None else DEFAULTS["notch"]
    if nx < 8 or nx % 2:
        raise UsageError("--nx must be even and >= 8 for --test hydrofrac (the notch lies between "
                         "the two middle particle rows), got %d" % nx)
    if not (W > 0 and math.isfinite(W)):
        raise UsageError("--width must be > 0, got %s" % W)
    if not (0 < a0 < 0.25 * W):
        raise UsageError("--notch A0 = %g m: the notch half-length must lie in (0, W/4 = %g m) so that "
                         "the crack can grow inside the plate" % (a0, 0.25 * W))
    if a0 < 2 * W / nx:
        raise UsageError("--notch A0 = %g m is shorter than two particle spacings (dx = %g m); use a "
                         "longer notch or a larger --nx" % (a0, W / nx))
    for name in ("rate", "fluid_modulus"):
        v = getattr(args, name, None)
        if v is not None and not (v > 0 and math.isfinite(v)):
            raise UsageError("--%s must be > 0, got %s" % (name.replace("_", "-"), v))
    if args.storage is not None and not (args.storage >= 0 and math.isfinite(args.storage)):
        raise UsageError("--storage must be >= 0 (0 = the default 2 pi a0^2 Kf/E'), got %s" % args.storage)
    if args.insitu is not None and not all(math.isfinite(v) and v >= 0 for v in args.insitu):
        raise UsageError("--insitu SXX SYY: compressive in-situ stresses, >= 0 (Pa), got %s %s"
                         % tuple(args.insitu))
    if getattr(args, "dim", 2) == 3:
        raise UsageError("--test hydrofrac runs the 2D plate only; the 3D penny-shaped fracture is the "
                         "deck examples/hydrofrac/in.penny_inject (build/lmp -in ... -var nR N; analysis "
                         "examples/hydrofrac/penny_inject_table.py)")
    for k in ("data", "flaw"):
        if getattr(args, k, None) is not None:
            raise UsageError("--%s does not apply to --test hydrofrac (the notch is its injected "
                             "fissure; natural fissures come from --fissure-list or --scheme)"
                             % k.replace("_", "-"))
    return W, nx, a0


def notch_segment(a0):
    return (-a0, 0.0, a0, 0.0)


def natural_fissures(args, W, nx):
    """The natural fissures of a case as segments (x1, y1, x2, y2) in plate-centred coordinates (the
    notch centre at the origin): a --scheme preset (other than intact) drawn by the fissure
    generator over the W x W plate with --seed, then the rows xc,yc,length,angle_deg of
    --fissure-list (plate-centred). Each must reach into the plate; [] without either option."""
    from .rocktests import preset_segments
    from .specimen import fissures2d
    segs = []
    scheme = getattr(args, "scheme", None)
    if scheme not in (None, "intact"):
        segs += [(x1 - 0.5 * W, y1 - 0.5 * W, x2 - 0.5 * W, y2 - 0.5 * W)
                 for x1, y1, x2, y2 in preset_segments(scheme, getattr(args, "seed", 1), nx, W, W,
                                                       getattr(args, "generator", None))]
    flist = getattr(args, "fissure_list", None)
    if flist:
        try:
            rows = fissures2d.read_fissure_list(flist)
        except fissures2d.UsageError as e:
            raise UsageError(str(e)) from None
        for n, xc, yc, length, angle in rows:
            if not all(math.isfinite(v) for v in (xc, yc, length, angle)) or length <= 0:
                raise UsageError("--fissure-list %s line %d: the fissure needs finite numbers and a "
                                 "length > 0, got %s,%s,%s,%s" % (flist, n, xc, yc, length, angle))
            seg = fissures2d.endpoints(xc, yc, length, angle)
            if fissures2d.clip_segment(*seg, -0.5 * W, 0.5 * W, -0.5 * W, 0.5 * W) is None:
                raise UsageError("--fissure-list %s line %d: the fissure (centre %g, %g, length %g) lies "
                                 "completely outside the plate [-%g, %g]^2 (hydrofrac: coordinates "
                                 "from the plate centre)" % (flist, n, xc, yc, length, 0.5 * W, 0.5 * W))
            segs.append(tuple(float(v) for v in seg))
    return segs


def fissure_file_text(a0, segs):
    """The fissure file of a case: the notch on line 1 (the injected fissure), then the natural ones."""
    lines = ["# hydrofrac: line 1 the notch (injected), then the natural fissures (x1 y1 x2 y2)"]
    for seg in [notch_segment(a0)] + list(segs):
        lines.append(" ".join("%.12g" % v for v in seg))
    return "\n".join(lines) + "\n"


def deck_variables(args, allvars):
    """The deck variables of a case: geometry, fluid, in-situ stress, the default rate, the stop
    volume and the time limit; returns (dvars, derived numbers)."""
    W, nx, a0 = check_args(args)
    m = material(allvars)
    Ep = plane_strain_modulus(m["E"], m["nu"])
    Kf = args.fluid_modulus if args.fluid_modulus is not None else float(allvars.get("Kf", 2.2e9))
    sxx, syy = args.insitu if args.insitu is not None else (0.0, 0.0)
    Vs = args.storage if args.storage else default_storage(a0, Kf, Ep)
    pc = breakdown_pressure(m["KIc"], a0, syy)
    Vc = critical_volume(m["KIc"], a0, Ep)
    cp = math.sqrt(m["E"] * (1 - m["nu"]) / (m["rho"] * (1 + m["nu"]) * (1 - 2 * m["nu"])))
    v_inj_breakdown = Vc + Vs * pc / Kf
    Q = args.rate if args.rate is not None else v_inj_breakdown / (BREAKDOWN_TRANSITS * W / cp)
    vend = float(allvars["vend"]) if "vend" in dict(args.var) else VEND_OVER_VC * Vc
    tmax = 2.0 * (vend + Vs * pc / Kf) / Q
    dvars = {"nx": str(nx), "W": repr(W), "a0": repr(a0), "Kf": repr(Kf), "Vs": repr(Vs),
             "Q": repr(Q), "vend": repr(vend), "tmax": repr(tmax), "Sxx": repr(sxx), "Syy": repr(syy),
             "dumpevery": str(args.dumpevery or 0)}
    segs = natural_fissures(args, W, nx)
    if segs:
        dvars["fissfile"] = FISSURES
        dvars["wetonly"] = "1"      # dry failures at the fissures must not stop the run
    derived = {"W": W, "nx": nx, "dx": W / nx, "a0": a0, "Ep": Ep, "Kf": Kf, "Vs": Vs, "Q": Q,
               "vend": vend, "tmax": tmax, "sxx": sxx, "syy": syy, "cp": cp, "material": m,
               "natural_fissures": segs, "friction": float(allvars.get("friction", 0.0))}
    return dvars, derived


# ---------------------------------------------------------------- analysis

def read_csv(path):
    try:
        data = np.genfromtxt(path, delimiter=",", names=True)
    except (OSError, ValueError) as e:
        raise AnalysisError("cannot read %s: %s" % (path, e)) from None
    if data.size < 2:
        raise AnalysisError("%s has fewer than two rows: the run ended at once" % path)
    return {k: np.atleast_1d(data[k]) for k in data.dtype.names}


def analyze(ts, d, dump=None):
    """Results of a run: breakdown, final state, the KGD comparison for V >= 2 V_c, quasi-static
    check. ts: columns of hydrofrac.csv; d: deck_variables' derived numbers."""
    m, Ep, a0, sn = d["material"], d["Ep"], d["a0"], d["syy"]
    KIc = m["KIc"]
    p, V, Vi = ts["p"], ts["V_crack"], ts["V_injected"]
    ip = int(np.argmax(p))
    failed = np.nonzero(ts["n_failed"] > 0)[0]
    pc_inf = breakdown_pressure(KIc, a0, sn)
    pc_fin = breakdown_pressure(KIc, a0, sn, d["W"])
    Vc = critical_volume(KIc, a0, Ep)
    a_vol = half_length_from_volume(V, p - sn, Ep)
    res = {
        "breakdown_pressure_Pa": float(p[ip]),
        "breakdown_time_s": float(ts["time"][ip]),
        "breakdown_crack_volume_m3": float(V[ip]),
        "breakdown_pressure_lefm_Pa": pc_inf,
        "breakdown_pressure_lefm_finite_plate_Pa": pc_fin,
        "breakdown_error": float(p[ip] / pc_inf - 1.0),
        "breakdown_error_finite_plate": float(p[ip] / pc_fin - 1.0),
        "pressure_at_first_failure_Pa": float(p[failed[0]]) if failed.size else None,
        "injected_volume_m3": float(Vi[-1]),
        "crack_volume_m3": float(V[-1]),
        "final_pressure_Pa": float(p[-1]),
        "final_half_length_m": float(a_vol[-1]),
        "final_half_length_failed_m": float(ts["a_failed"][-1]),
        "critical_volume_m3": Vc,
        "material_length_m": material_length(KIc, m["sigt"]),
        "notch_over_material_length": a0 / material_length(KIc, m["sigt"]),
        "n_failed": int(ts["n_failed"][-1]),
        "n_wet": int(ts["n_wet"][-1]),
        "passed_breakdown": bool(failed.size and V[-1] >= 2 * Vc),
    }
    sel = (V >= 2 * Vc) & np.isfinite(a_vol)
    if sel.any():
        aK = kgd_half_length(V[sel], KIc, Ep)
        pK = kgd_pressure(V[sel], KIc, Ep, sn)
        ea = a_vol[sel] / aK - 1.0
        ep = (p[sel] - sn) / (pK - sn) - 1.0
        ef = ts["a_failed"][sel] / aK - 1.0
        res["kgd"] = {"n_samples": int(sel.sum()), "V_range_m3": [float(V[sel][0]), float(V[sel][-1])],
                      "half_length_volume_error_max": float(np.max(np.abs(ea))),
                      "half_length_volume_error_mean": float(np.mean(ea)),
                      "net_pressure_error_max": float(np.max(np.abs(ep))),
                      "net_pressure_error_mean": float(np.mean(ep)),
                      "half_length_failed_error_mean": float(np.mean(ef)),
                      "final_half_length_kgd_m": float(aK[-1]), "final_pressure_kgd_Pa": float(pK[-1])}
    else:
        res["kgd"] = None
    el = ts["elastic"]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(el > 0, ts["ke"] / el, np.nan)
    r_after = r[ip:] if np.isfinite(r[ip:]).any() else r
    res["ke_over_elastic_max"] = float(np.nanmax(r_after)) if np.isfinite(r_after).any() else None
    res["ke_over_elastic_max_before_breakdown"] = (float(np.nanmax(r[:ip + 1]))
                                                   if np.isfinite(r[:ip + 1]).any() else None)
    if dump is not None:
        c = dump["columns"]
        res["n_wet_dump"] = int(np.sum(c["f_fluid"] > 0)) if "f_fluid" in c else None
    return res


# ---------------------------------------------------------------- natural fissures

#: a crossing: failed particles on the far side of the fissure this far (in spacings) from it
CROSS_DEPTH_DX = 2.5
#: a direct crossing starts within this many spacings of the intersection along the fissure
CROSS_OFFSET_DX = 3.0
#: reached: a failed particle on the near side within this many spacings of the fissure
REACH_DX = 2.0
#: a fissure is dilated (the fluid opened it) where its mean opening is this fraction of the notch's
OPEN_FRACTION = 0.1
OUTCOMES = ("crossed", "crossed_offset", "turned", "arrested", "not_reached")


def segment_frame(seg):
    """(p1, unit tangent t, unit normal n, length) of a segment (x1, y1, x2, y2)."""
    p1 = np.array(seg[:2], float)
    d = np.array(seg[2:], float) - p1
    L = float(np.hypot(*d))
    if not L > 0:
        raise ValueError("segment %s has zero length" % (seg,))
    t = d / L
    return p1, t, np.array([-t[1], t[0]]), L


def segment_opening(x0, y0, ux, uy, seg, dx, intact=None):
    """Opening profile of a cut along a segment from the particle displacements: in bins of one
    spacing along it (one spacing from its ends excluded), the mean normal displacement of the
    particles within one spacing on the positive side minus that on the negative side (the opening
    of the cut plus the strain of about a spacing of rock). Returns (t of the bin centres from p1,
    opening); bins without particles on both sides are left out. intact: a mask of the particles
    that count (failed particles carry no stress and may have moved away from the cut on their own).
    """
    p1, t, n, L = segment_frame(seg)
    rx, ry = np.asarray(x0, float) - p1[0], np.asarray(y0, float) - p1[1]
    tc = rx * t[0] + ry * t[1]
    sc = rx * n[0] + ry * n[1]
    un = np.asarray(ux, float) * n[0] + np.asarray(uy, float) * n[1]
    nb = int(math.floor((L - 2 * dx) / dx))
    if nb < 1:
        return np.zeros(0), np.zeros(0)
    edges = dx + dx * np.arange(nb + 1)
    near = (np.abs(sc) <= dx) & (tc >= edges[0]) & (tc < edges[-1])
    if intact is not None:
        near &= np.asarray(intact, bool)
    b = np.floor((tc[near] - dx) / dx).astype(int)
    pos = sc[near] > 0
    out_t, out_w = [], []
    for k in range(nb):
        sel = b == k
        hi, lo = sel & pos, sel & ~pos
        if hi.any() and lo.any():
            out_t.append(0.5 * (edges[k] + edges[k + 1]))
            out_w.append(float(un[near][hi].mean() - un[near][lo].mean()))
    return np.array(out_t), np.array(out_w)


def path_intersection(seg, a0):
    """Where a segment crosses the notch's line y = 0 beyond a notch tip (|x| > a0): (x, wing
    +1 / -1), or None (parallel to it, or crossing it on the notch or not at all)."""
    x1, y1, x2, y2 = seg
    if y1 == y2 or (y1 > 0) == (y2 > 0) and y1 != 0 and y2 != 0:
        return None
    xi = x1 + (x2 - x1) * (0.0 - y1) / (y2 - y1)
    if abs(xi) <= a0:
        return None
    return xi, (1 if xi > 0 else -1)


def classify_interaction(x0, y0, failed, seg, a0, dx, opened):
    """Outcome of the fracture wing meeting a natural fissure that crosses its path (y = 0 beyond
    a notch tip), from the failed particles (initial positions) at the end of a run:

    * crossed: failed particles beyond the fissure (on the side away from the notch centre) reach
      CROSS_DEPTH_DX spacings from it, and the far-side crack starts (its failed particle nearest the
      fissure) within CROSS_OFFSET_DX spacings of the intersection;
    * turned: not crossed directly, and the fracture went into the fissure: the fluid dilated it
      (opened: the caller's test of its opening), or a far-side crack starts within CROSS_OFFSET_DX
      spacings of an end of the fissure (tip_branch: the fracture re-initiated at the fissure's end);
    * crossed_offset: a far-side crack as for crossed, starting elsewhere along a fissure that the
      fluid did not dilate;
    * arrested: not crossed, not dilated, and the wing reached the fissure (a failed particle on the
      near side within REACH_DX spacings of it);
    * not_reached: none of these.

    Returns a dict: outcome, wing, intersection [x, 0], far_depth_m (largest distance of a far-side
    failed particle from the fissure, 0 if none), far_offset_m (along the fissure from the
    intersection to the start of the far-side crack, None if none), n_far, reached (or dilated),
    failed_near (a failed particle within REACH_DX spacings on the near side: the fracture itself got
    there, not only the fluid), opened, tip_branch; None where the fissure does not cross the path."""
    hit = path_intersection(seg, a0)
    if hit is None:
        return None
    xi, wing = hit
    p1, t, n, L = segment_frame(seg)
    if n[0] * xi < 0:
        n = -n                          # the normal points away from the notch centre
    rx, ry = np.asarray(x0, float) - xi, np.asarray(y0, float)
    sc = rx * n[0] + ry * n[1]
    tc = rx * t[0] + ry * t[1]
    failed = np.asarray(failed, bool)
    wing_side = np.asarray(x0, float) * wing > a0
    far = failed & wing_side & (sc > 0)
    far_depth = float(sc[far].max()) if far.any() else 0.0
    far_offset = None
    if far.any():
        k = np.argmin(np.where(far, sc, np.inf))
        far_offset = float(abs(tc[k]))
    reached = bool(np.any(failed & wing_side & (sc < 0) & (sc >= -REACH_DX * dx)
                          & (np.abs(tc) <= 0.5 * L + dx)))
    crossed = far_depth >= CROSS_DEPTH_DX * dx
    p_i = np.array([xi, 0.0])
    ends = [float(abs((p1 - p_i) @ t)), float(abs((p1 + L * t - p_i) @ t))]
    tip_branch = bool(crossed and min(abs(far_offset - e) for e in ends) <= CROSS_OFFSET_DX * dx)
    if crossed and far_offset <= CROSS_OFFSET_DX * dx:
        outcome = "crossed"
    elif opened or tip_branch:
        outcome = "turned"
    elif crossed:
        outcome = "crossed_offset"
    elif reached:
        outcome = "arrested"
    else:
        outcome = "not_reached"
    return {"outcome": outcome, "wing": wing, "intersection": [float(xi), 0.0], "far_depth_m": far_depth,
            "far_offset_m": far_offset, "n_far": int(far.sum()), "reached": bool(reached or opened),
            "failed_near": reached, "opened": bool(opened), "tip_branch": tip_branch}


def analyze_fissures(dump, d):
    """Per natural fissure: its mean and largest opening (segment_opening), whether the fluid
    dilated it (mean opening >= OPEN_FRACTION of the notch's, measured the same way), and the
    outcome of the wing that meets it (classify_interaction; None off the path). Also the notch's
    mean opening."""
    c = dump["columns"]
    x0, y0 = c["f_x0[1]"], c["f_x0[2]"]
    ux, uy = c["x"] - x0, c["y"] - y0
    failed = c["i_mode"].astype(int) >= an.MODE_TENSILE
    dx, a0 = d["dx"], d["a0"]
    _, wn = segment_opening(x0, y0, ux, uy, notch_segment(a0), dx, ~failed)
    w_notch = float(np.mean(wn)) if wn.size else float("nan")
    out = []
    for seg in d["natural_fissures"]:
        tt, w = segment_opening(x0, y0, ux, uy, seg, dx, ~failed)
        wm = float(np.mean(w)) if w.size else None
        opened = bool(wm is not None and w_notch > 0 and wm >= OPEN_FRACTION * w_notch)
        rec = {"segment": [float(v) for v in seg], "opening_mean_m": wm,
               "opening_max_m": float(np.max(w)) if w.size else None, "dilated": opened,
               "interaction": classify_interaction(x0, y0, failed, seg, a0, dx, opened)}
        out.append(rec)
    return {"notch_opening_mean_m": w_notch, "fissures": out,
            "outcomes": [f["interaction"]["outcome"] for f in out if f["interaction"]],
            "n_dilated": int(sum(f["dilated"] for f in out))}


# ---------------------------------------------------------------- pictures

def plot_pressure(out, ts, d, res, title):
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    m, Ep, sn = d["material"], d["Ep"], d["syy"]
    fig = Figure(figsize=(10, 3.6))
    FigureCanvasAgg(fig)
    ax1, ax2, ax3 = fig.add_subplot(131), fig.add_subplot(132), fig.add_subplot(133)
    t = ts["time"] * 1e3
    ax1.plot(t, ts["p"] * 1e-6, "k-", lw=1, label="p")
    ax1.axhline(res["breakdown_pressure_lefm_Pa"] * 1e-6, color="r", ls="--", lw=0.8,
                label=r"$\sigma_n + K_{Ic}/\sqrt{\pi a_0}$")
    ax1.set_xlabel("t [ms]")
    ax1.set_ylabel("p [MPa]")
    ax1b = ax1.twinx()
    ax1b.plot(t, ts["V_injected"] * 1e6, "b-", lw=0.8)
    ax1b.plot(t, ts["V_crack"] * 1e6, "b:", lw=0.8)
    ax1b.set_ylabel(r"$V_{inj}$ (solid), $V_{crack}$ (dotted) [mm$^2$]", color="b", fontsize=7)
    ax1.legend(fontsize=6, loc="upper left")
    V = ts["V_crack"]
    Vc = res["critical_volume_m3"]
    Vg = np.linspace(max(Vc, 1e-30), max(V.max(), 2 * Vc), 100)
    ax2.plot(V / Vc, ts["p"] * 1e-6, "k-", lw=1, label="SPH")
    ax2.plot(Vg / Vc, kgd_pressure(Vg, m["KIc"], Ep, sn) * 1e-6, "r--", lw=0.8, label="KGD p(V)")
    ax2.axvline(2.0, color="0.6", lw=0.5)
    ax2.set_xlabel(r"$V_{crack}/V_c$")
    ax2.set_ylabel("p [MPa]")
    ax2.legend(fontsize=6)
    a_vol = half_length_from_volume(V, ts["p"] - sn, Ep)
    ax3.plot(V / Vc, a_vol, "k-", lw=1, label=r"$\sqrt{E'V/(2\pi p_{net})}$")
    ax3.plot(V / Vc, ts["a_failed"], "g-", lw=0.8, label="failed particles")
    ax3.plot(Vg / Vc, kgd_half_length(Vg, m["KIc"], Ep), "r--", lw=0.8, label="KGD a(V)")
    ax3.axvline(2.0, color="0.6", lw=0.5)
    ax3.set_xlabel(r"$V_{crack}/V_c$")
    ax3.set_ylabel("a [m]")
    ax3.legend(fontsize=6)
    fig.suptitle(title, fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    p = os.path.join(out, "pressure.png")
    fig.savefig(p, dpi=110)
    return p


def plot_fracture(out, dump, d, title):
    """The fracture on the initial positions: intact grey, wet failed particles blue (the injected
    cluster), dry failed red, the notch a black line."""
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    c = dump["columns"]
    x, y = c["f_x0[1]"], c["f_x0[2]"]
    mode = c["i_mode"].astype(int)
    wet = c["f_fluid"] > 0 if "f_fluid" in c else np.zeros(x.size, bool)
    failed = mode >= an.MODE_TENSILE
    fig = Figure(figsize=(5, 5.3))
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0.1, 0.08, 0.85, 0.8])
    ax.set_aspect("equal")
    s = max(0.5, (300.0 / d["nx"]) ** 2 * 0.5)
    ax.scatter(x[~failed], y[~failed], s=s, c="0.85", marker="s", linewidths=0)
    ax.scatter(x[failed & ~wet], y[failed & ~wet], s=s, c="r", marker="s", linewidths=0,
               label="failed, dry (%d)" % np.sum(failed & ~wet))
    ax.scatter(x[failed & wet], y[failed & wet], s=s, c="b", marker="s", linewidths=0,
               label="failed, wet cluster (%d)" % np.sum(failed & wet))
    ax.plot([-d["a0"], d["a0"]], [0, 0], "k-", lw=1.5, label="notch")
    for k, seg in enumerate(d.get("natural_fissures") or []):
        ax.plot([seg[0], seg[2]], [seg[1], seg[3]], "-", color="darkorange", lw=0.8,
                label="natural fissures (%d)" % len(d["natural_fissures"]) if k == 0 else None)
    ax.legend(fontsize=6, loc="upper right")
    ax.tick_params(labelsize=6)
    ax.set_title(title, fontsize=7)
    p = os.path.join(out, "fracture.png")
    fig.savefig(p, dpi=120)
    return p


# ---------------------------------------------------------------- one case

def headline(s):
    t = "breakdown %.4g MPa (LEFM %.4g, finite plate %.4g)" % (
        s["breakdown_pressure_Pa"] * 1e-6, s["breakdown_pressure_lefm_Pa"] * 1e-6,
        s["breakdown_pressure_lefm_finite_plate_Pa"] * 1e-6)
    t += ", V_inj %.3g m^2, a %.3g m (failed %.3g m)" % (s["injected_volume_m3"], s["final_half_length_m"],
                                                        s["final_half_length_failed_m"])
    return t


def run_case(args, out, progress=True, command=None):
    """Run one hydrofrac case in out; returns summary.json's dict."""
    t_start = time.time()
    out = os.path.abspath(out)
    deck = deck_path()
    lmp = lammps.find_lmp(args.lmp)
    prefix = lammps.mpi_prefix(args.np, args.mpirun)
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        if f in ("summary.json", CSV, "log.lammps", "lammps.screen", "pressure.png", "fracture.png",
                 "notch.fissures", FISSURES) or (f.startswith("dump.hydrofrac.") and f.endswith(".gz")):
            os.unlink(os.path.join(out, f))
    defaults = lammps.deck_defaults(deck)
    allvars = dict(defaults)
    allvars.update(dict(args.var))
    for k in ("nx", "W", "a0", "Kf", "Vs", "Q", "Sxx", "Syy", "tmax", "fissfile", "wetonly"):
        if k in dict(args.var):
            raise UsageError("--var %s is set by sphfrac run --test hydrofrac (use its options: --nx, "
                             "--width, --notch, --fluid-modulus, --storage, --rate, --insitu)" % k)
    dvars, d = deck_variables(args, allvars)
    if d["natural_fissures"]:
        with open(os.path.join(out, FISSURES), "w") as fh:
            fh.write(fissure_file_text(d["a0"], d["natural_fissures"]))
    for k, v in args.var:
        dvars[k] = v
    allvars.update(dvars)
    cmd, cmd_str = lammps.lammps_command(prefix, lmp, deck, dvars)
    prog = lammps.Progress(os.path.basename(out), 1.0, 0.5, enabled=False)
    cfg = {"test": TEST, "nx": d["nx"], "command": lammps.portable_argv(command, out)}
    warnings = []
    done, lmp_wall = lammps.run_deck(cmd, cmd_str, out, prog,
                                     lambda why: lammps.mark_interrupted(out, cfg, why), warnings,
                                     sys.stderr)
    ts = read_csv(os.path.join(out, CSV))
    dump = an.read_dump(os.path.join(out, DUMP))
    res = analyze(ts, d, dump)
    if not res["passed_breakdown"]:
        w = ("the crack volume stayed below 2 V_c (no KGD stage): raise vend or tmax (--var vend, "
             "--rate)")
        warnings.append(w)
        sys.stderr.write("sphfrac run: WARNING: %s\n" % w)
    summ = {"tool": "sphfrac run %s" % __version__, "status": "ok", "test": TEST, "nx": d["nx"],
            "np": args.np, "warnings": warnings,
            "specimen": {"width_m": d["W"], "dx_m": d["dx"], "notch_half_length_m": d["a0"],
                         "natoms": d["nx"] * d["nx"]},
            "fluid": {"rate_m2_per_s": d["Q"], "modulus_Pa": d["Kf"], "storage_m2": d["Vs"],
                      "stop_crack_volume_m3": d["vend"], "time_limit_s": d["tmax"]},
            "insitu_Pa": {"sxx": d["sxx"], "syy": d["syy"]}, "material": d["material"],
            "plane_strain_modulus_Pa": d["Ep"]}
    summ.update(res)
    summ["face_friction"] = d["friction"]
    summ["n_wet_fissures"] = int(ts["n_wet_fissures"][-1]) if "n_wet_fissures" in ts else None
    if d["natural_fissures"]:
        summ["natural_fissures"] = {"scheme": getattr(args, "scheme", None),
                                    "seed": getattr(args, "seed", None)
                                    if getattr(args, "scheme", None) not in (None, "intact") else None,
                                    "fissure_list": getattr(args, "fissure_list", None),
                                    "number": len(d["natural_fissures"]), "fissure_file": FISSURES}
        summ["natural_fissures"].update(analyze_fissures(dump, d))
    summ.update(lammps.run_keys(done, cmd, lmp, deck, prefix, out, args.lmp, args.mpirun, args.var, allvars,
                                lmp_wall, command))
    title = "hydrofrac, nx %d, a0 %g m:\n%s" % (d["nx"], d["a0"], headline(summ))
    files = [plot_pressure(out, ts, d, res, title), plot_fracture(out, dump, d, title)]
    summ["images"] = [os.path.basename(p) for p in files]
    summ["wall_time_s"] = time.time() - t_start
    lammps.write_json(os.path.join(out, "summary.json"), summ)
    return summ
