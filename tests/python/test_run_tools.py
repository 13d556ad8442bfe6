"""Tests of `tools/sphfrac run / sweep / analyze / plot` and of sphfraclib.analysis.

The end-to-end test runs the real build/lmp at nx 24 (a few seconds); it is
skipped when build/lmp is missing, unless the environment variable CI is set,
in which case it fails.
"""

import csv
import gzip
import json
import math
import os

import numpy as np
import pytest

from conftest import REPO, run_tool
from sphfraclib import analysis as an
from sphfraclib import sweep as sweepmod

# the lmp of the build under test (CTest sets SPHFRAC_LMP), else build/lmp
LMP = os.environ.get("SPHFRAC_LMP") or os.path.join(REPO, "build", "lmp")
HAVE_LMP = os.path.isfile(LMP) and os.access(LMP, os.X_OK)


def need_lmp():
    if HAVE_LMP:
        return
    if os.environ.get("CI"):
        pytest.fail("build/lmp is missing but CI is set: build first with "
                    "'cmake -S . -B build && cmake --build build'")
    pytest.skip("build/lmp is missing (build with 'cmake -S . -B build && cmake --build build'; "
                "set CI=1 to make this a failure)")


# ---------------------------------------------------------------- synthetic data

def synthetic_curve(E=17e9, peak_strain=6e-5, n_pre=300, n_post=80, b=1234.0):
    """Linear (slope E, intercept b) up to the peak, then exponential softening."""
    e_pre = np.linspace(0.0, peak_strain, n_pre)
    s_pre = E * e_pre + b
    de = e_pre[1] - e_pre[0]
    e_post = peak_strain + de * np.arange(1, n_post + 1)
    s_peak = s_pre[-1]
    s_post = s_peak * np.exp(-(e_post - peak_strain) / (10 * de))
    strain = np.concatenate([e_pre, e_post])
    stress = np.concatenate([s_pre, s_post])
    time = strain / 1e-2          # any monotonic time
    return time, strain, stress


def write_csv(path, time, strain, stress, nt=None):
    n = len(time)
    nt = np.zeros(n, dtype=int) if nt is None else nt
    with open(path, "w") as fh:
        fh.write("step,time,strain,stress,n_tensile,n_shear,n_failed,n_fissure\n")
        for k in range(n):
            fh.write("%d,%.12e,%.12e,%.12e,%d,0,%d,3\n" % (10 * k, time[k], strain[k], stress[k],
                                                          nt[k], nt[k]))


def write_dump(path, nx, dx, mode, tfail, timestep=100):
    """Tiny final dump in the deck's column layout (gzip)."""
    n = nx * nx
    lines = ["ITEM: TIMESTEP", str(timestep), "ITEM: NUMBER OF ATOMS", str(n),
             "ITEM: BOX BOUNDS ff ff pp", "0 %r" % (nx * dx), "0 %r" % (nx * dx),
             "%r %r" % (-dx / 2, dx / 2),
             "ITEM: ATOMS id type x y i_kappa i_mode d_tfail d_rho d_sxx d_syy d_sxy"]
    for k in range(n):
        i, j = k % nx, k // nx
        typ = 2 if mode[k] == 2 else 1
        lines.append("%d %d %r %r %d %d %r 2600 0 0 0" % (k + 1, typ, (i + 0.5) * dx, (j + 0.5) * dx,
                                                         1 if mode[k] == 1 else 0, mode[k], tfail[k]))
    with gzip.open(path, "wt") as fh:
        fh.write("\n".join(lines) + "\n")


# ---------------------------------------------------------------- analysis functions

def test_fit_modulus_recovers_slope():
    E = 17e9
    time, strain, stress = synthetic_curve(E=E)
    fit = an.fit_modulus(strain, stress)
    assert abs(fit["E"] - E) / E < 1e-6
    assert math.isclose(fit["intercept"], 1234.0, rel_tol=1e-3, abs_tol=1e-2)
    peak = stress.max()
    assert fit["stress"] == pytest.approx([0.2 * peak, 0.6 * peak])
    assert fit["stress_frac"] == [0.2, 0.6]
    # only pre-peak samples inside the window are used (the softening branch also
    # crosses 20-60 % of the peak)
    pre = np.arange(len(stress)) <= np.argmax(stress)
    inwin = (stress >= 0.2 * peak) & (stress <= 0.6 * peak)
    assert fit["npoints"] == int((pre & inwin).sum())
    assert fit["strain"][0] >= strain[np.argmax(stress >= 0.2 * peak)]
    assert fit["strain"][1] <= strain[np.argmax(stress)]


