"""Figures of USER-SPHFRAC tension runs (matplotlib, Agg, thread-safe Figure API).

Damage patterns use the paper's colours: rock matrix blue, pre-existing
fissures light blue, new cracks red; each particle is a square marker as wide
as the lattice spacing, axes with equal aspect.  The fissures of the specimen's
fissure file (the pair cuts of ``pair_style sphfrac ... fissures FILE``) are drawn
over the particles as light-blue lines (under the new cracks), so that they show
also where no particle starts failed (``--fissure-width 0``, the toughness mode's
default); see :func:`attach_fissures`.
"""

import math
import os

import numpy as np

from . import analysis as an
from . import fissurefile

COLORS = {an.MATRIX: "#1f3fbf", an.FISSURE: "#8ed8ff", an.CRACK: "#e41a1c"}
CLASS_NAMES = {an.MATRIX: "matrix", an.FISSURE: "pre-existing fissure", an.CRACK: "new crack"}
#: z-order: matrix and fissure particles, then the fissure lines, then the new cracks on top
_Z_PARTICLES, _Z_LINES, _Z_CRACKS = 1.0, 1.5, 2.0


def load_case_fissures(case_dir, summ=None, dim=2, warn=None):
    """The fissures of the case in case_dir (fissurefile.case_fissure_path; fissurefile.load's
    dict), or None: a missing file gives None silently, an unreadable or bad one None and
    warn(reason) (default: a note on stderr) -- a picture never fails for its fissure lines."""
    path = fissurefile.case_fissure_path(case_dir, summ)
    if not path or not os.path.exists(path):
        return None
    fis, why = fissurefile.load(path, dim)
    if why:
        if warn is None:
            import sys
            sys.stderr.write("sphfrac: note: fissure lines not drawn: %s\n" % why)
        else:
            warn(why)
    return fis


def attach_fissures(dump, case_dir, summ=None, warn=None):
    """Read the fissure file of the case in case_dir (load_case_fissures) into dump["fissures"]
    and, for a 2D dump, its lines into dump["fissure_lines"] (drawn by draw_pattern;
    plot3d.slice_dump cuts 3D fissures with each slice).  Returns dump."""
    dim = 3 if "z" in dump["columns"] else 2
    fis = load_case_fissures(case_dir, summ, dim, warn)
    dump["fissures"] = fis
    dump["fissure_lines"] = fissurefile.slice_lines(fis) if dim == 2 else []
    return dump


def fissure_linewidth(dx_pts):
    """Line width [pt] of the fissure lines: about one lattice spacing, at least 0.8 pt (visible
    at nx 300 in the sweep grids), at most 2 pt."""
    return float(min(max(0.9 * dx_pts, 0.8), 2.0))


def draw_fissure_lines(ax, lines, lw, **kw):
    """The polylines (arrays (k, 2)) as light-blue lines on ax; returns how many were drawn."""
    if not lines:
        return 0
    from matplotlib.collections import LineCollection
    ax.add_collection(LineCollection(lines, colors=COLORS[an.FISSURE], linewidths=lw,
                                     capstyle="butt", zorder=kw.pop("zorder", _Z_LINES), **kw))
    ax.figure._sphfrac_fissure_lines = True       # the legend then shows the line too
    return len(lines)


def figure(w, h):
    """A figure of w x h inches on the Agg canvas (no pyplot state; safe in threads)."""
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    fig = Figure(figsize=(w, h))
    FigureCanvasAgg(fig)
    return fig


