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
import csv
import io
import json
import os
import platform
import time

import numpy as np

from . import __version__
from . import design as _design
from .apply import filter as _apply
from .laplacian import Laplacian
from .meshes import bbox_diagonal, load_meshset, one_line, sample_mesh_path, write_atomic

SCRIPTS_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "meshlab_scripts")

# MeshLab's filters as the report runs them: pymeshlab name, parameters, .mlx
# script (same parameters, MeshLab's XML names) -- tests/test_mlx.py checks
# that the two agree.
MESHLAB_FILTERS = {
    "taubin": ("apply_coord_taubin_smoothing", {"lambda_": 0.5, "mu": -0.53, "stepsmoothnum": 10},
               "taubin.mlx"),
    "laplacian": ("apply_coord_laplacian_smoothing",
                  {"stepsmoothnum": 3, "boundary": True, "cotangentweight": True}, "laplacian.mlx"),
    "hc_laplacian": ("apply_coord_hc_laplacian_smoothing", {}, "hc_laplacian.mlx"),
    "two_step": ("apply_coord_two_steps_smoothing",
                 {"stepsmoothnum": 3, "normalthr": 60.0, "stepnormalnum": 20, "stepfitnum": 20},
                 "two_step.mlx"),
}
# pymeshlab parameter name -> the name in MeshLab's XML filter scripts
MLX_PARAM_NAMES = {"lambda_": "lambda", "mu": "mu", "stepsmoothnum": "stepSmoothNum",
                   "boundary": "Boundary", "cotangentweight": "cotangentWeight",
                   "normalthr": "normalThr", "stepnormalnum": "stepNormalNum",
                   "stepfitnum": "stepFitNum"}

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
        Method("ml_taubin", "MeshLab Taubin", "MeshLab",
               f"lambda={lam:g}, mu={mu:g}, steps={steps}", budget,
               "reference: defines k_pb and the mat-vec budget", taubin.response,
               "exact: ((1 - lam k)(1 - mu k))^steps"),
        Method("ml_laplacian", "MeshLab Laplacian", "MeshLab",
               f"steps={lap['stepsmoothnum']}, cotangent, 1D boundary", lap["stepsmoothnum"],
               "MeshLab defaults (no pass-band parameter)",
               lambda k: (1 - s6 * np.asarray(k)) ** lap["stepsmoothnum"],
               "model: (1 - 12k/13)^3 (umbrella weights, valence 6; cotangent weights differ)"),
        Method("ml_hc", "MeshLab HC Laplacian", "MeshLab", "one pass (no parameters)", 2,
               "MeshLab defaults (no parameters)",
               lambda k: 1 - np.asarray(k) + np.asarray(k) ** 2 / 2,
               "model: 1 - k + k^2/2 (uniform weights, closed mesh)"),
        Method("ml_two_step", "MeshLab two-step", "MeshLab",
               "steps=3, feature angle 60, normal steps 20, fit steps 20", None,
               "MeshLab defaults (non-linear, feature preserving)", None, "non-linear: none"),
        Method("ps_lambda_mu", "pysmooth lambda|mu", "pysmooth",
               f"lambda={lam:g}, mu={mu:g}, steps={steps}, MeshLab boundary rule", budget,
               "same parameters as MeshLab Taubin (must give the same mesh)", taubin.response,
               "exact"),
    ]
    win = _design.window(k_pb=k_pb, degree=budget, window="hamming", sigma="auto")
    out.append(Method("ps_window_same_cost", f"pysmooth Hamming N={budget}", "pysmooth",
                      f"k_pb={k_pb:.4f}, N={budget}, sigma={win.sigma:.3f}", budget,
                      "same k_pb, same number of mat-vecs", win.response, "exact"))
    target = stopband_max(taubin)
    eq = same_attenuation_degree(k_pb, target)
    if eq is not None and eq.degree != budget:
        out.append(Method("ps_window_same_attenuation", f"pysmooth Hamming N={eq.degree}", "pysmooth",
                          f"k_pb={k_pb:.4f}, N={eq.degree}, sigma={eq.sigma:.3f}", eq.degree,
                          f"same k_pb, same stop-band attenuation as Taubin "
                          f"(max |f| on [{K_SB:g}, 2] <= {target:.3g})", eq.response, "exact"))
    return out, {"k_pb": k_pb, "budget": budget, "taubin_stopband": target, "k_sb": K_SB,
                 "designs": {"taubin": taubin, "window": win, "window_eq": eq}}


