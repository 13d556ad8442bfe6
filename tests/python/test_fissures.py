"""Tests of `tools/sphfrac fissures` (geometry, outputs, presets, errors, LAMMPS read-back)."""

import math
import os
import shutil

import numpy as np
import pytest

from conftest import GOLDEN, lammps_module, read_data, read_header, read_segments, run_tool
from sphfraclib import __version__, presets
from sphfraclib.fissures import (clip_segment, endpoints, point_segment_distance,
                                 segment_distance)


# ---------------------------------------------------------------- CLI basics

def test_help_and_version():
    r = run_tool("--help")
    assert r.returncode == 0 and "fissures" in r.stdout
    r = run_tool("fissures", "--help")
    assert r.returncode == 0
    for opt in ("--preset", "--seed", "--generator", "--paper-eq11", "--min-dist", "--gen-margin"):
        assert opt in r.stdout
    r = run_tool("--version")
    assert r.returncode == 0 and r.stdout.strip() == "sphfrac " + __version__


def test_no_subcommand_is_an_error():
    r = run_tool()
    assert r.returncode != 0


def test_list_presets():
    r = run_tool("fissures", "--list-presets")
    assert r.returncode == 0
    for name in ["intact", "A1", "A2", "A3", "A4", "B1", "B2", "B3", "C1", "C2", "C3"]:
        assert any(line.split()[0] == name for line in r.stdout.splitlines() if line.strip())


def test_preset_table_values():
    P = presets.PRESETS
    assert [P[n]["length_mean"] for n in ("A1", "A2", "A3", "A4")] == [0.02, 0.04, 0.06, 0.08]
    assert [P[n]["angle_mean"] for n in ("B1", "B2", "B3")] == [30.0, 60.0, 75.0]
    assert [P[n]["number"] for n in ("C1", "C2", "C3")] == [12, 18, 36]
    assert P["intact"]["number"] == 0
    for n in ("A1", "A2", "A3", "A4"):
        assert P[n]["number"] == 18 and P[n]["angle_mean"] == 45.0
    for n in ("B1", "B2", "B3"):
        assert P[n]["number"] == 18 and P[n]["length_mean"] == 0.04
    for n in ("C1", "C2", "C3"):
        assert P[n]["length_mean"] == 0.04 and P[n]["angle_mean"] == 45.0
    for n, p in P.items():
        mu = p["length_mean"]
        assert math.isclose(p["length_sigma"], 0.1 * mu)
        assert math.isclose(p["length_min"], 0.5 * mu)
        assert math.isclose(p["length_max"], 1.5 * mu)
        assert p["angle_sigma"] == 5.0


def test_doc_has_preset_table():
    """The table of the Presets section of doc/tools_fissures.rst has one row per preset, in the
    order of presets.py, with the values of presets.py (N, length mean, sigma, l_min, l_max, theta
    mean, theta sigma) and its description."""
    doc = os.path.join(os.path.dirname(GOLDEN), "..", "..", "doc", "tools_fissures.rst")
    lines = open(doc).read().splitlines()
    start = lines.index("Presets")
    assert lines[start + 1].startswith("---")
    table = lines.index(".. list-table::", start)
    rows, row = [], None
    for line in lines[table + 1:]:
        s = line.strip()
        if s.startswith("* - "):
            row = [s[4:]]
            rows.append(row)
        elif s.startswith("- ") and row is not None:
            row.append(s[2:])
        elif s and not s.startswith(":") and rows:
            break                                      # the text after the table
    header, body = rows[0], rows[1:]
    assert header == ["preset", "N", "length mean [m]", "length sigma [m]", "l_min [m]", "l_max [m]",
                      "theta mean [deg]", "theta sigma [deg]", "scheme"]
    assert [r[0] for r in body] == presets.NAMES
    keys = ["number", "length_mean", "length_sigma", "length_min", "length_max", "angle_mean",
            "angle_sigma"]
    for r in body:
        p = presets.PRESETS[r[0]]
        assert len(r) == 9, r
        for key, text in zip(keys, r[1:8]):
            assert math.isclose(float(text), p[key], rel_tol=1e-12), (r[0], key, text, p[key])
        assert r[8] == presets.DESCRIPTIONS[r[0]]


