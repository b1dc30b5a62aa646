"""pysmooth.meshlab.register / mlx: pysmooth's filters as real pymeshlab
MeshSet methods (in place, MeshLab's parameter names, through apply_filter
too), and MeshLab filter scripts mixing MeshLab's filters and pysmooth's,
checked whole before anything is applied."""

import inspect
import os

import numpy as np
import pymeshlab
import pytest
from conftest import load_sample

from pysmooth import meshlab as psm
from pysmooth.meshlab.register import MESHLAB_NAMES

NAMES = psm.filter_list()
EXAMPLE = os.path.join(psm.SCRIPTS_DIR, "mixed", "pysmooth_taubin_then_denoise.mlx")


@pytest.fixture
def registered():
    psm.register()
    yield
    psm.unregister()


@pytest.fixture(autouse=True)
def never_left_registered():
    yield
    psm.unregister()  # a failing test must not leak methods into the others


def noisy_sphere(subdiv=3, seed=0):
    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=subdiv)
    m = ms.current_mesh()
    V = m.vertex_matrix() + np.random.default_rng(seed).normal(scale=0.02, size=(m.vertex_number(), 3))
    out = pymeshlab.MeshSet()
    out.add_mesh(pymeshlab.Mesh(V, m.face_matrix()), "noisy_sphere")
    return out


def coloured_airplane():
    return load_sample("colored_airplane.ply")[0]


def state(ms):
    m = ms.current_mesh()
    out = [m.vertex_matrix().copy()]
    if m.has_vertex_color():
        out.append(m.vertex_color_matrix().copy())
    if m.has_vertex_scalar():
        out.append(m.vertex_scalar_array().copy())
    return ms.mesh_number(), out


def same(a, b):
    (na, xa), (nb, xb) = state(a), state(b)
    return na == nb and len(xa) == len(xb) and all(np.array_equal(x, y) for x, y in zip(xa, xb))


def script(tmp_path, body, name="s.mlx"):
    path = tmp_path / name
    path.write_text("<!DOCTYPE FilterScript>\n<FilterScript>\n" + body + "\n</FilterScript>\n")
    return str(path)


TAUBIN = """
 <filter name="Taubin Smooth">
  <Param name="lambda" value="0.5" type="RichFloat"/>
  <Param name="mu" value="-0.53" type="RichFloat"/>
  <Param name="stepSmoothNum" value="4" type="RichInt"/>
 </filter>"""

LAMBDA_MU = """
 <filter name="pysmooth: Lambda-Mu Smoothing">
  <Param name="lambda" value="0.6" type="RichFloat"/>
  <Param name="mu" value="-0.64" type="RichFloat"/>
  <Param name="stepSmoothNum" value="3" type="RichInt"/>
  <Param name="weights" value="uniform" type="RichString"/>
  <Param name="boundary" value="graph" type="RichString"/>
 </filter>"""


# ------------------------------------------------------------------ register
def test_register_binds_methods_and_unregister_removes_them():
    original = inspect.getattr_static(pymeshlab.MeshSet, "apply_filter")
    ms = noisy_sphere(2)
    assert not psm.is_registered()
    assert not any(hasattr(pymeshlab.MeshSet, n) for n in NAMES)
    with pytest.raises(pymeshlab.PyMeshLabException, match="does not exist"):
        ms.apply_filter("apply_coord_lambda_mu_smoothing")

    assert psm.register() == NAMES
    assert psm.is_registered()
    assert all(callable(getattr(ms, n)) for n in NAMES)  # existing instances see them
    assert psm.register() == NAMES  # twice is harmless
    sig = inspect.signature(pymeshlab.MeshSet.apply_coord_lambda_mu_smoothing)
    assert "lambda_" in sig.parameters and "lam" not in sig.parameters
    assert sig.parameters["inplace"].default is True
    assert sig.parameters["stepsmoothnum"].kind is inspect.Parameter.KEYWORD_ONLY

    assert psm.unregister() == NAMES
    assert not psm.is_registered()
    assert not any(hasattr(pymeshlab.MeshSet, n) for n in NAMES)
    assert inspect.getattr_static(pymeshlab.MeshSet, "apply_filter") is original
    with pytest.raises(pymeshlab.PyMeshLabException, match="does not exist"):
        ms.apply_filter("apply_coord_lambda_mu_smoothing")
    assert psm.unregister() == []  # twice is harmless
    ms.apply_coord_taubin_smoothing(stepsmoothnum=1)  # pymeshlab's own methods untouched


