"""Checks the sdist and the wheel that `python -m build` made (stage 4 of
.ci/run).

    python .ci/check_dist.py DIST_DIR

- the sdist holds every file git tracks under csrc/, docs/, tests/,
  benchmarks/, meshlab_scripts/ and pysmooth/, and README.md, LICENSE,
  CHANGELOG.md, pyproject.toml, setup.py, MANIFEST.in; no build products;
- the wheel is tagged cp39-abi3 and holds the abi3 extension, every module
  and data file of pysmooth/ that git tracks, py.typed, the licence; its
  metadata names pysmooth-mesh at the version of pysmooth/_version.py, the
  licence expression, numpy/scipy/cffi as the only unconditional
  requirements, and the `pysmooth` command.

Prints the file names and sizes.  Exit status 1 on any failure.
"""

from __future__ import annotations

import email.parser
import pathlib
import re
import subprocess
import sys
import tarfile
import zipfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
SDIST_DIRS = ("csrc", "docs", "tests", "benchmarks", "meshlab_scripts", "pysmooth")
SDIST_FILES = (
    "README.md",
    "LICENSE",
    "CHANGELOG.md",
    "pyproject.toml",
    "setup.py",
    "MANIFEST.in",
    "csrc/cflags.txt",
    "csrc/include/pysmooth.h",
    "csrc/CMakeLists.txt",
    "csrc/Makefile",
)
BUILD_PRODUCTS = re.compile(
    r"(\.(so|pyd|dll|dylib|o|a|obj|lib|pyc)$|/__pycache__/|^csrc/build/|^build/"
    r"|^pysmooth/_kernels\.c$)"
)
CORE = {"numpy", "scipy", "cffi"}
FAILURES: list[str] = []


def check(ok: bool, what: str) -> None:
    print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        FAILURES.append(what)


def tracked(*dirs: str) -> list[str]:
    out = subprocess.run(
        ["git", "-C", str(ROOT), "ls-files", "--", *dirs], capture_output=True, text=True, check=True
    ).stdout.split("\n")
    return [f for f in out if f and (ROOT / f).is_file()]


def version() -> str:
    text = (ROOT / "pysmooth" / "_version.py").read_text()
    match = re.search(r'^__version__ = "([^"]+)"', text, re.M)
    assert match, "no __version__ in pysmooth/_version.py"
    return match.group(1)


def check_sdist(path: pathlib.Path) -> None:
    print(f"sdist {path.name}: {path.stat().st_size / 1024:.0f} KiB")
    with tarfile.open(path) as tar:
        names = tar.getnames()
    top = names[0].split("/")[0]
    files = {n[len(top) + 1 :] for n in names if n.startswith(top + "/")}
    missing = [f for f in (*SDIST_FILES, *tracked(*SDIST_DIRS)) if f not in files]
    check(
        not missing,
        f"holds every tracked file of {', '.join(SDIST_DIRS)} and the top-level files"
        + (f" (missing: {missing[:10]})" if missing else ""),
    )
    products = sorted(f for f in files if BUILD_PRODUCTS.search(f))
    check(not products, "no build products" + (f" ({products[:10]})" if products else ""))


def check_wheel(path: pathlib.Path) -> None:
    print(f"wheel {path.name}: {path.stat().st_size / 1024:.0f} KiB")
    name, ver, *_, py, abi, plat = path.stem.split("-")
    check(name == "pysmooth_mesh" and ver == version(), f"name pysmooth_mesh, version {version()}")
    check((py, abi) == ("cp39", "abi3"), f"tag cp39-abi3 (got {py}-{abi}-{plat})")
    with zipfile.ZipFile(path) as whl:
        files = set(whl.namelist())
        info = next(f.split("/")[0] for f in files if f.split("/")[0].endswith(".dist-info"))
        meta = email.parser.Parser().parsestr(whl.read(f"{info}/METADATA").decode())
        entry_points = whl.read(f"{info}/entry_points.txt").decode()
        wheel_info = whl.read(f"{info}/WHEEL").decode()
        ext = [f for f in files if re.fullmatch(r"pysmooth/_kernels\.(abi3\.so|pyd)", f)]
        check(len(ext) == 1, f"the stable-ABI extension pysmooth/_kernels ({ext})")
        if ext:
            size = whl.getinfo(ext[0]).file_size
            print(f"        {ext[0]}: {size / 1024:.0f} KiB")
    check("Root-Is-Purelib: false" in wheel_info, "platform wheel (Root-Is-Purelib: false)")
    missing = [f for f in tracked("pysmooth") if f not in files]
    check(
        not missing,
        "every tracked module and data file of pysmooth/" + (f" (missing: {missing})" if missing else ""),
    )
    check("pysmooth/py.typed" in files, "py.typed marker")
    check(f"{info}/licenses/LICENSE" in files, "LICENSE in .dist-info/licenses")
    stray = sorted(f for f in files if f.endswith((".c", ".h", ".pyc")) or f.startswith(("tests/", "csrc/")))
    check(not stray, "no C sources, tests or caches" + (f" ({stray[:10]})" if stray else ""))
    check(meta["Name"] == "pysmooth-mesh", f"Name: pysmooth-mesh (got {meta['Name']})")
    check(meta["Version"] == version(), f"Version: {version()} (got {meta['Version']})")
    check(
        meta.get("License-Expression") == "BSD-3-Clause",
        f"License-Expression: BSD-3-Clause (got {meta.get('License-Expression')})",
    )
    check(meta["Requires-Python"] == ">=3.9", "Requires-Python: >=3.9")
    requires = meta.get_all("Requires-Dist") or []
    core = {re.match(r"[A-Za-z0-9_.-]+", r).group(0).lower() for r in requires if "extra ==" not in r}
    check(core == CORE, f"unconditional requirements {sorted(CORE)} (got {sorted(core)})")
    extras = set(meta.get_all("Provides-Extra") or [])
    check({"meshlab", "plot", "cli", "all", "test", "bench"} <= extras, f"extras (got {sorted(extras)})")
    check(
        re.search(r"^pysmooth = pysmooth\.cli:main$", entry_points, re.M) is not None,
        "console script pysmooth = pysmooth.cli:main",
    )


def main() -> int:
    dist = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "dist")
    sdists, wheels = sorted(dist.glob("*.tar.gz")), sorted(dist.glob("*.whl"))
    if len(sdists) != 1 or len(wheels) != 1:
        print(f"expected one sdist and one wheel in {dist}, found {sdists + wheels}")
        return 1
    check_sdist(sdists[0])
    check_wheel(wheels[0])
    if FAILURES:
        print(f"check_dist: {len(FAILURES)} check(s) failed")
        return 1
    print("check_dist: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
