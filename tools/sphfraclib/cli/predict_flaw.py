"""'sphfrac predict --closed-flaw': initiation stress of a closed frictional flaw in uniaxial
compression by LEFM (maximum tangential stress) and the non-local criterion (the formulas:
predict_flaw.py).  Registered on the 'predict' sub-parser by cli/toughness.py."""

import math
import sys

from ..errors import UsageError
from ..predict_flaw import predictions


def add_arguments(p):
    g = p.add_argument_group(
        "closed flaw in uniaxial compression (--closed-flaw)",
        "Instead of the centre crack: a flaw of length 2a (--two-a) at the angle beta from the "
        "horizontal in an infinite plate under vertical compression, its faces closed with "
        "Coulomb friction mu.  K_II = (tau - mu sigma_n) sqrt(pi a); LEFM-MTS initiation "
        "sigma_i = K_Ic/[1.155 sqrt(pi a)(sin b cos b - mu cos^2 b)], kink 70.5 deg; the "
        "non-local prediction averages the flaw's elastic field over R = c l.  --width, "
        "--component do not apply.")
    g.add_argument("--closed-flaw", action="store_true",
                   help="predict the closed inclined flaw in compression")
    g.add_argument("--beta", default=None,
                   help="comma-separated angles [deg]: --closed-flaw: of the flaw from the horizontal "
                        "(default 30,45,60); --test brazilian: of the crack from the loading "
                        "diameter (default 0,10,15,20,25,30)")
    g.add_argument("--mu", default="0,0.5",
                   help="comma-separated friction coefficients of the flaw faces (default 0,0.5)")


def _floats(text, option):
    try:
        vals = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise UsageError("%s must be a comma-separated list of numbers, got %r"
                         % (option, text)) from None
    if not vals:
        raise UsageError("%s: empty list" % option)
    for v in vals:
        if not math.isfinite(v):
            raise UsageError("%s: values must be finite, got %g" % (option, v))
    return vals


def handle(args, parser, lengths):
    """Rows for every (2a, beta, mu); lengths: the validated --two-a values."""
    try:
        betas = _floats(args.beta or "30,45,60", "--beta")
        mus = _floats(args.mu, "--mu")
        for b in betas:
            if not 0.0 < b < 90.0:
                raise UsageError("--beta: angles must be between 0 and 90 deg (exclusive), "
                                 "got %g" % b)
        for m in mus:
            if m < 0.0:
                raise UsageError("--mu: friction coefficients must be >= 0, got %g" % m)
        rows = [predictions(args.KIc, args.sigt, 0.5 * L, math.radians(b), m, args.weight,
                            args.radius_factor)
                for L in lengths for b in betas for m in mus]
    except (UsageError, ValueError) as e:
        parser.error(str(e))
    out = sys.stdout
    keys = ["two_a", "a_over_l", "beta_deg", "mu", "tau_eff_factor", "lefm", "lefm_kink_deg",
            "lefm_wing_from_axis_deg", "nonlocal", "nonlocal_over_lefm", "nonlocal_crack_deg",
            "nonlocal_centre_deg", "window", "window_over_lefm", "window_kink_deg", "l", "c", "R", "Rw"]
    if args.csv:
        out.write(",".join(keys) + "\n")
        for r in rows:
            out.write(",".join("" if r[k] is None else "%.6g" % r[k] for k in keys) + "\n")
        return 0
    r0 = rows[0]
    out.write("closed flaw in uniaxial compression, infinite plate: K_Ic = %.4g Pa sqrt(m), "
              "sigma_t = %.4g Pa, l = %.4g m; non-local %s average over R = %.4f l = %.4g m\n"
              % (args.KIc, args.sigt, r0["l"], args.weight, r0["c"], r0["R"]))
    out.write("%8s %7s %6s %5s %8s %11s %6s %6s %11s %7s %8s %9s %7s %7s\n"
              % ("2a [m]", "a/l", "beta", "mu", "tau_eff", "LEFM [MPa]", "kink", "wing",
                 "non-local", "NL/LEFM", "NL kink", "window", "W/LEFM", "W kink"))
    for r in rows:
        if r["lefm"] is None:
            out.write("%8.4g %7.3f %6.1f %5.2f %8.4f   no initiation: mu >= tan(beta), the faces "
                      "stick\n" % (r["two_a"], r["a_over_l"], r["beta_deg"], r["mu"],
                                   r["tau_eff_factor"]))
            continue
        out.write("%8.4g %7.3f %6.1f %5.2f %8.4f %11.4f %6.1f %6.1f %11.4f %7.3f %8.1f %9.4f %7.3f %7.1f\n"
                  % (r["two_a"], r["a_over_l"], r["beta_deg"], r["mu"], r["tau_eff_factor"],
                     r["lefm"] * 1e-6, r["lefm_kink_deg"], r["lefm_wing_from_axis_deg"],
                     r["nonlocal"] * 1e-6, r["nonlocal_over_lefm"], r["nonlocal_crack_deg"],
                     r["window"] * 1e-6, r["window_over_lefm"], r["window_kink_deg"]))
    out.write("tau_eff = (tau - mu sigma_n)/sigma; kink: MTS angle from the flaw plane; wing: "
              "that direction from the loading axis; NL kink: normal to the averaged s1 at the "
              "most loaded disc, from the flaw plane; window: the directional criterion of failure "
              "nonlocal/gmts and nonlocal/gmts/shear (R_w = %.4g m), vertex at the tip, W kink: its "
              "direction from the flaw plane\n" % r0["Rw"])
    return 0
