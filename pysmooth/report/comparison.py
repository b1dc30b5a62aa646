"""The comparison report: MeshLab's own smoothing filters (through pymeshlab)
and pysmooth's designs on the same meshes, with the parameter mapping
stated, measured with MeshLab's own measures, written as HTML + PNG + CSV +
JSON (``pysmooth compare``).

Parameter mapping (the report states it too):

- The pass-band is MeshLab's Taubin ``k_pb = 1/lam + 1/mu`` (0.1132 for the
  defaults) and the budget is its number of mat-vecs, ``2 * steps``.
- pysmooth lambda|mu runs the same lam, mu, steps with MeshLab's boundary
  rule (a check: the result must equal MeshLab's to rounding).
- pysmooth's Hamming window runs at the same k_pb twice: with the **same
  number of mat-vecs**, and with the **lowest degree whose stop-band
  attenuation** (max |f| on ``[k_sb, 2]``, ``k_sb = 0.5``) is at least
  Taubin's.
- MeshLab's Laplacian, HC Laplacian and two-step filters have no pass-band
  parameter; they run at MeshLab's defaults (the ``meshlab_scripts/*.mlx``
  parameters), which is how people use them.
"""

import json
import os
import time

import numpy as np

from .. import design as _design
from .._core.optional import require
from ..analysis import bbox_diagonal
from ..apply import filter as _apply
from ..files import load_meshset, one_line, sample_mesh_path, write_atomic
from ..operator import Laplacian
from .html import meshlab_outcomes, meshlab_wins, slug, write_csv, write_html
from .plots import plot_transfer_functions
from .render import picture_topology, render_mesh_results
from .viewer import viewer_data, viewer_html

# MeshLab's filters as the report runs them: pymeshlab name, parameters, .mlx
# script (same parameters, MeshLab's XML names) -- tests/test_mlx.py checks
# that the two agree.
MESHLAB_FILTERS = {
    "taubin": (
        "apply_coord_taubin_smoothing",
        {"lambda_": 0.5, "mu": -0.53, "stepsmoothnum": 10},
        "taubin.mlx",
    ),
    "laplacian": (
        "apply_coord_laplacian_smoothing",
        {"stepsmoothnum": 3, "boundary": True, "cotangentweight": True},
        "laplacian.mlx",
    ),
    "hc_laplacian": ("apply_coord_hc_laplacian_smoothing", {}, "hc_laplacian.mlx"),
    "two_step": (
        "apply_coord_two_steps_smoothing",
        {"stepsmoothnum": 3, "normalthr": 60.0, "stepnormalnum": 20, "stepfitnum": 20},
        "two_step.mlx",
    ),
}
# pymeshlab parameter name -> the name in MeshLab's XML filter scripts
MLX_PARAM_NAMES = {
    "lambda_": "lambda",
    "mu": "mu",
    "stepsmoothnum": "stepSmoothNum",
    "boundary": "Boundary",
    "cotangentweight": "cotangentWeight",
    "normalthr": "normalThr",
    "stepnormalnum": "stepNormalNum",
    "stepfitnum": "stepFitNum",
}

K_SB = 0.5  # start of the stop band for the "same attenuation" mapping


class Method:
    """One row of the report."""

    def __init__(self, key, label, family, params, matvecs, mapping, response=None, tf_note=""):
        self.key, self.label, self.family = key, label, family
        self.params, self.matvecs, self.mapping = params, matvecs, mapping
        self.response, self.tf_note = response, tf_note


def stopband_max(d, k_sb=K_SB, kmax=2.0):
    k = np.linspace(k_sb, kmax, 4001)
    return float(np.max(np.abs(d.response(k))))


def same_attenuation_degree(k_pb, target, *, window="hamming", max_degree=200):
    """Lowest degree N of a window design at k_pb whose max |f| on
    [K_SB, 2] is at most ``target``."""
    for n in range(2, max_degree + 1):
        d = _design.window(k_pb=k_pb, degree=n, window=window, sigma="auto")
        if stopband_max(d) <= target:
            return d
    return None