# ---------------------------------------------------------------- geometry

@pytest.mark.parametrize("angle", [0.0, 17.0, 30.0, 45.0, 60.0, 75.0, 90.0, 135.0, 170.0])
def test_endpoints_recover_length_and_angle(angle):
    xc, yc, l = 0.3, 0.2, 0.05
    x1, y1, x2, y2 = endpoints(xc, yc, l, angle)
    assert math.isclose(math.hypot(x2 - x1, y2 - y1), l, rel_tol=1e-12)
    assert math.isclose(0.5 * (x1 + x2), xc, abs_tol=1e-15)
    assert math.isclose(0.5 * (y1 + y2), yc, abs_tol=1e-15)
    back = math.degrees(math.atan2(y2 - y1, x2 - x1)) % 180.0
    assert math.isclose(back, angle % 180.0, abs_tol=1e-9)


def test_endpoints_vertical_and_horizontal():
    x1, y1, x2, y2 = endpoints(0.3, 0.3, 0.1, 90.0)
    assert abs(x2 - x1) < 1e-15 and math.isclose(y2 - y1, 0.1)
    x1, y1, x2, y2 = endpoints(0.3, 0.3, 0.1, 0.0)
    assert y1 == y2 and math.isclose(x2 - x1, 0.1)
    # the paper's Eq. 12 (cos in both) would put every fissure at 45 deg
    x1, y1, x2, y2 = endpoints(0.3, 0.3, 0.1, 30.0)
    assert math.isclose(y2 - y1, 0.05) and math.isclose(x2 - x1, 0.1 * math.cos(math.pi / 6))


def test_clip_segment():
    box = (0.0, 1.0, 0.0, 1.0)
    assert clip_segment(0.2, 0.2, 0.8, 0.8, *box) == (0.2, 0.2, 0.8, 0.8)
    assert clip_segment(-1.0, 0.5, 2.0, 0.5, *box) == (0.0, 0.5, 1.0, 0.5)
    assert clip_segment(1.5, 1.5, 2.0, 2.5, *box) is None
    assert clip_segment(-0.5, 0.6, 0.4, 1.5, *box) is None          # passes the corner outside
    c = clip_segment(-0.5, -0.5, 0.5, 0.5, *box)
    assert c == (0.0, 0.0, 0.5, 0.5)
    assert clip_segment(-0.2, 0.5, -0.1, 0.9, *box) is None


def test_distances():
    seg = (0.0, 0.0, 1.0, 0.0)
    assert point_segment_distance(0.5, 0.3, seg) == pytest.approx(0.3)
    assert point_segment_distance(-0.3, 0.4, seg) == pytest.approx(0.5)
    assert point_segment_distance(1.3, -0.4, seg) == pytest.approx(0.5)
    assert segment_distance(seg, (0.5, -1.0, 0.5, 1.0)) == 0.0      # crossing
    assert segment_distance(seg, (0.0, 0.2, 1.0, 0.2)) == pytest.approx(0.2)
    assert segment_distance(seg, (1.3, 0.4, 2.0, 1.0)) == pytest.approx(0.5)


# ---------------------------------------------------------------- outputs

def make(tmp_path, *args, name="s.data"):
    out = tmp_path / name
    r = run_tool("fissures", "-o", out, *args)
    assert r.returncode == 0, r.stderr
    return out, r


def _independent_distance(px, py, s):
    x1, y1, x2, y2 = s
    dx, dy = x2 - x1, y2 - y1
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((px - x1) * dx + (py - y1) * dy) / l2))
    return math.hypot(px - x1 - t * dx, py - y1 - t * dy)


