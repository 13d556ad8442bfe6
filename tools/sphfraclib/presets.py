"""Named fissure schemes of the paper's Table 1 (Sec. 4.1) as data.

The paper varies one parameter per scheme and does not say which values the
other two take.  We keep them fixed at the base values N = 18, theta mean =
45 deg, length mean = 0.04 m (so A2, C2 and the base set coincide), and use
for every scheme: length sigma = 0.1 mu, l_min = 0.5 mu, l_max = 1.5 mu,
theta sigma = 5 deg, centres uniform over the specimen, fissure width dx/2.
The same table is in doc/tools_fissures.rst.
"""

#: fixed values the paper does not give
BASE = {
    "number": 18,
    "angle_mean": 45.0,
    "length_mean": 0.04,
}
ANGLE_SIGMA = 5.0          # degrees
LENGTH_SIGMA_REL = 0.1     # sigma = 0.1 * mu
LENGTH_MIN_REL = 0.5       # l_min = 0.5 * mu
LENGTH_MAX_REL = 1.5       # l_max = 1.5 * mu

#: (name, varied parameter, description, overrides of BASE)
_TABLE = [
    ("intact", "-", "no fissures", {"number": 0}),
    ("A1", "length", "fissure length 0.02 m", {"length_mean": 0.02}),
    ("A2", "length", "fissure length 0.04 m", {"length_mean": 0.04}),
    ("A3", "length", "fissure length 0.06 m", {"length_mean": 0.06}),
    ("A4", "length", "fissure length 0.08 m", {"length_mean": 0.08}),
    ("B1", "angle", "fissure angle 30 deg", {"angle_mean": 30.0}),
    ("B2", "angle", "fissure angle 60 deg", {"angle_mean": 60.0}),
    ("B3", "angle", "fissure angle 75 deg", {"angle_mean": 75.0}),
    ("C1", "number", "12 fissures", {"number": 12}),
    ("C2", "number", "18 fissures", {"number": 18}),
    ("C3", "number", "36 fissures", {"number": 36}),
]


def length_defaults(length_mean):
    """sigma, l_min, l_max that go with a mean trace length."""
    return {
        "length_sigma": LENGTH_SIGMA_REL * length_mean,
        "length_min": LENGTH_MIN_REL * length_mean,
        "length_max": LENGTH_MAX_REL * length_mean,
    }


def _expand(overrides):
    p = dict(BASE)
    p.update(overrides)
    p.update(length_defaults(p["length_mean"]))
    p["angle_sigma"] = ANGLE_SIGMA
    return p


#: name -> full parameter dict (number, length_mean, length_sigma, length_min,
#: length_max, angle_mean, angle_sigma)
PRESETS = {name: _expand(ov) for name, _, _, ov in _TABLE}
DESCRIPTIONS = {name: desc for name, _, desc, _ in _TABLE}
NAMES = [row[0] for row in _TABLE]


def get(name):
    try:
        return dict(PRESETS[name])
    except KeyError:
        raise ValueError("unknown preset %r (choose from %s)"
                         % (name, ", ".join(NAMES))) from None


def format_table():
    """The preset table as plain text (printed by --list-presets)."""
    head = ("preset", "N", "l_mu[m]", "l_sigma[m]", "l_min[m]", "l_max[m]",
            "theta_mu[deg]", "theta_sigma[deg]", "description")
    rows = [head]
    for name in NAMES:
        p = PRESETS[name]
        rows.append((name, "%d" % p["number"], "%.4g" % p["length_mean"],
                     "%.4g" % p["length_sigma"], "%.4g" % p["length_min"],
                     "%.4g" % p["length_max"], "%.4g" % p["angle_mean"],
                     "%.4g" % p["angle_sigma"], DESCRIPTIONS[name]))
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(r, widths)).rstrip()
             for r in rows]
    lines.append("")
    lines.append("all presets: centres uniform over the specimen (--gen-margin 0), "
                 "theta from the x-axis, fissure width dx/2; explicit options override")
    return "\n".join(lines) + "\n"
