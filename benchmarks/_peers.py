"""Peer libraries for benchmarks/run.py: optional imports, conversions from
numpy arrays, and a measurement of VTK's windowed-sinc response.

Every peer is imported lazily through :func:`optional`; a missing peer is
reported as "not installed" by the caller, never raised.
"""

import importlib

import numpy as np

NOT_INSTALLED = "not installed"


def optional(name):
    """The module, or None when it is not installed or fails to import."""
    try:
        return importlib.import_module(name)
    except Exception:  # ImportError, or a broken wheel (missing shared library)
        return None


def version(mod, dist=None):
    """The installed version of a module (its distribution's metadata first)."""
    from importlib import metadata

    try:
        return metadata.version(dist or mod.__name__)
    except Exception:
        return getattr(mod, "__version__", None) or "?"


# ---------------------------------------------------------------- edges
def unique_edges(F):
    """(m, 2) undirected edges i < j of a triangle array."""
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]).astype(np.int64)
    e.sort(axis=1)
    e = e[e[:, 0] != e[:, 1]]
    return np.unique(e, axis=0)


def adjacency(n, F):
    """Symmetric 0/1 adjacency (scipy CSR) of the mesh's edges."""
    import scipy.sparse as sp

    e = unique_edges(F)
    i = np.concatenate([e[:, 0], e[:, 1]])
    j = np.concatenate([e[:, 1], e[:, 0]])
    A = sp.csr_matrix((np.ones(i.size), (i, j)), shape=(n, n))
    A.sum_duplicates()
    A.data[:] = 1.0
    return A


# ---------------------------------------------------------------- scipy peer
def scipy_operator(n, F):
    """W = D^-1 A, the uniform averaging matrix: (I - s K) x = x + s (W x - x)."""
    import scipy.sparse as sp

    A = adjacency(n, F)
    deg = np.asarray(A.sum(axis=1)).ravel()
    inv = np.divide(1.0, deg, out=np.zeros_like(deg), where=deg > 0)
    return (sp.diags(inv) @ A).tocsr()


def scipy_taubin(W, X, factors):
    Y = np.array(X, dtype=np.float64, copy=True)
    for s in factors:
        Y += s * (W @ Y - Y)
    return Y


# ---------------------------------------------------------------- VTK
def vtk_polydata(vtk, V, F):
    from vtk.util import numpy_support as ns

    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(V, dtype=np.float64), deep=1))
    off = np.arange(0, 3 * len(F) + 1, 3, dtype=np.int64)
    cells = vtk.vtkCellArray()
    cells.SetData(
        ns.numpy_to_vtkIdTypeArray(off, deep=1),
        ns.numpy_to_vtkIdTypeArray(np.ascontiguousarray(F, dtype=np.int64).ravel(), deep=1),
    )
    pd = vtk.vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    return pd


def vtk_windowed_sinc(vtk, pd, *, degree=20, pass_band=0.1, boundary_smoothing=False):
    """A configured vtkWindowedSincPolyDataFilter on polydata (not run)."""
    f = vtk.vtkWindowedSincPolyDataFilter()
    f.SetInputData(pd)
    f.SetNumberOfIterations(degree)
    f.SetPassBand(pass_band)
    f.SetBoundarySmoothing(1 if boundary_smoothing else 0)
    f.FeatureEdgeSmoothingOff()
    f.NonManifoldSmoothingOff()
    f.NormalizeCoordinatesOff()
    return f


def vtk_points(f):
    from vtk.util import numpy_support as ns

    return ns.vtk_to_numpy(f.GetOutput().GetPoints().GetData()).astype(np.float64)


def vtk_measured_response(vtk, pysmooth, *, degree=20, pass_band=0.1, subdiv=3):
    """VTK's transfer function, measured: on a small closed sphere, feed the
    M-orthonormal eigenvectors u_i of the uniform Laplacian K as coordinates
    and read f(k_i) = u_i^T M (VTK u_i).  VTK's filter is linear in the
    coordinates (feature-edge smoothing off), so this is its exact response
    at the eigenvalues k_i.  Returns (k, f)."""
    import pymeshlab
    import scipy.linalg

    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=subdiv)
    m = ms.current_mesh()
    V, F = m.vertex_matrix().copy(), m.face_matrix().copy()
    n = len(V)
    A = adjacency(n, F).toarray()
    D = np.diag(A.sum(axis=1))
    k, U = scipy.linalg.eigh(D - A, D)
    resp = np.empty(n)
    for i in range(0, n, 3):
        cols = U[:, i : i + 3]
        X = np.zeros((n, 3))
        X[:, : cols.shape[1]] = cols
        f = vtk_windowed_sinc(vtk, vtk_polydata(vtk, X, F), degree=degree, pass_band=pass_band)
        f.Update()
        Y = vtk_points(f)
        for j in range(cols.shape[1]):
            resp[i + j] = cols[:, j] @ D @ Y[:, j]
    return k, resp


def nuttall_sinc_coefficients(degree, theta_c):
    """Our own construction of a VTK-like design: the Chebyshev series of the
    ideal low-pass in t = 1 - k/2 (interval [0, 4], as in Taubin, Zhang &
    Golub) cut at the angle theta_c, weighted by the 4-term Nuttall window
    w_j = a0 + a1 cos(x) + a2 cos(2x) + a3 cos(3x), x = pi j / (N + 1); not
    normalised, so f(0) = sum c_j is not exactly 1."""
    N = degree
    j = np.arange(N + 1)
    x = np.pi * j / (N + 1)
    w = 0.355768 + 0.487396 * np.cos(x) + 0.144232 * np.cos(2 * x) + 0.012604 * np.cos(3 * x)
    c = np.empty(N + 1)
    c[0] = theta_c / np.pi
    c[1:] = 2.0 * np.sin(j[1:] * theta_c) / (j[1:] * np.pi)
    return w * c


def fit_nuttall_cutoff(k, resp, degree):
    """The cut-off angle theta_c whose Nuttall-windowed sinc best matches a
    measured response (max error); returns (theta_c, max error)."""
    from scipy.optimize import minimize_scalar

    def err(th):
        f = np.polynomial.chebyshev.chebval(1.0 - 0.5 * k, nuttall_sinc_coefficients(degree, th))
        return float(np.abs(f - resp).max())

    grid = np.linspace(0.005, np.pi - 0.005, 629)
    best = grid[int(np.argmin([err(t) for t in grid]))]
    res = minimize_scalar(err, bounds=(best - 0.01, best + 0.01), method="bounded", options={"xatol": 1e-12})
    return float(res.x), float(res.fun)


# ---------------------------------------------------------------- Open3D / trimesh
def open3d_mesh(o3d, V, F):
    return o3d.geometry.TriangleMesh(
        o3d.utility.Vector3dVector(np.ascontiguousarray(V)),
        o3d.utility.Vector3iVector(np.ascontiguousarray(F, dtype=np.int32)),
    )


def trimesh_mesh(trimesh, V, F):
    return trimesh.Trimesh(vertices=V.copy(), faces=F.copy(), process=False)


# ---------------------------------------------------------------- orders
def permute_mesh(V, F, order):
    """Vertices renumbered so that new vertex r is old vertex order[r]."""
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size, dtype=order.dtype)
    return np.ascontiguousarray(V[order]), np.ascontiguousarray(inv[F]).astype(F.dtype)


def rcm_order(n, F):
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    return np.asarray(reverse_cuthill_mckee(adjacency(n, F), symmetric_mode=True), dtype=np.int64)


def random_order(n, seed=0):
    return np.random.default_rng(seed).permutation(n)
