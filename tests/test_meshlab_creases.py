"""features= in the pymeshlab filters: a noisy box made with pymeshlab's
create_* filters, smoothed by the real pymeshlab filters of pysmooth, equals
the Python API path (Laplacian.from_mesh(..., features=) + pysmooth.filter)
on the same arrays; crease vertices move only along the box's edges
(checked against the clean, sharp box) and corners not at all; bad values
and layers without faces are refused before a layer is added."""

import functools

import numpy as np
import pymeshlab
import pytest

import pysmooth
from pysmooth import design as D
from pysmooth import meshlab as psm
from pysmooth.meshlab import mlx

ANGLE = 45.0


@functools.cache
def clean_box():
    """The unit cube, midpoint-subdivided four times (1538 vertices):
    vertices on its 12 edges have two coordinates at +-0.5."""
    ms = pymeshlab.MeshSet()
    ms.create_cube(size=1.0)
    ms.meshing_surface_subdivision_midpoint(iterations=4, threshold=pymeshlab.PercentageValue(0))
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


def kinds(V):
    """(on an edge of the box but not a corner, corner) of the clean box."""
    ext = np.isclose(np.abs(V), 0.5, atol=1e-12)
    count = ext.sum(axis=1)
    return count == 2, count == 3


def noisy(where="everywhere", scale=0.06, seed=3):
    """The box with Gaussian noise of ``scale`` edge lengths on every vertex,
    or ("off_creases") on the vertices off the box's edges and along the
    edges on the crease vertices (corners stay); and a MeshSet holding it."""
    V, F = clean_box()
    h = 1.0 / 16  # edge length of the subdivided unit cube's axis-parallel edges
    rng = np.random.default_rng(seed)
    N = rng.normal(scale=scale * h, size=V.shape)
    if where == "off_creases":
        crease, corner = kinds(V)
        ext = np.isclose(np.abs(V), 0.5, atol=1e-12)
        N[corner] = 0.0
        N[crease] *= ~ext[crease]  # only the coordinate along the box's edge
    X = V + N
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F))
    return ms, X, F


def line_distance(Y, V):
    """Distance of each crease vertex of Y from the box edge its clean
    position V lies on (the two coordinates at +-0.5 must stay)."""
    ext = np.isclose(np.abs(V), 0.5, atol=1e-12)
    return np.sqrt(np.where(ext, (Y - V) ** 2, 0.0).sum(axis=1))


FILTERS = [
    ("apply_coord_lambda_mu_smoothing", dict(stepsmoothnum=8), D.taubin(lam=0.5, mu=-0.53, steps=8)),
    ("apply_coord_chebyshev_smoothing", dict(k_pb=0.1, degree=20), D.window(k_pb=0.1, degree=20)),
    ("apply_design", dict(design=D.lowpass(k_pb=0.1, k_stop=0.3)), D.lowpass(k_pb=0.1, k_stop=0.3)),
]


@pytest.mark.parametrize("name,params,design", FILTERS, ids=[f[0] for f in FILTERS])
def test_filters_equal_the_python_api(name, params, design):
    ms, X, F = noisy()
    info = getattr(psm, name)(ms, features=ANGLE, **params)
    assert ms.mesh_number() == 2 and info["layer_id"] == 1
    assert "features=45" in ms.current_mesh().label()
    Y = ms.current_mesh().vertex_matrix()
    L = pysmooth.Laplacian.from_mesh(X, F, features=ANGLE)
    expected = pysmooth.filter(L, X, design)
    assert np.array_equal(Y, expected)  # the same operator and kernels: bitwise
    # the plain operator gives something else
    assert not np.allclose(Y, pysmooth.filter(pysmooth.Laplacian.from_mesh(X, F), X, design))


def test_crease_vertices_move_along_their_lines_only():
    """Noise off the creases, and along them: with features the crease
    vertices move (their spacing is smoothed) but stay on the box's edges,
    to rounding, and the corners do not move; without, the box's edges are
    rounded off."""
    V, _ = clean_box()
    crease, corner = kinds(V)
    for name, params, _ in FILTERS[:2]:
        ms, X, _ = noisy("off_creases")
        getattr(psm, name)(ms, features=ANGLE, **params)
        Y = ms.current_mesh().vertex_matrix()
        assert line_distance(Y, V)[crease].max() < 1e-14
        assert np.array_equal(Y[corner], X[corner])
        assert np.abs(Y[crease] - X[crease]).max() > 1e-4  # they did move, along the lines
        ms, X, _ = noisy("off_creases")
        getattr(psm, name)(ms, **params)  # no features: the property fails
        Y = ms.current_mesh().vertex_matrix()
        assert line_distance(Y, V)[crease].max() > 1e-3


def test_noisy_creases_come_back_to_their_lines():
    """Noise everywhere: crease vertices end nearer the clean box's edges
    than they started and than the plain filter leaves them; corners stay."""
    V, _ = clean_box()
    crease, corner = kinds(V)
    ms, X, _ = noisy()
    psm.apply_coord_chebyshev_smoothing(ms, k_pb=0.05, degree=30, features=ANGLE)
    Y = ms.current_mesh().vertex_matrix()
    before = line_distance(X, V)[crease].mean()
    after = line_distance(Y, V)[crease].mean()
    assert np.array_equal(Y[corner], X[corner])
    ms, _, _ = noisy()
    psm.apply_coord_chebyshev_smoothing(ms, k_pb=0.05, degree=30)
    plain = line_distance(ms.current_mesh().vertex_matrix(), V)[crease].mean()
    assert after < 0.6 * before and after < 0.2 * plain


