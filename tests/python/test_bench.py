"""bench/run's section of the example-deck configurations (--only-configs, at --quick sizes: a few
seconds of CPU): the cost_* line before the fixed last two lines, and the decks it derives from the
examples."""

import math
import os
import re
import subprocess
import sys

from conftest import REPO
from test_run_tools import LMP, need_lmp

BENCH = os.path.join(REPO, "bench", "run")


def test_only_configs_prints_the_cost_line_before_the_last_two():
    need_lmp()
    p = subprocess.run([sys.executable, BENCH, "--quick", "--only-configs", "--lmp", LMP],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    assert p.returncode == 0, p.stdout[-3000:]
    lines = p.stdout.strip().splitlines()
    # the last two lines keep their format; with --only-configs their ratios are not measured
    assert lines[-1] == "ratio_1rank=nan ratio_2rank=nan"
    assert lines[-2] == "ratio_3d=nan omp_speedup_2t=nan floor_ratio=nan"
    m = re.match(r"^cost_3d_deck=(\S+) cost_full=(\S+) cost_tough=(\S+) cost_ucs=(\S+)$", lines[-3])
    assert m, lines[-3]
    for v in m.groups():
        assert math.isfinite(float(v)) and float(v) > 0.0, lines[-3]
    # only the configurations ran
    assert "== configs" in p.stdout and "== floor" not in p.stdout and "== compare" not in p.stdout
    # each configuration against its base: correct full, the 3D deck's C2 discs, the toughness
    # mode, the platens of in.ucs
    for label in ("correct full", "C2 discs, auto (full)", "failure nonlocal", "in.ucs intact prism"):
        assert label in p.stdout, label


def test_example_deck_is_the_example_up_to_its_run_with_a_fixed_step_count(tmp_path):
    ns = {"__file__": BENCH, "__name__": "bench_run"}
    exec(compile(open(BENCH).read(), BENCH, "exec"), ns)
    deck = ns["example_deck"](str(tmp_path), "ucs", 123)
    text = open(deck).read().splitlines()
    src = open(os.path.join(REPO, "examples", "ucs", "in.ucs")).read().splitlines()
    k = next(i for i, line in enumerate(src) if line.startswith("run ") and "nmax" in line)
    assert text[:k] == src[:k]
    assert text[k:] == ["unfix           stop", "run             123"]
