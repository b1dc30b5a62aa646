"""Partitioned smoothing equals whole-mesh smoothing, bit for bit: on local
threads and on a real Dask LocalCluster with worker processes, also when a
worker dies mid-run."""

import os
import threading
import time

import numpy as np
import pymeshlab
import pytest

import pysmooth
from pysmooth.files import sample_mesh_path
from pysmooth.scale import halo_parts, smooth_partitioned


def _mesh(make):
    ms = pymeshlab.MeshSet()
    make(ms)
    m = ms.current_mesh()
    return m.vertex_matrix(), m.face_matrix()


@pytest.fixture(scope="module")
def meshes():
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_mesh_path("bunny.obj"))  # open: holes at the bottom
    bunny = ms.current_mesh().vertex_matrix(), ms.current_mesh().face_matrix()
    a = _mesh(lambda ms: ms.create_sphere(subdiv=3))
    b = _mesh(lambda ms: ms.create_torus(hsubdiv=40, vsubdiv=20))
    two = np.vstack([a[0], b[0] + 3.0]), np.vstack([a[1], b[1] + len(a[0])])  # two components
    return {"bunny": bunny, "two components": two}


DESIGNS = {
    "taubin": lambda: pysmooth.taubin(lam=0.5, mu=-0.53, steps=4),
    "window x2": lambda: pysmooth.window(k_pb=0.1, degree=8, power=2),
    "taubin * lowpass": lambda: (
        pysmooth.taubin(lam=0.5, mu=-0.53, steps=2)
        * pysmooth.lowpass(k_pb=0.2, k_stop=0.6, ripple=0.05, attenuation=0.05)
    ),
}
OPERATORS = [
    dict(),
    dict(weights="cotangent"),
    dict(weights="inverse_length", boundary="fixed"),
    dict(boundary="meshlab"),
]


@pytest.mark.parametrize("design", sorted(DESIGNS))
@pytest.mark.parametrize(
    "opts", OPERATORS, ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()) or "uniform"
)
def test_partitioned_equals_whole_on_threads(meshes, design, opts):
    d = DESIGNS[design]()
    for name, (V, F) in meshes.items():
        if opts.get("boundary") == "meshlab" and opts.get("weights") not in (None, "uniform"):
            continue
        whole = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, **opts), V, d)
        for parts in (1, 5, 64):
            got = smooth_partitioned(V, F, d, parts=parts, workers=2, **opts)
            assert np.array_equal(got, whole), (name, parts)


def test_fixed_vertices_other_signals_and_tiny_parts(meshes):
    V, F = meshes["bunny"]
    rng = np.random.default_rng(0)
    fixed = rng.random(len(V)) < 0.05
    colours = rng.random((len(V), 4))
    d = pysmooth.window(k_pb=0.2, degree=10)
    L = pysmooth.Laplacian.from_mesh(V, F, fixed=fixed)
    for signal in (colours, colours[:, 0]):
        whole = pysmooth.filter(L, signal, d)
        # a part per 20 vertices: halos much larger than the parts themselves
        got = smooth_partitioned(V, F, d, parts=len(V) // 20, signal=signal, fixed=fixed)
        assert np.array_equal(got, whole)
    assert np.array_equal(got[fixed], colours[fixed, 0])


def test_halo_is_the_degree_in_rings(meshes):
    V, F = meshes["two components"]
    parts = halo_parts(len(V), F, parts=8, rings=3)
    owned = np.concatenate([p.vertices[p.own] for p in parts])
    assert np.array_equal(np.sort(owned), np.arange(len(V)))  # a partition of the vertices
    import scipy.sparse.csgraph as cg

    L = pysmooth.Laplacian.from_mesh(V, F)
    dist = cg.shortest_path(L.to_scipy() != 0, unweighted=True, indices=parts[0].vertices[parts[0].own])
    ring = dist.min(axis=0)
    assert set(np.flatnonzero(ring <= 3)) == set(parts[0].vertices)  # exactly the 3-ring
    with pytest.raises(ValueError, match="faces"):
        halo_parts(len(V), F[:, :2], parts=2, rings=1)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    ) as lc:
        with distributed.Client(lc) as client:
            yield client


def test_partitioned_equals_whole_on_a_dask_cluster(meshes, cluster):
    for name, (V, F) in meshes.items():
        for d in (DESIGNS["taubin"](), DESIGNS["window x2"]()):
            whole = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab"), V, d)
            got = smooth_partitioned(V, F, d, parts=6, client=cluster, boundary="meshlab")
            assert np.array_equal(got, whole), name
    assert len(cluster.scheduler_info()["workers"]) == 2


def test_a_worker_killed_mid_run_still_gives_the_whole_result(meshes, cluster):
    V, F = meshes["bunny"]
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=150)  # long enough to be caught working
    whole = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F), V, d)
    killed = []

    def kill_one_busy_worker():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            busy = [w for w, tasks in cluster.processing().items() if tasks]
            if busy:
                try:
                    cluster.run(os._exit, 1, workers=busy[:1], wait=False)
                except Exception:
                    pass
                killed.append(busy[0])
            time.sleep(0.05)

    t = threading.Thread(target=kill_one_busy_worker)
    t.start()
    got = smooth_partitioned(V, F, d, parts=12, client=cluster)
    t.join()
    assert killed, "no worker was caught working"
    assert np.array_equal(got, whole)
    cluster.wait_for_workers(2, timeout=60)


def test_batch_equals_smooth_per_file_and_a_bad_file_fails_alone(tmp_path):
    import subprocess
    import sys

    sources = [sample_mesh_path("bone.ply"), sample_mesh_path("cow.obj")]
    bad = tmp_path / "broken.ply"
    bad.write_text("this is not a mesh\n")
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "pysmooth",
        "batch",
        *sources,
        str(bad),
        "--out",
        str(out),
        "--workers",
        "2",
        "--filter",
        "window",
        "--k-pb",
        "0.15",
        "--degree",
        "12",
    ]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 1, r.stderr
    assert "2 of 3 files smoothed" in r.stdout
    errors = [line for line in r.stderr.splitlines() if line.startswith("pysmooth: error:")]
    assert len(errors) == 1 and "broken.ply" in errors[0]
    assert sorted(os.listdir(out)) == ["bone.ply", "cow.obj"]  # nothing partial, nothing else
    for src in sources:
        name = os.path.basename(src)
        one = tmp_path / f"one_{name}"
        r1 = subprocess.run(
            [
                sys.executable,
                "-m",
                "pysmooth",
                "smooth",
                src,
                str(one),
                "-q",
                "--filter",
                "window",
                "--k-pb",
                "0.15",
                "--degree",
                "12",
            ],
            capture_output=True,
            text=True,
        )
        assert r1.returncode == 0, r1.stderr
        a, b = pymeshlab.MeshSet(), pymeshlab.MeshSet()
        a.load_new_mesh(str(out / name))
        b.load_new_mesh(str(one))
        assert np.array_equal(a.current_mesh().vertex_matrix(), b.current_mesh().vertex_matrix())