# ------------------------------------------------------------------ running
def _measures(ms, layer, ref_id, clean_id):
    import pymeshlab

    ms.set_current_mesh(layer)
    g = ms.get_geometric_measures()
    row = {"volume": float(g.get("mesh_volume", np.nan)), "area": float(g["surface_area"])}
    for name, target in (("input", ref_id), ("clean", clean_id)):
        if target is None:
            continue
        h = ms.get_hausdorff_distance(sampledmesh=layer, targetmesh=target, samplevert=True,
                                      sampleface=False, maxdist=pymeshlab.PercentageValue(100))
        row[f"{name}_mean"], row[f"{name}_rms"], row[f"{name}_max"] = \
            float(h["mean"]), float(h["RMS"]), float(h["max"])
    return row


def compare_mesh(path, *, name=None, noise=0.0, seed=0, lam=0.5, mu=-0.53, steps=10,
                 log=lambda s: None):
    """Run every method on one mesh.  Returns a dict with the rows (numbers),
    the result vertex arrays (for pictures) and the MeshSet."""
    import pymeshlab
    from . import meshlab as psm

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
    ml_params["taubin"] = ("apply_coord_taubin_smoothing",
                           {"lambda_": lam, "mu": mu, "stepsmoothnum": steps}, "taubin.mlx")
    ml_key = {"ml_taubin": "taubin", "ml_laplacian": "laplacian", "ml_hc": "hc_laplacian",
              "ml_two_step": "two_step"}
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
                rows.append({"mesh": name, "method": m.label, "family": m.family,
                             "parameters": m.params, "matvecs": m.matvecs, "mapping": m.mapping,
                             "time_s": float("nan"), "volume_change_pct": float("nan"),
                             "area_change_pct": float("nan"), "error": one_line(exc)})
                for key in ("input_mean", "input_rms", "input_max") + (
                        ("clean_mean", "clean_rms", "clean_max") if clean_id is not None else ()):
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
            psm._write_signal(ms, Y, "coord")
        ms.current_mesh().set_label(m.label)
        row = {"mesh": name, "method": m.label, "family": m.family, "parameters": m.params,
               "matvecs": m.matvecs, "mapping": m.mapping, "time_s": elapsed}
        meas = _measures(ms, layer, ref_id, clean_id)
        row["volume_change_pct"] = 100.0 * (meas.pop("volume") - vol0) / abs(vol0) if vol0 else float("nan")
        row["area_change_pct"] = 100.0 * (meas.pop("area") - area0) / area0
        row.update(meas)
        rows.append(row)
        results[m.key] = Y
    ref = results["ml_taubin"]
    gap = float(np.abs(results["ps_lambda_mu"] - ref).max() / diag)
    return {"name": name, "path": path, "ms": ms, "ref_id": ref_id, "V_input": X, "V_clean": V0,
            "F": F, "diag": diag, "rows": rows, "results": results, "methods": meths,
            "mapping": mapping, "lambda_mu_gap": gap, "noise": noise, "seed": seed,
            "n_vertices": len(V0), "n_faces": len(F), "volume0": vol0, "area0": area0}


# ------------------------------------------------------------------ output
FIELDS = ["mesh", "method", "family", "parameters", "matvecs", "mapping", "time_s",
          "volume_change_pct", "area_change_pct", "input_mean", "input_rms", "input_max",
          "clean_mean", "clean_rms", "clean_max", "error"]


def write_csv(rows, path):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=FIELDS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k, "")) for k in FIELDS})
    write_atomic(path, buf.getvalue())


