"""The report's output files: the HTML page, the CSV of every number, and
the plain-text table printed by ``pysmooth compare``."""

import csv
import io
import os
import platform

import numpy as np

from .._version import __version__
from ..files import write_atomic

# ------------------------------------------------------------------ output
FIELDS = [
    "mesh",
    "method",
    "family",
    "parameters",
    "matvecs",
    "mapping",
    "time_s",
    "volume_change_pct",
    "area_change_pct",
    "input_mean",
    "input_rms",
    "input_max",
    "clean_mean",
    "clean_rms",
    "clean_max",
    "error",
]


def write_csv(rows, path):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=FIELDS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k, "")) for k in FIELDS})
    write_atomic(path, buf.getvalue())


def _fmt(x, spec):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "–"
    return format(x, spec)


def _best(rows, key, *, absolute=False):
    vals = [
        (abs(r[key]) if absolute else r[key]) for r in rows if r.get(key) is not None and np.isfinite(r[key])
    ]
    return min(vals) if vals else None


# ------------------------------------------------------------------ ties
# Two numbers of the report are equal -- a tie, neither wins -- when they
# differ by no more than the measurement's resolution:
#
# - wall time: 10 % of the larger time, and at least 1 ms (one run of each
#   method: times of repeated runs scatter by about that much);
# - everything else (volume and area change in %, distances in 1e-3 of the
#   bounding-box diagonal, the units of the HTML table): 1e-3 relative, and
#   at least half the last digit the table prints (0.0005), so that two
#   values that print alike are never ranked.
TIME_RESOLUTION = (0.10, 1e-3)
VALUE_RESOLUTION = (1e-3, 5e-4)
RESOLUTION_TEXT = (
    "equal within the resolution of the measurement: 10 % or 1 ms for the wall time; 10<sup>-3</sup> "
    "relative or half the last printed digit (0.0005) for the other columns"
)
DISTANCE_KEYS = ("input_mean", "input_rms", "input_max", "clean_mean", "clean_rms", "clean_max")


def resolution(key, a, b):
    """The largest difference between ``a`` and ``b`` (values of column
    ``key`` in the units of the HTML table) that is a tie."""
    rel, floor = TIME_RESOLUTION if key == "time_s" else VALUE_RESOLUTION
    return max(rel * max(abs(a), abs(b)), floor)


def tied(key, a, b):
    """Whether ``a`` and ``b`` are equal within ``resolution``."""
    return abs(a - b) <= resolution(key, a, b)


def table_units(key, value, diag):
    """A row's value in the units of the HTML table (distances in 1e-3 of
    the bounding-box diagonal ``diag``; the other columns as they are)."""
    return value / diag * 1e3 if key in DISTANCE_KEYS else value


def _is_best(best, key, v, absolute):
    """Whether value ``v`` of column ``key`` ties with the column's best
    (``best``: column -> best value, None when the column is not ranked)."""
    if best.get(key) is None or v is None or not np.isfinite(v):
        return False
    return tied(key, abs(v) if absolute else v, best[key])


def meshlab_outcomes(res):
    """Where a MeshLab filter beats every pysmooth method (``"wins"``), and
    where it equals the best pysmooth method within the measurement's
    resolution (``"ties"``, not wins), as sentences computed from the
    numbers."""
    rows = [r for r in res["rows"] if not r.get("error")]
    ps = [r for r in rows if r["family"] == "pysmooth"]
    ml = [r for r in rows if r["family"] == "MeshLab"]
    wins, ties = [], []
    checks = [
        ("time_s", "wall time", False, "{:.3g} s"),
        ("volume_change_pct", "volume change", True, "{:+.3g} %"),
        ("area_change_pct", "area change", True, "{:+.3g} %"),
        ("input_mean", "mean distance to the input (how little the shape changed)", False, "{:.3g}"),
        ("clean_rms", "RMS distance to the clean mesh", False, "{:.3g}"),
        ("clean_max", "max distance to the clean mesh", False, "{:.3g}"),
    ]
    for key, what, absolute, fmt in checks:
        if not rows or not ps or rows[0].get(key) is None:
            continue
        if key == "input_mean" and res["noise"]:
            continue  # moving little from a noisy input is not a virtue

        def val(r, key=key, absolute=absolute):
            v = table_units(key, r[key], res["diag"])
            return abs(v) if absolute else v

        finite = [r for r in ps if np.isfinite(val(r))]
        if not finite:
            continue
        best = min(finite, key=val)
        for r in sorted((r for r in ml if np.isfinite(val(r))), key=val):
            if tied(key, val(r), val(best)):
                ties.append(
                    f"{r['method']} ties with {best['method']} on {what}: {fmt.format(r[key])} and "
                    f"{fmt.format(best[key])} (equal within the resolution)"
                )
            elif val(r) < val(best):
                wins.append(
                    f"{r['method']}: {what} {fmt.format(r[key])} (best pysmooth: "
                    f"{fmt.format(best[key])}, {best['method']})"
                )
    return {"wins": wins, "ties": ties}