def test_data_file_layout(tmp_path):
    out, r = make(tmp_path, "--preset", "A2", "--nx", "30", "--seed", "3")
    lines = out.read_text().splitlines()
    assert lines[0] == "LAMMPS data file: USER-SPHFRAC specimen (sphfrac fissures %s)" % __version__
    assert lines[1].startswith("# preset=A2 generator=minstd a=16807 c=0 M=2147483647 seed=3 ")
    assert "900 atoms" in lines and "2 atom types" in lines
    assert "0.0 0.6 xlo xhi" in lines and "0.0 0.6 ylo yhi" in lines
    assert "-0.01 0.01 zlo zhi" in lines
    i = lines.index("Masses")
    assert lines[i + 2] == "1 1.04" and lines[i + 3] == "2 1.04"   # 2600 * 0.02^2 * 1 m
    i = lines.index("Atoms # atomic")
    assert lines[i + 2] == "1 %s 0.01 0.01 0.0" % lines[i + 2].split()[1]
    assert lines[i + 2 + 30].split()[2:] == ["0.01", "0.03", "0.0"]    # x runs fastest
    assert lines[i + 2 + 899].split()[2:] == ["0.59", "0.59", "0.0"]
    header, atoms, kappa = read_data(out)
    assert sorted(atoms) == list(range(1, 901)) == sorted(kappa)
    for aid, (t, x, y, z) in atoms.items():
        assert kappa[aid] == (0 if t == 2 else 1)
        assert 0 < x < 0.6 and 0 < y < 0.6 and z == 0.0
    assert "wrote" in r.stdout and "900 atoms" in r.stdout
    for key in ("preset", "generator", "a", "c", "M", "seed", "nx", "ny", "dx", "number",
                "length_mean", "length_sigma", "length_min", "length_max", "angle_mean",
                "angle_sigma", "fissure_width", "gen_margin", "min_dist", "edge_dist"):
        assert key in header, key
    seg_head = read_header(str(out) + ".fissures")
    assert seg_head == header
    csv = open(str(out) + ".csv").read().splitlines()
    assert csv[0] == "id,xc,yc,length,angle_deg,x1,y1,x2,y2"
    assert len(csv) - 1 == len(read_segments(str(out) + ".fissures")) == int(header["nfissures"])


@pytest.mark.parametrize("preset,seed,extra", [
    ("A3", 3, []), ("B1", 11, ["--gen-margin", "0.05"]), ("C3", 5, ["--fissure-width", "0.012"]),
])
def test_fissure_particles_match_segments(tmp_path, preset, seed, extra):
    out, r = make(tmp_path, "--preset", preset, "--nx", "60", "--seed", seed, *extra)
    header, atoms, kappa = read_data(out)
    segs = read_segments(str(out) + ".fissures")
    width = float(header["fissure_width"])
    dx = float(header["dx"])
    assert segs and int(header["nfissures"]) == len(segs)
    n_in = 0
    for aid, (t, x, y, z) in atoms.items():
        d = min(_independent_distance(x, y, s) for s in segs)
        inside = d <= width
        if abs(d - width) > 1e-9:            # ignore exact ties
            assert inside == (kappa[aid] == 0), (aid, d, width)
            assert inside == (t == 2)
        n_in += kappa[aid] == 0
    assert n_in == int(header["nfissure_particles"])
    assert "%d fissure particles" % n_in in r.stdout
    # plausible count: band area 2*w*l (+ end caps) / dx^2, within a factor of 2
    expected = sum((2 * width * math.hypot(s[2] - s[0], s[3] - s[1]) + math.pi * width ** 2)
                   for s in segs) / dx ** 2
    assert 0.5 * expected < n_in < 2.0 * expected
    for s in segs:                          # segments clipped to the specimen
        assert all(0.0 <= v <= 0.6 for v in s)


