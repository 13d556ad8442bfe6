"""'sphfrac predict': the strength of a centre crack by LEFM, TCD and the non-local criterion
(the formulas: toughness.py)."""

import math
import sys

from ..errors import UsageError
from ..mixedmode import WINDOW_POWER, brazilian_gmts, brazilian_window
from ..toughness import COMPONENTS, WEIGHTS, predictions
from . import predict_flaw


def add_parser(subparsers):
    p = subparsers.add_parser(
        "predict", prog="sphfrac predict",
        help="strength of a centre crack (LEFM, TCD, non-local criterion) or of a cracked "
             "Brazilian disc in mixed mode (GMTS)",
        description="Predicted strength of a plate with a centre crack 2a (mode I): LEFM "
                    "K_Ic/(sqrt(pi a) sqrt(sec(pi a/W))), the Theory of Critical Distances "
                    "(point and line method) and the non-local criterion of pair sphfrac's "
                    "toughness mode (the exact elastic field averaged over a disc of radius "
                    "R = c l, l = (K_Ic/sigma_t)^2/pi, c calibrated on the crack-tip field).  "
                    "--test brazilian: the centrally cracked Brazilian disc (diameter D, crack 2a "
                    "at beta from the loading diameter) by the generalized maximum-tangential-"
                    "stress criterion with the T-stress (GMTS, r_c = l/2; Atkinson's K factors "
                    "to (a/R)^2), plain MTS, and the directional criterion of failure "
                    "nonlocal/gmts on the same tip field: load ratio P(beta)/P(0) and kink angle.")
    p.add_argument("--test", choices=("centre", "brazilian"), default="centre",
                   help="centre: centre crack in a plate (default); brazilian: cracked disc, mixed mode")
    p.add_argument("--KIc", type=float, required=True, help="fracture toughness [Pa sqrt(m)]")
    p.add_argument("--sigt", type=float, default=1e6, help="tensile strength [Pa] (default 1e6)")
    p.add_argument("--two-a", default=None,
                   help="comma-separated crack lengths 2a [m] (default 0.06,0.12,0.24; "
                        "brazilian: one length, default 0.03)")
    p.add_argument("--diameter", type=float, default=0.1,
                   help="brazilian: disc diameter D [m] (default 0.1)")
    p.add_argument("--width", type=float, default=0.6,
                   help="plate width W [m] for the finite-width factor (default 0.6; 0 = infinite)")
    p.add_argument("--weight", choices=WEIGHTS, default="bell",
                   help="weight of the average over the disc: bell (1 - r^2/R^2)^2 as in pair "
                        "sphfrac (default), uniform, cubic, wendland")
    p.add_argument("--component", choices=COMPONENTS, default="s1avg",
                   help="averaged stress: s1avg (largest principal stress of the averaged "
                        "tensor, as in pair sphfrac; default), syy (normal to the crack) or s1 "
                        "(average of the point s1)")
    p.add_argument("--radius-factor", type=float, metavar="C",
                   help="R = C l instead of the calibrated factor")
    p.add_argument("--csv", action="store_true", help="CSV instead of a text table")
    predict_flaw.add_arguments(p)
    p.set_defaults(handler=handle, subparser=p)
    return p


def _floats(text, name):
    try:
        vals = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise UsageError("--%s must be a comma-separated list of numbers, got %r" % (name, text)) from None
    if not vals:
        raise UsageError("--%s: empty list" % name)
    return vals


