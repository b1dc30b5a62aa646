"""Shaded pictures of meshes in numpy: a small z-buffer rasteriser of
triangles and flat Lambert + Blinn-Phong shading from face normals under a
fixed light.  Noise on a surface shows as a speckle of facets, a smooth
surface as even shading, which is what a reader of the report wants to see
(a colour for displacement cannot show it).

Conventions: view space has x to the right, y up and z towards the viewer
(orthographic projection along -z); images are (height, width) arrays with
row 0 at the top."""

import numpy as np

# Light directions in view space (towards the light): a key light from the
# upper left and in front, a weaker fill light from the lower right.
KEY_LIGHT = np.array([-0.45, 0.55, 0.70])
FILL_LIGHT = np.array([0.60, -0.25, 0.45])
BASE_COLOUR = np.array([0.84, 0.81, 0.76])  # clay
BACKGROUND = np.array([1.0, 1.0, 1.0])
AMBIENT, KEY, FILL, SPECULAR, SHININESS = 0.14, 0.75, 0.30, 0.20, 40.0


def rasterize(S, F, width, height, *, chunk=1_000_000):
    """Z-buffer rasterisation of triangles.

    ``S`` (n, 3) holds screen coordinates: x in pixels to the right, y in
    pixels downwards, z towards the viewer (the larger z wins).  A pixel
    (i, j) is covered when its centre (i + 0.5, j + 0.5) lies inside a
    triangle (edges included).  Returns (face, depth): (height, width)
    arrays of the visible face index (-1 where no face is) and its z
    (-inf there).  Works on chunks of about ``chunk`` candidate pixels (the
    pixels of the triangles' bounding boxes)."""
    S = np.asarray(S, dtype=float)
    F = np.asarray(F, dtype=np.int64)
    face = np.full(width * height, -1, dtype=np.int64)
    depth = np.full(width * height, -np.inf)
    tri = S[F] if len(F) else np.zeros((0, 3, 3))
    x, y, z = tri[:, :, 0], tri[:, :, 1], tri[:, :, 2]
    # pixel columns i with i + 0.5 in [min x, max x], clipped to the image
    i0 = np.maximum(np.ceil(x.min(axis=1, initial=np.inf) - 0.5), 0)
    i1 = np.minimum(np.floor(x.max(axis=1, initial=-np.inf) - 0.5), width - 1)
    j0 = np.maximum(np.ceil(y.min(axis=1, initial=np.inf) - 0.5), 0)
    j1 = np.minimum(np.floor(y.max(axis=1, initial=-np.inf) - 0.5), height - 1)
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    with np.errstate(invalid="ignore"):
        keep = (i1 >= i0) & (j1 >= j0) & (area != 0) & np.all(np.isfinite(tri), axis=(1, 2))
    ids = np.flatnonzero(keep)
    if ids.size == 0:
        return face.reshape(height, width), depth.reshape(height, width)
    x, y, z, area = x[ids], y[ids], z[ids], area[ids]
    # barycentric coordinates as planes over the screen: l_k = a_k px + b_k py + c_k
    coef = []
    for k in range(3):
        p, q = (k + 1) % 3, (k + 2) % 3  # the edge opposite vertex k
        a = -(y[:, q] - y[:, p]) / area
        b = (x[:, q] - x[:, p]) / area
        coef.append((a, b, -(a * x[:, p] + b * y[:, p])))
    # depth is linear in screen space too (orthographic projection)
    za = sum(coef[k][0] * z[:, k] for k in range(3))
    zb = sum(coef[k][1] * z[:, k] for k in range(3))
    zc = sum(coef[k][2] * z[:, k] for k in range(3))
    i0, j0 = i0[ids].astype(np.int64), j0[ids].astype(np.int64)
    w = i1[ids].astype(np.int64) - i0 + 1
    h = j1[ids].astype(np.int64) - j0 + 1
    counts = w * h
    ends = np.cumsum(counts)
    start = 0
    while start < len(ids):
        # faces [start, stop): about `chunk` candidates (at least one face)
        base = ends[start - 1] if start else 0
        stop = max(int(np.searchsorted(ends, base + chunk, side="right")), start + 1)
        c = counts[start:stop]
        f = np.repeat(np.arange(start, stop), c)
        offset = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
        px = i0[f] + offset % w[f]
        py = j0[f] + offset // w[f]
        cx, cy = px + 0.5, py + 0.5
        inside = np.ones(f.size, dtype=bool)
        for a, b, cc in coef:
            inside &= a[f] * cx + b[f] * cy + cc[f] >= 0
        f, px, py, cx, cy = f[inside], px[inside], py[inside], cx[inside], cy[inside]
        zz = za[f] * cx + zb[f] * cy + zc[f]
        pix = py * width + px
        # the nearest candidate per pixel wins (over this chunk and the earlier ones)
        np.maximum.at(depth, pix, zz)
        won = zz >= depth[pix]
        face[pix[won]] = ids[f[won]]
        start = stop
    return face.reshape(height, width), depth.reshape(height, width)


