"""Tests of the rock tests of the tool: formulas, specimens, argument errors, and reduced-size runs
of 'sphfrac run --test brazilian|ucs|scb' (serial and 2 MPI ranks) through the real build/lmp."""

import json
import math
import os
import shutil

import numpy as np
import pytest

from conftest import REPO, run_tool
from sphfraclib import rocktests as rt
from sphfraclib import run as runmod
from sphfraclib import specimens as sp

LMP = os.path.join(REPO, "build", "lmp")
HAVE_LMP = os.path.isfile(LMP) and os.access(LMP, os.X_OK)
HAVE_MPI = shutil.which("mpirun") is not None


def need_lmp(mpi=False):
    if HAVE_LMP and (HAVE_MPI or not mpi):
        return
    if os.environ.get("CI"):
        pytest.fail("build/lmp (or mpirun) is missing but CI is set")
    pytest.skip("build/lmp or mpirun is missing")


# ---------------------------------------------------------------- formulas

def test_brazilian_strength_and_hondros():
    assert rt.brazilian_strength(math.pi * 0.05 / 2 * 1e6, 0.05) == pytest.approx(1e6)
    assert rt.hondros_factor(0.0) == 1.0
    for a in (0.01, 0.05, 0.1):     # small-angle expansion 1 - 4 alpha^2 / 3
        assert rt.hondros_factor(a) == pytest.approx(1 - 4 * a * a / 3, abs=2 * a ** 4)
    assert rt.hondros_factor(math.radians(5)) == pytest.approx(0.98986, abs=1e-5)
    with pytest.raises(ValueError):
        rt.hondros_factor(-0.1)


def test_ucs_mohr_coulomb():
    assert rt.ucs_mohr_coulomb(3e6, 30) == pytest.approx(2 * 3e6 * math.sqrt(3))   # 10.392 MPa
    assert rt.ucs_mohr_coulomb(1e6, 0) == pytest.approx(2e6)


def test_scb_geometry_factor():
    # ISRM fit, evaluated by hand at s/R = 0.8, a/R = 0.5 and at s/R = 0.5, a/R = 0.2
    assert rt.scb_geometry_factor(0.8, 0.5) == pytest.approx(
        -1.297 + 9.516 * 0.8 - (0.47 + 16.457 * 0.8) * 0.5 + (1.071 + 34.401 * 0.8) * 0.25)
    assert rt.scb_geometry_factor(0.8, 0.5) == pytest.approx(6.64595, abs=1e-5)
    assert rt.scb_geometry_factor(0.5, 0.2) == pytest.approx(2.45216, abs=1e-5)
    # a longer notch or a wider span raise the stress intensity
    assert rt.scb_geometry_factor(0.8, 0.6) > rt.scb_geometry_factor(0.8, 0.4)
    assert rt.scb_geometry_factor(0.8, 0.5) > rt.scb_geometry_factor(0.6, 0.5)
    for sr, b in ((0.9, 0.5), (0.4, 0.5), (0.8, 0.1), (0.8, 0.7)):
        with pytest.raises(ValueError):
            rt.scb_geometry_factor(sr, b)
    K = rt.scb_toughness(1000.0, 0.05, 0.025, 0.04)
    assert K == pytest.approx(6.64595 * 1000 * math.sqrt(math.pi * 0.025) / 0.1, rel=1e-4)


def test_child_environment_drops_the_callers_mpi_job():
    env = {"PATH": "/usr/bin", "PMIX_RANK": "0", "OMPI_MCA_ess": "singleton", "OMPI_MCA_orte_launch": "1",
           "OMPI_COMM_WORLD_SIZE": "1", "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_MCA_btl": "self,vader"}
    assert runmod.child_environment(env) == {"PATH": "/usr/bin", "OMPI_ALLOW_RUN_AS_ROOT": "1",
                                         "OMPI_MCA_btl": "self,vader"}


