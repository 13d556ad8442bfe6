"""Tests of the 3D disc-fissure generator (`sphfrac fissures --dim 3`, tools/sphfraclib/dfn3d.py):
Fisher statistics, diameter distributions, disc geometry, P32, pre-failed particles, golden files,
every bad input."""

import math
import os
import shutil

import numpy as np
import pytest

from conftest import GOLDEN, read_data, read_header, run_tool
from sphfraclib import cli, dfn3d
from sphfraclib.lcg import LCG


def main_inproc(argv, capsys):
    """Run `sphfrac ARGV` in this process: (exit code, stdout, stderr)."""
    try:
        rc = cli.main([str(a) for a in argv])
    except SystemExit as e:
        rc = e.code
    out = capsys.readouterr()
    return rc, out.out, out.err


def make3d(tmp_path, capsys, *args, name="b.data"):
    out = tmp_path / name
    rc, so, se = main_inproc(["fissures", "--dim", "3", "-o", out] + list(args), capsys)
    assert rc == 0, se
    return out


def read_discs(path):
    d = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        d.append([float(v) for v in line.split()])
    return np.array(d).reshape(-1, 7)


# ---------------------------------------------------------------- Fisher orientation

@pytest.mark.parametrize("kappa", [2.0, 10.0, 131.3])
def test_fisher_statistics_1e5_samples(kappa):
    rng = LCG.from_set("minstd", seed=11)
    mean = dfn3d.pole_vector(35.0, 120.0)
    frame = dfn3d._frame(mean)
    n = 100000
    v = np.array([dfn3d.sample_pole(rng, "fisher", mean, kappa, frame) for _ in range(n)])
    assert np.allclose(np.linalg.norm(v, axis=1), 1.0)
    # mean resultant length vs coth(kappa) - 1/kappa; its direction is the mean pole
    res = v.sum(axis=0) / n
    rbar = np.linalg.norm(res)
    expect = dfn3d.fisher_mean_resultant(kappa)
    sd = math.sqrt(max(1.0 / kappa ** 2 - 1.0 / math.sinh(kappa) ** 2, 1e-12) / n) \
        if kappa < 300 else 1.0 / (kappa * math.sqrt(n))
    assert abs(rbar - expect) < 4 * sd + 1e-6, (rbar, expect, sd)
    assert math.degrees(math.acos(np.dot(res / rbar, mean))) < 1.0
    # angles from the mean pole: Kolmogorov-Smirnov against the Fisher CDF (1 % level 1.63/sqrt n)
    theta = np.sort(np.arccos(np.clip(v @ mean, -1.0, 1.0)))
    F = dfn3d.fisher_cdf(theta, kappa)
    k = np.arange(1, n + 1)
    D = max(np.max(k / n - F), np.max(F - (k - 1) / n))
    assert D < 1.63 / math.sqrt(n), D
    # azimuth about the mean pole uniform: mean of exp(i phi) ~ 0
    e1, e2 = frame
    phi = np.arctan2(v @ e2, v @ e1)
    assert abs(np.mean(np.exp(1j * phi))) < 4.0 / math.sqrt(n)


def test_uniform_orientation_and_fixed():
    rng = LCG.from_set("minstd", seed=3)
    m = dfn3d.pole_vector(45.0, 0.0)
    v = np.array([dfn3d.sample_pole(rng, "uniform", m, 0.0) for _ in range(20000)])
    assert np.linalg.norm(v.mean(axis=0)) < 4.0 / math.sqrt(3 * 20000) * math.sqrt(3)
    assert abs(np.mean(v[:, 1] ** 2) - 1.0 / 3.0) < 0.01      # isotropic second moment
    state = rng.state
    f = dfn3d.sample_pole(rng, "fixed", m, 0.0)
    assert np.array_equal(f, m) and rng.state == state          # no random numbers used


@pytest.mark.parametrize("dip,dipdir", [(0.0, 0.0), (30.0, 0.0), (45.0, 90.0), (60.0, 200.0),
                                        (90.0, 315.0), (10.0, 359.0)])
