"""pysmooth compare: the real command on two pymeshlab sample meshes writes
report.html, PNGs, CSV and JSON whose numbers agree with pymeshlab's own
measures; errors leave no report."""

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pymeshlab
import pytest
from conftest import sample_path

import pysmooth
from pysmooth import report
from pysmooth.report import comparison as report_compare

PNG = b"\x89PNG\r\n\x1a\n"


def run(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "pysmooth", *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("compare")
    r = run(
        "compare",
        sample_path("bone.ply"),
        sample_path("cow.obj"),
        "--out",
        "rep",
        "--noise",
        "0.002",
        "--seed",
        "7",
        "--render-faces",
        "1500",
        cwd=tmp,
    )
    return tmp / "rep", r


def test_compare_writes_all_files(compared):
    out, r = compared
    assert r.returncode == 0, r.stderr
    names = sorted(os.listdir(out))
    assert names == [
        "bone_render.png",
        "cow_render.png",
        "report.html",
        "results.csv",
        "results.json",
        "transfer_functions.png",
    ]
    for n in names:
        if n.endswith(".png"):
            assert (out / n).read_bytes()[:8] == PNG
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == 3  # self-contained
    assert "How parameters were mapped" in html and "same number of mat-vecs" in html
    assert "same stop-band attenuation" in html and "Where MeshLab" in html
    for method in (
        "MeshLab Taubin",
        "MeshLab Laplacian",
        "MeshLab HC Laplacian",
        "MeshLab two-step",
        "pysmooth lambda|mu",
        "pysmooth Hamming N=20",
    ):
        assert method in html
    assert "report.html" in r.stdout


def test_numbers_are_consistent(compared):
    out, _ = compared
    rows = list(csv.DictReader(open(out / "results.csv")))
    doc = json.loads((out / "results.json").read_text())
    assert len(rows) == len(doc["rows"]) >= 2 * 7
    assert {r["mesh"] for r in rows} == {"bone", "cow"}
    for mesh in ("bone", "cow"):
        by = {r["method"]: r for r in rows if r["mesh"] == mesh}
        ml, ps = by["MeshLab Taubin"], by["pysmooth lambda|mu"]
        # pysmooth's lambda|mu with MeshLab's rule is MeshLab's Taubin: same measures
        for key in ("volume_change_pct", "area_change_pct", "input_mean", "clean_rms", "clean_max"):
            assert float(ps[key]) == pytest.approx(float(ml[key]), rel=1e-6, abs=1e-12)
        done = [r for r in by.values() if not r["error"]]
        assert len(done) >= 6
        for r in done:
            assert float(r["clean_rms"]) > 0 and float(r["time_s"]) >= 0
        # a filter pymeshlab refuses is listed with its reason, not dropped
        for r in by.values():
            if r["error"]:
                assert r["family"] == "MeshLab" and r["clean_rms"] == "nan"
        assert int(by["pysmooth Hamming N=20"]["matvecs"]) == 20 == int(ml["matvecs"])
    for m in doc["meshes"]:
        assert m["lambda_mu_vs_meshlab_max_diff"] < 1e-9
    assert doc["k_pb"] == pytest.approx(1 / 0.5 - 1 / 0.53)


def test_distances_agree_with_pymeshlab():
    """The report's Hausdorff numbers are pymeshlab's, for a re-run of one method."""
    res = report.compare_mesh(sample_path("bone.ply"), name="bone")
    V, F = res["V_input"], res["F"]
    row = {r["method"]: r for r in res["rows"]}["pysmooth Hamming N=20"]
    d = pysmooth.window(k_pb=res["mapping"]["k_pb"], degree=20, sigma="auto")
    Y = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F), V, d)
    assert np.array_equal(Y, res["results"]["ps_window_same_cost"])
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F))
    ms.add_mesh(pymeshlab.Mesh(Y, F))
    h = ms.get_hausdorff_distance(sampledmesh=1, targetmesh=0, maxdist=pymeshlab.PercentageValue(100))
    assert row["input_max"] == pytest.approx(h["max"], rel=1e-6)
    assert row["input_mean"] == pytest.approx(h["mean"], rel=1e-6)
    assert "clean_rms" not in row  # no noise: no clean reference
    ms.set_current_mesh(0)
    g0 = ms.get_geometric_measures()
    ms.set_current_mesh(1)
    g1 = ms.get_geometric_measures()
    assert row["volume_change_pct"] == pytest.approx(
        100 * (g1["mesh_volume"] - g0["mesh_volume"]) / abs(g0["mesh_volume"]), rel=1e-6
    )