def test_csv_lengths_and_angles(tmp_path):
    out, _ = make(tmp_path, "--preset", "B2", "--nx", "20", "--seed", "4")
    rows = [line.split(",") for line in open(str(out) + ".csv").read().splitlines()[1:]]
    assert len(rows) == 18
    for row in rows:
        _, xc, yc, l, ang, x1, y1, x2, y2 = map(float, row)
        assert 0.02 <= l <= 0.06
        assert abs(ang - 60.0) < 5 * 5.0
        # unclipped segment reconstructed from centre/length/angle contains the clipped one
        ux1, uy1, ux2, uy2 = endpoints(xc, yc, l, ang)
        for px, py in ((x1, y1), (x2, y2)):
            assert _independent_distance(px, py, (ux1, uy1, ux2, uy2)) < 1e-9
        if 0 < x1 < 0.6 and 0 < x2 < 0.6 and 0 < y1 < 0.6 and 0 < y2 < 0.6:
            assert math.hypot(x2 - x1, y2 - y1) == pytest.approx(l, rel=1e-8)
            assert math.degrees(math.atan2(y2 - y1, x2 - x1)) == pytest.approx(ang, abs=1e-6)


def test_vertical_fissures(tmp_path):
    out, _ = make(tmp_path, "--nx", "40", "--number", "6", "--angle-mean", "90",
                  "--angle-sigma", "0", "--length-mean", "0.05", "--length-sigma", "0",
                  "--edge-dist", "0.03")
    segs = read_segments(str(out) + ".fissures")
    assert len(segs) == 6
    for x1, y1, x2, y2 in segs:
        assert abs(x2 - x1) < 1e-9 and y2 - y1 == pytest.approx(0.05, rel=1e-8)
        assert min(x1, y1, 0.6 - x2, 0.6 - y2) >= 0.03 - 1e-12


def test_min_dist_respected(tmp_path):
    out, _ = make(tmp_path, "--nx", "20", "--number", "30", "--min-dist", "0.04", "--seed", "9",
                  "--angle-dist", "uniform")
    segs = read_segments(str(out) + ".fissures")
    assert len(segs) == 30
    for i in range(len(segs)):
        for j in range(i):
            assert segment_distance(segs[i], segs[j]) >= 0.04


def test_reproducible_and_seed_dependent(tmp_path):
    args = ["--preset", "C1", "--nx", "25", "--seed", "42", "--generator", "nr"]
    a, _ = make(tmp_path, *args, name="a.data")
    b, _ = make(tmp_path, *args, name="b.data")
    c, _ = make(tmp_path, *args[:-4], "--seed", "43", "--generator", "nr", name="c.data")
    for suffix in ("", ".fissures", ".csv"):
        assert open(str(a) + suffix, "rb").read() == open(str(b) + suffix, "rb").read()
    assert open(str(a) + ".fissures").read() != open(str(c) + ".fissures").read()
    assert read_header(a)["generator"] == "nr" and read_header(a)["seed"] == "42"


def test_preset_override_and_intact(tmp_path):
    out, _ = make(tmp_path, "--preset", "A1", "--number", "5", "--nx", "20")
    h = read_header(out)
    assert h["preset"] == "A1" and h["number"] == "5" and h["length_mean"] == "0.02"
    assert h["nfissures"] == "5"
    out, _ = make(tmp_path, "--preset", "A4", "--length-mean", "0.1", "--length-max", "0.2",
                  "--nx", "20", name="o.data")
    h = read_header(out)
    assert (h["length_mean"], h["length_sigma"], h["length_min"], h["length_max"]) == \
        ("0.1", "0.01", "0.05", "0.2")
    out, _ = make(tmp_path, "--preset", "intact", "--nx", "20", name="i.data")
    header, atoms, kappa = read_data(out)
    assert header["nfissure_particles"] == "0" and set(kappa.values()) == {1}
    assert read_segments(str(out) + ".fissures") == []