CASES = [
    ("apply_coord_lambda_mu_smoothing", noisy_sphere, {"lambda_": 0.5, "mu": -0.53, "stepsmoothnum": 6}),
    ("apply_coord_chebyshev_smoothing", noisy_sphere, {"k_pb": 0.08, "degree": 16, "window": "blackman"}),
    ("apply_coord_spectral_denoising", noisy_sphere, {"degree": 64}),
    ("apply_color_lambda_mu_smoothing_per_vertex", coloured_airplane, {"stepsmoothnum": 3}),
    ("apply_color_chebyshev_smoothing_per_vertex", coloured_airplane, {"degree": 8}),
    ("apply_scalar_lambda_mu_smoothing_per_vertex", coloured_airplane, {"lambda_": 0.4, "mu": -0.45}),
    ("apply_scalar_chebyshev_smoothing_per_vertex", coloured_airplane, {"k_pb": 0.2, "degree": 10}),
]


@pytest.mark.usefixtures("registered")
@pytest.mark.parametrize("name, make, params", CASES, ids=[c[0] for c in CASES])
def test_method_is_the_function_in_place_bit_for_bit(name, make, params):
    a, b = make(), make()
    label = a.current_mesh().label()
    before = state(a)[1][0]
    getattr(a, name)(**params)
    kwargs = {("lam" if k == "lambda_" else k): v for k, v in params.items()}
    getattr(psm, name)(b, inplace=True, **kwargs)
    assert a.mesh_number() == 1 and a.current_mesh().label() == label  # in place, as MeshLab's
    assert same(a, b)
    if name.startswith("apply_coord"):
        assert not np.array_equal(a.current_mesh().vertex_matrix(), before)


@pytest.mark.usefixtures("registered")
def test_method_parameters_lambda_spelling_and_new_layer_on_request():
    a, b, c = noisy_sphere(), noisy_sphere(), noisy_sphere()
    info = a.apply_coord_lambda_mu_smoothing(lambda_=0.55, mu=-0.6, stepsmoothnum=4)
    b.apply_coord_lambda_mu_smoothing(lam=0.55, mu=-0.6, stepsmoothnum=4)
    assert same(a, b) and info["degree"] == 8
    with pytest.raises(TypeError, match="both lambda_= and lam="):
        c.apply_coord_lambda_mu_smoothing(lambda_=0.5, lam=0.5)
    with pytest.raises(TypeError):
        c.apply_coord_lambda_mu_smoothing(0.5)  # keyword arguments only, as pymeshlab's methods
    with pytest.raises(TypeError, match="lambda_"):
        c.apply_coord_chebyshev_smoothing(lambda_=0.5)
    assert c.mesh_number() == 1
    info = c.apply_coord_chebyshev_smoothing(inplace=False)
    assert c.mesh_number() == 2 and info["layer_id"] == 1 == c.current_mesh_id()
    assert c.filter_parameter_values("apply_coord_lambda_mu_smoothing") == {
        "lambda_": 0.5,
        "mu": -0.53,
        "stepsmoothnum": 10,
        "boundary": "meshlab",
        "weights": "uniform",
        "selected": False,
        "fixed": None,
        "inplace": True,
        "progress": None,
        "features": None,
    }
    assert set(c.filter_parameter_values("apply_coord_taubin_smoothing")) == {
        "lambda_",
        "mu",
        "stepsmoothnum",
        "selected",
    }


@pytest.mark.usefixtures("registered")
def test_selected_works_as_in_meshlab_filters():
    a, b = noisy_sphere(), noisy_sphere()
    for ms in (a, b):
        ms.compute_selection_by_condition_per_vertex(condselect="x > 0.2")
    sel = a.current_mesh().vertex_selection_array().copy()
    V = a.current_mesh().vertex_matrix().copy()
    a.apply_coord_chebyshev_smoothing(selected=True)
    b.apply_filter("apply_coord_chebyshev_smoothing", selected=True)
    got = a.current_mesh().vertex_matrix()
    assert np.array_equal(got[~sel], V[~sel]) and not np.array_equal(got[sel], V[sel])
    assert same(a, b)


