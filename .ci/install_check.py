"""Checks an installed pysmooth (stage 4 of .ci/run, and cibuildwheel's test
command).  Run it outside the source tree, in an environment that has the
wheel and its core dependencies only (numpy, scipy, cffi):

    python .ci/install_check.py           # everything below
    python .ci/install_check.py --quick   # import, version and filter only

- `import pysmooth` loads none of pymeshlab, matplotlib, tqdm, dask;
- the version is the distribution's, the extension is the stable-ABI one;
- a filter runs on a small mesh made with numpy and matches the design's
  transfer function applied through a dense eigendecomposition;
- (not --quick) none of the optional packages is installed; each module
  for an extra imports, or fails with a one-line ImportError naming the
  extra; a pymeshlab filter call fails with a one-line ImportError naming
  `[meshlab]`; `pysmooth --help` works and `pysmooth smooth` fails with one
  line naming an extra and no traceback.

Exit status 1 on any failure.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import pathlib
import shutil
import subprocess
import sys
import tempfile

OPTIONAL = ("pymeshlab", "matplotlib", "tqdm", "dask", "distributed")
EXTRAS = ("meshlab", "plot", "cli", "dask", "all")
FAILURES: list[str] = []


def check(ok: bool, what: str) -> None:
    print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        FAILURES.append(what)


def one_line_naming_extra(message: str, extras=EXTRAS) -> bool:
    message = message.strip()
    return bool(message) and "\n" not in message and any(f"[{e}]" in message for e in extras)


def grid_mesh(n: int = 9):
    """An n x n grid of vertices in the plane, lifted by a seeded bump and
    noise, as (V, F) with two triangles per cell."""
    import numpy as np

    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x, y = i.ravel() / (n - 1), j.ravel() / (n - 1)
    z = 0.2 * np.exp(-8 * ((x - 0.5) ** 2 + (y - 0.5) ** 2)) + 0.01 * np.random.default_rng(
        1
    ).standard_normal(x.size)
    V = np.column_stack([x, y, z])
    q = (i[:-1, :-1] * n + j[:-1, :-1]).ravel()
    F = np.concatenate([np.column_stack([q, q + n, q + 1]), np.column_stack([q + 1, q + n, q + n + 1])])
    return V, F.astype(np.int32)


def reference(V, F, response):
    """f(K) V for the uniform graph Laplacian K = I - D^-1 A, through the
    symmetric form S = D^1/2 K D^-1/2 = I - D^-1/2 A D^-1/2 = Q diag(k) Q^T."""
    import numpy as np

    n = len(V)
    A = np.zeros((n, n))
    for a, b in ((0, 1), (1, 2), (2, 0)):
        A[F[:, a], F[:, b]] = A[F[:, b], F[:, a]] = 1.0
    d = A.sum(axis=1)
    S = np.eye(n) - A / np.sqrt(np.outer(d, d))
    k, Q = np.linalg.eigh(S)
    f = np.asarray([response(x) for x in k], dtype=float)
    return (Q * f) @ Q.T @ (np.sqrt(d)[:, None] * V) / np.sqrt(d)[:, None]


def check_core() -> None:
    import numpy as np

    import pysmooth

    print(f"pysmooth {pysmooth.__version__} from {pathlib.Path(pysmooth.__file__).parent}")
    loaded = [m for m in OPTIONAL if m in sys.modules]
    check(
        not loaded,
        f"import pysmooth loads none of {', '.join(OPTIONAL)}" + (f" (loaded: {loaded})" if loaded else ""),
    )
    dist_version = importlib.metadata.version("pysmooth-mesh")
    check(
        pysmooth.__version__ == dist_version,
        f"pysmooth.__version__ {pysmooth.__version__} is the distribution's ({dist_version})",
    )
    ext = importlib.import_module("pysmooth._kernels").__file__ or ""
    check(ext.endswith((".abi3.so", ".pyd")), f"stable-ABI extension ({pathlib.Path(ext).name})")

    V, F = grid_mesh()
    L = pysmooth.Laplacian.from_mesh(V, F, weights="uniform", boundary="graph")
    for design in (
        pysmooth.taubin(lam=0.5, mu=-0.53, steps=10),
        pysmooth.window(k_pb=0.1, degree=20, window="hamming", kmax=2.0),
    ):
        Y = pysmooth.filter(L, V, design)
        want = reference(V, F, design.response)
        err = float(np.abs(Y - want).max())
        moved = float(np.abs(Y - V).max())
        check(
            Y.shape == V.shape and err < 1e-10 and moved > 1e-3,
            f"{type(design).__name__} filter on a {len(V)}-vertex mesh: error {err:.1e}, moved {moved:.3f}",
        )
    loaded = [m for m in OPTIONAL if m in sys.modules]
    check(not loaded, "filtering loads no optional package" + (f" (loaded: {loaded})" if loaded else ""))


def check_extras() -> None:
    present = [m for m in OPTIONAL if importlib.util.find_spec(m) is not None]
    check(
        not present,
        "the environment has none of the optional packages" + (f" (found: {present})" if present else ""),
    )
    if present:
        return
    for module in ("pysmooth.meshlab", "pysmooth.report", "pysmooth.cli"):
        try:
            importlib.import_module(module)
        except ImportError as exc:
            check(
                one_line_naming_extra(str(exc)), f"import {module}: one line naming an extra ({exc!s:.200})"
            )
        else:
            check(True, f"import {module} works without the extras")
    try:
        meshlab = importlib.import_module("pysmooth.meshlab")
        meshlab.apply_coord_lambda_mu_smoothing(object(), lam=0.5, mu=-0.53, stepsmoothnum=1)
    except ImportError as exc:
        check(
            one_line_naming_extra(str(exc), ("meshlab", "all")),
            f"pysmooth.meshlab filter: one line naming [meshlab] ({exc!s:.200})",
        )
    except Exception as exc:  # any other error is a failure here
        check(
            False,
            f"pysmooth.meshlab filter: ImportError naming [meshlab], got {type(exc).__name__}: {exc!s:.200}",
        )
    else:
        check(False, "pysmooth.meshlab filter without pymeshlab: ImportError naming [meshlab], got no error")

    exe = shutil.which("pysmooth", path=str(pathlib.Path(sys.executable).parent))
    check(exe is not None, "the pysmooth command is installed next to python")
    if exe is None:
        return
    proc = subprocess.run([exe, "--help"], capture_output=True, text=True)
    check(proc.returncode == 0 and "smooth" in proc.stdout, f"pysmooth --help (exit {proc.returncode})")
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "tri.ply"
        src.write_text(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
        )
        proc = subprocess.run(
            [exe, "smooth", str(src), str(pathlib.Path(tmp) / "out.ply")],
            capture_output=True,
            text=True,
            cwd=tmp,
        )
    err = proc.stderr.strip()
    check(
        proc.returncode != 0 and one_line_naming_extra(err) and "Traceback" not in err,
        f"pysmooth smooth without pymeshlab: exit {proc.returncode}, one line naming an extra ({err[-300:]!r})",
    )


def main() -> int:
    check_core()
    if "--quick" not in sys.argv[1:]:
        check_extras()
    if FAILURES:
        print(f"install_check: {len(FAILURES)} check(s) failed")
        return 1
    print("install_check: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