def test_dip_and_dip_direction_round_trip(dip, dipdir):
    n = dfn3d.pole_vector(dip, dipdir)
    assert math.isclose(n[1], math.cos(math.radians(dip)), abs_tol=1e-15)
    d, a = dfn3d.dip_dipdir(n)
    assert math.isclose(d, dip, abs_tol=1e-9)
    if dip > 0.0 and dip < 90.0:
        assert math.isclose(a, dipdir, abs_tol=1e-9)
    d2, a2 = dfn3d.dip_dipdir(-n)                                # the sign of a normal is irrelevant
    assert math.isclose(d2, d, abs_tol=1e-9)


# ---------------------------------------------------------------- diameters

def _cfg(**kw):
    c = {"diameter_dist": "normal", "diameter_mean": 0.04, "diameter_sigma": 0.01,
         "diameter_min": 0.01, "diameter_max": 0.2, "powerlaw_exponent": None, "max_tries": 1000}
    c.update(kw)
    return c


def _ks(sample, cdf):
    x = np.sort(sample)
    n = x.size
    F = cdf(x)
    k = np.arange(1, n + 1)
    return max(np.max(k / n - F), np.max(F - (k - 1) / n))


def test_lognormal_diameters_have_the_requested_mean_and_sigma():
    rng = LCG.from_set("minstd", seed=5)
    cfg = _cfg(diameter_dist="lognormal", diameter_min=1e-6, diameter_max=10.0)
    d = np.array([dfn3d.sample_diameter(rng, cfg, RuntimeError) for _ in range(40000)])
    assert abs(d.mean() - 0.04) < 0.0003
    assert abs(d.std() - 0.01) < 0.0003
    s2 = math.log(1 + (0.01 / 0.04) ** 2)
    from math import erf
    cdf = np.vectorize(lambda x: 0.5 * (1 + erf((math.log(x) - (math.log(0.04) - s2 / 2))
                                                 / math.sqrt(2 * s2))))
    assert _ks(d, cdf) < 1.63 / math.sqrt(d.size)


@pytest.mark.parametrize("a", [1.0, 2.5, 4.0])
def test_truncated_power_law(a):
    rng = LCG.from_set("minstd", seed=9)
    lo, hi = 0.01, 0.1
    cfg = _cfg(diameter_dist="powerlaw", diameter_min=lo, diameter_max=hi, powerlaw_exponent=a)
    d = np.array([dfn3d.sample_diameter(rng, cfg, RuntimeError) for _ in range(20000)])
    assert d.min() >= lo and d.max() <= hi
    if a == 1.0:
        cdf = lambda x: np.log(x / lo) / math.log(hi / lo)        # noqa: E731
    else:
        e = 1 - a
        cdf = lambda x: (x ** e - lo ** e) / (hi ** e - lo ** e)  # noqa: E731
    assert _ks(d, cdf) < 1.63 / math.sqrt(d.size)


def test_bounded_normal_and_mean_area():
    rng = LCG.from_set("minstd", seed=2)
    cfg = _cfg(diameter_min=0.03, diameter_max=0.05)
    d = np.array([dfn3d.sample_diameter(rng, cfg, RuntimeError) for _ in range(20000)])
    assert d.min() >= 0.03 and d.max() <= 0.05
    assert abs(np.mean(math.pi * d ** 2 / 4) / dfn3d.mean_disc_area(cfg) - 1) < 0.005


# ---------------------------------------------------------------- geometry

def test_segment_crosses_disc_python_twin():
    c, n = np.zeros(3), np.array([0.0, 0.0, 1.0])
    assert dfn3d.segment_crosses_disc([0.3, 0.2, -0.5], [0.3, 0.2, 0.5], c, n, 1.0)
    assert not dfn3d.segment_crosses_disc([1.01, 0, -0.5], [1.01, 0, 0.5], c, n, 1.0)
    assert not dfn3d.segment_crosses_disc([-0.5, 0, 0], [0.5, 0, 0], c, n, 1.0)
    assert dfn3d.segment_crosses_disc([0.5, 0, 0], [0.5, 0, 1], c, n, 1.0)


