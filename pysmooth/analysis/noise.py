"""Noise level estimators for per-vertex signals (``pysmooth.denoise``).

Two estimators of the standard deviation sigma of white noise added to a
signal X (the same sigma for every vertex and column):

``spectral_noise(E, w, d)``
    from the power spectrum: the noise-normalised band energies
    ``r_j = E_j / (d w_j)`` (``w_j`` the energy per band of unit white noise,
    ``noise_shape``) tend to sigma^2 at high frequency; the median over the
    top quarter of the bands holding eigenvalues estimates it.  Works for
    any signal; whatever the clean signal holds at high frequency is read
    as noise, so it is an upper bound (up to its scatter) and too high on
    coarse meshes, whose own geometry is rough at the vertex scale.
``local_noise(L, X)``
    for vertex coordinates only: at each vertex a cubic height function
    over the tangent plane is fitted to its two-ring (the vertex itself left
    out) and the vertex's height is predicted; the prediction residual is
    noise (variance known from the fit) plus the surface's deviation from a
    cubic at the two-ring scale.  A robust median over vertices ignores
    creases and tips; the surface's own deviation at the median vertex (the
    "geometric floor", measured on clean meshes in ``docs/spectrum.md``) is
    what it cannot tell from noise.

``pysmooth.denoise`` combines them: the smaller (both err upwards), the
local one only where it applies (its ``geometry=``; ``edge_rms`` tells
whether the noise is small against the edges).
"""

import numpy as np

from .._core import check as check_code
from .._core import lib, ptr

MAD_SCALE = 0.6744897501960817  # median |N(0, 1)|