def plot_transfer_functions(meths, mapping, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .meshes import savefig_atomic

    k = np.linspace(0, 2, 1001)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), dpi=110)
    styles = {"ml_taubin": dict(color="tab:red", lw=2.2), "ml_laplacian": dict(color="tab:orange", ls="--"),
              "ml_hc": dict(color="tab:purple", ls="--"), "ps_lambda_mu": dict(color="k", ls=":", lw=1.2),
              "ps_window_same_cost": dict(color="tab:blue", lw=1.8),
              "ps_window_same_attenuation": dict(color="tab:green", lw=1.5)}
    for ax, db in zip(axes, (False, True)):
        for m in meths:
            if m.response is None:
                continue
            f = np.asarray(m.response(k), dtype=float)
            y = 20 * np.log10(np.maximum(np.abs(f), 1e-8)) if db else f
            label = m.label + (" (model)" if m.tf_note.startswith("model") else "")
            ax.plot(k, y, label=label, **styles.get(m.key, {}))
        ax.axvline(mapping["k_pb"], color="0.4", lw=0.8, ls=":")
        ax.axvline(mapping["k_sb"], color="0.7", lw=0.8, ls=":")
        ax.set_xlim(0, 2)
        ax.set_xlabel("k (eigenvalue of the uniform Laplacian)")
        ax.grid(alpha=0.3)
        if db:
            ax.set_ylim(-120, 10)
            ax.set_ylabel("|f(k)| [dB]")
            ax.set_title("magnitude, dB", fontsize=10)
        else:
            ax.set_ylim(-0.25, 1.1)
            ax.set_ylabel("f(k)")
            ax.set_title(f"transfer functions (k_pb = {mapping['k_pb']:.4f}, k_sb = {mapping['k_sb']:g})",
                         fontsize=10)
            ax.legend(fontsize=7.5, loc="upper right")
    fig.tight_layout()
    savefig_atomic(fig, path)
    plt.close(fig)


def render_mesh_results(res, path, *, target_faces=6000):
    from .render import picture_topology, render_grid

    idx, Fd = picture_topology(res["ms"], res["ref_id"], target_faces)
    X = res["V_input"]
    take = (lambda A: A) if idx is None else (lambda A: A[idx])
    panels = [("input" + (" (noisy)" if res["noise"] else ""), take(X), Fd, None)]
    disp_all = []
    for m in res["methods"]:
        Y = res["results"][m.key]
        if Y is None:
            continue
        disp = np.linalg.norm(Y - X, axis=1) / res["diag"] * 1e3
        disp_all.append(disp)
        panels.append((m.label, take(Y), Fd, take(disp)))
    vmax = float(np.percentile(np.concatenate(disp_all), 99)) or 1.0
    render_grid(panels, path, vmax=vmax, label="displacement from the input",
                unit=" [10^-3 of bbox diagonal]")


def _fmt(x, spec):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    return format(x, spec)


def _best(rows, key, *, absolute=False):
    vals = [(abs(r[key]) if absolute else r[key]) for r in rows if r.get(key) is not None
            and np.isfinite(r[key])]
    return min(vals) if vals else None


def meshlab_wins(res):
    """Statements, computed from the numbers, where a MeshLab filter beats
    every pysmooth method (and by how much)."""
    rows = [r for r in res["rows"] if not r.get("error")]
    ps = [r for r in rows if r["family"] == "pysmooth"]
    ml = [r for r in rows if r["family"] == "MeshLab"]
    out = []
    checks = [("time_s", "wall time", False, "{:.3g} s"),
              ("volume_change_pct", "volume change", True, "{:+.3g} %"),
              ("area_change_pct", "area change", True, "{:+.3g} %"),
              ("input_mean", "mean distance to the input (how little the shape changed)", False, "{:.3g}"),
              ("clean_rms", "RMS distance to the clean mesh", False, "{:.3g}"),
              ("clean_max", "max distance to the clean mesh", False, "{:.3g}")]
    for key, what, absolute, fmt in checks:
        if not rows or rows[0].get(key) is None:
            continue
        if key == "input_mean" and res["noise"]:
            continue  # moving little from a noisy input is not a virtue
        val = (lambda r: abs(r[key])) if absolute else (lambda r: r[key])
        best_ps = min(val(r) for r in ps)
        winners = [r for r in ml if val(r) < best_ps]
        for r in sorted(winners, key=val):
            out.append(f"{r['method']}: {what} {fmt.format(r[key])} (best pysmooth: "
                       f"{fmt.format(min(ps, key=val)[key])}, {min(ps, key=val)['method']})")
    return out


