"""Laplacian.from_mesh_with_features: feature edges against the geometry of
a cube, the three kinds of rows, filtering against a block-triangular
dense eigendecomposition (tests/_oracle_blocks.py), flat faces and
straight creases staying so, detection under noise (precision and recall
of the true crease edges), bad input."""

import functools
import math

import numpy as np
import pymeshlab
import pytest
from _oracle_blocks import BlockSpectrum
from conftest import created

import pysmooth
from pysmooth import design as D
from pysmooth.operator.creases import feature_edges


@functools.cache
def cube(iterations=3):
    """A unit cube, midpoint-subdivided: regular, symmetric."""
    ms = pymeshlab.MeshSet()
    ms.create_cube(size=1.0)
    ms.meshing_surface_subdivision_midpoint(iterations=iterations, threshold=pymeshlab.PercentageValue(0))
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


@functools.cache
def remeshed_cube():
    """The unit cube, isotropically remeshed: irregular triangles."""
    ms = pymeshlab.MeshSet()
    ms.create_cube(size=1.0)
    ms.meshing_isotropic_explicit_remeshing(
        iterations=6, targetlen=pymeshlab.PercentageValue(5), featuredeg=30
    )
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


def on_cube_edges(V, E):
    """Edges of a cube surface mesh that lie on one of the cube's 12 edges:
    both end points share two coordinates at +-0.5."""
    ext = np.isclose(np.abs(V), 0.5, atol=1e-12)
    both = ext[E[:, 0]] & ext[E[:, 1]] & np.isclose(V[E[:, 0]], V[E[:, 1]], atol=1e-12)
    return both.sum(axis=1) >= 2


def row_kinds(L, V, F):
    """(curve, corner, free) from the feature edges, as the rule says."""
    E, feat = feature_edges(V, F, 45.0, detect_on="input")
    count = np.bincount(E[feat].ravel(), minlength=len(V))
    return count == 2, (count == 1) | (count >= 3), count == 0


def designs():
    return [
        D.taubin(lam=0.5, mu=-0.53, steps=8),
        D.taubin(k_pb=0.1, lam=0.6307, steps=4),
        D.window(k_pb=0.1, degree=12, window="hamming"),
        D.window(k_pb=0.2, degree=10, window="blackman", sigma=0.0, power=2),
        D.lowpass(k_pb=0.1, k_stop=0.3),
        D.bandpass(k_low=0.2, k_high=0.6, degree=20),
    ]


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("mesh", [cube, remeshed_cube])
@pytest.mark.parametrize("detect_on", ["input", "smoothed"])
def test_feature_edges_of_a_cube_are_its_edges(mesh, detect_on):
    V, F = mesh()
    E, feat = feature_edges(V, F, 45.0, detect_on=detect_on)
    assert np.array_equal(feat, on_cube_edges(V, E))
    assert np.all(E[:, 0] < E[:, 1])


@pytest.mark.parametrize("mesh", [cube, remeshed_cube])
def test_the_three_kinds_of_rows(mesh):
    V, F = mesh()
    L = pysmooth.Laplacian.from_mesh_with_features(V, F, features=45.0, detect_on="input")
    curve, corner, free = row_kinds(L, V, F)
    assert corner.sum() == 8  # the cube's corners
    assert np.array_equal(L.fixed_vertices, corner) and L.mass is None
    K = L.to_scipy().toarray()
    K0 = pysmooth.Laplacian.from_mesh(V, F).to_scipy().toarray()
    assert np.array_equal(K[free], K0[free])  # uniform rows
    E, feat = feature_edges(V, F, 45.0, detect_on="input")
    A = np.zeros_like(K)
    A[E[feat, 0], E[feat, 1]] = A[E[feat, 1], E[feat, 0]] = 0.5
    assert np.array_equal(-K[curve] + np.eye(len(V))[curve], A[curve])
    assert L.boundary == "features" and L.weights == "uniform"


