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
import contextlib
import importlib
import os
import signal
import sys
import threading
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


# ------------------------------------------------------------------ signals
class Terminated(KeyboardInterrupt):
    """Raised in ``main`` by SIGTERM and SIGHUP.  It unwinds the stack like
    Ctrl-C's KeyboardInterrupt (the filter kernels stop between chunks,
    every ``finally`` runs, the atomic writers remove their temporaries),
    then ``main`` exits with 128 + the signal number."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


@contextlib.contextmanager
def _signals_unwind():
    """While ``main`` runs, SIGINT raises KeyboardInterrupt and SIGTERM and
    SIGHUP raise ``Terminated`` -- the first one only: later ones arrive
    while the stack unwinds and must not cut its cleanup short.  A signal
    the parent ignored (nohup, a background job) stays ignored."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    raised = []

    def handler(signum, frame):
        if raised:
            return
        raised.append(signum)
        raise KeyboardInterrupt() if signum == signal.SIGINT else Terminated(signum)

    saved = {}
    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is None or signal.getsignal(sig) in (signal.SIG_IGN, None):
            continue
        saved[sig] = signal.signal(sig, handler)
    try:
        yield
    finally:
        for sig, old in saved.items():
            signal.signal(sig, old)


def _say(text):
    with contextlib.suppress(OSError, ValueError):  # stderr gone (SIGHUP, a closed pipe)
        print(text, file=sys.stderr)


def main(argv=None):
    from ..files import one_line

    warnings.showwarning = _warning_line
    with _signals_unwind():
        try:
            parser = build_parser()
            args = parser.parse_args(argv)
            if not getattr(args, "func", None):
                parser.print_help()
                return 2
            return args.func(args) or 0
        except UsageError as exc:
            _say(f"pysmooth: error: {one_line(exc)}")
            return 2
        except Terminated as exc:
            _say(f"pysmooth: terminated by {signal.Signals(exc.signum).name}")
            return 128 + exc.signum
        except KeyboardInterrupt:
            _say("pysmooth: interrupted")
            return 130
        except Exception as exc:  # every failure is one line and a non-zero exit
            if os.environ.get("PYSMOOTH_TRACEBACK"):
                raise
            _say(f"pysmooth: error: {one_line(exc)}")
            return 1


if __name__ == "__main__":
    sys.exit(main())