def handle_brazilian(args, parser):
    try:
        if args.closed_flaw:
            raise UsageError("--closed-flaw is a flaw in a plate in compression; it does not apply "
                             "to --test brazilian")
        if args.two_a is None:
            args.two_a = "0.03"
        lengths = _floats(args.two_a, "two-a")
        if len(lengths) != 1:
            raise UsageError("--two-a: the brazilian test takes one crack length, got %d" % len(lengths))
        if not (math.isfinite(args.diameter) and args.diameter > 0):
            raise UsageError("--diameter must be > 0, got %g" % args.diameter)
        two_a = lengths[0]
        if not (math.isfinite(two_a) and 0 < two_a < args.diameter):
            raise UsageError("--two-a: crack length %g must lie between 0 and the diameter %g"
                             % (two_a, args.diameter))
        betas = _floats(args.beta or "0,10,15,20,25,30", "beta")
        for b in betas:
            if not (math.isfinite(b) and 0 <= b <= 90):
                raise UsageError("--beta: angles must lie in [0, 90] degrees, got %g" % b)
    except UsageError as e:
        parser.error(str(e))
    g = brazilian_gmts(args.diameter, two_a, args.KIc, args.sigt, betas)
    mts = brazilian_gmts(args.diameter, two_a, args.KIc, args.sigt, betas, with_t=False)
    win = brazilian_window(args.diameter, two_a, args.KIc, args.sigt, betas)
    out = sys.stdout
    ell = (args.KIc / args.sigt) ** 2 / math.pi
    if args.csv:
        out.write("beta,N_I,N_II,T_factor,gmts_load,gmts_ratio,gmts_kink,mts_ratio,mts_kink,"
                  "model_ratio,model_kink\n")
        for a, b, c in zip(g, mts, win):
            out.write(",".join("%.6g" % v for v in (a["beta"], a["N_I"], a["N_II"], a["T_factor"],
                                                     a["load"], a["ratio"], a["kink_deg"], b["ratio"],
                                                     b["kink_deg"], c["ratio"], c["kink_deg"])) + "\n")
        return 0
    out.write("Cracked Brazilian disc D = %g m, 2a = %g m (a/R = %.3f), K_Ic = %.4g Pa sqrt(m), "
              "sigma_t = %.4g Pa: l = %.4g m, r_c = l/2 = %.4g m; point loads, t = 1 m; "
              "K_I < 0 taken as 0 (closed crack)\n"
              % (args.diameter, two_a, two_a / args.diameter, args.KIc, args.sigt, ell, 0.5 * ell))
    out.write("%6s %7s %7s %6s %11s %7s %6s %7s %6s %8s %6s\n"
              % ("beta", "N_I", "N_II", "T*", "P_GMTS", "P/P0", "kink", "MTS", "kink", "model",
                 "kink"))
    out.write("%6s %7s %7s %6s %11s %7s %6s %7s %6s %8s %6s\n"
              % ("[deg]", "", "", "", "[kN/m]", "GMTS", "[deg]", "P/P0", "[deg]", "P/P0", "[deg]"))
    for a, b, c in zip(g, mts, win):
        out.write("%6.1f %7.4f %7.4f %6.3f %11.2f %7.3f %6.1f %7.3f %6.1f %8.3f %6.1f\n"
                  % (a["beta"], a["N_I"], a["N_II"], a["T_factor"], a["load"] * 1e-3, a["ratio"],
                     a["kink_deg"], b["ratio"], b["kink_deg"], c["ratio"], c["kink_deg"]))
    out.write("T* = T / (P/(pi R t)); model: failure nonlocal/gmts's directional average (window "
              "cos^%d, R_w = %.4f l) on the same K + T tip field\n"
              % (WINDOW_POWER, win[0]["Rw_factor"] if win else float("nan")))
    return 0


def handle(args, parser):
    if args.test == "brazilian":
        return handle_brazilian(args, parser)
    if args.two_a is None:
        args.two_a = "0.06,0.12,0.24"
    try:
        for name in ("KIc", "sigt", "width"):
            v = getattr(args, name)
            if not math.isfinite(v):
                raise UsageError("--%s must be a finite number" % name.replace("_", "-"))
        if args.KIc <= 0:
            raise UsageError("--KIc must be > 0, got %g" % args.KIc)
        if args.sigt <= 0:
            raise UsageError("--sigt must be > 0, got %g" % args.sigt)
        if args.width < 0:
            raise UsageError("--width must be >= 0 (0 = infinite plate), got %g" % args.width)
        if args.radius_factor is not None and not (math.isfinite(args.radius_factor)
                                                   and args.radius_factor > 0):
            raise UsageError("--radius-factor must be > 0")
        try:
            lengths = [float(t) for t in args.two_a.split(",") if t.strip()]
        except ValueError:
            raise UsageError("--two-a must be a comma-separated list of lengths, got %r"
                             % args.two_a) from None
        if not lengths:
            raise UsageError("--two-a: empty list")
        W = args.width if args.width > 0 else None
        for L in lengths:
            if not (math.isfinite(L) and L > 0):
                raise UsageError("--two-a: lengths must be > 0, got %g" % L)
            if W is not None and not L < W:
                raise UsageError("--two-a: crack length %g must be smaller than the width %g"
                                 % (L, W))
    except UsageError as e:
        parser.error(str(e))
    if args.closed_flaw:
        return predict_flaw.handle(args, parser, lengths)
    rows = [predictions(args.KIc, args.sigt, 0.5 * L, W, args.weight, args.component,
                        args.radius_factor) for L in lengths]
    out = sys.stdout
    r0 = rows[0]
    if args.csv:
        keys = ["two_a", "a_over_l", "F", "lefm", "tcd_point", "tcd_line", "nonlocal",
                "l", "c", "R", "d_max"]
        out.write(",".join(keys) + "\n")
        for r in rows:
            out.write(",".join("%.6g" % r[k] for k in keys) + "\n")
        return 0
    out.write("K_Ic = %.4g Pa sqrt(m), sigma_t = %.4g Pa: l = (K_Ic/sigma_t)^2/pi = %.4g m; "
              "non-local %s average of %s over R = %.4f l = %.4g m; W = %s\n"
              % (args.KIc, args.sigt, r0["l"], args.weight, args.component, r0["c"], r0["R"],
                 "%g m" % W if W else "infinite"))
    out.write("%8s %7s %7s %12s %12s %12s %12s\n" % ("2a [m]", "a/l", "F", "LEFM [MPa]",
                                                     "TCD-PM", "TCD-LM", "non-local"))
    for r in rows:
        out.write("%8.4g %7.3f %7.4f %12.4f %12.4f %12.4f %12.4f\n"
                  % (r["two_a"], r["a_over_l"], r["F"], r["lefm"] * 1e-6, r["tcd_point"] * 1e-6,
                     r["tcd_line"] * 1e-6, r["nonlocal"] * 1e-6))
    return 0