@pytest.mark.parametrize("mesh", [cube, remeshed_cube])
def test_filter_matches_eigendecomposition(mesh):
    V, F = mesh()
    L = pysmooth.Laplacian.from_mesh_with_features(V, F, features=45.0, detect_on="input")
    curve, corner, free = row_kinds(L, V, F)
    K = L.to_scipy()
    degree = np.diff(K.indptr) - 1  # entries besides the diagonal
    spec = BlockSpectrum(K, free, degree, degree)
    assert spec.asymmetry < 1e-12
    assert spec.k.min() > -1e-12 and spec.k.max() <= 2 + 1e-12
    X = np.column_stack([V, np.sin(4 * V[:, 0]) * V[:, 1]])
    for d in designs():
        assert relative_error(pysmooth.filter(L, X, d), spec.apply(d.response, X, d.degree)) < 1e-10, d


def test_flat_faces_and_straight_creases_stay_so():
    """Move vertices only within their face planes and along their crease
    lines: every filter keeps faces flat, creases straight and corners put."""
    V, F = remeshed_cube()
    L = pysmooth.Laplacian.from_mesh_with_features(V, F, features=45.0, detect_on="input")
    ext = np.isclose(np.abs(V), 0.5, atol=1e-12)
    rng = np.random.default_rng(4)
    X = V + np.where(ext, 0.0, rng.uniform(-0.02, 0.02, size=V.shape))
    for d in (
        D.taubin(lam=0.5, mu=-0.53, steps=10),
        D.window(k_pb=0.05, degree=30),
        D.lowpass(k_pb=0.1, k_stop=0.3),
    ):
        Y = pysmooth.filter(L, X, d)
        assert np.abs(Y[ext] - X[ext]).max() < 1e-14  # on its plane(s)
        corners = ext.sum(axis=1) == 3
        assert np.array_equal(Y[corners], X[corners])


def test_boundaries_and_orientation():
    # an open mesh: the boundary loop is a feature curve without corners
    V, F = created("create_sphere_cap", subdiv=3)[1:]
    L = pysmooth.Laplacian.from_mesh_with_features(V, F, features=60.0, detect_on="input")
    b = pysmooth.Laplacian.from_mesh(V, F).boundary_vertices
    assert np.array_equal(L.boundary_vertices, b) and not L.fixed_vertices.any()
    K = L.to_scipy().toarray()
    assert np.all(np.count_nonzero(K[b], axis=1) == 3)
    # flipping faces (an inconsistently oriented mesh) finds the same edges
    Vc, Fc = remeshed_cube()
    Ff = Fc.copy()
    Ff[::3] = Ff[::3, ::-1]
    for detect_on in ("input", "smoothed"):
        assert np.array_equal(feature_edges(Vc, Ff, 45, detect_on=detect_on)[1], feature_edges(Vc, Fc, 45)[1])


def test_non_manifold_and_degenerate_faces():
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1], [0.5, 0, 0]], float)
    # edge (0, 1) in three faces: a feature; the zero-area face (0, 1, 5) adds none
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [0, 5, 1]])
    E, feat = feature_edges(V, F[:3], 10.0, detect_on="input")
    assert feat[(E[:, 0] == 0) & (E[:, 1] == 1)].all()
    E, feat = feature_edges(V, F[[0, 3]], 10.0, detect_on="input")
    assert not feat[(E[:, 0] == 0) & (E[:, 1] == 1)].any()


def precision_recall(V, F, noise, detect_on, seed=0):
    E, truth = feature_edges(V, F, 45.0, detect_on="input")
    h = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean()
    Vn = V + np.random.default_rng(seed).normal(scale=noise * h, size=V.shape)
    _, got = feature_edges(Vn, F, 45.0, detect_on=detect_on)
    tp = np.sum(got & truth)
    return tp / max(got.sum(), 1), tp / truth.sum()


@pytest.mark.parametrize("noise", [0.03, 0.06])
def test_detection_under_noise(noise):
    """docs/domains.md: on a noisy box the true crease edges are found."""
    V, F = cube(4)
    p, r = precision_recall(V, F, noise, "smoothed")
    assert p >= 0.99 and r >= 0.99


def test_smoothed_detection_is_not_fooled_by_strong_noise():
    V, F = cube(4)
    p_in, r_in = precision_recall(V, F, 0.2, "input")
    p_sm, r_sm = precision_recall(V, F, 0.2, "smoothed")
    assert p_in < 0.5  # noise on the faces looks like creases
    assert p_sm > 0.95 and r_sm > 0.95