def meshlab_wins(res):
    """Statements, computed from the numbers, where a MeshLab filter beats
    every pysmooth method by more than the measurement's resolution (and by
    how much); ties are in ``meshlab_outcomes(res)["ties"]``."""
    return meshlab_outcomes(res)["wins"]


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
td.best{font-weight:700;background:#eaf6ea}td.tie{background:#f3f8e6}td sup{color:#5a7a2a}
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


def write_html(outdir, reports, mapping, meths, settings, pictures, viewers=None):
    """Write ``outdir/report.html``: the mapping, the transfer functions and
    per mesh the table, the outcome against MeshLab, the interactive 3D view
    (``viewers``: mesh name -> the HTML of ``viewer.viewer_html``) and the
    pictures (``pictures``: mesh name -> PNG file in ``outdir``)."""
    from .viewer import VIEWER_CSS, viewer_script

    viewers = viewers or {}
    p = []
    p.append(
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        f"<title>pysmooth vs MeshLab smoothing</title><style>{CSS}{VIEWER_CSS if viewers else ''}</style>"
        "</head><body>"
    )
    p.append("<h1>pysmooth vs MeshLab's smoothing filters</h1>")
    p.append(
        f"<p class='sub'>pysmooth {__version__}, pymeshlab {settings['pymeshlab']}, "
        f"Python {platform.python_version()}, {os.cpu_count()} cores; "
        f"{len(reports)} mesh(es); noise {settings['noise']:g} of the bounding-box diagonal"
        f"{' (seed {:d})'.format(settings['seed']) if settings['noise'] else ''}.</p>"
    )
    p.append("<h2>How parameters were mapped</h2>")
    p.append(
        f"<p>The pass-band is the one of MeshLab's Taubin filter, <code>k_pb = 1/lambda + 1/mu = "
        f"{mapping['k_pb']:.4f}</code>, and its cost, <b>{mapping['budget']} mat-vecs</b>, is the "
        f"budget. pysmooth's Hamming window runs at the same k_pb twice: with the <b>same number of "
        f"mat-vecs</b>, and with the lowest degree that reaches the <b>same stop-band "
        f"attenuation</b> as Taubin (max |f| on [{mapping['k_sb']:g}, 2] &le; "
        f"{mapping['taubin_stopband']:.3g}). MeshLab's Laplacian, HC Laplacian and two-step "
        f"filters have no pass-band parameter and run at MeshLab's defaults (the "
        f"<code>meshlab_scripts/*.mlx</code> files).</p>"
    )
    p.append(
        "<table><tr><th>method</th><th>parameters</th><th>mat-vecs</th><th>mapping</th>"
        "<th>transfer function</th></tr>"
    )
    for m in meths:
        p.append(
            f"<tr class='{m.family}'><td class='l'>{_esc(m.label)}</td><td class='l'>{_esc(m.params)}</td>"
            f"<td>{'–' if m.matvecs is None else m.matvecs}</td><td class='l'>{_esc(m.mapping)}</td>"
            f"<td class='l'>{_esc(m.tf_note)}</td></tr>"
        )
    p.append("</table>")
    p.append("<h2>Transfer functions</h2>")
    p.append(_img(outdir, "transfer_functions.png", "transfer functions"))
    p.append(
        "<p class='note'>Curves marked <i>model</i> are derived for uniform (umbrella) weights "
        "on a closed mesh and checked against pymeshlab on a sphere; MeshLab's Laplacian runs with "
        "cotangent weights here, so its curve is indicative only. Two-step smoothing is non-linear "
        "and has no transfer function.</p>"
    )
    for res in reports:
        p.append(f"<h2>{_esc(res['name'])}</h2>")
        p.append(
            f"<p class='sub'>{res['n_vertices']} vertices, {res['n_faces']} faces, "
            f"bounding-box diagonal {res['diag']:.4g}; pysmooth lambda|mu vs MeshLab Taubin: max "
            f"difference {res['lambda_mu_gap']:.1e} of the diagonal.</p>"
        )
        noisy = res["noise"] > 0
        cols = [
            ("time_s", "time [s]", ".3f", False),
            ("volume_change_pct", "volume %", "+.3f", True),
            ("area_change_pct", "area %", "+.3f", True),
            ("input_mean", "to input: mean", ".3f", None),
            ("input_rms", "RMS", ".3f", None),
            ("input_max", "max", ".3f", None),
        ]
        if noisy:
            cols += [
                ("clean_mean", "to clean: mean", ".3f", False),
                ("clean_rms", "RMS", ".3f", False),
                ("clean_max", "max", ".3f", False),
            ]
        p.append(
            "<table><tr><th>method</th><th>mat-vecs</th>"
            + "".join(f"<th>{c[1]}</th>" for c in cols)
            + "</tr>"
        )
        scaled = []
        for r in res["rows"]:
            s = dict(r)
            for key in ("input_mean", "input_rms", "input_max", "clean_mean", "clean_rms", "clean_max"):
                if s.get(key) is not None:
                    s[key] = s[key] / res["diag"] * 1e3
            scaled.append(s)
        best = {c[0]: _best(scaled, c[0], absolute=c[3]) for c in cols if c[3] is not None}
        # how many rows share the best value of each column (more than one: a tie)
        n_best = {
            key: sum(_is_best(best, key, s.get(key), absolute) for s in scaled if not s.get("error"))
            for key, _, _, absolute in cols
        }
        for s in scaled:
            if s.get("error"):
                p.append(
                    f"<tr class='{s['family']}'><td class='l'>{_esc(s['method'])}</td>"
                    f"<td>{'–' if s['matvecs'] is None else s['matvecs']}</td>"
                    f"<td class='l' colspan='{len(cols)}'>failed in pymeshlab: {_esc(s['error'])}</td></tr>"
                )
                continue
            cells = []
            for key, _, spec, absolute in cols:
                v = s.get(key)
                if not _is_best(best, key, v, absolute):
                    cells.append(f"<td>{_fmt(v, spec)}</td>")
                elif n_best[key] > 1:
                    cells.append(
                        f"<td class='best tie' title='tied for best with {n_best[key] - 1} other(s)'>"
                        f"{_fmt(v, spec)}<sup>=</sup></td>"
                    )
                else:
                    cells.append(f"<td class=best>{_fmt(v, spec)}</td>")
            p.append(
                f"<tr class='{s['family']}'><td class='l'>{_esc(s['method'])}</td>"
                f"<td>{'–' if s['matvecs'] is None else s['matvecs']}</td>{''.join(cells)}</tr>"
            )
        p.append("</table>")
        p.append(
            "<p><small>Distances are one-sided Hausdorff distances (pymeshlab "
            "<code>get_hausdorff_distance</code>, result vertices to the reference surface) in "
            "units of 10<sup>-3</sup> of the bounding-box diagonal. Volume and area from "
            "<code>get_geometric_measures</code>, relative to the "
            f"{'clean mesh (before noise)' if noisy else 'input'}. Time: MeshLab's filter call; pysmooth's "
            "operator build + filter (write-back to MeshLab excluded). Bold: best in column "
            "(for distances to the input, smaller is not better, so none is marked); "
            "<b>=</b>: tied for best, " + RESOLUTION_TEXT + ".</small></p>"
        )
        outcome = meshlab_outcomes(res)
        p.append("<h3>Where MeshLab's filters win</h3>")
        if outcome["wins"]:
            p.append("<ul>" + "".join(f"<li>{_esc(w)}</li>" for w in outcome["wins"]) + "</ul>")
        else:
            p.append(
                "<p>On this mesh no MeshLab filter beats the best pysmooth method on time, volume, "
                "area or error by more than the resolution of the measurement.</p>"
            )
        if outcome["ties"]:
            p.append(
                "<p>Ties ("
                + RESOLUTION_TEXT
                + "; a tie is not a win):</p><ul>"
                + "".join(f"<li>{_esc(t)}</li>" for t in outcome["ties"])
                + "</ul>"
            )
        p.append(
            "<p class='note'>Not measured here but true: MeshLab's two-step filter is feature "
            "preserving (it keeps creases sharper than about 60 degrees), which no linear filter of "
            "the Laplacian does; HC Laplacian and Laplacian need no choice of pass-band.</p>"
        )
        if res["name"] in viewers:
            p.append(
                "<h3>3D view</h3><p><small>The clean mesh, the input and every result on one "
                "decimated set of faces (the results' own vertices), under the same camera: drag to "
                "orbit, shift-drag or right-drag to pan, wheel to zoom; the address "
                f"<code>report.html#mesh={_esc(res['name'])}&amp;method=ml_taubin</code> opens a "
                "method (<code>&amp;full=1</code>: filling the window).</small></p>"
            )
            p.append(viewers[res["name"]])
        if res["name"] in pictures:
            p.append(
                "<h3>Pictures</h3><p><small>Top: shading from face normals under a fixed light, at the "
                "mesh's full resolution, which shows how smooth a surface is; under each picture a "
                "close-up of the boxed region (the same for all: the most detailed lit region of the "
                "clean mesh). Bottom: the displacement from the input, on the decimated faces.</small></p>"
            )
            p.append(_img(outdir, pictures[res["name"]], f"renderings of {res['name']}"))
    p.append(
        "<h2>Files</h2><ul><li><a href='results.csv'>results.csv</a> and "
        "<a href='results.json'>results.json</a>: every number above, distances in mesh units</li>"
        "<li>PNG plots beside this page (also embedded)</li></ul>"
    )
    if viewers:
        p.append(viewer_script())
    p.append("</body></html>")
    write_atomic(os.path.join(outdir, "report.html"), "\n".join(p))


def slug(text):
    keep = "".join(c if c.isalnum() else "_" for c in text)
    return keep.strip("_") or "mesh"


def text_table(rows):
    """The numbers as a plain-text table (distances in 1e-3 of the bbox
    diagonal are in the HTML; here in mesh units)."""
    head = (
        f"{'mesh':10s} {'method':28s} {'mv':>4s} {'time s':>7s} {'vol %':>8s} {'area %':>8s} "
        f"{'in.mean':>9s} {'in.max':>9s}"
    )
    noisy = rows and rows[0].get("clean_rms") is not None
    if noisy:
        head += f" {'cl.mean':>9s} {'cl.rms':>9s} {'cl.max':>9s}"
    lines = [head]
    for r in rows:
        if r.get("error"):
            lines.append(f"{r['mesh'][:10]:10s} {r['method'][:28]:28s} failed: {r['error']}")
            continue
        line = (
            f"{r['mesh'][:10]:10s} {r['method'][:28]:28s} {_fmt(r['matvecs'], 'd') if r['matvecs'] else '–':>4s} "
            f"{r['time_s']:7.3f} {r['volume_change_pct']:+8.3f} {r['area_change_pct']:+8.3f} "
            f"{r['input_mean']:9.2e} {r['input_max']:9.2e}"
        )
        if noisy:
            line += f" {r['clean_mean']:9.2e} {r['clean_rms']:9.2e} {r['clean_max']:9.2e}"
        lines.append(line)
    return "\n".join(lines)
