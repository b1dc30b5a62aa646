"""``pysmooth batch``: ``pysmooth smooth`` of many files, one task per file
on a Dask cluster (a local one by default, or any scheduler address).

Each output is what ``pysmooth smooth IN OUT`` with the same options writes
(atomically: a failed or killed task leaves no partial file); a bad file
fails alone with its one-line error and the others finish.
"""

import argparse
import copy
import os
import sys

from .options import Stages
from .smooth import add_smooth_options


def smooth_one(args, source, target):
    """One task: ``pysmooth smooth source target`` with the options of
    ``args``; returns None or the one-line error."""
    from ..files import one_line
    from .smooth import run

    task = copy.copy(args)
    task.paths = [source, target]
    task.quiet = True
    task.force = False
    try:
        run(task)
    except Exception as exc:  # reported per file; the other tasks go on
        return one_line(exc)
    return None


def run(args):
    """``pysmooth batch``."""
    from .._core.optional import require
    from ..files import check_output_dir, output_encoding

    if not args.inputs:
        raise ValueError("batch needs at least one input file")
    check_output_dir(args.out, parents=True)  # made if missing; writable, before any work
    targets = {}
    for source in args.inputs:
        target = os.path.join(args.out, os.path.basename(source))
        if target in targets.values():
            raise ValueError(f"two inputs would both write {target}; give them different names")
        if os.path.exists(target) and os.path.samefile(target, source):
            raise ValueError(f"{source} would be overwritten by its own output; choose another --out")
        output_encoding(target, None, getattr(args, "encoding", None))  # --ascii / --binary fit the output
        targets[source] = target
    distributed = require("distributed", "dask")
    if args.scheduler:
        client = distributed.Client(args.scheduler)
        cluster = None
    else:
        cluster = distributed.LocalCluster(
            n_workers=args.workers or min(len(targets), os.cpu_count() or 1),
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=40,
        )
        client = distributed.Client(cluster)
    failures = {}
    try:
        futures = {
            client.submit(smooth_one, args, source, target, pure=False): source
            for source, target in targets.items()
        }
        with Stages(args, "batch", list(targets)) as stages:
            for fut in distributed.as_completed(list(futures)):
                source = futures[fut]
                with stages.stage(os.path.basename(source)):
                    try:
                        error = fut.result()
                    except Exception as exc:  # the task's worker died (e.g. killed) every try
                        error = f"the task failed: {type(exc).__name__}: {exc}"
                if error is not None:
                    failures[source] = error
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    done = len(targets) - len(failures)
    if not args.quiet:
        print(f"{done} of {len(targets)} files smoothed into {args.out}")
    for source, error in failures.items():
        print(f"pysmooth: error: {source}: {error}", file=sys.stderr)
    return 1 if failures else 0


def register(subparsers):
    """Add ``pysmooth batch``."""
    p = subparsers.add_parser(
        "batch",
        help="smooth many mesh files, one task per file on a Dask cluster",
        description="Runs `pysmooth smooth IN OUT/IN` for every IN, as tasks on a Dask cluster: "
        "a local one with --workers processes by default, or the scheduler at --scheduler. "
        "Each output keeps its input's format, encoding, attributes and normals, as smooth's do.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("inputs", nargs="+", metavar="IN", help="input mesh files")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if missing)")
    p.add_argument(
        "--scheduler", metavar="ADDRESS", default=None, help="a Dask scheduler, e.g. tcp://host:8786"
    )
    p.add_argument("--workers", type=int, default=None, help="local cluster: worker processes")
    add_smooth_options(p)
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    p.set_defaults(func=run)