def test_disc_area_in_box():
    box = (0.0, 1.0, 0.0, 1.0, 0.0, 1.0)
    r = 0.2
    full = math.pi * r * r
    y = np.array([0.0, 1.0, 0.0])
    assert dfn3d.disc_area_in_box([0.5, 0.5, 0.5], y, r, box) == full
    assert math.isclose(dfn3d.disc_area_in_box([0.0, 0.5, 0.5], y, r, box), full / 2, rel_tol=1e-4)
    assert math.isclose(dfn3d.disc_area_in_box([0.0, 0.5, 0.0], y, r, box), full / 4, rel_tol=1e-4)
    # a chord cut: centre 0.1 inside the face x = 0 -> segment area r^2 (pi - acos(h/r)) + h sqrt(r^2-h^2)
    h = 0.1
    seg = r * r * (math.pi - math.acos(h / r)) + h * math.sqrt(r * r - h * h)
    assert math.isclose(dfn3d.disc_area_in_box([h, 0.5, 0.5], y, r, box), seg, rel_tol=1e-4)
    assert dfn3d.disc_area_in_box([-0.3, 0.5, 0.5], y, r, box) == 0.0
    # tilted disc near a face: Monte Carlo check
    n = dfn3d.pole_vector(50.0, 30.0)
    c = np.array([0.08, 0.95, 0.5])
    a = dfn3d.disc_area_in_box(c, n, 0.15, box)
    e1, e2 = dfn3d._frame(n)
    rng = np.random.default_rng(1)
    rr = 0.15 * np.sqrt(rng.random(400000))
    t = 2 * math.pi * rng.random(400000)
    p = c + rr[:, None] * (np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2)
    inside = np.all((p >= 0.0) & (p <= 1.0), axis=1).mean()
    assert abs(a / (math.pi * 0.15 ** 2) - inside) < 0.004


def _dense(c, n, r, k=60):
    e1, e2 = dfn3d._frame(n)
    rr, tt = np.meshgrid(np.linspace(0, r, k), np.linspace(0, 2 * math.pi, 4 * k, endpoint=False))
    return np.asarray(c) + (rr * np.cos(tt)).ravel()[:, None] * e1 + (rr * np.sin(tt)).ravel()[:, None] * e2


def test_disc_distance_against_brute_force():
    rng = np.random.default_rng(4)
    for _ in range(12):
        a = (rng.random(3), dfn3d._canonical(rng.normal(size=3)), 0.1 + 0.2 * rng.random())
        b = (rng.random(3) + 0.3, dfn3d._canonical(rng.normal(size=3)), 0.1 + 0.2 * rng.random())
        d = dfn3d.disc_distance(a, b)
        pa = _dense(*a)
        best = min(np.min(dfn3d.point_disc_distance(pa[:, 0], pa[:, 1], pa[:, 2], *b)),
                   np.min(dfn3d.point_disc_distance(*_dense(*b).T, *a)))
        assert d <= best + 1e-9
        assert d >= best - 0.004, (d, best)
        if d == 0.0:
            assert dfn3d.discs_intersect(a, b)
    # two crossing discs and two parallel ones
    y, x = np.array([0.0, 1, 0]), np.array([1.0, 0, 0])
    assert dfn3d.disc_distance(((0, 0, 0), y, 1.0), ((0, 0, 0), x, 1.0)) == 0.0
    assert math.isclose(dfn3d.disc_distance(((0, 0, 0), y, 1.0), ((0.5, 0.3, 0), y, 1.0)), 0.3)
    assert math.isclose(dfn3d.disc_distance(((0, 0, 0), y, 1.0), ((0, 0.5, 1.5), x, 0.4)),
                        math.hypot(0.5, 0.5) - 0.4, rel_tol=1e-6)


# ---------------------------------------------------------------- the generator

