"""Headless pictures of meshes (matplotlib's Agg, no display needed), one
PNG per mesh of the report:

- shaded pictures of the clean mesh, the input and every result at full
  resolution (``shading``: a numpy z-buffer, flat shading from face normals
  under a fixed light), each above a close-up of the same detailed region;
- the results coloured by their displacement from the input, drawn by a
  painter's-algorithm rasteriser of flat-shaded triangles on a decimated
  copy (``picture_topology``).
"""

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
    fig = plt.figure(figsize=(2.6 * ncols, 2.75 * nrows + 0.5), dpi=110)
    draw_displacement_grid(fig, panels, vmax=vmax, label=label, ncols=ncols, cmap=cmap, unit=unit)
    savefig_atomic(fig, path)
    plt.close(fig)
    return path


def draw_displacement_grid(fig, panels, *, vmax, label, ncols, cmap="viridis", unit="", top_inches=0.14):
    """The panels of ``render_grid`` on a matplotlib figure or subfigure
    (``top_inches`` left free above them)."""
    plt = require("matplotlib.pyplot", "plot")

    ncols = min(ncols, len(panels))
    nrows = -(-len(panels) // ncols)
    axes = fig.subplots(nrows, ncols, squeeze=False)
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
    height = fig.bbox.height / fig.dpi
    bottom = 0.55 / height  # room for the colour bar: about half an inch
    fig.subplots_adjust(
        left=0.01, right=0.99, top=1 - top_inches / height, bottom=2 * bottom, wspace=0.02, hspace=0.12
    )
    cax = fig.add_axes([0.3, bottom, 0.4, 0.25 * bottom])
    cb = fig.colorbar(sm, cax=cax, orientation="horizontal")
    cb.set_label(f"{label}{unit}", fontsize=8)
    cb.ax.tick_params(labelsize=7)


# ------------------------------------------------------------------ shaded
SHADED_MAX_FACES = 400_000  # larger meshes are decimated for the shaded pictures too
SHADED_COLUMNS = 5
PANEL_INCHES, DPI = 2.6, 110
CLOSEUP_FRACTION = 1 / 3  # the close-up shows a third of the picture's width: 3x magnified


def displacement_panels(res, idx, Fd):
    """(title, V, F, values) per method for the displacement pictures, and
    the colour scale's top (the 99th percentile of the displacements)."""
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
    vmax = float(np.percentile(np.concatenate(disp_all), 99)) if disp_all else 1.0
    return panels, (vmax or 1.0)


def shaded_meshes(res):
    """(key, title, vertices) of the clean mesh (with noise), the input and
    every result, all on the input's faces."""
    out = []
    if res["noise"]:
        out.append(("clean", "clean (before noise)", res["V_clean"]))
    out.append(
        (
            "input",
            f"noisy input ({100 * res['noise']:g} % noise)" if res["noise"] else "input",
            res["V_input"],
        )
    )
    for m in res["methods"]:
        if res["results"].get(m.key) is not None:
            out.append((m.key, m.label, res["results"][m.key]))
    return out


def shaded_views(res, *, panel_px, supersample=2, topology=None):
    """Shaded pictures of every mesh of ``shaded_meshes`` from the fixed view
    of ``view_rotation``: the whole mesh, and a close-up of the most detailed
    region of the clean mesh (``choose_closeup`` on ``vertex_detail``), the
    same window for every mesh.  ``topology`` = (vertex_index, faces) as
    ``picture_topology`` returns them (None: the full mesh).  Returns a dict
    with the images, the full and close-up windows (view space) and the
    close-up box in pixels of the full picture."""
    from .shading import KEY_LIGHT, choose_closeup, face_normals, render_shaded, vertex_detail

    idx, F = (None, res["F"]) if topology is None else topology
    take = (lambda A: A) if idx is None else (lambda A: A[idx])
    V0 = take(res["V_clean"])
    R = view_rotation(V0)
    center = V0.mean(axis=0)
    P0 = (V0 - center) @ R.T
    lo, hi = P0[:, :2].min(axis=0), P0[:, :2].max(axis=0)
    # the whole mesh with a margin of 4 %; wide meshes get a wide picture (up to 2:1)
    mid, half = (lo + hi) / 2, (hi - lo) / 2 * 1.04
    aspect = float(np.clip(half[0] / max(half[1], 1e-300), 1.0, 2.0))
    half = np.maximum(half, [half[1] * aspect, half[0] / aspect])
    full = (mid[0] - half[0], mid[0] + half[0], mid[1] - half[1], mid[1] + half[1])
    width, height = panel_px, int(round(panel_px / aspect))
    s = supersample
    img0, buf = render_shaded(P0, F, full, width, height, supersample=s)
    # detailed and lit by the key light (a region in shadow shows little)
    lit = np.clip(face_normals(P0, F) @ (KEY_LIGHT / np.linalg.norm(KEY_LIGHT)), 0.0, 1.0)
    detail = vertex_detail(V0, F)[F].mean(axis=1) * lit
    r0, c0, side = choose_closeup(buf, detail, CLOSEUP_FRACTION)
    px = (full[1] - full[0]) / (width * s)  # view-space size of one supersampled pixel
    x0, y1 = full[0] + c0 * px, full[3] - r0 * px
    close = (x0, x0 + side * px, y1 - side * px, y1)
    box = (c0 / s, r0 / s, side / s)  # (column, row, side) in pixels of the full picture
    images = []
    for key, title, V in shaded_meshes(res):
        P = (take(V) - center) @ R.T
        im = img0 if key == "clean" or (key == "input" and not res["noise"]) else None
        if im is None:
            im = render_shaded(P, F, full, width, height, supersample=s)[0]
        zoom = render_shaded(P, F, close, panel_px, panel_px, supersample=s)[0]
        images.append((key, title, im, zoom))
    return {"images": images, "full": full, "closeup": close, "box": box, "aspect": width / height}


TITLE_INCHES = 0.3  # room above a row of pictures for their titles


def draw_shaded_grid(fig, views, *, ncols=SHADED_COLUMNS, top_inches=0.4):
    """The shaded pictures on a figure or subfigure: per mesh the whole view
    (the close-up's box drawn in) above its close-up."""
    Rectangle = require("matplotlib.patches", "plot").Rectangle

    images = views["images"]
    ncols = min(ncols, len(images))
    nrows = -(-len(images) // ncols)
    height = shaded_height(len(images), ncols, top_inches, views["aspect"])
    t = TITLE_INCHES / PANEL_INCHES
    gs = fig.add_gridspec(
        3 * nrows,
        ncols,
        height_ratios=[t, 1 / views["aspect"], 1] * nrows,
        left=0.004,
        right=0.996,
        top=1 - top_inches / height,
        bottom=0.004,
        wspace=0.03,
        hspace=0.04,
    )
    col, row, side = views["box"]
    for i, (_, title, im, zoom) in enumerate(images):
        r, c = 3 * (i // ncols), i % ncols
        whole, close = fig.add_subplot(gs[r + 1, c]), fig.add_subplot(gs[r + 2, c])
        whole.imshow(im, interpolation="antialiased")
        whole.add_patch(
            Rectangle((col - 0.5, row - 0.5), side, side, fill=False, ec="tab:red", lw=0.9, alpha=0.85)
        )
        whole.set_title(title, fontsize=8.5, pad=3)
        close.imshow(zoom, interpolation="antialiased")
        for ax, colour in ((whole, "0.8"), (close, "tab:red")):
            ax.set_xticks([])
            ax.set_yticks([])
            for spine in ax.spines.values():
                spine.set_edgecolor(colour)
                spine.set_linewidth(0.9)


def shaded_height(n, ncols, top_inches=0.4, aspect=1.0):
    """Height in inches of ``draw_shaded_grid``'s part of the figure (``n``
    meshes, whole views ``aspect`` times as wide as high)."""
    nrows = -(-n // min(ncols, n))
    return nrows * ((1 + 1 / aspect) * PANEL_INCHES + TITLE_INCHES + 0.15) + top_inches


def render_mesh_results(res, path, *, target_faces=6000, topology=None):
    """One PNG per mesh: shaded pictures (flat shading from face normals, a
    fixed light) of the clean mesh, the input and every result, each above a
    close-up of the same detailed region; then the results coloured by their
    displacement from the input (on the decimated ``topology``, computed
    with ``picture_topology(..., target_faces)`` when not given)."""
    matplotlib = require("matplotlib", "plot")

    matplotlib.use("Agg")
    plt = require("matplotlib.pyplot", "plot")

    from ..files import savefig_atomic

    idx, Fd = picture_topology(res["ms"], res["ref_id"], target_faces) if topology is None else topology
    panels, vmax = displacement_panels(res, idx, Fd)
    shaded_topology = None
    if res["n_faces"] > SHADED_MAX_FACES:
        shaded_topology = picture_topology(res["ms"], res["ref_id"], SHADED_MAX_FACES)
    ncols = min(SHADED_COLUMNS, max(len(panels), len(shaded_meshes(res))))
    panel_px = int(round(PANEL_INCHES * DPI * 0.97))
    views = shaded_views(res, panel_px=panel_px, topology=shaded_topology)
    n_disp = -(-len(panels) // ncols)
    h_shaded = shaded_height(len(views["images"]), ncols, aspect=views["aspect"])
    h_disp = n_disp * (PANEL_INCHES + 0.15) + 1.3
    fig = plt.figure(figsize=(PANEL_INCHES * ncols, h_shaded + h_disp), dpi=DPI)
    top, bottom = fig.subfigures(2, 1, height_ratios=[h_shaded, h_disp])
    draw_shaded_grid(top, views, ncols=ncols)
    top.suptitle(
        "Shading from face normals (light from the upper left); under each picture: the red box, "
        f"magnified {1 / CLOSEUP_FRACTION:.0f}x",
        fontsize=10,
        y=1 - 0.12 / h_shaded,
        va="top",
    )
    bottom.suptitle(
        "Displacement from the input" + (f" (drawn on {len(Fd)} faces)" if idx is not None else ""),
        fontsize=10,
        y=1 - 0.2 / h_disp,
        va="top",
    )
    draw_displacement_grid(
        bottom,
        panels,
        vmax=vmax,
        label="displacement from the input",
        ncols=ncols,
        unit=" [10^-3 of bbox diagonal]",
        top_inches=0.55,
    )
    savefig_atomic(fig, path)
    plt.close(fig)
    return path
