# Table of the hydrofrac case directories below the current directory (results.md).
import json, glob, os, math
rows = []
for f in sorted(glob.glob("*/summary.json")):
    s = json.load(open(f))
    k = s["kgd"] or {}
    dx = s["specimen"]["dx_m"]; l = s["material_length_m"]
    W = s["specimen"]["width_m"]
    nx = "%d" % s["nx"] if abs(W - 0.6) < 1e-9 else "%d (W %g m, a0 %g m)" % (s["nx"], W, s["specimen"]["notch_half_length_m"])
    rows.append((nx, s["insitu_Pa"]["syy"], s["insitu_Pa"]["sxx"], dx, l / dx, s["notch_over_material_length"],
                 s["pressure_at_first_failure_Pa"], s["breakdown_pressure_Pa"], s["breakdown_pressure_lefm_Pa"],
                 s["breakdown_pressure_lefm_finite_plate_Pa"], s["breakdown_error"], s["breakdown_error_finite_plate"],
                 k.get("half_length_volume_error_mean"), k.get("net_pressure_error_mean"), k.get("half_length_failed_error_mean"),
                 s["ke_over_elastic_max"], s["crack_volume_m3"] / s["critical_volume_m3"], s["wall_time_s"]))
rows.sort(key=lambda r: (len(r[0]), r[0], r[1]))
print("| nx | sigma_n (yy) MPa | sigma_xx MPa | dx mm | l/dx | a0/l | p first failure MPa | error first failure | p_b (peak) MPa | LEFM MPa | LEFM finite plate MPa | error | error (finite plate) | KGD a(V) err mean | KGD p_net err mean | a_failed err mean | max KE/elastic after breakdown | V_end/V_c | wall s |")
print("|" + "---|" * 19)
for r in rows:
    print("| %s | %g | %g | %.2f | %.2f | %.1f | %.4f | %+.1f %% | %.4f | %.4f | %.4f | %+.1f %% | %+.1f %% | %s | %s | %s | %.2g | %.2f | %.0f |" % (
        r[0], r[1] * 1e-6, r[2] * 1e-6, r[3] * 1e3, r[4], r[5], (r[6] or float('nan')) * 1e-6, 100 * ((r[6] or float('nan')) / r[8] - 1), r[7] * 1e-6, r[8] * 1e-6, r[9] * 1e-6,
        100 * r[10], 100 * r[11], *["%+.1f %%" % (100 * v) if v is not None else "-" for v in r[12:15]], r[15] or float('nan'), r[16], r[17]))