def test_default_block_and_outputs(tmp_path, capsys):
    out = make3d(tmp_path, capsys, "--preset", "C2", "--seed", "3", "--nx", "12")
    h = read_header(out)
    assert h["dim"] == "3" and h["fissure_shape"] == "disc"
    assert (h["nx"], h["ny"], h["nz"]) == ("12", "12", "12")
    assert h["width"] == h["height"] == h["thickness"] == "0.3"
    header, atoms, kappa = read_data(out)
    assert len(atoms) == 12 ** 3
    text = out.read_text()
    assert "0.0 0.3 zlo zhi" in text
    first = open(str(out) + ".fissures").readline()
    assert "3D disc fissures (dim=3)" in first and "xc yc zc nx ny nz radius" in first
    d = read_discs(str(out) + ".fissures")
    assert d.shape == (int(h["nfissures"]), 7) and d.shape[0] + int(h["dropped"]) == 43
    assert np.allclose(np.linalg.norm(d[:, 3:6], axis=1), 1.0, atol=1e-9)
    csv = [r.split(",") for r in open(str(out) + ".csv").read().splitlines()]
    assert csv[0][:8] == ["id", "xc", "yc", "zc", "diameter", "radius", "dip_deg", "dipdir_deg"]
    for row, disc in zip(csv[1:], d):
        dip, dd = float(row[6]), float(row[7])
        assert np.allclose(dfn3d.pole_vector(dip, dd), disc[3:6], atol=1e-8)
        assert math.isclose(float(row[4]), 2 * disc[6], rel_tol=1e-9)
    dips = np.array([float(r[6]) for r in csv[1:]])
    assert abs(dips.mean() - 45.0) < 3.0                    # kappa_F 131.3: a few degrees spread


def test_prefailed_particles_are_those_within_half_dx(tmp_path, capsys):
    out = make3d(tmp_path, capsys, "--number", "3", "--orientation", "fixed", "--pole-dip", "0",
                 "--nx", "20", "--seed", "4", "--diameter-mean", "0.1")
    header, atoms, kappa = read_data(out)
    d = read_discs(str(out) + ".fissures")
    assert len(d) == 3 and np.allclose(d[:, 3:6], [0, 1, 0])
    dx = 0.015
    for aid, (typ, x, y, z) in atoms.items():
        near = False
        for c in d:         # horizontal discs: distance from the plane and from the axis
            rho = math.hypot(x - c[0], z - c[2])
            dist = math.hypot(max(rho - c[6], 0.0), y - c[1])
            near = near or dist <= dx / 2
        assert (typ == 2) == near and kappa[aid] == (0 if near else 1), (aid, x, y, z)


def test_min_dist_and_edge_dist_are_respected(tmp_path, capsys):
    out = make3d(tmp_path, capsys, "--number", "25", "--min-dist", "0.02", "--edge-dist", "0.01",
                 "--nx", "10", "--seed", "6")
    d = read_discs(str(out) + ".fissures")
    assert len(d) == 25
    discs = [(r[:3], r[3:6], r[6]) for r in d]
    for i in range(len(discs)):
        assert dfn3d.edge_distance(*discs[i], (0, 0.3, 0, 0.3, 0, 0.3)) >= 0.01 - 1e-12
        for j in range(i):
            assert dfn3d.disc_distance(discs[i], discs[j]) >= 0.02


def test_p32_within_5_percent_on_a_large_domain(tmp_path, capsys):
    # 1 m cube, generation domain 0.1 m beyond every face (> the largest radius): P32 inside the
    # block measured from the clipped disc areas
    out = make3d(tmp_path, capsys, "--width", "1", "--height", "1", "--thickness", "1", "--nx", "10",
                 "--p32", "2.5", "--diameter-dist", "lognormal", "--diameter-mean", "0.06",
                 "--diameter-sigma", "0.02", "--diameter-min", "0.01", "--diameter-max", "0.2",
                 "--gen-margin", "0.1", "--orientation", "uniform", "--seed", "8")
    h = read_header(out)
    csv = [r.split(",") for r in open(str(out) + ".csv").read().splitlines()[1:]]
    p32 = sum(float(r[11]) for r in csv) / 1.0
    assert math.isclose(p32, float(h["p32_specimen"]), rel_tol=1e-9)
    assert abs(p32 / 2.5 - 1) < 0.05, p32
    assert abs(float(h["p32_generation"]) / 2.5 - 1) < 0.005
    assert len(csv) > 800