@pytest.mark.usefixtures("registered")
def test_apply_filter_form_and_delegation():
    a, b = noisy_sphere(), noisy_sphere()
    out = a.apply_filter("apply_coord_lambda_mu_smoothing", lambda_=0.5, mu=-0.53, stepsmoothnum=5)
    b.apply_coord_lambda_mu_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=5)
    assert same(a, b) and out["degree"] == 10
    # MeshLab's own filters go on working, by name and as methods
    a.apply_filter("apply_coord_taubin_smoothing", lambda_=0.5, mu=-0.53, stepsmoothnum=5)
    b.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=5)
    assert same(a, b)
    assert a.apply_filter("get_geometric_measures")["surface_area"] > 0
    with pytest.raises(pymeshlab.PyMeshLabException, match="does not exist"):
        a.apply_filter("apply_coord_no_such_smoothing")


@pytest.mark.usefixtures("registered")
def test_method_defaults_reproduce_meshlab_taubin():
    """The method is a drop-in for MeshLab's Taubin filter (1e-9 of the
    bounding-box diagonal, as tests/test_meshlab_filters.py checks for the
    function form)."""
    a, _, _ = load_sample("bunny10k_textured.obj")
    b, V, _ = load_sample("bunny10k_textured.obj")
    a.apply_coord_lambda_mu_smoothing()
    b.apply_coord_taubin_smoothing()
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    assert a.mesh_number() == b.mesh_number() == 1
    assert np.abs(a.current_mesh().vertex_matrix() - b.current_mesh().vertex_matrix()).max() < 1e-9 * diag


def test_a_name_pymeshlab_already_has_is_an_error(monkeypatch):
    original = inspect.getattr_static(pymeshlab.MeshSet, "apply_filter")
    theirs = pymeshlab.filter_list()
    monkeypatch.setattr(pymeshlab, "filter_list", lambda: theirs + ["apply_coord_chebyshev_smoothing"])
    with pytest.raises(RuntimeError, match="apply_coord_chebyshev_smoothing.*nothing was registered"):
        psm.register()
    monkeypatch.undo()
    monkeypatch.setattr(pymeshlab.MeshSet, "apply_coord_spectral_denoising", lambda self: None, raising=False)
    with pytest.raises(RuntimeError, match="apply_coord_spectral_denoising"):
        psm.register()
    assert not psm.is_registered()
    assert not any(hasattr(pymeshlab.MeshSet, n) for n in NAMES if n != "apply_coord_spectral_denoising")
    assert inspect.getattr_static(pymeshlab.MeshSet, "apply_filter") is original


# ------------------------------------------------------------------ scripts
def test_mixed_script_equals_the_calls_by_hand(tmp_path):
    path = script(tmp_path, TAUBIN + LAMBDA_MU)
    assert psm.read_script(path) == [
        ("apply_coord_taubin_smoothing", {"lambda_": 0.5, "mu": -0.53, "stepsmoothnum": 4}),
        (
            "apply_coord_lambda_mu_smoothing",
            {"lambda_": 0.6, "mu": -0.64, "stepsmoothnum": 3, "weights": "uniform", "boundary": "graph"},
        ),
    ]
    ms, V, F = load_sample("bunny10k_textured.obj")
    results = psm.run_script(ms, path)  # registration is not needed
    assert not psm.is_registered() and len(results) == 2 and results[1]["degree"] == 6
    want, _, _ = load_sample("bunny10k_textured.obj")
    want.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=4)
    psm.apply_coord_lambda_mu_smoothing(
        want, lam=0.6, mu=-0.64, stepsmoothnum=3, weights="uniform", boundary="graph", inplace=True
    )
    assert ms.mesh_number() == 1 and same(ms, want)
    assert not np.array_equal(ms.current_mesh().vertex_matrix(), V)
    assert np.array_equal(ms.current_mesh().face_matrix(), F)


def test_shipped_example_script():
    assert os.path.isfile(EXAMPLE)
    steps = psm.read_script(EXAMPLE)
    assert [name for name, _ in steps] == [
        "apply_coord_taubin_smoothing",
        "apply_coord_spectral_denoising",
        "apply_coord_lambda_mu_smoothing",
    ]
    ms = noisy_sphere()
    results = psm.run_script(ms, EXAMPLE)
    assert 0 < results[1]["noise_relative"] < 0.05
    want = noisy_sphere()
    want.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=3, selected=False)
    psm.apply_coord_spectral_denoising(want, bands=32, degree=128, inplace=True)
    psm.apply_coord_lambda_mu_smoothing(
        want, lam=0.5, mu=-0.53, stepsmoothnum=2, boundary="meshlab", inplace=True
    )
    assert same(ms, want)
    # registered, the steps are apply_filter calls
    psm.register()
    again = noisy_sphere()
    for name, params in steps:
        again.apply_filter(name, **params)
    assert same(again, ms)


