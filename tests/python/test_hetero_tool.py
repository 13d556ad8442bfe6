"""tools/sphfraclib/hetero.py: --hetero-m / --hetero-corr / --hetero-seed of 'sphfrac run' (tension
and rock tests) become pair sphfrac's keyword hetero; the summary keys of the strength field."""

import argparse
import json
import math

import pytest

from conftest import run_tool
from sphfraclib import hetero
from sphfraclib.errors import UsageError
from test_rocktests import need_lmp


def _args(**kw):
    a = argparse.Namespace(hetero_m=None, hetero_corr=None, hetero_seed=None, var=[])
    for k, v in kw.items():
        setattr(a, k, v)
    return a


def test_options_become_the_pair_keyword():
    a = _args(hetero_m=3.0, hetero_corr=0.006, var=[["sigt", "2e6"], ["pairextra", "energycheck no"]])
    hetero.apply_hetero_options(a)
    assert [tuple(v) for v in a.var] == [("sigt", "2e6"),
                                         ("pairextra", "energycheck no hetero weibull 3 corr 0.006 seed 1")]
    hetero.apply_hetero_options(a)          # a second check (sweep) changes nothing
    assert a.var[-1][1].count("hetero") == 1
    b = _args()
    hetero.apply_hetero_options(b)
    assert b.var == []                      # off: the decks' default pairextra ""


@pytest.mark.parametrize("kw,msg", [
    (dict(hetero_corr=0.01), "need --hetero-m"),
    (dict(hetero_m=3.0), "needs --hetero-corr"),
    (dict(hetero_m=0.0, hetero_corr=0.01), "must lie in (0, 1000]"),
    (dict(hetero_m=3.0, hetero_corr=-1.0), "--hetero-corr must be > 0"),
    (dict(hetero_m=3.0, hetero_corr=0.01, hetero_seed=0), "integer >= 1"),
    (dict(hetero_m=3.0, hetero_corr=0.01, var=[["pairextra", "hetero weibull 2 corr 1 seed 1"]]),
     "give one of them"),
])
def test_bad_options(kw, msg):
    with pytest.raises(UsageError, match=msg.replace("(", r"\(").replace(")", r"\)")):
        hetero.apply_hetero_options(_args(**kw))


def test_cli_refuses_before_running(tmp_path):
    for test in ("tension", "ucs"):
        extra = ["--scheme", "A2"] if test == "tension" else []
        r = run_tool("run", "--test", test, *extra, "--hetero-m", "3", "--out", str(tmp_path / test))
        assert r.returncode == 2 and "needs --hetero-corr" in r.stderr, r.stderr


def test_ucs_summary_keys(tmp_path):
    need_lmp()
    out = tmp_path / "u"
    r = run_tool("run", "--test", "ucs", "--nx", "20", "--hetero-m", "4", "--hetero-corr", "0.01",
                 "--hetero-seed", "3", "--var", "sigt", "2e6", "--out", str(out), "-q")
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["hetero_weibull_m"] == 4.0 and s["hetero_corr_m"] == 0.01 and s["hetero_seed"] == 3
    assert s["hetero_factor_mean_law"] == pytest.approx(math.gamma(1.25), rel=1e-5)
    assert s["hetero_factor_std_law"] == pytest.approx(hetero.weibull_std(4.0), rel=1e-5)
    assert s["hetero_particles"] > 100
    assert 0.0 < s["hetero_factor_min"] < s["hetero_factor_mean"]
    assert s["hetero_sigt_mean_Pa"] == pytest.approx(2e6 * s["hetero_factor_mean"])
    assert s["hetero_sigt_std_Pa"] == pytest.approx(2e6 * s["hetero_factor_std"])
    assert "hetero weibull 4 corr 0.01 seed 3" in s["settings"]["variables"]["pairextra"]
