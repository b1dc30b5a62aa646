"""SHA-256 prefixes of pysmooth's results on the core benchmark mesh
(bench_core.py's 1M-vertex subdivided bunny): run it with two versions
(e.g. PYTHONPATH pointing at another checkout with its extension built) and
compare the lines to check that a change kept every bit.  Works with the 0.2
and the 0.3 API."""

import hashlib
import importlib
import os

import numpy as np
import pymeshlab

import pysmooth

path = os.path.join(os.path.dirname(pymeshlab.__file__), "tests", "sample_meshes", "bunny.obj")
ms = pymeshlab.MeshSet()
ms.load_new_mesh(path)
ms.meshing_surface_subdivision_midpoint(
    iterations=3, threshold=pymeshlab.PureValue(0.0016)
)  # bench_core.py mesh
m = ms.current_mesh()
V = m.vertex_matrix()
F = m.face_matrix()
print("n =", len(V), end=" ")
design = pysmooth.design
spectrum = pysmooth.spectrum if callable(pysmooth.spectrum) else pysmooth.spectrum.spectrum
denoise = (
    pysmooth.denoise if callable(pysmooth.denoise) else importlib.import_module("pysmooth.denoise").denoise
)
out = {}


def h(name, a):
    out[name] = hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()[:16]


L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
h("taubin_meshlab", pysmooth.filter(L, V, design.taubin(lam=0.5, mu=-0.53, steps=10)))
Lg = pysmooth.Laplacian.from_mesh(V, F)
h("window_auto", pysmooth.filter(Lg, V, design.window(k_pb=0.1, degree=20, sigma="auto")))
h("window_f32", pysmooth.filter(Lg, V, design.window(k_pb=0.1, degree=20, sigma=0.0), dtype=np.float32))
fixed = np.zeros(len(V), bool)
fixed[::7] = True
Lf = pysmooth.Laplacian.from_mesh(V, F, fixed=fixed, weights="cotangent")
h("cot_fixed_cheb", pysmooth.filter(Lf, V, design.window(k_pb=0.2, degree=30, sigma=0.0)))
h("matvec", Lg.matvec(V))
e, en = spectrum(Lg, V, bands=16)
h("spectrum", en)
print(" ".join(f"{k}={v}" for k, v in sorted(out.items())))