def save(fig, path, dpi=130):
    """Write fig as a PNG to path (through a temporary file, so a reader never sees half of it)."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)


# ---------------------------------------------------------------- patterns

def draw_pattern(ax, dump, t, title=None, dx=None):
    """Damage pattern of `dump` (analysis.read_dump) at time t on axes `ax`, with the fissure
    lines of dump["fissure_lines"] (attach_fissures) between the fissure particles and the new
    cracks.

    The axes must already have their final position in the figure (the marker
    size is computed from it).  Returns the class counts {class: n}."""
    c = dump["columns"]
    x, y = c["x"], c["y"]
    cls = an.classify(c["i_mode"], c["d_tfail"], t)
    if dx is None:
        dx = an.lattice_spacing(dump)
    (x0, x1), (y0, y1) = dump["box"][0], dump["box"][1]
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    fig = ax.figure
    bb = ax.get_position()                      # figure fraction
    w_in = bb.width * fig.get_figwidth()
    h_in = bb.height * fig.get_figheight()
    # equal aspect: the data box is fitted into the axes box
    pts_per_m = 72.0 * min(w_in / (x1 - x0), h_in / (y1 - y0))
    side = max(1.06 * dx * pts_per_m, 0.05)      # a little overlap: no hairline gaps
    counts = {}
    for k in (an.MATRIX, an.FISSURE, an.CRACK):
        m = cls == k
        counts[k] = int(m.sum())
        if counts[k]:
            ax.scatter(x[m], y[m], s=side * side, marker="s", c=COLORS[k], linewidths=0,
                       edgecolors="none", rasterized=True,
                       zorder=_Z_CRACKS if k == an.CRACK else _Z_PARTICLES)
    draw_fissure_lines(ax, dump.get("fissure_lines"), fissure_linewidth(dx * pts_per_m))
    if title:
        ax.set_title(title, fontsize=8)
    return counts


def legend(fig):
    """matrix / pre-existing fissure / new crack; where fissure lines were drawn the fissure entry
    shows a square (fissure particles) and a line (the fissure file's cuts) side by side."""
    from matplotlib.patches import Patch
    handles = [Patch(color=COLORS[k], label=CLASS_NAMES[k]) for k in (an.MATRIX, an.FISSURE, an.CRACK)]
    kw = {}
    if getattr(fig, "_sphfrac_fissure_lines", False):
        from matplotlib.lines import Line2D
        from matplotlib.legend_handler import HandlerTuple
        handles[1] = (Patch(color=COLORS[an.FISSURE]), Line2D([], [], color=COLORS[an.FISSURE], lw=2.5))
        kw["handler_map"] = {tuple: HandlerTuple(ndivide=None, pad=0.6)}
    fig.legend(handles, [CLASS_NAMES[k] for k in (an.MATRIX, an.FISSURE, an.CRACK)], loc="lower center",
               ncol=3, fontsize=8, frameon=False, **kw)


def pattern_png(path, dump, t, title):
    fig = figure(4.6, 5.0)
    ax = fig.add_axes([0.04, 0.1, 0.92, 0.82])
    draw_pattern(ax, dump, t, title)
    legend(fig)
    save(fig, path)


def patterns_row_png(path, dump, stages, suptitle):
    names = [s for s in an.STAGES if s in stages]
    n = len(names)
    fig = figure(2.6 * n, 3.2)
    for k, name in enumerate(names):
        ax = fig.add_axes([k / n + 0.01, 0.14, 1.0 / n - 0.02, 0.72])
        st = stages[name]
        draw_pattern(ax, dump, st["time"], "%s\n%.3f MPa, strain %.3g"
                     % (an.STAGE_LABELS[name], st["stress"] * 1e-6, st["strain"]))
    fig.suptitle(suptitle, fontsize=9)
    legend(fig)
    save(fig, path)


# ---------------------------------------------------------------- stress-strain of one case

def stress_strain_png(path, ss, res, title):
    strain, stress = ss["strain"], ss["stress"] * 1e-6
    fig = figure(6.0, 4.2)
    ax = fig.add_axes([0.13, 0.13, 0.82, 0.77])
    ax.plot(strain, stress, "-", color="k", lw=1.2, label="SPH")
    fr = res["E_fit_range"]
    if math.isfinite(res["E_Pa"]):
        e0, e1 = fr["strain"]
        xs = np.linspace(0.0, res["strain_at_peak"], 50)
        ax.plot(xs, (res["E_Pa"] * xs + fr["intercept_Pa"]) * 1e-6, "--", color="tab:blue",
                lw=1, label="fit E = %.2f GPa" % res["E_GPa"])
        sel = (strain >= e0) & (strain <= e1)
        ax.plot(strain[sel], stress[sel], "-", lw=6, color="tab:blue", alpha=0.35,
                solid_capstyle="butt", label="fit range %g-%g %% of peak" % tuple(100 * f for f in fr["stress_fraction_of_peak"]))
    ax.axhspan(fr["stress_Pa"][0] * 1e-6, fr["stress_Pa"][1] * 1e-6, color="tab:blue", alpha=0.08)
    ax.plot([res["strain_at_peak"]], [res["peak_stress_Pa"] * 1e-6], "r*", ms=11,
            label="peak %.3f MPa at %.3g" % (res["peak_stress_MPa"], res["strain_at_peak"]))
    first = True
    for name, st in res.get("stages", {}).items():
        if name in ("prepeak_half", "postpeak_half", "end"):
            ax.plot([st["strain"]], [st["stress"] * 1e-6], "s", ms=5, color="tab:orange",
                    label="pattern stages" if first else None)
            first = False
    ax.set_xlabel("strain")
    ax.set_ylabel("stress [MPa]")
    ax.set_xlim(left=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(title, fontsize=9)
    ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 3))
    save(fig, path)


