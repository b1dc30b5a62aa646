"""``pysmooth spectrum``: the power spectrum of a mesh's coordinates per band
of eigenvalues (like the paper's Fig. 10), the pass band holding a share of
its energy, and a bar plot."""

import os


def run(args):
    """``pysmooth spectrum``."""
    from ..analysis import choose_passband, spectrum
    from ..files import load_mesh
    from ..operator import Laplacian
    from ..report.plots import plot_spectrum

    _, V, F = load_mesh(args.mesh)
    L = Laplacian.from_mesh(V, F, weights=args.weights)
    kmax = "lanczos" if args.lanczos else None
    edges, energy = spectrum(L, V, bands=args.bands, degree=args.degree, method=args.method, kmax=kmax)
    total = energy.sum()
    print(f"# {args.mesh}: n={L.n}, kmax={edges[-1]:.4g}, method={args.method}")
    print(f"{'band':>20s} {'energy':>12s} {'fraction':>10s}")
    for a, b, e in zip(edges[:-1], edges[1:], energy):
        print(f"[{a:8.4f}, {b:8.4f}) {e:12.5g} {e / total:10.3e}")
    k_pb = choose_passband(L, V, kmax=edges[-1])
    print(f"k_pb to smooth the noise at (signal power above twice the noise's below it): {k_pb:.5g}")
    k_eps = choose_passband(L, V, eps=args.eps, kmax=edges[-1])
    print(f"k_pb holding 1 - {args.eps:g} of the energy: {k_eps:.5g}")
    if args.plot:
        plot_spectrum(edges, energy, path=args.plot, title=os.path.basename(args.mesh))
        print(f"plot written to {args.plot}")
    return 0


def register(subparsers):
    """Add ``pysmooth spectrum``."""
    sp = subparsers.add_parser(
        "spectrum", help="power spectrum of a mesh's coordinates (bars per band, like the paper's Fig. 10)"
    )
    sp.add_argument("mesh", help="mesh file")
    sp.add_argument("--plot", metavar="PNG", help="write a bar plot (log scale)")
    sp.add_argument("--bands", type=int, default=16)
    sp.add_argument("--degree", type=int, default=None, help="mat-vecs (default 10 x bands)")
    sp.add_argument("--method", choices=("moments", "bank"), default="moments")
    sp.add_argument("--weights", choices=("uniform", "cotangent"), default="uniform")
    sp.add_argument("--lanczos", action="store_true", help="use a Lanczos bound of kmax")
    sp.add_argument("--eps", type=float, default=1e-3, help="for the pass-band choice")
    sp.set_defaults(func=run)
