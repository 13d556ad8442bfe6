"""Figures of 3D tension runs (blocks with disc fissures): slices and 3D views of the damage.

A 3D block cannot be shown as one picture of particles, so each case gets

* ``pattern_<stage>.png``: x-y slices (the load axis y upwards) at four depths z = T/8, 3T/8,
  5T/8, 7T/8 (the nearest particle layer) at that load stage, in the paper's colours
  (matrix blue, pre-existing fissure light blue, new crack red), one square per particle, and
  the cut of each fissure of the fissure file with the slice plane (a disc's chord) as a
  light-blue line under the new cracks;
* ``patterns.png``: the mid-depth slice at the four load stages (as the 2D row);
* ``cracks3d.png``: every failed particle in 3D at the end of the run, seen from two
  directions (new cracks red, fissure particles light blue; matrix not drawn), with the rim of
  each disc of the fissure file (24-gon) as a faint light-blue line;
* ``stress_strain.png``: as in 2D.

Sweep figures (``fig_patterns_{A,B,C}.png``) show the mid-depth slice and a 3D view of the
first seed of each scheme.
"""

import os

import numpy as np

from . import analysis as an
from . import fissurefile
from . import plotting

DEPTHS = (0.125, 0.375, 0.625, 0.875)


def is_3d_dump(dump):
    return "z" in dump["columns"]


def lattice_spacing3d(dump):
    vol = 1.0
    for lo, hi in dump["box"]:
        vol *= (hi - lo)
    return (vol / max(dump["natoms"], 1)) ** (1.0 / 3.0)


def layer_values(z, dx):
    """The distinct particle layers (z rounded to the lattice)."""
    k = np.round(np.asarray(z) / dx - 0.5).astype(int)
    return k


def slice_dump(dump, frac, dx=None):
    """The particles of the layer nearest to depth frac * T, as a 2D-like dump (and its z); its
    "fissure_lines" are the cuts of dump["fissures"] (plotting.attach_fissures) with that layer's
    plane."""
    dx = dx or lattice_spacing3d(dump)
    c = dump["columns"]
    z0, z1 = dump["box"][2]
    # particles stay close to their initial layer: select by the initial lattice layer index
    k = layer_values(c["z"] - z0, dx)
    want = int(min(max(round(frac * (z1 - z0) / dx - 0.5), k.min()), k.max()))
    sel = k == want
    sub = {n: v[sel] for n, v in c.items()}
    zl = z0 + (want + 0.5) * dx
    d = {"timestep": dump["timestep"], "natoms": int(sel.sum()), "box": dump["box"][:2] + [[0, 1]],
         "columns": sub, "fissure_lines": fissurefile.slice_lines(dump.get("fissures"), zl)}
    return d, zl


def _slices_png(path, dump, t, title):
    dx = lattice_spacing3d(dump)
    fig = plotting.figure(7.2, 7.6)
    for k, frac in enumerate(DEPTHS):
        r, col = divmod(k, 2)
        ax = fig.add_axes([0.03 + 0.49 * col, 0.52 - 0.43 * r, 0.45, 0.36])
        sub, zl = slice_dump(dump, frac, dx)
        cnt = plotting.draw_pattern(ax, sub, t, None, dx=dx)
        ax.set_title("slice z = %.3g m (%d%% of T): %d cracked" % (zl, round(100 * frac),
                                                                   cnt.get(an.CRACK, 0)), fontsize=8)
    fig.suptitle(title + "\nx-y slices (load along y, upwards) at four depths", fontsize=9)
    plotting.legend(fig)
    plotting.save(fig, path)


def _row_png(path, dump, stages, suptitle):
    names = [s for s in an.STAGES if s in stages]
    n = len(names)
    dx = lattice_spacing3d(dump)
    sub, zl = slice_dump(dump, 0.5, dx)
    fig = plotting.figure(2.6 * n, 3.3)
    for k, name in enumerate(names):
        ax = fig.add_axes([k / n + 0.01, 0.14, 1.0 / n - 0.02, 0.70])
        st = stages[name]
        plotting.draw_pattern(ax, sub, st["time"], "%s\n%.3f MPa, strain %.3g"
                              % (an.STAGE_LABELS[name], st["stress"] * 1e-6, st["strain"]), dx=dx)
    fig.suptitle("%s: mid-depth slice z = %.3g m" % (suptitle, zl), fontsize=9)
    plotting.legend(fig)
    plotting.save(fig, path)


def draw_3d(ax, dump, t, elev, azim, title=None):
    """Failed particles (new cracks red, fissures light blue) in 3D, and faintly the rims of the
    fissures of dump["fissures"] (plotting.attach_fissures); y (load) drawn upwards."""
    c = dump["columns"]
    cls = an.classify(c["i_mode"], c["d_tfail"], t)
    (x0, x1), (y0, y1), (z0, z1) = dump["box"]
    rims = fissurefile.rim_polylines(dump.get("fissures"), dump["box"])
    for p in rims:
        ax.plot(p[:, 0], p[:, 2], p[:, 1], "-", color=plotting.COLORS[an.FISSURE], lw=0.7, alpha=0.8)
    if rims:
        ax.figure._sphfrac_fissure_lines = True
    for k, size, alpha in ((an.FISSURE, 5, 0.6), (an.CRACK, 6, 0.85)):
        m = cls == k
        if m.any():
            ax.scatter(c["x"][m], c["z"][m], c["y"][m], s=size, c=plotting.COLORS[k],
                       alpha=alpha, depthshade=False, edgecolors="none")
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_zlim(y0, y1)
    try:
        ax.set_box_aspect((x1 - x0, z1 - z0, y1 - y0))
    except AttributeError:
        pass
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x [m]", fontsize=7, labelpad=-8)
    ax.set_ylabel("z [m]", fontsize=7, labelpad=-8)
    ax.set_zlabel("y (load) [m]", fontsize=7, labelpad=-8)
    ax.tick_params(labelsize=5, pad=-3)
    if title:
        ax.set_title(title, fontsize=8)


