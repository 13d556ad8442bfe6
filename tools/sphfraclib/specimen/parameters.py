"""The parameters of the fissure generator ('sphfrac fissures' and the Python API) without a
command line, and the random-number settings that the 2D and the 3D generators share.

:func:`fissure_parameters` gives the same namespace that ``sphfrac fissures`` parses from its
command line, with every option at its default unless given as a keyword (the option's name with
``_`` for ``-``: ``fissure_parameters(preset="A1", seed=3, nx=100)``).  ``fissures.resolve`` turns
it into the generator's config dict.
"""

import types

from ..errors import UsageError
from ..lcg import DEFAULT_SET, LCG_SETS, check_parameters

#: every option of 'sphfrac fissures' (its argparse dest) and its default; the parser takes its
#: defaults from here (fissures.add_parser), so the command line and the API cannot disagree
FISSURE_DEFAULTS = {
    # output
    "output": None, "png": None, "list_presets": False, "preset": None,
    # random numbers
    "generator": None, "lcg_a": None, "lcg_c": None, "lcg_m": None, "seed": 1, "paper_eq11": False,
    # specimen
    "width": None, "height": None, "nx": None, "dx": None, "dim": 2, "nz": None, "rho": 2600.0,
    "fissure_width": None,
    # 2D fissures
    "fissure_list": None, "number": None, "density": None, "gen_margin": 0.0,
    "center_dist": "uniform", "center_sigma": None, "length_mean": None, "length_sigma": None,
    "length_min": None, "length_max": None, "angle_dist": "normal", "angle_mean": None,
    "angle_sigma": None, "angle_min": 0.0, "angle_max": 180.0, "min_dist": 0.0, "edge_dist": 0.0,
    "max_tries": 10000, "max_total_tries": None, "max_atoms": 20000000,
    # 3D discs
    "extrude": False, "thickness": None, "diameter_dist": None, "diameter_mean": None,
    "diameter_sigma": None, "diameter_min": None, "diameter_max": None, "powerlaw_exponent": None,
    "orientation": None, "pole_dip": None, "pole_dipdir": None, "kappa_f": None, "p32": None,
}


def fissure_parameters(**given):
    """The generator's parameters: FISSURE_DEFAULTS updated with `given` (a namespace with one
    attribute per option).  An unknown name is a UsageError."""
    unknown = sorted(set(given) - set(FISSURE_DEFAULTS))
    if unknown:
        raise UsageError("unknown fissure generator parameter%s %s (known: %s)"
                         % ("s" if len(unknown) > 1 else "", ", ".join(unknown),
                            ", ".join(sorted(FISSURE_DEFAULTS))))
    p = dict(FISSURE_DEFAULTS)
    p.update(given)
    return types.SimpleNamespace(**p)


def _check(cond, message):
    if not cond:
        raise UsageError(message)


def random_settings(args):
    """The LCG of the parameters (--generator, --lcg-a/-c/-m, --seed, --paper-eq11), checked: the
    dict keys generator, a, c, M, seed, paper_eq11 of the generator's config."""
    custom = any(v is not None for v in (args.lcg_a, args.lcg_c, args.lcg_m))
    gen = args.generator
    if gen is None:
        gen = "custom" if custom else DEFAULT_SET
    if gen == "custom":
        _check(args.lcg_a is not None and args.lcg_m is not None,
               "--generator custom needs --lcg-a and --lcg-m (and optionally --lcg-c)")
        a, c, m = args.lcg_a, (args.lcg_c if args.lcg_c is not None else 0), args.lcg_m
    else:
        _check(gen in LCG_SETS, "unknown generator %r (choose from %s, custom)"
               % (gen, ", ".join(LCG_SETS)))
        _check(not custom, "--lcg-a/--lcg-c/--lcg-m need --generator custom (or no --generator)")
        m, a, c, _ = LCG_SETS[gen]
    try:
        check_parameters(a, c, m, args.seed)
    except ValueError as e:
        raise UsageError(str(e)) from None
    return {"generator": gen, "a": a, "c": c, "M": m, "seed": args.seed,
            "paper_eq11": args.paper_eq11}