def spectral_noise(E, w, d):
    """sigma from band energies E (summed over d columns) and the white-noise
    shape w (``noise_shape``): the median of ``E_j / (d w_j)`` over the top
    quarter (at least 4) of the bands that hold eigenvalues."""
    E = np.asarray(E, float)
    w = np.asarray(w, float)
    valid = w > 1e-3 * w.max()
    idx = np.flatnonzero(valid)
    top = idx[-max(4, idx.size // 4) :]
    r = E[top] / (d * w[top])
    return float(np.sqrt(max(np.median(r), 0.0)))


# ------------------------------------------------------------ neighbourhoods
def _padded(R, width):
    """Rows of a CSR pattern as a padded (rows, width) index array and mask;
    rows longer than ``width`` are dropped (returned mask ``keep``)."""
    cnt = np.diff(R.indptr)
    keep = cnt <= width
    R = R[keep]
    cnt = cnt[keep]
    m = int(cnt.max()) if cnt.size else 0
    idx = np.zeros((R.shape[0], m), np.int64)
    mask = np.arange(m)[None, :] < cnt[:, None]
    idx[mask] = R.indices
    return idx, mask, keep


def _pattern_rows(kernel, rows):
    """Rows ``rows`` (sorted, distinct) of the graph's 0/1 pattern
    (``kernel.pattern()[rows]``, the same entries in the same order) as a
    (len(rows), n) CSR matrix, from those rows' entries only."""
    import scipy.sparse as sp

    i, j = kernel.neighbours(rows)
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum(np.bincount(np.searchsorted(rows, i), minlength=len(rows)), out=indptr[1:])
    return sp.csr_matrix((np.ones(j.size), j, indptr), shape=(len(rows), kernel.n))


def _rings(kernel, R, rows, rings):
    """Padded neighbourhoods (the vertex itself excluded) of ``rows`` up to
    ``rings`` edges away; R: their rows of the pattern (``_pattern_rows``).
    Each further ring multiplies by the pattern's rows that the last one
    reached (the rest of ``R @ A`` is zero)."""
    P = R
    for _ in range(rings - 1):
        reach = np.unique(P.indices)
        P = P[:, reach] @ _pattern_rows(kernel, reach)
        R = R + P
    R = R.tocsr()
    R.sum_duplicates()
    # drop the vertex itself
    own = np.repeat(rows, np.diff(R.indptr))
    R.data = np.where(R.indices == own, 0.0, 1.0)
    R.eliminate_zeros()
    R.sort_indices()
    return R


def _normals(P, idx, mask, rows):
    """Unit normals at ``rows``: the least principal axis of each vertex and
    its neighbours (points P); also the ratio of the two smaller principal
    variances (small = a well-defined tangent plane)."""
    pts = np.concatenate([P[rows][:, None, :], P[idx]], axis=1)
    msk = np.concatenate([np.ones((len(rows), 1), bool), mask], axis=1)
    cnt = msk.sum(1)[:, None]
    c = (pts * msk[..., None]).sum(1) / cnt
    D = (pts - c[:, None, :]) * msk[..., None]
    C = np.einsum("nki,nkj->nij", D, D)
    lam, vec = np.linalg.eigh(C)
    return vec[:, :, 0], lam[:, 0] / np.maximum(lam[:, 1], 1e-300)


def _frames(nrm):
    a = np.where(np.abs(nrm[:, [0]]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    t1 = np.cross(nrm, a)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(nrm, t1)


def _basis(u, v, order, mask):
    """The monomials 1, u, v (, u^2, uv, v^2 (, u^3, u^2 v, u v^2, v^3)) of
    the padded tangent coordinates, shape ``u.shape + (terms,)``, zero where
    ``mask`` is False.  The cubes (``pow``, by far the dearest) are taken of
    the valid slots only."""
    npar = {1: 3, 2: 6, 3: 10}[order]
    B = np.empty(u.shape + (npar,))
    B[..., 0] = 1.0
    B[..., 1] = u
    B[..., 2] = v
    if order >= 2:
        np.multiply(u, u, out=B[..., 3])
        np.multiply(u, v, out=B[..., 4])
        np.multiply(v, v, out=B[..., 5])
    if order >= 3:
        np.multiply(B[..., 3], v, out=B[..., 7])
        np.multiply(B[..., 4], v, out=B[..., 8])
        for j, w in ((6, u), (9, v)):
            cube = B[..., j]
            cube[...] = 0.0
            cube[mask] = w[mask] ** 3
    B *= mask[..., None]
    return B


def _gradient(c, u, v, order):
    du = c[:, None, 1] + 0 * u
    dv = c[:, None, 2] + 0 * u
    if order >= 2:
        du = du + 2 * c[:, None, 3] * u + c[:, None, 4] * v
        dv = dv + c[:, None, 4] * u + 2 * c[:, None, 5] * v
    if order >= 3:
        du = du + 3 * c[:, None, 6] * u * u + 2 * c[:, None, 7] * u * v + c[:, None, 8] * v * v
        dv = dv + c[:, None, 7] * u * u + 2 * c[:, None, 8] * u * v + 3 * c[:, None, 9] * v * v
    return du, dv


def local_residuals(L, X, *, pilot=None, rings=2, order=3, sample=20000, seed=0, width=64, return_info=False):
    """Normalised leave-one-out residuals of a polynomial height fit.

    At each (sampled) vertex i: the frame's normal is the least principal
    axis of i's one-ring in ``pilot`` (a smoothed copy of X; default X), the
    neighbours up to ``rings`` edges away (i left out) give heights
    ``h = n . (x_k - x_i)`` over tangent coordinates (u, v), a polynomial of
    ``order`` is fitted by least squares and evaluated at i.  With white
    noise of level sigma the residual has variance
    ``sigma^2 (1 + |g_0|^2 + sum_k w_k^2 (1 + |g_k|^2))`` (w the fit's weights
    for the value at i, g the slope of the same fit to the pilot: tangential
    noise moves a point along a sloped surface); returned divided by the
    square root of that factor, so that it is N(0, sigma^2) for noise on a
    surface that is locally such a polynomial.  Vertices whose neighbourhood
    is too small for the fit (boundaries, fewer than ``#coefficients + 3``
    neighbours) or has no well-defined tangent plane in the pilot (least
    principal variance above a quarter of the middle one) are left out.

    Returns ``(r, rows)``: the residuals and the vertices they belong to;
    with ``return_info=True`` also a dict: ``fraction`` (of the sampled
    vertices that qualified) and ``edge`` (the median distance from a
    vertex to its neighbours in the pilot).
    """
    x = np.ascontiguousarray(X, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError("local_residuals needs (n, 3) vertex coordinates")
    p = x if pilot is None else np.ascontiguousarray(pilot, dtype=np.float64)
    if p.shape != x.shape:
        raise ValueError("pilot must have the shape of X")
    n = x.shape[0]
    # in the operator's internal order (its graph is at hand there); the
    # rows returned are vertex numbers
    kernel = L.kernel
    x, p = kernel.to_internal(x), (kernel.to_internal(p) if pilot is not None else None)
    p = x if p is None else p
    vertex = (lambda r: r) if kernel.order is None else (lambda r: kernel.order[r])
    rows = np.arange(n)
    rows = rows[kernel.degrees() >= 3]
    if sample is not None and rows.size > sample:
        rows = np.sort(np.random.default_rng(seed).choice(rows, sample, replace=False))
    sampled = rows.size
    npar = {1: 3, 2: 6, 3: 10}[order]
    empty = (np.zeros(0), vertex(rows[:0]))
    if sampled == 0:
        return (*empty, dict(fraction=0.0, edge=0.0)) if return_info else empty
    A_rows = _pattern_rows(kernel, rows)
    idx1, mask1, keep1 = _padded(A_rows, width)
    rows, A_rows = rows[keep1], A_rows[keep1]
    nrm, flat = _normals(p, idx1, mask1, rows)
    edge = float(np.median(np.linalg.norm(p[idx1] - p[rows][:, None, :], axis=2)[mask1]))
    R = _rings(kernel, A_rows, rows, rings)
    idx, mask, keep = _padded(R, width)
    rows, nrm, flat = rows[keep], nrm[keep], flat[keep]
    ok = (mask.sum(1) >= npar + 3) & (flat < 0.25)
    rows, nrm, idx, mask = rows[ok], nrm[ok], idx[ok], mask[ok]
    info = dict(fraction=rows.size / sampled, edge=edge)
    if rows.size == 0:
        return (*empty, info) if return_info else empty
    t1, t2 = _frames(nrm)
    D = x[idx] - x[rows][:, None, :]
    u = np.einsum("nkj,nj->nk", D, t1)
    v = np.einsum("nkj,nj->nk", D, t2)
    h = np.einsum("nkj,nj->nk", D, nrm)
    scale = np.sqrt(np.where(mask, u * u + v * v, 0.0).sum(1) / mask.sum(1))[:, None]
    scale = np.maximum(scale, 1e-300)
    B = _basis(u / scale, v / scale, order, mask)
    G = np.einsum("nkp,nkq->npq", B, B)
    G += 1e-10 * np.trace(G, axis1=1, axis2=2)[:, None, None] * np.eye(npar)
    rhs = np.concatenate([np.einsum("nkp,nk->np", B, h * mask)[..., None], np.zeros((len(rows), npar, 1))], 2)
    rhs[:, 0, 1] = 1.0
    sol = np.linalg.solve(G, rhs)
    c, g0 = sol[..., 0], sol[..., 1]  # coefficients; G^-1 e_0
    wk = np.einsum("nkp,np->nk", B, g0)  # weights of the value at i
    # slopes of the surface (for the tangential-noise term) from the same fit
    # of the pilot's heights: the noisy fit's slopes are inflated by the noise
    Dp = p[idx] - p[rows][:, None, :]
    up = np.einsum("nkj,nj->nk", Dp, t1)
    vp = np.einsum("nkj,nj->nk", Dp, t2)
    hp = np.einsum("nkj,nj->nk", Dp, nrm)
    Bp = _basis(up / scale, vp / scale, order, mask)
    Gp = np.einsum("nkp,nkq->npq", Bp, Bp)
    Gp += 1e-10 * np.trace(Gp, axis1=1, axis2=2)[:, None, None] * np.eye(npar)
    cp = np.linalg.solve(Gp, np.einsum("nkp,nk->np", Bp, hp * mask)[..., None])[..., 0]
    cp[:, 1:] /= scale
    if order >= 2:
        cp[:, 3:6] /= scale
    if order >= 3:
        cp[:, 6:10] /= scale**2
    du, dv = _gradient(cp, u, v, order)
    g2 = du * du + dv * dv
    factor = 1.0 + cp[:, 1] ** 2 + cp[:, 2] ** 2 + (wk * wk * (1.0 + g2) * mask).sum(1)
    r = -c[:, 0] / np.sqrt(factor)
    return (r, vertex(rows), info) if return_info else (r, vertex(rows))


def edge_rms(L, X, *, sample=20000, seed=0):
    """The root mean square length of the edges of L's graph at a seeded
    sample of ``sample`` vertices of the points X (n, 3); 0 when there are
    none.  White noise of level sigma adds ``6 sigma^2`` to the mean square
    (both ends move), which ``denoise`` subtracts to judge the clean edges."""
    kernel = L.kernel
    x = np.ascontiguousarray(X, dtype=np.float64)
    if x.shape != (kernel.n, 3):
        raise ValueError(f"edge_rms: X must have shape ({kernel.n}, 3), got {x.shape}")
    rows = np.arange(kernel.n)
    if rows.size > sample:
        rows = np.sort(np.random.default_rng(seed).choice(rows, sample, replace=False))
    i, j = kernel.neighbours(rows)  # internal numbers
    if i.size == 0:
        return 0.0
    if kernel.reordered:  # their points, read where they are in X
        i, j = kernel.order[i], kernel.order[j]
    return float(np.sqrt(np.mean(((x[i] - x[j]) ** 2).sum(axis=1))))


def local_noise(L, X, *, return_info=False, **kw):
    """sigma from the leave-one-out residuals of ``local_residuals`` (same
    keywords): their median absolute value / 0.6745 (the MAD of a normal
    law); None when fewer than 20 vertices qualify.  With
    ``return_info=True``: ``(sigma, info)``, info as ``local_residuals``'s
    plus ``count`` (the residuals used)."""
    r, _, info = local_residuals(L, X, return_info=True, **kw)
    info["count"] = int(r.size)
    sigma = None if r.size < 20 else float(np.median(np.abs(r)) / MAD_SCALE)
    return (sigma, info) if return_info else sigma


def vertex_normals(L, Y):
    """Unit normals of the points Y (n, 3) at every vertex: the least
    principal axis of the vertex and its neighbours in L's graph (the
    off-diagonal non-zeros of K; no faces needed), by the C kernel
    ``ps_vertex_normals`` (its sign makes the largest-magnitude component
    positive).  Vertices with fewer than two neighbours (fixed or isolated
    ones, say) get (0, 0, 1).  Y must be finite (else ValueError)."""
    return L.kernel.to_external(internal_vertex_normals(L, Y))


def internal_vertex_normals(L, Y, *, internal=False):
    """``vertex_normals(L, Y)`` in the operator's internal vertex order
    (``L.kernel.to_external`` maps them back), for callers that work in
    that order; ``internal=True``: Y is in that order already."""
    kernel = L.kernel
    y = np.ascontiguousarray(Y, dtype=np.float64)
    if y.shape != (kernel.n, 3):
        raise ValueError(f"vertex_normals: Y must have shape ({kernel.n}, 3), got {y.shape}")
    if not internal:
        y = kernel.to_internal(y)
    out = np.empty((kernel.n, 3))
    check_code(lib.ps_vertex_normals(kernel.op, ptr(y), ptr(out)), "vertex_normals")
    return out