def test_density_and_generation_margin(tmp_path):
    out, r = make(tmp_path, "--density", "50", "--nx", "20")
    assert read_header(out)["number"] == "18"                 # round(50 * 0.36)
    out, r = make(tmp_path, "--density", "50", "--gen-margin", "0.1", "--nx", "20",
                  "--length-mean", "0.08", name="m.data")
    h = read_header(out)
    assert h["number"] == "32"                                # round(50 * 0.8^2)
    assert int(h["nfissures"]) + int(h["dropped"]) == 32
    for s in read_segments(str(out) + ".fissures"):
        assert all(0.0 <= v <= 0.6 for v in s)


def test_normal_centres_and_custom_generator(tmp_path):
    out, _ = make(tmp_path, "--center-dist", "normal", "--center-sigma", "0.05", "--nx", "20",
                  "--lcg-a", "48271", "--lcg-m", "2147483647", "--number", "40")
    h = read_header(out)
    assert h["generator"] == "custom" and h["a"] == "48271" and h["c"] == "0"
    rows = [line.split(",") for line in open(str(out) + ".csv").read().splitlines()[1:]]
    xc = np.array([float(r[1]) for r in rows])
    assert abs(xc.mean() - 0.3) < 0.04 and xc.std() < 0.09


def test_paper_eq11_warns(tmp_path):
    out, r = make(tmp_path, "--paper-eq11", "--nx", "20")
    assert "not a normal distribution" in r.stderr.lower()
    assert "paper-eq11" in read_header(out)["normal"]
    out, r = make(tmp_path, "--nx", "20", name="n.data")
    assert r.stderr == "" and read_header(out)["normal"] == "box-muller"


def test_3d_slab(tmp_path):
    out, _ = make(tmp_path, "--dim", "3", "--extrude", "--nz", "3", "--nx", "20", "--preset", "C3")
    header, atoms, kappa = read_data(out)
    assert len(atoms) == 1200
    text = out.read_text()
    assert "0.0 0.09 zlo zhi" in text
    assert "\n1 0.0702\n" in text                              # 2600 * 0.03^3
    layers = [[kappa[i + 400 * k] for i in range(1, 401)] for k in range(3)]
    assert layers[0] == layers[1] == layers[2]                 # extruded through z


def test_png_preview(tmp_path):
    """The preview shows the specimen: read back, its red dots lie on the type-2 particles of the data
    file and each of them has one, its black lines lie on the segments of the .fissures file and
    cover each, nothing else is drawn inside the axes; an intact plate shows nothing there."""
    pytest.importorskip("matplotlib")
    from png_check import axes_frames, dark, inside, nearest, read_rgb, reddish, to_pixels
    fl = tmp_path / "two.csv"
    fl.write_text("xc,yc,length,angle_deg\n0.3,0.203,0.3,0\n0.503,0.4,0.2,90\n")
    for case, args in (("two", ["--fissure-list", fl]), ("intact", ["--preset", "intact"])):
        png = tmp_path / ("%s.png" % case)
        out, _ = make(tmp_path, "--nx", "60", "--png", png, *args, name="%s.data" % case)
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        img = read_rgb(png)
        frames = axes_frames(img)
        assert len(frames) == 1, frames
        frame = frames[0]
        lim = (0.0, 0.6)                               # the default 0.6 m x 0.6 m plate
        _, atoms, _ = read_data(out)
        p2 = np.array([(a[1], a[2]) for a in atoms.values() if a[0] == 2]).reshape(-1, 2)
        segs = read_segments(str(out) + ".fissures")
        rc, rr = inside(reddish(img, 0.3), frame)
        kc, kr = inside(dark(img) & ~reddish(img, 0.3), frame)
        if case == "intact":
            assert len(p2) == 0 and segs == []
            assert len(rc) == 0 and len(kc) == 0
            continue
        assert len(p2) == 50 and len(segs) == 2        # 30 + 20 particles within dx/2 of the segments
        pc, pr = to_pixels(frame, lim, lim, p2[:, 0], p2[:, 1])
        assert len(rc) > len(p2)
        assert nearest(rc, rr, pc, pr).max() < 4.0     # every red pixel on a type-2 particle
        assert nearest(pc, pr, rc, rr).max() < 2.0     # every type-2 particle drawn
        # the segments, sampled every 1/400 of their length, in pixels
        t = np.linspace(0.0, 1.0, 401)
        sx = np.concatenate([x1 + t * (x2 - x1) for x1, y1, x2, y2 in segs])
        sy = np.concatenate([y1 + t * (y2 - y1) for x1, y1, x2, y2 in segs])
        sc, sr = to_pixels(frame, lim, lim, sx, sy)
        assert len(kc) > 0
        assert nearest(kc, kr, sc, sr).max() < 3.0     # every black pixel on a segment
        assert nearest(sc, sr, kc, kr).max() < 2.0     # every part of each segment drawn


