#!/usr/bin/python3
"""Single closed frictional flaw in uniaxial compression (wing cracks): runs the cases, measures the
initiation stress, the kink angle, the direction and the width of the wing cracks, and compares the
initiation with 'sphfrac predict --closed-flaw' (LEFM/MTS and the non-local model's own prediction).

    examples/ucs/wing_study.py [--nx 48] [--KIc 0.125e6] [--two-a 0.0254] [--beta 30,45,60]
                               [--mu 0,0.5] [--failure nonlocal/shear] [--work DIR] [--tag NAME]
                               [--cost BETA,MU [--cost-steps N] [--cost-chunk N]]

Each case is 'tools/sphfrac run --test ucs --nx NX --width 0.076 --height 0.152 --flaw 2A BETA
--flaw-friction MU --var KIc K --var failmodel F --var crackcut yes --var stopfrac 0.7' in
WORK/<case>.  Measured per flaw tip, from the final dump (failure mode and time of every particle,
on the initial positions) and load.csv, over the tensile failures up to the peak within one flaw
length 2a of the tip (and nearer to it than to the other tip):
- initiation: the first tensile failure within 3 spacings of the tip; its applied stress;
- kink: the direction from the tip to the centroid of the wing's failures within 4 spacings of it,
  from the flaw plane (the flaw's outward direction at that tip; MTS: 70.5 deg);
- wing direction: principal axis of the wing's failures between a and 2a from the tip, from the
  loading axis;
- width: failures of the wing per spacing of its length along its principal axis (1 = one
  particle wide);
- growth: the applied stress when the farthest tensile failure of the tip (within 2 flaw lengths,
  nearer to it than to the other tip) is first 2 spacings, a, 2a and 4a from it ('*': after the
  peak, on the falling branch); stable growth needs a rising stress between them.
The model's predictions: 'sphfrac predict --closed-flaw' (tools/sphfraclib/predict_flaw.py): LEFM
(MTS), the disc average of failure nonlocal / nonlocal/shear and the directional window of
nonlocal/gmts and nonlocal/gmts/shear (window_initiation: initiation and kink), each on the
flaw's exact elastic field.  Writes WORK/<tag>.csv and WORK/<tag>.md (table) and prints the table.

--cost BETA,MU: the cost per particle-step of the toughness mode against the paper mode on that
case's deck (run first), measured in ONE process: the deck of the case is set up in three LAMMPS
instances (paper mode: KIc none, crackcut no; failure nonlocal/shear and the study's criterion,
both with the case's crackcut, faces and friction), advanced alternately in chunks of --cost-chunk
steps, each chunk timed, all for the same number of steps (default: up to the case's peak; the
deck's stop is switched off), so that the load of a shared machine hits all alike.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "sphfrac")
sys.path.insert(0, os.path.join(ROOT, "tools"))

from sphfraclib import analysis as an  # noqa: E402
from sphfraclib import predict_flaw as pf  # noqa: E402
from sphfraclib.rocktests import read_atoms  # noqa: E402


def case_name(failure, nx, kic, two_a, beta, mu):
    return "%s_nx%d_K%g_2a%g_b%g_mu%g" % (failure.replace("/", "_"), nx, kic, two_a, beta, mu)


def run_case(work, failure, nx, kic, two_a, beta, mu, extra=(), stopfrac=0.7):
    out = os.path.join(work, case_name(failure, nx, kic, two_a, beta, mu))
    if not os.path.isfile(os.path.join(out, "summary.json")):
        cmd = [sys.executable, TOOL, "run", "--test", "ucs", "--nx", str(nx), "--width", "0.076",
               "--height", "0.152", "--flaw", "%g" % two_a, "%g" % beta, "--flaw-friction", "%g" % mu,
               "--var", "KIc", "%g" % kic, "--var", "failmodel", failure, "--var", "crackcut", "yes",
               "--var", "stopfrac", "%g" % stopfrac, "--out", out, "-q"] + list(extra)
        subprocess.run(cmd, check=True)
    return out


def principal_axis(x, y):
    """Unit vector of the principal axis of the points (None for fewer than 2)."""
    if len(x) < 2:
        return None
    c = np.cov(np.vstack([x - x.mean(), y - y.mean()]))
    w, v = np.linalg.eigh(c)
    return v[:, int(np.argmax(w))]


def measure(out):
    s = json.load(open(os.path.join(out, "summary.json")))
    spec = s["specimen"]
    dx = spec["dx"]
    x1, y1, x2, y2 = spec["flaw"]
    L = math.hypot(x2 - x1, y2 - y1)
    load = np.genfromtxt(os.path.join(out, "load.csv"), delimiter=",", names=True)
    ipk = int(np.argmax(load["stress"]))
    t_peak, peak = float(load["time"][ipk]), float(load["stress"][ipk])
    pos = read_atoms(os.path.join(out, "specimen"))
    dump = an.read_dump(os.path.join(out, "dump.ucs.final.gz"))
    c = dump["columns"]
    ids = c["id"].astype(int)
    mode = c["i_mode"].astype(int)
    tf = c["d_tfail"]
    x0 = np.array([pos[i][0] for i in ids])
    y0 = np.array([pos[i][1] for i in ids])
    tips = [(x1, y1, x1 - x2, y1 - y2), (x2, y2, x2 - x1, y2 - y1)]
    res = {"case": os.path.basename(out), "dx": dx, "peak_MPa": peak / 1e6, "tips": []}
    for k, (tx, ty, ux, uy) in enumerate(tips):
        u = np.array([ux, uy]) / L
        ox, oy = tips[1 - k][0], tips[1 - k][1]
        r = np.hypot(x0 - tx, y0 - ty)
        ro = np.hypot(x0 - ox, y0 - oy)
        wing = (mode == an.MODE_TENSILE) & (tf <= t_peak) & (r <= L) & (r < ro)
        tip = {"init_MPa": None, "kink_deg": None, "wing_from_axis_deg": None, "width": None,
               "n_wing": int(wing.sum())}
        near = wing & (r <= 3.0 * dx)
        if near.any():
            t0 = float(tf[near].min())
            tip["init_MPa"] = float(np.interp(t0, load["time"], load["stress"])) / 1e6
        k4 = wing & (r <= 4.0 * dx)
        if k4.any():
            d = np.array([x0[k4].mean() - tx, y0[k4].mean() - ty])
            tip["kink_deg"] = math.degrees(math.acos(max(-1.0, min(1.0, float(d @ u) / np.linalg.norm(d)))))
        # the same from the first failed particle of the tip (the tip particle lies up to a spacing
        # behind or beside the geometric tip, which biases the centroid direction from the tip)
        tip["kink_from_first_deg"] = None
        if near.any():
            i0 = np.nonzero(near)[0][np.argmin(tf[near])]
            r0 = np.hypot(x0 - x0[i0], y0 - y0[i0])
            k0 = wing & (r0 >= 1.5 * dx) & (r0 <= 4.0 * dx)
            if k0.any():
                d = np.array([x0[k0].mean() - x0[i0], y0[k0].mean() - y0[i0]])
                tip["kink_from_first_deg"] = math.degrees(math.acos(max(-1.0, min(1.0, float(d @ u) / np.linalg.norm(d)))))
        far = wing & (r >= 0.5 * L)
        ax = principal_axis(x0[far], y0[far])
        if ax is not None:
            tip["wing_from_axis_deg"] = math.degrees(math.acos(min(1.0, abs(float(ax[1])))))
        axw = principal_axis(x0[wing], y0[wing])
        if axw is not None:
            p = x0[wing] * axw[0] + y0[wing] * axw[1]
            length = (p.max() - p.min()) / dx + 1.0
            tip["width"] = float(wing.sum() / length)
        # growth: the running farthest distance of the tensile failures of this tip
        grow = (mode == an.MODE_TENSILE) & (r <= 2.0 * L) & (r < ro)
        order = np.argsort(tf[grow], kind="stable")
        tg, rg = tf[grow][order], np.maximum.accumulate(r[grow][order]) if grow.any() else np.array([])
        tip["growth_MPa"] = []
        for reach in (2.0 * dx, 0.5 * L, L, 2.0 * L - dx):
            hit = np.nonzero(rg >= reach)[0]
            if hit.size == 0:
                tip["growth_MPa"].append(None)
                continue
            t_hit = float(tg[hit[0]])
            tip["growth_MPa"].append((float(np.interp(t_hit, load["time"], load["stress"])) / 1e6, t_hit > t_peak))
        res["tips"].append(tip)
    # first failure of any mode and the mode of the failures up to the peak
    failed = (mode == an.MODE_TENSILE) | (mode == an.MODE_SHEAR)
    if failed.any():
        t0 = float(tf[failed].min())
        first = failed & (tf == t0)
        res["first_failure_mode"] = "tensile" if (mode[first] == an.MODE_TENSILE).any() else "shear"
        res["first_failure_MPa"] = float(np.interp(t0, load["time"], load["stress"])) / 1e6
    res["n_tensile_to_peak"] = int(((mode == an.MODE_TENSILE) & (tf <= t_peak)).sum())
    res["n_shear_to_peak"] = int(((mode == an.MODE_SHEAR) & (tf <= t_peak)).sum())
    return res


def fmt(v, f="%.2f"):
    return "-" if v is None else f % v


def growth_text(g):
    """'s1 / s2 / ...' of the growth stresses, '*' after the peak."""
    return " / ".join("-" if v is None else ("%.2f%s" % (v[0], "*" if v[1] else "")) for v in g)


def deck_vars(out):
    """the -var NAME VALUE pairs of a case's LAMMPS command line (summary.json)"""
    cmd = json.load(open(os.path.join(out, "summary.json")))["lammps"]["command"]
    v = {}
    for k in range(len(cmd) - 2):
        if cmd[k] == "-var":
            v[cmd[k + 1]] = cmd[k + 2]
    return v