def test_principal_direction():
    t = np.linspace(0, 1, 20)
    assert rt.principal_direction_deg(0 * t, t) == pytest.approx(0.0, abs=1e-9)
    assert rt.principal_direction_deg(t, t) == pytest.approx(45.0)
    assert math.isnan(rt.principal_direction_deg([0, 1], [0, 1]))


# ---------------------------------------------------------------- specimens

def test_disc_and_flats():
    x, y, info = sp.disc(0.05, 40, 0.0)
    assert x.size == pytest.approx(math.pi / 4 * 40 ** 2, rel=0.03)
    assert np.all(x * x + y * y <= 0.025 ** 2)
    assert abs(x.mean()) < 1e-12 and abs(y.mean()) < 1e-12
    x2, y2, info2 = sp.disc(0.05, 40, 40.0)
    assert np.abs(y2).max() <= 0.025 * math.cos(math.radians(20)) + 1e-12
    assert info2["contact_width"] == pytest.approx(0.05 * math.sin(math.radians(20)))
    with pytest.raises(sp.SpecimenError):
        sp.disc(0.05, 40, 70.0)
    with pytest.raises(sp.SpecimenError):
        sp.disc(-1, 40)


@pytest.mark.parametrize("angle", [15.0, 30.0, 45.0, 89.0])
def test_disc_lattice_rotated(angle):
    """--lattice-angle: the square lattice (spacing dx) rotated about the disc centre, the
    outline and the flats unchanged, the same number of particles within a few boundary cells."""
    x0, y0, _ = sp.disc(0.05, 40, 10.0)
    x, y, info = sp.disc(0.05, 40, 10.0, angle)
    dx = info["dx"]
    assert info["lattice_angle_deg"] == angle
    assert np.all(x * x + y * y <= 0.025 ** 2)
    assert np.abs(y).max() <= 0.025 * math.cos(math.radians(5)) + 1e-12
    assert abs(x.size - x0.size) < 0.03 * x0.size
    # lattice directions: in the rotated frame every particle sits on the grid of spacing dx
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    u, v = (c * x + s * y) / dx, (-s * x + c * y) / dx
    assert np.allclose(u - np.floor(u), 0.5, atol=1e-9) and np.allclose(v - np.floor(v), 0.5, atol=1e-9)
    # and it is not the aligned lattice
    assert not np.allclose((x / dx) - np.floor(x / dx), 0.5, atol=1e-6)


def test_disc_lattice_angle_zero_is_the_aligned_lattice():
    x0, y0, i0 = sp.disc(0.05, 40, 10.0)
    x, y, i = sp.disc(0.05, 40, 10.0, 0.0)
    assert np.array_equal(x0, x) and np.array_equal(y0, y) and "lattice_angle_deg" not in i
    # rotating the full grid by 0 about the centre gives the same points (the same phase)
    u, v = sp.rotated_grid(0.025, 0.05 / 40, 0.0)
    keep = (u * u + v * v <= 0.025 ** 2) & (np.abs(v) <= 0.025 * math.cos(math.radians(5)))
    assert sorted(zip(np.round(u[keep], 12), np.round(v[keep], 12))) == \
        sorted(zip(np.round(x0, 12), np.round(y0, 12)))


@pytest.mark.parametrize("angle", [-1.0, 90.0, float("nan")])
def test_disc_lattice_angle_rejected(angle):
    with pytest.raises(sp.SpecimenError, match="lattice angle must lie in"):
        sp.disc(0.05, 40, 10.0, angle)


def test_brazilian_crack_as_a_pure_cut(tmp_path):
    """--fissure-width 0 on a brazilian --fissure-list crack: the pair cut alone, no particle
    starts failed; auto keeps the band of particles within dx/2 (as before)."""
    f = tmp_path / "c.csv"
    f.write_text("xc,yc,length,angle_deg\n0,0,0.03,60\n")
    class A:
        test = "brazilian"
        nx = 60
        diameter = 0.1
        flat_angle = None
        lattice_angle = 30.0
        loading = "grips"
        fissure_list = str(f)
        scheme = None
        flaw = None
        rho = 2600.0
    A.fissure_width = "auto"
    band = rt.build_specimen("brazilian", A, str(tmp_path / "a.data"))
    A.fissure_width = "0"
    cut = rt.build_specimen("brazilian", A, str(tmp_path / "b.data"))
    assert band["nfissure_particles"] >= 0.03 / (0.1 / 60) - 2 and cut["nfissure_particles"] == 0
    assert band["segments"] == cut["segments"] and band["nfissures"] == cut["nfissures"] == 1


