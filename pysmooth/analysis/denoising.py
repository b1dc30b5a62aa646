"""Parameter-free spectral Wiener denoising of per-vertex signals
(*Wiener Splines* section 4, carried from Fourier space to the spectrum of
the mesh operator K; docs/spectrum.md, "Wiener denoising").

``denoise(L, X)``:

1. estimates the power spectrum of X over ``bands`` (default 32) bands of
   eigenvalues uniform in the Chebyshev angle ``arccos(1 - 2k/kmax)`` --
   finer at low frequency, where a mesh's geometry lives -- from Chebyshev
   moments (``pysmooth.analysis.moments``);
2. estimates the spectral shape of white noise on this operator, ``w_j =
   E||P_j z||_M^2`` for unit white noise z (not flat unless the mass is:
   vertex degrees vary), from the moments of a few seeded random probes
   (Hutchinson's trace estimator; ``pysmooth.analysis.risk.probe_moments``);
3. estimates the noise level sigma (``pysmooth.analysis.noise``): from the
   high bands of the spectrum, and for vertex coordinates also from the
   residuals of local cubic fits, whichever is smaller (both err upwards,
   by whatever the clean signal holds at high frequency);
4. forms the band gains of least risk: the Wiener gain ``G_j = S_j / (S_j +
   N_j) = 1 - sigma^2 d w_j / E_j`` made non-increasing and clipped to
   [0, 1] (``monotone_gain``: per band, Stein's unbiased risk estimate is
   ``E_j (G_j - G*_j)^2`` plus a constant, so the best such gains are the
   weighted isotonic regression of the Wiener gains), interpolates them
   smoothly in the angle with ``G(0) = 1``, fits them by a Chebyshev
   polynomial and applies it with the C kernel (``pysmooth.filter``); SURE
   of the applied filter (``pysmooth.analysis.risk``) is returned in the
   info.

With ``split`` (vertex coordinates; by default on meshes of at most
4,000,000 vertices) the displacement is cut into its parts along and across
the normals of the Wiener result, and each part gets its own band gains,
those that minimise SURE for that part: the tangential part (the sampling
of the surface) and the normal part (its shape) have different spectra.

One gain is used for all columns (rotating the coordinates rotates the
result) unless ``per_column=True``.
"""

import numpy as np

from .._core import check as check_code
from .._core import lib, ptr
from .._core import validate as check
from .._core.blas import one_blas_thread
from ..apply import filter as apply_filter
from ..apply import filter_internal
from ..design import ChebyshevDesign
from . import noise as noise_estimators
from . import risk
from .common import as_laplacian, mass_of
from .moments import (
    band_energies,
    chebyshev_interval,
    chebyshev_moments,
    chebyshev_node_fit,
    chebyshev_terms,
    theta_edges,
)

# vertices above which the defaults cut the work: 128 mat-vecs of moments, one
# probe, a degree-64 gain (on the 10^6-vertex bunny as good as 4 probes and a
# degree-128 gain: docs/spectrum.md, "Wiener denoising")
LARGE = 250_000
PILOT_DEGREE = 64  # degree of the Wiener pilot whose normals the local estimator uses
LOCAL_VALID = 0.6  # the local estimate is used while sigma_spectral <= this x the median edge length
# split="auto" splits up to this many vertices: the split keeps the normal
# component of every Chebyshev term, (split degree + 1) x 8 bytes a vertex
# (264 at the large-mesh degree 32: about 1 GB here)
SPLIT_MAX = 4_000_000


def noise_shape(L, edges, *, degree, kmax, probes=16, seed=0, mass=None):
    """Expected energy per band of unit-variance white noise (one column),
    estimated from ``probes`` seeded Rademacher vectors."""
    tau = risk.probe_moments(L, degree, kmax=kmax, probes=probes, seed=seed, mass=mass)
    return band_energies(tau[:, None], edges, kmax)[:, 0]