CSS = """
body{font:15px/1.5 -apple-system,"Segoe UI",Helvetica,Arial,sans-serif;color:#222;max-width:1180px;
margin:24px auto;padding:0 20px}
h1{font-size:26px;margin:0 0 4px}h2{font-size:20px;margin:32px 0 8px;border-bottom:1px solid #ddd;
padding-bottom:4px}h3{font-size:16px;margin:20px 0 6px}
.sub{color:#666;margin:0 0 16px}
table{border-collapse:collapse;margin:8px 0 12px;font-size:13px}
th,td{border:1px solid #ddd;padding:4px 8px;text-align:right;vertical-align:top}
th{background:#f4f4f4;text-align:center}td.l{text-align:left}
tr.MeshLab td:first-child{border-left:4px solid #d9534f}tr.pysmooth td:first-child{border-left:4px solid #337ab7}
td.best{font-weight:700;background:#eaf6ea}
img{max-width:100%;border:1px solid #eee}
.note{background:#fafafa;border-left:4px solid #bbb;padding:6px 12px;margin:10px 0}
ul{margin:6px 0 10px}code{background:#f3f3f3;padding:0 3px}
"""


def _img(dirpath, name, alt):
    import base64

    with open(os.path.join(dirpath, name), "rb") as fh:
        data = base64.b64encode(fh.read()).decode("ascii")
    return f'<img alt="{alt}" src="data:image/png;base64,{data}"><br><small>{name}</small>'


def _esc(s):
    import html

    return html.escape(str(s))


