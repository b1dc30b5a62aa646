"""Packaging invariants: one C flag list for the three builds (csrc/Makefile,
csrc/CMakeLists.txt, the cffi extension), one version, the distribution's
metadata and extras, the README's commands.  The sdist, the wheel and a
core-only install are checked by .ci/check_dist.py and .ci/install_check.py
(stage 4 of .ci/run)."""

import json
import os
import re
import shlex
import shutil
import subprocess
import sys

import pytest

from pysmooth import _build

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CSRC = os.path.join(ROOT, "csrc")

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    tomllib = pytest.importorskip("tomli")


def read(*parts):
    with open(os.path.join(ROOT, *parts), encoding="utf-8") as f:
        return f.read()


@pytest.fixture(scope="module")
def pyproject():
    return tomllib.loads(read("pyproject.toml"))


def contains_run(tokens, run):
    """True when `run` is a contiguous sub-list of `tokens`."""
    return any(tokens[i : i + len(run)] == run for i in range(len(tokens) - len(run) + 1))


def names(requirements):
    return {re.match(r"[A-Za-z0-9_.-]+", r).group(0).lower() for r in requirements}


# ------------------------------------------------------------ C flags
def test_flag_list():
    flags = _build.cflags()
    for flag in ("-std=c99", "-O3", "-Wall", "-Wextra", "-pedantic"):
        assert flag in flags
    assert "-Werror" not in flags  # added per build: Makefile, CMake option, PYSMOOTH_WERROR