def face_normals(P, F):
    """Unit normals of the triangles (P in view space), turned to face the
    viewer (+z): scans are not always consistently oriented, and a face seen
    from behind is lit like one seen from the front."""
    t = P[F]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    n *= np.where(n[:, 2:3] < 0, -1.0, 1.0)
    return n


def shade_faces(normals, base=BASE_COLOUR):
    """RGB per face: ambient + Lambert (key and fill light) on the base
    colour, plus a white Blinn-Phong highlight of the key light (view
    direction +z)."""
    key = KEY_LIGHT / np.linalg.norm(KEY_LIGHT)
    fill = FILL_LIGHT / np.linalg.norm(FILL_LIGHT)
    half = key + np.array([0.0, 0.0, 1.0])
    half /= np.linalg.norm(half)
    diffuse = KEY * np.maximum(normals @ key, 0.0) + FILL * np.maximum(normals @ fill, 0.0)
    spec = SPECULAR * np.maximum(normals @ half, 0.0) ** SHININESS
    rgb = np.asarray(base)[None, :] * (AMBIENT + diffuse)[:, None] + spec[:, None]
    return np.clip(rgb, 0.0, 1.0)


def to_screen(P, window, width, height):
    """View-space points to screen coordinates for the orthographic window
    (xmin, xmax, ymin, ymax) mapped onto width x height pixels."""
    xmin, xmax, ymin, ymax = window
    S = np.empty_like(P, dtype=float)
    S[:, 0] = (P[:, 0] - xmin) / (xmax - xmin) * width
    S[:, 1] = (ymax - P[:, 1]) / (ymax - ymin) * height
    S[:, 2] = P[:, 2]
    return S


def render_shaded(P, F, window, width, height, *, supersample=2, face_rgb=None):
    """An RGB image (height, width, 3) in [0, 1] of the triangles (P in view
    space, F) seen through ``window`` = (xmin, xmax, ymin, ymax), flat
    shaded from face normals (``shade_faces``) unless ``face_rgb`` (f, 3)
    gives the colours; ``supersample`` x ``supersample`` samples per pixel
    are averaged (anti-aliased edges).  Returns (image, face buffer at the
    supersampled resolution)."""
    s = int(supersample)
    face, _ = rasterize(to_screen(P, window, width * s, height * s), F, width * s, height * s)
    rgb = shade_faces(face_normals(P, F)) if face_rgb is None else np.asarray(face_rgb, dtype=float)
    img = np.where((face >= 0)[..., None], rgb[np.maximum(face, 0)], BACKGROUND)
    img = img.reshape(height, s, width, s, 3).mean(axis=(1, 3))
    return img, face


def vertex_detail(V, F):
    """How far each vertex lies from the mean of its neighbours (the length
    of the umbrella vector), over the mean length of its edges: 0 on a plane,
    large on ridges, bumps and corners.  Used to find a detailed region."""
    from scipy import sparse

    n = len(V)
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e = np.concatenate([e, e[:, ::-1]])
    A = sparse.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
    A.data[:] = 1.0  # an edge shared by two faces counts once
    deg = np.asarray(A.sum(axis=1)).ravel()
    safe = np.maximum(deg, 1)
    umbrella = (A @ V) / safe[:, None] - V
    lengths = np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1)
    mean_len = np.bincount(e[:, 0], weights=lengths, minlength=n) / np.maximum(
        np.bincount(e[:, 0], minlength=n), 1
    )
    out = np.linalg.norm(umbrella, axis=1) / np.maximum(mean_len, 1e-300)
    out[deg == 0] = 0.0
    return out


def choose_closeup(face_buffer, face_value, fraction=1 / 3, *, min_coverage=0.8, stride=None):
    """The square window of side ``fraction`` of the image's width (at most
    its height; in pixels of ``face_buffer``) with the largest mean
    ``face_value`` of the visible faces, among windows at least
    ``min_coverage`` covered by the mesh (the best-covered window when none
    is).  Returns (row0, col0, side)."""
    H, W = face_buffer.shape
    side = max(min(int(round(W * fraction)), H), 1)
    covered = face_buffer >= 0
    value = np.where(covered, np.asarray(face_value, dtype=float)[np.maximum(face_buffer, 0)], 0.0)

    def box_sums(a):
        c = np.zeros((H + 1, W + 1))
        c[1:, 1:] = a.cumsum(axis=0).cumsum(axis=1)
        return c[side:, side:] - c[:-side, side:] - c[side:, :-side] + c[:-side, :-side]

    cover = box_sums(covered.astype(float)) / side**2
    score = box_sums(value) / side**2
    step = stride or max(side // 16, 1)
    cover, score = cover[::step, ::step], score[::step, ::step]
    ok = cover >= min_coverage
    if ok.any():
        score = np.where(ok, score, -np.inf)
    else:
        score = cover
    r, c = np.unravel_index(int(np.argmax(score)), score.shape)
    return int(r * step), int(c * step), side
