"""'sphfrac predict': the strength of a centre crack by LEFM, TCD and the non-local criterion
(the formulas: toughness.py)."""

import math
import sys

from ..errors import UsageError
from ..toughness import COMPONENTS, WEIGHTS, predictions
from . import predict_flaw


def add_parser(subparsers):
    p = subparsers.add_parser(
        "predict", prog="sphfrac predict",
        help="strength of a centre crack: LEFM, TCD and the non-local toughness criterion",
        description="Predicted strength of a plate with a centre crack 2a (mode I): LEFM "
                    "K_Ic/(sqrt(pi a) sqrt(sec(pi a/W))), the Theory of Critical Distances "
                    "(point and line method) and the non-local criterion of pair sphfrac's "
                    "toughness mode (the exact elastic field averaged over a disc of radius "
                    "R = c l, l = (K_Ic/sigma_t)^2/pi, c calibrated on the crack-tip field).")
    p.add_argument("--KIc", type=float, required=True, help="fracture toughness [Pa sqrt(m)]")
    p.add_argument("--sigt", type=float, default=1e6, help="tensile strength [Pa] (default 1e6)")
    p.add_argument("--two-a", default="0.06,0.12,0.24",
                   help="comma-separated crack lengths 2a [m] (default 0.06,0.12,0.24)")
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


def handle(args, parser):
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
