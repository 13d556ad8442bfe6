"""Heterogeneous strength for 'sphfrac run' / 'sphfrac sweep': the options --hetero-m,
--hetero-corr, --hetero-seed become the pair style keyword ``hetero weibull M corr L seed S``
(through the decks' ``pairextra`` variable), and the realised statistics that pair sphfrac logs
become summary keys.

The strength coefficients of a type (sigma_t, c; sigma_ci of Hoek-Brown) are the Weibull scale
u0 of the particles' strengths: each particle gets u0 f, f Weibull of unit scale and homogeneity
index m drawn from a Gaussian random field of correlation length L (doc/pair_sphfrac.rst,
"Heterogeneous strength"); the mean strength is u0 Gamma(1 + 1/m).
"""

import math
import os
import re

from .errors import UsageError

#: the log line of pair sphfrac (pair_sphfrac.cpp, hetero_setup)
_LOG = re.compile(r"pair sphfrac: hetero weibull m = (\S+), correlation length (\S+), seed (\d+): strength "
                  r"factor of the (\d+) intact particles mean (\S+) std (\S+) min (\S+) \(Weibull law: "
                  r"mean (\S+) std (\S+)\)")


def add_hetero_options(p):
    g = p.add_argument_group(
        "heterogeneous strength",
        "Per-particle strengths from a Weibull law (RFPA): the type's sigma_t and c are the "
        "scale u0, each particle has u0 f, f of homogeneity index m drawn from a Gaussian random "
        "field of correlation length L (the same at every --nx); off by default.")
    g.add_argument("--hetero-m", type=float, metavar="M",
                   help="Weibull homogeneity index m (e.g. 1.5-10; larger = more homogeneous)")
    g.add_argument("--hetero-corr", type=float, metavar="L",
                   help="correlation length of the strength field [m] (required with --hetero-m)")
    g.add_argument("--hetero-seed", type=int, metavar="S",
                   help="seed of the strength field (integer >= 1, default 1)")


def hetero_keyword(m, corr, seed):
    return "hetero weibull %.10g corr %.10g seed %d" % (m, corr, seed)


def apply_hetero_options(args):
    """Check the options and append the keyword to the deck's pairextra variable (--var)."""
    m, corr, seed = (getattr(args, k, None) for k in ("hetero_m", "hetero_corr", "hetero_seed"))
    if getattr(args, "hetero_applied", False):
        return
    if m is None:
        if corr is not None or seed is not None:
            raise UsageError("--hetero-corr and --hetero-seed need --hetero-m M")
        return
    if not (math.isfinite(m) and 0.0 < m <= 1000.0):
        raise UsageError("--hetero-m: the homogeneity index must lie in (0, 1000], got %g" % m)
    if corr is None:
        raise UsageError("--hetero-m needs --hetero-corr L (the correlation length in metres)")
    if not (math.isfinite(corr) and corr > 0.0):
        raise UsageError("--hetero-corr must be > 0 (metres), got %g" % corr)
    seed = 1 if seed is None else seed
    if seed < 1:
        raise UsageError("--hetero-seed must be an integer >= 1, got %d" % seed)
    extra = [v for n, v in args.var if n == "pairextra"]
    if any("hetero" in v.split() for v in extra):
        raise UsageError("--hetero-m and a 'hetero' keyword in --var pairextra: give one of them")
    rest = [(n, v) for n, v in args.var if n != "pairextra"]
    args.var = rest + [("pairextra", " ".join(extra + [hetero_keyword(m, corr, seed)]))]
    args.hetero_applied = True


def weibull_mean(m):
    return math.gamma(1.0 + 1.0 / m)


def weibull_std(m):
    g1 = math.gamma(1.0 + 1.0 / m)
    return math.sqrt(math.gamma(1.0 + 2.0 / m) - g1 * g1)


def summary_keys(out, allvars=None):
    """The hetero keys of summary.json from the case's log.lammps ({} for a homogeneous run):
    the Weibull parameters, the law's and the realised mean / std of the strength factor over
    the intact particles at the start, and the tensile strength (sigma_t of the deck) they give."""
    path = os.path.join(out, "log.lammps")
    try:
        with open(path, errors="replace") as fh:
            text = fh.read()
    except OSError:
        return {}
    hit = _LOG.search(text)
    if not hit:
        return {}
    m, corr, seed, n, mean, std, fmin, lmean, lstd = hit.groups()
    keys = {"hetero_weibull_m": float(m), "hetero_corr_m": float(corr), "hetero_seed": int(seed),
            "hetero_scale": "the type's strengths (sigma_t, c) are the Weibull scale u0",
            "hetero_particles": int(n),
            "hetero_factor_mean_law": float(lmean), "hetero_factor_std_law": float(lstd),
            "hetero_factor_mean": float(mean), "hetero_factor_std": float(std),
            "hetero_factor_min": float(fmin)}
    sigt = (allvars or {}).get("sigt")
    try:
        s = float(sigt)
    except (TypeError, ValueError):
        s = None
    if s is not None and math.isfinite(s):
        keys.update(hetero_sigt_scale_Pa=s, hetero_sigt_mean_Pa=s * float(mean),
                    hetero_sigt_std_Pa=s * float(std))
    return keys