# ---------------------------------------------------------------- golden files

GOLDEN_CASES = {"A1": ["--preset", "A1", "--nx", "20", "--seed", "7"],
                "C3": ["--preset", "C3", "--nx", "20", "--seed", "7"]}


@pytest.mark.parametrize("name", sorted(GOLDEN_CASES))
def test_golden_files(tmp_path, name):
    out, _ = make(tmp_path, *GOLDEN_CASES[name], name="%s_nx20_seed7.data" % name)
    for suffix in ("", ".fissures", ".csv"):
        ref = os.path.join(GOLDEN, "%s_nx20_seed7.data%s" % (name, suffix))
        if os.environ.get("SPHFRAC_UPDATE_GOLDEN"):
            shutil.copyfile(str(out) + suffix, ref)
        with open(ref, "rb") as fh:
            expected = fh.read()
        with open(str(out) + suffix, "rb") as fh:
            got = fh.read()
        assert got == expected, "%s differs from golden file %s" % (suffix or "data file", ref)


# ---------------------------------------------------------------- bad input

BAD = [
    ("zero-width", ["--width", "0"], "--width must be > 0"),
    ("negative-width", ["--width", "-0.6"], "--width must be > 0"),
    ("negative-height", ["--height", "-1"], "--height must be > 0"),
    ("zero-nx", ["--nx", "0"], "--nx must be >= 1"),
    ("negative-dx", ["--dx", "-0.003"], "--dx must be > 0"),
    ("dx-larger-than-specimen", ["--dx", "0.7"], "larger than the specimen"),
    ("dx-from-nx-larger-than-height", ["--nx", "1", "--height", "0.1"], "larger than the specimen"),
    ("negative-number", ["--number", "-1"], "--number must be >= 0"),
    ("negative-density", ["--density", "-3"], "--density must be >= 0"),
    ("unknown-generator", ["--generator", "mt19937"], "unknown generator"),
    ("unknown-preset", ["--preset", "D7"], "unknown preset"),
    ("zero-modulus", ["--generator", "custom", "--lcg-a", "3", "--lcg-m", "0"], "modulus"),
    ("negative-modulus", ["--lcg-a", "3", "--lcg-m", "-7"], "modulus"),
    ("a-zero", ["--lcg-a", "0", "--lcg-m", "101"], "multiplier a must be in"),
    ("a-too-large", ["--lcg-a", "101", "--lcg-m", "101"], "multiplier a must be in"),
    ("c-negative", ["--lcg-a", "5", "--lcg-c", "-1", "--lcg-m", "64"], "increment c must be in"),
    ("c-too-large", ["--lcg-a", "5", "--lcg-c", "64", "--lcg-m", "64"], "increment c must be in"),
    ("seed-zero-multiplicative", ["--seed", "0"], "seed 0 is invalid"),
    ("custom-without-a", ["--generator", "custom", "--lcg-m", "64"], "needs --lcg-a"),
    ("negative-length-sigma", ["--length-sigma", "-0.01"], "--length-sigma must be >= 0"),
    ("negative-angle-sigma", ["--angle-sigma", "-5"], "--angle-sigma must be >= 0"),
    ("lmin-ge-lmax", ["--length-min", "0.05", "--length-max", "0.05"], "must be smaller than"),
    ("lmin-zero", ["--length-min", "0"], "--length-min must be > 0"),
    ("lmin-negative", ["--length-min", "-0.01"], "--length-min must be > 0"),
    ("unsatisfiable-min-dist", ["--number", "200", "--min-dist", "0.1", "--max-tries", "50"],
     "could not place fissure"),
    ("unsatisfiable-edge-dist", ["--edge-dist", "0.31", "--max-tries", "100"],
     "could not place fissure"),
    ("length-interval-unreachable", ["--length-mean", "0.04", "--length-sigma", "0.0001",
                                     "--length-min", "0.1", "--length-max", "0.2",
                                     "--max-tries", "100"], "no sample"),
]


