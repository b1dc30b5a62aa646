"""The degree (mat-vecs) each design method needs for the same low-pass
specification: lambda|mu (Taubin), windowed Fourier series (each
window, sigma auto), least squares and minimax (Remez).  Writes
docs/filter_degrees.md and prints it.

    python benchmarks/design_degree_table.py
"""

import os
import warnings

import numpy as np

from pysmooth import design as D
from pysmooth.design.minimax import lowpass, meets

# the paper's filters: k_pb = 0.1; the pass band kept within ripple, the stop
# band from k_stop on attenuated (kmax = 2, a stochastic W)
SPECS = [
    dict(k_pb=0.1, k_stop=0.3, ripple=0.05, attenuation=0.05),
    dict(k_pb=0.1, k_stop=0.3, ripple=0.01, attenuation=0.01),
    dict(k_pb=0.1, k_stop=0.2, ripple=0.01, attenuation=0.01),
    dict(k_pb=0.05, k_stop=0.15, ripple=0.01, attenuation=0.001),
]
KMAXES = [2.0, 1.5]


def design_meets(make, N, measure):
    """Whether the design make(N) exists (no ValueError) and measure(its
    response) <= 1; design warnings are silenced."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            d = make(N)
    except ValueError:
        return False
    return callable(getattr(d, "response", None)) and measure(d.response) <= 1


def smallest(make, spec, kmax, limit=3000):
    """Smallest N with meets(make(N)) <= 1 (linear scan after doubling)."""

    def ok(N):
        return design_meets(make, N, lambda f: meets(f, **spec, kmax=kmax))

    hi = 1
    while not ok(hi):
        hi *= 2
        if hi > limit:
            return None
    lo = hi // 2
    for N in range(max(lo, 1), hi + 1):
        if ok(N):
            return N
    return hi


def meets_fn(f, spec, kmax):
    k = 0.5 * kmax * (1 - np.cos(np.linspace(0, np.pi, 20001)))
    fk = f(k)
    p, s = k <= spec["k_pb"], k >= spec["k_stop"]
    return max(np.abs(fk[p] - 1).max() / spec["ripple"], np.abs(fk[s]).max() / spec["attenuation"])


def taubin_degree(spec, kmax):
    """Smallest 2 * steps of a lambda|mu filter meeting the spec, over
    k_pb in a fine grid below k_stop and lambda up to eq. (4.1)'s limit."""
    best = None
    for kpb in np.linspace(0.2 * spec["k_pb"], spec["k_stop"], 60):
        lam_max = D.taubin_limit_lambda(kpb, kmax)
        for lam in np.linspace(0.3, lam_max, 12):
            mu = 1.0 / (kpb - 1.0 / lam)
            k = 0.5 * kmax * (1 - np.cos(np.linspace(0, np.pi, 4001)))
            g = (1 - lam * k) * (1 - mu * k)
            p, s = k <= spec["k_pb"], k >= spec["k_stop"]
            for steps in range(1, 400):
                f = g**steps
                if np.abs(f[p] - 1).max() > spec["ripple"]:
                    break
                if np.abs(f[s]).max() <= spec["attenuation"]:
                    if best is None or 2 * steps < best[0]:
                        best = (2 * steps, kpb, lam)
                    break
    return best


def window_degree(spec, kmax, win):
    def make(N):
        return D.window(k_pb=spec["k_pb"], degree=N, window=win, sigma="auto", kmax=kmax)

    def ok(N):
        return design_meets(make, N, lambda f: meets_fn(f, spec, kmax))

    hi = 4
    while not ok(hi):
        hi *= 2
        if hi > 1024:
            return None
    lo = hi // 2
    while hi - lo > 1:  # bisection (windowed designs improve with N, not strictly)
        mid = (lo + hi) // 2
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi


def main():
    lines = [
        "# Degree needed per design method",
        "",
        "Produced by `python benchmarks/design_degree_table.py`. Each entry is the number of",
        "mat-vecs (the degree) of the cheapest filter of that method meeting the spec:",
        "`|f - 1| <= ripple` on `[0, k_pb]`, `|f| <= attenuation` on `[k_stop, kmax]`, checked",
        "on 20001 points uniform in the Chebyshev angle. lambda|mu: the best `k_pb`/lambda",
        "(lambda up to the stability limit of eq. 4.1) found by a grid search, degree = 2 x",
        "steps. Windowed: the paper's designs (section 5) with `k_pb` given and sigma solved",
        'so that `f(k_pb) = 1` (`sigma="auto"`), normalised to `f(0) = 1`. `lsq` and',
        "`minimax`: `pysmooth.lowpass`. Windowed degrees are found by doubling and bisection (their error is\nnot strictly monotone in N). A dash: not reached (windows: below degree 1024; lambda|mu: within 400 steps on\nthe grid of k_pb in [0.2 k_pb, k_stop] x 12 lambdas -- the response exceeds 1 + ripple\nbelow its k_pb before the stop band is attenuated; the rectangular window's Gibbs\novershoot (~9 %) never meets these ripples).",
        "",
    ]
    head = (
        "| kmax | k_pb | k_stop | ripple | atten. | lambda\\|mu | "
        + " | ".join(f"window {w}" for w in D.WINDOWS)
        + " | lsq | minimax |"
    )
    lines += [head, "|" + "---|" * (head.count("|") - 1)]
    for kmax in KMAXES:
        for spec in SPECS:
            tb = taubin_degree(spec, kmax)
            wins = [window_degree(spec, kmax, w) for w in D.WINDOWS]
            lsq = lowpass(method="lsq", kmax=kmax, **spec).degree
            mm = lowpass(method="minimax", kmax=kmax, **spec).degree
            cell = lambda v: "-" if v is None else str(v)
            lines.append(
                f"| {kmax:g} | {spec['k_pb']:g} | {spec['k_stop']:g} | {spec['ripple']:g} | "
                f"{spec['attenuation']:g} | {cell(tb[0] if tb else None)} | "
                + " | ".join(cell(w) for w in wins)
                + f" | {lsq} | {mm} |"
            )
            print(lines[-1], flush=True)
    lines += [
        "",
        "kmax = 1.5 is about what the Lanczos bound (`pysmooth.estimate_kmax`)",
        "gives for uniform Laplacians of triangle meshes (top eigenvalue ~1.49); designing on",
        "it instead of Gershgorin's 2 lowers every Chebyshev degree.",
        "",
    ]
    out = os.path.join(os.path.dirname(__file__), "..", "docs", "filter_degrees.md")
    with open(out, "w") as fh:
        fh.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