@pytest.mark.skipif(shutil.which("make") is None, reason="make is not installed")
def test_makefile_uses_the_flag_list(tmp_path):
    """Every compile command of `make -n` carries the list, then -Werror."""
    out = subprocess.run(
        ["make", "-n", "-B", "-C", CSRC, f"BUILD={tmp_path}", "all"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    commands = [shlex.split(line) for line in out.splitlines() if " -c src/" in line or "tests/test_" in line]
    compiled = {c[c.index("-c") + 1] for c in commands if "-c" in c}
    assert compiled == {f"src/{os.path.basename(s)}" for s in _build.sources()}
    for tokens in commands:
        assert contains_run(tokens, _build.cflags() + ["-Werror"]), tokens


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")
@pytest.mark.parametrize("build_type", ["Release", "Debug"])
def test_cmake_uses_the_flag_list(tmp_path, build_type):
    """compile_commands.json of a configured tree: the list on every source
    (its -O level only when the build type does not choose one)."""
    subprocess.run(
        [
            "cmake",
            "-S",
            CSRC,
            "-B",
            str(tmp_path),
            f"-DCMAKE_BUILD_TYPE={build_type}",
            "-DCMAKE_EXPORT_COMPILE_COMMANDS=ON",
            "-DPYSMOOTH_WERROR=ON",
            "-DPYSMOOTH_BUILD_EXAMPLES=OFF",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert (tmp_path / "pysmooth_cflags.txt").read_text().split() == _build.cflags()
    entries = json.loads((tmp_path / "compile_commands.json").read_text())
    compiler = os.path.basename(entries[0].get("command", "cc").split()[0])
    if not re.search(r"gcc|clang|cc", compiler):
        pytest.skip(f"not a GCC-style compiler: {compiler}")
    want = _build.cflags()
    if build_type == "Debug":
        want = [f for f in want if not f.startswith("-O")]
    library = {os.path.basename(s) for s in _build.sources()}
    seen = set()
    for entry in entries:
        tokens = shlex.split(entry["command"])
        assert contains_run(tokens, want) and "-Werror" in tokens, tokens
        if build_type == "Debug":
            assert "-O3" not in tokens
        seen.add(os.path.basename(entry["file"]))
    assert library <= seen


def test_cffi_build_uses_the_flag_list(monkeypatch):
    """The library sources get the whole list (build_clib); the cffi wrapper
    the list without -pedantic (cffi's own code converts function pointers
    to object pointers), nothing else."""
    name, info = _build.library()
    assert name == _build.LIBRARY_NAME
    assert info["sources"] == _build.sources()
    assert info["sources"] == sorted(
        f"csrc/src/{f}" for f in os.listdir(os.path.join(CSRC, "src")) if f.endswith(".c")
    )
    assert info["cflags"][: len(_build.cflags())] == _build.cflags()
    module, _, _, kwds = _build.ffibuilder._assigned_source
    assert module == "pysmooth._kernels"
    assert not kwds.get("sources")  # the library comes from build_clib, not compiled twice
    assert _build.LIBRARY_NAME in kwds["libraries"]
    assert _build.WRAPPER_EXCLUDED == ("-pedantic",)
    assert kwds["extra_compile_args"][: len(_build.cflags()) - 1] == [
        f for f in _build.cflags() if f != "-pedantic"
    ]
    monkeypatch.setenv("PYSMOOTH_WERROR", "1")
    assert "-Werror" in _build.library_flags() and "-Werror" in _build.wrapper_flags()


def test_setup_py_hooks_the_library_in():
    text = read("setup.py")
    assert 'libraries=[_build["library"]()]' in text
    assert 'cffi_modules=["pysmooth/_build.py:ffibuilder"]' in text
    assert '"py_limited_api": "cp39"' in text


# ------------------------------------------------------------ version
def test_one_version(pyproject):
    import pysmooth
    from pysmooth import _version

    assert "version" not in pyproject["project"]
    assert "version" in pyproject["project"]["dynamic"]
    assert pyproject["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "pysmooth._version.__version__"}
    assert re.fullmatch(r"\d+\.\d+\.\d+", _version.__version__)
    assert pysmooth.__version__ == _version.__version__


def test_c_header_version_matches():
    from pysmooth import _version

    header = read("csrc", "include", "pysmooth.h")
    major = int(re.search(r"#define PS_VERSION_MAJOR (\d+)", header).group(1))
    minor = int(re.search(r"#define PS_VERSION_MINOR (\d+)", header).group(1))
    assert _version.__version__.split(".")[:2] == [str(major), str(minor)]


def test_installed_metadata_version():
    import importlib.metadata

    from pysmooth import _version

    try:
        installed = importlib.metadata.version("pysmooth-mesh")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("pysmooth-mesh is not installed (imported from a source tree)")
    assert installed == _version.__version__, "reinstall: pip install -e '.[test]'"


# ------------------------------------------------------------ metadata
def test_metadata(pyproject):
    project = pyproject["project"]
    assert project["name"] == "pysmooth-mesh"
    assert project["license"] == "BSD-3-Clause"
    assert project["license-files"] == ["LICENSE"]
    assert read("LICENSE").startswith("BSD 3-Clause License")
    assert project["authors"] == [{"name": "pysmooth developers"}]
    assert project["requires-python"] == ">=3.9"
    assert project["scripts"] == {"pysmooth": "pysmooth.cli:main"}
    assert "Typing :: Typed" in project["classifiers"]
    assert not [c for c in project["classifiers"] if c.startswith("License ::")]  # PEP 639


def test_dependencies_and_extras(pyproject):
    project = pyproject["project"]
    extras = {k: names(v) for k, v in project["optional-dependencies"].items()}
    assert names(project["dependencies"]) == {"numpy", "scipy", "cffi"}
    assert extras["meshlab"] == {"pymeshlab"}
    assert extras["plot"] == {"matplotlib"}
    assert {"pymeshlab", "tqdm"} <= extras["cli"]
    users = set(extras) - {"all", "test", "bench"}  # meshlab, plot, cli, ...
    assert extras["all"] == set().union(*(extras[e] for e in users))
    assert extras["all"] | {"pytest", "build", "ruff", "mypy", "import-linter"} <= extras["test"]
    assert "trimesh" in extras["bench"]
    # the same lower bound for a package wherever it is listed
    bounds = {}
    for reqs in [project["dependencies"], *project["optional-dependencies"].values()]:
        for r in reqs:
            bounds.setdefault(names([r]).pop(), set()).add(r)
    assert all(len(b) == 1 for b in bounds.values()), bounds


def test_packages_and_data(pyproject):
    st = pyproject["tool"]["setuptools"]
    assert st["packages"]["find"]["include"] == ["pysmooth", "pysmooth.*"]
    assert "py.typed" in st["package-data"]["pysmooth"]
    assert "scripts/*.mlx" in st["package-data"]["pysmooth.meshlab"]
    assert os.path.isfile(os.path.join(ROOT, "pysmooth", "py.typed"))
    # every folder of modules is a regular package (namespace packages are
    # for data folders such as pysmooth/meshlab/scripts/)
    for dirpath, dirnames, filenames in os.walk(os.path.join(ROOT, "pysmooth")):
        dirnames[:] = [d for d in dirnames if d != "__pycache__"]
        if any(f.endswith(".py") for f in filenames):
            assert "__init__.py" in filenames, f"{dirpath} has modules but no __init__.py"


def test_manifest_covers_the_build():
    manifest = read("MANIFEST.in")
    for line in (
        "graft csrc",
        "prune csrc/build",
        "graft docs",
        "graft tests",
        "include README.md LICENSE CHANGELOG.md",
    ):
        assert line in manifest
    for path in ("README.md", "LICENSE", "CHANGELOG.md", "csrc/cflags.txt", "csrc/include/pysmooth.h"):
        assert os.path.isfile(os.path.join(ROOT, path)), path


# ------------------------------------------------------------ README and CI
def test_readme_commands():
    readme = read("README.md")
    assert '    pip install ".[all]" && pysmooth demo\n' in readme
    assert 'pip install "pysmooth-mesh[all]"' in readme
    marker = readme.index("<!-- .ci/run: test command -->")
    command = next(line for line in readme[marker:].splitlines() if line.startswith("    "))
    assert command.strip() == 'pip install -e ".[test]" && make -C csrc test && python -m pytest -q'
    assert "<!-- .ci/run: test command -->" in read(".ci", "run")
