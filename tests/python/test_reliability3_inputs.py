"""Issue 24 (reliability III), the fissure-input and sweep side:

* defect 2: summary.json records the settings of a case; sweep counts a case as done only with the
  same settings (else refuses, naming the setting, or reruns it with --rerun-changed); analyze
  refuses a table of cases of different settings;
* defect 10: a sweep locks its directory (a second one refuses, naming the holder's PID, or waits
  with --wait; a lock left by a dead process blocks nothing);
* defect 3: the rock tests refuse --fissure-list rows outside their specimen;
* defect 11: 3D placement has a progress line and a total bound; a specimen without intact
  particles is refused; '1_0' is not a number; duplicated rows are named in a warning.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO, TOOLS, run_tool, LMP, HAVE_LMP, need_lmp
from sphfraclib import casesettings as cs
from sphfraclib import run as runmod
from sphfraclib import sweep as sweepmod



@pytest.fixture
def fake_lmp(tmp_path):
    """An executable that is not LAMMPS: enough for everything a sweep does before it runs one."""
    p = tmp_path / "fake_lmp"
    p.write_text("#!/bin/sh\necho 'not LAMMPS' >&2\nexit 3\n")
    p.chmod(0o755)
    return str(p)


class Args:
    """The attributes of a parsed 'sphfrac sweep' that the settings of a tension case use."""

    def __init__(self, lmp, var=(), **kw):
        self.nx, self.np, self.lmp, self.deck, self.generator = 40, 1, lmp, None, None
        self.var, self.dim, self.fissure_width = [list(v) for v in var], 2, "auto"
        self.__dict__.update(kw)


def fake_done_case(root, lmp, scheme="A2", seed=1, nx=40, var=(), settings=True):
    """A finished case directory (status ok) as the given sweep settings would leave it."""
    d = os.path.join(str(root), runmod.case_name(scheme, seed, nx))
    os.makedirs(d)
    summ = {"status": "ok", "scheme": scheme, "seed": seed, "nx": nx, "np": 1,
            "E_Pa": 1.4e10, "peak_stress_Pa": 3.1e5, "strain_at_peak": 2.2e-5, "wall_time_s": 1.0}
    if settings:
        summ["settings"] = sweepmod.tension_case_settings(Args(lmp, var, nx=nx), scheme, seed, d)
    runmod.write_json(os.path.join(d, "summary.json"), summ)
    return d


# ---------------------------------------------------------------- defect 2: settings

def test_settings_record_names_what_differs(fake_lmp, tmp_path):
    a = sweepmod.tension_case_settings(Args(fake_lmp), "A2", 1, str(tmp_path))
    b = sweepmod.tension_case_settings(Args(fake_lmp, [("KIc", "0.3e6")]), "A2", 1, str(tmp_path))
    assert a["variables"]["KIc"] == "none" and a["fissure_width"] == "dx/2"
    assert a["lmp"]["sha256"] and a["deck"]["sha256"] and a["np"] == 1 and a["nx"] == 40
    assert cs.differences(a, a) == []
    d = cs.differences(a, b)
    assert "deck variable KIc: none -> 0.3e6" in d
    assert "fissure width (--fissure-width): dx/2 -> 0" in d
    # the same number written differently is the same setting; a rebuilt binary is not
    c = sweepmod.tension_case_settings(Args(fake_lmp, [("KIc", "300000")]), "A2", 1, str(tmp_path))
    assert cs.differences(b, c) == []
    with open(fake_lmp, "a") as fh:
        fh.write("# rebuilt\n")
    e = sweepmod.tension_case_settings(Args(fake_lmp), "A2", 1, str(tmp_path))
    assert [x for x in cs.differences(a, e) if x.startswith("LAMMPS executable")]
    assert cs.differences(a, dict(a, np=2)) == ["MPI ranks (--np): 1 -> 2"]


def test_sweep_refuses_a_case_run_with_other_settings(fake_lmp, tmp_path):
    out = tmp_path / "D"
    fake_done_case(out, fake_lmp)                        # done without --var KIc
    r = run_tool("sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", out,
                 "--lmp", fake_lmp, "--no-figures", "--var", "KIc", "0.3e6")
    assert r.returncode == 2, r.stderr
    assert "done already" not in r.stderr
    assert "A2_s1_nx40: " in r.stderr and "deck variable KIc: none -> 0.3e6" in r.stderr
    assert "--rerun-changed" in r.stderr and "another --out" in r.stderr
    # --np is a setting too
    r = run_tool("sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", out,
                 "--lmp", fake_lmp, "--no-figures", "--np", "2", "--mpirun", "true")
    assert r.returncode == 2 and "MPI ranks (--np): 1 -> 2" in r.stderr


def test_sweep_rerun_changed_runs_the_case_again(fake_lmp, tmp_path):
    out = tmp_path / "D"
    fake_done_case(out, fake_lmp)
    r = run_tool("sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", out,
                 "--lmp", fake_lmp, "--no-figures", "--var", "KIc", "0.3e6", "--rerun-changed")
    # it runs (the fake LAMMPS fails): not skipped as done
    assert "0 done already, 1 to run" in r.stderr and "A2_s1_nx40: FAILED" in r.stderr


def test_sweep_refuses_a_case_without_settings_record(fake_lmp, tmp_path):
    out = tmp_path / "D"
    fake_done_case(out, fake_lmp, settings=False)
    r = run_tool("sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", out,
                 "--lmp", fake_lmp, "--no-figures")
    assert r.returncode == 2 and "settings: not recorded" in r.stderr


def test_sweep_refuses_other_cases_of_other_settings_in_its_directory(fake_lmp, tmp_path):
    out = tmp_path / "D"
    fake_done_case(out, fake_lmp, scheme="B1")           # another sweep, paper mode
    r = run_tool("sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", out,
                 "--lmp", fake_lmp, "--no-figures", "--var", "KIc", "0.3e6")
    assert r.returncode == 2
    assert "case(s) of another sweep" in r.stderr and "first: B1_s1_nx40: " in r.stderr
    assert "deck variable KIc: none -> 0.3e6" in r.stderr
    assert not os.path.exists(str(out / "A2_s1_nx40"))   # refused before running anything


def test_analyze_refuses_cases_of_different_settings(fake_lmp, tmp_path):
    fake_done_case(tmp_path, fake_lmp, scheme="A2")
    fake_done_case(tmp_path, fake_lmp, scheme="B1", var=[("sigt", "2e6")])
    r = run_tool("analyze", tmp_path, "--no-figures")
    assert r.returncode == 1
    assert "different settings" in r.stderr and "deck variable sigt: 1e6 -> 2e6" in r.stderr
    assert not (tmp_path / "summary.md").exists()


def test_analyze_warns_about_cases_without_record(fake_lmp, tmp_path):
    fake_done_case(tmp_path, fake_lmp, scheme="A2")
    fake_done_case(tmp_path, fake_lmp, scheme="B1", settings=False)
    r = run_tool("analyze", tmp_path, "--no-figures")
    assert r.returncode == 0, r.stderr
    assert "1 case(s) have no settings record" in r.stderr and "B1_s1_nx40" in r.stderr


def test_sweep_reruns_a_case_after_a_changed_var(tmp_path):
    """The reproduction of issue 24 defect 2 with the real LAMMPS: the second sweep with --var KIc
    is refused, not 'done already' with the paper-mode peak."""
    need_lmp()
    out = tmp_path / "D"
    base = ["sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "24", "--out", out, "--no-figures"]
    r = run_tool(*base)
    assert r.returncode == 0, r.stderr
    summ = json.loads((out / "A2_s1_nx24" / "summary.json").read_text())
    assert summ["settings"]["variables"]["KIc"] == "none" and summ["settings"]["nx"] == 24
    r = run_tool(*base)                                  # same settings: done
    assert r.returncode == 0 and "1 done already, 0 to run" in r.stderr
    r = run_tool(*base, "--var", "KIc", "0.3e6")
    assert r.returncode == 2 and "deck variable KIc: none -> 0.3e6" in r.stderr


# ---------------------------------------------------------------- defect 10: the directory lock

HOLD = ("import sys, time; sys.path.insert(0, %r); from sphfraclib import casesettings as cs; "
        "fh = cs.lock_directory(sys.argv[1], ['holder']); print('locked', flush=True); "
        "time.sleep(float(sys.argv[2]))" % TOOLS)


def hold_lock(d, seconds):
    p = subprocess.Popen([sys.executable, "-c", HOLD, str(d), str(seconds)],
                         stdout=subprocess.PIPE, universal_newlines=True)
    assert p.stdout.readline().strip() == "locked"
    return p


def test_second_sweep_into_a_locked_directory_refuses(fake_lmp, tmp_path):
    out = tmp_path / "D"
    out.mkdir()
    p = hold_lock(out, 60)
    try:
        r = run_tool("sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", out,
                     "--lmp", fake_lmp, "--no-figures")
        assert r.returncode == 1
        assert "is in use by another sphfrac process, PID %d" % p.pid in r.stderr
        assert "--wait" in r.stderr and "to run" not in r.stderr
        r = run_tool("analyze", out, "--no-figures")
        assert r.returncode == 1 and "PID %d" % p.pid in r.stderr
    finally:
        p.kill()
        p.wait()


def test_running_sweep_holds_the_lock_until_it_ends(tmp_path):
    """Two sweeps into one directory: the second refuses while the first runs its cases (the lock
    is held through the run, not only while the sweep starts)."""
    slow = tmp_path / "slow_lmp"
    slow.write_text("#!/bin/sh\nsleep 4\nexit 3\n")
    slow.chmod(0o755)
    out = tmp_path / "D"
    from conftest import TOOL
    args = ["sweep", "--schemes", "A2", "--nseeds", "1", "--nx", "40", "--out", str(out),
            "--lmp", str(slow), "--no-figures"]
    first = subprocess.Popen([sys.executable, TOOL] + args, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, universal_newlines=True)
    try:
        screen = out / "A2_s1_nx40" / "lammps.screen"
        t0 = time.time()
        while not screen.exists() and time.time() - t0 < 60:
            time.sleep(0.05)
        assert screen.exists() and first.poll() is None
        r = run_tool(*args)
        assert r.returncode == 1, r.stderr
        assert "in use by another sphfrac process, PID %d" % first.pid in r.stderr
    finally:
        first.wait(timeout=120)
    fh = cs.lock_directory(str(out))        # released when the first sweep has ended
    fh.close()


def test_lock_of_a_dead_process_blocks_nothing(tmp_path):
    p = hold_lock(tmp_path, 60)
    with pytest.raises(cs.LockError, match="PID %d" % p.pid):
        cs.lock_directory(str(tmp_path))
    p.send_signal(signal.SIGKILL)                         # dies holding it: the file stays
    p.wait()
    assert os.path.isfile(str(tmp_path / cs.LOCK_NAME))
    fh = cs.lock_directory(str(tmp_path), ["me"])
    assert json.loads((tmp_path / cs.LOCK_NAME).read_text())["pid"] == os.getpid()
    fh.close()


def test_lock_wait_waits_for_the_holder(tmp_path):
    import io
    p = hold_lock(tmp_path, 1.5)
    buf = io.StringIO()
    t0 = time.time()
    fh = cs.lock_directory(str(tmp_path), wait=True, stream=buf)
    assert time.time() - t0 > 0.5 and p.wait() == 0
    assert "waiting for it to end (--wait)" in buf.getvalue() and "PID %d" % p.pid in buf.getvalue()
    fh.close()


# ---------------------------------------------------------------- defect 3: rows outside a rock test

@pytest.mark.parametrize("test,where", [
    ("brazilian", "outside the disc of diameter 0.05 m, whose origin is its centre (x, y within +-0.025 m"),
    ("ucs", "outside the 0.6 x 0.6 m prism, whose origin is its lower-left corner (0 <= x <= 0.6 m"),
    ("scb", "outside the half disc of radius 0.05 m, whose origin is the centre of its flat face")])
def test_rock_specimen_refuses_a_fissure_outside(tmp_path, test, where):
    lst = tmp_path / "f.csv"
    lst.write_text("xc,yc,length,angle_deg\n0.01,0.02,0.005,30\n5,5,0.01,0\n")
    r = run_tool("specimen", "--test", test, "--nx", "20", "--fissure-list", lst,
                 "-o", tmp_path / "s.data")
    assert r.returncode == 2, r.stdout
    assert "--fissure-list %s line 3: the fissure (centre 5" % lst in r.stderr and where in r.stderr
    assert not (tmp_path / "s.data").exists()


def test_rock_run_refuses_a_fissure_outside_before_lammps(fake_lmp, tmp_path):
    lst = tmp_path / "f.csv"
    lst.write_text("0.04,0.0,0.01,0\n")        # right of the 0.05 m disc (x > R = 0.025)
    r = run_tool("run", "--test", "brazilian", "--nx", "20", "--fissure-list", lst,
                 "--lmp", fake_lmp, "--out", tmp_path / "c")
    assert r.returncode == 2 and "lies completely outside the disc" in r.stderr


@pytest.mark.parametrize("test,row", [("brazilian", "0.0,0.024,0.01,0"),     # near the top
                                      ("brazilian", "0.03,0.0,0.02,0"),      # one end inside
                                      ("scb", "0.02,0.01,0.01,90"),
                                      ("ucs", "-0.01,0.3,0.04,0")])          # crosses the left face
def test_rock_specimen_accepts_fissures_reaching_in(tmp_path, test, row):
    lst = tmp_path / "f.csv"
    lst.write_text(row + "\n")
    r = run_tool("specimen", "--test", test, "--nx", "20", "--fissure-list", lst,
                 "-o", tmp_path / "s.data")
    assert r.returncode == 0, r.stderr


# ---------------------------------------------------------------- defect 11: fissure inputs

def test_3d_placement_has_a_total_bound(tmp_path):
    t0 = time.time()
    r = run_tool("fissures", "--dim", "3", "--p32", "20", "--min-dist", "0.05", "--nx", "8",
                 "--max-total-tries", "40", "-o", tmp_path / "x.data")
    assert r.returncode == 1
    assert "gave up after 40 redraws (discs refused by --min-dist/--edge-dist) in total " \
           "(--max-total-tries)" in r.stderr and "of 20 1/m reached" in r.stderr
    assert time.time() - t0 < 60 and os.listdir(str(tmp_path)) == []


def test_3d_total_bound_counts_redraws_not_discs(tmp_path):
    # about 40 discs for P32 3 without --min-dist: none is redrawn, so a bound of 1 is enough
    r = run_tool("fissures", "--dim", "3", "--p32", "3", "--nx", "8", "--max-total-tries", "1",
                 "-o", tmp_path / "x.data")
    assert r.returncode == 0, r.stderr


def test_3d_placement_progress_line():
    import argparse
    import io
    from sphfraclib import fissures as fis
    p = argparse.ArgumentParser()
    fis.add_parser(p.add_subparsers(dest="command"))
    cfg = fis.resolve(p.parse_args(["fissures", "--dim", "3", "--p32", "20", "--min-dist", "0.05",
                                    "--nx", "8", "--max-total-tries", "30", "-o", "unused"]))
    buf = io.StringIO()
    cfg.update(progress=buf, progress_every_s=0.0)
    with pytest.raises(fis.GenerationError, match="gave up after 30 redraws"):
        fis.build(cfg)
    lines = buf.getvalue().splitlines()
    assert lines and all(ln.startswith("sphfrac fissures: placing disc ") for ln in lines)
    assert "of 20 1/m reached): 30 redraws so far" in lines[-1] and "at most 30 in total" in lines[-1]


def every_row_csv(path, nx, width=0.6):
    """Full-width horizontal fissures through every lattice row of the nx x nx plate."""
    path.write_text("".join("%r,%r,%r,0\n" % (width / 2, (j + 0.5) * width / nx, width)
                            for j in range(nx)))
    return path


def test_fissure_list_flagging_every_particle_is_refused(tmp_path):
    lst = every_row_csv(tmp_path / "all.csv", 16)
    r = run_tool("fissures", "--nx", "16", "--fissure-list", lst, "-o", tmp_path / "x.data")
    assert r.returncode == 1
    assert "all 256 particles lie within the fissure width 0.01875 m of a fissure: no intact " \
           "particle is left" in r.stderr
    assert not (tmp_path / "x.data").exists()


def test_3d_specimen_flagging_every_particle_is_refused(tmp_path):
    r = run_tool("fissures", "--dim", "3", "--nx", "8", "--preset", "C2", "--fissure-width", "1",
                 "-o", tmp_path / "x.data")
    assert r.returncode == 1 and "all 512 particles lie within the fissure width 1" in r.stderr


def test_rock_test_flagging_every_particle_is_refused_before_lammps(fake_lmp, tmp_path):
    lst = every_row_csv(tmp_path / "all.csv", 16)
    r = run_tool("run", "--test", "ucs", "--nx", "16", "--fissure-list", lst, "--lmp", fake_lmp,
                 "--out", tmp_path / "c")
    assert r.returncode == 2 and "no intact particle is left" in r.stderr
    assert "not LAMMPS" not in r.stderr


def test_mostly_fissure_particles_warns(tmp_path):
    lst = every_row_csv(tmp_path / "all.csv", 16)
    lst.write_text("".join(lst.read_text().splitlines(True)[:9]))
    r = run_tool("fissures", "--nx", "16", "--fissure-list", lst, "-o", tmp_path / "x.data")
    assert r.returncode == 0, r.stderr
    assert "warning: 144 of 256 particles (56 %) are fissure particles" in r.stderr


@pytest.mark.parametrize("field", ["1_0", "0.3_0", "\u0661\u0660"])     # float() reads 10, 0.30, 10
def test_fissure_list_number_with_underscore_is_refused(tmp_path, field):
    lst = tmp_path / "f.csv"
    lst.write_text("0.3,0.3,0.1,0\n0.2,%s,0.1,0\n" % field, encoding="utf-8")
    r = run_tool("fissures", "--nx", "20", "--fissure-list", lst, "-o", tmp_path / "x.data")
    assert r.returncode == 2
    assert "line 2: yc = %r is not a number (plain decimal numbers only" % field in r.stderr


def test_fissure_file_number_with_underscore_is_a_problem():
    from sphfraclib import fissurefile
    kind, rows, problems = fissurefile.parse(["0 0 1 1", "0 0 1_0 1", "1e-3 .5 +2 -3.0"], dim=2)
    assert rows == [[0, 0, 1, 1], [1e-3, 0.5, 2, -3]]
    assert len(problems) == 1 and problems[0].startswith("FILE:2: expected 4 finite numbers")


@pytest.mark.parametrize("sub", ["fissures", "specimen"])
def test_duplicated_fissure_rows_warn_with_their_lines(tmp_path, sub):
    lst = tmp_path / "f.csv"
    lst.write_text("xc,yc,length,angle_deg\n0.3,0.3,0.1,30\n0.2,0.2,0.1,0\n0.3,0.3,0.1,210\n"
                   "0.2,0.2,0.1,0\n0.2,0.2,0.1,1\n")
    args = ["--nx", "20", "--fissure-list", lst, "-o", tmp_path / "x.data"]
    r = run_tool(sub, *(["--test", "ucs"] if sub == "specimen" else []), *args)
    assert r.returncode == 0, r.stderr
    assert "2 row(s) repeat an earlier fissure (line 4 = line 2, line 5 = line 3)" in r.stderr


def test_rock_settings_resolve_the_geometry_defaults(fake_lmp):
    import argparse
    from sphfraclib import rocktests

    def args(**kw):
        a = argparse.Namespace(lmp=fake_lmp, var=[], np=1, scheme=None, seed=1, nx=None,
                               generator=None, fissure_list=None, rho=2600.0)
        for k in cs.ROCK_GEOMETRY[:-1]:
            setattr(a, k, None)
        a.__dict__.update(kw)
        return a
    a = cs.rock_settings("scb", args())
    assert a["geometry"]["span"] == pytest.approx(0.04) and a["nx"] == rocktests.DEFAULTS["scb"]["nx"]
    assert cs.differences(a, cs.rock_settings("scb", args(radius=0.05, span=0.04))) == []
    assert cs.differences(a, cs.rock_settings("scb", args(roller=0.01))) == \
        ["specimen geometry roller: 0.005 -> 0.01"]