def case_title(summ):
    if summ.get("scheme"):
        return "%s, seed %s, nx %s" % (summ["scheme"], summ.get("seed"), summ.get("nx"))
    return os.path.basename(str(summ.get("data_file", "case")))


def case_images(case_dir, res, summ, pattern, row, suffix="", sep="\n", check_dump=None):
    """The stress-strain curve and the crack pattern at each load stage of one case directory, drawn
    with pattern(path, dump, t, title) and row(path, dump, stages, title) (2D or 3D drawers);
    check_dump(dump, path) may refuse the final dump.  Returns (files written, dump, res, title)."""
    ss = an.read_stress_strain(os.path.join(case_dir, "stress_strain.csv"))
    if res is None:
        res = an.analyze_curve(ss)
    title = case_title(summ or {}) + suffix
    written = []
    p = os.path.join(case_dir, "stress_strain.png")
    stress_strain_png(p, ss, res, title)
    written.append(p)
    dpath = os.path.join(case_dir, "dump.tension.final.gz")
    if not os.path.exists(dpath):
        raise an.AnalysisError("%s: no dump.tension.final.gz" % case_dir)
    dump = an.read_dump(dpath)
    if check_dump is not None:
        check_dump(dump, dpath)
    attach_fissures(dump, case_dir, summ)
    stages = res["stages"]
    for name in an.STAGES:
        if name not in stages:
            continue
        st = stages[name]
        p = os.path.join(case_dir, "pattern_%s.png" % name)
        pattern(p, dump, st["time"], "%s: %s%st = %.4g s, strain %.3g, %.3f MPa"
                % (title, an.STAGE_LABELS[name], sep, st["time"], st["strain"], st["stress"] * 1e-6))
        written.append(p)
    p = os.path.join(case_dir, "patterns.png")
    row(p, dump, stages, title)
    written.append(p)
    return written, dump, res, title


def plot_case(case_dir, res=None, summ=None):
    """Re-draw the images of one case directory.  Returns the list of files written."""
    return case_images(case_dir, res, summ, pattern_png, patterns_row_png)[0]


# ---------------------------------------------------------------- sweep figures

def _color_cycle(n):
    import matplotlib
    cmap = matplotlib.colormaps["viridis"] if hasattr(matplotlib, "colormaps") \
        else matplotlib.cm.get_cmap("viridis")
    return [cmap(0.1 + 0.75 * k / max(n - 1, 1)) for k in range(n)]


def curves_png(path, family, curves, labels):
    """curves: {scheme: [(seed, strain, stress_Pa), ...]} (first = first seed);
    family schemes in order, plus 'intact' drawn grey as reference."""
    fig = figure(6.4, 4.5)
    ax = fig.add_axes([0.12, 0.12, 0.84, 0.78])
    names = [s for s in curves if s != "intact"]
    cols = dict(zip(names, _color_cycle(len(names))))
    cols["intact"] = "0.4"
    for s in (["intact"] if "intact" in curves else []) + names:
        for k, (seed, e, sig) in enumerate(curves[s]):
            ax.plot(e, sig * 1e-6, color=cols[s], lw=1.6 if k == 0 else 0.6,
                    alpha=1.0 if k == 0 else 0.45,
                    ls="--" if s == "intact" else "-",
                    label=("%s (%s)" % (s, labels.get(s, "")) if k == 0 else None))
    ax.set_xlabel("strain")
    ax.set_ylabel("stress [MPa]")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 3))
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("Scheme %s: stress-strain curves (thick: first seed, thin: other seeds)"
                 % family, fontsize=9)
    save(fig, path)


def trend_png(path, xlabel, points, intact=None, title=""):
    """points: list of (x, label, (E_mean, E_std), (peak_mean, peak_std)); intact likewise or None."""
    fig = figure(9.0, 3.8)
    for k, (key, ylab) in enumerate(((2, "E [GPa]"), (3, "peak strength [MPa]"))):
        ax = fig.add_axes([0.08 + 0.5 * k, 0.15, 0.39, 0.72])
        xs = [p[0] for p in points]
        ms = [p[key][0] for p in points]
        ss = [p[key][1] if math.isfinite(p[key][1]) else 0.0 for p in points]
        ax.errorbar(xs, ms, yerr=ss, fmt="o-", color="tab:blue", capsize=4, lw=1.2)
        for p in points:
            ax.annotate(p[1], (p[0], p[key][0]), textcoords="offset points", xytext=(4, 4),
                        fontsize=7)
        if intact is not None and math.isfinite(intact[key][0]):
            ax.axhline(intact[key][0], color="0.4", ls="--", lw=1, label="intact")
            ax.legend(fontsize=7)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
    fig.suptitle(title + "  (error bars: sample std over seeds)", fontsize=9)
    save(fig, path)


