"""The ``pysmooth`` command line: ``main`` (in ``app``) runs it; one module per
sub-command (``demo``, ``smooth``, ``design``, ``compare``, ``spectrum``,
``denoise``, ``spline_fit``, ``warp``), each adding itself to the parser
with ``register(subparsers)``; ``options`` holds what they share."""

from .app import build_parser, main

__all__ = ["build_parser", "main"]
