"""Command-line sub-commands ``pysmooth spectrum`` and ``pysmooth denoise``.

``register(subparsers)`` adds them to the ``pysmooth`` parser (cli.py wires
it in); each sub-command's ``func(args)`` returns an exit code.
"""
import os
import sys
import tempfile

import numpy as np


def _operator(V, F, weights):
    from .laplacian import Laplacian

    return Laplacian.from_mesh(V, F, weights=weights)


def _spectrum(args):
    from .meshes import load_mesh
    from .spectrum import choose_passband, plot_spectrum, spectrum

    _, V, F = load_mesh(args.mesh)
    L = _operator(V, F, args.weights)
    kmax = "lanczos" if args.lanczos else None
    edges, energy = spectrum(L, V, bands=args.bands, degree=args.degree, method=args.method,
                             kmax=kmax)
    total = energy.sum()
    print(f"# {args.mesh}: n={L.n}, kmax={edges[-1]:.4g}, method={args.method}")
    print(f"{'band':>20s} {'energy':>12s} {'fraction':>10s}")
    for a, b, e in zip(edges[:-1], edges[1:], energy):
        print(f"[{a:8.4f}, {b:8.4f}) {e:12.5g} {e / total:10.3e}")
    k_pb = choose_passband(L, V, eps=args.eps, kmax=edges[-1])
    print(f"k_pb holding 1 - {args.eps:g} of the energy: {k_pb:.5g}")
    if args.plot:
        plot_spectrum(edges, energy, path=args.plot, title=os.path.basename(args.mesh))
        print(f"plot written to {args.plot}")
    return 0


def save_mesh_like(ms, V, out, *, force=False, source=None):
    """Write the current mesh of ``ms`` with vertices V to ``out`` through a
    temporary file in the target directory and ``os.replace``; refuses to
    overwrite ``source`` (the input) unless ``force``."""
    import pymeshlab

    if source is not None and os.path.exists(out) and os.path.samefile(out, source) and not force:
        raise ValueError(f"refusing to overwrite the input {source} (use --force)")
    m = ms.current_mesh()
    new = pymeshlab.Mesh(vertex_matrix=np.ascontiguousarray(V, dtype=np.float64),
                         face_matrix=m.face_matrix())
    ms2 = pymeshlab.MeshSet()
    ms2.add_mesh(new)
    d = os.path.dirname(os.path.abspath(out))
    ext = os.path.splitext(out)[1] or ".ply"
    fd, tmp = tempfile.mkstemp(suffix=ext, dir=d, prefix=".pysmooth-")
    os.close(fd)
    try:
        ms2.save_current_mesh(tmp)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _denoise(args):
    from .denoise import denoise
    from .meshes import bbox_diagonal, load_mesh

    if args.noise is not None and args.noise < 0:
        raise ValueError("--noise must be >= 0")
    if os.path.exists(args.output) and os.path.samefile(args.output, args.mesh) and not args.force:
        raise ValueError(f"refusing to overwrite the input {args.mesh} (use --force)")
    ms, V, F = load_mesh(args.mesh)
    L = _operator(V, F, args.weights)
    noise = None
    if args.noise is not None:
        noise = args.noise * bbox_diagonal(V) if args.relative else args.noise
    Y, sigma = denoise(L, V, noise=noise)
    save_mesh_like(ms, Y, args.output, force=args.force, source=args.mesh)
    diag = bbox_diagonal(V)
    print(f"noise level {'estimated' if noise is None else 'given'}: {sigma:.6g} "
          f"({100 * sigma / diag:.4g} % of the bounding-box diagonal); wrote {args.output}")
    return 0


def register(subparsers):
    """Add the ``spectrum`` and ``denoise`` sub-commands."""
    sp = subparsers.add_parser("spectrum", help="power spectrum of a mesh's coordinates (bars per "
                                                "band, like the paper's Fig. 10)")
    sp.add_argument("mesh", help="mesh file")
    sp.add_argument("--plot", metavar="PNG", help="write a bar plot (log scale)")
    sp.add_argument("--bands", type=int, default=16)
    sp.add_argument("--degree", type=int, default=None, help="mat-vecs (default 10 x bands)")
    sp.add_argument("--method", choices=("moments", "bank"), default="moments")
    sp.add_argument("--weights", choices=("uniform", "cotangent"), default="uniform")
    sp.add_argument("--lanczos", action="store_true", help="use a Lanczos bound of kmax")
    sp.add_argument("--eps", type=float, default=1e-3, help="for the pass-band choice")
    sp.set_defaults(func=_spectrum)

    dn = subparsers.add_parser("denoise", help="parameter-free spectral Wiener denoising")
    dn.add_argument("mesh", help="input mesh file")
    dn.add_argument("output", help="output mesh file (written atomically)")
    dn.add_argument("--noise", type=float, default=None,
                    help="known noise standard deviation (default: estimated)")
    dn.add_argument("--relative", action="store_true",
                    help="--noise is a fraction of the bounding-box diagonal")
    dn.add_argument("--weights", choices=("uniform", "cotangent"), default="uniform")
    dn.add_argument("--force", action="store_true", help="allow overwriting the input")
    dn.set_defaults(func=_denoise)
    return subparsers


def main(argv=None):  # standalone use: python -m pysmooth.cli_spectrum ...
    import argparse

    parser = argparse.ArgumentParser(prog="pysmooth")
    register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return args.func(args)
    except (ValueError, TypeError, FileNotFoundError, OSError) as exc:
        print(f"pysmooth: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
