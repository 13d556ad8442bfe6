"""LAMMPS' own Python module bound to the project's build (doc/python.rst): the library with the
package built in (lammps(name="sphfrac")), the plain library with 'plugin load', and the example
examples/python/tension_from_python.py against the same deck run by build/lmp."""

import json
import os
import subprocess
import sys

import pytest

from conftest import BUILD, PYTHON_MODULE_DIR, REPO, lammps_module

STYLES = (("pair", "sphfrac"), ("fix", "sphfrac/pull"), ("fix", "sphfrac/print"),
          ("fix", "sphfrac/platen"), ("compute", "sphfrac/status"))
QUIET = ("-log", "none", "-screen", "none", "-nocite")   # a new list for each instance: lammps()
                                                        # inserts its argv[0] into the one it gets
EXAMPLE = os.path.join(REPO, "examples", "python", "tension_from_python.py")
DECK = os.path.join(REPO, "examples", "tension", "in.tension")


def lmp_exe():
    return os.environ.get("SPHFRAC_LMP", os.path.join(BUILD, "lmp"))


def run_python(code_or_args, cwd=None):
    """a fresh interpreter (no LAMMPS library loaded yet) with the build's module on its path;
    the environment is Python's start-up copy (see conftest.run_tool)"""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([PYTHON_MODULE_DIR] + [p for p in [env.get("PYTHONPATH")] if p])
    args = ["-c", code_or_args] if isinstance(code_or_args, str) else list(code_or_args)
    return subprocess.run([sys.executable] + args, cwd=cwd, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True, timeout=300)


def test_builtin_library_has_the_package():
    lammps = lammps_module()
    lib = os.path.join(PYTHON_MODULE_DIR, "lammps", "liblammps_sphfrac.so")
    with lammps.lammps(name="sphfrac", cmdargs=list(QUIET)) as a, lammps.lammps(name="sphfrac", cmdargs=list(QUIET)) as b:
        assert a.lmp.value and b.lmp.value    # 29Sep2021's module does not raise when the open fails
        assert os.path.samefile(a.lib._name, lib)
        # two instances at once: the styles are in the tables of each (not in the process-wide
        # plugin list, which the second instance would find taken)
        for lmp in (a, b):
            for style, name in STYLES:
                assert lmp.has_style(style, name), (style, name)
            assert "sphfrac" in lmp.available_styles("pair")
        plain = lammps.lammps(cmdargs=list(QUIET))
        assert plain.lmp.value
        assert a.version() == plain.version() > 20000000
        plain.close()


def test_plain_library_and_plugin_load(tmp_path):
    lammps_module()
    plugin = os.path.join(BUILD, "sphfracplugin.so")
    smoke = os.path.join(REPO, "tests", "decks", "in.smoke_plugin")
    log = tmp_path / "log.smoke"
    # in a fresh process: there the plain library is the first LAMMPS library loaded
    code = """
import os
from lammps import lammps
lmp = lammps(cmdargs=["-log", %r, "-screen", "none", "-nocite", "-var", "plugin", %r])
assert os.path.realpath(lmp.lib._name) == os.path.realpath(%r), lmp.lib._name
print("before", lmp.has_style("pair", "sphfrac"))
lmp.file(%r)
print("after", all(lmp.has_style(s, n) for s, n in %r))
print("natoms", lmp.get_natoms())
lmp.close()
""" % (str(log), plugin, os.path.join(PYTHON_MODULE_DIR, "lammps", "liblammps.so"), smoke, STYLES)
    r = run_python(code)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.split() == ["before", "False", "after", "True", "natoms", "121"], r.stdout
    text = log.read_text()
    assert "Loading plugin: USER-SPHFRAC pair style sphfrac" in text
    assert "SMOKE OK: pair sphfrac fix sphfrac/pull compute sphfrac/status" in text


def cli_run(tmp_path, data):
    d = tmp_path / "cli"
    d.mkdir()
    r = subprocess.run([lmp_exe(), "-log", "none", "-nocite", "-in", DECK, "-var", "data", data,
                        "-var", "dumpevery", "0", "-var", "thermoevery", "500"], cwd=str(d), env=dict(os.environ),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr
    done = [line for line in r.stdout.splitlines() if line.startswith("SPHFRAC DONE")]
    assert len(done) == 1, r.stdout[-2000:]
    return d, dict(tok.split("=", 1) for tok in done[0].split()[2:])


@pytest.mark.parametrize("variant", ["builtin", "plugin"])
def test_example_matches_cli(tmp_path, variant):
    lammps_module()
    out = tmp_path / "py"
    args = [EXAMPLE, "--scheme", "A2", "--seed", "1", "--nx", "40", "--out", str(out)]
    args += ["--plugin", os.path.join(BUILD, "sphfracplugin.so")] if variant == "plugin" else []
    args += ["--no-png"] if variant == "plugin" else []
    r = run_python(args)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.load(open(out / "summary.json"))
    assert s["library"] == ("liblammps.so" if variant == "plugin" else "liblammps_sphfrac.so")
    assert (out / "crack_pattern.png").is_file() == (variant == "builtin")

    # the same deck and specimen through the command line
    cli, done = cli_run(tmp_path, str(out / "specimen.data"))
    # same run, step for step: the stress-strain files are identical
    assert (cli / "stress_strain.csv").read_bytes() == (out / "stress_strain.csv").read_bytes()
    assert "%.6e" % s["peak_stress_Pa"] == done["peak_stress"]
    assert "%.6e" % s["final_strain"] == done["final_strain"]
    assert s["n_tensile"] == int(done["tensile"]) and s["n_shear"] == int(done["shear"])
    assert s["n_failed"] == s["n_tensile"] + s["n_shear"] > 0
    # the numpy arrays agree with the compute's counts and the specimen
    c = s["compute_status"]
    assert (c["tensile"], c["shear"], c["fissure"]) == (s["n_tensile"], s["n_shear"], s["n_fissure"])
    assert c["intact"] + c["fissure"] + c["failed"] == s["natoms"] == 1600
    last = (cli / "stress_strain.csv").read_text().splitlines()[-1].split(",")
    assert int(last[0]) == s["final_step"] and int(last[6]) == s["n_failed"]
    assert 0 < s["first_failure_s"] <= s["last_failure_s"]
    assert "peak stress (deck, mean of grips): %.6e Pa" % s["peak_stress_Pa"] in r.stdout
    assert s["peak_stress_top_grip_Pa"] > 0
