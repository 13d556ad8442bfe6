# The final state of hydrofrac case directories (results.md): failed particles per wing, the
# half-length tip to tip (half the extent of notch + failed particles along x, + dx/2 at each end: a
# one-sided crack is measured as one crack), the half-length from the volume and the net pressure,
# against the KGD solution at the final crack volume.
#   python3 hydrofrac_tiptotip.py nx130_sn0 ...
import gzip, json, sys, math, os
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from sphfraclib import hydrofrac as hf
for d in sys.argv[1:]:
    s = json.load(open(os.path.join(d, "summary.json")))
    a0 = s["specimen"]["notch_half_length_m"]; dx = s["specimen"]["dx_m"]
    xs = []; ys = []
    with gzip.open(os.path.join(d, "dump.hydrofrac.final.gz"), "rt") as f:
        lines = f.read().split("\n")
    hdr = lines[8].split()[2:]
    ix, iy, im = hdr.index("f_x0[1]"), hdr.index("f_x0[2]"), hdr.index("i_mode")
    for L in lines[9:]:
        if not L.strip(): continue
        v = L.split()
        if int(v[im]) >= 3: xs.append(float(v[ix])); ys.append(float(v[iy]))
    xr = max(xs + [a0]) + 0.5 * dx if xs else a0; xl = min(xs + [-a0]) - 0.5 * dx if xs else -a0
    att = 0.5 * (xr - xl)
    Ep = s["plane_strain_modulus_Pa"]; K = s["material"]["KIc"]; V = s["crack_volume_m3"]
    sn = s["insitu_Pa"]["syy"]
    akgd = hf.kgd_half_length(V, K, Ep); pk = hf.kgd_pressure(V, K, Ep, sn)
    pn = s["final_pressure_Pa"] - sn
    avol = math.sqrt(Ep * V / (2 * math.pi * pn)) if pn > 0 else float("nan")
    nl = sum(1 for x in xs if x < 0); nr = len(xs) - nl
    print("%s: V/Vc %.2f failed left %d right %d, y range %.3f..%.3f; tip-to-tip half-length %.4f (KGD %.4f, %+.1f %%), a_vol %.4f (%+.1f %%), p_net %.4g (KGD %.4g, %+.1f %%)" % (
        d, V / s["critical_volume_m3"], nl, nr, min(ys + [0]), max(ys + [0]), att, akgd, 100 * (att / akgd - 1), avol, 100 * (avol / akgd - 1), pn, pk - sn, 100 * (pn / (pk - sn) - 1)))
