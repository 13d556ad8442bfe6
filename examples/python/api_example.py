#!/usr/bin/env python3
"""A fissured rock plate in uniaxial tension through sphfraclib's Python API, without the CLI.

    /usr/bin/python3 examples/python/api_example.py [--out DIR] [--preset A2] [--seed 1] [--nx 40]

1. api.make_specimen writes the specimen (the fissure generator of 'sphfrac fissures'),
2. api.run_case runs the tension deck on it with the project's LAMMPS (build/lmp) and analyses
   the run (summary.json, stress_strain.csv, the pattern images),
3. api.read_case reads the result back, and matplotlib draws the stress-strain curve with the
   modulus fit and the peak into DIR/api_example.png (api.plot re-draws the case's own images).

The committed output (examples/python/api_results/, nx 40) is what this script writes; see
doc/python_api.rst.
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))          # the directory that holds sphfraclib

from sphfraclib import api                  # noqa: E402
from sphfraclib.errors import SphfracError  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(HERE, "api_results"))
    ap.add_argument("--preset", default="A2")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--nx", type=int, default=40)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    lines = []

    def say(text):
        print(text)
        lines.append(text)

    try:
        # 1. the specimen: a 0.6 m plate, nx x nx particles, the preset's random fissures
        spec = api.make_specimen(os.path.join(a.out, "specimen.data"), preset=a.preset,
                                 seed=a.seed, nx=a.nx)
        say("specimen: %d particles, %d fissures, %d fissure particles"
            % (spec.natoms, spec.nfissures, spec.nfissure_particles))

        # 2. the run: the tension deck on that data file, in the case directory
        case = os.path.join(a.out, "case")
        summ = api.run_case(case, data=spec.path, progress=False)
        say("run: status %s, E = %.3f GPa, peak %.4f MPa at strain %.4g, %d tensile / %d shear "
            "failures" % (summ["status"], summ["E_GPa"], summ["peak_stress_MPa"],
                          summ["strain_at_peak"], summ["n_tensile"], summ["n_shear"]))

        # 3. the result: summary and curve back from the case directory, and a figure of them
        summ, curve = api.read_case(case)
        images = api.plot(case)
        say("images of the case: %s" % ", ".join(os.path.basename(p) for p in images))
    except SphfracError as e:
        sys.stderr.write("api_example: error: %s\n" % e)
        return 1

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.plot(curve["strain"] * 1e6, curve["stress"] * 1e-6, "k-", lw=1, label="stress_strain.csv")
    fit = summ["E_fit_range"]       # the least-squares line between 20 % and 60 % of the peak
    if summ["E_Pa"]:
        eps = fit["strain"]
        ax.plot([e * 1e6 for e in eps], [(fit["intercept_Pa"] + summ["E_Pa"] * e) * 1e-6
                                         for e in eps], "b--", lw=2,
                label="E = %.2f GPa (fit)" % summ["E_GPa"])
    ax.plot([summ["strain_at_peak"] * 1e6], [summ["peak_stress_MPa"]], "ro",
            label="peak %.3f MPa" % summ["peak_stress_MPa"])
    ax.set_xlabel("grip strain [1e-6]")
    ax.set_ylabel("stress [MPa]")
    ax.set_title("%s, seed %d, nx %d (sphfraclib.api)" % (a.preset, a.seed, a.nx), fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(a.out, "api_example.png")
    fig.savefig(png, dpi=110)
    plt.close(fig)
    say("figure: %s" % os.path.relpath(png, a.out))
    with open(os.path.join(a.out, "output.txt"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