def write_html(outdir, reports, mapping, meths, settings, pictures):
    p = []
    p.append(f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
             f"<title>pysmooth vs MeshLab smoothing</title><style>{CSS}</style></head><body>")
    p.append("<h1>pysmooth vs MeshLab's smoothing filters</h1>")
    p.append(f"<p class='sub'>pysmooth {__version__}, pymeshlab {settings['pymeshlab']}, "
             f"Python {platform.python_version()}, {os.cpu_count()} cores; "
             f"{len(reports)} mesh(es); noise {settings['noise']:g} of the bounding-box diagonal"
             f"{' (seed %d)' % settings['seed'] if settings['noise'] else ''}.</p>")
    p.append("<h2>How parameters were mapped</h2>")
    p.append(f"<p>The pass-band is the one of MeshLab's Taubin filter, <code>k_pb = 1/lambda + 1/mu = "
             f"{mapping['k_pb']:.4f}</code>, and its cost, <b>{mapping['budget']} mat-vecs</b>, is the "
             f"budget. pysmooth's Hamming window runs at the same k_pb twice: with the <b>same number of "
             f"mat-vecs</b>, and with the lowest degree that reaches the <b>same stop-band "
             f"attenuation</b> as Taubin (max |f| on [{mapping['k_sb']:g}, 2] &le; "
             f"{mapping['taubin_stopband']:.3g}). MeshLab's Laplacian, HC Laplacian and two-step "
             f"filters have no pass-band parameter and run at MeshLab's defaults (the "
             f"<code>meshlab_scripts/*.mlx</code> files).</p>")
    p.append("<table><tr><th>method</th><th>parameters</th><th>mat-vecs</th><th>mapping</th>"
             "<th>transfer function</th></tr>")
    for m in meths:
        p.append(f"<tr class='{m.family}'><td class='l'>{_esc(m.label)}</td><td class='l'>{_esc(m.params)}</td>"
                 f"<td>{'–' if m.matvecs is None else m.matvecs}</td><td class='l'>{_esc(m.mapping)}</td>"
                 f"<td class='l'>{_esc(m.tf_note)}</td></tr>")
    p.append("</table>")
    p.append("<h2>Transfer functions</h2>")
    p.append(_img(outdir, "transfer_functions.png", "transfer functions"))
    p.append("<p class='note'>Curves marked <i>model</i> are derived for uniform (umbrella) weights "
             "on a closed mesh and checked against pymeshlab on a sphere; MeshLab's Laplacian runs with "
             "cotangent weights here, so its curve is indicative only. Two-step smoothing is non-linear "
             "and has no transfer function.</p>")
    for res in reports:
        p.append(f"<h2>{_esc(res['name'])}</h2>")
        p.append(f"<p class='sub'>{res['n_vertices']} vertices, {res['n_faces']} faces, "
                 f"bounding-box diagonal {res['diag']:.4g}; pysmooth lambda|mu vs MeshLab Taubin: max "
                 f"difference {res['lambda_mu_gap']:.1e} of the diagonal.</p>")
        noisy = res["noise"] > 0
        cols = [("time_s", "time [s]", ".3f", False), ("volume_change_pct", "volume %", "+.3f", True),
                ("area_change_pct", "area %", "+.3f", True),
                ("input_mean", "to input: mean", ".3f", None), ("input_rms", "RMS", ".3f", None),
                ("input_max", "max", ".3f", None)]
        if noisy:
            cols += [("clean_mean", "to clean: mean", ".3f", False), ("clean_rms", "RMS", ".3f", False),
                     ("clean_max", "max", ".3f", False)]
        p.append("<table><tr><th>method</th><th>mat-vecs</th>" +
                 "".join(f"<th>{c[1]}</th>" for c in cols) + "</tr>")
        scaled = []
        for r in res["rows"]:
            s = dict(r)
            for key in ("input_mean", "input_rms", "input_max", "clean_mean", "clean_rms", "clean_max"):
                if s.get(key) is not None:
                    s[key] = s[key] / res["diag"] * 1e3
            scaled.append(s)
        best = {c[0]: _best(scaled, c[0], absolute=c[3]) for c in cols if c[3] is not None}
        for s in scaled:
            if s.get("error"):
                p.append(f"<tr class='{s['family']}'><td class='l'>{_esc(s['method'])}</td>"
                         f"<td>{'–' if s['matvecs'] is None else s['matvecs']}</td>"
                         f"<td class='l' colspan='{len(cols)}'>failed in pymeshlab: {_esc(s['error'])}</td></tr>")
                continue
            cells = []
            for key, _, spec, absolute in cols:
                v = s.get(key)
                mark = key in best and v is not None and best[key] is not None and \
                    np.isclose(abs(v) if absolute else v, best[key], rtol=1e-9, atol=0)
                cells.append(f"<td{' class=best' if mark else ''}>{_fmt(v, spec)}</td>")
            p.append(f"<tr class='{s['family']}'><td class='l'>{_esc(s['method'])}</td>"
                     f"<td>{'–' if s['matvecs'] is None else s['matvecs']}</td>{''.join(cells)}</tr>")
        p.append("</table>")
        p.append("<p><small>Distances are one-sided Hausdorff distances (pymeshlab "
                 "<code>get_hausdorff_distance</code>, result vertices to the reference surface) in "
                 "units of 10<sup>-3</sup> of the bounding-box diagonal. Volume and area from "
                 "<code>get_geometric_measures</code>, relative to the "
                 f"{'clean mesh (before noise)' if noisy else 'input'}. Time: MeshLab's filter call; pysmooth's "
                 "operator build + filter (write-back to MeshLab excluded). Bold: best in column "
                 "(for distances to the input, smaller is not better, so none is marked).</small></p>")
        wins = meshlab_wins(res)
        p.append("<h3>Where MeshLab's filters win</h3>")
        if wins:
            p.append("<ul>" + "".join(f"<li>{_esc(w)}</li>" for w in wins) + "</ul>")
        else:
            p.append("<p>On this mesh no MeshLab filter beats the best pysmooth method on time, volume, "
                     "area or error.</p>")
        p.append("<p class='note'>Not measured here but true: MeshLab's two-step filter is feature "
                 "preserving (it keeps creases sharper than about 60 degrees), which no linear filter of "
                 "the Laplacian does; HC Laplacian and Laplacian need no choice of pass-band.</p>")
        if res["name"] in pictures:
            p.append(_img(outdir, pictures[res["name"]], f"renderings of {res['name']}"))
    p.append("<h2>Files</h2><ul><li><a href='results.csv'>results.csv</a> and "
             "<a href='results.json'>results.json</a>: every number above, distances in mesh units</li>"
             "<li>PNG plots beside this page (also embedded)</li></ul>")
    p.append("</body></html>")
    write_atomic(os.path.join(outdir, "report.html"), "\n".join(p))


def _slug(text):
    keep = "".join(c if c.isalnum() else "_" for c in text)
    return keep.strip("_") or "mesh"