def test_number_density_and_dropped(tmp_path, capsys):
    # discs drawn over a domain much larger than the block: most are dropped, all are counted
    out = make3d(tmp_path, capsys, "--density", "100", "--gen-margin", "0.3", "--nx", "10",
                 "--seed", "2")
    h = read_header(out)
    assert h["number"] == str(round(100 * 0.9 ** 3))
    assert int(h["nfissures"]) + int(h["dropped"]) == 73 and int(h["dropped"]) > 30


def test_byte_reproducible_and_seed_dependent(tmp_path, capsys):
    a = make3d(tmp_path, capsys, "--preset", "A3", "--nx", "10", "--seed", "5", name="a.data")
    b = make3d(tmp_path, capsys, "--preset", "A3", "--nx", "10", "--seed", "5", name="b.data")
    c = make3d(tmp_path, capsys, "--preset", "A3", "--nx", "10", "--seed", "6", name="c.data")
    for suf in ("", ".fissures", ".csv"):
        assert open(str(a) + suf, "rb").read() == open(str(b) + suf, "rb").read()
    assert open(str(a) + ".fissures").read() != open(str(c) + ".fissures").read()


def test_extrusion_is_still_reachable(tmp_path, capsys):
    out = make3d(tmp_path, capsys, "--extrude", "--nz", "2", "--nx", "20", "--preset", "C1")
    h = read_header(out)
    assert h["dim"] == "3" and h["nz"] == "2" and "fissure_shape" not in h
    assert "x1 y1 x2 y2" in open(str(out) + ".fissures").readline()


def test_list_presets_3d(capsys):
    rc, so, _ = main_inproc(["fissures", "--dim", "3", "--list-presets"], capsys)
    assert rc == 0
    names = [line.split()[0] for line in so.splitlines() if line.strip()][1:12]
    assert names == dfn3d.NAMES3D
    P = dfn3d.PRESETS3D
    assert [P[n]["diameter_mean"] for n in ("A1", "A2", "A3", "A4")] == [0.02, 0.04, 0.06, 0.08]
    assert [P[n]["dip"] for n in ("B1", "B2", "B3")] == [30.0, 60.0, 75.0]
    assert [P[n]["number"] for n in ("C1", "C2", "C3")] == [29, 43, 86]


def test_png_preview_3d(tmp_path, capsys):
    """The preview shows the specimen: read back, the two projection panels (x-y and z-y) have red
    dots on the projected type-2 particles of the data file and only there, each of them drawn;
    a block without discs shows none."""
    pytest.importorskip("matplotlib")
    from conftest import read_data
    from png_check import axes_frames, inside, nearest, read_rgb, reddish, to_pixels
    for case, args in (("discs", ["--nx", "10"]), ("none", ["--nx", "10", "--number", "0"])):
        png = tmp_path / ("%s.png" % case)
        out = make3d(tmp_path, capsys, "--png", png, *args, name="%s.data" % case)
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        img = read_rgb(png)
        frames = axes_frames(img)
        assert len(frames) == 2, frames                # the projections (the 3D view has no frame)
        _, atoms, _ = read_data(out)
        p2 = np.array([a[1:] for a in atoms.values() if a[0] == 2]).reshape(-1, 3)
        lim = (0.0, 0.3)                               # the default 0.3 m cube
        red = reddish(img)
        for frame, (a, b) in zip(frames, ((0, 1), (2, 1))):     # x-y, then z-y
            rc, rr = inside(red, frame, margin=2)
            if case == "none":
                assert len(p2) == 0 and len(rc) == 0
                continue
            assert len(p2) > 50
            pc, pr = to_pixels(frame, lim, lim, p2[:, a], p2[:, b])
            assert nearest(rc, rr, pc, pr).max() < 3.0     # every red pixel on a projected particle
            assert nearest(pc, pr, rc, rr).max() < 2.0     # every projected particle drawn


GOLDEN3D = {"C2": ["--preset", "C2", "--nx", "10", "--seed", "7"],
            "mixed": ["--nx", "8", "--thickness", "0.15", "--diameter-dist", "powerlaw",
                      "--diameter-min", "0.02", "--diameter-max", "0.12", "--powerlaw-exponent",
                      "2.5", "--orientation", "uniform", "--p32", "3", "--gen-margin", "0.05",
                      "--min-dist", "0.005", "--seed", "5", "--generator", "nr"]}