def methods(lam=0.5, mu=-0.53, steps=10):
    """The methods of the report, with the parameter mapping."""
    taubin = _design.taubin(lam=lam, mu=mu, steps=steps)
    k_pb, budget = taubin.k_pb, taubin.degree
    lap = MESHLAB_FILTERS["laplacian"][1]
    s6 = 12.0 / 13.0  # MeshLab's Laplacian averages a vertex with its neighbours: 2v/(2v+1), v = 6
    out = [
        Method(
            "ml_taubin",
            "MeshLab Taubin",
            "MeshLab",
            f"lambda={lam:g}, mu={mu:g}, steps={steps}",
            budget,
            "reference: defines k_pb and the mat-vec budget",
            taubin.response,
            "exact: ((1 - lam k)(1 - mu k))^steps",
        ),
        Method(
            "ml_laplacian",
            "MeshLab Laplacian",
            "MeshLab",
            f"steps={lap['stepsmoothnum']}, cotangent, 1D boundary",
            lap["stepsmoothnum"],
            "MeshLab defaults (no pass-band parameter)",
            lambda k: (1 - s6 * np.asarray(k)) ** lap["stepsmoothnum"],
            "model: (1 - 12k/13)^3 (umbrella weights, valence 6; cotangent weights differ)",
        ),
        Method(
            "ml_hc",
            "MeshLab HC Laplacian",
            "MeshLab",
            "one pass (no parameters)",
            2,
            "MeshLab defaults (no parameters)",
            lambda k: 1 - np.asarray(k) + np.asarray(k) ** 2 / 2,
            "model: 1 - k + k^2/2 (uniform weights, closed mesh)",
        ),
        Method(
            "ml_two_step",
            "MeshLab two-step",
            "MeshLab",
            "steps=3, feature angle 60, normal steps 20, fit steps 20",
            None,
            "MeshLab defaults (non-linear, feature preserving)",
            None,
            "non-linear: none",
        ),
        Method(
            "ps_lambda_mu",
            "pysmooth lambda|mu",
            "pysmooth",
            f"lambda={lam:g}, mu={mu:g}, steps={steps}, MeshLab boundary rule",
            budget,
            "same parameters as MeshLab Taubin (must give the same mesh)",
            taubin.response,
            "exact",
        ),
    ]
    win = _design.window(k_pb=k_pb, degree=budget, window="hamming", sigma="auto")
    out.append(
        Method(
            "ps_window_same_cost",
            f"pysmooth Hamming N={budget}",
            "pysmooth",
            f"k_pb={k_pb:.4f}, N={budget}, sigma={win.sigma:.3f}",
            budget,
            "same k_pb, same number of mat-vecs",
            win.response,
            "exact",
        )
    )
    target = stopband_max(taubin)
    eq = same_attenuation_degree(k_pb, target)
    if eq is not None and eq.degree != budget:
        out.append(
            Method(
                "ps_window_same_attenuation",
                f"pysmooth Hamming N={eq.degree}",
                "pysmooth",
                f"k_pb={k_pb:.4f}, N={eq.degree}, sigma={eq.sigma:.3f}",
                eq.degree,
                f"same k_pb, same stop-band attenuation as Taubin (max |f| on [{K_SB:g}, 2] <= {target:.3g})",
                eq.response,
                "exact",
            )
        )
    return out, {
        "k_pb": k_pb,
        "budget": budget,
        "taubin_stopband": target,
        "k_sb": K_SB,
        "designs": {"taubin": taubin, "window": win, "window_eq": eq},
    }


# ------------------------------------------------------------------ running
def _measures(ms, layer, ref_id, clean_id):
    pymeshlab = require("pymeshlab", "meshlab")

    ms.set_current_mesh(layer)
    g = ms.get_geometric_measures()
    row = {"volume": float(g.get("mesh_volume", np.nan)), "area": float(g["surface_area"])}
    for name, target in (("input", ref_id), ("clean", clean_id)):
        if target is None:
            continue
        h = ms.get_hausdorff_distance(
            sampledmesh=layer,
            targetmesh=target,
            samplevert=True,
            sampleface=False,
            maxdist=pymeshlab.PercentageValue(100),
        )
        row[f"{name}_mean"], row[f"{name}_rms"], row[f"{name}_max"] = (
            float(h["mean"]),
            float(h["RMS"]),
            float(h["max"]),
        )
    return row