@pytest.mark.parametrize("args,msg", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input(tmp_path, args, msg):
    out = tmp_path / "bad.data"
    r = run_tool("fissures", "--nx", "20", "-o", out, *args, cwd=tmp_path) if "--nx" not in args \
        and "--dx" not in args else run_tool("fissures", "-o", out, *args, cwd=tmp_path)
    assert r.returncode in (1, 2), (r.returncode, r.stderr)
    assert "sphfrac fissures: error:" in r.stderr
    assert msg in r.stderr
    assert "Traceback" not in r.stderr
    assert os.listdir(tmp_path) == []


def test_missing_output_option(tmp_path):
    r = run_tool("fissures", "--nx", "20", cwd=tmp_path)
    assert r.returncode == 2 and "-o FILE is required" in r.stderr
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("where", ["missing-dir", "file-as-dir", "is-a-directory", "png-unwritable"])
def test_unwritable_output(tmp_path, where):
    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir").mkdir()
    before = sorted(os.listdir(tmp_path))
    if where == "missing-dir":
        args = ["-o", tmp_path / "nope" / "s.data"]
    elif where == "file-as-dir":
        args = ["-o", tmp_path / "afile" / "s.data"]
    elif where == "is-a-directory":
        args = ["-o", tmp_path / "adir"]
    else:   # data file writable, PNG not: nothing at all may be left behind
        args = ["-o", tmp_path / "s.data", "--png", tmp_path / "nope" / "p.png"]
    r = run_tool("fissures", "--nx", "20", *args, cwd=tmp_path)
    assert r.returncode == 1, r.stderr
    assert "sphfrac fissures: error:" in r.stderr and "Traceback" not in r.stderr
    assert sorted(os.listdir(tmp_path)) == before
    assert os.listdir(tmp_path / "adir") == []


# ---------------------------------------------------------------- LAMMPS read-back

def test_read_data_in_lammps(tmp_path):
    lammps = lammps_module()
    out, r = make(tmp_path, "--preset", "C3", "--nx", "50", "--seed", "2")
    header = read_header(out)
    natoms, nfis = int(header["natoms"]), int(header["nfissure_particles"])
    assert nfis > 0 and "%d atoms, %d fissure particles" % (natoms, nfis) in r.stdout
    # the plain LAMMPS library: reading the file back needs no style of the package
    with lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"]) as lmp:
        lmp.commands_string("""
units si
dimension 2
boundary f f p
atom_style atomic
atom_modify map array
fix kappa all property/atom i_kappa ghost yes
read_data %s fix kappa NULL Kappa
group fis type 2
variable nf equal count(fis)
""" % out)
        assert lmp.get_natoms() == natoms == 2500
        assert int(round(lmp.extract_variable("nf"))) == nfis
        # kappa values arrived: sum of i_kappa over atoms equals the intact count
        lmp.commands_string("""
compute kp all property/atom i_kappa
compute ks all reduce sum c_kp
thermo_style custom step c_ks
run 0
""")
        assert int(round(lmp.extract_compute("ks", lammps.LMP_STYLE_GLOBAL, lammps.LMP_TYPE_SCALAR))) \
            == natoms - nfis
        # the same through the numpy view of the per-atom property
        assert int(lmp.numpy.extract_atom("i_kappa").sum()) == natoms - nfis
