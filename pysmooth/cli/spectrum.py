"""``pysmooth spectrum``: the power spectrum of a mesh's coordinates per band
of eigenvalues (like the paper's Fig. 10), the pass band holding a share of
its energy, and a bar plot."""

import os

from .options import Stages


def run(args):
    """``pysmooth spectrum``."""
    from ..analysis import choose_passband, spectrum
    from ..files import check_output_path, load_mesh
    from ..operator import Laplacian
    from ..report.plots import plot_spectrum

    if args.plot:
        check_output_path(args.plot, formats=("png", "svg", "pdf"), force=True)  # before any work
    names = ("load", "build", "spectrum", "pass band") + (("plot",) if args.plot else ())
    with Stages(args, "spectrum", names) as stages:
        with stages.stage("load"):
            _, V, F = load_mesh(args.mesh)
        with stages.stage("build"):
            L = Laplacian.from_mesh(V, F, weights=args.weights)
        kmax = "lanczos" if args.lanczos else None
        with stages.stage("spectrum"):
            edges, energy = spectrum(
                L, V, bands=args.bands, degree=args.degree, method=args.method, kmax=kmax
            )
        with stages.stage("pass band"):
            k_pb = choose_passband(L, V, kmax=edges[-1])
            k_eps = choose_passband(L, V, eps=args.eps, kmax=edges[-1])
        if args.plot:
            with stages.stage("plot"):
                plot_spectrum(edges, energy, path=args.plot, title=os.path.basename(args.mesh))
    total = energy.sum()
    print(f"# {args.mesh}: n={L.n}, kmax={edges[-1]:.4g}, method={args.method}")
    print(f"{'band':>20s} {'energy':>12s} {'fraction':>10s}")
    for a, b, e in zip(edges[:-1], edges[1:], energy):
        print(f"[{a:8.4f}, {b:8.4f}) {e:12.5g} {e / total:10.3e}")
    print(f"k_pb to smooth the noise at (signal power above twice the noise's below it): {k_pb:.5g}")
    print(f"k_pb holding 1 - {args.eps:g} of the energy: {k_eps:.5g}")
    if args.plot:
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
    sp.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    sp.set_defaults(func=run)