def compare_mesh(path, *, name=None, noise=0.0, seed=0, lam=0.5, mu=-0.53, steps=10, log=lambda s: None):
    """Run every method on one mesh.  Returns a dict with the rows (numbers),
    the result vertex arrays (for pictures) and the MeshSet."""
    pymeshlab = require("pymeshlab", "meshlab")

    from ..meshlab.layers import write_signal

    ms = load_meshset(path)
    if not ms.current_mesh().is_compact():
        ms.current_mesh().compact()
    mesh = ms.current_mesh()
    V0, F = mesh.vertex_matrix().copy(), mesh.face_matrix().copy()
    if len(F) == 0:
        raise ValueError(f"{path}: the report needs a triangle mesh (it has no faces)")
    diag = bbox_diagonal(V0)
    clean_id = None
    ref_id = ms.current_mesh_id()
    X = V0
    if noise:
        if not noise > 0:
            raise ValueError(f"--noise must be > 0, got {noise}")
        rng = np.random.default_rng(seed)
        X = V0 + rng.normal(scale=noise * diag, size=V0.shape)
        clean_id = ref_id
        ms.add_mesh(pymeshlab.Mesh(X, F), "noisy")
        ref_id = ms.current_mesh_id()
    ms.set_current_mesh(ref_id if clean_id is None else clean_id)  # volume/area: vs the clean mesh
    g0 = ms.get_geometric_measures()
    ms.set_current_mesh(ref_id)
    vol0, area0 = float(g0.get("mesh_volume", np.nan)), float(g0["surface_area"])
    meths, mapping = methods(lam, mu, steps)
    ml_params = dict(MESHLAB_FILTERS)
    ml_params["taubin"] = (
        "apply_coord_taubin_smoothing",
        {"lambda_": lam, "mu": mu, "stepsmoothnum": steps},
        "taubin.mlx",
    )
    ml_key = {
        "ml_taubin": "taubin",
        "ml_laplacian": "laplacian",
        "ml_hc": "hc_laplacian",
        "ml_two_step": "two_step",
    }
    rows, results = [], {}
    for m in meths:
        log(f"  {m.label}")
        ms.set_current_mesh(ref_id)
        ms.generate_copy_of_current_mesh()
        if not ms.current_mesh().is_compact():
            ms.current_mesh().compact()
        layer = ms.current_mesh_id()
        if m.family == "MeshLab":
            fname, params, _ = ml_params[ml_key[m.key]]
            t0 = time.perf_counter()
            try:
                getattr(ms, fname)(**params)
            except pymeshlab.PyMeshLabException as exc:  # reported, not hidden
                ms.delete_current_mesh()
                rows.append(
                    {
                        "mesh": name,
                        "method": m.label,
                        "family": m.family,
                        "parameters": m.params,
                        "matvecs": m.matvecs,
                        "mapping": m.mapping,
                        "time_s": float("nan"),
                        "volume_change_pct": float("nan"),
                        "area_change_pct": float("nan"),
                        "error": one_line(exc),
                    }
                )
                for key in ("input_mean", "input_rms", "input_max") + (
                    ("clean_mean", "clean_rms", "clean_max") if clean_id is not None else ()
                ):
                    rows[-1][key] = float("nan")
                results[m.key] = None
                log(f"    failed: {one_line(exc)}")
                continue
            elapsed = time.perf_counter() - t0
            Y = ms.current_mesh().vertex_matrix().copy()
        else:
            if m.key == "ps_lambda_mu":
                d, boundary = mapping["designs"]["taubin"], "meshlab"
            elif m.key == "ps_window_same_cost":
                d, boundary = mapping["designs"]["window"], "graph"
            else:
                d, boundary = mapping["designs"]["window_eq"], "graph"
            t0 = time.perf_counter()
            L = Laplacian.from_mesh(X, F, boundary=boundary)
            Y = _apply(L, X, d)
            elapsed = time.perf_counter() - t0
            write_signal(ms, Y, "coord")
        ms.current_mesh().set_label(m.label)
        row = {
            "mesh": name,
            "method": m.label,
            "family": m.family,
            "parameters": m.params,
            "matvecs": m.matvecs,
            "mapping": m.mapping,
            "time_s": elapsed,
        }
        meas = _measures(ms, layer, ref_id, clean_id)
        row["volume_change_pct"] = 100.0 * (meas.pop("volume") - vol0) / abs(vol0) if vol0 else float("nan")
        row["area_change_pct"] = 100.0 * (meas.pop("area") - area0) / area0
        row.update(meas)
        rows.append(row)
        results[m.key] = Y
    ref = results["ml_taubin"]
    gap = float(np.abs(results["ps_lambda_mu"] - ref).max() / diag)
    return {
        "name": name,
        "path": path,
        "ms": ms,
        "ref_id": ref_id,
        "V_input": X,
        "V_clean": V0,
        "F": F,
        "diag": diag,
        "rows": rows,
        "results": results,
        "methods": meths,
        "mapping": mapping,
        "lambda_mu_gap": gap,
        "noise": noise,
        "seed": seed,
        "n_vertices": len(V0),
        "n_faces": len(F),
        "volume0": vol0,
        "area0": area0,
    }


