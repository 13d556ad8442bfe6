"""The standard rock tests: ``sphfrac run --test brazilian|ucs|scb`` and ``sphfrac specimen``.

* Brazilian disc (ISRM suggested method for the indirect tensile strength): a disc of diameter D
  between two flat platens; sigma_t = 2 P / (pi D t) at the peak load P (t = 1 m in 2D), with the
  Hondros factor for the measured contact width reported beside it.
* Uniaxial compression (UCS): a prism between two frictionless platens; UCS = peak stress, E = slope
  of the stress against the gauge strain over [0.2, 0.6] of the peak, tensile / shear counts, and for
  a single flaw the first failures at its tips and the direction of the wing cracks.
* Semi-circular bend (SCB, ISRM suggested method for the mode-I toughness, Kuruppu et al. 2014):
  K_Ic = Y' P sqrt(pi a) / (2 R t) with the ISRM fit of Y'.

Each case runs examples/<test>/in.<test> in its directory (like ``sphfrac run``) and writes
specimen(.fissures), load.csv, dump.<test>.final.gz, load.png, pattern.png, summary.json.
The formulas are pure functions below (unit tested in tests/python/test_rocktests.py).
"""

import math
import os
import sys
import time
import types

import numpy as np

from . import __version__
from . import analysis as an
from .faces import summary_keys as face_summary_keys
from .hetero import summary_keys as hetero_summary_keys
from .specimen import rocktest as sp
from . import casesettings
from . import engine
from .specimen import fissures2d as fissures
from .lcg import LCG
from . import lammps
from .caseparams import (  # noqa: F401
    TESTS, TOOLS_DIR, REPO, SPECIMEN, DEFAULTS, RAMP_TRANSITS, deck_path, input_toughness,
    SIZE_OVER_ELL_MIN, small_specimen_warning)
from .errors import AnalysisError, Interrupted, NoPeak, RunError, UsageError  # noqa: F401


# ---------------------------------------------------------------- formulas

def brazilian_strength(load, diameter, thickness=1.0):
    """ISRM indirect tensile strength 2 P / (pi D t)."""
    return 2.0 * load / (math.pi * diameter * thickness)


def hondros_factor(alpha):
    """Ratio of the tensile stress at the disc centre under a uniform radial pressure over the arcs
    +-alpha (rad) at both ends (Hondros 1959) to the point-load value 2P/(pi D t):
    (sin 2 alpha - alpha) / alpha, with P the resultant of the pressure.  1 for alpha -> 0."""
    if alpha < 0 or alpha >= 0.5 * math.pi:
        raise ValueError("half loading angle alpha must lie in [0, pi/2), got %r" % alpha)
    if alpha < 1e-8:
        return 1.0
    return (math.sin(2.0 * alpha) - alpha) / alpha


def ucs_mohr_coulomb(cohesion, phi_deg):
    """Uniaxial compressive strength of Mohr-Coulomb: 2 c cos(phi) / (1 - sin(phi))."""
    p = math.radians(phi_deg)
    return 2.0 * cohesion * math.cos(p) / (1.0 - math.sin(p))


#: validity range of the ISRM fit of Y' (Kuruppu et al. 2014): 0.5 <= s/R <= 0.8, 0.2 <= a/R <= 0.6
SCB_SR_RANGE = (0.5, 0.8)
SCB_BETA_RANGE = (0.2, 0.6)


def scb_geometry_factor(span_ratio, beta, strict=True):
    """Normalised stress intensity factor Y' of the straight-notched SCB specimen (ISRM suggested
    method, Kuruppu et al. 2014, Eq. 3): Y' = -1.297 + 9.516 (s/R) - (0.47 + 16.457 (s/R)) beta
    + (1.071 + 34.401 (s/R)) beta^2, beta = a/R, s = half the support span."""
    if strict:
        if not (SCB_SR_RANGE[0] - 1e-12 <= span_ratio <= SCB_SR_RANGE[1] + 1e-12):
            raise ValueError("s/R = %g outside the range of the ISRM fit [%g, %g]"
                             % (span_ratio, SCB_SR_RANGE[0], SCB_SR_RANGE[1]))
        if not (SCB_BETA_RANGE[0] - 1e-12 <= beta <= SCB_BETA_RANGE[1] + 1e-12):
            raise ValueError("a/R = %g outside the range of the ISRM fit [%g, %g]"
                             % (beta, SCB_BETA_RANGE[0], SCB_BETA_RANGE[1]))
    sr = span_ratio
    return -1.297 + 9.516 * sr - (0.47 + 16.457 * sr) * beta + (1.071 + 34.401 * sr) * beta * beta


def scb_toughness(load, radius, notch, span, thickness=1.0):
    """K_Ic = Y' P sqrt(pi a) / (2 R t) (ISRM SCB)."""
    y = scb_geometry_factor(span / radius, notch / radius)
    return y * load * math.sqrt(math.pi * notch) / (2.0 * radius * thickness)