def test_fit_modulus_too_few_points_is_nan():
    fit = an.fit_modulus([0.0, 1.0, 2.0], [0.0, 10.0, 0.0])
    assert math.isnan(fit["E"]) and fit["npoints"] == 0


def test_peak_and_stages():
    time, strain, stress = synthetic_curve()
    ip = an.find_peak(stress)
    assert ip == 299 and stress[ip] == stress.max()
    st = an.load_stages(time, strain, stress)
    peak = stress[ip]
    assert st["peak"]["index"] == ip
    k = st["prepeak_half"]["index"]
    assert stress[k] >= 0.5 * peak > stress[k - 1] and k < ip
    k = st["postpeak_half"]["index"]
    assert k > ip and stress[k] <= 0.5 * peak < stress[k - 1]
    assert st["end"]["index"] == len(stress) - 1
    # a curve that never drops to half the peak has no post-peak stage
    st2 = an.load_stages(time[:305], strain[:305], stress[:305])
    assert "postpeak_half" not in st2 and st2["end"]["index"] == 304


def test_analyze_curve_counts(tmp_path):
    time, strain, stress = synthetic_curve()
    nt = np.where(np.arange(len(time)) > 299, 7, 0)
    p = tmp_path / "stress_strain.csv"
    write_csv(str(p), time, strain, stress, nt)
    res = an.analyze_curve(an.read_stress_strain(str(p)))
    assert abs(res["E_Pa"] - 17e9) / 17e9 < 1e-6
    assert res["peak_stress_Pa"] == pytest.approx(stress.max(), rel=1e-11)
    assert res["strain_at_peak"] == pytest.approx(6e-5, rel=1e-11)
    assert res["n_tensile"] == 7 and res["n_shear"] == 0


def test_stats():
    n, m, s = an.stats([1.0, 2.0, 4.0])
    assert n == 3 and m == pytest.approx(7 / 3)
    assert s == pytest.approx(np.std([1.0, 2.0, 4.0], ddof=1))
    n, m, s = an.stats([5.0, float("nan"), None])
    assert n == 1 and m == 5.0 and math.isnan(s)
    rows = [{"scheme": "A1", "seed": k, "E_GPa": e, "peak_MPa": p, "strain_at_peak": 1e-5 * k}
            for k, (e, p) in enumerate([(10.0, 0.5), (12.0, 0.7), (14.0, 0.6)], start=1)]
    rows.append({"scheme": "intact", "seed": 1, "E_GPa": 16.0, "peak_MPa": 1.0,
                 "strain_at_peak": 6e-5})
    tab = an.scheme_table(rows, ["intact", "A1"])
    assert [t["scheme"] for t in tab] == ["intact", "A1"]
    a1 = tab[1]
    assert a1["n"] == 3 and a1["seeds"] == [1, 2, 3]
    assert a1["E_GPa"] == pytest.approx((12.0, 2.0))
    assert a1["peak_MPa"][0] == pytest.approx(0.6) and a1["peak_MPa"][1] == pytest.approx(0.1)
    assert an.fmt_pm(12.0, 2.0) == "12 ± 2"
    assert an.fmt_pm(16.0, float("nan")) == "16"


def test_damage_classification_from_dump(tmp_path):
    nx, dx = 4, 0.15
    # 16 particles: 0-3 intact, 4-5 fissure, 6-7 tensile at t=1,2, 8 shear at t=3, 9 tensile never
    mode = [1] * 16
    tfail = [-1.0] * 16
    mode[4] = mode[5] = 2
    mode[6], tfail[6] = 3, 1.0
    mode[7], tfail[7] = 3, 2.0
    mode[8], tfail[8] = 4, 3.0
    mode[9], tfail[9] = 3, -1.0
    p = tmp_path / "dump.tension.final.gz"
    write_dump(str(p), nx, dx, mode, tfail)
    d = an.read_dump(str(p))
    assert d["natoms"] == 16 and d["timestep"] == 100
    assert an.lattice_spacing(d) == pytest.approx(dx)
    c = d["columns"]
    for t, ncrack in ((0.5, 0), (1.0, 1), (2.5, 2), (10.0, 3)):
        cls = an.classify(c["i_mode"], c["d_tfail"], t)
        assert int((cls == an.FISSURE).sum()) == 2
        assert int((cls == an.CRACK).sum()) == ncrack
        assert int((cls == an.MATRIX).sum()) == 14 - ncrack
    cls = an.classify(c["i_mode"], c["d_tfail"], 2.0)
    assert cls[6] == an.CRACK and cls[7] == an.CRACK and cls[8] == an.MATRIX
    assert cls[9] == an.MATRIX and cls[4] == an.FISSURE


