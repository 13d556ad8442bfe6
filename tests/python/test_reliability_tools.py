"""Reliability of the tools: bad specimens are caught before LAMMPS, typos are
errors, runs that carried no load are failures, SIGTERM stops LAMMPS, the fissure generator
refuses impossible sizes and bounds its placement."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO, TOOL, run_tool, LMP, HAVE_LMP, need_lmp
from sphfraclib import analysis as an
from sphfraclib import check as checkmod
from sphfraclib import fissures as fis
from sphfraclib import run as runmod
from sphfraclib import sweep as sweepmod



@pytest.fixture(scope="module")
def specimen(tmp_path_factory):
    d = tmp_path_factory.mktemp("spec")
    path = d / "spec.data"
    r = run_tool("fissures", "--preset", "A2", "--nx", "24", "-o", path)
    assert r.returncode == 0, r.stderr
    return path


def variant(src, dst, edit):
    lines = open(src).read().split("\n")
    open(dst, "w").write("\n".join(edit(lines)))
    return dst


def kappa_start(lines):
    return lines.index("Kappa") + 2


# ---------------------------------------------------------------- 6. sphfrac check

def test_check_accepts_generated_specimen(specimen):
    r = run_tool("check", specimen)
    assert r.returncode == 0, r.stderr
    assert "is fine: 576 atoms" in r.stdout and "fissure segments" in r.stdout


@pytest.mark.parametrize("name,edit,expect", [
    ("cut_in_kappa", lambda L: L[:kappa_start(L) + 100], "Kappa section has 100 lines but the header says 576"),
    ("kappa_line_missing", lambda L: L[:kappa_start(L) + 16] + L[kappa_start(L) + 17:],
     "Kappa: no line for 1 atom(s), e.g. id 17"),
    ("no_kappa", lambda L: L[:L.index("Kappa")], "no Kappa section"),
    ("kappa_two", lambda L: L[:kappa_start(L)] + ["1 2"] + L[kappa_start(L) + 1:],
     "Kappa of atom 1 is 2: allowed 0 (fissure) or 1 (intact)"),
    ("duplicate_id", lambda L: L[:L.index("Atoms # atomic") + 3] + [L[L.index("Atoms # atomic") + 2]]
     + L[L.index("Atoms # atomic") + 4:], "atom id 1 appears twice"),
    ("nan_coordinate", lambda L: [l.replace(" 0.0125 0.0125 ", " nan 0.0125 ", 1) if l.startswith("1 1 ") else l
                                  for l in L], "x = nan is not a finite number"),
    ("mass_vs_rho", lambda L: L[:L.index("Masses") + 2] + ["1 0.5"] + L[L.index("Masses") + 3:],
     "mass of type 1 is 0.5 but the header's rho="),
    ("outside_box", lambda L: [l.replace(" 0.0125 0.0125 ", " 0.0125 7.0 ", 1) if l.startswith("1 1 ") else l
                               for l in L], "outside the box"),
])
def test_check_reports_problem(specimen, tmp_path, name, edit, expect):
    bad = variant(specimen, tmp_path / (name + ".data"), edit)
    r = run_tool("check", bad)
    assert r.returncode == 1
    assert expect in r.stderr, r.stderr


def test_check_reports_nonfinite_fissure(specimen, tmp_path):
    bad = tmp_path / "f.data"
    bad.write_text(open(specimen).read())
    (tmp_path / "f.data.fissures").write_text("0 0 nan 1\n")
    r = run_tool("check", bad)
    assert r.returncode == 1 and "expected 4 finite numbers" in r.stderr


def test_run_checks_the_specimen_before_lammps(specimen, tmp_path):
    need_lmp()
    bad = variant(specimen, tmp_path / "cut.data", lambda L: L[:kappa_start(L) + 575])
    r = run_tool("run", "--data", bad, "--out", tmp_path / "case", "-q")
    assert r.returncode == 1
    assert "specimen data file has" in r.stderr and "Kappa section has 575 lines" in r.stderr
    assert not (tmp_path / "case" / "log.lammps").exists(), "LAMMPS must not start"


# ---------------------------------------------------------------- 3. typos

@pytest.mark.parametrize("cmd", [["run", "--scheme", "A2"], ["sweep", "--schemes", "A2", "--seeds", "1"]])
def test_unknown_var_is_an_error(tmp_path, cmd):
    r = run_tool(*cmd, "--nx", "24", "--out", tmp_path / "o", "--var", "sigtt", "2e6")
    assert r.returncode == 2
    assert "--var sigtt: not a setting of" in r.stderr and "sigt" in r.stderr


def test_var_names_come_from_the_deck(tmp_path):
    deck = tmp_path / "in.deck"
    deck.write_text("variable foo index 1\nvariable bar index none  # comment\n")
    runmod.check_var_names([("foo", "2"), ("bar", "x")], str(deck))
    with pytest.raises(runmod.UsageError, match="--var baz"):
        runmod.check_var_names([("baz", "1")], str(deck))


def test_data_without_fissure_file_warns(specimen, tmp_path):
    need_lmp()
    lonely = tmp_path / "lonely.data"
    lonely.write_text(open(specimen).read())
    out = tmp_path / "case"
    r = run_tool("run", "--data", lonely, "--out", out, "-q")
    assert r.returncode == 0, r.stderr
    assert "WARNING: no fissure segment file" in r.stderr and "WARNING" in r.stdout
    s = json.load(open(out / "summary.json"))
    assert s["fissure_file"] is None and s["warnings"] and "no pair cuts" in s["warnings"][0]


# ---------------------------------------------------------------- 2. no load = failed

def test_no_load_reason():
    assert runmod.no_load_reason({"peak_stress_Pa": 3e5, "E_Pa": 1.4e10}) is None
    assert "peak stress" in runmod.no_load_reason({"peak_stress_Pa": 0.0, "E_Pa": float("nan")})
    assert "Young's modulus" in runmod.no_load_reason({"peak_stress_Pa": 1.0, "E_Pa": float("nan")})
    assert runmod.no_load_reason({"peak_stress_Pa": None, "E_Pa": None})


def test_sweep_reruns_failed_and_interrupted_cases(tmp_path):
    for name, status in (("ok", "ok"), ("failed", "failed"), ("interrupted", "interrupted")):
        d = tmp_path / name
        d.mkdir()
        runmod.write_json(str(d / "summary.json"), {"status": status})
    assert sweepmod.case_status(str(tmp_path / "ok")) == "ok"
    assert sweepmod.case_status(str(tmp_path / "none")) is None
    assert [os.path.basename(c) for c in sweepmod.find_cases(str(tmp_path))] == ["ok"]


# ---------------------------------------------------------------- 4. signals

def _wait_for(pred, timeout):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if pred():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.parametrize("sub", ["run", "sweep"])
def test_sigterm_stops_lammps_and_marks_the_case(tmp_path, sub):
    need_lmp()
    out = tmp_path / "o"
    args = (["run", "--scheme", "A2", "--out", str(out)] if sub == "run"
            else ["sweep", "--schemes", "A2", "--seeds", "1", "--out", str(out), "--no-figures"])
    p = subprocess.Popen([sys.executable, TOOL] + args + ["--nx", "60"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, universal_newlines=True)
    case = out if sub == "run" else out / "A2_s1_nx60"
    csv = case / "stress_strain.csv"
    assert _wait_for(lambda: csv.exists() and csv.stat().st_size > 2000, 120), "LAMMPS did not start"
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 143, err
    assert "interrupted (SIGTERM)" in err
    s = json.load(open(case / "summary.json"))
    assert s["status"] == "interrupted"
    size = csv.stat().st_size
    time.sleep(1.5)
    assert csv.stat().st_size == size, "LAMMPS still writes into the case directory"


def test_fissures_removes_temporaries_on_sigterm(tmp_path):
    old = fis._exit_on_signals()
    try:
        def writer(path):
            with open(path, "w") as fh:
                fh.write("partial")
            os.kill(os.getpid(), signal.SIGTERM)
        with pytest.raises(fis._Signalled):
            fis.write_atomically([(str(tmp_path / "a.data"), fis._text_writer("x")),
                                  (str(tmp_path / "b.data"), writer)])
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)
    assert os.listdir(tmp_path) == [], "temporary files left behind"


# ---------------------------------------------------------------- 7. sizes and placement

@pytest.mark.parametrize("args,expect", [(["--nx", "100000"], "1e+10 particles (data file about 600 GB"),
                                         (["--dx", "1e-9"], "particles (data file about"),
                                         (["--nx", "3000", "--max-atoms", "1000000"], "more than --max-atoms 1000000")])
def test_fissures_refuses_huge_lattices(tmp_path, args, expect):
    r = run_tool("fissures", *args, "-o", tmp_path / "x.data")
    assert r.returncode == 2
    assert expect in r.stderr and "Traceback" not in r.stderr
    assert os.listdir(tmp_path) == []


def test_fissures_placement_has_a_total_bound(tmp_path):
    r = run_tool("fissures", "--number", "2000", "--min-dist", "0.01", "--nx", "24",
                 "--max-total-tries", "5000", "-o", tmp_path / "x.data")
    assert r.returncode == 1
    assert "gave up after 5000 placement attempts in total" in r.stderr
    assert os.listdir(tmp_path) == []


def test_placement_progress_output():
    import io
    buf = io.StringIO()
    b = fis.PlacementBudget(10, 100, stream=buf, every_s=0.0)
    for k in range(3):
        b.attempt(k, k)
    assert "placing fissure 3 of 10: 3 attempts so far" in buf.getvalue()
    with pytest.raises(fis.GenerationError, match="gave up after 100"):
        for _ in range(200):
            b.attempt(3, 3)
