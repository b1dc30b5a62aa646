"""Speed of the C FFT and B-spline prefilters against numpy.fft, scipy.fft,
scipy.ndimage.spline_filter and scipy.interpolate.make_interp_spline, side by
side in one run.  Prints best-of-N wall times and ratios (ours / peer; < 1
means pysmooth is faster).

    python benchmarks/bench_spline.py [--quick]
"""

import argparse
import time

import numpy as np
import scipy.fft
from scipy import ndimage
from scipy.interpolate import make_interp_spline

from pysmooth.grids import fft as pf
from pysmooth.grids import spline


def best(f, repeat):
    """Median over 7 batches of the mean time of one call (a batch runs
    ``repeat`` calls, so calls of a few microseconds are timed together)."""
    f()
    ts = []
    for _ in range(7):
        s = time.perf_counter()
        for _ in range(repeat):
            f()
        ts.append((time.perf_counter() - s) / repeat)
    return float(np.median(ts))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--fft-only", action="store_true", help="skip the prefilter tables")
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    sizes = [2**10, 2**14, 2**17, 2**20, 1000, 3 * 2**16, 10**6, 4099]
    if args.quick:
        sizes = [2**10, 2**16, 1000, 4099]
    print("FFT: median seconds per call; ratio = pysmooth / numpy.fft (target < 2)")
    print(
        f"{'kind':5s} {'n':>9s} {'pysmooth':>10s} {'numpy':>10s} {'scipy':>10s} {'/numpy':>7s} {'/scipy':>7s}"
    )
    worst = 0.0
    for kind in ("c2c", "r2c"):
        for n in sizes:
            rep = max(3, min(400, int(4e6 / n)))
            if kind == "c2c":
                x = rng.standard_normal(n) + 1j * rng.standard_normal(n)
                fs = (pf.fft, np.fft.fft, scipy.fft.fft)
            else:
                x = rng.standard_normal(n)
                fs = (pf.rfft, np.fft.rfft, scipy.fft.rfft)
            t = [best(lambda f=f: f(x), rep) for f in fs]
            worst = max(worst, t[0] / t[1])
            print(
                f"{kind:5s} {n:9d} {t[0]:10.2e} {t[1]:10.2e} {t[2]:10.2e} "
                f"{t[0] / t[1]:7.2f} {t[0] / t[2]:7.2f}"
            )
    x2 = rng.standard_normal((1024, 1024))
    c2 = x2 + 1j * rng.standard_normal((1024, 1024))
    for kind, arr, fs in (("r2c", x2, (pf.rfft, np.fft.rfft)), ("c2c", c2, (pf.fft, np.fft.fft))):
        r = []
        for ax in (0, 1):
            t = [best(lambda f=f: f(arr, axis=ax), 2) for f in fs]
            r.append(t[0] / t[1])
            worst = max(worst, r[-1])
        print(f"{kind} 1024x1024 axis 0: {r[0]:.2f}, axis 1: {r[1]:.2f} (ratio to numpy)")
    print(f"worst FFT ratio to numpy.fft: {worst:.2f}")
    if args.fft_only:
        return

    print("\nB-spline prefilter (cubic unless noted): seconds and ratios to scipy.ndimage")
    print(f"{'case':34s} {'pysmooth':>10s} {'ndimage':>10s} {'ratio':>7s}")
    x1 = rng.standard_normal(2**20)
    for order in (3, 5):
        for ours, mode in (("mirror", "mirror"), ("periodic", "grid-wrap")):
            for method in ("recursive", "fft"):
                a = best(lambda: spline.interpolate(x1, degree=order, boundary=ours, method=method), 5)
                b = best(lambda: ndimage.spline_filter1d(x1, order=order, mode=mode), 5)
                print(
                    f"{'1-D 2^20 ' + ours + ' n=' + str(order) + ' ' + method:34s} "
                    f"{a:10.2e} {b:10.2e} {a / b:7.2f}"
                )
    for ours, mode in (("mirror", "mirror"), ("periodic", "grid-wrap")):
        for method in ("recursive", "fft"):
            a = best(lambda: spline.interpolate(x2, degree=3, boundary=ours, method=method), 3)
            b = best(lambda: ndimage.spline_filter(x2, order=3, mode=mode), 3)
            print(f"{'2-D 1024^2 ' + ours + ' ' + method:34s} {a:10.2e} {b:10.2e} {a / b:7.2f}")
    n = 2**20 if not args.quick else 2**16
    xs = rng.standard_normal(n)
    u = np.arange(n + 1.0)
    ys = np.append(xs, xs[0])
    a = best(lambda: spline.interpolate(xs, degree=3, method="recursive"), 3)
    b = best(lambda: make_interp_spline(u, ys, k=3, bc_type="periodic"), 3)
    print(f"{'1-D periodic vs make_interp_spline':34s} {a:10.2e} {b:10.2e} {a / b:7.2f}")


if __name__ == "__main__":
    main()
