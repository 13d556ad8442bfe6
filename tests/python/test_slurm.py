"""`sphfrac sweep --scheduler slurm` against a real Slurm (issue 25), and `sweep --status`.

The Slurm tests start a single-node Slurm of Debian's packages (munged, slurmctld, slurmd;
tests/python/slurm_cluster.py) in a temporary directory, with its own munge key and ports on
127.0.0.1, and stop its daemons by PID at the end, also when a test fails.  They

* run 4 tension cases (nx 30) as a job array of 1-rank tasks and 2 of them as 2-rank tasks,
  and check that every number (summary.json, stress_strain.csv) equals a local sweep's;
* cancel the running task of a second sweep with scancel, check that it is marked cancelled,
  and that running the sweep command again submits that case alone and completes it.

They need root (slurmd starts jobs as their user), the packages of scripts/install-deps.sh
(slurmctld slurmd slurm-client munge) and build/lmp: without the packages or build/lmp they
are skipped, unless CI is set, when they fail; a Slurm that does not start fails the test with
the daemons' logs.  The other tests here (dry run, options, --status) need none of that.
"""

import json
import os
import shutil
import subprocess
import sys
import time

import pytest

from conftest import REPO, TOOL
import slurm_cluster

LMP = os.environ.get("SPHFRAC_LMP") or os.path.join(REPO, "build", "lmp")
NX = "30"


def tool(*args, env=None, cwd=None, timeout=600):
    t0 = time.time()
    p = subprocess.run([sys.executable, TOOL] + [str(a) for a in args], cwd=cwd,
                       env=env if env is not None else dict(os.environ),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=timeout)
    p.wall = time.time() - t0
    return p


def show(title, p):
    """The tool's output in the test log (pytest -s, or the report of a failure)."""
    print("---- %s (exit %d, %.1f s)" % (title, p.returncode, getattr(p, "wall", 0.0)))
    for line in (p.stdout + p.stderr).splitlines():
        print("   ", line)


def _unavailable(why):
    if os.environ.get("CI"):
        pytest.fail(why + " (CI is set: this is a failure)")
    pytest.skip(why + " (set CI=1 to make this a failure)")


@pytest.fixture(scope="module")
def cluster():
    if os.geteuid() != 0:
        pytest.skip("the single-node Slurm of this test needs root (slurmd starts each job as "
                    "its user); run the test as root, as .ci/run does")
    missing = slurm_cluster.missing_programs()
    if missing:
        _unavailable("Slurm programs not installed: %s; run scripts/install-deps.sh (it installs "
                     "slurmctld slurmd slurm-client munge)" % " ".join(missing))
    if not (os.path.isfile(LMP) and os.access(LMP, os.X_OK)):
        _unavailable("build/lmp is missing (build with 'cmake -S . -B build && cmake --build build')")
    if shutil.which("mpirun") is None:
        _unavailable("mpirun is missing (scripts/install-deps.sh installs openmpi-bin)")
    c = slurm_cluster.LocalSlurm(cpus=2)
    t0 = time.time()
    try:
        c.start()
    except slurm_cluster.SlurmUnavailable as e:
        c.cleanup()
        pytest.fail("the single-node Slurm (Debian's packages, configuration in a temporary "
                    "directory) did not start: %s" % e)
    print("\nslurm: munged, slurmctld, slurmd up in %.1f s (pids %s; %s)"
          % (time.time() - t0, ", ".join("%s %d" % (n, p.pid) for n, p in c.procs.items()), c.conf))
    try:
        yield c
    finally:
        c.stop()
        alive = [n for n, p in c.procs.items() if p.poll() is None]
        print("slurm: daemons stopped by pid%s" % (" (still alive: %s)" % alive if alive else ""))
        c.cleanup()


