"""The fissure file's lines in the pictures (sphfraclib.fissurefile, plotting, plot3d, rocktests):
the reader, the disc / slice-plane chord, the 3D rims, and plots of synthetic cases with and without
a fissure file (no LAMMPS needed)."""

import gzip
import json
import math
import os

import numpy as np
import pytest

from sphfraclib import fissurefile as ff
from sphfraclib import plot3d, plotting, rocktests
from test_run_tools import synthetic_curve, write_csv, write_dump

FISSURE_RGB = np.array([0x8e, 0xd8, 0xff]) / 255.0


# ---------------------------------------------------------------- reader

SEGMENTS = """# sphfrac fissures 0.1.0: fissure segments clipped to the specimen, x1 y1 x2 y2 [m]
# preset=A2 seed=1

0.1 0.2 0.3 0.4
  0.5 0.5   0.55 0.45   # a comment after the numbers
1e-1 0 0 1e-1
"""


def test_read_segments(tmp_path):
    p = tmp_path / "spec.fissures"
    p.write_text(SEGMENTS)
    kind, rows, problems = ff.read(str(p), dim=2)
    assert kind == ff.SEGMENT and problems == []
    assert rows == [[0.1, 0.2, 0.3, 0.4], [0.5, 0.5, 0.55, 0.45], [0.1, 0.0, 0.0, 0.1]]
    fis, why = ff.load(str(p), dim=2)
    assert why is None and fis["kind"] == ff.SEGMENT and fis["rows"].shape == (3, 4)
    lines = ff.slice_lines(fis)
    assert len(lines) == 3
    assert lines[1].tolist() == [[0.5, 0.5], [0.55, 0.45]]
    # in 3D a segment is an extruded slab: every slice shows it as it is
    assert [l.tolist() for l in ff.slice_lines(fis, z=0.123)] == [l.tolist() for l in lines]


def test_read_problems_and_empty_files(tmp_path):
    p = tmp_path / "bad.fissures"
    p.write_text("0 0 1 1\n0 0 1\n0 0 0 0 0 1 0.1\n")
    kind, rows, problems = ff.read(str(p), dim=3)
    assert rows == [[0.0, 0.0, 1.0, 1.0]] and kind == ff.SEGMENT
    assert len(problems) == 2
    assert problems[0] == "%s:2: expected 4 finite numbers 'x1 y1 x2 y2' or 7 'xc yc zc nx ny nz R' " \
        "(3D disc)" % p
    assert problems[1].startswith("%s:3: 7 numbers after lines with 4" % p)
    assert ff.load(str(p), 3)[0] is None and "bad line(s)" in ff.load(str(p), 3)[1]
    # a disc in a 2D file, a disc with a zero normal, a non-finite number
    kind, rows, problems = ff.parse(["0 0 0 0 1 0 0.1"], dim=2, name="f")
    assert rows == [] and problems == ["f:1: expected 4 finite numbers 'x1 y1 x2 y2'"]
    assert ff.parse(["0 0 0 0 0 0 0.1"], dim=3, name="f")[2] == [
        "f:1: disc needs a non-zero normal and a radius > 0"]
    assert ff.parse(["0 0 nan 1"], dim=2)[2] != []
    # only comments: an intact specimen, nothing to draw and nothing wrong
    e = tmp_path / "empty.fissures"
    e.write_text("# no fissures\n\n")
    assert ff.load(str(e)) == (None, None)
    assert ff.load(str(tmp_path / "missing.fissures"))[0] is None
    assert ff.load(None) == (None, "no fissure file")


def test_case_fissure_path(tmp_path):
    d = str(tmp_path)
    assert ff.case_fissure_path(d, {"fissure_file": "specimen.fissures"}) == \
        os.path.join(d, "specimen.fissures")
    assert ff.case_fissure_path(d, {"fissure_file": "/abs/x.fissures"}) == "/abs/x.fissures"
    assert ff.case_fissure_path(d, {"fissure_file": None}) is None
    assert ff.case_fissure_path(d, {"data_file": "spec"}) == os.path.join(d, "spec.fissures")
    assert ff.case_fissure_path(d, None) == os.path.join(d, "specimen.fissures")


# ---------------------------------------------------------------- disc / slice geometry