def cost(out, failure, steps, chunk):
    """Time per particle-step of the paper mode, nonlocal/shear and the study's criterion on the
    deck of case out, in one process (see the module doc); prints and returns the table."""
    sys.path.insert(0, os.path.join(ROOT, "build", "python"))
    from lammps import lammps
    base = deck_vars(out)
    base["data"] = os.path.join(out, base["data"])
    base.update({"dumpevery": "0", "thermoevery": "1000000"})
    if steps is None:
        load = np.genfromtxt(os.path.join(out, "load.csv"), delimiter=",", names=True)
        steps = int(load["step"][int(np.argmax(load["stress"]))])
    modes = [("paper", {"KIc": "none", "crackcut": "no"}), ("nonlocal/shear", {"failmodel": "nonlocal/shear"})]
    if failure != "nonlocal/shear":
        modes.append((failure, {"failmodel": failure}))
    src = open(os.path.join(HERE, "in.ucs")).read().splitlines()
    setup = []
    for line in src:
        if line.startswith("run ") and "nmax" in line:
            break
        setup.append(line)
    tmp = tempfile.mkdtemp(prefix="wing_cost_")
    deck = os.path.join(tmp, "in.setup")
    with open(deck, "w") as fh:
        fh.write("\n".join(setup) + "\n")
    inst = []
    for name, over in modes:
        d = os.path.join(tmp, name.replace("/", "_"))
        os.makedirs(d)
        os.chdir(d)
        v = dict(base, **over)
        args = ["-log", "none", "-screen", "none", "-nocite"]
        for k, val in v.items():
            args += ["-var", k, val]
        lmp = lammps(name="sphfrac", cmdargs=args)
        lmp.command("include %s" % deck)
        lmp.command("unfix stop")
        # the whole range up front: fix vector (the deck's peak) sizes its storage at setup
        lmp.command("run 0 start 0 stop %d" % steps)
        inst.append((name, lmp))
    natoms = int(inst[0][1].get_natoms())
    t = {name: 0.0 for name, _ in inst}
    done = 0
    while done < steps:
        n = min(chunk, steps - done)
        for name, lmp in inst:
            t0 = time.perf_counter()
            lmp.command("run %d start 0 stop %d pre no post no" % (n, steps))
            t[name] += time.perf_counter() - t0
        done += n
    lines = ["case %s, %d atoms, %d steps per mode (chunks of %d, alternating)" % (os.path.basename(out), natoms, steps, chunk),
             "", "| mode | us per particle-step | ratio to paper | failed at the end |", "|---|---|---|---|"]
    for name, lmp in inst:
        lines.append("| %s | %.3f | %.2f | %d |" % (name, 1e6 * t[name] / (steps * natoms), t[name] / t["paper"],
                                                   int(lmp.extract_variable("nf"))))
    for _, lmp in inst:
        lmp.close()
    os.chdir(HERE)
    text = "\n".join(lines)
    print(text)
    return text


