"""The pysmooth command line (``pysmooth ...`` or ``python -m pysmooth ...``).

Commands: ``demo`` (the main job), ``smooth`` (filter a mesh file),
``design`` (print and plot a transfer function), ``compare`` (the report
against MeshLab's own smoothing filters), ``spectrum``, ``denoise``,
``spline-fit`` and ``warp``, one module each in this package.  Errors print
one line ``pysmooth: error: ...`` on stderr and exit
with status 1 (2 for a bad command line); output files are written
atomically and an input file is never overwritten without ``--force``.
"""

import argparse
import importlib
import os
import sys
import warnings

from .options import Parser, UsageError

# one module per sub-command, each adding itself through register(subparsers)
COMMANDS = ("demo", "smooth", "batch", "design", "compare", "spline_fit", "warp", "spectrum", "denoise")


# ------------------------------------------------------------------ parser
def build_parser():
    """The ``pysmooth`` parser with every sub-command."""
    parser = Parser(
        prog="pysmooth",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    from .._version import __version__

    parser.add_argument("--version", action="version", version=f"pysmooth {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)

    for name in COMMANDS:
        importlib.import_module(f"{__package__}.{name}").register(sub)
    return parser


def _warning_line(message, category, filename, lineno, file=None, line=None):
    print(f"pysmooth: warning: {' '.join(str(message).split())}", file=sys.stderr)


def main(argv=None):
    from ..files import one_line

    warnings.showwarning = _warning_line
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        return args.func(args) or 0
    except UsageError as exc:
        print(f"pysmooth: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pysmooth: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # every failure is one line and a non-zero exit
        if os.environ.get("PYSMOOTH_TRACEBACK"):
            raise
        print(f"pysmooth: error: {one_line(exc)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