def test_fixed_vertices_and_denoising_a_box():
    V, F = cube(4)
    E, _ = feature_edges(V, F, 45.0, detect_on="input")
    h = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean()
    noisy = V + np.random.default_rng(1).normal(scale=0.06 * h, size=V.shape)
    fixed = np.arange(0, len(V), 29)
    L = pysmooth.Laplacian.from_mesh_with_features(noisy, F, features=45.0, fixed=fixed)
    d = D.window(k_pb=0.1, degree=20)
    Y = pysmooth.filter(L, noisy, d)
    assert np.array_equal(Y[fixed], noisy[fixed])
    # smoothing with the features brings the box closer to the clean one
    # than the plain operator does
    Yp = pysmooth.filter(pysmooth.Laplacian.from_mesh(noisy, F), noisy, d)
    assert np.linalg.norm(Y - V) < 0.8 * np.linalg.norm(Yp - V)


BAD = [
    (dict(features=-1.0), ValueError, "angle must be >= 0"),
    (dict(features=180.0), ValueError, r"angle must be in \[0, 180\)"),
    (dict(features=float("nan")), ValueError, "angle must be >= 0"),
    (dict(features="45"), TypeError, "angle must be a real number"),
    (dict(detect_on="normals"), ValueError, "detect_on must be one of 'smoothed', 'input'"),
    (dict(presmooth_steps=-1), ValueError, "presmooth_steps must be >= 0"),
    (dict(normal_iterations=2.5), TypeError, "normal_iterations must be an integer"),
    (dict(fixed=[10**6]), ValueError, "vertex index"),
    (dict(faces=np.array([[0, 1, 10**6]])), ValueError, "faces holds vertex index"),
    (dict(faces=np.array([[0, 1]])), ValueError, "faces must have shape"),
    (dict(vertices=np.zeros((4, 2))), ValueError, r"shape \(n, 3\)"),
]


@pytest.mark.parametrize("kwargs,exc,message", BAD)
def test_bad_input(kwargs, exc, message):
    V, F = cube(1)
    kwargs = dict(kwargs)
    V = kwargs.pop("vertices", V)
    F = kwargs.pop("faces", F)
    with pytest.raises(exc, match=message):
        pysmooth.Laplacian.from_mesh_with_features(V, F, **kwargs)


def test_quad_faces():
    """Polygon faces: a cube of 3 x 3 quads per side, its 12 edges found on
    the (m, 4) array and on the same faces as lists."""
    m = 3
    g = np.stack(np.meshgrid(*[np.arange(m + 1)] * 3, indexing="ij"), -1).reshape(-1, 3)
    on = np.any((g == 0) | (g == m), axis=1)
    index = -np.ones(len(g), dtype=np.int64)
    index[on] = np.arange(on.sum())
    V = g[on] / m - 0.5
    F = []
    for axis in range(3):
        a, b = [d for d in range(3) if d != axis]
        for side in (0, m):
            for u in range(m):
                for v in range(m):
                    quad = []
                    for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = [0, 0, 0]
                        p[axis], p[a], p[b] = side, u + du, v + dv
                        quad.append(index[(p[0] * (m + 1) + p[1]) * (m + 1) + p[2]])
                    F.append(quad if side == m else quad[::-1])
    F = np.array(F)
    E, feat = feature_edges(V, F, 45.0, detect_on="input")
    assert np.array_equal(feat, on_cube_edges(V, E)) and feat.sum() == 12 * m
    assert np.array_equal(feature_edges(V, [list(f) for f in F], 45.0)[1], feat)
    L = pysmooth.Laplacian.from_mesh_with_features(V, F, features=45.0)
    assert L.fixed_vertices.sum() == 8


def test_from_mesh_takes_features():
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.create_cube()
    ms.meshing_surface_subdivision_midpoint(iterations=2)
    V, F = ms.current_mesh().vertex_matrix(), ms.current_mesh().face_matrix()
    a = pysmooth.Laplacian.from_mesh(V, F, features=45.0)
    b = pysmooth.Laplacian.from_mesh_with_features(V, F, features=45.0)
    assert (a.to_scipy() != b.to_scipy()).nnz == 0
    assert a.fixed_vertices.sum() == 8  # the cube's corners
    with pytest.raises(ValueError, match="crease rule"):
        pysmooth.Laplacian.from_mesh(V, F, features=45.0, weights="cotangent")