def principal_direction_deg(x, y):
    """Angle (deg, 0..90) between the principal axis of the points and the y axis; NaN if < 3."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 3:
        return float("nan")
    c = np.cov(np.vstack([x - x.mean(), y - y.mean()]))
    w, v = np.linalg.eigh(c)
    d = v[:, np.argmax(w)]
    return float(math.degrees(math.acos(min(1.0, abs(d[1])))))


# ---------------------------------------------------------------- specimens


def preset_segments(scheme, seed, nx, width, height, generator=None):
    """The fissure segments (x1, y1, x2, y2) of a preset drawn by the fissure generator over the
    width x height specimen (origin at its lower left corner), as 'sphfrac fissures' draws them."""
    params = {"preset": scheme, "seed": int(seed), "nx": int(nx),
              "width": float(width), "height": float(height), "output": "unused"}
    if generator:
        params["generator"] = generator
    try:
        cfg = fissures.config(**params)
        rng = LCG(cfg["a"], cfg["c"], cfg["M"], cfg["seed"], name=cfg["generator"])
        kept, _ = fissures.generate(cfg, rng)
    except (fissures.UsageError, fissures.GenerationError) as e:
        raise UsageError("fissure preset %s: %s" % (scheme, e)) from None
    return [f.seg for f in kept]


def _fissure_segments(args, width, height, nx, outline=None):
    """Segments of a --scheme preset (generated over the width x height specimen by the fissure
    generator), --fissure-list (each row must reach into the specimen `outline`, the info of
    specimens.disc / rectangle / semidisc) and --flaw."""
    segs = []
    if args.scheme and args.scheme != "intact":
        segs += preset_segments(args.scheme, args.seed, nx, width, height, getattr(args, "generator", None))
    if getattr(args, "fissure_list", None):
        # the same CSV rows as 'sphfrac fissures --fissure-list' (xc,yc,length,angle_deg)
        try:
            rows = fissures.read_fissure_list(args.fissure_list)
        except fissures.UsageError as e:
            raise UsageError(str(e)) from None
        dup = fissures.duplicate_rows_warning(rows, args.fissure_list)
        if dup:
            sys.stderr.write("sphfrac: warning: %s\n" % dup)
        for n, xc, yc, length, angle in rows:
            seg = fissures.endpoints(xc, yc, length, angle)
            if outline is not None and not sp.segment_in_specimen(outline, seg):
                raise UsageError("--fissure-list %s line %d: the fissure (centre %s, %s, length %s) "
                                 "lies completely outside %s"
                                 % (args.fissure_list, n, sp.fmt(xc), sp.fmt(yc), sp.fmt(length),
                                    sp.outline_text(outline)))
            segs.append(seg)
    if getattr(args, "flaw", None):
        length, angle = args.flaw
        segs.append(sp.centred_flaw(0.5 * width, 0.5 * height, length, angle))
    return segs


def build_specimen(test, args, path):
    """Write the specimen of `test` to path (+ .fissures); returns its description (dict)."""
    d = DEFAULTS[test]
    nx = args.nx if args.nx is not None else d["nx"]
    try:
        if test == "brazilian":
            D = args.diameter or d["diameter"]
            fa = d["flat_angle"] if args.flat_angle is None else args.flat_angle
            x, y, info = sp.disc(D, nx, fa, lattice_angle_of(args))
            segs = _fissure_segments(args, D, D, nx, info) if args.fissure_list else []
        elif test == "ucs":
            W = args.width or d["width"]
            H = args.height or d["height"]
            x, y, info = sp.rectangle(W, H, nx)
            segs = _fissure_segments(args, W, H, nx, info)
            if args.flaw:
                info["flaw"] = list(segs[-1])
        else:
            R = args.radius or d["radius"]
            a = args.notch if args.notch is not None else d["notch_ratio"] * R
            x, y, info = sp.semidisc(R, nx, a)
            segs = [info["notch"]] + (_fissure_segments(args, 2 * R, R, nx, info) if args.fissure_list else [])
            s = args.span if args.span is not None else d["span_ratio"] * R
            info["span"] = s
            info["roller_radius"] = args.roller if args.roller is not None else d["roller_ratio"] * R
        # the SCB notch runs between two particle columns: a sharp cut (pairs across it do not
        # interact) without failed particles, so fissure particles only within dx/4 of a segment
        fw = 0.25 * info["dx"] if test == "scb" else None
        if test == "brazilian":
            fw = brazilian_fissure_width(args)
        nfp = sp.write_specimen(path, x, y, info["dx"], args.rho, segs, fissure_width=fw,
                                header=["test=%s nx=%d" % (test, nx)])
    except sp.SpecimenError as e:
        raise UsageError(str(e)) from None
    info.update(natoms=int(x.size), nfissures=len(segs), nfissure_particles=nfp,
                segments=[list(s) for s in segs])
    return info


#: largest SCB roller radius over R: the ISRM formula assumes line loads at the rollers
SCB_ROLLER_MAX = 0.25


def check_scb_rollers(R, s, r):
    """Refuse SCB rollers for which the ISRM formula does not apply: the support rollers (radius r
    at +-s) must not overlap each other or reach the notch mouth at the centre (r < s), must lie
    under the flat face (s + r <= R, not past the corners of the half disc), and must be small
    against R (r <= 0.25 R: the formula assumes line loads; the default is 0.1 R)."""
    if r >= s:
        raise UsageError("--roller %g m: the support rollers at +-s = +-%g m overlap each other and "
                         "the notch mouth between them (roller radius must be < s; the ISRM formula "
                         "assumes two separate line supports)" % (r, s))
    if s + r > R * (1 + 1e-9):
        raise UsageError("--roller %g m with --span %g m: the support rollers reach past the corners of "
                         "the half disc (s + roller = %g m > R = %g m); allowed s + roller <= R"
                         % (r, s, s + r, R))
    if r > SCB_ROLLER_MAX * R * (1 + 1e-9):
        raise UsageError("--roller %g m is %.3g R: the ISRM formula assumes line loads, allowed roller "
                         "radius <= %g R = %g m (default 0.1 R)" % (r, r / R, SCB_ROLLER_MAX, SCB_ROLLER_MAX * R))


#: how the Brazilian disc is loaded (--loading): contact platens (the default) or rigid grips
LOADINGS = ("platens", "grips")
#: depth of the grip layer below each flat, in particle spacings (the deck's gripdepth)
GRIP_DEPTH = 2


def brazilian_fissure_width(args):
    """--fissure-width of a brazilian --fissure-list crack: None (auto: dx/2, as the rock tests
    draw fissures) or the given width [m] (0: the crack is its pair cut alone)."""
    fw = getattr(args, "fissure_width", None)
    if fw is None or str(fw).strip().lower() == "auto":
        return None
    return float(fw)


def lattice_angle_of(args):
    a = getattr(args, "lattice_angle", None)
    return 0.0 if a is None else float(a)


def loading_of(args):
    return getattr(args, "loading", None) or LOADINGS[0]


def check_brazilian_loading(args):
    """--lattice-angle and --loading of --test brazilian (clear messages)."""
    a = getattr(args, "lattice_angle", None)
    lo, hi = sp.LATTICE_ANGLE_RANGE
    if a is not None and not (math.isfinite(a) and lo <= a < hi):
        raise UsageError("--lattice-angle must lie in [0, 90) degrees (a square lattice repeats "
                         "every 90 degrees), got %s" % a)
    loading = loading_of(args)
    if loading not in LOADINGS:
        raise UsageError("--loading %s: allowed %s" % (loading, ", ".join(LOADINGS)))
    if lattice_angle_of(args) != 0.0 and loading == "platens":
        raise UsageError("--lattice-angle %g with --loading platens: on a rotated lattice the "
                         "outermost particles of a flat form a staircase that the platens press "
                         "on single particles (the flats crush before the disc splits); use "
                         "--loading grips" % a)
    fa = DEFAULTS["brazilian"]["flat_angle"] if args.flat_angle is None else args.flat_angle
    if loading == "grips" and not fa > 0:
        raise UsageError("--loading grips needs flats to grip: --flat-angle must be > 0, got %s" % fa)


def check_args(test, args):
    """Reject options that do not apply to the test (clear messages)."""
    own = {"brazilian": ("diameter", "flat_angle", "lattice_angle", "loading"),
           "ucs": ("width", "height", "flaw"),
           "scb": ("radius", "notch", "span", "roller")}
    for t, names in own.items():
        if t == test:
            continue
        for n in names:
            if getattr(args, n, None) is not None:
                raise UsageError("--%s applies to --test %s only" % (n.replace("_", "-"), t))
    scheme = getattr(args, "scheme", None)
    if test != "ucs" and scheme not in (None, "intact"):
        raise UsageError("fissure presets are defined on a rectangular plate: --scheme %s applies "
                         "to --test ucs (or tension) only; use --fissure-list for the %s specimen"
                         % (args.scheme, test))
    if args.nx is not None and args.nx < (16 if test == "scb" else 8):
        raise UsageError("--nx must be >= %d for --test %s, got %d"
                         % (16 if test == "scb" else 8, test, args.nx))
    for n in ("diameter", "width", "height", "radius", "roller"):
        v = getattr(args, n, None)
        if v is not None and not (v > 0 and math.isfinite(v)):
            raise UsageError("--%s must be > 0, got %s" % (n, v))
    if test == "scb":
        R = args.radius or DEFAULTS["scb"]["radius"]
        a = args.notch if args.notch is not None else DEFAULTS["scb"]["notch_ratio"] * R
        s = args.span if args.span is not None else DEFAULTS["scb"]["span_ratio"] * R
        if not (SCB_BETA_RANGE[0] - 1e-9 <= a / R <= SCB_BETA_RANGE[1] + 1e-9):
            raise UsageError("--notch a = %g m gives a/R = %.3g outside the ISRM range [0.2, 0.6]" % (a, a / R))
        if not (SCB_SR_RANGE[0] - 1e-9 <= s / R <= SCB_SR_RANGE[1] + 1e-9):
            raise UsageError("--span s = %g m gives s/R = %.3g outside the ISRM range [0.5, 0.8]" % (s, s / R))
        check_scb_rollers(R, s, args.roller if args.roller is not None
                          else DEFAULTS["scb"]["roller_ratio"] * R)
    if test == "brazilian" and args.flat_angle is not None and not (0 <= args.flat_angle < 60):
        raise UsageError("--flat-angle must lie in [0, 60) degrees, got %s" % args.flat_angle)
    if test == "brazilian":
        check_brazilian_loading(args)
    if getattr(args, "flaw", None) is not None and not (args.flaw[0] > 0):
        raise UsageError("--flaw LENGTH ANGLE: the length must be > 0, got %s" % args.flaw[0])


# ---------------------------------------------------------------- analysis

def read_atoms(path):
    """{id: (x, y)} initial positions from a data file written by write_specimen."""
    pos = {}
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("Atoms"))
    for l in lines[k + 2:]:
        t = l.split()
        if not t:
            break
        pos[int(t[0])] = (float(t[2]), float(t[3]))
    return pos


def failure_table(dump, pos):
    """Arrays (id, mode, tfail, x0, y0) of the particles failed during the run, ordered by time."""
    c = dump["columns"]
    m = c["i_mode"].astype(int)
    sel = np.nonzero((m == an.MODE_TENSILE) | (m == an.MODE_SHEAR))[0]
    ids = c["id"][sel].astype(int)
    order = np.argsort(c["d_tfail"][sel], kind="stable")
    ids, sel = ids[order], sel[order]
    x0 = np.array([pos[i][0] for i in ids]) if ids.size else np.zeros(0)
    y0 = np.array([pos[i][1] for i in ids]) if ids.size else np.zeros(0)
    return ids, m[sel], c["d_tfail"][sel], x0, y0


def first_failure(ids, modes, tfail, x0, y0):
    """The first failure event: all particles failing at the earliest time (the symmetric specimens
    fail in symmetric pairs); position = their mean initial position and the nearest one."""
    if ids.size == 0:
        return None
    t0 = tfail[0]
    grp = np.nonzero(tfail <= t0 * (1 + 1e-9) + 1e-15)[0]
    mode = "tensile" if np.sum(modes[grp] == an.MODE_TENSILE) >= np.sum(modes[grp] == an.MODE_SHEAR) else "shear"
    return {"time_s": float(t0), "n_particles": int(grp.size), "mode": mode,
            "x": [float(v) for v in x0[grp]], "y": [float(v) for v in y0[grp]]}


def load_stages(ss, ff, tfail, modes):
    """Times of the crack-pattern stages: half-way between the first failure and the peak, the
    peak, the first sample after it below 90 % of the peak load, the end; with the failure counts."""
    t, load = ss["time"], ss["load"]
    ip = an.find_peak(load)
    stages = []
    if ff is not None and ff["time_s"] < t[ip]:
        stages.append(("initiation", 0.5 * (ff["time_s"] + t[ip])))
    stages.append(("peak", float(t[ip])))
    post = np.nonzero(load[ip:] < 0.9 * load[ip])[0]
    if post.size:
        stages.append(("post-peak 90 %", float(t[ip + post[0]])))
    stages.append(("end", float(t[-1])))
    out = []
    for name, tt in stages:
        done = tfail <= tt
        out.append({"stage": name, "time_s": tt, "n_tensile": int(np.sum(done & (modes == an.MODE_TENSILE))),
                    "n_shear": int(np.sum(done & (modes == an.MODE_SHEAR)))})
    return out


def analyze_case(test, out, spec, allvars):
    """Results dict of one finished case directory."""
    ss = an.read_stress_strain(os.path.join(out, "load.csv"))
    dump = an.read_dump(os.path.join(out, "dump.%s.final.gz" % test))
    pos = read_atoms(os.path.join(out, SPECIMEN))
    ids, modes, tfail, x0, y0 = failure_table(dump, pos)
    ip = an.find_peak(ss["load"])
    P = float(ss["load"][ip])
    res = {"peak_load_N_per_m": P, "disp_at_peak_m": float(ss["disp"][ip]),
           "time_at_peak_s": float(ss["time"][ip]), "nsamples": int(len(ss["load"])),
           "n_tensile": int(ss["n_tensile"][-1]), "n_shear": int(ss["n_shear"][-1]),
           "n_failed": int(ss["n_failed"][-1]), "thickness_m": 1.0}
    ff = first_failure(ids, modes, tfail, x0, y0)
    res["first_failure"] = ff
    res["stages"] = load_stages(ss, ff, tfail, modes)
    dx = spec["dx"]
    sigt = float(allvars.get("sigt", 1e6))
    if test == "brazilian":
        D = spec["diameter"]
        st = brazilian_strength(P, D)
        width = float(ss["width"][ip]) + dx if "width" in ss else float("nan")
        alpha = math.asin(min(1.0, 0.5 * width / (0.5 * D))) if math.isfinite(width) else 0.0
        fac = hondros_factor(alpha)
        res.update(tensile_strength_Pa=st, tensile_strength_input_Pa=sigt,
                   tensile_strength_error=st / sigt - 1.0,
                   contact_width_at_peak_m=width, loading_angle_2alpha_deg=2 * math.degrees(alpha),
                   hondros_factor=fac, centre_stress_at_peak_hondros_Pa=fac * st)
        if ff:
            r = [math.hypot(a, b) for a, b in zip(ff["x"], ff["y"])]
            ff["distance_from_centre_m"] = float(min(r))
            ff["distance_from_centre_over_D"] = float(min(r) / D)
        # split along the loaded diameter: rows (between the protected bands) holding a tensile
        # failure within D/10 of the loaded diameter
        buf = float(allvars.get("band", 0.075)) * D
        ytop, ybot = spec["y_top"], spec["y_bottom"]
        rows = np.arange(ybot + buf, ytop - buf + 0.5 * dx, dx)
        band = (modes == an.MODE_TENSILE) & (np.abs(x0) <= 0.1 * D)
        hit = set(np.round((y0[band] - ybot) / dx).astype(int).tolist())
        cov = [int(round((r_ - ybot) / dx)) in hit for r_ in rows]
        res["split_coverage"] = float(np.mean(cov)) if cov else 0.0
        res["n_tensile_within_D_over_10_of_loaded_diameter"] = int(band.sum())
    elif test == "ucs":
        W = spec["width"]
        stress, strain = ss["stress"], ss["strain"]
        ips = an.find_peak(stress)
        fit = an.fit_modulus(strain, stress, ipeak=ips)
        ucs_in = ucs_mohr_coulomb(float(allvars.get("coh", 3e6)), float(allvars.get("phi", 30)))
        res.update(ucs_Pa=float(stress[ips]), ucs_mohr_coulomb_Pa=ucs_in,
                   ucs_error=float(stress[ips]) / ucs_in - 1.0, E_Pa=fit["E"],
                   E_input_Pa=float(allvars.get("E", 17e9)), E_fit_npoints=fit["npoints"],
                   strain_at_peak=float(strain[ips]), width_m=W)
        if spec.get("flaw"):
            x1, y1, x2, y2 = spec["flaw"]
            tips = [(x1, y1), (x2, y2)]
            Lf = math.hypot(x2 - x1, y2 - y1)
            if ff:
                ff["distance_to_nearest_flaw_tip_m"] = float(min(
                    math.hypot(a - tx, b - ty) for a, b in zip(ff["x"], ff["y"]) for tx, ty in tips))
            wings = []
            t_peak = float(ss["time"][ips])
            for tx, ty in tips:
                r = np.hypot(x0 - tx, y0 - ty)
                # cracks grown up to the peak (after it the specimen collapses)
                sel = (modes == an.MODE_TENSILE) & (r <= Lf) & (r >= 1.5 * dx) & (tfail <= t_peak)
                wings.append({"tip": [tx, ty], "n_tensile_within_flaw_length": int(sel.sum()),
                              "angle_from_loading_axis_deg": principal_direction_deg(x0[sel], y0[sel]),
                              "first_failure_time_s": float(tfail[sel].min()) if sel.any() else None})
            res["flaw_length_m"] = Lf
            res["wing_cracks"] = wings
    else:
        R, a, s = spec["radius"], spec["notch_length"], spec["span"]
        Y = scb_geometry_factor(s / R, a / R)
        K = scb_toughness(P, R, a, s)
        res.update(KIc_Pa_sqrt_m=K, Y_prime=Y, notch_length_m=a, span_half_m=s, radius_m=R,
                   apparent_toughness_sigt_sqrt_pi_dx=K / (sigt * math.sqrt(math.pi * dx)))
        kin = input_toughness(allvars.get("KIc", "none"))
        if kin is not None:
            res["KIc_input_Pa_sqrt_m"] = kin
            res["KIc_error"] = K / kin - 1.0
        if ff:
            ff["distance_to_notch_tip_m"] = float(min(math.hypot(xx, yy - a) for xx, yy in zip(ff["x"], ff["y"])))
    res_extra = {"pos": pos}
    return res, ss, dump, res_extra


# ---------------------------------------------------------------- images

CLASS_COLORS = {"matrix": "#c9d3e8", "fissure": "#3fa9f5", "tensile": "#e41a1c", "shear": "#2ca02c"}


def plot_case(test, out, ss, dump, spec, res, title):
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    files = []
    # load-displacement
    fig = Figure(figsize=(5.5, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(111)
    if test == "ucs":
        ax.plot(ss["strain"] * 1e3, ss["stress"] * 1e-6, "k-", lw=1)
        ax.set_xlabel("gauge strain [1e-3]")
        ax.set_ylabel("stress [MPa] (compression +)")
        ax.axhline(res["ucs_mohr_coulomb_Pa"] * 1e-6, color="tab:red", ls="--", lw=0.8,
                   label="2c cos(phi)/(1-sin(phi))")
    else:
        ax.plot(ss["disp"] * 1e6, ss["load"] * 1e-3, "k-", lw=1)
        ax.set_xlabel("displacement [um]")
        ax.set_ylabel("load P [kN per m thickness]")
        if test == "brazilian":
            Pin = float(res["tensile_strength_input_Pa"]) * math.pi * spec["diameter"] / 2
            ax.axhline(Pin * 1e-3, color="tab:red", ls="--", lw=0.8, label="P for 2P/(pi D t) = sigma_t")
    ax.set_title(title, fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout()
    p = os.path.join(out, "load.png")
    fig.savefig(p, dpi=120)
    files.append(p)
    # final crack pattern (current positions)
    c = dump["columns"]
    m = c["i_mode"].astype(int)
    x, y = c["x"], c["y"]
    w = np.ptp(x) + spec["dx"]
    h = np.ptp(y) + spec["dx"]
    fig = Figure(figsize=(6, max(2.5, 6 * h / w) + 0.6))
    FigureCanvasAgg(fig)
    ax = fig.add_axes([0.08, 0.08, 0.9, 0.82])
    _squares(fig, ax, x, y, spec["dx"], (("matrix", m == an.MODE_INTACT), ("fissure", m == an.MODE_FISSURE),
                                         ("tensile", m == an.MODE_TENSILE), ("shear", m == an.MODE_SHEAR)),
             _fissure_lines(out))
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, 1.11), ncol=5, fontsize=7, frameon=False,
              markerscale=2.0)
    ax.set_title(title, fontsize=8, pad=18)
    ax.tick_params(labelsize=7)
    p = os.path.join(out, "pattern.png")
    fig.savefig(p, dpi=130)
    files.append(p)
    return files


def _fissure_lines(out):
    """The segments of out/specimen.fissures (the SCB notch, --fissure-list, --scheme, --flaw: the
    pair cuts) as polylines; [] if the file is missing or unreadable (a note on stderr)."""
    from . import fissurefile, plotting
    return fissurefile.slice_lines(plotting.load_case_fissures(out, {"data_file": SPECIMEN}, 2))


def _squares(fig, ax, x, y, dx, classes, lines=None):
    """Draw the particles as squares one spacing wide, coloured by class, and the fissure lines
    (polylines, see _fissure_lines) in the fissure colour between the fissure particles and the
    tensile / shear ones."""
    ax.set_aspect("equal")
    ax.set_xlim(x.min() - dx, x.max() + dx)
    ax.set_ylim(y.min() - dx, y.max() + dx)
    fig.canvas.draw()
    bb = ax.get_window_extent()
    ppm = min(bb.width / (np.ptp(x) + 2 * dx), bb.height / (np.ptp(y) + 2 * dx))
    size = (dx * ppm * 72.0 / fig.dpi) ** 2
    for name, sel in classes:
        if sel.any():
            ax.scatter(x[sel], y[sel], s=size, marker="s", c=CLASS_COLORS[name], linewidths=0,
                       label="%s (%d)" % (name, sel.sum()),
                       zorder=1.0 if name in ("matrix", "fissure") else 2.0)
    if lines:
        from matplotlib.collections import LineCollection
        lw = min(max(0.9 * dx * ppm * 72.0 / fig.dpi, 0.8), 2.0)
        ax.add_collection(LineCollection(lines, colors=CLASS_COLORS["fissure"], linewidths=lw,
                                         capstyle="butt", zorder=1.5,
                                         label="fissure / notch cut (%d)" % len(lines)))
    ax.tick_params(labelsize=6)


def plot_stages(out, dump, pos, spec, stages, title):
    """Crack patterns at the load stages, drawn on the initial particle positions (failures with
    d_tfail <= the stage time): pattern_stages.png."""
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    c = dump["columns"]
    ids = c["id"].astype(int)
    x = np.array([pos[i][0] for i in ids])
    y = np.array([pos[i][1] for i in ids])
    m = c["i_mode"].astype(int)
    tf = c["d_tfail"]
    n = len(stages)
    lines = _fissure_lines(out)
    w = np.ptp(x) + spec["dx"]
    h = np.ptp(y) + spec["dx"]
    fig = Figure(figsize=(3.0 * n, 3.0 * h / w + 0.9))
    FigureCanvasAgg(fig)
    for k, st in enumerate(stages):
        ax = fig.add_axes([0.02 + k / n, 0.04, 0.96 / n - 0.02, 0.8])
        done = (tf >= 0) & (tf <= st["time_s"])
        classes = (("matrix", (m == an.MODE_INTACT) | ((m >= an.MODE_TENSILE) & ~done)),
                   ("fissure", m == an.MODE_FISSURE), ("tensile", (m == an.MODE_TENSILE) & done),
                   ("shear", (m == an.MODE_SHEAR) & done))
        _squares(fig, ax, x, y, spec["dx"], classes, lines)
        ax.set_title("%s, t = %.4g ms\n%d tensile, %d shear" % (st["stage"], 1e3 * st["time_s"],
                                                                 st["n_tensile"], st["n_shear"]), fontsize=7)
    fig.suptitle(title + "  (initial positions; red tensile, green shear, blue fissure; blue lines: "
                 "fissure / notch cuts)" if lines else
                 title + "  (initial positions; red tensile, green shear, blue fissure)", fontsize=7)
    p = os.path.join(out, "pattern_stages.png")
    fig.savefig(p, dpi=130)
    return p


# ---------------------------------------------------------------- one case

#: variables of a running MPI job (Open MPI / PMIx): a process that initialised MPI itself (e.g.
#: LAMMPS loaded as a library, an MPI singleton) has them, and an mpirun started with them thinks it
#: runs inside that job and exits at once with status 1 and no message
def case_name(test, args):
    if test == "ucs":
        tag = args.scheme or "intact"
        if args.scheme and args.scheme != "intact":
            tag += "_s%d" % args.seed
        if args.flaw:
            tag = "flaw%g_%g" % (args.flaw[1], args.flaw[0])
        return "ucs_%s_nx%d" % (tag, args.nx or DEFAULTS[test]["nx"])
    return "%s_nx%d" % (test, args.nx or DEFAULTS[test]["nx"])


def brazilian_loading_vars(args, spec):
    """Deck variables of the disc's loading: none for platens on the aligned lattice (the deck's
    defaults); the exact diameter on a rotated lattice (the particles' extent is not D there);
    with grips also loading, flat angle and grip depth."""
    dv = {}
    if "lattice_angle_deg" in spec or loading_of(args) == "grips":
        dv["diameter"] = repr(spec["diameter"])
    if loading_of(args) == "grips":
        dv.update(loading="grips", flat=repr(spec["flat_angle_deg"]), gripdepth=str(GRIP_DEPTH))
    return dv


def run_case(test, args, out, progress=True, command=None):
    """Generate the specimen, run the deck in `out`, analyse, plot; returns summary.json's dict."""
    t_start = time.time()
    out = os.path.abspath(out)
    deck = deck_path(test)
    lmp = lammps.find_lmp(args.lmp)
    prefix = lammps.mpi_prefix(args.np, args.mpirun)
    os.makedirs(out, exist_ok=True)
    for f in os.listdir(out):
        if f in ("summary.json", "load.csv", "log.lammps", "lammps.screen", "load.png", "pattern.png",
                 "pattern_stages.png") \
                or (f.startswith("dump.%s." % test) and f.endswith(".gz")):
            os.unlink(os.path.join(out, f))
    spec = build_specimen(test, args, os.path.join(out, SPECIMEN))
    defaults = lammps.deck_defaults(deck)
    dvars = {"data": SPECIMEN, "dumpevery": str(args.dumpevery or 0)}
    if test == "scb":
        dvars.update(span=repr(spec["span"]), rroll=repr(spec["roller_radius"]))
    if test == "brazilian":
        dvars.update(brazilian_loading_vars(args, spec))
    # velocity ramp over RAMP_TRANSITS wave transits of the specimen, so that the start excites little
    # ringing: longer than the period of the specimen's slowest mode (SCB: the half disc bouncing on
    # its supports, about 28 transits of R)
    uvars = dict(args.var)
    try:
        E, rho, nu = (float(uvars.get(k, defaults.get(k, d))) for k, d in (("E", 17e9), ("rho", 2600), ("nu", 0.2)))
        size = {"brazilian": spec.get("diameter"), "ucs": spec.get("height"), "scb": spec.get("radius")}[test]
        dvars["ramp"] = "%.6g" % (RAMP_TRANSITS[test] * size / math.sqrt(E / (rho * (1 - nu * nu))))
    except (TypeError, ValueError):
        pass
    for k, v in args.var:
        dvars[k] = v
    if dvars["data"] != SPECIMEN:
        raise UsageError("--var data is set by sphfrac run")
    allvars = dict(defaults)
    allvars.update(dvars)
    cmd, cmd_str = lammps.lammps_command(prefix, lmp, deck, dvars)
    E = float(allvars.get("E", 17e9))
    eps = {"brazilian": 3 * float(allvars.get("sigt", 1e6)) / E,
           "ucs": ucs_mohr_coulomb(float(allvars.get("coh", 3e6)), float(allvars.get("phi", 30))) / E,
           "scb": 0.06}[test]
    prog = lammps.Progress(os.path.basename(out), eps, float(allvars.get("stopfrac", 0.3)),
                           enabled=progress)
    cfg = {"scheme": args.scheme or "intact", "seed": args.seed, "nx": spec["nx"], "test": test,
           "command": lammps.portable_argv(command, out)}
    stream = sys.stderr
    warnings = []
    small = small_specimen_warning(test, spec, allvars)
    if small:
        warnings.append(small)
        stream.write("sphfrac run: WARNING: %s\n" % small)
        stream.flush()
    done, lmp_wall = lammps.run_deck(cmd, cmd_str, out, prog,
                                     lambda why: lammps.mark_interrupted(out, cfg, why), warnings,
                                     stream)
    res, ss, dump, extra = analyze_case(test, out, spec, allvars)
    no_peak = peak_status(test, ss, res, done, allvars)
    if no_peak:
        warnings.append("no peak: " + no_peak)
        stream.write("sphfrac run: WARNING: no peak: %s\n" % no_peak)
        stream.flush()
    summ = {"tool": "sphfrac run %s" % __version__, "status": "no_peak" if no_peak else "ok",
            "no_peak_reason": no_peak, "warnings": warnings, "test": test,
            "scheme": args.scheme or "intact", "seed": args.seed, "nx": spec["nx"], "np": args.np,
            "specimen": spec, "data_file": SPECIMEN}
    summ.update(res)
    summ.update(hetero_summary_keys(out, allvars))
    summ.update(face_summary_keys(allvars, spec.get("flaw")))
    # paths as seen from the case directory (where LAMMPS ran), as 'sphfrac run' records them
    summ.update(lammps.run_keys(done, cmd, lmp, deck, prefix, out, args.lmp, args.mpirun, args.var, allvars,
                                lmp_wall, command))
    title = "%s, nx %d: %s" % (test, spec["nx"], headline(summ))
    files = plot_case(test, out, ss, dump, spec, res, title)
    files.append(plot_stages(out, dump, extra["pos"], spec, res["stages"], title))
    summ["images"] = [os.path.basename(p) for p in files]
    if no_peak:
        withhold(summ)
    summ["wall_time_s"] = time.time() - t_start
    summ["settings"] = casesettings.rock_settings(test, args, out)
    lammps.write_json(os.path.join(out, "summary.json"), summ)
    if no_peak:
        raise NoPeak("no peak: %s; marked no_peak in %s"
                            % (no_peak, os.path.join(out, "summary.json")))
    return summ


#: the results of each test that are its strength (null in a case without a peak); the first one
#: is the largest value reached, kept as largest_value_not_a_strength
STRENGTH_KEYS = {
    "brazilian": ("tensile_strength_Pa", "tensile_strength_error", "centre_stress_at_peak_hondros_Pa",
                  "peak_load_N_per_m"),
    "ucs": ("ucs_Pa", "ucs_error", "peak_load_N_per_m", "strain_at_peak"),
    "scb": ("KIc_Pa_sqrt_m", "KIc_error", "apparent_toughness_sigt_sqrt_pi_dx", "peak_load_N_per_m"),
}

#: the hard stop of each deck: (variable, what it measures, rule of its default 'auto')
HARD_STOPS = {"brazilian": ("maxdisp", "platen approach in m", "70 D sigt/E"),
              "ucs": ("maxstrain", "gauge strain", "5 UCS/E, UCS = 2c cos(phi)/(1-sin(phi))"),
              "scb": ("maxdisp", "loading roller travel in m", "40 R sigt/E")}


def peak_status(test, ss, res, done, allvars):
    """None if the test passed its peak (analysis.peak_check), else the reason (a sentence)."""
    load = ss["stress"] if test == "ucs" else ss["load"]
    stopfrac = float(allvars.get("stopfrac", {"brazilian": 0.7, "ucs": 0.5, "scb": 0.3}[test]))
    kind = an.peak_check(load, res["n_tensile"] + res["n_shear"], stopfrac, done.get("stopped"))
    if not kind:
        return None
    name, unit, rule = HARD_STOPS[test]
    limit = lammps.hard_stop_text(name, done.get(name, allvars.get(name)), allvars.get(name), unit, rule)
    return an.no_peak_reason(kind, float(load[-1]), float(np.max(load)), limit, stopfrac)


def withhold(summ):
    """No peak: the strength results of summary.json become null (the largest value is kept as
    largest_value_not_a_strength)."""
    keys = STRENGTH_KEYS[summ["test"]]
    lammps.withhold_strength(summ, keys, summ.get(keys[0]))


def replot_case(out):
    """Re-analyse a finished case directory (summary.json, load.csv, dump, specimen): results and
    images are re-written; returns the image paths."""
    summ = lammps.read_json(os.path.join(out, "summary.json"))
    test, spec = summ["test"], summ["specimen"]
    allvars = summ["lammps"]["variables"]
    res, ss, dump, extra = analyze_case(test, out, spec, allvars)
    summ.update(res)
    title = "%s, nx %d: %s" % (test, spec["nx"], headline(summ))
    files = plot_case(test, out, ss, dump, spec, res, title)
    files.append(plot_stages(out, dump, extra["pos"], spec, res["stages"], title))
    summ["images"] = [os.path.basename(p) for p in files]
    if summ.get("status") == "no_peak":
        withhold(summ)
    lammps.write_json(os.path.join(out, "summary.json"), summ)
    return files


def headline(s):
    t = s["test"]
    if s.get("status") == "no_peak":
        return "NO PEAK (the hard stop ended the run first; no strength)"
    if t == "brazilian":
        return "sigma_t = 2P/(pi D t) = %.3f MPa (input %.3f)" % (s["tensile_strength_Pa"] * 1e-6,
                                                                  s["tensile_strength_input_Pa"] * 1e-6)
    if t == "ucs":
        return "UCS %.3f MPa (Mohr-Coulomb %.3f), E %.2f GPa" % (s["ucs_Pa"] * 1e-6,
                                                                 s["ucs_mohr_coulomb_Pa"] * 1e-6,
                                                                 (s["E_Pa"] or float("nan")) * 1e-9)
    return "K_Ic = %.4f MPa m^0.5 (P %.4g N/m, Y' %.3f)" % (s["KIc_Pa_sqrt_m"] * 1e-6,
                                                           s["peak_load_N_per_m"], s["Y_prime"])


# ---------------------------------------------------------------- analyze

SUMMARY_KEYS = {"brazilian": ("tensile_strength_Pa", "tensile_strength_error"),
                "ucs": ("ucs_Pa", "E_Pa", "ucs_error"),
                "scb": ("KIc_Pa_sqrt_m", "apparent_toughness_sigt_sqrt_pi_dx")}


def analyze_dir(root, test, stream=None):
    """Table (summary_<test>.csv and .md) of the case directories of `root` run with --test."""
    stream = stream or sys.stdout
    rows = []
    left_out = engine.report_no_peak_cases(root, stream)
    dirs = []
    for d in engine.find_cases(root):
        s = lammps.read_json(os.path.join(d, "summary.json"))
        if s.get("test") != test:
            continue
        dirs.append(d)
        r = {"case": os.path.basename(d), "scheme": s.get("scheme"), "seed": s.get("seed"),
             "nx": s.get("nx"), "np": s.get("np")}
        for k in SUMMARY_KEYS[test]:
            r[k] = s.get(k)
        r.update(n_tensile=s.get("n_tensile"), n_shear=s.get("n_shear"), wall_time_s=s.get("wall_time_s"))
        rows.append(r)
    if not rows:
        raise an.AnalysisError("no case directories with --test %s results under %s" % (test, root))
    engine.check_settings(root, dirs, stream)      # no table of cases run with different settings
    keys = list(rows[0].keys())
    with open(os.path.join(root, "summary_%s.csv" % test), "w") as fh:
        fh.write(",".join(keys) + "\n")
        for r in rows:
            fh.write(",".join(engine.cell(r[k]) for k in keys) + "\n")
    with open(os.path.join(root, "summary_%s.md" % test), "w") as fh:
        fh.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            fh.write("| " + " | ".join(engine.cell(r[k]) for k in keys) + " |\n")
        if left_out:
            fh.write("\nLeft out (status no_peak: the run ended before the load passed its peak, no "
                     "strength): %s\n" % ", ".join(left_out))
    for r in rows:
        stream.write("  ".join("%s=%s" % (k, engine.cell(r[k])) for k in keys) + "\n")
    return rows


# ---------------------------------------------------------------- the cases of a sweep

#: the options of a rock-test case that its config keeps (a sweep's case, a Slurm array task):
#: what run_case, build_specimen and casesettings.rock_settings read, besides scheme, seed, var
CASE_OPTIONS = ("nx", "generator", "fissure_list", "flaw", "diameter", "flat_angle", "lattice_angle",
                "loading", "fissure_width", "width", "height",
                "radius", "notch", "span", "roller", "rho", "lmp", "np", "mpirun", "dumpevery")


def sweep_items(test, schemes, seeds):
    """(scheme, seed) of each case of a sweep of `test`: ucs every scheme x seed (intact: the first
    seed, its specimen does not depend on it); brazilian and scb one specimen."""
    if test != "ucs":
        return [("intact", seeds[0])]
    return [(s, seed) for s in schemes for seed in (seeds if s != "intact" else seeds[:1])]


def case_config(test, args, scheme, seed, out, command=None):
    """The config of one case (JSON-able: a Slurm task reads it back): the options of args
    (argparse or api.rock_options) with this scheme and seed, run in directory out."""
    cfg = {k: getattr(args, k, None) for k in CASE_OPTIONS}
    if cfg["flaw"] is not None:
        cfg["flaw"] = list(cfg["flaw"])
    cfg.update(test=test, scheme=scheme, seed=seed, out=out, command=command,
               vars=[list(v) for v in (getattr(args, "var", None) or [])])
    return cfg


def case_options(cfg):
    """The options namespace that run_case reads, from a case config."""
    ns = types.SimpleNamespace(**{k: cfg.get(k) for k in CASE_OPTIONS})
    ns.scheme, ns.seed = cfg.get("scheme"), cfg.get("seed")
    ns.var = [tuple(v) for v in (cfg.get("vars") or [])]
    if ns.flaw is not None:
        ns.flaw = list(ns.flaw)
    return ns


def sweep_cases(test, args, schemes, seeds, out, command=None):
    """[(case directory, settings record, config)] of a sweep of `test` into out (the list that
    engine.run_sweep takes)."""
    cases = []
    for s, seed in sweep_items(test, schemes, seeds):
        cfg = case_config(test, args, s, seed, None, command)
        opts = case_options(cfg)
        d = os.path.join(out, case_name(test, opts))
        cfg["out"] = d
        cases.append((d, casesettings.rock_settings(test, opts, d), cfg))
    return cases


def run_config(cfg, progress=False):
    """Run the case of a config (case_config); returns summary.json's dict (run_case)."""
    return run_case(cfg["test"], case_options(cfg), cfg["out"], progress=progress, command=cfg.get("command"))


def case_message(summ):
    """The line of a finished case in a sweep."""
    return "%.1f s, %s" % (summ["wall_time_s"], headline(summ))
