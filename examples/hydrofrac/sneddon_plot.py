#!/usr/bin/python3
"""Opening profiles of in.sneddon runs against Sneddon's w(x) = (4p/E')sqrt(a^2 - x^2).

    /usr/bin/python3 sneddon_plot.py OUT.png opening_na5.txt opening_na10.txt ...   (run where the files are)
    options (before OUT.png): --wfac W/a (plate side / a, for the title; default 10)
                              --fe FILE (the finite plate's profile of sneddon_fe.py --profile FILE)

The opening of a column is the difference of the y displacements of the particles just above and just
below the crack (the rows at y = +-dx/2)."""
import sys
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

a, p, E, nu = 0.05, 1e6, 17e9, 0.2
Ep = E / (1 - nu * nu)


def opening(path):
    rows = np.loadtxt(path, skiprows=9)
    x0, y0, y = rows[:, 1], rows[:, 2], rows[:, 4]
    dy = np.min(np.abs(y0))
    up, lo = y0 > 0, y0 < 0
    xs = np.unique(np.round(x0 / dy) * dy)
    w = []
    for xv in xs:
        iu = up & (np.abs(x0 - xv) < 0.25 * dy) & (np.abs(y0 - dy) < 0.25 * dy)
        il = lo & (np.abs(x0 - xv) < 0.25 * dy) & (np.abs(y0 + dy) < 0.25 * dy)
        if iu.any() and il.any():
            w.append((xv, (y[iu] - y0[iu]).mean() - (y[il] - y0[il]).mean()))
    return np.array(w), 2 * dy


args = sys.argv[1:]
wfac, fe = 10.0, None
while args and args[0].startswith("--"):
    if args[0] == "--wfac":
        wfac = float(args[1])
    elif args[0] == "--fe":
        fe = args[1]
    else:
        sys.exit(f"sneddon_plot.py: unknown option {args[0]} (allowed --wfac, --fe)")
    args = args[2:]
out = args[0]
fig, ax = plt.subplots(figsize=(6.4, 4.0))
xx = np.linspace(-a, a, 400)
ax.plot(xx / a, 4 * p / Ep * np.sqrt(a * a - xx * xx) * 1e6, "k-", label="Sneddon $4p/E'\\sqrt{a^2-x^2}$ (infinite plate)")
if fe:
    prof = np.loadtxt(fe)
    xf = np.concatenate([-prof[::-1, 0], prof[:, 0]])
    wf = np.concatenate([prof[::-1, 1], prof[:, 1]]) * 4 * p * a / Ep
    ax.plot(xf, wf * 1e6, "k--", label=f"finite plate W = {wfac:g} a (finite elements)")
for path in args[1:]:
    w, dx = opening(path)
    ax.plot(w[:, 0] / a, w[:, 1] * 1e6, "o-", ms=3, label=f"SPH a/dx = {a / dx:.0f}")
ax.set_xlim(-1.6, 1.6)
ax.set_xlabel("x / a")
ax.set_ylabel("opening w (µm)")
ax.set_title(f"Pressurised crack, p = 1 MPa, plane strain, W = {wfac:g} a")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=120)
