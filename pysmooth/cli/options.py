"""What the sub-commands share: the parser class with one-line errors, the
filter-design options and the design they describe, progress bars and
messages on stderr."""

import argparse
import sys

from .._core.optional import require

FILTERS = ("taubin", "schedule", "window", "lowpass")


class UsageError(Exception):
    """A bad command line (exit status 2)."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump), exit status 2."""

    def error(self, message):
        raise UsageError(f"{message} (see {self.prog} --help)")


# ------------------------------------------------------------------ helpers
def number_list(text):
    try:
        return [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def positive_int(text):
    """An integer >= 1 (a design of no mat-vecs is refused, not a no-op)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {value}")
    return value


def byte_size(text):
    """A memory size: a number of bytes or with a unit, e.g. 4GB, 512MB, 2GiB."""
    units = {
        "": 1,
        "B": 1,
        "KB": 10**3,
        "MB": 10**6,
        "GB": 10**9,
        "TB": 10**12,
        "KIB": 2**10,
        "MIB": 2**20,
        "GIB": 2**30,
        "TIB": 2**40,
    }
    t = text.strip().upper().replace(" ", "")
    number = t.rstrip("KMGTIB")
    unit = t[len(number) :]
    try:
        value = float(number) * units[unit]
    except (ValueError, KeyError):
        raise argparse.ArgumentTypeError(f"expected a size such as 4GB or 512MB, got {text!r}") from None
    if value < 2**20:
        raise argparse.ArgumentTypeError(f"a memory budget below 1 MiB is too small: {text!r}")
    return int(value)


def sigma_arg(text):
    if text == "auto":
        return "auto"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number or 'auto', got {text!r}") from None


def feature_angle(text):
    """--features: a crease angle in degrees, in [0, 180)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an angle in degrees, got {text!r}") from None
    if not 0.0 <= value < 180.0:
        raise argparse.ArgumentTypeError(f"expected an angle in [0, 180) degrees, got {text!r}")
    return value


FEATURES_HELP = (
    "keep creases: edges whose dihedral angle exceeds ANGLE degrees (and boundary edges) are "
    "feature edges; vertices on two of them move along their crease only, vertices on one or "
    "three or more do not move (uniform weights; docs/domains.md, Creases)"
)


def _bars_wanted(args):
    """Progress bars go to a terminal, unless --quiet; PYSMOOTH_PROGRESS=1
    draws them on any stderr (for logs and tests), =0 never."""
    import os

    if getattr(args, "quiet", False):
        return False
    forced = os.environ.get("PYSMOOTH_PROGRESS")
    if forced is not None:
        return forced not in ("", "0")
    return sys.stderr.isatty()


class Stages:
    """One progress bar on stderr over a command's stages (load, build,
    filter, save, ...), naming the stage at work and, while filtering, the
    mat-vecs done; nothing at all with --quiet or off a terminal.

    ``with stages.stage("load"): ...`` runs one stage; ``stages.matvecs``
    is a ``progress(done, total)`` callable for the filter kernels."""

    def __init__(self, args, command, names):
        self.command = command
        self.bar = None
        if _bars_wanted(args):
            tqdm = require("tqdm", "cli").tqdm
            self.bar = tqdm(
                total=len(names),
                desc=command,
                unit="stage",
                leave=False,
                file=sys.stderr,
                bar_format="{desc} {bar} {n_fmt}/{total_fmt} stages [{elapsed}] {postfix}",
            )

    def stage(self, name):
        import contextlib

        @contextlib.contextmanager
        def run():
            if self.bar is not None:
                self.bar.set_description_str(f"{self.command}: {name}")
                self.bar.set_postfix_str("")
            yield
            if self.bar is not None:
                self.bar.update(1)

        return run()

    def counter(self, unit):
        """A ``progress(done, total)`` callable showing ``done/total unit``."""
        if self.bar is None:
            return None

        def progress(done, total):
            self.bar.set_postfix_str(f"{done}/{total} {unit}")
            return True

        return progress

    @property
    def matvecs(self):
        if self.bar is None:
            return None

        def progress(done, total):
            self.bar.set_postfix_str(f"{done}/{total} mat-vecs")
            return True

        return progress

    def close(self):
        if self.bar is not None:
            self.bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def say(args, text):
    """Print a message on stderr unless ``--quiet``."""
    if not getattr(args, "quiet", False):
        print(text, file=sys.stderr)


def add_encoding_options(p):
    """--ascii / --binary: the encoding of a PLY, STL, VTK, VTU or MSH
    output (default: the input's; docs/files.md, "What an output keeps")."""
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--ascii",
        dest="encoding",
        action="store_const",
        const="ascii",
        default=None,
        help="write a text PLY, STL, VTK, VTU or MSH (default: as the input; binary if it has no choice)",
    )
    g.add_argument(
        "--binary",
        dest="encoding",
        action="store_const",
        const="binary",
        help="write a binary PLY, STL, VTK, VTU or MSH",
    )


