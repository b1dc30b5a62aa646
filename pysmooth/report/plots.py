"""Plots of transfer functions and spectra (matplotlib: the ``plot``
extra), written atomically."""

import numpy as np

from .._core.optional import require
from .._core.plotting import mark_frequency


def plot_transfer_functions(meths, mapping, path):
    matplotlib = require("matplotlib", "plot")

    matplotlib.use("Agg")
    plt = require("matplotlib.pyplot", "plot")

    from ..files import savefig_atomic

    k = np.linspace(0, 2, 1001)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), dpi=110)
    styles = {
        "ml_taubin": dict(color="tab:red", lw=2.2),
        "ml_laplacian": dict(color="tab:orange", ls="--"),
        "ml_hc": dict(color="tab:purple", ls="--"),
        "ps_lambda_mu": dict(color="k", ls=":", lw=1.2),
        "ps_window_same_cost": dict(color="tab:blue", lw=1.8),
        "ps_window_same_attenuation": dict(color="tab:green", lw=1.5),
    }
    for ax, db in zip(axes, (False, True)):
        for m in meths:
            if m.response is None:
                continue
            f = np.asarray(m.response(k), dtype=float)
            y = 20 * np.log10(np.maximum(np.abs(f), 1e-8)) if db else f
            label = m.label + (" (model)" if m.tf_note.startswith("model") else "")
            ax.plot(k, y, label=label, **styles.get(m.key, {}))
        for x, text, grey in ((mapping["k_pb"], "k_pb", "0.4"), (mapping["k_sb"], "k_sb", "0.6")):
            mark_frequency(ax, x, text, color=grey, fontsize=7.5)
        ax.set_xlim(0, 2)
        ax.set_xlabel("k (eigenvalue of the uniform Laplacian)")
        ax.grid(alpha=0.3)
        if db:
            ax.set_ylim(-120, 10)
            ax.set_ylabel("|f(k)| [dB]")
            ax.set_title("magnitude, dB", fontsize=10, pad=14)
        else:
            ax.set_ylim(-0.25, 1.1)
            ax.set_ylabel("f(k)")
            ax.set_title(
                f"transfer functions (k_pb = {mapping['k_pb']:.4f}, k_sb = {mapping['k_sb']:g})",
                fontsize=10,
                pad=14,
            )
    # one legend for both panels, below them: never on a curve
    handles, labels = axes[0].get_legend_handles_labels()
    ncol = min(len(labels), 3) or 1
    rows = -(-len(labels) // ncol)
    legend_in = 0.18 * rows + 0.2  # inches
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, legend_in / fig.get_figheight(), 1, 1))
    savefig_atomic(fig, path)
    plt.close(fig)


def plot_spectrum(edges, energy, *, ax=None, path=None, title=None, log=True):
    """Bars of energy per band on a log scale, like the paper's Fig. 10.
    Draws on ``ax`` (or a new figure) and saves to ``path`` (atomically)
    when given; returns the axes."""
    matplotlib = require("matplotlib", "plot")

    if ax is None and path is not None:
        matplotlib.use("Agg", force=False)
    plt = require("matplotlib.pyplot", "plot")

    edges = np.asarray(edges, dtype=float)
    e = np.asarray(energy, dtype=float)
    if e.ndim == 2:
        e = e.sum(axis=1)
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3.5))
    total = e.sum() if e.sum() > 0 else 1.0
    frac = np.maximum(e / total, 1e-300)
    ax.bar(edges[:-1], frac, width=np.diff(edges), align="edge", edgecolor="k", linewidth=0.4)
    if log:
        ax.set_yscale("log")
        pos = frac[frac > 1e-300]
        ax.set_ylim(max(pos.min() / 3, 1e-18) if pos.size else 1e-18, 1.5)
    ax.set_xlim(edges[0], edges[-1])
    ax.set_xlabel("k (eigenvalue of K)")
    ax.set_ylabel("fraction of energy")
    if title:
        ax.set_title(title)
    if path is not None:
        from ..files import savefig_atomic

        savefig_atomic(fig or ax.figure, path, dpi=120, bbox_inches="tight")
        if fig is not None:
            plt.close(fig)
    return ax


def plot_designs(designs, path, *, kmax=2.0, db=False, title=None, marks=()):
    """Plot transfer functions over [0, kmax] to a PNG (atomically)."""
    matplotlib = require("matplotlib", "plot")

    matplotlib.use("Agg")
    plt = require("matplotlib.pyplot", "plot")
    import numpy as np

    from ..files import savefig_atomic

    k = np.linspace(0, kmax, 1001)
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    for label, d, style in designs:
        f = d.response(k)
        ax.plot(k, 20 * np.log10(np.maximum(np.abs(f), 1e-12)) if db else f, label=label, **style)
    for x, text in marks:
        mark_frequency(ax, x, text)
    ax.set_xlim(0, kmax)
    if not db:
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_ylim(-0.3, 1.15)
    ax.set_xlabel("k (eigenvalue of the Laplacian K)")
    ax.set_ylabel("|f(k)| [dB]" if db else "f(k)")
    ax.grid(alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10, pad=14 if marks else 6)
    # the legend below the axes, outside the plot area: never on a curve
    labels = [lab for _, lab, _ in designs]
    ncol = min(len(labels), 3) or 1
    legend_in = 0.18 * -(-len(labels) // ncol) + 0.15
    fig.set_figheight(fig.get_figheight() + legend_in)
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, legend_in / fig.get_figheight(), 1, 1))
    savefig_atomic(fig, path)
    plt.close(fig)
    return path