def estimate_noise(E, w, d):
    """sigma from band energies E (summed over d columns) and the white-noise
    shape w: the noise-normalised spectrum r_j = E_j / (d w_j) over the
    upper half of the bands holding eigenvalues; its asymptote towards high
    frequency is sigma^2.  A low quantile (not the minimum, which one noisy
    band would bias low) estimates it.  (``pysmooth.choose_passband`` uses
    this rule; ``denoise`` uses ``pysmooth.analysis.noise.spectral_noise``,
    whose median over the top quarter is not biased low by the scatter of
    the band estimates.)"""
    w = np.asarray(w, float)
    valid = w > 1e-3 * w.max()
    idx = np.flatnonzero(valid)
    upper = idx[idx.size // 2 :]
    r = E[upper] / (d * w[upper])
    r = np.sort(r)
    q = r[: max(2, r.size // 4)]
    return float(np.sqrt(max(np.median(q), 0.0)))


def wiener_gain(E, w, sigma, d):
    """G_j = max(0, 1 - sigma^2 d w_j / E_j) per band."""
    with np.errstate(divide="ignore", invalid="ignore"):
        G = 1.0 - (sigma**2) * d * np.asarray(w) / np.asarray(E)
    w = np.asarray(w, float)
    # bands holding no eigenvalues (above the top of the spectrum): cut
    G = np.where((np.asarray(E) > 0) & (w > 1e-3 * w.max()), G, 0.0)
    return np.clip(G, 0.0, 1.0)


def isotonic_decreasing(y, weights):
    """The non-increasing sequence nearest to y in the weighted least-squares
    sense (pool adjacent violators)."""
    vals, wts, cnts = [], [], []
    for yi, wi in zip(np.asarray(y, float), np.maximum(np.asarray(weights, float), 1e-300)):
        vals.append(yi)
        wts.append(wi)
        cnts.append(1)
        while len(vals) > 1 and vals[-2] < vals[-1]:
            wsum = wts[-2] + wts[-1]
            v = (vals[-2] * wts[-2] + vals[-1] * wts[-1]) / wsum
            c = cnts[-2] + cnts[-1]
            del vals[-1], wts[-1], cnts[-1]
            vals[-1], wts[-1], cnts[-1] = v, wsum, c
    return np.repeat(vals, cnts)


def monotone_gain(E, w, sigma, d):
    """The non-increasing band gains of least risk: with a gain constant on
    each band SURE is ``sum_j E_j (G_j - G*_j)^2 + const``, ``G*_j = 1 -
    sigma^2 d w_j / E_j`` the unclipped Wiener gain, so the best
    non-increasing gains in [0, 1] are the isotonic regression of G* with
    weights E_j, clipped.  Pure-noise bands whose energy came out a little
    above the noise's keep no spurious gain (``wiener_gain`` gives them
    ``1 - 1/(1 + eps)``), and a gain never rises again towards high
    frequency."""
    E = np.asarray(E, float)
    w = np.asarray(w, float)
    valid = (E > 0) & (w > 1e-3 * w.max())
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(valid, 1.0 - (sigma**2) * d * w / np.where(valid, E, 1.0), 0.0)
    return np.clip(isotonic_decreasing(g, np.where(valid, E, 0.0)), 0.0, 1.0)


def _nodes(edges, kmax):
    """Interpolation nodes of the gains in the angle: 0, the band centres."""
    th_e = np.arccos(np.clip(1 - 2 * np.asarray(edges) / kmax, -1, 1))
    return np.concatenate([[0.0], 0.5 * (th_e[:-1] + th_e[1:])])


def _fit(xs, ys, degree):
    """Chebyshev coefficients (in t = cos theta) of degree ``degree`` of the
    function linear in theta through (xs, ys), constant after the last
    node; by interpolation at Chebyshev nodes."""
    M = 2 * degree + 2
    nodes = np.pi * (np.arange(M) + 0.5) / M
    vals = np.interp(nodes, np.concatenate([xs, [np.pi]]), np.concatenate([ys, [ys[-1]]]))
    return chebyshev_node_fit(vals, degree)


def gain_design(edges, G, kmax, degree):
    """A Chebyshev design of ``degree`` through the band gains: G_j at the
    band centres (in angle), linear in angle between them, ``G(0) = 1``;
    fitted by interpolation at Chebyshev nodes, then ``f(0) = 1`` exactly."""
    xs = _nodes(edges, kmax)
    c = _fit(xs, np.concatenate([[1.0], G]), degree)
    c[0] = 1.0 - c[1:].sum()
    return ChebyshevDesign(c, kmax=kmax, name=f"wiener(bands={len(G)}, N={degree})")


def hat_coefficients(edges, kmax, degree):
    """(bands + 1, degree + 1) Chebyshev coefficients of the hat functions
    of ``gain_design``'s interpolation (node 0 at k = 0, then the band
    centres): ``gain_design(edges, G, ...)`` is ``[1, G] @ hats`` up to the
    final ``f(0) = 1`` correction, and the hats sum to one."""
    xs = _nodes(edges, kmax)
    eye = np.eye(xs.size)
    return np.array([_fit(xs, eye[j], degree) for j in range(xs.size)])


def _monotone_qp(C, q, G0):
    """argmin over non-increasing G in [0, 1] of (G - 1)^T C (G - 1) + 2 q^T G
    (C symmetric positive semi-definite).  With ``G_j = sum_{l >= j} delta_l``,
    ``delta >= 0`` the gains are non-increasing and non-negative: a bounded
    least-squares problem (a small ridge towards G0 settles directions C
    cannot see: bands holding no eigenvalue).  It leaves out G_1 <= 1; when
    its solution breaks that, the convex problem's optimum has G_1 = 1
    (it lies on the constraint its relaxation breaks), so G_1 is fixed and
    the rest solved the same way."""
    from scipy.optimize import lsq_linear

    m = C.shape[0]
    C = 0.5 * (C + C.T)
    # C is a Gram matrix made by differences (the tangential part's is the
    # full one minus the normal one): rounding can leave it slightly
    # indefinite, most where a part holds almost no energy (a flat patch's
    # tangential part), so its negative eigenvalues are cut to 0
    scale = max(float(np.trace(C)) / max(m, 1), float(np.abs(q).max(initial=0.0)), 1e-300)
    ridge = 1e-8 * scale
    G = np.ones(m)
    for k in range(m):
        # gains k.. free, 0..k-1 fixed at 1: the same problem on C[k:, k:]
        lam, vec = np.linalg.eigh(C[k:, k:])
        d = np.sqrt(np.maximum(lam, 0.0) + ridge)
        # (G - 1)^T C (G - 1) + 2 q^T G + ridge |G - G0|^2 = |R G - b|^2 + const
        # with R = diag(d) vec^T (R^T R = C + ridge I)
        R = d[:, None] * vec.T
        b = (vec.T @ (C[k:, k:] @ np.ones(m - k) - q[k:] + ridge * G0[k:])) / d
        U = np.triu(np.ones((m - k, m - k)))
        delta = lsq_linear(R @ U, b, bounds=(0.0, np.inf), method="bvls").x
        Gk = U @ delta
        if Gk[0] <= 1.0:
            G[k:] = np.clip(Gk, 0.0, 1.0)
            return G
    return G


def _weighted_gram(T, m):
    """``(T * m) @ T.T`` for a (terms, n) array T and weights m (n,), by the
    C kernel ``ps_weighted_gram``: sums over fixed blocks of vertices, so
    the same bits on any machine and in any thread (a BLAS product's bits
    depend on its thread count), and no (terms, n) temporary (at 4 * 10^6
    vertices and 33 terms that would be 1 GB)."""
    T = np.ascontiguousarray(T, dtype=np.float64)
    k, n = T.shape
    w = np.ascontiguousarray(m, dtype=np.float64)
    G = np.empty((k, k))
    work_bytes = int(lib.ps_weighted_gram_work_size(n, k))
    work = np.empty(max(-(-work_bytes // 8), 1))
    check_code(lib.ps_weighted_gram(n, k, ptr(T), n, ptr(w), ptr(G), ptr(work), work_bytes), "Gram matrix")
    return G


def _normal_components(t, nrm, out=None, work=None):
    """``sum_i t[:, i] nrm[:, i]`` for (n, 3) arrays, summed as (0 + 2) + 1
    on any machine (``np.einsum("ni,ni->n")``'s order with AVX-512, whose
    bits it keeps there), a third faster than einsum; ``work``: an (n, 3)
    scratch array for the products."""
    p = np.multiply(t, nrm, out=work)
    out = np.add(p[:, 0], p[:, 2], out=out)
    out += p[:, 1]
    return out


def _normal_terms(L, x, nrm, degree, kint):
    """(degree + 1, n): the normal components ``nrm . T_j(I - 2K/kint) x`` of
    the Chebyshev terms of x (both in the internal vertex order), in
    ``_normal_components``'s order; from the third term on one sweep of the
    C kernel ``ps_chebyshev_normal_step`` a term (the recurrence of
    ``chebyshev_terms``, the same bits)."""
    Tn = np.empty((degree + 1, x.shape[0]))
    terms = chebyshev_terms(L, x, min(degree, 1), kmax=kint, internal=True)
    t0 = next(terms)[1]
    _normal_components(t0, nrm, out=Tn[0])
    if degree < 1:
        return Tn
    t1 = next(terms)[1]
    _normal_components(t1, nrm, out=Tn[1])
    # the generator's own arrays (t0 a copy of x), left to this loop
    op, a = L.kernel.op, 2.0 / float(kint)
    for j in range(2, degree + 1):
        check_code(
            lib.ps_chebyshev_normal_step(op, a, ptr(t1), ptr(t0), ptr(nrm), ptr(Tn[j])), "normal terms"
        )
        t0, t1 = t1, t0
    return Tn


def _split_gains(L, x, y, mu, edges, kint, tau, sigma, degree, mass, split_bands=None, split_degree=None):
    """Band gains for the normal and the tangential part of the displacement
    (SURE, in the mass norm), over the hats H_j = h_j(K) x and the normals
    of y (both in the operator's internal vertex order; the result is in
    vertex order): for each part the box-constrained quadratic SURE of
    ``sum_j (G_j - 1) P H_j`` with divergence ``tr(M h_j)`` (normal part)
    or twice it.

    With ``h_j = sum_k c_jk T_k`` the Gram matrices need no hat signal: the
    full one is ``c G c^T`` with ``G_kl = <T_k x, T_l x>_M = (mu_{k+l} +
    mu_{|k-l|}) / 2`` from the moments ``mu`` (summed over the columns), and
    the normal one is the same over the normal components ``n . T_k x``,
    which one recurrence of ``degree`` mat-vecs gives.  The result takes one
    filter more (the tangential gains')."""
    large = x.shape[0] > LARGE
    edges = theta_edges(len(edges) - 1 if split_bands is None else split_bands, kint)
    degree = min(degree, 32 if large else 64) if split_degree is None else min(split_degree, degree)
    Hc = hat_coefficients(edges, kint, degree)  # (hats, degree + 1)
    m = mass_of(L, mass)
    kernel = L.kernel
    nrm, m_i = noise_estimators.internal_vertex_normals(L, y, internal=True), kernel.to_internal(m)
    del y
    Tn = _normal_terms(L, x, nrm, degree, kint)
    k = np.arange(degree + 1)
    G_full = 0.5 * (mu[k[:, None] + k[None, :]] + mu[np.abs(k[:, None] - k[None, :])])
    Cf = Hc @ G_full @ Hc.T
    Cn = Hc @ _weighted_gram(Tn, m_i) @ Hc.T
    Ct = Cf - Cn
    t = np.array([risk.trace(tau, Hc[j]) for j in range(len(Hc))])
    s2 = float(sigma) ** 2
    # node 0 (k = 0) keeps gain 1: solve for the others
    G0 = np.ones(len(Hc) - 1)
    gn = _monotone_qp(Cn[1:, 1:], s2 * t[1:], G0)
    gt = _monotone_qp(Ct[1:, 1:], 2 * s2 * t[1:], G0)
    Gn = np.concatenate([[1.0], gn])
    Gt = np.concatenate([[1.0], gt])
    # normal displacement sum_j (Gn_j - 1) n . H_j (a scalar per vertex), and
    # the tangential part of sum_j (Gt_j - 1) H_j = f_t(K) x - x
    # numpy's own loop, not a BLAS product (whose bits depend on its thread count)
    Dn = np.einsum("j,ji->i", (Gn - 1.0) @ Hc, Tn)
    del Tn  # (degree + 1) x 8 bytes a vertex: not held through the filter below
    Dfull = filter_internal(L, x.copy(), ChebyshevDesign(Gt @ Hc, kmax=kint)) - x
    Dt = Dfull - _normal_components(Dfull, nrm)[:, None] * nrm
    out = kernel.to_external(x + Dn[:, None] * nrm + Dt)
    sure = (
        float((Gn - 1) @ Cn @ (Gn - 1) + (Gt - 1) @ Ct @ (Gt - 1))
        + 2 * s2 * float(t @ (Gn - 1) + 2 * t @ (Gt - 1))
        + 3 * s2 * float(tau[0])
    )
    return out, Gn[1:], Gt[1:], sure


def _denoise_in_noise_axes(L, x, was_1d, *, noise, return_info, **kw):
    """``per_column=True`` in the principal axes of the residual of a Wiener
    pilot (its M-weighted covariance), rotated back."""
    if noise is not None:
        raise ValueError("per_column='axes' estimates the noise itself: give noise=None")
    pilot, _ = denoise(L, x, geometry=False, **kw)
    m = mass_of(L, kw.get("mass"))
    R = x - pilot
    _, Q = np.linalg.eigh(_weighted_gram(R.T, m))
    Q = Q[:, ::-1]  # strongest noise first
    Yq, sq, info = denoise(L, x @ Q, per_column=True, geometry=False, return_info=True, **kw)
    Y = Yq @ Q.T
    out = Y.reshape(-1) if was_1d else Y
    if return_info:
        info.update(axes=Q)
        return out, sq, info
    return out, sq


@one_blas_thread()
def denoise(
    L,
    X,
    *,
    noise=None,
    bands=32,
    degree=None,
    filter_degree=None,
    per_column=False,
    kmax=None,
    mass=None,
    probes=None,
    seed=0,
    return_info=False,
    geometry="auto",
    split="auto",
    split_bands=None,
    split_degree=None,
):
    """Spectral Wiener denoising of X on the operator L.

    L : pysmooth.Laplacian (build it from the noisy mesh; uniform
        weights recommended: they do not depend on the noisy geometry).
    X : (n,) or (n, d) signal: coordinates, colours, any per-vertex data.
    noise : the noise standard deviation per component (same units as X),
        or None to estimate it.
    bands : bands of the spectrum estimate (uniform in the Chebyshev angle).
    degree : mat-vecs of the moment estimates (2 degree moments); default
        256, or 128 above 250,000 vertices.
    filter_degree : degree of the applied gain polynomial (default degree,
        or 64 above 250,000 vertices).
    per_column : one gain and one noise level per column instead of one
        shared gain (then ``noise`` may hold one level per column, and the
        returned sigma does); "axes": the same in the principal axes of the
        noise (of the high-frequency residual ``X - pilot``), for noise that
        is stronger along some direction (a scanner's view direction).
    kmax : Chebyshev interval, default ``L.kmax`` (must bound the spectrum).
    mass : inner product when ``L.mass`` is None (default Euclidean).
    probes : Hutchinson probes of the white-noise shape and the traces;
        default 16, or 1 above 250,000 vertices (each band then holds so
        many eigenvalues that one probe estimates its trace as well).
    geometry : "auto" (default), True or False: whether X holds the vertex
        coordinates of the mesh L was built from, so that the noise level
        may also be estimated from local surface fits
        (``pysmooth.analysis.noise.local_noise``).  "auto": when X has 3
        columns, one gain is shared and most vertices have a well-defined
        tangent plane.
    split : True, False or "auto" (default): filter the normal and
        tangential parts of the displacement with separate SURE-optimal
        band gains (X must be vertex coordinates; the result is then no
        longer one polynomial filter of X).  "auto": split when X has 3
        columns, one gain is shared, ``geometry`` is not False, L is not a
        volume's (``L.volume``) and has at most 4,000,000 vertices (the
        split keeps 264 bytes a vertex above 250,000 vertices, 520
        below).  Splitting lowered the vertex error
        on every row of benchmarks/denoise_benchmark.py
        (docs/denoise_results.md) for 1.5-4x the time of one shared gain.
    split_bands, split_degree : bands and polynomial degree of the split
        gains (default ``bands``, and 64, or 32 above 250,000 vertices).

    Returns ``(Y, sigma)``: the denoised signal (X's shape) and the noise
    level used (with ``per_column=True`` one per column); with ``return_info=True`` also a dict with the edges, band
    energies, white-noise shape, gains, the design, both noise estimates
    (``sigma_spectral``, ``sigma_local``) and ``sure``, the risk estimate of
    the result in the mass norm (summed over columns).
    """
    as_laplacian(L)
    x, was_1d = check.signal(X, L.n, name="X")
    n, d = x.shape
    if per_column == "axes":
        return _denoise_in_noise_axes(
            L,
            x,
            was_1d,
            noise=noise,
            bands=bands,
            degree=degree,
            filter_degree=filter_degree,
            kmax=kmax,
            mass=mass,
            probes=probes,
            seed=seed,
            return_info=return_info,
        )
    if per_column not in (False, True):
        raise ValueError(f"per_column must be False, True or 'axes', got {per_column!r}")
    large = n > LARGE
    degree = (128 if large else 256) if degree is None else check.count(degree, "degree", minimum=4)
    probes = (1 if large else 16) if probes is None else check.count(probes, "probes", minimum=1)
    nb = check.count(bands, "bands", minimum=2)
    if filter_degree is None:
        fdeg = min(degree, 64) if large else degree
    else:
        fdeg = check.count(filter_degree, "filter_degree", minimum=1)
    if fdeg > degree:
        raise ValueError(f"filter_degree ({fdeg}) must not exceed degree ({degree}): SURE needs its square")
    if geometry not in ("auto", True, False):
        raise ValueError(f"geometry must be 'auto', True or False, got {geometry!r}")
    if split == "auto":
        split = d == 3 and not per_column and geometry is not False and not L.volume and n <= SPLIT_MAX
    elif split not in (False, True):
        raise ValueError(f"split must be True, False or 'auto', got {split!r}")
    if split and (d != 3 or per_column):
        raise ValueError("split=True needs (n, 3) vertex coordinates and one shared gain")
    kint = chebyshev_interval(L, kmax)
    edges = theta_edges(nb, kint)
    # the signal's moments and the probes' in one pass over the operator
    both, _ = chebyshev_moments(
        L, np.hstack([x, risk.rademacher(n, probes, seed)]), degree, kmax=kint, mass=mass, per_column=True
    )
    mu, tau = both[:, :d], both[:, d:].mean(axis=1)
    E = band_energies(mu, edges, kint)  # (bands, d)
    w = band_energies(tau[:, None], edges, kint)[:, 0]
    Es = E.sum(axis=1)
    sigma_spec = noise_estimators.spectral_noise(Es, w, d)
    sigma_local = None
    if noise is None:
        sigma = sigma_spec
        use_geometry = geometry is True or (geometry == "auto" and d == 3 and not per_column)
        if use_geometry and d == 3 and geometry == "auto":
            # the local estimate is not used where the noise is large against the
            # edges (below): the same check before the pilot is made, on the
            # clean edges' RMS length judged from the noisy ones (a sigma_spec
            # read too high judges them too short: 6 sigma^2 is far below the
            # square of the edges of a coarse mesh, where that happens)
            e2 = noise_estimators.edge_rms(L, x, seed=seed) ** 2 - 6 * sigma_spec**2
            use_geometry = sigma_spec <= LOCAL_VALID * np.sqrt(max(e2, 0.0))
        if use_geometry and d == 3:
            pilot = apply_filter(
                L, x, gain_design(edges, wiener_gain(Es, w, sigma_spec, d), kint, min(PILOT_DEGREE, fdeg))
            )
            est = noise_estimators.local_noise(L, x, pilot=pilot, seed=seed, return_info=True)
            sigma_local, linfo = est
            usable = (
                sigma_local is not None
                and linfo["fraction"] >= (0.0 if geometry is True else 0.5)
                and sigma_spec <= LOCAL_VALID * linfo["edge"]
            )
            if usable:
                sigma = min(sigma_spec, sigma_local)
    elif per_column and np.ndim(noise) == 1:
        sigma = np.array([check.positive_number(v, "noise", allow_zero=True) for v in noise])
        if sigma.size != d:
            raise ValueError(f"noise must be one number or {d} (one per column), got {sigma.size}")
    else:
        sigma = check.positive_number(noise, "noise", allow_zero=True)
    if per_column and noise is None:
        # one level per column: colour channels, or scanner noise along an axis
        sigma = np.array([noise_estimators.spectral_noise(E[:, j], w, 1) for j in range(d)])
    info = dict(edges=edges, energy=E, noise_shape=w, sigma_spectral=sigma_spec, sigma_local=sigma_local)
    if per_column:
        Y = np.empty_like(x)
        designs = []
        sure = 0.0
        sig = np.broadcast_to(np.asarray(sigma, float), (d,))
        for j in range(d):
            G = monotone_gain(E[:, j], w, sig[j], 1)
            dj = gain_design(edges, G, kint, fdeg)
            Y[:, j] = apply_filter(L, x[:, j], dj)
            designs.append(dj)
            sure += risk.sure(mu[:, j], tau, dj.coeffs, sig[j], 1)
        gains = None
        design = designs
    else:
        gains = monotone_gain(Es, w, sigma, d)
        design = gain_design(edges, gains, kint, fdeg)
        sure = risk.sure(mu.sum(axis=1), tau, design.coeffs, sigma, d)
        if split:  # in the internal vertex order throughout: no permutations between the steps
            x_int = L.kernel.to_internal(x)
            Y, gn, gt, sure = _split_gains(
                L, x_int, filter_internal(L, x_int.copy(), design), mu.sum(axis=1), edges, kint,
                tau, sigma, fdeg, mass, split_bands, split_degree,
            )  # fmt: skip
            info.update(gain_normal=gn, gain_tangential=gt)
        else:
            Y = apply_filter(L, x, design)
    out = Y.reshape(n) if was_1d else Y
    if return_info:
        info.update(gain=gains, design=design, sure=sure)
        return out, sigma, info
    return out, sigma