# ---------------------------------------------------------------- argument errors

@pytest.mark.parametrize("args, text", [
    (["run", "--scheme", "Z9", "--out", "x"], "unknown scheme 'Z9'"),
    (["run", "--scheme", "A1", "--nx", "3", "--out", "x"], "--nx must be between"),
    (["run", "--scheme", "A1", "--nx", "abc", "--out", "x"], "invalid int value"),
    (["run", "--scheme", "A1", "--nx", "24"], "--out DIR is required"),
    (["run", "--out", "x"], "give --scheme NAME"),
    (["run", "--scheme", "A1", "--np", "0", "--out", "x"], "--np must be >= 1"),
    (["run", "--scheme", "A1", "--var", "data", "f", "--out", "x"], "--var data"),
    (["sweep", "--schemes", "A1,Q", "--out", "x"], "unknown scheme 'Q'"),
    (["sweep", "--seeds", "1,2", "--nseeds", "2", "--out", "x"], "either --seeds or --nseeds"),
    (["sweep", "--seeds", "1,a", "--out", "x"], "--seeds must be"),
    (["sweep", "--schemes", "A1"], "--out DIR is required"),
    (["run", "--scheme", "A1", "--fissure-width", "-0.001", "--out", "x"], "--fissure-width must be"),
    (["run", "--scheme", "A1", "--fissure-width", "wide", "--out", "x"], "--fissure-width must be"),
    (["run", "--scheme", "A1", "--fissure-width", "nan", "--out", "x"], "--fissure-width must be"),
    (["run", "--data", "spec", "--fissure-width", "0", "--out", "x"], "applies to --scheme presets"),
    (["run", "--test", "ucs", "--fissure-width", "0", "--out", "x"], "applies to --test tension"),
    (["sweep", "--schemes", "A1", "--fissure-width", "-1", "--out", "x"], "--fissure-width must be"),
    (["sweep", "--test", "brazilian", "--fissure-width", "0", "--out", "x"],
     "--fissure-width with --test brazilian applies to the cracks of --fissure-list"),
])
def test_argument_errors(tmp_path, args, text):
    r = run_tool(*args, cwd=str(tmp_path))
    assert r.returncode == 2, r.stderr
    assert text in r.stderr
    assert not (tmp_path / "x").exists()


def test_missing_lmp(tmp_path):
    for cmd in (["run", "--scheme", "intact", "--nx", "24"], ["sweep", "--schemes", "intact"]):
        r = run_tool(*cmd, "--lmp", str(tmp_path / "no" / "lmp"), "--out", str(tmp_path / "o"))
        assert r.returncode == 1
        assert "not found" in r.stderr and "build first" in r.stderr


def test_analyze_errors(tmp_path):
    r = run_tool("analyze", str(tmp_path / "missing"))
    assert r.returncode == 2 and "not a directory" in r.stderr
    r = run_tool("analyze", str(tmp_path))
    assert r.returncode == 1 and "no case directories" in r.stderr


# ---------------------------------------------------------------- analyze on a synthetic sweep

def make_fake_case(root, scheme, seed, nx, E, peak_strain):
    d = os.path.join(str(root), "%s_s%d_nx%d" % (scheme, seed, nx))
    os.makedirs(d)
    time, strain, stress = synthetic_curve(E=E, peak_strain=peak_strain, b=0.0)
    write_csv(os.path.join(d, "stress_strain.csv"), time, strain, stress)
    n = 8 * 8
    rng = np.random.RandomState(seed)
    mode = rng.choice([1, 1, 1, 2, 3, 4], size=n)
    tfail = np.where(mode >= 3, rng.uniform(0, time[-1], size=n), -1.0)
    write_dump(os.path.join(d, "dump.tension.final.gz"), 8, 0.075, mode.tolist(), tfail.tolist())
    summ = {"scheme": scheme, "seed": seed, "nx": nx, "np": 1, "E_Pa": E,
            "peak_stress_Pa": float(stress.max()), "strain_at_peak": peak_strain,
            "n_tensile": 0, "n_shear": 0, "wall_time_s": 1.5, "specimen": {"nfissures": 3}}
    with open(os.path.join(d, "summary.json"), "w") as fh:
        json.dump(summ, fh)
    return float(stress.max())


