"""Linear congruential generator (paper Eq. 10) and normal deviates.

x_{n+1} = (a x_n + c) mod M with exact Python integer arithmetic, so the
stream is identical on every machine.  Uniform deviates:

* r = x / M          when M is not a power of two (prime-modulus sets such as
  MINSTD, which never return 0 for a valid seed),
* r = (x + 0.5) / M  when M is a power of two (full-period mixed LCGs, where
  x = 0 occurs once per period; the half offset keeps r inside (0, 1)).

Normal deviates use the correct two-uniform Box-Muller transform.  The
paper's Eq. 11, which feeds the *same* uniform into both factors, is kept only
as an explicitly requested mode (it is not a normal distribution).
"""

import math

#: name -> (M, a, c, description); check values are in the tests and the doc
LCG_SETS = {
    "minstd": (2 ** 31 - 1, 16807, 0, "MINSTD, Park & Miller (1988)"),
    "minstd2": (2 ** 31 - 1, 48271, 0, "MINSTD revised (C++ minstd_rand)"),
    "nr": (2 ** 32, 1664525, 1013904223, "Numerical Recipes"),
    "ansi": (2 ** 31, 1103515245, 12345, "ANSI C example"),
}

DEFAULT_SET = "minstd"


def is_power_of_two(m):
    return m > 0 and (m & (m - 1)) == 0


def check_parameters(a, c, m, seed):
    """Raise ValueError with a readable message if (a, c, M, seed) is unusable."""
    for name, value in (("M", m), ("a", a), ("c", c), ("seed", seed)):
        if not isinstance(value, int) or isinstance(value, bool):
            raise ValueError("LCG %s must be an integer, got %r" % (name, value))
    if m <= 1:
        raise ValueError("LCG modulus M must be > 1, got %d" % m)
    if not 1 <= a < m:
        raise ValueError("LCG multiplier a must be in [1, M) = [1, %d), got %d" % (m, a))
    if not 0 <= c < m:
        raise ValueError("LCG increment c must be in [0, M) = [0, %d), got %d" % (m, c))
    if not 0 <= seed < m:
        raise ValueError("seed must be in [0, M) = [0, %d), got %d" % (m, seed))
    if c == 0 and seed == 0:
        raise ValueError("seed 0 is invalid for a multiplicative generator (c = 0): "
                         "the sequence would stay 0")


class LCG:
    """x_{n+1} = (a x_n + c) mod M, seeded with x_0 = seed."""

    def __init__(self, a, c, m, seed, name="custom"):
        check_parameters(a, c, m, seed)
        self.a, self.c, self.m = a, c, m
        self.name = name
        self.seed = seed
        self.state = seed
        self.half_offset = is_power_of_two(m)
        self._spare = None      # second Box-Muller deviate of the last pair

    @classmethod
    def from_set(cls, name, seed=1):
        try:
            m, a, c, _ = LCG_SETS[name]
        except KeyError:
            raise ValueError("unknown generator %r (choose from %s)"
                             % (name, ", ".join(sorted(LCG_SETS)))) from None
        return cls(a, c, m, seed, name=name)

    def next_int(self):
        """Advance and return the new integer state x_{n+1}."""
        self.state = (self.a * self.state + self.c) % self.m
        return self.state

    def uniform(self):
        """Next uniform deviate, strictly inside (0, 1) for the standard sets."""
        x = self.next_int()
        if self.half_offset:
            return (x + 0.5) / self.m
        return x / self.m

    def uniform_range(self, lo, hi):
        return lo + (hi - lo) * self.uniform()

    def _positive_uniform(self):
        """Uniform in (0, 1]; zeros (possible only for custom non-power-of-two
        mixed generators) are skipped so that ln U is finite."""
        while True:
            u = self.uniform()
            if u > 0.0:
                return u

    def standard_normal(self):
        """Standard normal deviate, correct Box-Muller with two uniforms.

        Each pair (U1, U2) gives Z1 = sqrt(-2 ln U1) cos(2 pi U2) and
        Z2 = sqrt(-2 ln U1) sin(2 pi U2); Z1 is returned first, Z2 on the
        next call.
        """
        if self._spare is not None:
            z, self._spare = self._spare, None
            return z
        u1 = self._positive_uniform()
        u2 = self.uniform()
        rad = math.sqrt(-2.0 * math.log(u1))
        phi = 2.0 * math.pi * u2
        self._spare = rad * math.sin(phi)
        return rad * math.cos(phi)

    def paper_eq11(self):
        """The paper's Eq. 11: one uniform r in both factors,
        sqrt(-2 ln r) cos(2 pi r).  NOT a normal distribution (never below
        about -1.21); for reproducing the paper only."""
        r = self._positive_uniform()
        return math.sqrt(-2.0 * math.log(r)) * math.cos(2.0 * math.pi * r)

    def normal(self, mu, sigma, paper_eq11=False):
        z = self.paper_eq11() if paper_eq11 else self.standard_normal()
        return mu + sigma * z

    def describe(self):
        return "generator=%s a=%d c=%d M=%d seed=%d" % (self.name, self.a, self.c,
                                                        self.m, self.seed)
