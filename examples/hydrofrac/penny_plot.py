#!/usr/bin/env python3
"""Opening profile of the penny-shaped crack (in.penny) against Sneddon's w(r).

    penny_plot.py OUT.png penny_opening_nR4_L4.txt [penny_opening_nR6_L4.txt ...] [--R 0.05] [--p 1e6]
                  [--finite F] [--title TEXT]

Each input is the dump of in.penny: the two particle layers next to the disc (id, initial x y z,
final x y z). The opening of a column (x, y) is the change of the z distance between its particle
above the disc and its particle below; r its initial distance from the disc axis. Plotted: every
column (dots) and the mean over rings of one spacing (line), with Sneddon's
w(r) = (8 p R/(pi E')) sqrt(1 - r^2/R^2). Printed per file: the centre opening (mean of the columns
within one spacing of the axis) against 8pR/(pi E') and the layer volume sum(w dx^2) against
16 p R^3/(3 E').
"""
import argparse
import math
import re

import numpy as np


def read_layers(path):
    rows = []
    with open(path) as f:
        lines = f.readlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    for line in lines[start:]:
        if line.strip():
            rows.append([float(v) for v in line.split()])
    return np.array(rows)


def columns(data):
    """(r, opening, dx) for every column of two particles on either side of z = 0."""
    x0, y0, z0, z = data[:, 1], data[:, 2], data[:, 3], data[:, 6]
    dz = np.abs(z0)
    dx = 2.0 * np.min(dz)
    key = {}
    for k in range(len(x0)):
        c = (round(x0[k] / dx * 2), round(y0[k] / dx * 2))
        key.setdefault(c, [None, None])[0 if z0[k] > 0 else 1] = k
    r, w = [], []
    for (cx, cy), (a, b) in key.items():
        if a is None or b is None:
            continue
        r.append(math.hypot(x0[a], y0[a]))
        w.append((z[a] - z[b]) - (z0[a] - z0[b]))
    return np.array(r), np.array(w), dx


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("files", nargs="+")
    ap.add_argument("--R", type=float, default=0.05)
    ap.add_argument("--p", type=float, default=1e6)
    ap.add_argument("--E", type=float, default=17e9)
    ap.add_argument("--nu", type=float, default=0.2)
    ap.add_argument("--finite", type=float, default=None, metavar="F",
                    help="also draw Sneddon's profile times F (a finite body's volume factor, dashed)")
    ap.add_argument("--title", default="Penny-shaped crack under pressure p")
    a = ap.parse_args()
    Ep = a.E / (1 - a.nu ** 2)
    w0 = 8 * a.p * a.R / (math.pi * Ep)
    Vs = 16 * a.p * a.R ** 3 / (3 * Ep)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    rr = np.linspace(0, 1, 200)
    ax.plot(rr, np.sqrt(1 - rr ** 2), "k-", lw=2, label="Sneddon (infinite body)")
    if a.finite:
        ax.plot(rr, a.finite * np.sqrt(1 - rr ** 2), "k--", lw=1, label="Sneddon x %.3f (finite body)" % a.finite)
    for path in a.files:
        r, w, dx = columns(read_layers(path))
        m = re.search(r"nR(\d+)(?:_L(\d+))?", path)
        lab = ("R/dx = %s" % m.group(1) + (", L = %s R" % m.group(2) if m.group(2) else "")) if m else path
        nb = int(math.ceil(r.max() / dx))
        edges = np.arange(nb + 1) * dx
        idx = np.digitize(r, edges) - 1
        rc = np.array([r[idx == k].mean() for k in range(nb) if np.any(idx == k)])
        wc = np.array([w[idx == k].mean() for k in range(nb) if np.any(idx == k)])
        line, = ax.plot(rc / a.R, wc / w0, "-", label=lab)
        ax.plot(r / a.R, w / w0, ".", ms=2, color=line.get_color(), alpha=0.4)
        centre = w[r < dx].mean()
        vlayer = w.sum() * dx * dx
        print("%s: dx %.4g centre opening %.4g m = %.4f of 8pR/(pi E'); layer volume %.4g m3 = %.4f of "
              "16pR^3/(3E')" % (path, dx, centre, centre / w0, vlayer, vlayer / Vs))
    ax.set_xlim(0, 1.6)
    ax.set_xlabel("r / R")
    ax.set_ylabel("opening w / (8 p R / (pi E'))")
    ax.set_title(a.title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)


if __name__ == "__main__":
    main()