def add_design_options(p, *, default_filter="taubin"):
    g = p.add_argument_group("filter design")
    g.add_argument(
        "--filter",
        choices=FILTERS,
        default=default_filter,
        help="taubin: lambda|mu pairs; schedule: staged lambda|mu at one k_pb "
        "(--lams); window: windowed Chebyshev design; lowpass: the lowest-degree design "
        "meeting --k-pb, --k-stop, --ripple, --attenuation (default: %(default)s)",
    )
    g.add_argument("--lam", type=float, default=None, help="lambda > 0 (taubin; default 0.5)")
    g.add_argument("--mu", type=float, default=None, help="mu < 0 (taubin; default -0.53 unless --k-pb)")
    g.add_argument(
        "--k-pb",
        type=float,
        default=None,
        help="pass-band frequency (window: default 0.1; taubin: with --lam sets mu)",
    )
    g.add_argument("--steps", type=positive_int, default=10, help="lambda|mu pairs per stage (default 10)")
    g.add_argument(
        "--lams",
        type=number_list,
        default=None,
        help="schedule: comma-separated increasing lambdas, e.g. 0.5,0.6,0.66",
    )
    g.add_argument("--degree", type=positive_int, default=20, help="window: Chebyshev order N (default 20)")
    g.add_argument(
        "--window",
        default="hamming",
        choices=("rectangular", "hanning", "hamming", "blackman"),
        help="window: taper (default hamming)",
    )
    g.add_argument(
        "--sigma",
        type=sigma_arg,
        default="auto",
        help="window: cut-off shift in radians or 'auto' (f(k_pb) = 1; default)",
    )
    g.add_argument("--power", type=positive_int, default=1, help="window: apply the design M times")
    g.add_argument(
        "--k-stop", type=float, default=None, help="lowpass: start of the stop band (default 2 k_pb)"
    )
    g.add_argument(
        "--ripple", type=float, default=0.01, help="lowpass: largest |f - 1| on [0, k_pb] (default 0.01)"
    )
    g.add_argument(
        "--attenuation",
        type=float,
        default=0.01,
        help="lowpass: largest |f| on [k_stop, kmax] (default 0.01)",
    )
    g.add_argument(
        "--method",
        choices=("minimax", "lsq", "window"),
        default="minimax",
        help="lowpass: minimax (lowest degree; default), lsq or window",
    )
    g.add_argument(
        "--interval",
        choices=("spectrum", "paper"),
        default="spectrum",
        help="window: [0, kmax] (default) or the paper's T_n(1 - k/2)",
    )


def lam_mu_args(args):
    """Resolve --lam / --mu / --k-pb for the taubin filter."""
    lam, mu, k_pb = args.lam, args.mu, args.k_pb
    if k_pb is None:
        lam = 0.5 if lam is None else lam
        mu = -0.53 if mu is None else mu
    elif lam is None and mu is None:
        lam = 0.5
    from ..design import lam_mu as resolve

    return resolve(lam=lam, mu=mu, k_pb=k_pb)


def make_design(args, kmax=2.0):
    from .. import design

    if args.filter == "taubin":
        lam, mu, _ = lam_mu_args(args)
        return design.taubin(lam=lam, mu=mu, steps=args.steps, kmax=kmax)
    if args.filter == "schedule":
        if not args.lams:
            raise ValueError("--filter schedule needs --lams, e.g. --lams 0.5,0.6,0.66")
        return design.taubin_schedule(
            k_pb=0.1 if args.k_pb is None else args.k_pb, lams=args.lams, steps=args.steps, kmax=kmax
        )
    if args.filter == "lowpass":
        k_pb = 0.1 if args.k_pb is None else args.k_pb
        return design.lowpass(
            k_pb=k_pb,
            k_stop=min(2 * k_pb, kmax) if args.k_stop is None else args.k_stop,
            ripple=args.ripple,
            attenuation=args.attenuation,
            method=args.method,
            window=args.window,
            kmax=kmax,
        )
    return design.window(**window_options(args), kmax=kmax)


def window_options(args):
    """The keyword arguments of a windowed design that the options give."""
    return dict(
        k_pb=0.1 if args.k_pb is None else args.k_pb,
        degree=args.degree,
        window=args.window,
        sigma=args.sigma,
        power=args.power,
        interval=args.interval,
    )
