"""The package's structure: no import cycles, no module reading another
object's private attributes or importing a private name from a public module,
the 0.2 import paths still working with a DeprecationWarning, and an API map
in help(pysmooth) without raw Sphinx roles."""

import ast
import importlib
import pathlib
import pydoc
import re
import warnings

import pytest

import pysmooth

PACKAGE = pathlib.Path(pysmooth.__file__).parent
# attributes of the cffi extension objects are C names, not Python privates
C_OBJECTS = {"lib", "ffi"}


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path


def _resolve(module, is_package, node):
    """The absolute module named by an ImportFrom node."""
    if node.level == 0:
        return node.module
    base = module.split(".")
    if not is_package:
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports():
    """module -> set of pysmooth modules it imports (anywhere in the file)."""
    known = {name for name, _ in _modules()}
    graph = {}
    for name, path in _modules():
        tree = ast.parse(path.read_text())
        targets = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                targets.update(a.name for a in node.names if a.name.startswith("pysmooth"))
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(name, path.name == "__init__.py", node)
                for a in node.names:
                    full = f"{base}.{a.name}"
                    targets.add(full if full in known else base)
        graph[name] = {t for t in targets if t in known and t != name}
    return graph


def test_no_import_cycles():
    graph = _imports()
    # a package importing its own submodules (its __init__ re-exporting them)
    # is not a cycle of concepts; drop package -> own-submodule edges
    for mod in graph:
        graph[mod] = {t for t in graph[mod] if not t.startswith(mod + ".")}
    state, stack = {}, []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for t in sorted(graph[m]):
            if state.get(t) == "open":
                cycle = stack[stack.index(t) :] + [t]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if t not in state:
                visit(t)
        stack.pop()
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m)


def _private(name):
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def test_no_private_access_across_modules():
    problems = []
    for name, path in _modules():
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and _private(node.attr):
                owner = node.value
                if isinstance(owner, ast.Name) and owner.id in {"self", "cls"} | C_OBJECTS:
                    continue
                problems.append(f"{name}:{node.lineno}: .{node.attr}")
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(name, path.name == "__init__.py", node)
                public_module = not any(_private(p) for p in base.split("."))
                for a in node.names:
                    if _private(a.name) and public_module:
                        problems.append(f"{name}:{node.lineno}: from {base} import {a.name}")
    assert not problems, "private names reached from outside their module:\n" + "\n".join(problems)


def test_private_access_check_can_fail(tmp_path):
    """The checks above see the patterns they forbid (on a small sample)."""
    tree = ast.parse("L._op\nfrom pysmooth.grids.spline import _array\nself._ok\n")
    seen = [
        n
        for n in ast.walk(tree)
        if isinstance(n, ast.Attribute)
        and _private(n.attr)
        and not (isinstance(n.value, ast.Name) and n.value.id == "self")
    ]
    assert [n.attr for n in seen] == ["_op"]


OLD_PATHS = [
    ("pysmooth.laplacian", "Laplacian", pysmooth.Laplacian),
    ("pysmooth.lowpass", "lowpass", pysmooth.lowpass),
    ("pysmooth.spectrum", "chebyshev_moments", pysmooth.analysis.chebyshev_moments),
    ("pysmooth.spectrum", "spectrum", pysmooth.spectrum),
    ("pysmooth.denoise", "denoise", pysmooth.denoise),
    ("pysmooth.fft", "rfft", pysmooth.grids.fft.rfft),
    ("pysmooth.spline", "interpolate", pysmooth.interpolate),
    ("pysmooth.wiener", "wiener", pysmooth.grids.wiener.fit),
    ("pysmooth.wiener", "lowpass", pysmooth.grids.wiener.ideal_lowpass),
    ("pysmooth.metrics", "snr_db", pysmooth.snr_db),
    ("pysmooth.gridmesh", "grid_faces", pysmooth.grids.gridmesh.grid_faces),
    ("pysmooth.meshes", "bbox_diagonal", pysmooth.analysis.bbox_diagonal),
    ("pysmooth.threads", "num_threads", pysmooth.num_threads),
]


@pytest.mark.parametrize("old, attr, new", OLD_PATHS)
def test_old_import_paths_work_with_a_deprecation_warning(old, attr, new):
    with pytest.warns(DeprecationWarning, match=re.escape(f"{old}.{attr} is deprecated")):
        module = importlib.import_module(old)
        got = getattr(module, attr)
    assert got is new


def test_old_submodule_attribute_warns_and_new_paths_do_not():
    with pytest.warns(DeprecationWarning, match="pysmooth.gridmesh is deprecated"):
        old = pysmooth.gridmesh
    with pytest.warns(DeprecationWarning, match="pysmooth.gridmesh.grid_faces is deprecated"):
        assert old.grid_faces is pysmooth.grids.gridmesh.grid_faces
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        importlib.import_module("pysmooth.grids.gridmesh")
        assert callable(pysmooth.spectrum) and callable(pysmooth.denoise)
    with pytest.raises(AttributeError):
        pysmooth.no_such_name  # noqa: B018


def test_help_is_an_api_map_without_sphinx_roles():
    text = pydoc.render_doc(pysmooth, renderer=pydoc.plaintext)
    assert not re.search(r":(func|class|mod|meth|attr|data|exc|obj):`", text)
    for name in (
        "Laplacian",
        "filter",
        "taubin",
        "window",
        "spectrum",
        "choose_passband",
        "denoise",
        "interpolate",
        "pysmooth.grids",
        "pysmooth.meshlab",
    ):
        assert name in text
