"""Post-processing of USER-SPHFRAC tension runs (no plotting, numpy only).

* :func:`read_stress_strain` -- the deck's ``stress_strain.csv``
* :func:`find_peak`, :func:`fit_modulus`, :func:`load_stages` -- curve analysis
* :func:`read_dump`, :func:`classify` -- damage pattern at any time from the final dump
* :func:`stats`, :func:`scheme_table` -- mean / sample standard deviation over seeds

Definitions (also in doc/tools_run.rst):

E (``E_Pa``)
    slope of the linear least-squares fit stress = E * strain + b over the
    pre-peak samples (index <= peak index) whose stress lies in
    [0.2, 0.6] * peak stress.
E_gauge (``E_gauge_Pa``, only for a CSV with a ``gauge_strain`` column)
    the same fit (same samples) of the nominal stress against the extensometer strain
    between the deck's two gauge layers instead of the grip strain: the modulus without the
    compliance of the grip/end zones (NaN where the column is absent).
peak
    the sample of maximum stress.
load stages
    ``prepeak_half``: first sample before the peak with stress >= peak/2;
    ``peak``; ``postpeak_half``: first sample after the peak with stress <=
    peak/2 (absent if the curve never drops that far); ``end``: last sample.
damage class at time t
    0 matrix, 1 pre-existing fissure (mode 2), 2 new crack (mode 3 or 4 with
    0 <= tfail <= t).
"""

import csv
import gzip
import math

import numpy as np
from .errors import AnalysisError  # noqa: F401

#: default E-fit window as fractions of the peak stress
E_FIT_RANGE = (0.2, 0.6)

#: i_mode values written by pair sphfrac
MODE_INTACT, MODE_FISSURE, MODE_TENSILE, MODE_SHEAR = 1, 2, 3, 4

#: damage classes returned by classify()
MATRIX, FISSURE, CRACK = 0, 1, 2

STAGES = ("prepeak_half", "peak", "postpeak_half", "end")
STAGE_LABELS = {
    "prepeak_half": "50 % of peak (pre-peak)",
    "peak": "peak",
    "postpeak_half": "50 % of peak (post-peak)",
    "end": "end of run",
}


# ---------------------------------------------------------------- stress-strain