def test_disc_normal_to_the_slice_plane():
    # a vertical disc (normal along y): the plane z = zc cuts a diameter, z = zc + 0.03 a chord of
    # half-length sqrt(0.05^2 - 0.03^2) = 0.04
    c, n, r = (0.1, 0.2, 0.15), (0.0, 1.0, 0.0), 0.05
    assert ff.disc_slice_chord(c, n, r, 0.15) == pytest.approx(np.array([[0.05, 0.2], [0.15, 0.2]]),
                                                                abs=1e-14)
    assert ff.disc_slice_chord(c, n, r, 0.18) == pytest.approx(np.array([[0.06, 0.2], [0.14, 0.2]]),
                                                                abs=1e-14)
    assert ff.disc_slice_chord(c, n, r, 0.12) == pytest.approx(np.array([[0.06, 0.2], [0.14, 0.2]]),
                                                                abs=1e-14)
    # normal along x: the chord runs along y
    ch = ff.disc_slice_chord((0.3, 0.4, 0.0), (-2.0, 0.0, 0.0), 0.5, 0.3)
    assert sorted(ch[:, 1].tolist()) == pytest.approx([0.0, 0.8]) and ch[:, 0].tolist() == [0.3, 0.3]


def test_disc_parallel_to_the_slice_plane():
    c, n, r = (0.1, 0.2, 0.15), (0.0, 0.0, 3.0), 0.05
    assert ff.disc_slice_chord(c, n, r, 0.16) is None
    assert ff.disc_slice_chord(c, n, r, 0.14) is None
    rim = ff.disc_slice_chord(c, n, r, 0.15)           # the disc lies in the slice: its rim
    assert rim.shape == (25, 2)
    assert rim[0].tolist() == pytest.approx([0.15, 0.2]) and rim[-1] == pytest.approx(rim[0])
    assert np.hypot(rim[:, 0] - 0.1, rim[:, 1] - 0.2) == pytest.approx(np.full(25, 0.05))


