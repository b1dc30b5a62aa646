"""Error norms of section 5.1 of *Wiener Splines*."""

import numpy as np

__all__ = ["snr_db", "l2_error", "linf_error"]


def _pair(estimate, reference):
    e = np.asarray(estimate, dtype=np.float64)
    r = np.asarray(reference, dtype=np.float64)
    if e.shape != r.shape:
        raise ValueError(f"estimate has shape {e.shape}, reference {r.shape}; they must match")
    if e.size == 0:
        raise ValueError("empty arrays have no error")
    return e, r


def snr_db(estimate, reference):
    """C/R = 20 log10(E_C / E_R) in dB (eq. 37): E_C the L2 norm of the clean
    ``reference``, E_R that of ``estimate - reference``.  ``inf`` if equal."""
    e, r = _pair(estimate, reference)
    err = np.linalg.norm((e - r).ravel())
    sig = np.linalg.norm(r.ravel())
    if err == 0:
        return np.inf
    return 20.0 * np.log10(sig / err)


def l2_error(estimate, reference):
    """Root-mean-square error ``sqrt(mean((estimate - reference)^2))``.  (The
    paper does not say how its L2 column is normalised; its values grow as
    the noise level squared, so they are a sum of squares on some scale.)"""
    e, r = _pair(estimate, reference)
    return float(np.sqrt(np.mean((e - r) ** 2)))


def linf_error(estimate, reference):
    """Maximum absolute error."""
    e, r = _pair(estimate, reference)
    return float(np.max(np.abs(e - r)))