def test_specimen_command_prints_the_grip_variables(tmp_path):
    r = run_tool("specimen", "--test", "brazilian", "--nx", "20", "--loading", "grips", "--lattice-angle",
                 "30", "-o", str(tmp_path / "g.data"))
    assert r.returncode == 0, r.stderr
    assert "(deck: -var diameter 0.05 -var loading grips -var flat 10.0 -var gripdepth 2)" in r.stdout


def test_brazilian_loading_vars():
    """The deck variables of --loading / --lattice-angle: none for the default (platens on the
    aligned lattice, so the committed runs stay as they were), the exact diameter on a rotated
    lattice, and loading, flat angle and grip depth with grips."""
    class A:
        loading = None
        lattice_angle = None
    spec = {"diameter": 0.1, "flat_angle_deg": 20.0}
    assert rt.brazilian_loading_vars(A, spec) == {}
    A.loading = "grips"
    assert rt.brazilian_loading_vars(A, spec) == {"diameter": "0.1", "loading": "grips", "flat": "20.0",
                                                  "gripdepth": str(rt.GRIP_DEPTH)}
    spec["lattice_angle_deg"] = 30.0
    assert rt.brazilian_loading_vars(A, spec)["diameter"] == "0.1"


def test_semidisc_notch_between_columns(tmp_path):
    x, y, info = sp.semidisc(0.05, 40, 0.025)
    dx = info["dx"]
    assert np.all(y > 0) and np.abs(x).min() == pytest.approx(0.5 * dx)
    assert info["notch"] == (0.0, 0.0, 0.0, 0.025)
    # a sharp notch: no particle within dx/4 of it (the pairs across it are cut by pair sphfrac)
    n = sp.write_specimen(str(tmp_path / "scb.data"), x, y, dx, 2600, [info["notch"]], fissure_width=0.25 * dx)
    assert n == 0
    # with the fissure convention of the generator (dx/2 plus a margin) the two columns next to it
    n = sp.write_specimen(str(tmp_path / "scb.data"), x, y, dx, 2600, [info["notch"]], fissure_width=0.51 * dx)
    assert n == 2 * int(round(0.025 / dx))
    segs = sp.read_fissure_list(str(tmp_path / "scb.data.fissures"))
    assert segs == [info["notch"]]
    with pytest.raises(sp.SpecimenError):
        sp.semidisc(0.05, 40, 0.06)


def test_rectangle_flaw_and_fissure_list_errors(tmp_path):
    x, y, info = sp.rectangle(0.076, 0.152, 20)
    assert x.size == 20 * 40
    f = sp.centred_flaw(0.038, 0.076, 0.0127, 45)
    assert math.hypot(f[2] - f[0], f[3] - f[1]) == pytest.approx(0.0127)
    assert (f[3] - f[1]) / (f[2] - f[0]) == pytest.approx(1.0)
    bad = tmp_path / "bad.txt"
    bad.write_text("# x1 y1 x2 y2\n0 0 1\n")
    with pytest.raises(sp.SpecimenError, match="line 2: expected 4 finite numbers"):
        sp.read_fissure_list(str(bad))
    bad.write_text("0 0 one 1\n")
    with pytest.raises(sp.SpecimenError, match="line 1: expected 4 numbers"):
        sp.read_fissure_list(str(bad))
    with pytest.raises(sp.SpecimenError, match="cannot read fissure list"):
        sp.read_fissure_list(str(tmp_path / "missing.txt"))


