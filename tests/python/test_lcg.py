"""LCG check values (method notes Sec. 3) and normal-deviate statistics."""

import math

import numpy as np
import pytest

from sphfraclib.lcg import LCG, LCG_SETS, check_parameters


def nth(gen, n):
    x = None
    for _ in range(n):
        x = gen.next_int()
    return x


def test_minstd_check_value():
    assert nth(LCG.from_set("minstd", 1), 10000) == 1043618065


def test_minstd2_check_value():
    assert nth(LCG.from_set("minstd2", 1), 10000) == 399268537


def test_numerical_recipes_check_values():
    g = LCG.from_set("nr", 0)
    assert [g.next_int() for _ in range(3)] == [0x3C6EF35F, 0x47502932, 0xD1CCF6E9]


def test_constant_sets():
    assert LCG_SETS["minstd"][:3] == (2147483647, 16807, 0)
    assert LCG_SETS["minstd2"][:3] == (2147483647, 48271, 0)
    assert LCG_SETS["nr"][:3] == (2 ** 32, 1664525, 1013904223)
    assert LCG_SETS["ansi"][:3] == (2 ** 31, 1103515245, 12345)


def test_ansi_first_values_exact_integer_arithmetic():
    g = LCG.from_set("ansi", 1)
    x = 1
    for _ in range(100):
        x = (1103515245 * x + 12345) % 2 ** 31
        assert g.next_int() == x


def test_uniform_conventions():
    g = LCG.from_set("minstd", 1)
    assert g.uniform() == 16807 / 2147483647          # r = x/M for the prime modulus
    g = LCG.from_set("nr", 0)
    assert g.uniform() == (0x3C6EF35F + 0.5) / 2 ** 32  # r = (x+0.5)/M for 2^32
    # power-of-two modulus: x = 0 maps strictly inside (0, 1)
    g = LCG(1, 1, 16, 15)
    assert g.next_int() == 0
    g = LCG(1, 1, 16, 15)
    assert g.uniform() == 0.5 / 16


@pytest.mark.parametrize("name", sorted(LCG_SETS))
def test_uniform_range(name):
    g = LCG.from_set(name, 12345)
    u = np.array([g.uniform() for _ in range(20000)])
    assert u.min() > 0.0 and u.max() < 1.0
    assert abs(u.mean() - 0.5) < 0.01
    assert abs(u.var() - 1.0 / 12.0) < 0.003


@pytest.mark.parametrize("a,c,m,seed,msg", [
    (16807, 0, 0, 1, "modulus"),
    (16807, 0, -5, 1, "modulus"),
    (0, 0, 2147483647, 1, "multiplier"),
    (2147483647, 0, 2147483647, 1, "multiplier"),
    (5, -1, 16, 1, "increment"),
    (5, 16, 16, 1, "increment"),
    (16807, 0, 2147483647, 0, "seed 0"),
    (16807, 0, 2147483647, -1, "seed"),
    (16807, 0, 2147483647, 2147483647, "seed"),
])
def test_bad_parameters(a, c, m, seed, msg):
    with pytest.raises(ValueError, match=msg):
        check_parameters(a, c, m, seed)


def test_seed_zero_allowed_for_mixed_generator():
    check_parameters(1664525, 1013904223, 2 ** 32, 0)


def moments(z):
    z = np.asarray(z)
    mean = z.mean()
    var = z.var()
    skew = ((z - mean) ** 3).mean() / var ** 1.5
    kurt = ((z - mean) ** 4).mean() / var ** 2 - 3.0
    return mean, var, skew, kurt


@pytest.mark.parametrize("name,seed", [("minstd", 1), ("minstd2", 7), ("nr", 0), ("ansi", 3)])
def test_box_muller_is_normal(name, seed):
    g = LCG.from_set(name, seed)
    z = np.array([g.standard_normal() for _ in range(100000)])
    mean, var, skew, kurt = moments(z)
    # standard errors at n = 1e5: mean 0.0032, var 0.0045, skew 0.0077, kurt 0.015
    assert abs(mean) < 0.015
    assert abs(var - 1.0) < 0.02
    assert abs(skew) < 0.035
    assert abs(kurt) < 0.07
    f2 = np.mean(np.abs(z) > 2.0)
    f3 = np.mean(np.abs(z) > 3.0)
    assert abs(f2 - 0.0455) < 0.003       # se 0.00066
    assert abs(f3 - 0.0027) < 0.0009      # se 0.00016
    assert z.min() < -3.5 and z.max() > 3.5


def test_normal_scaling():
    g = LCG.from_set("minstd", 5)
    x = np.array([g.normal(0.04, 0.004) for _ in range(20000)])
    assert abs(x.mean() - 0.04) < 0.0002
    assert abs(x.std() - 0.004) < 0.0002


def test_paper_eq11_is_not_normal():
    g = LCG.from_set("minstd", 1)
    z = np.array([g.paper_eq11() for _ in range(100000)])
    # one uniform in both factors: bounded below near -1.21, heavily skewed
    assert z.min() > -1.3
    f2 = np.mean(np.abs(z) > 2.0)
    assert f2 > 0.06 or f2 < 0.03          # tail fraction far from 4.55 %
    assert np.mean(z < -2.0) == 0.0        # a normal would put 2.3 % there
    mean, var, skew, kurt = moments(z)
    assert abs(skew) > 0.5


def test_paper_eq11_minimum_value():
    # analytic minimum of sqrt(-2 ln r) cos(2 pi r) over (0, 1)
    r = np.linspace(1e-6, 1 - 1e-6, 200001)
    f = np.sqrt(-2 * np.log(r)) * np.cos(2 * math.pi * r)
    assert -1.25 < f.min() < -1.15