@pytest.mark.parametrize("name", sorted(GOLDEN3D))
def test_golden_files_3d(tmp_path, capsys, name):
    fname = "3d_%s_seed.data" % name
    out = make3d(tmp_path, capsys, *GOLDEN3D[name], name=fname)
    for suffix in ("", ".fissures", ".csv"):
        ref = os.path.join(GOLDEN, fname + suffix)
        if os.environ.get("SPHFRAC_UPDATE_GOLDEN"):
            shutil.copyfile(str(out) + suffix, ref)
        with open(ref, "rb") as fh:
            expected = fh.read()
        with open(str(out) + suffix, "rb") as fh:
            assert fh.read() == expected, "%s differs from golden file %s" % (suffix or "data", ref)


def test_cli_subprocess_3d(tmp_path):
    r = run_tool("fissures", "--dim", "3", "--nx", "8", "-o", tmp_path / "s.data")
    assert r.returncode == 0 and "512 atoms" in r.stdout


# ---------------------------------------------------------------- bad input

BAD3D = [
    ("length-option", ["--length-mean", "0.04"], "--length-mean is a 2D option; for discs use --diameter-mean"),
    ("angle-option", ["--angle-mean", "30"], "--angle-mean is a 2D option"),
    ("center-sigma", ["--center-sigma", "0.1"], "--center-sigma is a 2D option"),
    ("center-normal", ["--center-dist", "normal"], "--center-dist normal is 2D only"),
    ("angle-dist", ["--angle-dist", "uniform"], "--angle-dist is 2D only"),
    ("paper-eq11", ["--paper-eq11"], "--paper-eq11 reproduces the 2D paper only"),
    ("unknown-preset", ["--preset", "D1"], "unknown 3D preset"),
    ("zero-thickness", ["--thickness", "0"], "--thickness must be > 0"),
    ("thickness-and-nz", ["--thickness", "0.2", "--nz", "5"], "either --thickness or --nz"),
    ("zero-nz", ["--nz", "0"], "--nz must be >= 1"),
    ("zero-nx", ["--nx", "0"], "--nx must be >= 1"),
    ("nx-and-dx", ["--nx", "10", "--dx", "0.01"], "either --nx or --dx"),
    ("dx-too-large", ["--dx", "0.5"], "larger than the block"),
    ("negative-width", ["--width", "-1"], "--width must be > 0"),
    ("zero-height", ["--height", "0"], "--height must be > 0"),
    ("two-intensities", ["--number", "3", "--p32", "1"], "give one of --number, --density, --p32"),
    ("negative-p32", ["--p32", "-1"], "--p32 must be >= 0"),
    ("huge-p32", ["--p32", "1e9"], "more than 1e6"),
    ("negative-number", ["--number", "-2"], "--number must be >= 0"),
    ("negative-density", ["--density", "-2"], "--density must be >= 0"),
    ("zero-diameter-min", ["--diameter-min", "0"], "--diameter-min must be > 0"),
    ("min-ge-max", ["--diameter-min", "0.05", "--diameter-max", "0.05"], "must be smaller than"),
    ("zero-mean", ["--diameter-mean", "0"], "--diameter-mean must be > 0"),
    ("negative-sigma", ["--diameter-sigma", "-0.01"], "--diameter-sigma must be >= 0"),
    ("powerlaw-with-mean", ["--diameter-dist", "powerlaw", "--diameter-mean", "0.04"], "no mean or sigma"),
    ("powerlaw-exponent", ["--diameter-dist", "powerlaw", "--powerlaw-exponent", "0"], "must be > 0"),
    ("exponent-without-powerlaw", ["--powerlaw-exponent", "2"], "needs --diameter-dist powerlaw"),
    ("kappa-zero", ["--kappa-f", "0"], "--kappa-f must be > 0"),
    ("kappa-uniform", ["--orientation", "uniform", "--kappa-f", "5"], "--kappa-f needs --orientation fisher"),
    ("dip-uniform", ["--orientation", "uniform", "--pole-dip", "10"], "no meaning with --orientation uniform"),
    ("dip-range", ["--pole-dip", "200"], "--pole-dip must be in [0, 180]"),
    ("nan-dip", ["--pole-dip", "nan"], "must be a finite number"),
    ("inf-p32", ["--p32", "inf"], "must be a finite number"),
    ("negative-gen-margin", ["--gen-margin", "-0.1"], "--gen-margin must be >= 0"),
    ("negative-min-dist", ["--min-dist", "-1"], "--min-dist must be >= 0"),
    ("negative-fissure-width", ["--fissure-width", "-1"], "--fissure-width must be >= 0"),
    ("zero-rho", ["--rho", "0"], "--rho must be > 0"),
    ("unsatisfiable-min-dist", ["--number", "60", "--min-dist", "0.2", "--max-tries", "30"],
     "could not place disc"),
    ("unsatisfiable-edge-dist", ["--edge-dist", "0.16", "--max-tries", "30"], "could not place disc"),
    ("diameter-unreachable", ["--diameter-mean", "0.04", "--diameter-sigma", "0.0001",
                              "--diameter-min", "0.1", "--diameter-max", "0.2", "--max-tries", "50"],
     "no sample"),
]


