"""3D validation at reduced size (the full study: examples/tension3d/validate3d.py and
examples/tension3d/results/validation.md): the intact cube in tension and a penny-shaped crack."""

import json
import math

from conftest import run_tool
from test_run_tools import need_lmp
from sphfraclib import dfn3d


def _intact16(tmp_path, correct):
    out = tmp_path / ("intact_" + correct)
    extra = ["--var", "correct", correct] if correct != "auto" else []
    r = run_tool("run", "--dim", "3", "--scheme", "intact", "--nx", "16", *extra, "--out", out, "-q")
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    print("[ measured ] 3D intact cube 16^3, correct %s: E nominal %.4g GPa (%+.1f %%), gauge %.4g GPa "
          "(%+.1f %%), peak %.4g MPa (%+.1f %%)"
          % (correct, s["E_GPa"], 100 * (s["E_Pa"] / 17e9 - 1), s["E_gauge_GPa"],
             100 * (s["E_gauge_Pa"] / 17e9 - 1), s["peak_stress_MPa"], 100 * (s["peak_stress_Pa"] / 1e6 - 1)))
    assert abs(s["peak_stress_Pa"] / 1e6 - 1) < 0.10
    assert s["n_shear"] == 0 and s["n_tensile"] > 0
    return s


def test_intact_cube_nx16_correct_yes(tmp_path):
    # correct yes (the 2D default; the 3D default is correct full): nominal E -14.2 %, gauge E
    # -5.6 % at nx 16 (nominal -7.9 %, gauge -4.1 % at nx 30; examples/tension3d/results/validation.md)
    need_lmp()
    s = _intact16(tmp_path, "yes")
    assert -0.17 < s["E_Pa"] / 17e9 - 1 < -0.11
    assert -0.08 < s["E_gauge_Pa"] / 17e9 - 1 < -0.03


def test_intact_cube_nx16_default_is_full_correction_modulus_within_3_percent(tmp_path):
    # the deck's default correct auto is 'full' in 3D: the extensometer modulus is within 3 % of E
    # already at nx 16 (+1.3 % measured); the nominal one (grip strain, includes the grip/end
    # zones) is -7.6 %
    need_lmp()
    s = _intact16(tmp_path, "auto")
    log = (tmp_path / "intact_auto" / "log.lammps").read_text()
    assert "correct full" in log and "correct yes" not in log
    assert abs(s["E_gauge_Pa"] / 17e9 - 1) < 0.03
    assert -0.11 < s["E_Pa"] / 17e9 - 1 < -0.04


def test_penny_crack_peak_scales_as_inverse_square_root_of_radius(tmp_path):
    need_lmp()
    nx, dx = 16, 0.3 / 16
    peaks = []
    for ar in (2, 4):
        d = tmp_path / ("a%d" % ar)
        d.mkdir()
        data = str(d / "penny.data")
        yc = (nx // 2 + 0.5) * dx
        dfn3d.specimen_with_discs(data, [((0.15, yc, 0.15), (0.0, 1.0, 0.0), ar * dx)], nx=nx)
        hdr = open(data + ".fissures").read()
        assert "3D disc fissures" in hdr
        r = run_tool("run", "--data", data, "--out", d / "run", "-q")
        assert r.returncode == 0, r.stderr
        s = json.loads((d / "run" / "summary.json").read_text())
        assert s["dim"] == 3
        peaks.append(s["peak_stress_Pa"])
    m = math.log(peaks[1] / peaks[0]) / math.log(2.0)
    print("[ measured ] penny crack 16^3, a = 2 and 4 dx: peaks %.4g, %.4g MPa, exponent %.3f"
          % (peaks[0] * 1e-6, peaks[1] * 1e-6, m))
    assert abs(m + 0.5) < 0.1