def window_values(px, py, pv, sxx, syy, sxy, Rw, n_dir=360):
    """(largest window average, its direction [rad]) at the particle at the origin of the
    samples px, py (relative positions, the particle itself left out), volumes pv and stresses, with
    the weights of the pair style (bell over R_w, cos^6 about the direction, the half disc ahead)."""
    r2 = px * px + py * py
    keep = (r2 > 0.0) & (r2 < Rw * Rw)
    px, py, pv, sxx, syy, sxy = px[keep], py[keep], pv[keep], sxx[keep], syy[keep], sxy[keep]
    wr = (1.0 - (px * px + py * py) / (Rw * Rw)) ** 2 * pv
    ang = np.arctan2(py, px)
    best = (-np.inf, 0.0)
    for th in np.linspace(-math.pi, math.pi, n_dir, endpoint=False):
        c = np.cos(ang - th)
        w = np.where(c > 0.0, c, 0.0) ** 6 * wr
        if w.sum() <= 0.0:
            continue
        sn, cs = math.sin(th), math.cos(th)
        v = float(np.sum(w * (sxx * sn * sn + syy * cs * cs - 2.0 * sxy * sn * cs)) / w.sum())
        if v > best[0]:
            best = (v, th)
    return best


def diagnose(out, kic, sigt=1e6):
    """The directional window at the particles next to the flaw tips in the last dump before the
    first tensile failure, three ways: (a) predicted (window_initiation, exact field, continuous
    quadrature, vertex at the tip), (b) the exact field sampled at the particles (vertex at the
    particle), (c) the SPH stress of the dump; per unit applied stress, with the directions from
    the flaw plane.  (b)/(a) is the sampling by the lattice and the offset of the tip particle,
    (c)/(b) the error of the SPH field; prints and returns the text."""
    import glob
    import gzip
    s = json.load(open(os.path.join(out, "summary.json")))
    spec = s["specimen"]
    dx = spec["dx"]
    x1, y1, x2, y2 = spec["flaw"]
    L = math.hypot(x2 - x1, y2 - y1)
    a = 0.5 * L
    beta = math.atan2(y2 - y1, x2 - x1)
    if beta > 0.5 * math.pi:
        beta -= math.pi
    elif beta < -0.5 * math.pi:
        beta += math.pi
    mu = float(s.get("flaw_friction") or 0.0)
    load = np.genfromtxt(os.path.join(out, "load.csv"), delimiter=",", names=True)
    pr = pf.window_initiation(kic, sigt, a, abs(beta), mu)
    Rw = pr["Rw"]
    dumps = []
    for f in glob.glob(os.path.join(out, "dump.ucs.*.gz")):
        tag = os.path.basename(f).split(".")[2]
        if tag.isdigit():
            dumps.append((int(tag), f))
    dumps.sort()
    steps_t = load["step"]
    chosen = None
    for step, f in dumps:
        d = an.read_dump(f)
        if (d["columns"]["i_mode"].astype(int) == an.MODE_TENSILE).any():
            break
        chosen = (step, d)
    if chosen is None:
        return "no dump before the first failure"
    step, d = chosen
    c = d["columns"]
    sig = float(np.interp(step, steps_t, load["stress"]))
    xc, yc = 0.5 * (x1 + x2), 0.5 * (y1 + y2)
    cb, sb = math.cos(beta), math.sin(beta)
    # flaw axes: x' along the flaw (right tip at +a), y' normal
    X = (c["x"] - xc) * cb + (c["y"] - yc) * sb
    Y = -(c["x"] - xc) * sb + (c["y"] - yc) * cb
    # stresses into the flaw axes
    Sxx = c["d_sxx"] * cb * cb + c["d_syy"] * sb * sb + 2 * c["d_sxy"] * sb * cb
    Syy = c["d_sxx"] * sb * sb + c["d_syy"] * cb * cb - 2 * c["d_sxy"] * sb * cb
    Sxy = (c["d_syy"] - c["d_sxx"]) * sb * cb + c["d_sxy"] * (cb * cb - sb * sb)
    intact = c["i_mode"].astype(int) == 1
    vol = np.full(X.shape, dx * dx)
    nt = load["n_tensile"]
    first = float(load["stress"][int(np.argmax(nt > 0))]) if (nt > 0).any() else float("nan")
    lines = ["%s: dump step %d, applied %.3f MPa (first tensile failure at %.3f MPa); R_w = %.2f mm = %.2f dx" % (
        os.path.basename(out), step, sig / 1e6, first / 1e6, 1e3 * Rw, Rw / dx),
        "predicted (a): window max %.4f x sigma at %.1f deg" % (pr["avg_max"], math.degrees(pr["kink"]))]
    for side in (1.0, -1.0):
        # the tip at x' = side a; the other tip mirrored (the field is antisymmetric about the centre)
        Xs, Ys = side * X, side * Y
        near = intact & (np.hypot(Xs - a, Ys) <= 1.5 * dx)
        best = None
        for i in np.nonzero(near)[0]:
            sel = intact & (np.hypot(Xs - Xs[i], Ys - Ys[i]) < Rw)
            sel[i] = False
            px, py = Xs[sel] - Xs[i], Ys[sel] - Ys[i]
            ex = pf.flaw_stress(Xs[sel], Ys[sel], a, abs(beta), mu, 1.0)
            vb, tb = window_values(px, py, vol[sel], *ex, Rw)
            # SPH stress in the mirrored axes: a rotation by pi leaves the tensor unchanged
            vc, tcc = window_values(px, py, vol[sel], Sxx[sel], Syy[sel], Sxy[sel], Rw)
            vc /= sig
            # exact at the particle itself (the gate)
            s1e = pf.principal_max(*[float(v[0]) for v in pf.flaw_stress(np.array([Xs[i]]), np.array([Ys[i]]), a, abs(beta), mu, 1.0)])[0]
            rec = (vc, i, vb, tb, tcc, s1e)
            if best is None or vc > best[0]:
                best = rec
        if best is None:
            continue
        vc, i, vb, tb, tcc, s1e = best
        # sense of the polar angles: the mirrored tip's wing leaves at positive angles too
        lines.append("tip %s, particle at (%.2f, %.2f) dx from it: (b) exact field sampled %.4f x sigma at %.1f deg, "
                     "(c) SPH stress %.4f x sigma at %.1f deg; (b)/(a) %.3f, (c)/(b) %.3f" % (
                         "+a" if side > 0 else "-a", (Xs[i] - a) / dx, Ys[i] / dx, vb, math.degrees(tb), vc,
                         math.degrees(tcc), vb / pr["avg_max"], vc / vb))
        # the SPH stress against the exact one away from the tip: the stress normal to the predicted
        # kink direction, mean over the particles of rings about the tip within 30 deg of that direction
        th = pr["kink"]
        sn, cs = math.sin(th), math.cos(th)
        rr = np.hypot(Xs - a, Ys)
        ang = np.arctan2(Ys, Xs - a)
        ex = pf.flaw_stress(Xs, Ys, a, abs(beta), mu, sig)
        nn_ex = ex[0] * sn * sn + ex[1] * cs * cs - 2.0 * ex[2] * sn * cs
        nn_sph = Sxx * sn * sn + Syy * cs * cs - 2.0 * Sxy * sn * cs
        ring = []
        for r0, r1 in ((0.0, 1.5), (1.5, 3.0), (3.0, 6.0), (6.0, 10.0)):
            m = intact & (rr >= r0 * dx) & (rr < r1 * dx) & (np.abs(np.angle(np.exp(1j * (ang - th)))) < math.radians(30))
            if m.any():
                ring.append("%g-%g dx: SPH %.3f, exact %.3f MPa" % (r0, r1, nn_sph[m].mean() / 1e6, nn_ex[m].mean() / 1e6))
        lines.append("  stress normal to the predicted kink direction, ahead of the tip within 30 deg of it: " + "; ".join(ring))
    text = "\n".join(lines)
    print(text)
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--nx", type=int, default=48)
    p.add_argument("--KIc", type=float, default=0.125e6)
    p.add_argument("--two-a", type=float, default=0.0254)
    p.add_argument("--beta", default="30,45,60")
    p.add_argument("--mu", default="0,0.5")
    p.add_argument("--failure", default="nonlocal/shear")
    p.add_argument("--work", default=os.path.join(HERE, "wing_runs"))
    p.add_argument("--tag", default="wing")
    p.add_argument("--stopfrac", type=float, default=0.7, help="stop after the load fell below this fraction of "
                   "its peak (default 0.7; the measures are up to the peak)")
    p.add_argument("--cost", metavar="BETA,MU", help="measure the cost on this case instead of the study")
    p.add_argument("--cost-steps", type=int, help="steps per mode (default: up to the case's peak)")
    p.add_argument("--cost-chunk", type=int, default=500)
    p.add_argument("--diagnose", metavar="CASE_DIR", help="the window at the tips before initiation "
                   "of a case run with --dumpevery (predicted, exact field on the particles, SPH stress)")
    a = p.parse_args()
    if a.diagnose:
        diagnose(a.diagnose, a.KIc)
        return
    os.makedirs(a.work, exist_ok=True)
    if a.cost:
        beta, mu = (float(v) for v in a.cost.split(","))
        out = run_case(a.work, a.failure, a.nx, a.KIc, a.two_a, beta, mu)
        text = cost(out, a.failure, a.cost_steps, a.cost_chunk)
        with open(os.path.join(a.work, a.tag + "_cost.md"), "w") as fh:
            fh.write(text + "\n")
        return
    window = "gmts" in a.failure
    rows = []
    for beta in [float(b) for b in a.beta.split(",")]:
        for mu in [float(m) for m in a.mu.split(",")]:
            out = run_case(a.work, a.failure, a.nx, a.KIc, a.two_a, beta, mu, stopfrac=a.stopfrac)
            m = measure(out)
            pr = pf.predictions(a.KIc, 1e6, 0.5 * a.two_a, math.radians(beta), mu)
            init = [t["init_MPa"] for t in m["tips"] if t["init_MPa"] is not None]
            # the criterion's own prediction: the window for the gmts criteria, else the disc
            own = pr["window"] if window else pr["nonlocal"]
            own_kink = pr["window_kink_deg"] if window else pr["nonlocal_crack_deg"]
            row = {"beta": beta, "mu": mu, "nx": a.nx, "dx_mm": 1e3 * m["dx"],
                   "l_over_dx": pr["l"] / m["dx"], "a_over_l": pr["a_over_l"],
                   "init_MPa": min(init) if init else None,
                   "lefm_MPa": pr["lefm"] / 1e6 if pr["lefm"] else None,
                   "nonlocal_MPa": pr["nonlocal"] / 1e6 if pr["nonlocal"] else None,
                   "window_MPa": pr["window"] / 1e6 if pr["window"] else None,
                   "model_MPa": own / 1e6 if own else None,
                   "first_failure": "%s %.2f" % (m.get("first_failure_mode", "-"), m.get("first_failure_MPa", float("nan"))),
                   "peak_MPa": m["peak_MPa"],
                   "kink_deg": [t["kink_deg"] for t in m["tips"]],
                   "kink_from_first_deg": [t["kink_from_first_deg"] for t in m["tips"]],
                   "axis_from_flaw_deg": 90.0 - beta,
                   "nl_kink_deg": pr["nonlocal_crack_deg"],
                   "window_kink_deg": pr["window_kink_deg"],
                   "model_kink_deg": own_kink,
                   "wing_from_axis_deg": [t["wing_from_axis_deg"] for t in m["tips"]],
                   "width": [t["width"] for t in m["tips"]],
                   "n_wing": [t["n_wing"] for t in m["tips"]],
                   "growth_MPa": [t["growth_MPa"] for t in m["tips"]],
                   "n_tensile_to_peak": m["n_tensile_to_peak"], "n_shear_to_peak": m["n_shear_to_peak"],
                   "case": m["case"]}
            row["init_over_peak"] = (row["init_MPa"] / row["peak_MPa"]) if row["init_MPa"] else None
            row["init_over_model"] = (row["init_MPa"] / row["model_MPa"]) if (row["init_MPa"] and row["model_MPa"]) else None
            row["init_over_lefm"] = (row["init_MPa"] / row["lefm_MPa"]) if (row["init_MPa"] and row["lefm_MPa"]) else None
            rows.append(row)
    two = lambda v, f="%.0f": "/".join(fmt(x, f) for x in v)
    head = ("| beta | mu | l/dx | a/l | initiation [MPa] | model pred. | vs model | LEFM | vs LEFM | first failure "
            "| peak [MPa] | init/peak | kink from flaw (tips) | model kink | wing from axis | width [particles] "
            "| tensile/shear to peak |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        lines.append("| %g | %g | %.1f | %.2f | %s | %s | %s | %s | %s | %s | %.2f | %s | %s | %s | %s | %s | %d/%d |" % (
            r["beta"], r["mu"], r["l_over_dx"], r["a_over_l"], fmt(r["init_MPa"]), fmt(r["model_MPa"]),
            fmt(r["init_over_model"]), fmt(r["lefm_MPa"]), fmt(r["init_over_lefm"]), r["first_failure"],
            r["peak_MPa"], fmt(r["init_over_peak"]), two(r["kink_deg"]), fmt(r["model_kink_deg"], "%.0f"),
            two(r["wing_from_axis_deg"]), two(r["width"], "%.2f"), r["n_tensile_to_peak"], r["n_shear_to_peak"]))
    lines += ["", "kink measured from the first failed particle of each tip (to the centroid of the wing's "
              "failures 1.5-4 dx from it), against the loading axis's angle from the flaw plane (90 - beta):", ""]
    for r in rows:
        lines.append("- beta %g mu %g: %s (axis %.0f, model %s)" % (r["beta"], r["mu"], two(r["kink_from_first_deg"]),
                                                              r["axis_from_flaw_deg"], fmt(r["model_kink_deg"], "%.0f")))
    lines += ["", "model pred. / model kink: %s; growth (applied stress [MPa] when a tip's farthest tensile "
              "failure is 2 dx / a / 2a / 4a from it, '*' after the peak; tip 1 | tip 2):" %
              ("the window of nonlocal/gmts (predict_flaw.window_initiation)" if window else
               "the disc average (predict_flaw.nonlocal_initiation)"), ""]
    for r in rows:
        lines.append("- beta %g mu %g: %s | %s" % (r["beta"], r["mu"], growth_text(r["growth_MPa"][0]),
                                                  growth_text(r["growth_MPa"][1])))
    table = "\n".join(lines)
    print(table)
    with open(os.path.join(a.work, a.tag + ".md"), "w") as fh:
        fh.write(table + "\n")
    with open(os.path.join(a.work, a.tag + ".csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        keys = list(rows[0].keys())
        w.writerow(keys)
        for r in rows:
            w.writerow([r[k] for k in keys])


if __name__ == "__main__":
    main()
