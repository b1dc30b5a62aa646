"""meshlab_scripts/*.mlx: each loads and applies with pymeshlab, does what
the corresponding pymeshlab filter does with the report's parameters, and
holds exactly the parameters the report uses."""

import os
import xml.etree.ElementTree as ET

import numpy as np
import pymeshlab
import pytest

from pysmooth.meshlab import SCRIPTS_DIR
from pysmooth.report import MESHLAB_FILTERS, MLX_PARAM_NAMES


def noisy_cap():
    """An open mesh (boundary rules matter) with noise."""
    ms = pymeshlab.MeshSet()
    ms.create_sphere_cap(subdiv=3)
    m = ms.current_mesh()
    V = m.vertex_matrix() + np.random.default_rng(0).normal(scale=0.01, size=(m.vertex_number(), 3))
    return V, m.face_matrix()


def fresh(V, F):
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F))
    return ms


@pytest.mark.parametrize("key", sorted(MESHLAB_FILTERS))
def test_script_applies_and_matches_filter(key):
    fname, params, script = MESHLAB_FILTERS[key]
    path = os.path.join(SCRIPTS_DIR, script)
    V, F = noisy_cap()
    ms = fresh(V, F)
    ms.load_filter_script(path)
    ms.apply_filter_script()
    got = ms.current_mesh().vertex_matrix()
    ms2 = fresh(V, F)
    getattr(ms2, fname)(**params)
    want = ms2.current_mesh().vertex_matrix()
    assert np.array_equal(got, want)
    assert np.abs(got - V).max() > 1e-4  # the script really smoothed


@pytest.mark.parametrize("key", sorted(MESHLAB_FILTERS))
def test_script_parameters_are_the_reports(key):
    fname, params, script = MESHLAB_FILTERS[key]
    root = ET.parse(os.path.join(SCRIPTS_DIR, script)).getroot()
    filters = root.findall("filter")
    assert len(filters) == 1
    found = {p.get("name"): p.get("value") for p in filters[0].findall("Param")}
    want = {MLX_PARAM_NAMES[k]: v for k, v in params.items()}
    assert set(found) - {"Selected"} == set(want)
    for name, value in want.items():
        if isinstance(value, bool):
            assert found[name] == ("true" if value else "false")
        else:
            assert float(found[name]) == pytest.approx(float(value))
    if "Selected" in found:
        assert found["Selected"] == "false"


def test_scripts_dir_holds_the_four_smoothers():
    names = sorted(f for f in os.listdir(SCRIPTS_DIR) if f.endswith(".mlx"))
    assert names == sorted(s for _, _, s in MESHLAB_FILTERS.values())