def test_mapping_is_as_stated():
    meths, mapping = report.methods(0.5, -0.53, 10)
    taubin = mapping["designs"]["taubin"]
    eq = mapping["designs"]["window_eq"]
    # the "same attenuation" window reaches Taubin's stop-band level, one degree less does not
    assert report_compare.stopband_max(eq) <= mapping["taubin_stopband"]
    less = pysmooth.window(k_pb=taubin.k_pb, degree=eq.degree - 1, sigma="auto")
    assert report_compare.stopband_max(less) > mapping["taubin_stopband"]
    assert eq.degree < taubin.degree  # pysmooth needs fewer mat-vecs for the same attenuation
    # the analytic Taubin curve is the design's
    k = np.linspace(0, 2, 11)
    ml = [m for m in meths if m.key == "ml_taubin"][0]
    assert np.allclose(ml.response(k), ((1 - 0.5 * k) * (1 + 0.53 * k)) ** 10)


def test_hc_and_laplacian_models_hold_on_a_closed_mesh():
    """The transfer-function models the report draws for MeshLab's HC and
    (umbrella) Laplacian filters are exact on a closed mesh."""
    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=3)
    V0, F = ms.current_mesh().vertex_matrix(), ms.current_mesh().face_matrix()
    V = V0 + np.random.default_rng(0).normal(scale=0.01, size=V0.shape)
    K = pysmooth.Laplacian.from_mesh(V, F).to_scipy()
    m = pymeshlab.MeshSet()
    m.add_mesh(pymeshlab.Mesh(V, F))
    m.apply_coord_hc_laplacian_smoothing()
    assert np.abs(m.current_mesh().vertex_matrix() - (V - K @ V + 0.5 * (K @ (K @ V)))).max() < 1e-12


@pytest.mark.parametrize("case", ["missing", "corrupt", "bad-noise", "out-is-file"])
def test_compare_errors_leave_no_report(tmp_path, case):
    (tmp_path / "corrupt.obj").write_text("v 1 2\nf 1 2 3 4 5\nnonsense\n")
    (tmp_path / "afile").write_text("x")
    args = {
        "missing": ["compare", "nothere.ply", "--out", "rep"],
        "corrupt": ["compare", "corrupt.obj", "--out", "rep"],
        "bad-noise": ["compare", sample_path("bone.ply"), "--out", "rep", "--noise", "-1"],
        "out-is-file": ["compare", sample_path("bone.ply"), "--out", "afile"],
    }[case]
    r = run(*args, cwd=tmp_path)
    assert r.returncode == 1, r
    lines = r.stderr.strip().splitlines()
    assert lines[-1].startswith("pysmooth: error: ") and "Traceback" not in r.stderr
    assert not (tmp_path / "rep").exists()
    assert (tmp_path / "afile").read_text() == "x"


def test_named_comparison_script(tmp_path):
    script = os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "meshlab_scripts", "compare.py"
    )
    r = subprocess.run([sys.executable, script, "--list"], capture_output=True, text=True)
    assert r.returncode == 0 and "denoise" in r.stdout
    r = subprocess.run(
        [sys.executable, script, "defaults", sample_path("bone.ply"), "--out", str(tmp_path / "r")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "r" / "report.html").exists() and (tmp_path / "r" / "bone_render.png").exists()