def slurm_env(c):
    """The test's environment for the tool and the Slurm clients: this cluster's SLURM_CONF,
    no variables of an enclosing Slurm job."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}
    env["SLURM_CONF"] = c.conf
    env["SPHFRAC_LMP"] = LMP
    return env


def read_summary(d):
    with open(os.path.join(d, "summary.json")) as fh:
        return json.load(fh)


NUMBERS = ("E_Pa", "peak_stress_Pa", "strain_at_peak", "time_at_peak_s", "final_strain",
           "n_tensile", "n_shear", "n_failed", "n_fissure_particles", "nsamples", "E_gauge_Pa")


def assert_same_results(case_a, case_b):
    sa, sb = read_summary(case_a), read_summary(case_b)
    assert sa["status"] == sb["status"] == "ok"
    for k in NUMBERS:
        assert sa.get(k) == sb.get(k), "%s: %s %r != %r (%s)" % (os.path.basename(case_a), k,
                                                                  sa.get(k), sb.get(k), case_b)
    for f in ("stress_strain.csv", "specimen"):
        with open(os.path.join(case_a, f), "rb") as fa, open(os.path.join(case_b, f), "rb") as fb:
            assert fa.read() == fb.read(), "%s differs: %s vs %s" % (f, case_a, case_b)


def wait_status(root, env, timeout=300):
    """Poll 'sphfrac sweep --status root' until no case is queued (exit code not 3)."""
    t0 = time.time()
    while True:
        p = tool("sweep", "--status", root, env=env)
        if p.returncode != 3:
            return p
        assert time.time() - t0 < timeout, "still queued after %d s:\n%s" % (timeout, p.stdout)
        time.sleep(1.0)


# ---------------------------------------------------------------- against a real Slurm

def test_slurm_sweep_equals_local(cluster, tmp_path):
    env = slurm_env(cluster)
    t_all = time.time()
    cases = ["--schemes", "A1,B2", "--seeds", "1,2", "--nx", NX, "--no-figures"]
    local = str(tmp_path / "local")
    p = tool("sweep", *cases, "--jobs", "2", "--out", local, env=env)
    show("local sweep (reference), 4 cases, 1 rank", p)
    assert p.returncode == 0
    # ranks change the last bits of the gauge strain (a sum over each rank's atoms): the
    # 2-rank cases are compared with a local 2-rank run
    local2 = str(tmp_path / "local_np2")
    p = tool("sweep", "--schemes", "A1,B2", "--seeds", "1", "--nx", NX, "--no-figures", "--np", "2",
             "--out", local2, env=env)
    show("local sweep (reference), 2 cases, 2 ranks", p)
    assert p.returncode == 0

    # 4 cases as one job array of 1-rank tasks, followed by --follow
    s1 = str(tmp_path / "slurm_np1")
    p = tool("sweep", *cases, "--scheduler", "slurm", "--ranks-per-case", "1", "--partition",
             cluster.partition, "--time", "10:00", "--follow", "--out", s1, env=env)
    show("slurm sweep, 4 cases x 1 rank, --follow", p)
    assert p.returncode == 0, p.stderr
    assert "submitted Slurm job" in p.stderr and "array 0-3" in p.stderr
    with open(os.path.join(s1, "slurm", "001", "sweep.sbatch")) as fh:
        script = fh.read()
    assert "#SBATCH --array=0-3" in script and "#SBATCH --ntasks=1" in script
    assert "#SBATCH --partition=%s" % cluster.partition in script

    # 2 cases as 2-rank tasks: submitted, followed with --status, collected with analyze
    s2 = str(tmp_path / "slurm_np2")
    p = tool("sweep", "--schemes", "A1,B2", "--seeds", "1", "--nx", NX, "--no-figures",
             "--scheduler", "slurm", "--ranks-per-case", "2", "--out", s2, env=env)
    show("slurm sweep, 2 cases x 2 ranks (submit)", p)
    assert p.returncode == 0 and "array 0-1" in p.stderr
    p = wait_status(s2, env)
    show("sweep --status after the 2-rank array", p)
    assert p.returncode == 0 and "2 cases: 2 ok" in p.stdout
    p = tool("analyze", s2, "--no-figures", env=env)
    show("analyze of the 2-rank sweep", p)
    assert p.returncode == 0

    for name in sorted(os.listdir(local)):
        if not os.path.isfile(os.path.join(local, name, "summary.json")):
            continue
        assert_same_results(os.path.join(local, name), os.path.join(s1, name))
        if name.endswith("_s1_nx" + NX):
            assert_same_results(os.path.join(local2, name), os.path.join(s2, name))
            assert read_summary(os.path.join(s2, name))["np"] == 2
    # the tables analyze writes are those of the local sweep (wall times aside)
    for s, ref in ((s1, local), (s2, local2)):
        with open(os.path.join(ref, "summary.csv")) as fa, open(os.path.join(s, "summary.csv")) as fb:
            rows_a = [r.split(",")[:13] for r in fa.read().splitlines()]
            rows_b = [r.split(",")[:13] for r in fb.read().splitlines()]
        assert all(r in rows_a for r in rows_b) and len(rows_b) >= 3
    print("slurm: the 4 cases on 1 rank and 2 cases on 2 ranks under Slurm equal "
          "local sweeps on as many ranks (summary.json numbers, stress_strain.csv and specimen byte for "
          "byte); %.1f s"
          % (time.time() - t_all))


def test_slurm_rock_test_sweep_equals_local(cluster, tmp_path):
    """A rock-test sweep (brazilian, nx 12) as a job array gives the local sweep's results and
    table; --status and analyze --test read it."""
    env = slurm_env(cluster)
    base = ["--test", "brazilian", "--nx", "12"]
    local = str(tmp_path / "local")
    p = tool("sweep", *base, "--out", local, env=env)
    show("local brazilian sweep (reference)", p)
    assert p.returncode == 0
    s1 = str(tmp_path / "slurm")
    p = tool("sweep", *base, "--scheduler", "slurm", "--follow", "--out", s1, env=env)
    show("slurm brazilian sweep, --follow", p)
    assert p.returncode == 0, p.stderr
    assert "array 0-0 (brazilian_nx12)" in p.stderr
    a, b = (read_summary(os.path.join(d, "brazilian_nx12")) for d in (local, s1))
    assert a["status"] == b["status"] == "ok" and b["test"] == "brazilian"
    for k in ("tensile_strength_Pa", "peak_load_N_per_m", "n_tensile", "n_shear"):
        assert a[k] == b[k], k
    with open(os.path.join(local, "summary_brazilian.csv")) as fa, \
            open(os.path.join(s1, "summary_brazilian.csv")) as fb:
        assert [r.split(",")[:7] for r in fa] == [r.split(",")[:7] for r in fb]
    p = tool("sweep", "--status", s1, env=env)
    assert p.returncode == 0 and "1 cases: 1 ok" in p.stdout, p.stdout


def test_slurm_cancel_and_resubmit(cluster, tmp_path):
    env = slurm_env(cluster)
    t_all = time.time()
    root = str(tmp_path / "cancel")
    # a slower grip (v 0.001 m/s) so that the first case is surely running when cancelled;
    # --jobs 1: one array task at a time, the second waits in the queue
    cmd = ["sweep", "--schemes", "A1", "--seeds", "1,2", "--nx", NX, "--var", "v", "0.001",
           "--no-figures", "--scheduler", "slurm", "--jobs", "1", "--out", root]
    p = tool(*cmd, env=env)
    show("slurm sweep to cancel, 2 cases (array %1)", p)
    assert p.returncode == 0 and "array 0-1" in p.stderr
    with open(os.path.join(root, "slurm", "001", "job.json")) as fh:
        job = json.load(fh)["job_id"]
    screen = os.path.join(root, "A1_s1_nx" + NX, "lammps.screen")
    t0 = time.time()
    while True:          # until LAMMPS of task 0 is stepping
        try:
            with open(screen) as fh:
                if "Step" in fh.read():
                    break
        except OSError:
            pass
        assert time.time() - t0 < 180, "task %s_0 did not start LAMMPS in 180 s" % job
        time.sleep(0.2)
    q = cluster.run("squeue", "-h", "-r", "-j", job, "-o", "%i %T").stdout.split("\n")
    print("squeue before scancel:", "; ".join(x for x in q if x))
    cluster.run("scancel", "%s_0" % job)
    print("scancel %s_0 (%.1f s after the submission)" % (job, time.time() - t0))
    t0 = time.time()
    while True:          # until task 0 has left the queue
        out = cluster.run("squeue", "-h", "-r", "-j", job, "-o", "%K", check=False).stdout.split()
        if "0" not in out:
            break
        assert time.time() - t0 < 60, "task %s_0 still in the queue 60 s after scancel" % job
        time.sleep(0.3)
    summ = read_summary(os.path.join(root, "A1_s1_nx" + NX))
    assert summ["status"] == "cancelled" and summ["scheduler"]["job"] == "%s_0" % job
    with open(os.path.join(root, "slurm", "001", "task-0.out")) as fh:
        out0 = fh.read()
    print("task-0.out:", out0.replace("\n", "\n    "))
    assert "CANCELLED" in out0
    p = tool("sweep", "--status", root, env=env)
    show("sweep --status after scancel", p)
    assert "A1_s1_nx%s  cancelled" % NX in p.stdout

    # the same command again: the cancelled case alone (the other is queued, running or done)
    p = tool(*(cmd + ["--follow"]), env=env)
    show("the same sweep command again (resubmission), --follow", p)
    assert p.returncode == 0, p.stderr
    assert ("1 done already, 0 still queued, 1 to submit" in p.stderr or
            "0 done already, 1 still queued, 1 to submit" in p.stderr)
    assert "array 0-0 (A1_s1_nx%s)" % NX in p.stderr
    p = tool("sweep", "--status", root, env=env)
    show("sweep --status at the end", p)
    assert p.returncode == 0 and "2 cases: 2 ok" in p.stdout
    assert read_summary(os.path.join(root, "A1_s1_nx" + NX))["status"] == "ok"
    with open(os.path.join(root, "sweep.json")) as fh:
        subs = json.load(fh)["scheduler"]["submissions"]
    assert [s["cases"] for s in subs] == [2, 1]
    print("slurm: cancelled task marked, resubmission completed it; %.1f s" % (time.time() - t_all))


# ---------------------------------------------------------------- without Slurm

def test_dry_run_prints_the_script(tmp_path):
    out = str(tmp_path / "dry")
    p = tool("sweep", "--schemes", "intact,A1", "--seeds", "1,2", "--nx", "24", "--lmp", "/bin/true",
             "--scheduler", "slurm", "--ranks-per-case", "1", "--partition", "long", "--time", "2:00:00",
             "--sbatch-arg=--account=rock", "--jobs", "2", "--dry-run", "--out", out)
    assert p.returncode == 0, p.stderr
    s = p.stdout
    for line in ("#SBATCH --array=0-2%2", "#SBATCH --ntasks=1", "#SBATCH --partition=long",
                 "#SBATCH --time=2:00:00", "#SBATCH --account=rock",
                 "#SBATCH --output=%s" % os.path.join(os.path.abspath(out), "slurm", "001", "task-%a.out"),
                 "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}"):
        assert line in s, line
    assert "-m sphfraclib sweep --run-task" in s and "intact_s1_nx24" in s and "A1_s2_nx24" in s
    assert not os.path.exists(os.path.join(out, "slurm")) and not os.path.exists(os.path.join(out, "sweep.json"))


def test_dry_run_of_a_rock_test_sweep(tmp_path):
    """A rock-test sweep goes to Slurm as a tension sweep does: its cases in the script, the
    task configs run by --run-task name the test."""
    out = str(tmp_path / "dry")
    p = tool("sweep", "--test", "ucs", "--schemes", "intact,A1", "--seeds", "1,2", "--nx", "16",
             "--lmp", "/bin/true", "--scheduler", "slurm", "--dry-run", "--out", out)
    assert p.returncode == 0, p.stderr
    assert "#SBATCH --array=0-2" in p.stdout and "-m sphfraclib sweep --run-task" in p.stdout
    for name in ("ucs_intact_nx16", "ucs_A1_s1_nx16", "ucs_A1_s2_nx16"):
        assert name in p.stdout, name
    assert "3 cases (--test ucs, nx 16), 0 done already, 0 still queued, 3 to submit" in p.stderr


@pytest.mark.parametrize("argv,msg", [
    (["--partition", "p"], "--partition goes with --scheduler slurm"),
    (["--dry-run"], "--dry-run goes with --scheduler slurm"),
    (["--scheduler", "slurm", "--np", "2", "--ranks-per-case", "4"], "--np 2 and --ranks-per-case 4 differ"),
    (["--scheduler", "slurm", "--ranks-per-case", "0"], "--ranks-per-case must be >= 1"),
])
def test_scheduler_option_errors(tmp_path, argv, msg):
    p = tool("sweep", "--schemes", "A1", "--seeds", "1", "--out", str(tmp_path / "x"), *argv)
    assert p.returncode == 2 and msg in p.stderr, p.stderr


def test_status_of_a_local_sweep_dir(tmp_path):
    root = tmp_path / "sw"
    root.mkdir()
    with open(root / "sweep.json", "w") as fh:
        json.dump({"schemes": ["intact", "A1"], "seeds": [1, 2], "nx": 24}, fh)
    for name, status in (("intact_s1_nx24", "ok"), ("A1_s1_nx24", "cancelled")):
        (root / name).mkdir()
        with open(root / name / "summary.json", "w") as fh:
            json.dump({"status": status}, fh)
    p = tool("sweep", "--status", str(root))
    lines = {ln.split()[0]: ln.split()[1] for ln in p.stdout.splitlines() if ln.startswith("  ")}
    assert lines == {"intact_s1_nx24": "ok", "A1_s1_nx24": "cancelled", "A1_s2_nx24": "missing"}
    assert p.returncode == 1 and "3 cases: 1 ok, 1 cancelled, 1 missing" in p.stdout
    with open(root / "A1_s1_nx24" / "summary.json", "w") as fh:
        json.dump({"status": "ok"}, fh)
    (root / "A1_s2_nx24").mkdir()
    with open(root / "A1_s2_nx24" / "summary.json", "w") as fh:
        json.dump({"status": "ok"}, fh)
    p = tool("sweep", "--status", str(root))
    assert p.returncode == 0 and "3 cases: 3 ok" in p.stdout


def test_case_states_from_task_files_and_queue(tmp_path):
    """The states --status derives from a submission's files and squeue (no Slurm needed)."""
    from sphfraclib import slurm
    root = tmp_path / "sw"
    sub = root / "slurm" / "001"
    sub.mkdir(parents=True)
    names = ["A1_s%d_nx24" % i for i in range(1, 7)]
    with open(sub / "tasks.json", "w") as fh:
        json.dump({"cases": [{"out": str(root / n)} for n in names]}, fh)
    with open(sub / "job.json", "w") as fh:
        json.dump({"job_id": "42"}, fh)
    records = {0: {"state": "running"}, 1: None, 4: {"state": "failed", "error": "LAMMPS failed\nmore"},
               5: {"state": "cancelled", "error": "stopped by SIGTERM"}}
    for i, rec in records.items():
        if rec:
            with open(sub / ("task-%d.json" % i), "w") as fh:
                json.dump(rec, fh)
    (root / names[5]).mkdir()
    with open(root / names[5] / "summary.json", "w") as fh:
        json.dump({"status": "cancelled"}, fh)
    queue = {("42", 2): "PENDING", ("42", 3): "RUNNING", ("41", 1): "RUNNING"}
    entries = slurm.case_entries(str(root))
    got = {n: slurm.case_state(entries[n], queue) for n in names}
    assert [got[n][0] for n in names] == ["lost", "missing", "pending", "running", "failed", "cancelled"]
    assert "42_3" in got[names[3]][1] and "LAMMPS failed" in got[names[4]][1]
    assert "more" not in got[names[4]][1] and "SIGTERM" in got[names[5]][1]
    # squeue unreadable: the tasks without a final record are 'unknown', not lost or missing
    got = {n: slurm.case_state(entries[n], "squeue failed: x") for n in names}
    assert [got[n][0] for n in names] == ["unknown"] * 4 + ["failed", "cancelled"]


def test_a_done_case_still_listed_by_squeue_is_not_queued(tmp_path):
    """A case whose task wrote its results but is still listed by squeue while it exits counts as
    done, not also as queued (the resubmission's counts then add up to the cases)."""
    from sphfraclib import slurm
    root = tmp_path / "sw"
    sub = root / "slurm" / "001"
    sub.mkdir(parents=True)
    names = ["A1_s1_nx24", "A1_s2_nx24"]
    with open(sub / "tasks.json", "w") as fh:
        json.dump({"cases": [{"out": str(root / n)} for n in names]}, fh)
    with open(sub / "job.json", "w") as fh:
        json.dump({"job_id": "7"}, fh)
    (root / names[1]).mkdir()
    with open(root / names[1] / "summary.json", "w") as fh:
        json.dump({"status": "ok"}, fh)
    queue = {("7", 0): "PENDING", ("7", 1): "RUNNING"}
    entries = slurm.case_entries(str(root))
    # case 1 is done (summary.json written) but squeue still shows its task: only case 0 is queued
    assert slurm.queued_cases(entries, queue, [names[0]]) == {names[0]: "Slurm job 7_0 (PENDING)"}
    # both not done: both queued
    assert sorted(slurm.queued_cases(entries, queue, names)) == names