@pytest.mark.parametrize("args,msg", [b[1:] for b in BAD3D], ids=[b[0] for b in BAD3D])
def test_bad_input_3d(tmp_path, capsys, args, msg):
    out = tmp_path / "bad.data"
    base = ["fissures", "--dim", "3", "-o", out]
    if "--nx" not in args and "--dx" not in args:
        base += ["--nx", "6"]
    rc, so, se = main_inproc(base + args, capsys)
    assert rc in (1, 2), (rc, se)
    assert "sphfrac fissures: error:" in se and msg in se, se
    assert "Traceback" not in se
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("opt,val", [("--thickness", "0.1"), ("--p32", "1"), ("--kappa-f", "3"),
                                     ("--diameter-mean", "0.04"), ("--orientation", "fixed")])
def test_disc_options_rejected_in_2d(tmp_path, capsys, opt, val):
    rc, so, se = main_inproc(["fissures", "--nx", "10", "-o", tmp_path / "x.data", opt, val], capsys)
    assert rc == 2 and "applies to 3D disc fissures only" in se
    rc, so, se = main_inproc(["fissures", "--dim", "3", "--extrude", "--nz", "2", "--nx", "10",
                              "-o", tmp_path / "x.data", opt, val], capsys)
    assert rc == 2 and "applies to 3D disc fissures only" in se
    assert os.listdir(tmp_path) == []


def test_extrude_needs_dim3(tmp_path, capsys):
    rc, so, se = main_inproc(["fissures", "--extrude", "--nx", "10", "-o", tmp_path / "x.data"], capsys)
    assert rc == 2 and "--extrude needs --dim 3" in se


def test_check_accepts_disc_files_in_3d_only(tmp_path, capsys):
    out = make3d(tmp_path, capsys, "--nx", "8", "--seed", "2")
    rc, so, se = main_inproc(["check", out], capsys)
    assert rc == 0 and "is fine" in so, se
    text = open(str(out) + ".fissures").read()
    with open(str(out) + ".fissures", "a") as fh:
        fh.write("0 0 1 1\n")                                   # a segment after discs
    rc, so, se = main_inproc(["check", out], capsys)
    assert rc != 0 and "segments and discs cannot be mixed" in so + se
    with open(str(out) + ".fissures", "w") as fh:
        fh.write(text + "0.1 0.1 0.1 0 0 0 0.02\n")             # zero normal
    rc, so, se = main_inproc(["check", out], capsys)
    assert rc != 0 and "non-zero normal" in so + se
    two = tmp_path / "p2.data"
    rc, so, se = main_inproc(["fissures", "--nx", "20", "-o", two], capsys)
    assert rc == 0
    with open(str(two) + ".fissures", "a") as fh:
        fh.write("0.1 0.1 0.1 0 1 0 0.02\n")                    # a disc in a 2D specimen
    rc, so, se = main_inproc(["check", two], capsys)
    assert rc != 0 and "expected 4 finite numbers" in so + se
