"""How far above the top eigenvalue ``estimate_kmax``'s bounds lie, with the
default 24 Lanczos steps and with 30 (docs/spectrum.md, "kmax").

The reference top is the largest Ritz value of 120 steps (no margin; the
largest over the seeds), which no bound may undercut: a bound below it is
reported as a failure.  pymeshlab's sample meshes, two spheres and a torus
with uniform and cotangent weights, five seeds each; with ``--large`` also
the bunny subdivided to ~1M and ~4M vertices (uniform weights, seed 0: a
run of a few minutes).

    python benchmarks/kmax_bounds.py
    python benchmarks/kmax_bounds.py --large

Prints a row per mesh and weight: the per cent over the top for each step
count (least - largest over the seeds) and seed 0's bounds; nothing is
timed.
"""

import argparse

import numpy as np
from run import Meshes  # the same subdivided bunnies as run.py

import pysmooth
from pysmooth.files import sample_mesh_path

SAMPLES = ("airplane.obj", "bone.ply", "bunny.obj", "bunny10k_textured.obj", "cow.obj")
STEPS = (24, 30)
REFERENCE_STEPS = 120


def arrays(ms):
    m = ms.current_mesh()
    return np.ascontiguousarray(m.vertex_matrix()), np.ascontiguousarray(m.face_matrix(), dtype=np.int32)


def small_meshes():
    """(name, V, F) of the meshes of every run."""
    import pymeshlab

    for name in SAMPLES:
        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(sample_mesh_path(name))
        yield (name, *arrays(ms))
    for subdiv in (4, 6):
        ms = pymeshlab.MeshSet()
        ms.create_sphere(subdiv=subdiv)
        yield (f"create_sphere(subdiv={subdiv})", *arrays(ms))
    ms = pymeshlab.MeshSet()
    ms.create_torus(hsubdiv=96, vsubdiv=48)
    yield ("create_torus(96 x 48)", *arrays(ms))


def row(name, weights, L, seeds):
    """Prints per cent over the reference top for each step count and the
    bounds of the first seed; returns (every bound at or above the top, the
    largest difference in per cent points between the two step counts)."""
    top = max(
        float(pysmooth.estimate_kmax(L, steps=REFERENCE_STEPS, margin=0.0, seed=s, return_ritz=True)[1][-1])
        for s in seeds
    )
    bounds = np.array([[pysmooth.estimate_kmax(L, steps=k, seed=s) for k in STEPS] for s in seeds])
    over = 100.0 * (bounds / top - 1.0)
    cells = "  ".join(f"{over[:, j].min():5.2f}-{over[:, j].max():5.2f} %" for j in range(len(STEPS)))
    first = "  ".join(f"{b:.4f}" for b in bounds[0])
    print(f"{name:26s} {weights:9s} {L.n:8d}  {top:.4f}  {cells}   {first}")
    return bool((bounds >= top).all()), float((over[:, 0] - over[:, 1]).max())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--large", action="store_true", help="also the ~1M and ~4M-vertex bunnies")
    args = ap.parse_args(argv)
    steps = "  ".join(f"{f'{k} steps':>15s}" for k in STEPS)
    first = "  ".join(f"{f'bound {k}':>6s}" for k in STEPS)
    print(f"{'mesh':26s} {'weights':9s} {'vertices':>8s}  {'top':>6s}  {steps}   {first}")
    held, widest = True, 0.0
    cases = [(name, w, V, F) for name, V, F in small_meshes() for w in ("uniform", "cotangent")]
    for name, weights, V, F in cases:
        ok, diff = row(name, weights, pysmooth.Laplacian.from_mesh(V, F, weights=weights), range(5))
        held, widest = held and ok, max(widest, diff)
    if args.large:
        meshes = Meshes()
        for name in ("bunny1M", "bunny4M"):
            V, F = meshes.get(name)
            ok, diff = row(name, "uniform", pysmooth.Laplacian.from_mesh(V, F), range(1))
            held, widest = held and ok, max(widest, diff)
            meshes.drop(name)
    print(
        f"every bound above the top: {'yes' if held else 'NO'}; "
        f"{STEPS[0]} steps against {STEPS[1]}: at most {widest:.2f} % points looser"
    )


if __name__ == "__main__":
    main()
