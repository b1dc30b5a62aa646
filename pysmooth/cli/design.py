"""``pysmooth design``: a filter design's key numbers (degree, pass band,
stop-band attenuation, f at a few frequencies), as text or JSON, and a plot
of its transfer function."""

from .options import add_design_options, make_design


def design_summary(d, k_sb=None):
    """Key numbers of a design: degree, k_pb, f at a few frequencies, the
    worst pass-band deviation and the stop-band attenuation on
    [k_sb, kmax] (k_sb defaults to 2 k_pb)."""
    import numpy as np

    kmax = float(getattr(d, "kmax", 2.0))
    k_pb = getattr(d, "k_pb", None)
    out = {
        "name": getattr(d, "name", repr(d)),
        "degree": int(d.degree),
        "kmax": kmax,
        "k_pb": None if k_pb is None else float(k_pb),
    }
    grid = [0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0]
    if k_pb is not None:
        grid = sorted(set(grid + [float(k_pb), min(2 * float(k_pb), kmax)]))
    out["response"] = {f"{k:g}": float(d.response(k)) for k in grid}
    if k_pb is not None:
        k_sb = min(2 * k_pb, kmax) if k_sb is None else k_sb
        kp = np.linspace(0, k_pb, 501)
        ks = np.linspace(k_sb, kmax, 2001)
        out["k_sb"] = float(k_sb)
        out["passband_max_deviation"] = float(np.max(np.abs(d.response(kp) - 1.0)))
        att = float(np.max(np.abs(d.response(ks))))
        out["stopband_max_abs"] = att
        out["stopband_attenuation_db"] = float(-20 * np.log10(att)) if att > 0 else float("inf")
    return out


def run(args):
    """``pysmooth design``: print a design's key numbers, optionally plot it."""
    import json
    import math

    d = make_design(args)
    s = design_summary(d, k_sb=args.k_sb)
    if args.plot:
        from ..files import check_output_path

        check_output_path(args.plot, formats=("png", "svg", "pdf"), force=True)
    if args.json:
        print(json.dumps(s, indent=2))
    else:
        print(f"design   {s['name']}")
        print(f"degree   {s['degree']} mat-vecs")
        print(f"interval [0, {s['kmax']:g}]")
        if s["k_pb"] is not None:
            print(f"k_pb     {s['k_pb']:.6g}")
            print(f"pass band [0, k_pb]: max |f - 1| = {s['passband_max_deviation']:.3e}")
            att = s["stopband_attenuation_db"]
            print(
                f"stop band [{s['k_sb']:.4g}, {s['kmax']:g}]: max |f| = {s['stopband_max_abs']:.3e}"
                f" ({att:.1f} dB)"
                if math.isfinite(att)
                else " (exact zero)"
            )
        print("   k       f(k)")
        for k, v in s["response"].items():
            print(f"{float(k):6.4g}  {v:+.6e}")
    if args.plot:
        marks = [] if s["k_pb"] is None else [(s["k_pb"], "k_pb")]
        from ..report.plots import plot_designs

        plot_designs(
            [(s["name"], d, {"lw": 1.6})],
            args.plot,
            kmax=max(2.0, min(s["kmax"], 4.0)),
            db=args.db,
            title="transfer function",
            marks=marks,
        )
        if not args.json:
            print(f"plot     {args.plot}")
    return 0


def register(subparsers):
    """Add ``pysmooth design``."""
    sub = subparsers
    de = sub.add_parser("design", help="print a filter design's key numbers and plot its transfer function")
    add_design_options(de)
    de.add_argument("--k-sb", type=float, default=None, help="start of the stop band (default 2 k_pb)")
    de.add_argument("--plot", metavar="PNG", default=None, help="write the transfer function plot here")
    de.add_argument("--db", action="store_true", help="plot |f| in dB")
    de.add_argument("--json", action="store_true", help="print the numbers as JSON")
    de.set_defaults(func=run)
