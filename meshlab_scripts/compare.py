"""Run a named pysmooth-vs-MeshLab comparison on mesh files and write the report.

    python meshlab_scripts/compare.py NAME [MESH ...] --out DIR

NAME is one of the presets below (``python meshlab_scripts/compare.py --list``).
Without MESH the Stanford bunny shipped with pymeshlab is used.  The MeshLab
filters run through pymeshlab with the parameters of the .mlx scripts in
pysmooth/meshlab/scripts/ (installed with the package); see docs/meshlab.md for how parameters are mapped.
"""

import argparse
import sys

from pysmooth.report import compare, text_table

PRESETS = {
    # name: (description, keyword arguments of pysmooth.report.compare)
    "defaults": (
        "MeshLab's Taubin defaults (lambda 0.5, mu -0.53, 10 steps), no noise",
        dict(lam=0.5, mu=-0.53, steps=10),
    ),
    "denoise": (
        "the defaults on a copy with Gaussian noise of 0.2 % of the diagonal",
        dict(lam=0.5, mu=-0.53, steps=10, noise=0.002, seed=0),
    ),
    "strong": (
        "50 Taubin steps (100 mat-vecs) with 0.5 % noise",
        dict(lam=0.5, mu=-0.53, steps=50, noise=0.005, seed=0),
    ),
}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("name", nargs="?", choices=sorted(PRESETS))
    p.add_argument("meshes", nargs="*")
    p.add_argument("--out", default=None)
    p.add_argument("--list", action="store_true")
    a = p.parse_args(argv)
    if a.list or not a.name:
        for k, (text, _) in PRESETS.items():
            print(f"{k:10s} {text}")
        return 0
    if not a.out:
        p.error("--out DIR is required")
    rows = compare(a.meshes, a.out, log=lambda s: print(s, file=sys.stderr), **PRESETS[a.name][1])
    print(text_table(rows))
    print(f"report: {a.out}/report.html")
    return 0


if __name__ == "__main__":
    sys.exit(main())