def test_analyze_synthetic_sweep(tmp_path):
    E = {("intact", 1): 17e9, ("A1", 1): 14e9, ("A1", 2): 16e9, ("A1", 3): 15e9,
         ("B2", 1): 12e9, ("B2", 2): 13e9}
    eps = {("intact", 1): 6e-5, ("A1", 1): 3e-5, ("A1", 2): 4e-5, ("A1", 3): 5e-5,
           ("B2", 1): 2e-5, ("B2", 2): 2.5e-5}
    peaks = {}
    for key in E:
        peaks[key] = make_fake_case(tmp_path, key[0], key[1], 24, E[key], eps[key])
    (tmp_path / "not_a_case").mkdir()
    r = run_tool("analyze", str(tmp_path))
    assert r.returncode == 0, r.stderr
    with open(str(tmp_path / "summary.csv")) as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["scheme"], int(r["seed"])) for r in rows] == \
        [("intact", 1), ("A1", 1), ("A1", 2), ("A1", 3), ("B2", 1), ("B2", 2)]
    for r in rows:
        key = (r["scheme"], int(r["seed"]))
        assert float(r["E_GPa"]) == pytest.approx(E[key] * 1e-9, rel=1e-5)
        assert float(r["peak_MPa"]) == pytest.approx(peaks[key] * 1e-6, rel=1e-5)
    md = (tmp_path / "summary.md").read_text()
    lines = {l.split("|")[1].strip(): [c.strip() for c in l.split("|")[1:-1]]
             for l in md.splitlines() if l.startswith("| ") and not l.startswith("| scheme")}
    # A1: E 14, 16, 15 GPa -> 15 ± 1; peak mean of 14e9*3e-5, 16e9*4e-5, 15e9*5e-5
    a1 = lines["A1"]
    assert a1[2] == "3" and a1[3] == "1,2,3"
    assert a1[4] == "15 ± 1"
    pk = [peaks[("A1", s)] * 1e-6 for s in (1, 2, 3)]
    assert a1[5] == an.fmt_pm(np.mean(pk), np.std(pk, ddof=1), digits=4)
    assert a1[6] == "40 ± 10"
    assert lines["B2"][4] == "12.5 ± 0.71"
    assert lines["intact"][4] == "17" and lines["intact"][2] == "1"
    assert "nproc" in md and "total wall time" in md and "command" in md
    for f in ("fig_curves_A.png", "fig_curves_B.png", "fig_curves_C.png", "fig_trend_length.png",
              "fig_trend_angle.png", "fig_trend_number.png", "fig_patterns_A.png",
              "fig_patterns_B.png", "fig_patterns_C.png"):
        assert (tmp_path / f).stat().st_size > 1000, f
    # plot re-draws one case
    case = tmp_path / "A1_s1_nx24"
    r = run_tool("plot", str(case))
    assert r.returncode == 0, r.stderr
    for f in ("stress_strain.png", "pattern_prepeak_half.png", "pattern_peak.png",
              "pattern_postpeak_half.png", "pattern_end.png", "patterns.png"):
        assert (case / f).stat().st_size > 1000, f


# ---------------------------------------------------------------- real runs

