"""Headless pictures of meshes with matplotlib (Agg, no display needed): a
painter's-algorithm rasteriser of flat-shaded triangles coloured by a
per-vertex scalar (e.g. displacement).  Large meshes are decimated for the
picture only (``picture_topology``)."""

import numpy as np

from .._core.optional import require


def picture_topology(ms, mesh_id, target_faces=6000):
    """Faces of a decimated copy of layer ``mesh_id``, as indices into the
    layer's *original* vertices, so any per-vertex result of that mesh can
    be drawn with them.  Quadric edge collapse without optimal placement
    keeps a subset of the original vertices; they are matched back
    exactly.  Returns (vertex_index (m,), faces (f, 3) into vertex_index)
    or, when the mesh is small enough, (None, F)."""
    from scipy.spatial import cKDTree

    current = ms.current_mesh_id()
    ms.set_current_mesh(mesh_id)
    mesh = ms.current_mesh()
    V, F = mesh.vertex_matrix(), mesh.face_matrix()
    if len(F) <= target_faces:
        ms.set_current_mesh(current)
        return None, F
    ms.generate_copy_of_current_mesh()
    try:
        ms.meshing_decimation_quadric_edge_collapse(
            targetfacenum=int(target_faces), optimalplacement=False, preservetopology=True, autoclean=True
        )
        dec = ms.current_mesh()
        Vd, Fd = dec.vertex_matrix(), dec.face_matrix()
    finally:
        ms.delete_current_mesh()
        ms.set_current_mesh(current)
    dist, idx = cKDTree(V).query(Vd)
    if np.max(dist) > 1e-9 * (np.ptp(V, axis=0).max() or 1.0):
        return None, F  # the decimator moved vertices after all: draw the full mesh
    return idx, Fd


def view_rotation(V):
    """A fixed 3/4 view: rotate 25 degrees about y, then 15 about x."""
    a, b = np.radians(25.0), np.radians(-15.0)
    ry = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    rx = np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    return rx @ ry


def draw_mesh(ax, V, F, values, *, vmax, cmap="viridis", rotation=None, center=None, scale=None):
    """Draw triangles (V, F) on a matplotlib axis, flat shaded, coloured by
    per-vertex ``values`` on [0, vmax]; back-to-front order."""
    matplotlib = require("matplotlib", "plot")
    PolyCollection = require("matplotlib.collections", "plot").PolyCollection

    R = view_rotation(V) if rotation is None else rotation
    c = V.mean(axis=0) if center is None else center
    P = (V - c) @ R.T
    tri = P[F]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    light = np.array([0.3, 0.4, 1.0])
    light /= np.linalg.norm(light)
    shade = 0.35 + 0.65 * np.abs(n @ light)  # two-sided: orientation of scans varies
    order = np.argsort(tri[:, :, 2].mean(axis=1))  # far (small z) first
    if values is None:  # plain grey: the shape only
        colours = np.tile([0.78, 0.78, 0.76, 1.0], (len(F), 1))
    else:
        fv = values[F].mean(axis=1)
        colours = matplotlib.colormaps[cmap](np.clip(fv / (vmax if vmax > 0 else 1.0), 0.0, 1.0))
    colours[:, :3] *= shade[:, None]
    pc = PolyCollection(tri[order, :, :2], facecolors=colours[order], edgecolors="none", antialiaseds=False)
    ax.add_collection(pc)
    s = scale if scale is not None else np.abs(P[:, :2]).max() * 1.05
    ax.set_xlim(-s, s)
    ax.set_ylim(-s, s)
    ax.set_aspect("equal")
    ax.axis("off")


def render_grid(panels, path, *, vmax, label="displacement", ncols=4, cmap="viridis", unit=""):
    """Write one PNG with a panel per (title, V, F, values); a shared colour
    scale [0, vmax] and one colour bar (values None: drawn grey)."""
    matplotlib = require("matplotlib", "plot")

    matplotlib.use("Agg")
    plt = require("matplotlib.pyplot", "plot")

    from ..files import savefig_atomic

    ncols = min(ncols, len(panels))
    nrows = -(-len(panels) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(2.6 * ncols, 2.75 * nrows + 0.5), dpi=110, squeeze=False)
    V0 = panels[0][1]
    R = view_rotation(V0)
    center = V0.mean(axis=0)
    scale = np.abs(((V0 - center) @ R.T)[:, :2]).max() * 1.05
    for ax, (title, V, F, values) in zip(axes.ravel(), panels):
        draw_mesh(ax, V, F, values, vmax=vmax, cmap=cmap, rotation=R, center=center, scale=scale)
        ax.set_title(title, fontsize=8)
    for ax in axes.ravel()[len(panels) :]:
        ax.axis("off")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
    fig.subplots_adjust(left=0.01, right=0.99, top=0.95, bottom=0.15, wspace=0.02, hspace=0.12)
    cax = fig.add_axes([0.3, 0.075, 0.4, 0.018])
    cb = fig.colorbar(sm, cax=cax, orientation="horizontal")
    cb.set_label(f"{label}{unit}", fontsize=8)
    cb.ax.tick_params(labelsize=7)
    savefig_atomic(fig, path)
    plt.close(fig)
    return path


def render_mesh_results(res, path, *, target_faces=6000):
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
    render_grid(
        panels, path, vmax=vmax, label="displacement from the input", unit=" [10^-3 of bbox diagonal]"
    )
