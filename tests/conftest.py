"""Shared fixtures: real meshes from the pymeshlab wheel and its create_*
filters (nothing is downloaded)."""

import os
import subprocess
import sys

import numpy as np
import pymeshlab
import pytest


def sample_path(name):
    """Path of a mesh shipped in pymeshlab's tests/sample_meshes."""
    path = os.path.join(os.path.dirname(pymeshlab.__file__), "tests", "sample_meshes", name)
    if not os.path.exists(path):
        pytest.skip(f"pymeshlab sample mesh {name} not found")
    return path


def load_sample(name):
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_path(name))
    m = ms.current_mesh()
    return ms, m.vertex_matrix().copy(), m.face_matrix().copy()


def created(filter_name, **kw):
    ms = pymeshlab.MeshSet()
    getattr(ms, filter_name)(**kw)
    m = ms.current_mesh()
    return ms, m.vertex_matrix().copy(), m.face_matrix().copy()


@pytest.fixture(scope="session")
def sphere():
    """Closed sphere, 642 vertices."""
    return created("create_sphere", subdiv=3)[1:]


@pytest.fixture(scope="session")
def cap():
    """Open mesh with a boundary: a sphere cap."""
    return created("create_sphere_cap", subdiv=3)[1:]


@pytest.fixture(scope="session")
def cow():
    return load_sample("cow.obj")[1:]


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def run_cli(*args, cwd=None):
    """``python -m pysmooth ARGS`` in a subprocess: (exit code, stdout, stderr)."""
    r = subprocess.run(
        [sys.executable, "-m", "pysmooth", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )
    return r.returncode, r.stdout, r.stderr