def compare(paths, outdir, *, noise=0.0, seed=0, lam=0.5, mu=-0.53, steps=10, render=True,
            render_faces=6000, log=lambda s: None):
    """Run the comparison on ``paths`` and write ``outdir/report.html``,
    ``transfer_functions.png``, ``<mesh>_render.png``, ``results.csv`` and
    ``results.json``.  Returns the rows."""
    import pymeshlab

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
        base = _slug(os.path.splitext(os.path.basename(pth))[0])
        name, i = base, 2
        while name in names:
            name, i = f"{base}_{i}", i + 1
        names.add(name)
        log(f"{name}: {pth}")
        reports.append(compare_mesh(pth, name=name, noise=noise, seed=seed, lam=lam, mu=mu,
                                    steps=steps, log=log))
    os.makedirs(outdir, exist_ok=True)
    plot_transfer_functions(meths, mapping, os.path.join(outdir, "transfer_functions.png"))
    pictures = {}
    if render:
        for res in reports:
            log(f"rendering {res['name']}")
            pictures[res["name"]] = f"{res['name']}_render.png"
            render_mesh_results(res, os.path.join(outdir, pictures[res["name"]]), target_faces=render_faces)
    rows = [r for res in reports for r in res["rows"]]
    write_csv(rows, os.path.join(outdir, "results.csv"))
    settings = {"noise": noise, "seed": seed, "lam": lam, "mu": mu, "steps": steps,
                "pymeshlab": getattr(pymeshlab, "__version__", "") or _pymeshlab_version()}
    doc = {"settings": settings, "k_pb": mapping["k_pb"], "matvec_budget": mapping["budget"],
           "k_sb": mapping["k_sb"], "taubin_stopband_max": mapping["taubin_stopband"],
           "meshes": [{"name": r["name"], "path": r["path"], "vertices": r["n_vertices"],
                       "faces": r["n_faces"], "bbox_diagonal": r["diag"],
                       "lambda_mu_vs_meshlab_max_diff": r["lambda_mu_gap"],
                       "meshlab_wins": meshlab_wins(r)} for r in reports],
           "rows": rows}
    write_atomic(os.path.join(outdir, "results.json"), json.dumps(doc, indent=1, default=float))
    write_html(outdir, reports, mapping, meths, settings, pictures)
    return rows


def _pymeshlab_version():
    try:
        from importlib.metadata import version

        return version("pymeshlab")
    except Exception:
        return "?"


def text_table(rows):
    """The numbers as a plain-text table (distances in 1e-3 of the bbox
    diagonal are in the HTML; here in mesh units)."""
    head = f"{'mesh':10s} {'method':28s} {'mv':>4s} {'time s':>7s} {'vol %':>8s} {'area %':>8s} " \
           f"{'in.mean':>9s} {'in.max':>9s}"
    noisy = rows and rows[0].get("clean_rms") is not None
    if noisy:
        head += f" {'cl.mean':>9s} {'cl.rms':>9s} {'cl.max':>9s}"
    lines = [head]
    for r in rows:
        if r.get("error"):
            lines.append(f"{r['mesh'][:10]:10s} {r['method'][:28]:28s} failed: {r['error']}")
            continue
        line = (f"{r['mesh'][:10]:10s} {r['method'][:28]:28s} {_fmt(r['matvecs'], 'd') if r['matvecs'] else '–':>4s} "
                f"{r['time_s']:7.3f} {r['volume_change_pct']:+8.3f} {r['area_change_pct']:+8.3f} "
                f"{r['input_mean']:9.2e} {r['input_max']:9.2e}")
        if noisy:
            line += f" {r['clean_mean']:9.2e} {r['clean_rms']:9.2e} {r['clean_max']:9.2e}"
        lines.append(line)
    return "\n".join(lines)


def run_compare(args):
    """``pysmooth compare`` (see cli.py)."""
    import sys

    quiet = getattr(args, "quiet", False)

    def log(s):
        if not quiet:
            print(s, file=sys.stderr, flush=True)

    rows = compare(list(args.meshes), args.out, noise=args.noise, seed=args.seed, lam=args.lam,
                   mu=args.mu, steps=args.steps, render=not args.no_render,
                   render_faces=args.render_faces, log=log)
    if not quiet:
        print(text_table(rows))
        print(f"report: {os.path.join(args.out, 'report.html')}")
    return 0