def noisy_meshes():
    V, F = cube(3)
    rng = np.random.default_rng(7)
    Vn = V + rng.normal(scale=0.004, size=V.shape)
    Vr, Fr = remeshed_cube()
    cap = created("create_sphere_cap", subdiv=3)[1:]
    Ff = Fr.copy()
    Ff[::3] = Ff[::3, ::-1]  # inconsistent orientation
    return [(V, F), (Vn, F), (Vr, Fr), (Vr, Ff), cap]


@pytest.fixture
def libm_exp(monkeypatch):
    """The numpy filter of the detection normals with the C library's exp,
    which ps_crease_normals calls: numpy's SIMD exp (its AVX-512 one, say)
    can round differently."""
    from pysmooth.operator import creases

    exp = np.vectorize(math.exp, otypes=[np.float64])
    monkeypatch.setattr(creases, "_exp", exp)


@pytest.mark.parametrize("detect_on", ["input", "smoothed"])
@pytest.mark.parametrize("angle", [20.0, 45.0, 89.0])
def test_c_builder_equals_the_numpy_rule_bitwise(detect_on, angle, libm_exp):
    """ps_crease_laplacian (csrc/src/creases.c) against the numpy rule it
    replaced, on clean, noisy, irregular, misoriented and open meshes, with
    and without fixed vertices: the same CSR arrays bit for bit."""
    from pysmooth.operator.creases import features_operator

    for i, (V, F) in enumerate(noisy_meshes()):
        fixed = None if i % 2 else np.arange(0, len(V), 11)
        a = features_operator(V, F, angle, detect_on=detect_on, fixed=fixed, builder="numpy")
        b = features_operator(V, F, angle, detect_on=detect_on, fixed=fixed, builder="c")
        for name in ("rowptr", "col", "rowscale", "diag", "boundary_vertices"):
            x, y = getattr(a, name), getattr(b, name)
            assert x.dtype == y.dtype and np.array_equal(x, y), (i, name)
        assert a.val is None and b.val is None
        assert (a.mass is None) == (b.mass is None)
        if a.mass is not None:
            assert np.array_equal(a.mass, b.mass)


def test_c_builder_on_polygons_and_degenerate_faces():
    from pysmooth.operator.creases import features_operator

    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1], [0.5, 0, 0]], float)
    for F in (
        np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [0, 5, 1]]),  # non-manifold edge, zero area
        [[0, 1, 2], [1, 0, 3, 5], [0, 0, 4]],  # a quad, a repeated vertex
    ):
        a = features_operator(V, F, 10.0, detect_on="input", builder="numpy")
        b = features_operator(V, F, 10.0, detect_on="input", builder="c")
        assert np.array_equal(a.rowptr, b.rowptr) and np.array_equal(a.col, b.col)
        assert np.array_equal(a.boundary_vertices, b.boundary_vertices)
    with pytest.raises(ValueError, match="builder must be one of 'c', 'numpy'"):
        features_operator(V, [[0, 1, 2]], 10.0, builder="fortran")


@pytest.mark.parametrize("iterations", [0, 1, 5])
def test_c_normal_filter_equals_numpy_bitwise(iterations, libm_exp):
    """ps_crease_normals against the numpy/scipy bilateral filter, on a noisy
    cube, a misoriented remeshed cube, an open cap and polygons with a
    repeated vertex and a zero-area face."""
    from pysmooth.operator.creases import detection_normals

    meshes = noisy_meshes()[1:]
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1], [0.5, 0, 0]], float)
    meshes.append((V, [[0, 1, 2], [1, 0, 3, 5], [0, 0, 4], [0, 5, 1]]))
    for steps in (0, 2):
        for V, F in meshes:
            kw = dict(presmooth_steps=steps, normal_iterations=iterations)
            a = detection_normals(V, F, builder="numpy", **kw)
            b = detection_normals(V, F, builder="c", **kw)
            assert a.shape == b.shape == (len(F), 3) and np.array_equal(a, b)
            length = np.linalg.norm(b, axis=1)
            assert np.all((np.abs(length - 1) < 1e-12) | (length == 0))