@pytest.mark.parametrize("name", ["taubin.mlx", "laplacian.mlx", "hc_laplacian.mlx", "two_step.mlx"])
def test_meshlab_scripts_run_as_meshlab_runs_them(name):
    """On MeshLab-only scripts the runner does what pymeshlab's own loader
    does (its parameter mapping is pymeshlab's)."""
    path = os.path.join(psm.SCRIPTS_DIR, name)
    a, b = noisy_sphere(), noisy_sphere()
    psm.run_script(a, path)
    b.load_filter_script(path)
    b.apply_filter_script()
    assert same(a, b)
    assert not same(a, noisy_sphere())


def test_write_script_round_trip(tmp_path):
    steps = [
        ("apply_coord_taubin_smoothing", {"lambda_": 0.5, "mu": -0.53, "stepsmoothnum": 3}),
        ("apply_coord_lambda_mu_smoothing", {"lam": 0.1 + 0.2, "mu": -0.34, "stepsmoothnum": 2}),
        ("apply_coord_chebyshev_smoothing", {"k_pb": 0.07, "degree": 12, "sigma": "auto", "power": 2}),
        ("apply_coord_chebyshev_smoothing", {"sigma": 0.05, "kmax": 2.5, "selected": False}),
        ("apply_coord_spectral_denoising", {"noise": None, "bands": 16, "degree": 64}),
        "apply_coord_hc_laplacian_smoothing",
    ]
    path = psm.write_script(steps, str(tmp_path / "pipeline.mlx"))
    read = psm.read_script(path)
    want = [
        ("apply_coord_taubin_smoothing", {"lambda_": 0.5, "mu": -0.53, "stepsmoothnum": 3}),
        ("apply_coord_lambda_mu_smoothing", {"lambda_": 0.1 + 0.2, "mu": -0.34, "stepsmoothnum": 2}),
        ("apply_coord_chebyshev_smoothing", {"k_pb": 0.07, "degree": 12, "sigma": "auto", "power": 2}),
        ("apply_coord_chebyshev_smoothing", {"sigma": 0.05, "kmax": 2.5, "selected": False}),
        ("apply_coord_spectral_denoising", {"bands": 16, "degree": 64}),
        ("apply_coord_hc_laplacian_smoothing", {}),
    ]
    assert read == want  # floats come back exactly (0.1 + 0.2 is not 0.3)
    a, b = noisy_sphere(), noisy_sphere()
    psm.run_script(a, path)
    for name, params in want:
        if name in MESHLAB_NAMES:
            kwargs = {("lam" if k == "lambda_" else k): v for k, v in params.items()}
            getattr(psm, name)(b, inplace=True, **kwargs)
        else:
            b.apply_filter(name, **params)
    assert same(a, b)


def test_written_meshlab_filters_read_by_pymeshlab_itself(tmp_path):
    """The MeshLab part of a written script is MeshLab's own form: its loader
    gives what the runner gives (enums, absolute values, colours)."""
    steps = [
        ("apply_coord_taubin_smoothing", {"lambda_": 0.45, "stepsmoothnum": 2, "selected": False}),
        ("compute_curvature_principal_directions_per_vertex", {"method": "Quadric Fitting"}),
        ("apply_coord_laplacian_smoothing_scale_dependent", {"delta": pymeshlab.PureValue(0.01)}),
        ("set_color_per_vertex", {"color1": pymeshlab.Color(10, 200, 30, 255)}),
    ]
    path = psm.write_script(steps, str(tmp_path / "meshlab_only.mlx"))
    a, b = noisy_sphere(), noisy_sphere()
    psm.run_script(a, path)
    b.load_filter_script(path)
    b.apply_filter_script()
    assert same(a, b)
    assert np.allclose(a.current_mesh().vertex_color_matrix()[0], [10 / 255, 200 / 255, 30 / 255, 1])
    assert psm.read_script(path)[1] == ("compute_curvature_principal_directions_per_vertex", {"method": 3})