def compare(
    paths,
    outdir,
    *,
    noise=0.0,
    seed=0,
    lam=0.5,
    mu=-0.53,
    steps=10,
    render=True,
    render_faces=6000,
    log=lambda s: None,
):
    """Run the comparison on ``paths`` and write ``outdir/report.html``,
    ``transfer_functions.png``, ``<mesh>_render.png``, ``results.csv`` and
    ``results.json``.  ``render=False`` leaves out the pictures and the
    interactive 3D view; ``render_faces`` is the size of the decimated copy
    they use for the displacement pictures and the 3D view (the shaded
    pictures use the full mesh up to ``render.SHADED_MAX_FACES`` faces).
    Returns the rows."""
    pymeshlab = require("pymeshlab", "meshlab")

    if not paths:
        paths = [sample_mesh_path("bunny.obj")]
    for pth in paths:  # fail before any work
        if not os.path.isfile(pth):
            raise FileNotFoundError(f"no such mesh file: {pth}")
    if noise < 0 or not np.isfinite(noise):
        raise ValueError(f"--noise must be >= 0, got {noise}")
    meths, mapping = methods(lam, mu, steps)  # validates lam, mu, steps
    if os.path.exists(outdir) and not os.path.isdir(outdir):
        raise OSError(f"cannot write the report to {outdir}: it is not a directory")
    parent = os.path.dirname(os.path.abspath(outdir))
    if not os.path.isdir(parent):
        raise OSError(f"cannot write the report to {outdir}: directory {parent} does not exist")
    reports, names = [], set()
    for pth in paths:
        base = slug(os.path.splitext(os.path.basename(pth))[0])
        name, i = base, 2
        while name in names:
            name, i = f"{base}_{i}", i + 1
        names.add(name)
        log(f"{name}: {pth}")
        reports.append(
            compare_mesh(pth, name=name, noise=noise, seed=seed, lam=lam, mu=mu, steps=steps, log=log)
        )
    os.makedirs(outdir, exist_ok=True)
    plot_transfer_functions(meths, mapping, os.path.join(outdir, "transfer_functions.png"))
    pictures, viewers = {}, {}
    if render:
        for res in reports:
            log(f"rendering {res['name']}")
            topology = picture_topology(res["ms"], res["ref_id"], render_faces)
            pictures[res["name"]] = f"{res['name']}_render.png"
            render_mesh_results(
                res, os.path.join(outdir, pictures[res["name"]]), target_faces=render_faces, topology=topology
            )
            viewers[res["name"]] = viewer_html(viewer_data(res, topology))
    rows = [r for res in reports for r in res["rows"]]
    write_csv(rows, os.path.join(outdir, "results.csv"))
    settings = {
        "noise": noise,
        "seed": seed,
        "lam": lam,
        "mu": mu,
        "steps": steps,
        "pymeshlab": getattr(pymeshlab, "__version__", "") or _pymeshlab_version(),
    }
    doc = {
        "settings": settings,
        "k_pb": mapping["k_pb"],
        "matvec_budget": mapping["budget"],
        "k_sb": mapping["k_sb"],
        "taubin_stopband_max": mapping["taubin_stopband"],
        "meshes": [
            {
                "name": r["name"],
                "path": r["path"],
                "vertices": r["n_vertices"],
                "faces": r["n_faces"],
                "bbox_diagonal": r["diag"],
                "lambda_mu_vs_meshlab_max_diff": r["lambda_mu_gap"],
                "meshlab_wins": meshlab_wins(r),
                "meshlab_ties": meshlab_outcomes(r)["ties"],
            }
            for r in reports
        ],
        "rows": rows,
    }
    write_atomic(os.path.join(outdir, "results.json"), json.dumps(doc, indent=1, default=float))
    write_html(outdir, reports, mapping, meths, settings, pictures, viewers)
    return rows


def _pymeshlab_version():
    try:
        from importlib.metadata import version

        return version("pymeshlab")
    except Exception:
        return "?"