def test_run_end_to_end_intact(tmp_path):
    need_lmp()
    out = tmp_path / "case"
    r = run_tool("run", "--scheme", "intact", "--nx", "24", "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "ETA" in r.stderr
    s = json.loads((out / "summary.json").read_text())
    for key in ("E_Pa", "peak_stress_Pa", "strain_at_peak", "wall_time_s"):
        assert isinstance(s[key], float) and math.isfinite(s[key]), key
    assert abs(s["E_Pa"] - 17e9) / 17e9 < 0.2
    assert abs(s["peak_stress_Pa"] - 1e6) / 1e6 < 0.3
    assert s["E_fit_range"]["stress_fraction_of_peak"] == [0.2, 0.6]
    assert s["E_fit_range"]["npoints"] >= 10
    assert s["scheme"] == "intact" and s["seed"] == 1 and s["nx"] == 24 and s["np"] == 1
    assert s["generator"] and s["n_tensile"] + s["n_shear"] > 0
    assert "build/lmp" in s["lammps"]["command_line"] or "lmp" in s["lammps"]["executable"]
    assert s["specimen"]["nfissures"] == 0
    for f in ("specimen", "stress_strain.csv", "dump.tension.final.gz", "stress_strain.png",
              "pattern_prepeak_half.png", "pattern_peak.png", "pattern_end.png", "patterns.png",
              "log.lammps"):
        assert (out / f).stat().st_size > 0, f


def test_run_lammps_error_is_reported(tmp_path):
    need_lmp()
    out = tmp_path / "bad"
    r = run_tool("run", "--scheme", "A1", "--nx", "24", "--var", "kernel", "nosuchkernel",
                 "--out", str(out))
    assert r.returncode == 1
    assert "LAMMPS failed" in r.stderr and "ERROR" in r.stderr
    assert not (out / "summary.json").exists()


def test_resumed_csv_rows_replace_the_rows_after_the_restart(tmp_path):
    """rows of a resumed run (appended from the restart step on) win over the first run's"""
    from sphfraclib.analysis import read_stress_strain
    p = tmp_path / "stress_strain.csv"
    p.write_text("step,time,strain,stress\n0,0,0,0\n100,1,1,10\n200,2,2,20\n300,3,3,30\n"
                 "200,2,2,21\n300,3,3,31\n400,4,4,41\n")
    d = read_stress_strain(str(p))
    assert list(d["step"]) == [0, 100, 200, 300, 400]
    assert list(d["stress"]) == [0, 10, 21, 31, 41]


def test_analyze_curve_gauge_modulus(tmp_path):
    # a CSV with the extensometer column: E_gauge is the slope of the nominal stress against the
    # gauge strain over the same samples as E (here the gauge strain is 0.8 x the grip strain)
    time, strain, stress = synthetic_curve()
    p = tmp_path / "stress_strain.csv"
    write_csv(str(p), time, strain, stress)
    rows = open(str(p)).read().splitlines()
    with open(str(p), "w") as fh:
        fh.write(rows[0] + ",gauge_strain\n")
        for k, line in enumerate(rows[1:]):
            fh.write("%s,%.12e\n" % (line, 0.8 * strain[k]))
    res = an.analyze_curve(an.read_stress_strain(str(p)))
    assert abs(res["E_Pa"] - 17e9) / 17e9 < 1e-6
    assert res["E_gauge_Pa"] == pytest.approx(17e9 / 0.8, rel=1e-6)
    assert res["E_gauge_GPa"] == pytest.approx(17 / 0.8, rel=1e-6)


def test_analyze_curve_without_gauge_column(tmp_path):
    # CSVs of earlier decks (no gauge_strain) analyse as before, without the key
    time, strain, stress = synthetic_curve()
    p = tmp_path / "stress_strain.csv"
    write_csv(str(p), time, strain, stress)
    res = an.analyze_curve(an.read_stress_strain(str(p)))
    assert "E_gauge_Pa" not in res
    assert abs(res["E_Pa"] - 17e9) / 17e9 < 1e-6


# ---------------------------------------------------------------- --fissure-width of run / sweep

def test_fissure_width_rule():
    from sphfraclib import run as runmod
    # auto: dx/2 (None = the generator's default) in the paper mode, 0 in the toughness mode
    assert runmod.fissure_width_rule("auto", [])[0] is None
    assert runmod.fissure_width_rule(None, [("KIc", "none")])[0] is None
    assert runmod.fissure_width_rule("auto", [("sigt", "2e6"), ("KIc", "3e5")])[0] == 0.0
    # a given width wins in both modes
    assert runmod.fissure_width_rule("0.002", [("KIc", "3e5")])[0] == 0.002
    assert runmod.fissure_width_rule("0", [])[0] == 0.0
    for bad in ("-1", "x", "inf"):
        with pytest.raises(runmod.UsageError):
            runmod.fissure_width_rule(bad, [])


@pytest.mark.parametrize("extra, width, nfp_zero", [
    ([], 0.5 * 0.6 / 24, False),                          # paper mode: the band of dx/2
    (["--var", "KIc", "3e5"], 0.0, True),                  # toughness mode: pair cuts only
    (["--var", "KIc", "3e5", "--fissure-width", "0.0125"], 0.0125, False),   # given
])
def test_run_fissure_width_auto_and_given(tmp_path, extra, width, nfp_zero):
    need_lmp()
    out = tmp_path / "case"
    r = run_tool("run", "--scheme", "A4", "--nx", "24", "--out", str(out), "-q", *extra)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads((out / "summary.json").read_text())
    spec = s["specimen"]
    assert abs(spec["fissure_width"] - width) < 1e-12
    assert spec["nfissures"] > 0
    assert (spec["nfissure_particles"] == 0) == nfp_zero
    assert s["n_fissure_particles"] == spec["nfissure_particles"]
    assert spec["fissure_width_rule"].startswith("given" if "--fissure-width" in extra else "auto")
    # the header of the data file records the width that was drawn
    head = (out / "specimen").read_text().splitlines()[:4]
    assert any("fissure_width=" in h for h in head)