def test_colour_quality_and_denoising_use_the_same_operator():
    ms, X, F = noisy()
    rng = np.random.default_rng(0)
    q = rng.normal(size=len(X))
    ms.current_mesh().add_vertex_custom_scalar_attribute(q, "q0")
    ms.compute_scalar_by_function_per_vertex(q="q0", normalize=False, map=False)
    L = pysmooth.Laplacian.from_mesh(X, F, features=ANGLE)
    psm.apply_scalar_lambda_mu_smoothing_per_vertex(ms, stepsmoothnum=5, features=ANGLE)
    got = ms.current_mesh().vertex_scalar_array()
    assert np.array_equal(got, pysmooth.filter(L, q, D.taubin(lam=0.5, mu=-0.53, steps=5)))
    ms, X, F = noisy()
    out = psm.apply_coord_spectral_denoising(ms, degree=64, features=ANGLE)
    Y, sigma = pysmooth.denoise(L, X, degree=64)
    assert np.array_equal(ms.current_mesh().vertex_matrix(), Y) and out["noise"] == sigma


def test_selected_and_fixed_with_features():
    ms, X, F = noisy()
    fixed = np.arange(0, len(X), 7)
    psm.apply_coord_lambda_mu_smoothing(ms, stepsmoothnum=4, fixed=fixed, features=ANGLE)
    Y = ms.current_mesh().vertex_matrix()
    L = pysmooth.Laplacian.from_mesh(X, F, features=ANGLE, fixed=fixed)
    assert np.array_equal(Y, pysmooth.filter(L, X, D.taubin(lam=0.5, mu=-0.53, steps=4)))
    assert np.array_equal(Y[fixed], X[fixed])


BAD = [
    (dict(features=-1.0), ValueError, r"features must be an angle in \[0, 180\)"),
    (dict(features=180), ValueError, r"features must be an angle in \[0, 180\)"),
    (dict(features=float("nan")), ValueError, r"features must be an angle"),
    (dict(features="45"), TypeError, "features must be None or an angle"),
    (dict(features=True), TypeError, "features must be None or an angle"),
    (dict(features=45.0, weights="cotangent"), ValueError, 'use weights="uniform"'),
    (dict(features=45.0, boundary="fixed"), ValueError, 'boundary="fixed" cannot apply'),
]


@pytest.mark.parametrize("kwargs,exc,message", BAD)
def test_bad_values_fail_before_a_layer_is_added(kwargs, exc, message):
    ms, _, _ = noisy()
    with pytest.raises(exc, match=message):
        psm.apply_coord_lambda_mu_smoothing(ms, **kwargs)
    assert ms.mesh_number() == 1


@pytest.mark.parametrize("what", ["point cloud", "polyline"])
def test_layers_without_faces_are_refused(what):
    V, _ = clean_box()
    ms = pymeshlab.MeshSet()
    if what == "point cloud":
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V))
    else:
        E = np.column_stack([np.arange(len(V) - 1), np.arange(1, len(V))])
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, edge_matrix=E))
    for f in (psm.apply_coord_lambda_mu_smoothing, psm.apply_coord_spectral_denoising):
        with pytest.raises(ValueError, match=f"features= needs a mesh with faces.*a {what}"):
            f(ms, features=ANGLE)
    assert ms.mesh_number() == 1
    psm.apply_coord_lambda_mu_smoothing(ms, stepsmoothnum=1)  # without features: smoothed


def test_methods_and_scripts_take_features(tmp_path):
    was = psm.is_registered()
    psm.register()
    try:
        a, X, F = noisy()
        a.apply_coord_chebyshev_smoothing(features=ANGLE)  # the method: in place
        assert a.mesh_number() == 1
        assert a.filter_parameter_values("apply_coord_chebyshev_smoothing")["features"] is None
    finally:
        if not was:
            psm.unregister()
    path = tmp_path / "creases.mlx"
    mlx.write_script([("apply_coord_chebyshev_smoothing", {"features": ANGLE})], path)
    assert '<Param name="features" type="RichFloat" value="45.0" />' in path.read_text()
    steps = mlx.read_script(path)
    assert steps == [("apply_coord_chebyshev_smoothing", {"features": ANGLE})]
    b, _, _ = noisy()
    mlx.run_script(b, path)
    assert np.array_equal(b.current_mesh().vertex_matrix(), a.current_mesh().vertex_matrix())
    bad = tmp_path / "bad.mlx"
    bad.write_text(
        '<!DOCTYPE FilterScript>\n<FilterScript>\n <filter name="pysmooth: Chebyshev Smoothing">\n'
        '  <Param name="features" value="200" type="RichFloat"/>\n </filter>\n</FilterScript>\n'
    )
    with pytest.raises(ValueError, match=r"features must be an angle in \[0, 180\)"):
        mlx.read_script(bad)