def test_write_script_refuses_what_it_cannot_write(tmp_path):
    out = str(tmp_path / "x.mlx")
    with pytest.raises(ValueError, match="unknown filter"):
        psm.write_script([("apply_coord_no_such_smoothing", {})], out)
    with pytest.raises(ValueError, match="'fixed' has no place in a script"):
        psm.write_script([("apply_coord_lambda_mu_smoothing", {"fixed": [0, 1]})], out)
    with pytest.raises(ValueError, match="unknown parameter"):
        psm.write_script([("apply_coord_taubin_smoothing", {"lamda": 0.5})], out)
    with pytest.raises(ValueError, match="PercentageValue"):
        psm.write_script(
            [("apply_coord_laplacian_smoothing_scale_dependent", {"delta": pymeshlab.PercentageValue(1)})],
            out,
        )
    with pytest.raises(ValueError, match="mu"):  # the filter refuses the value: checked before writing
        psm.write_script([("apply_coord_lambda_mu_smoothing", {"mu": 0.3})], out)
    with pytest.raises(ValueError, match="expected an integer"):
        psm.write_script([("apply_coord_lambda_mu_smoothing", {"stepsmoothnum": 2.5})], out)
    assert not os.path.exists(out) and os.listdir(tmp_path) == []


BAD = [
    ("<FilterScript><filter name='Taubin Smooth'>", None, "malformed XML"),
    (TAUBIN + '\n <filter name="pysmooth: Lambda-Mu Smoothng"/>', "Lambda-Mu Smoothng", "unknown filter"),
    (TAUBIN + '\n <filter name="No Such Filter"/>', "No Such Filter", "unknown filter"),
    (
        TAUBIN + '<filter name="Taubin Smooth"><Param name="lamda" value="0.3" type="RichFloat"/></filter>',
        "filter 2 'Taubin Smooth'",
        "'lamda': unknown parameter",
    ),
    (
        TAUBIN + LAMBDA_MU.replace('"stepSmoothNum"', '"stepsSmoothNum"'),
        "Lambda-Mu Smoothing",
        "'stepsSmoothNum': unknown parameter",
    ),
    (
        TAUBIN + LAMBDA_MU.replace('value="3" type="RichInt"', 'value="3" type="RichFloat"'),
        "Lambda-Mu Smoothing",
        "type 'RichFloat', but the filter takes RichInt",
    ),
    (
        '<filter name="Taubin Smooth"><Param name="lambda" value="abc" type="RichFloat"/></filter>',
        "Taubin Smooth",
        "'abc' is not a number",
    ),
    (
        '<filter name="Taubin Smooth"><Param name="stepSmoothNum" value="2.5" type="RichInt"/></filter>',
        "Taubin Smooth",
        "'2.5' is not an integer",
    ),
    (
        '<filter name="Taubin Smooth"><Param name="Selected" value="yes" type="RichBool"/></filter>',
        "Taubin Smooth",
        "'true' or 'false'",
    ),
    (  # a percentage (absolute value) parameter given as a plain float
        '<filter name="Laplacian Smooth (surface preserving)"/>'
        '<filter name="ScaleDependent Laplacian Smooth">'
        '<Param name="delta" value="0.01" type="RichFloat"/></filter>',
        "ScaleDependent Laplacian Smooth",
        "type 'RichFloat', but the filter takes RichAbsPerc",
    ),
    (  # MeshLab would silently ignore these values
        '<filter name="ScaleDependent Laplacian Smooth">'
        '<Param name="delta" value="0.01" type="RichAbsPerc"/></filter>',
        "ScaleDependent Laplacian Smooth",
        "needs min= and max=",
    ),
    (
        '<filter name="Compute curvature principal directions">'
        '<Param name="Method" value="0" type="RichEnum"/></filter>',
        "Compute curvature principal directions",
        "needs enum_cardinality=",
    ),
    (
        TAUBIN + LAMBDA_MU.replace('value="-0.64"', 'value="0.3"'),
        "Lambda-Mu Smoothing",
        "mu",
    ),
    (
        TAUBIN + LAMBDA_MU.replace('value="uniform"', 'value="uniformm"'),
        "Lambda-Mu Smoothing",
        "weights",
    ),
    (
        TAUBIN
        + '<filter name="pysmooth: Chebyshev Smoothing"><Param name="window" value="kaiser" type="RichString"/></filter>',
        "Chebyshev Smoothing",
        "window",
    ),
    (
        TAUBIN
        + '<filter name="pysmooth: Chebyshev Smoothing"><Param name="sigma" value="0.1" type="RichString"/></filter>',
        "Chebyshev Smoothing",
        "must be 'auto'",
    ),
    (
        TAUBIN
        + '<filter name="pysmooth: Spectral Denoising"><Param name="inplace" value="false" type="RichBool"/></filter>',
        "Spectral Denoising",
        "'inplace' has no place in a script",
    ),
    (
        TAUBIN + LAMBDA_MU.replace("</filter>", '<Param name="mu" value="-0.7" type="RichFloat"/></filter>'),
        "Lambda-Mu Smoothing",
        "'mu' is given twice",
    ),
    (TAUBIN + '<xmlfilter name="Old Filter"/>', "Old Filter", "xmlfilter"),
    (TAUBIN + "<Filter name='Taubin Smooth'/>", "element 2 <Filter>", "holds <filter> elements"),
]