def _cracks3d_png(path, dump, t, title):
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3d projection)
    fig = plotting.figure(9.0, 4.8)
    for k, (elev, azim) in enumerate(((18, -60), (18, 30))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        draw_3d(ax, dump, t, elev, azim, "view from azimuth %d deg, elevation %d deg" % (azim, elev))
    fig.suptitle(title + "\nfailed particles in 3D (matrix not drawn)", fontsize=9)
    from matplotlib.patches import Patch
    handles = [Patch(color=plotting.COLORS[k]) for k in (an.FISSURE, an.CRACK)]
    kw = {}
    if getattr(fig, "_sphfrac_fissure_lines", False):
        from matplotlib.lines import Line2D
        from matplotlib.legend_handler import HandlerTuple
        handles[0] = (handles[0], Line2D([], [], color=plotting.COLORS[an.FISSURE], lw=1.5))
        kw["handler_map"] = {tuple: HandlerTuple(ndivide=None, pad=0.6)}
    fig.legend(handles, [plotting.CLASS_NAMES[k] for k in (an.FISSURE, an.CRACK)], loc="lower center",
               ncol=2, fontsize=8, frameon=False, **kw)
    plotting.save(fig, path)


def _check_3d_dump(dump, path):
    if not is_3d_dump(dump):
        raise an.AnalysisError("%s: the final dump has no z column (not a 3D run)" % path)


def plot_case3d(case_dir, res=None, summ=None):
    """Re-draw the images of one 3D case directory.  Returns the list of files written."""
    written, dump, res, title = plotting.case_images(case_dir, res, summ, _slices_png, _row_png, " (3D)", ", ",
                                                     _check_3d_dump)
    end = res["stages"]["end"]
    p = os.path.join(case_dir, "cracks3d.png")
    _cracks3d_png(p, dump, end["time"], "%s: end of run, strain %.3g" % (title, end["strain"]))
    written.append(p)
    return written


def patterns_grid3d_png(path, family, entries):
    """entries: (label, dump, stages): per scheme the mid-depth slice at the peak and at the end,
    and the 3D view at the end."""
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401
    nrow = max(len(entries), 1)
    cw, rh = 2.4, 2.6
    fig = plotting.figure(3 * cw + 0.6, rh * nrow + 0.8)
    W, H = fig.get_figwidth(), fig.get_figheight()
    for r, (label, dump, stages) in enumerate(entries):
        dx = lattice_spacing3d(dump)
        sub, zl = slice_dump(dump, 0.5, dx)
        bottom = (0.45 + (nrow - 1 - r) * rh + 0.05) / H
        for c, name in enumerate(("peak", "end")):
            ax = fig.add_axes([(0.6 + c * cw + 0.08) / W, bottom, (cw - 0.16) / W, (rh - 0.45) / H])
            st = stages[name]
            plotting.draw_pattern(ax, sub, st["time"], "mid-depth slice, %s\n%.3f MPa"
                                  % (an.STAGE_LABELS[name], st["stress"] * 1e-6), dx=dx)
            if c == 0:
                ax.set_ylabel(label, fontsize=8)
        ax = fig.add_axes([(0.6 + 2 * cw) / W, bottom, cw / W, (rh - 0.3) / H], projection="3d")
        draw_3d(ax, dump, stages["end"]["time"], 18, -60, "3D, end of run")
    fig.suptitle("Scheme %s (3D): crack patterns (first seed of each scheme)" % family, fontsize=10)
    plotting.legend(fig)
    plotting.save(fig, path, dpi=150)


#: 3D trend name -> (varied preset key, axis label, values the other keys must have, family)
TRENDS3D = {
    "diameter": ("diameter_mean", "mean disc diameter [m]", {"number": 43, "dip": 45.0}, "A"),
    "dip": ("dip", "dip of the disc normal from the load axis [deg]",
            {"number": 43, "diameter_mean": 0.04}, "B"),
    "number": ("number", "number of discs N", {"diameter_mean": 0.04, "dip": 45.0}, "C"),
}


def write_sweep_figures3d(root, loaded):
    """fig_curves_{A,B,C}.png, fig_trend_{diameter,dip,number}.png, fig_patterns_{A,B,C}.png of a
    3D sweep directory (loaded: sweep.load_case tuples)."""
    from .specimen import discs3d as dfn3d
    plotting.sweep_figures(root, loaded, dfn3d.NAMES3D, dfn3d.PRESETS3D, dfn3d.DESCRIPTIONS3D, TRENDS3D,
                           patterns_grid3d_png, " (3D)")
