"""Lambda-mu designs (paper section 4): ``((1 - lam k)(1 - mu k))^steps``,
the parameter relation ``k_pb = 1/lam + 1/mu``, the stability limit of
eq. (4.1) and the staged schedules of Fig. 5."""

import warnings

import numpy as np

from .._core import validate as check
from .base import ProductDesign, UnstableDesignWarning


class TaubinDesign(ProductDesign):
    """``((1 - lam k)(1 - mu k))^steps``: a ``ProductDesign`` that keeps
    its parameters (``lam``, ``mu``, ``steps``, ``k_pb = 1/lam + 1/mu``)."""

    def __init__(self, lam, mu, steps, *, kmax=2.0, k_pb=None):
        if k_pb is None:
            k_pb = 1.0 / lam + 1.0 / mu
        super().__init__(
            np.tile([lam, mu], steps),
            kmax=kmax,
            k_pb=k_pb,
            name=f"taubin(lam={lam:g}, mu={mu:g}, steps={steps})",
        )
        self.lam = float(lam)
        self.mu = float(mu)
        self.steps = int(steps)


def taubin_limit_lambda(k_pb, kmax=2.0):
    """Largest lambda for which ``(1 - lam k)(1 - mu k)`` with
    ``1/lam + 1/mu = k_pb`` stays >= -1 on ``[0, kmax]`` (eq. 4.1 for
    kmax = 2): ``2 / (k_pb + sqrt(k_pb^2 + 2 kmax (kmax - k_pb)))``."""
    k_pb = check.positive_number(k_pb, "k_pb")
    kmax = check.positive_number(kmax, "kmax")
    return 2.0 / (k_pb + np.sqrt(k_pb * k_pb + 2.0 * kmax * (kmax - k_pb)))


def lam_mu(*, lam=None, mu=None, k_pb=None):
    """(lam, mu, k_pb) from any two of them (``k_pb = 1/lam + 1/mu``),
    validated: lam > 0, mu < 0, 0 < lam < -mu."""
    given = sum(v is not None for v in (lam, mu, k_pb))
    if given != 2:
        raise ValueError("give exactly two of lam, mu and k_pb (k_pb = 1/lam + 1/mu)")
    if lam is not None:
        lam = check.positive_number(lam, "lam")
    if k_pb is not None:
        k_pb = check.positive_number(k_pb, "k_pb")
    if mu is not None:
        if isinstance(mu, bool) or not np.isfinite(float(mu)) or float(mu) >= 0:
            raise ValueError(f"mu must be negative and finite, got {mu}")
        mu = float(mu)
    if mu is None:
        if k_pb >= 1.0 / lam:
            raise ValueError(f"k_pb = {k_pb} must be smaller than 1/lam = {1.0 / lam:g} for mu < 0")
        mu = 1.0 / (k_pb - 1.0 / lam)
    elif lam is None:
        if k_pb <= 1.0 / mu:
            raise ValueError("no positive lam gives this k_pb and mu")
        lam = 1.0 / (k_pb - 1.0 / mu)
    else:
        k_pb = 1.0 / lam + 1.0 / mu
        if not k_pb > 0:
            raise ValueError(
                f"lam = {lam} and mu = {mu} give k_pb = 1/lam + 1/mu = {k_pb:g}; "
                "a low-pass filter needs 0 < lam < -mu"
            )
    return lam, mu, k_pb


def _warn_if_unstable(design, k_pb, kmax, what):
    k = np.linspace(k_pb, kmax, 2001)
    peak = float(np.max(np.abs(design.response(k))))
    if peak > 1.0 + 1e-9:
        warnings.warn(
            f"{what} is unstable on [0, {kmax:g}]: |f(k)| reaches {peak:.4g} > 1 in the stop band "
            f"[{k_pb:g}, {kmax:g}] (eq. 4.1: for k_pb = {k_pb:g} keep lam below "
            f"{taubin_limit_lambda(k_pb, kmax):.4f})",
            UnstableDesignWarning,
            stacklevel=3,
        )


def taubin(*, lam=None, mu=None, k_pb=None, steps=10, kmax=2.0):
    """The lambda-mu filter ``((1 - lam k)(1 - mu k))^steps`` (section 4).

    Give any two of ``lam`` (> 0), ``mu`` (< 0) and ``k_pb = 1/lam + 1/mu``.
    ``steps`` counts lambda|mu pairs, as MeshLab's ``stepsmoothnum`` does, so
    ``degree == 2 * steps``.  A choice with ``|f| > 1`` somewhere in
    ``[k_pb, kmax]`` (lambda beyond eq. 4.1) issues an
    ``UnstableDesignWarning``; k_pb outside ``(0, kmax]`` is a
    ValueError.
    """
    lam, mu, k_pb = lam_mu(lam=lam, mu=mu, k_pb=k_pb)
    steps = check.count(steps, "steps", minimum=0)
    kmax = check.positive_number(kmax, "kmax")
    if k_pb > kmax:
        raise ValueError(f"k_pb = {k_pb:g} is outside (0, kmax] = (0, {kmax:g}]")
    design = TaubinDesign(lam, mu, steps, kmax=kmax, k_pb=k_pb)
    if steps:
        _warn_if_unstable(design, k_pb, kmax, f"taubin(lam={lam:g}, mu={mu:g})")
    return design


def taubin_schedule(*, k_pb, lams, steps, kmax=2.0):
    """Staged lambda-mu smoothing at one pass-band (section 4, Fig. 5).

    ``lams`` (increasing) and ``steps`` (pairs per stage) give the stages:
    a small, stable lambda first makes the signal band-limited, then larger
    lambdas (faster roll-off, possibly unstable on their own) run at the same
    ``k_pb``.  Only the whole schedule's response is checked for stability.
    """
    k_pb = check.positive_number(k_pb, "k_pb")
    lams = [check.positive_number(l, "lams[i]") for l in np.atleast_1d(lams)]
    steps = np.atleast_1d(steps)
    if steps.size == 1:
        steps = np.repeat(steps, len(lams))
    if len(steps) != len(lams):
        raise ValueError("steps must be one number or one per stage")
    factors = []
    for lam, st in zip(lams, steps):
        lam, mu, _ = lam_mu(lam=lam, k_pb=k_pb)
        factors += [lam, mu] * check.count(int(st), "steps[i]")
    design = ProductDesign(
        factors,
        kmax=kmax,
        k_pb=k_pb,
        name=f"taubin_schedule(k_pb={k_pb:g}, lams={lams}, steps={list(map(int, steps))})",
    )
    if factors:
        _warn_if_unstable(design, k_pb, kmax, "the schedule")
    return design