def test_specimen_command(tmp_path):
    out = tmp_path / "flaw.data"
    r = run_tool("specimen", "--test", "ucs", "--nx", "20", "--width", "0.076", "--height", "0.152",
                 "--flaw", "0.0127", "45", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert "1 fissure segments" in r.stdout
    assert len(sp.read_fissure_list(str(out) + ".fissures")) == 1
    r = run_tool("specimen", "--test", "ucs", "--nx", "30", "--scheme", "A2", "-o", str(tmp_path / "a2.data"))
    assert r.returncode == 0, r.stderr
    assert len(sp.read_fissure_list(str(tmp_path / "a2.data.fissures"))) > 5


@pytest.mark.parametrize("args,text", [
    (["--test", "brazilian", "--flaw", "0.01", "45"], "--flaw applies to --test ucs only"),
    (["--test", "ucs", "--diameter", "0.05"], "--diameter applies to --test brazilian only"),
    (["--test", "brazilian", "--span", "0.04"], "--span applies to --test scb only"),
    (["--test", "scb", "--width", "0.1"], "--width applies to --test ucs only"),
    (["--test", "brazilian", "--scheme", "A2"], "--scheme A2 applies to --test ucs"),
    (["--test", "brazilian", "--nx", "4"], "--nx must be >= 8"),
    (["--test", "scb", "--nx", "10"], "--nx must be >= 16"),
    (["--test", "scb", "--notch", "0.04"], "outside the ISRM range [0.2, 0.6]"),
    (["--test", "scb", "--span", "0.01"], "outside the ISRM range [0.5, 0.8]"),
    (["--test", "brazilian", "--flat-angle", "70"], "--flat-angle must lie in [0, 60)"),
    (["--test", "brazilian", "--diameter", "-1"], "--diameter must be > 0"),
    (["--test", "brazilian", "--lattice-angle", "30"], "--lattice-angle 30 with --loading platens"),
    (["--test", "brazilian", "--lattice-angle", "90", "--loading", "grips"],
     "--lattice-angle must lie in [0, 90)"),
    (["--test", "brazilian", "--lattice-angle", "-5", "--loading", "grips"],
     "--lattice-angle must lie in [0, 90)"),
    (["--test", "brazilian", "--loading", "grips", "--flat-angle", "0"],
     "--loading grips needs flats to grip"),
    (["--test", "brazilian", "--loading", "jaws"], "invalid choice: 'jaws'"),
    (["--test", "ucs", "--lattice-angle", "30"], "--lattice-angle applies to --test brazilian only"),
    (["--test", "brazilian", "--fissure-width", "0"], "--fissure-width with --test brazilian applies to "
     "the cracks of --fissure-list"),
    (["--test", "ucs", "--fissure-width", "0"], "--fissure-width applies to --test tension presets and "
     "--test brazilian --fissure-list, not to --test ucs"),
    (["--test", "scb", "--loading", "grips"], "--loading applies to --test brazilian only"),
    (["--test", "ucs", "--flaw", "-0.01", "45"], "the length must be > 0"),
    (["--test", "ucs", "--data", "x.data"], "--data applies to --test tension only"),
    (["--test", "cube"], "invalid choice: 'cube'"),
])
def test_run_rejects(tmp_path, args, text):
    r = run_tool("run", *args, "--out", str(tmp_path / "c"))
    assert r.returncode == 2, r.stdout + r.stderr
    assert text in r.stderr


def test_run_rejects_bad_fissure_list(tmp_path):
    bad = tmp_path / "f.txt"
    bad.write_text("0,0,1\n")
    r = run_tool("run", "--test", "ucs", "--fissure-list", str(bad), "--out", str(tmp_path / "c"))
    assert r.returncode == 2 and "line 1: 3 columns, expected 4" in r.stderr, r.stderr
    bad.write_text("xc,yc,length,angle_deg\n0.3,0.3,-0.1,0\n")
    r = run_tool("run", "--test", "ucs", "--fissure-list", str(bad), "--out", str(tmp_path / "c"))
    assert r.returncode == 2 and "line 2: length" in r.stderr, r.stderr


def test_fissure_list_rows_as_in_the_fissure_tool(tmp_path):
    """--fissure-list of the rock tests reads the CSV of 'sphfrac fissures' (xc,yc,length,angle)."""
    f = tmp_path / "one.csv"
    f.write_text("xc,yc,length,angle_deg\n0.3,0.3,0.06,45\n")

    class A:
        fissure_list = str(f)
        scheme = None
        flaw = None
    segs = rt._fissure_segments(A, 0.6, 0.6, 60)
    assert len(segs) == 1
    x1, y1, x2, y2 = segs[0]
    assert math.hypot(x2 - x1, y2 - y1) == pytest.approx(0.06)
    assert (x1 + x2) / 2 == pytest.approx(0.3) and (y2 - y1) / (x2 - x1) == pytest.approx(1.0)


def test_specimen_requires_test(tmp_path):
    r = run_tool("specimen", "-o", str(tmp_path / "x.data"))
    assert r.returncode == 2 and "--test" in r.stderr


# ---------------------------------------------------------------- reduced-size runs

def _run(tmp_path, name, *args):
    out = tmp_path / name
    r = run_tool("run", *args, "--out", str(out), "-q")
    assert r.returncode == 0, r.stdout + r.stderr
    return json.loads((out / "summary.json").read_text())


def _same(a, b, keys):
    for k in keys:
        assert a[k] == pytest.approx(b[k], rel=1e-9, abs=1e-12), k
    assert a["first_failure"] == b["first_failure"]


def test_brazilian_intact_serial_and_mpi(tmp_path):
    need_lmp(mpi=True)
    common = ["--test", "brazilian", "--nx", "36", "--var", "v", "0.01", "--var", "stopfrac", "0.85"]
    s = _run(tmp_path, "b1", *common)
    print("brazilian nx 36: sigma_t %.4g Pa, first failure %s, split %.2f, %.1f s"
          % (s["tensile_strength_Pa"], s["first_failure"]["distance_from_centre_over_D"],
             s["split_coverage"], s["wall_time_s"]))
    assert abs(s["tensile_strength_Pa"] / 1e6 - 1) < 0.15
    ff = s["first_failure"]
    assert ff["mode"] == "tensile"
    assert ff["distance_from_centre_m"] <= 0.05 / 10
    assert s["split_coverage"] >= 0.8           # the crack runs along the loaded diameter
    for f in ("load.csv", "load.png", "pattern.png", "pattern_stages.png", "dump.brazilian.final.gz"):
        assert (tmp_path / "b1" / f).stat().st_size > 0
    # no absolute paths of this machine in the record (as for 'sphfrac run')
    from test_result_paths import absolute_paths
    assert absolute_paths((tmp_path / "b1" / "summary.json").read_text()) == []
    p = _run(tmp_path, "b2", *common, "--np", "2")
    _same(s, p, ("tensile_strength_Pa", "peak_load_N_per_m", "n_tensile", "n_shear"))


def test_brazilian_grips_on_a_rotated_lattice(tmp_path):
    """--loading grips: the flats' particles as rigid frictionless grips split the disc along the
    loaded diameter on the aligned and on a 30-degree lattice, at nearly the same load (the platens
    on the rotated lattice would press its staircase flats on single particles)."""
    need_lmp()
    common = ["--test", "brazilian", "--nx", "32", "--flat-angle", "20", "--loading", "grips",
              "--var", "v", "0.01"]
    a = _run(tmp_path, "g0", *common)
    r = _run(tmp_path, "g30", *common, "--lattice-angle", "30")
    print("grips nx 32: P %.4g / %.4g N/m (0 / 30 deg), first failure r/D %.3f / %.3f"
          % (a["peak_load_N_per_m"], r["peak_load_N_per_m"],
             a["first_failure"]["distance_from_centre_over_D"],
             r["first_failure"]["distance_from_centre_over_D"]))
    assert r["specimen"]["lattice_angle_deg"] == 30.0 and "lattice_angle_deg" not in a["specimen"]
    assert r["settings"]["geometry"]["lattice_angle"] == 30.0
    assert a["settings"]["geometry"]["loading"] == "grips"
    assert "lattice_angle" not in a["settings"]["geometry"]
    for s in (a, r):
        assert s["status"] == "ok"
        assert abs(s["tensile_strength_Pa"] / 1e6 - 1) < 0.2
        assert s["first_failure"]["mode"] == "tensile"
        assert s["split_coverage"] >= 0.8
    # 6 % apart at nx 32 (2.7 % at nx 40, within 2 % at nx 60: results.md); the platens on the
    # rotated lattice do not reach a peak at all
    assert r["peak_load_N_per_m"] == pytest.approx(a["peak_load_N_per_m"], rel=0.1)
    # the grip of the top flat: its particles' x-span is the flat's chord within a spacing
    dx = a["specimen"]["dx"]
    chord = 0.05 * math.sin(math.radians(10))
    assert abs(a["contact_width_at_peak_m"] - chord) <= dx


def test_brazilian_grips_elastic_centre_stress_on_a_rotated_lattice(tmp_path):
    """The elastic stress at the centre of the disc loaded by the grips, per 2P/(pi D), on the
    aligned and on a 45-degree lattice (artificial stress off: with the default astress 0.3 4 the
    centre stress of the 45-degree lattice is about 19 % higher, results.md): an isotropic disc
    loaded by tractions has a field independent of the lattice."""
    need_lmp()
    from sphfraclib import mixedmode as mm
    ratios = []
    for a in ("0", "45"):
        out = tmp_path / ("e" + a)
        r = run_tool("run", "--test", "brazilian", "--nx", "32", "--flat-angle", "20", "--loading",
                     "grips", "--lattice-angle", a, "--var", "pairextra", "astress 0 4",
                     "--var", "maxdisp", "7e-6", "--dumpevery", "1000", "--out", str(out), "-q")
        assert "no peak" in r.stderr, r.stdout + r.stderr      # stopped in the elastic range
        load = np.genfromtxt(str(out / "load.csv"), delimiter=",", names=True)
        assert load["n_failed"][-1] == 0
        step = max(int(f.name.split(".")[-2]) for f in out.glob("dump.brazilian.*.gz")
                   if f.name.split(".")[-2].isdigit())
        d = mm._read_final_dump(str(out / ("dump.brazilian.%d.gz" % step)))
        s0 = 2 * np.interp(step, load["step"], load["load"]) / (math.pi * 0.05)
        c = np.hypot(d["x"], d["y"]) < 0.003
        ratios.append(d["d_sxx"][c].mean() / s0)
    print("centre sxx / (2P/(pi D)): %.3f (aligned), %.3f (45 deg)" % tuple(ratios))
    assert 0.9 < ratios[0] < 1.02
    assert ratios[1] == pytest.approx(ratios[0], rel=0.03)


@pytest.mark.parametrize("extra,text", [
    (["-var", "loading", "jaws"], "loading jaws: allowed platens or grips"),
    (["-var", "loading", "grips", "-var", "flat", "0"], "loading grips needs flats"),
    (["-var", "loading", "grips", "-var", "flat", "1", "-var", "gripdepth", "0"], "a grip has no particles"),
])
def test_brazilian_deck_rejects_bad_loading(tmp_path, extra, text):
    need_lmp()
    import subprocess
    r = run_tool("specimen", "--test", "brazilian", "--nx", "16", "-o", str(tmp_path / "d.data"))
    assert r.returncode == 0, r.stderr
    p = subprocess.run([LMP, "-in", os.path.join(REPO, "examples", "brazilian", "in.brazilian"),
                        "-var", "data", "d.data", "-log", "none"] + extra,
                       cwd=str(tmp_path), capture_output=True, text=True, timeout=120)
    assert p.returncode != 0
    assert text in p.stdout + p.stderr


def test_ucs_intact_serial_and_mpi(tmp_path):
    need_lmp(mpi=True)
    common = ["--test", "ucs", "--nx", "30"]
    s = _run(tmp_path, "u1", *common)
    print("ucs nx 30: %.4g Pa (MC %.4g), E %.4g, tensile %d shear %d, %.1f s"
          % (s["ucs_Pa"], s["ucs_mohr_coulomb_Pa"], s["E_Pa"], s["n_tensile"], s["n_shear"], s["wall_time_s"]))
    assert abs(s["ucs_error"]) < 0.15
    assert abs(s["E_Pa"] / 17e9 - 1) < 0.1
    assert s["first_failure"]["mode"] == "shear"
    assert s["n_shear"] > s["n_tensile"]
    p = _run(tmp_path, "u2", *common, "--np", "2")
    _same(s, p, ("ucs_Pa", "E_Pa", "n_tensile", "n_shear"))


def test_ucs_nonlocal_shear_serial_and_mpi(tmp_path):
    # failure nonlocal/shear (Mohr-Coulomb on the averaged stress) on a reduced closed-flaw prism:
    # it fails in shear and tension, and 1 and 2 MPI ranks agree (the shear choices of ghosts go
    # to their owners by the reverse comm); the intact prism at R = 3 spacings keeps the local UCS
    need_lmp(mpi=True)
    common = ["--test", "ucs", "--nx", "16", "--width", "0.076", "--height", "0.152", "--flaw", "0.0254", "45",
              "--flaw-friction", "0.5", "--var", "KIc", "0.25e6", "--var", "failmodel", "nonlocal/shear",
              "--var", "crackcut", "yes", "--var", "stopfrac", "0.7"]
    s = _run(tmp_path, "n1", *common)
    print("ucs nonlocal/shear flaw nx 16: %.4g Pa, tensile %d shear %d, %.1f s"
          % (s["ucs_Pa"], s["n_tensile"], s["n_shear"], s["wall_time_s"]))
    assert s["n_shear"] > 0 and s["n_tensile"] > 0
    p = _run(tmp_path, "n2", *common, "--np", "2")
    _same(s, p, ("ucs_Pa", "E_Pa", "n_tensile", "n_shear"))
    paper = _run(tmp_path, "i0", "--test", "ucs", "--nx", "20")
    nls = _run(tmp_path, "i1", "--test", "ucs", "--nx", "20", "--var", "KIc", "0.4945e6", "--var", "failmodel",
               "nonlocal/shear")
    print("ucs intact nx 20: mohr/coulomb %.4g Pa, nonlocal/shear %.4g Pa" % (paper["ucs_Pa"], nls["ucs_Pa"]))
    assert nls["ucs_Pa"] == pytest.approx(paper["ucs_Pa"], rel=0.03)


def test_scb_serial_and_mpi(tmp_path):
    need_lmp(mpi=True)
    common = ["--test", "scb", "--nx", "40"]
    s = _run(tmp_path, "s1", *common)
    print("scb nx 40: K_Ic %.4g Pa m^0.5 (Y' %.4g), first failure %.3g m from the notch tip, %.1f s"
          % (s["KIc_Pa_sqrt_m"], s["Y_prime"], s["first_failure"]["distance_to_notch_tip_m"], s["wall_time_s"]))
    assert s["KIc_Pa_sqrt_m"] > 0 and s["Y_prime"] == pytest.approx(6.64595, abs=1e-4)
    ff = s["first_failure"]
    assert ff["mode"] == "tensile"
    assert ff["distance_to_notch_tip_m"] < 2 * s["specimen"]["dx"]
    p = _run(tmp_path, "s2", *common, "--np", "2")
    _same(s, p, ("KIc_Pa_sqrt_m", "peak_load_N_per_m", "n_tensile", "n_shear"))


def test_input_toughness():
    assert rt.input_toughness("0.3e6") == 3e5
    assert rt.input_toughness("none") is None
    assert rt.input_toughness("") is None
    assert rt.input_toughness("-1") is None


def test_sweep_and_analyze_with_test(tmp_path):
    need_lmp()
    out = tmp_path / "sw"
    r = run_tool("sweep", "--test", "ucs", "--schemes", "intact", "--nseeds", "1", "--nx", "16",
                 "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    rows = (out / "summary_ucs.csv").read_text().splitlines()
    assert len(rows) == 2 and rows[0].startswith("case,scheme,seed,nx,np,ucs_Pa,E_Pa")
    assert (out / "ucs_intact_nx16" / "pattern.png").stat().st_size > 0
    r = run_tool("analyze", str(out), "--test", "ucs")
    assert r.returncode == 0 and "ucs_intact_nx16" in r.stdout
    r = run_tool("analyze", str(out), "--test", "scb")
    assert r.returncode == 1 and "no case directories with --test scb" in r.stderr


def test_rock_sweep_resumes_and_refuses_changed_settings(tmp_path):
    """A rock-test sweep runs on the engine of the tension sweep: the same command again skips the
    case done, a changed setting is refused by name (exit 2) unless --rerun-changed, and
    --status reads the case list of sweep.json."""
    need_lmp()
    out = tmp_path / "bz"
    base = ["sweep", "--test", "brazilian", "--nx", "12", "--out", str(out)]
    r = run_tool(*base)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "1 cases (--test brazilian, nx 12), 0 done already, 1 to run" in r.stderr
    summary = out / "brazilian_nx12" / "summary.json"
    first = json.loads(summary.read_text())
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["test"] == "brazilian" and meta["cases"] == ["brazilian_nx12"]
    r = run_tool(*base)
    assert r.returncode == 0 and "1 done already, 0 to run" in r.stderr, r.stderr
    assert json.loads(summary.read_text())["date"] == first["date"]
    r = run_tool(*(base + ["--var", "sigt", "2e6"]))
    assert r.returncode == 2 and "sigt" in r.stderr and "--rerun-changed" in r.stderr, r.stderr
    assert json.loads(summary.read_text())["date"] == first["date"]
    r = run_tool(*(base + ["--var", "sigt", "2e6", "--rerun-changed"]))
    assert r.returncode == 0 and "0 done already, 1 to run" in r.stderr, r.stderr
    again = json.loads(summary.read_text())
    assert again["settings"]["variables"]["sigt"] != first["settings"]["variables"]["sigt"]
    assert again["tensile_strength_input_Pa"] == 2e6
    r = run_tool("sweep", "--status", str(out))
    assert r.returncode == 0 and "1 cases: 1 ok" in r.stdout, r.stdout + r.stderr


@pytest.mark.parametrize("args,text", [
    (["--test", "ucs", "--scheme", "Z9"], "unknown scheme 'Z9'"),
    (["--test", "scb", "--flaw", "0.01", "45"], "--flaw applies to --test ucs only"),
    (["--test", "brazilian", "--nx", "2"], "--nx must be >= 8"),
])
def test_specimen_rejects(tmp_path, args, text):
    r = run_tool("specimen", *args, "-o", str(tmp_path / "x.data"))
    assert r.returncode == 2 and text in r.stderr, r.stderr
    assert not (tmp_path / "x.data").exists()


def test_sigterm_stops_a_rock_test_and_marks_it(tmp_path):
    """SIGTERM (timeout, batch schedulers) to 'run --test' stops LAMMPS and marks the case."""
    import signal
    import subprocess
    import sys
    import time
    need_lmp()
    out = tmp_path / "u"
    p = subprocess.Popen([sys.executable, os.path.join(REPO, "tools", "sphfrac"), "run", "--test", "ucs",
                          "--nx", "40", "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         universal_newlines=True, env=dict(os.environ))
    csv = out / "load.csv"
    t0 = time.time()
    while not (csv.exists() and csv.stat().st_size > 400) and time.time() - t0 < 120:
        time.sleep(0.05)
    assert csv.exists(), "LAMMPS did not start"
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 143, err
    assert "interrupted (SIGTERM)" in err
    s = json.load(open(out / "summary.json"))
    assert s["status"] == "interrupted" and s["test"] == "ucs"
    size = csv.stat().st_size
    time.sleep(1.5)
    assert csv.stat().st_size == size, "LAMMPS still writes into the case directory"
