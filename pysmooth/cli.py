"""The pysmooth command line (``pysmooth ...`` or ``python -m pysmooth ...``)."""
import argparse
import sys


def _demo(args):
    from .demo import run

    return run(args.mesh, lam=args.lam, mu=args.mu, steps=args.steps)


def build_parser():
    parser = argparse.ArgumentParser(prog="pysmooth", description=__doc__)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    demo = sub.add_parser("demo", help="smooth a mesh (default: pymeshlab's bunny) with pysmooth "
                                       "and MeshLab's Taubin filter and compare")
    demo.add_argument("mesh", nargs="?", help="mesh file (default: the bunny shipped with pymeshlab)")
    demo.add_argument("--lam", type=float, default=0.5)
    demo.add_argument("--mu", type=float, default=-0.53)
    demo.add_argument("--steps", type=int, default=10)
    demo.set_defaults(func=_demo)
    return parser


def main(argv=None):
    parser = build_parser()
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