def read_stress_strain(path):
    """Columns of stress_strain.csv as float arrays (keys from the header)."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except OSError as e:
        raise AnalysisError("cannot read %s: %s" % (path, e.strerror or e)) from None
    if not rows:
        raise AnalysisError("%s is empty" % path)
    head = [h.strip() for h in rows[0]]
    for need in ("time", "strain", "stress"):
        if need not in head:
            raise AnalysisError("%s: no column %r in header %s" % (path, need, ",".join(head)))
    data = []
    for r in rows[1:]:
        if len(r) != len(head):
            continue            # a line cut short by an interrupted run
        try:
            data.append([float(v) for v in r])
        except ValueError:
            continue
    if not data:
        raise AnalysisError("%s has no data rows" % path)
    arr = np.array(data, dtype=float)
    if "step" in head:
        # a run resumed from a restart file appends rows from the restart step on: where a step
        # appears twice, the later (resumed) row wins
        step = arr[:, head.index("step")]
        last = {}
        for k, st in enumerate(step):
            last[st] = k
        keep = np.array(sorted(last.values(), key=lambda k: step[k]), dtype=int)
        arr = arr[keep]
    return {h: arr[:, k] for k, h in enumerate(head)}


def find_peak(stress):
    """Index of the maximum stress (first one if repeated)."""
    stress = np.asarray(stress, dtype=float)
    if stress.size == 0:
        raise AnalysisError("empty stress series")
    return int(np.argmax(stress))


def peak_check(load, n_new_failures, stopfrac, stopped=None):
    """Did the test pass its peak?  None if it did, else why not.  A test has passed its peak
    when particles failed and the deck's own stop criterion ended the run: the load fell below
    stopfrac x its peak after the failures began (stopped = 'drop' in the deck's SPHFRAC DONE
    line; for a deck that does not say, the samples are checked: a sample after the largest one
    at or below stopfrac x the largest).  A run ended by the hard stop instead has no strength,
    even when its load dipped: the dip may be a local failure burst after which the load rises
    again.  Reasons: 'rising' (the largest load is the last sample), 'no_failure' (the load
    fell somewhat but no particle failed: the largest load is an elastic one), 'plateau' (the
    load fell, but not below stopfrac x its largest value)."""
    load = np.asarray(load, dtype=float)
    if load.size == 0:
        raise AnalysisError("empty load series")
    ip = find_peak(load)
    if n_new_failures and stopped == "drop":
        return None
    if n_new_failures and stopped is None and np.min(load[ip:]) <= stopfrac * load[ip]:
        return None
    if ip == load.size - 1:
        return "rising"
    return "plateau" if n_new_failures else "no_failure"


def no_peak_reason(kind, last, peak, limit_text, stopfrac):
    """The sentence of summary.json's no_peak_reason: kind from peak_check, last and peak the
    last and the largest load (any unit), limit_text what ended the run (e.g. 'the hard stop
    maxstrain = 3e-03')."""
    pct = 100.0 * last / peak if peak else float("nan")
    what = {"rising": "while the load was still rising (its largest value is the last sample)",
            "plateau": "before the load fell below stopfrac = %g of its largest value (the last "
                       "load is %.1f %% of it)" % (stopfrac, pct),
            "no_failure": "before any particle failed"}[kind]
    return ("%s ended the run %s: the largest load is not a strength, at most a lower bound; "
            "raise the limit with --var" % (limit_text, what))


def fit_modulus(strain, stress, lo=E_FIT_RANGE[0], hi=E_FIT_RANGE[1], ipeak=None):
    """Least-squares line through the pre-peak samples with lo*peak <= stress <= hi*peak.

    Returns a dict: E (slope, NaN if fewer than 2 samples), intercept, npoints,
    stress_frac [lo, hi], stress [lo*peak, hi*peak], strain [first, last strain
    of the samples used], indices [first, last]."""
    strain = np.asarray(strain, dtype=float)
    stress = np.asarray(stress, dtype=float)
    if ipeak is None:
        ipeak = find_peak(stress)
    peak = stress[ipeak]
    s_lo, s_hi = lo * peak, hi * peak
    idx = np.arange(ipeak + 1)
    sel = idx[(stress[:ipeak + 1] >= s_lo) & (stress[:ipeak + 1] <= s_hi)]
    out = {"E": float("nan"), "intercept": float("nan"), "npoints": int(sel.size),
           "stress_frac": [lo, hi], "stress": [float(s_lo), float(s_hi)],
           "strain": [float("nan"), float("nan")], "indices": [None, None]}
    if sel.size >= 2 and np.ptp(strain[sel]) > 0.0:
        x, y = strain[sel], stress[sel]
        xm, ym = x.mean(), y.mean()
        slope = float(np.sum((x - xm) * (y - ym)) / np.sum((x - xm) ** 2))
        out["E"] = slope
        out["intercept"] = float(ym - slope * xm)
    if sel.size:
        out["strain"] = [float(strain[sel[0]]), float(strain[sel[-1]])]
        out["indices"] = [int(sel[0]), int(sel[-1])]
    return out


def load_stages(time, strain, stress, ipeak=None):
    """The four load stages: {name: {index, time, strain, stress}} (postpeak_half may be absent)."""
    time = np.asarray(time, dtype=float)
    strain = np.asarray(strain, dtype=float)
    stress = np.asarray(stress, dtype=float)
    if ipeak is None:
        ipeak = find_peak(stress)
    half = 0.5 * stress[ipeak]

    def entry(i):
        return {"index": int(i), "time": float(time[i]), "strain": float(strain[i]),
                "stress": float(stress[i])}

    st = {}
    pre = np.nonzero(stress[:ipeak + 1] >= half)[0]
    st["prepeak_half"] = entry(pre[0] if pre.size else ipeak)
    st["peak"] = entry(ipeak)
    post = np.nonzero(stress[ipeak + 1:] <= half)[0]
    if post.size:
        st["postpeak_half"] = entry(ipeak + 1 + post[0])
    st["end"] = entry(len(stress) - 1)
    return st


def analyze_curve(ss, fit_range=E_FIT_RANGE):
    """Summary numbers of one stress-strain curve (dict of the CSV columns)."""
    strain, stress, time = ss["strain"], ss["stress"], ss["time"]
    ip = find_peak(stress)
    fit = fit_modulus(strain, stress, fit_range[0], fit_range[1], ipeak=ip)
    res = {
        "E_Pa": fit["E"],
        "E_GPa": fit["E"] * 1e-9,
        "E_fit_range": {"stress_fraction_of_peak": fit["stress_frac"],
                        "stress_Pa": fit["stress"], "strain": fit["strain"],
                        "npoints": fit["npoints"], "intercept_Pa": fit["intercept"]},
        "peak_stress_Pa": float(stress[ip]),
        "peak_stress_MPa": float(stress[ip]) * 1e-6,
        "strain_at_peak": float(strain[ip]),
        "time_at_peak_s": float(time[ip]),
        "final_strain": float(strain[-1]),
        "final_time_s": float(time[-1]),
        "nsamples": int(len(stress)),
        "stages": load_stages(time, strain, stress, ipeak=ip),
    }
    if "gauge_strain" in ss:
        # the samples of the E fit (same stress window), the extensometer strain as abscissa
        i0, i1 = fit["indices"]
        Eg = float("nan")
        if i0 is not None:
            sel = np.arange(ip + 1)
            sel = sel[(stress[:ip + 1] >= fit["stress"][0]) & (stress[:ip + 1] <= fit["stress"][1])]
            g = np.asarray(ss["gauge_strain"], dtype=float)[sel]
            y = np.asarray(stress, dtype=float)[sel]
            if sel.size >= 2 and np.ptp(g) > 0.0:
                gm, ym = g.mean(), y.mean()
                Eg = float(np.sum((g - gm) * (y - ym)) / np.sum((g - gm) ** 2))
        res["E_gauge_Pa"] = Eg
        res["E_gauge_GPa"] = Eg * 1e-9
    for key, col in (("n_tensile", "n_tensile"), ("n_shear", "n_shear"),
                     ("n_failed", "n_failed"), ("n_fissure", "n_fissure")):
        if col in ss:
            res[key] = int(ss[col][-1])
    return res


# ---------------------------------------------------------------- dumps

def read_dump(path):
    """Last snapshot of a LAMMPS text dump (optionally .gz).

    Returns {"timestep", "natoms", "box": [[lo, hi], ...], "columns": {name: array}}."""
    opener = gzip.open if str(path).endswith(".gz") else open
    try:
        with opener(path, "rt") as fh:
            lines = fh.read().splitlines()
    except (OSError, EOFError) as e:
        raise AnalysisError("cannot read dump %s: %s" % (path, e)) from None
    starts = [k for k, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise AnalysisError("%s is not a LAMMPS dump (no ITEM: TIMESTEP)" % path)
    k = starts[-1]
    try:
        timestep = int(lines[k + 1])
        natoms = int(lines[k + 3])
        box = [[float(v) for v in lines[k + 5 + d].split()[:2]] for d in range(3)]
        head = lines[k + 8]
        if not head.startswith("ITEM: ATOMS"):
            raise ValueError("no ITEM: ATOMS line")
        names = head.split()[2:]
        body = lines[k + 9:k + 9 + natoms]
        arr = np.array([[float(v) for v in l.split()] for l in body], dtype=float)
    except (IndexError, ValueError) as e:
        raise AnalysisError("%s: malformed dump (%s)" % (path, e)) from None
    if arr.shape != (natoms, len(names)):
        raise AnalysisError("%s: expected %d atoms with %d columns" % (path, natoms, len(names)))
    return {"timestep": timestep, "natoms": natoms, "box": box,
            "columns": {n: arr[:, i] for i, n in enumerate(names)}}


def classify(mode, tfail, t):
    """Damage class per particle at time t: 0 matrix, 1 fissure, 2 new crack."""
    mode = np.asarray(mode).astype(int)
    tfail = np.asarray(tfail, dtype=float)
    cls = np.full(mode.shape, MATRIX, dtype=int)
    cls[mode == MODE_FISSURE] = FISSURE
    crack = ((mode == MODE_TENSILE) | (mode == MODE_SHEAR)) & (tfail >= 0.0) & (tfail <= t)
    cls[crack] = CRACK
    return cls


def lattice_spacing(dump):
    """Particle spacing from the box and the atom count (square lattice, 2d)."""
    (x0, x1), (y0, y1) = dump["box"][0], dump["box"][1]
    return math.sqrt((x1 - x0) * (y1 - y0) / max(dump["natoms"], 1))


# ---------------------------------------------------------------- statistics

def stats(values):
    """(n, mean, sample standard deviation) of the finite values; std NaN for n < 2."""
    v = np.asarray([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    n = int(v.size)
    if n == 0:
        return 0, float("nan"), float("nan")
    mean = float(v.mean())
    std = float(v.std(ddof=1)) if n >= 2 else float("nan")
    return n, mean, std


def scheme_table(rows, order=None):
    """Per-scheme statistics of summary rows (dicts with scheme, E_GPa, peak_MPa,
    strain_at_peak).  Returns a list of dicts in `order` (then alphabetically)."""
    by = {}
    for r in rows:
        by.setdefault(r["scheme"], []).append(r)
    names = [n for n in (order or []) if n in by] + sorted(n for n in by if n not in (order or []))
    out = []
    for name in names:
        rs = by[name]
        ent = {"scheme": name, "n": len(rs), "seeds": sorted(r["seed"] for r in rs)}
        for key in ("E_GPa", "peak_MPa", "strain_at_peak"):
            n, m, s = stats([r[key] for r in rs])
            ent[key] = (m, s)
            ent[key + "_n"] = n
        out.append(ent)
    return out


def fmt_pm(mean, std, digits=3):
    """'mean ± std' with `digits` significant digits ('n/a' parts for NaN)."""
    if not math.isfinite(mean):
        return "n/a"
    m = "%.*g" % (digits, mean)
    if not math.isfinite(std):
        return m
    return "%s ± %.*g" % (m, 2, std)