def test_disc_missing_or_touching_the_slice_plane():
    assert ff.disc_slice_chord((0.1, 0.2, 0.15), (1.0, 0.0, 0.0), 0.05, 0.21) is None
    assert ff.disc_slice_chord((0.1, 0.2, 0.15), (1.0, 0.0, 0.0), 0.05, 0.0) is None
    assert ff.disc_slice_chord((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 1.0, 1.0) is None   # tangent
    fis = {"kind": ff.DISC, "rows": np.array([[0.1, 0.2, 0.15, 1.0, 0.0, 0.0, 0.05],
                                              [0.1, 0.2, 0.25, 0.0, 1.0, 0.0, 0.05]])}
    assert len(ff.slice_lines(fis, 0.15)) == 1 and len(ff.slice_lines(fis, 0.22)) == 1
    assert ff.slice_lines(fis, 0.5) == [] and ff.slice_lines(fis) == [] and ff.slice_lines(None) == []


def test_tilted_disc():
    # normal (0, -1, 1)/sqrt(2) (45 degrees), unit radius, centre 0, slice z = 0.5: the chord's
    # midpoint is the point of the disc plane at z = 0.5 nearest the centre, (0, 0.5, 0.5), at
    # distance sqrt(0.5); half-length sqrt(1 - 0.5); the chord runs along x
    h = math.sqrt(0.5)
    for n in ((0.0, -1.0, 1.0), (0.0, -7.0, 7.0)):         # the normal's length does not matter
        ch = ff.disc_slice_chord((0.0, 0.0, 0.0), n, 1.0, 0.5)
        assert ch == pytest.approx(np.array([[h, 0.5], [-h, 0.5]]), abs=1e-15)
    # 3-4-5 tilt, shifted centre: n = (0, 3, 4)/5, R = 0.5 (sin of the tilt 0.6): a slice 0.31
    # above the centre lies 0.31 / 0.6 > R away in the disc plane (none); 0.24 above: 0.4 ->
    # half-length 0.3, midpoint centre + 0.4 * (0, -0.8, 0.6) (xy: y - 0.32)
    assert ff.disc_slice_chord((1.0, 2.0, 3.0), (0.0, 3.0, 4.0), 0.5, 3.31) is None
    ch = ff.disc_slice_chord((1.0, 2.0, 3.0), (0.0, 3.0, 4.0), 0.5, 3.24)
    assert np.array(sorted(ch.tolist())) == pytest.approx(np.array([[0.7, 1.68], [1.3, 1.68]]), abs=1e-12)


def test_rim_polylines():
    box = [[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]]
    c, n, r = np.array([0.5, 0.5, 0.5]), np.array([1.0, 2.0, 2.0]) / 3.0, 0.2
    fis = {"kind": ff.DISC, "rows": np.array([np.concatenate([c, 3 * n, [r]]),
                                              [0.95, 0.5, 0.5, 0.0, 0.0, 1.0, 0.1],     # half out
                                              [5.0, 5.0, 5.0, 0.0, 0.0, 1.0, 0.1]])}    # outside
    rims = ff.rim_polylines(fis, box)
    assert len(rims) == 2
    p = rims[0]
    assert p.shape == (25, 3) and p[-1] == pytest.approx(p[0])
    assert np.linalg.norm(p - c, axis=1) == pytest.approx(np.full(25, r))
    assert (p - c) @ n == pytest.approx(np.zeros(25), abs=1e-14)
    q = rims[1]
    out = np.isnan(q[:, 0])
    assert 0 < out.sum() < 25 and np.all(q[~out, 0] <= 1.0)
    seg = ff.rim_polylines({"kind": ff.SEGMENT, "rows": np.array([[0.1, 0.2, 0.3, 0.4]])}, box)
    assert seg[0].tolist() == [[0.1, 0.2, 0.0], [0.3, 0.4, 0.0], [0.3, 0.4, 1.0], [0.1, 0.2, 1.0],
                               [0.1, 0.2, 0.0]]


# ---------------------------------------------------------------- plots of synthetic cases

NX, DX = 30, 0.02


def make_case(root, name, fissure_text=None, summ_extra=None):
    """A tension case directory with a 30 x 30 dump whose particles are intact or new cracks
    (mode 3, failing along y = 0.3 m): no fissure particle (as --fissure-width 0 leaves them)."""
    d = os.path.join(str(root), name)
    os.makedirs(d)
    time, strain, stress = synthetic_curve(b=0.0)
    write_csv(os.path.join(d, "stress_strain.csv"), time, strain, stress)
    mode, tfail = [1] * NX * NX, [-1.0] * NX * NX
    for i in range(NX // 2):
        k = (NX // 2) * NX + i
        mode[k], tfail[k] = 3, float(time[-1]) * 0.9
    write_dump(os.path.join(d, "dump.tension.final.gz"), NX, DX, mode, tfail)
    summ = {"scheme": "A2", "seed": 1, "nx": NX, "dim": 2, "data_file": "specimen",
            "fissure_file": "specimen.fissures"}
    summ.update(summ_extra or {})
    with open(os.path.join(d, "summary.json"), "w") as fh:
        json.dump(summ, fh)
    if fissure_text is not None:
        with open(os.path.join(d, "specimen.fissures"), "w") as fh:
            fh.write(fissure_text)
    return d, summ


def fissure_pixels(png):
    """Pixels of the fissure colour above the legend (the bottom 10 % of the picture)."""
    import matplotlib.image
    im = matplotlib.image.imread(png)[..., :3]
    top = im[: int(0.88 * im.shape[0])]
    return int((np.abs(top - FISSURE_RGB).max(axis=2) < 0.03).sum())


def end_pattern(d, summ, notes=None):
    """pattern_end.png of a synthetic case drawn as plot_case draws it (one picture: faster)."""
    an = plotting.an
    dump = plotting.attach_fissures(an.read_dump(os.path.join(d, "dump.tension.final.gz")), d, summ,
                                    warn=None if notes is None else notes.append)
    res = an.analyze_curve(an.read_stress_strain(os.path.join(d, "stress_strain.csv")))
    p = os.path.join(d, "pattern_end.png")
    plotting.pattern_png(p, dump, res["stages"]["end"]["time"], "end")
    return p, dump, res


def test_plot_draws_the_fissure_lines_without_fissure_particles(tmp_path):
    d, summ = make_case(tmp_path, "lines", "# segments\n0.1 0.1 0.5 0.5\n0.1 0.5 0.3 0.45\n")
    files = plotting.plot_case(d, None, summ)
    assert os.path.join(d, "pattern_end.png") in files and os.path.join(d, "patterns.png") in files
    for f in ("pattern_end.png", "pattern_peak.png", "patterns.png"):
        assert os.path.getsize(os.path.join(d, f)) > 1000
        assert fissure_pixels(os.path.join(d, f)) > 50, f           # the lines are there
    # the same case with an empty fissure file: no fissure particle, no line
    d0, summ0 = make_case(tmp_path, "nolines", "# segments\n")
    notes = []
    assert fissure_pixels(end_pattern(d0, summ0, notes)[0]) == 0 and notes == []
    # the sweep grid gets the lines too
    _, dump, res = end_pattern(d, summ, notes)
    assert len(dump["fissure_lines"]) == 2 and notes == []
    grid = str(tmp_path / "fig_patterns_A.png")
    plotting.patterns_grid_png(grid, "A", [("A2 (seed 1)", dump, res["stages"])])
    assert fissure_pixels(grid) > 50


def test_plot_with_a_missing_or_bad_fissure_file(tmp_path, capsys):
    d, summ = make_case(tmp_path, "missing")                        # summary names a missing file
    files = plotting.plot_case(d, None, summ)
    assert all(os.path.getsize(f) > 1000 for f in files)
    assert capsys.readouterr().err == ""                            # absent: nothing to say
    d, summ = make_case(tmp_path, "bad", "0.1 0.1 0.5\n")
    assert fissure_pixels(end_pattern(d, summ)[0]) == 0
    assert "fissure lines not drawn" in capsys.readouterr().err
    d, summ = make_case(tmp_path, "dir", None)
    os.makedirs(os.path.join(d, "specimen.fissures"))               # unreadable (a directory)
    notes = []
    assert os.path.getsize(end_pattern(d, summ, notes)[0]) > 1000 and notes == ["%s is not a file" % os.path.join(d, "specimen.fissures")]
    assert rocktests._fissure_lines(d) == []
    assert rocktests._fissure_lines(str(tmp_path / "missing")) == []
    d, summ = make_case(tmp_path, "none", None, {"fissure_file": None})   # --data without a file
    assert end_pattern(d, summ)[1]["fissure_lines"] == []


def test_3d_slices_cut_the_discs(tmp_path):
    n, dx = 6, 0.05
    lines = ["ITEM: TIMESTEP", "100", "ITEM: NUMBER OF ATOMS", str(n ** 3), "ITEM: BOX BOUNDS ff ff ff",
             "0 0.3", "0 0.3", "0 0.3", "ITEM: ATOMS id type x y z i_kappa i_mode d_tfail"]
    for k in range(n ** 3):
        i, j, l = k % n, (k // n) % n, k // (n * n)
        lines.append("%d 1 %r %r %r 1 1 -1" % (k + 1, (i + 0.5) * dx, (j + 0.5) * dx, (l + 0.5) * dx))
    d = tmp_path / "c3"
    d.mkdir()
    with gzip.open(str(d / "dump.tension.final.gz"), "wt") as fh:
        fh.write("\n".join(lines) + "\n")
    time, strain, stress = synthetic_curve(b=0.0)
    write_csv(str(d / "stress_strain.csv"), time, strain, stress)
    # a vertical disc (normal y) centred in the block, and a small one in the bottom layer only
    (d / "specimen.fissures").write_text("# 3D discs\n0.15 0.15 0.15 0 1 0 0.1\n"
                                         "0.15 0.15 0.025 0 1 0 0.02\n")
    dump = plotting.attach_fissures(plotting.an.read_dump(str(d / "dump.tension.final.gz")), str(d))
    assert dump["fissures"]["kind"] == ff.DISC and dump["fissure_lines"] == []
    sub, zl = plot3d.slice_dump(dump, 0.5)
    assert abs(zl - 0.15) == pytest.approx(0.025)          # a layer next to mid-depth
    h = math.sqrt(0.1 ** 2 - 0.025 ** 2)
    assert len(sub["fissure_lines"]) == 1
    assert sub["fissure_lines"][0] == pytest.approx(np.array([[0.15 - h, 0.15], [0.15 + h, 0.15]]))
    sub, zl = plot3d.slice_dump(dump, 0.0)
    assert zl == pytest.approx(0.025) and len(sub["fissure_lines"]) == 1
    assert sub["fissure_lines"][0] == pytest.approx(np.array([[0.13, 0.15], [0.17, 0.15]]))
    files = plot3d.plot_case3d(str(d), None, {"dim": 3})
    assert os.path.join(str(d), "cracks3d.png") in files
    assert fissure_pixels(str(d / "pattern_end.png")) > 20
