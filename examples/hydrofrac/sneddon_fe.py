#!/usr/bin/python3
"""Reference volume of a pressurised centre crack in a finite rectangular plate (free edges, plane strain),
from a finite-element solution (bilinear quadrilaterals, 2x2 Gauss points) of one quarter of the plate.

    /usr/bin/python3 sneddon_fe.py [--wfac 10] [--hfac H/a] [--n 40] [--profile w.txt]   (prints V / V_Sneddon)

The crack is the segment |x| < a on y = 0 with a uniform pressure p on its faces; the plate is
|x| < W/2, |y| < H/2 with free edges. Symmetry: u_x = 0 on x = 0, u_y = 0 on y = 0 beyond the tip.
The mesh is a tensor product graded towards the tip (x = a, y = 0); the volume V = 4 int_0^a u_y(x, 0) dx
is extrapolated from three meshes (n, 2n/√2, 2n: Richardson with the observed order). Infinite plate:
V_Sneddon = 2 pi p a^2 / E'. The ratio does not depend on p, E, nu or a (linear elasticity, self-similar)
except through nu in the plane-strain moduli (used here: nu = 0.2).
"""
import argparse
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def graded(length, h0, hcap, growth=1.08):
    """Nodes 0 .. length, spacing h0 at 0 growing by 'growth' per interval up to hcap."""
    s, h = [0.0], h0
    while s[-1] + h < length * (1 - 1e-9):
        s.append(s[-1] + h)
        h = min(h * growth, hcap)
    if length - s[-1] < 0.3 * h and len(s) > 1:
        s[-1] = length
    else:
        s.append(length)
    return np.array(s)


def solve(wfac, hfac, n, nu=0.2, E=1.0, p=1.0, a=1.0, profile=None):
    # fine at the tip (h0 = a / n / 10), at most a / n along the crack, coarsening away from it
    h0 = a / n / 10.0
    left = a - graded(a, h0, a / n)[::-1]
    right = a + graded(0.5 * wfac * a - a, h0, 1e9)
    xs = np.unique(np.concatenate([left, right]))
    ys = graded(0.5 * hfac * a, h0, 1e9)
    nx, ny = len(xs), len(ys)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    node = np.arange(nx * ny).reshape(nx, ny)
    # plane strain elasticity matrix
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    G = E / (2 * (1 + nu))
    D = np.array([[lam + 2 * G, lam, 0], [lam, lam + 2 * G, 0], [0, 0, G]])
    e0 = node[:-1, :-1].ravel()
    e1 = node[1:, :-1].ravel()
    e2 = node[1:, 1:].ravel()
    e3 = node[:-1, 1:].ravel()
    conn = np.stack([e0, e1, e2, e3], axis=1)
    hx = (X[1:, :-1] - X[:-1, :-1]).ravel()
    hy = (Y[:-1, 1:] - Y[:-1, :-1]).ravel()
    ne = len(hx)
    K = np.zeros((ne, 8, 8))
    g = 1.0 / np.sqrt(3.0)
    for xi in (-g, g):
        for eta in (-g, g):
            dN_dxi = 0.25 * np.array([-(1 - eta), (1 - eta), (1 + eta), -(1 + eta)])
            dN_deta = 0.25 * np.array([-(1 - xi), -(1 + xi), (1 + xi), (1 - xi)])
            dNdx = dN_dxi[None, :] * (2.0 / hx)[:, None]
            dNdy = dN_deta[None, :] * (2.0 / hy)[:, None]
            B = np.zeros((ne, 3, 8))
            B[:, 0, 0::2] = dNdx
            B[:, 1, 1::2] = dNdy
            B[:, 2, 0::2] = dNdy
            B[:, 2, 1::2] = dNdx
            detJ = 0.25 * hx * hy
            K += np.einsum("eki,kl,elj->eij", B, D, B) * detJ[:, None, None]
    dofs = np.empty((ne, 8), dtype=np.int64)
    dofs[:, 0::2] = 2 * conn
    dofs[:, 1::2] = 2 * conn + 1
    rows = np.repeat(dofs, 8, axis=1).ravel()
    cols = np.tile(dofs, (1, 8)).ravel()
    ndof = 2 * nx * ny
    Kg = sp.csr_matrix((K.ravel(), (rows, cols)), shape=(ndof, ndof))
    # pressure p on the crack face y = 0, x < a (traction +p in y on the upper half): consistent loads
    f = np.zeros(ndof)
    bottom = node[:, 0]
    for k in range(nx - 1):
        x0, x1 = xs[k], xs[k + 1]
        if x1 <= a + 1e-12:
            L = x1 - x0
            f[2 * bottom[k] + 1] += 0.5 * p * L
            f[2 * bottom[k + 1] + 1] += 0.5 * p * L
    fixed = list(2 * node[0, :])                                    # u_x = 0 on x = 0
    fixed += [2 * bottom[k] + 1 for k in range(nx) if xs[k] >= a - 1e-12]   # u_y = 0 beyond the tip
    free = np.setdiff1d(np.arange(ndof), np.array(fixed))
    u = np.zeros(ndof)
    u[free] = spla.spsolve(Kg[free][:, free].tocsc(), f[free])
    uy = u[2 * bottom + 1]
    m = xs <= a + 1e-12
    V = 4.0 * np.trapz(uy[m], xs[m])
    Ep = E / (1 - nu * nu)
    if profile:
        # the opening w = 2 u_y on the crack line, in units of Sneddon's centre opening 4 p a / E'
        np.savetxt(profile, np.column_stack([xs[m] / a, 2 * uy[m] / (4 * p * a / Ep)]),
                   header="x/a w/(4pa/E') (finite plate, finite elements)")
    return V / (2 * np.pi * p * a * a / Ep)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wfac", type=float, default=10.0, help="plate width / a")
    ap.add_argument("--hfac", type=float, default=None, help="plate height / a (default: the width)")
    ap.add_argument("--n", type=int, default=120, help="intervals along x of the coarsest mesh")
    ap.add_argument("--nu", type=float, default=0.2)
    ap.add_argument("--profile", default=None, help="write the opening profile of the finest mesh to this file")
    args = ap.parse_args()
    hfac = args.hfac if args.hfac else args.wfac
    ns = [args.n, int(round(args.n * np.sqrt(2))), 2 * args.n]
    r = [solve(args.wfac, hfac, n, nu=args.nu, profile=(args.profile if n == ns[-1] else None)) for n in ns]
    # Richardson with the observed order (mesh ratio sqrt 2)
    d1, d2 = r[1] - r[0], r[2] - r[1]
    if d1 != 0 and d2 / d1 > 0 and d2 / d1 < 1:
        q = d2 / d1
        rinf = r[2] + d2 * q / (1 - q)
    else:
        rinf = r[2]
    print(f"W/a {args.wfac:g} H/a {hfac:g} nu {args.nu:g}: V/V_Sneddon meshes {r[0]:.5f} {r[1]:.5f} {r[2]:.5f} "
          f"extrapolated {rinf:.5f}")


if __name__ == "__main__":
    main()
