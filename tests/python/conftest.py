"""Shared fixtures for the Python tool tests (run: /usr/bin/python3 -m pytest tests/python -q)."""

import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(REPO, "tools")
TOOL = os.path.join(TOOLS, "sphfrac")
GOLDEN = os.path.join(HERE, "golden")
# the build tree (ctest sets SPHFRAC_BUILD_DIR): LAMMPS' Python module is staged in BUILD/python
BUILD = os.environ.get("SPHFRAC_BUILD_DIR", os.path.join(REPO, "build"))
PYTHON_MODULE_DIR = os.path.join(BUILD, "python")

for p in (TOOLS, HERE):
    if p not in sys.path:
        sys.path.insert(0, p)


def run_tool(*args, cwd=None):
    """Run tools/sphfrac with this interpreter; returns CompletedProcess (text).

    The environment is passed explicitly as os.environ, Python's copy made at start-up: a test
    that opened LAMMPS through the library (LAMMPS' Python module, lammps_module()) has
    initialised MPI in this process as a singleton, which adds Open MPI variables to the C-level environment; inherited by the tool,
    they make its 'mpirun' exit with code 1 and no message."""
    return subprocess.run([sys.executable, TOOL] + [str(a) for a in args], cwd=cwd,
                          env=dict(os.environ),
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=300)


def lammps_module():
    """LAMMPS' own Python module ('lammps' from python/lammps of the LAMMPS source) as staged by
    the build in BUILD/python, bound to the build's libraries: lammps() is the plain LAMMPS
    library, lammps(name="sphfrac") the one with the package built in. Skips the calling test
    when the build has no module (fails when CI is set)."""
    if not os.path.isfile(os.path.join(PYTHON_MODULE_DIR, "lammps", "core.py")):
        msg = ("LAMMPS Python module %s/lammps not found (build the project; SPHFRAC_BUILD_DIR names "
               "the build tree)" % PYTHON_MODULE_DIR)
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    if PYTHON_MODULE_DIR not in sys.path:
        sys.path.insert(0, PYTHON_MODULE_DIR)
    import lammps
    assert os.path.samefile(os.path.dirname(lammps.__file__), os.path.join(PYTHON_MODULE_DIR, "lammps")), \
        "imported %s, not the module of the build in %s" % (lammps.__file__, PYTHON_MODULE_DIR)
    return lammps


LMP = os.path.join(REPO, "build", "lmp")
HAVE_LMP = os.path.isfile(LMP) and os.access(LMP, os.X_OK)


def need_lmp():
    """Skip a test that runs LAMMPS where build/lmp is missing; under CI that is a failure."""
    if not HAVE_LMP:
        if os.environ.get("CI"):
            pytest.fail("build/lmp is missing but CI is set")
        pytest.skip("build/lmp is missing")


@pytest.fixture
def sphfrac():
    return run_tool


def read_header(path):
    """key=value pairs of the '#' parameter lines of a data or segment file."""
    values = {}
    with open(path) as fh:
        for line in fh:
            if line.startswith("#"):
                for tok in line[1:].split():
                    if "=" in tok:
                        k, v = tok.split("=", 1)
                        values[k] = v
            elif values and not line.strip():
                break
    return values


def read_data(path):
    """Parse the data file written by the tool: (header, atoms, kappa) with
    atoms = {id: (type, x, y, z)} and kappa = {id: k}."""
    header = read_header(path)
    atoms, kappa = {}, {}
    section = None
    with open(path) as fh:
        lines = fh.read().splitlines()
    for line in lines[1:]:
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if s.startswith("Atoms"):
            section = "atoms"
            continue
        if s in ("Kappa", "Masses"):
            section = s.lower()
            continue
        f = s.split()
        if section == "atoms":
            atoms[int(f[0])] = (int(f[1]), float(f[2]), float(f[3]), float(f[4]))
        elif section == "kappa":
            kappa[int(f[0])] = int(f[1])
    return header, atoms, kappa


def read_segments(path):
    segs = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#") or not line.strip():
                continue
            segs.append(tuple(float(v) for v in line.split()))
    return segs