def patterns_grid_png(path, family, entries):
    """entries: list of (scheme label, dump, stages) -- rows = schemes, columns = load stages."""
    nrow = max(len(entries), 1)
    ncol = len(an.STAGES)
    cw, rh = 2.2, 2.45
    fig = figure(cw * ncol + 0.6, rh * nrow + 0.8)
    W, H = fig.get_figwidth(), fig.get_figheight()
    for r, (label, dump, stages) in enumerate(entries):
        for c, name in enumerate(an.STAGES):
            left = (0.6 + c * cw + 0.08) / W
            bottom = (0.45 + (nrow - 1 - r) * rh + 0.05) / H
            ax = fig.add_axes([left, bottom, (cw - 0.16) / W, (rh - 0.45) / H])
            if name not in stages:
                ax.axis("off")
                ax.text(0.5, 0.5, "no post-peak\nstage", ha="center", va="center",
                        fontsize=7, transform=ax.transAxes)
                continue
            st = stages[name]
            draw_pattern(ax, dump, st["time"], "%s\n%.3f MPa" % (an.STAGE_LABELS[name],
                                                                  st["stress"] * 1e-6))
            if c == 0:
                ax.set_ylabel(label, fontsize=8)
    fig.suptitle("Scheme %s: crack patterns (first seed of each scheme)" % family, fontsize=10)
    legend(fig)
    save(fig, path, dpi=150)


def sweep_figures(root, loaded, names, params, descriptions, trends, grid_png, label=""):
    """The figures of a sweep: stress-strain curves per family, E and peak against each trend's
    parameter, crack pattern grids (grid_png(path, family, entries) draws them, 2D or 3D).
    loaded = [(summary row, curve, analysis, summary.json)], names = preset names in order,
    params[name] = its parameters, trends = {name: (key, xlabel, fixed parameters, family)}."""
    by = {}
    for row, ss, res, summ in loaded:
        by.setdefault(row["scheme"], []).append((row, ss, res, summ))
    labels = {s: descriptions.get(s.split("@")[0], "") for s in by}
    families = sorted({t[3] for t in trends.values()})
    for fam in families:
        curves = {}
        for s in ["intact"] + [n for n in names if n.startswith(fam)]:
            if s in by:
                curves[s] = [(r["seed"], ss["strain"], ss["stress"]) for r, ss, _, _ in by[s]
                             if ss is not None]
        curves_png(os.path.join(root, "fig_curves_%s.png" % fam), fam + label, curves, labels)

    table = {t["scheme"]: t for t in an.scheme_table([t[0] for t in loaded])}
    intact = None
    if "intact" in table:
        t = table["intact"]
        intact = (0, "intact", t["E_GPa"], t["peak_MPa"])
    for name, (key, xlabel, fixed, fam) in trends.items():
        pts = {}
        cands = [n for n in names if n in table and all(params[n][k] == v for k, v in fixed.items())]
        # identical parameter sets (A2 = C2): prefer the trend's own family
        cands.sort(key=lambda n: (not n.startswith(fam), names.index(n)))
        for n in cands:
            x = params[n][key]
            if x not in pts:
                t = table[n]
                pts[x] = (x, n, t["E_GPa"], t["peak_MPa"])
        points = [pts[x] for x in sorted(pts)]
        trend_png(os.path.join(root, "fig_trend_%s.png" % name), xlabel, points,
                  None if name == "number" else intact,
                  ("%s: " % label.strip(" ()") if label else "") + "E and peak strength vs %s" % name)

    for fam in families:
        entries = []
        for s in [n for n in names if n.startswith(fam)]:
            if s not in by:
                continue
            row, ss, res, summ = by[s][0]           # first seed
            dp = os.path.join(root, row["case"], "dump.tension.final.gz")
            if res is None or not os.path.isfile(dp):
                continue
            dump = attach_fissures(an.read_dump(dp), os.path.join(root, row["case"]), summ)
            entries.append(("%s (seed %s)" % (s, row["seed"]), dump, res["stages"]))
        grid_png(os.path.join(root, "fig_patterns_%s.png" % fam), fam, entries)
