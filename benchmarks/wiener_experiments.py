"""Synthetic versions of Tables 3 and 4 of *Wiener Splines*, plus the image
warp of Fig. 11.  Prints the paper's columns (C/R dB, L2 = RMS error, Linf)
for the noisy data and for the Wiener spline (and the best ideal low-pass as
a reference), and writes images to OUTDIR (default ./out, git-ignored).

    python benchmarks/wiener_experiments.py [OUTDIR]
"""

import pathlib
import sys

import numpy as np

from pysmooth.cli.warp import preset_grid, warp_image
from pysmooth.grids import metrics
from pysmooth.grids import wiener as W


def terrain(n=100, seed=1, fc=0.06):
    """Seeded smooth non-periodic terrain (same generator as the tests)."""
    rng = np.random.default_rng(seed)
    m = 2 * n
    f = np.fft.fftfreq(m)
    rho = np.hypot(f[:, None], f[None, :])
    amp = (rho**2 + (2 / m) ** 2) ** -0.75 * np.exp(-0.5 * (rho / fc) ** 2)
    z = np.fft.ifft2(amp * (rng.standard_normal((m, m)) + 1j * rng.standard_normal((m, m))))
    z = z.real[:n, :n]
    return 10 * z / z.std()


def goblet(n=100):
    """A goblet-like surface of revolution sampled (angle u periodic, height v)."""
    u = np.arange(n) / n
    v = np.linspace(0, 1, n)
    r = 0.25 + 0.7 * v**2 * (1 - 0.3 * v) + 0.25 * np.exp(-(((v - 0.12) / 0.05) ** 2))
    r = np.where(v < 0.05, 0.8 - 8 * v, r)
    z = v
    ang = 2 * np.pi * u
    return np.stack([np.outer(np.cos(ang), r), np.outer(np.sin(ang), r), np.outer(np.ones(n), z)], axis=-1)


def quantise(x, bits):
    lo, hi = x.min(), x.max()
    q = np.round((x - lo) / (hi - lo) * (2**bits - 1))
    return lo + q / (2**bits - 1) * (hi - lo)


def row(name, est, ref):
    return (
        f"{name:18s} {metrics.snr_db(est, ref):8.2f} {metrics.l2_error(est, ref):10.3e} "
        f"{metrics.linf_error(est, ref):10.3e}"
    )


def main(outdir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    clean = terrain()
    print("Table 3 (synthetic terrain 100 x 100, white Gaussian noise of std 'noise')")
    print(f"{'noise / data':18s} {'C/R dB':>8s} {'L2 (rms)':>10s} {'Linf':>10s}")
    fig, axs = plt.subplots(2, 5, figsize=(17, 6.5))
    axs[0, 0].imshow(clean, cmap="terrain")
    axs[0, 0].set_title("clean")
    axs[1, 0].axis("off")
    for k, level in enumerate([0.11, 0.25, 0.5, 1.0]):
        rng = np.random.default_rng(int(level * 1000))
        noisy = clean + level * rng.standard_normal(clean.shape)
        fit = W.fit(noisy, degree=3)
        raw = W.fit(noisy, degree=3, smoothing="none")
        cuts = np.linspace(0.05, 0.6, 56)
        lps = [W.ideal_lowpass(noisy, cutoff=c, fitted=True)[1] for c in cuts]
        best = int(np.argmax([metrics.snr_db(v, clean) for v in lps]))
        print(f"-- {level}   (estimated noise {fit.noise:.3f})")
        print(row("  noisy", noisy, clean))
        print(row("  Wiener (radial)", fit.fitted, clean))
        print(row("  Wiener raw bins", raw.fitted, clean))
        print(row(f"  lowpass f={cuts[best]:.2f}", lps[best], clean))
        axs[0, k + 1].imshow(noisy, cmap="terrain")
        axs[0, k + 1].set_title(f"noise {level}")
        axs[1, k + 1].imshow(fit.fitted, cmap="terrain")
        axs[1, k + 1].set_title(f"Wiener, C/R {metrics.snr_db(fit.fitted, clean):.1f} dB")
    fig.tight_layout()
    fig.savefig(outdir / "table3_terrain.png", dpi=80)
    plt.close(fig)

    g = goblet()
    print("\nTable 4 (goblet-like surface 100 x 100 x 3, coordinates quantised)")
    print(f"{'bits / data':18s} {'C/R dB':>8s} {'L2 (rms)':>10s} {'Linf':>10s}")
    fig = plt.figure(figsize=(12, 8))
    for k, bits in enumerate([10, 7, 5]):
        q = quantise(g, bits)
        fit = W.fit(q, degree=3, axes=(0, 1), boundary=("periodic", "mirror"))
        print(f"-- {bits} bits   (estimated noise {np.round(fit.noise, 5)})")
        print(row("  quantised", q, g))
        print(row("  Wiener", fit.fitted, g))
        for j, (surf, title) in enumerate([(q, f"{bits} bits"), (fit.fitted, "Wiener")]):
            ax = fig.add_subplot(2, 3, 1 + k + 3 * j, projection="3d")
            s = np.concatenate([surf, surf[:1]], axis=0)
            ax.plot_surface(
                s[..., 0], s[..., 1], s[..., 2], cmap="viridis", rstride=2, cstride=2, linewidth=0
            )
            ax.set_title(title)
            ax.set_axis_off()
    fig.tight_layout()
    fig.savefig(outdir / "table4_goblet.png", dpi=80)
    plt.close(fig)

    # Fig. 11: warp a synthetic test image with a twist grid
    h, w = 240, 320
    yy, xx = np.mgrid[0:h, 0:w]
    checker = ((yy // 20 + xx // 20) % 2).astype(float)
    img = np.dstack([checker, 0.5 + 0.5 * np.sin(xx / 15.0), yy / h])
    out = warp_image(img, preset_grid("twist", 7, 7, h, w, 0.08))
    import matplotlib.image as mpimg

    mpimg.imsave(outdir / "warp_source.png", np.clip(img, 0, 1))
    mpimg.imsave(outdir / "warp_result.png", np.clip(out, 0, 1))
    print(f"\nimages written to {outdir}/")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out")