@pytest.mark.parametrize("body, filter_text, message", BAD, ids=[b[2] for b in BAD])
def test_bad_scripts_are_refused_before_anything_is_applied(tmp_path, body, filter_text, message):
    path = script(tmp_path, body, name="bad_script.mlx")
    ms = noisy_sphere()
    before = state(ms)
    with pytest.raises(ValueError) as err:
        psm.run_script(ms, path)
    text = str(err.value)
    assert "bad_script.mlx" in text and message in text, text
    if filter_text:
        assert filter_text in text, text
    assert ms.mesh_number() == before[0] and np.array_equal(ms.current_mesh().vertex_matrix(), before[1][0])
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        psm.read_script(path)


def test_wrong_root_and_failures_on_the_mesh(tmp_path):
    path = tmp_path / "notes.mlx"
    path.write_text("<MeshLabProject/>")
    with pytest.raises(ValueError, match="notes.mlx: not a MeshLab filter script"):
        psm.read_script(str(path))
    # valid scripts whose second filter cannot work on a point cloud (clouds have
    # no edges for cotangent weights): named, the first applied
    path = psm.write_script(
        [
            ("compute_matrix_from_translation_rotation_scale", {"translationx": 1.0}),
            ("apply_coord_lambda_mu_smoothing", {"weights": "cotangent", "boundary": "graph"}),
        ],
        str(tmp_path / "cloud.mlx"),
    )
    P = np.random.default_rng(1).normal(size=(50, 3))
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(P))
    with pytest.raises(
        ValueError, match="cloud.mlx: filter 2 'pysmooth: Lambda-Mu Smoothing' failed.*point cloud"
    ):
        psm.run_script(ms, path)
    assert np.allclose(ms.current_mesh().vertex_matrix(), P + [1, 0, 0])  # the first filter ran
    path = script(tmp_path, '<filter name="TwoStep Smooth"/>', "two.mlx")
    with pytest.raises(RuntimeError, match="two.mlx: filter 1 'TwoStep Smooth' failed.*Faces"):
        psm.run_script(ms, path)
    with pytest.raises(TypeError, match="MeshSet"):
        psm.run_script(P, path)


def test_python_names_are_accepted_and_meshlab_names_map_as_pymeshlab_maps_them(tmp_path):
    from pysmooth.meshlab.mlx import meshlab_filter_name, python_name

    assert python_name("stepSmoothNum") == "stepsmoothnum" and python_name("lambda") == "lambda_"
    assert python_name("Selected") == "selected"
    assert meshlab_filter_name("Taubin Smooth") == "apply_coord_taubin_smoothing"
    assert meshlab_filter_name("HC Laplacian Smooth") == "apply_coord_hc_laplacian_smoothing"
    assert meshlab_filter_name("TwoStep Smooth") == "apply_coord_two_steps_smoothing"
    assert meshlab_filter_name("apply_coord_taubin_smoothing") == "apply_coord_taubin_smoothing"
    assert meshlab_filter_name("No Such Filter") is None
    path = script(
        tmp_path,
        '<filter name="apply_coord_taubin_smoothing"><Param name="stepsmoothnum" value="2" type="RichInt"/></filter>'
        '<filter name="apply_coord_lambda_mu_smoothing"><Param name="lam" value="0.5" type="RichFloat"/>'
        '<Param name="stepSmoothNum" value="2"/></filter>',
    )
    assert psm.read_script(path) == [
        ("apply_coord_taubin_smoothing", {"stepsmoothnum": 2}),
        ("apply_coord_lambda_mu_smoothing", {"lambda_": 0.5, "stepsmoothnum": 2}),
    ]
    assert set(MESHLAB_NAMES) == set(NAMES)
    assert all(v.startswith("pysmooth: ") for v in MESHLAB_NAMES.values())
