"""pysmooth's filters as ``pymeshlab.MeshSet`` methods (opt-in).

After ``pysmooth.meshlab.register()`` the filters of ``filter_list()`` are
methods of every ``pymeshlab.MeshSet``, named and parametrised like
MeshLab's own filters, and ``MeshSet.apply_filter`` knows them::

    import pymeshlab
    from pysmooth import meshlab as psm

    psm.register()
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh("scan.ply")
    ms.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=10)  # MeshLab's
    ms.apply_coord_lambda_mu_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=10)  # pysmooth's
    ms.apply_filter("apply_coord_chebyshev_smoothing", k_pb=0.1, degree=20)
    psm.unregister()

pymeshlab itself adds its filters to ``MeshSet`` as plain class attributes
(``setattr(MeshSet, name, ...)`` in ``pymeshlab/__init__.py``), and the
pybind11 class accepts them (its instances refuse new attributes, the class
does not), so no subclass is needed: ``register`` adds the methods the same
way and replaces ``MeshSet.apply_filter`` and
``MeshSet.filter_parameter_values`` by wrappers that answer for pysmooth's
names and hand every other name to pymeshlab's own functions.
``unregister`` puts pymeshlab's functions back.

The method form differs from the function form in two ways, both MeshLab's:

- it works **in place** on the current mesh (``inplace=True`` by default;
  ``inplace=False`` still gives the function's new layer);
- lambda is spelt ``lambda_`` (MeshLab's parameter ``lambda``, which
  pymeshlab renames because it is a Python keyword); ``lam`` is accepted
  too.

Everything else (``mu``, ``stepsmoothnum``, ``selected``, ``weights``,
``boundary``, ``fixed``, ``progress``, ...) is the function's parameter,
and the return value is the function's dict.  Like pymeshlab's filter
methods, the methods take keyword arguments only.
"""

import inspect
import threading

from .._core.optional import require
from . import filters

__all__ = [
    "MESHLAB_NAMES",
    "call_filter",
    "is_registered",
    "method_parameter_values",
    "register",
    "unregister",
]

# The names of pysmooth's filters in MeshLab filter scripts (.mlx), in the
# style of MeshLab's own ("Taubin Smooth", "Smooth: Laplacian Vertex
# Color"); the prefix keeps them apart from MeshLab's (pysmooth.meshlab.mlx).
MESHLAB_NAMES = {
    "apply_coord_lambda_mu_smoothing": "pysmooth: Lambda-Mu Smoothing",
    "apply_coord_chebyshev_smoothing": "pysmooth: Chebyshev Smoothing",
    "apply_color_lambda_mu_smoothing_per_vertex": "pysmooth: Vertex Color Lambda-Mu Smoothing",
    "apply_color_chebyshev_smoothing_per_vertex": "pysmooth: Vertex Color Chebyshev Smoothing",
    "apply_scalar_lambda_mu_smoothing_per_vertex": "pysmooth: Vertex Quality Lambda-Mu Smoothing",
    "apply_scalar_chebyshev_smoothing_per_vertex": "pysmooth: Vertex Quality Chebyshev Smoothing",
    "apply_coord_spectral_denoising": "pysmooth: Spectral Denoising",
}

# function parameter -> method parameter (MeshLab's spelling)
_RENAMED = {"lam": "lambda_"}

_lock = threading.Lock()
# what register() replaced, to put back: {"cls": MeshSet, "originals": {...}}
_state: dict = {}
_methods: dict = {}  # name -> the function bound as MeshSet.<name>


def _filter_function(name):
    if name not in filters.filter_list():
        raise ValueError(f"unknown pysmooth filter {name!r}; filters: {', '.join(filters.filter_list())}")
    return getattr(filters, name)


def method_parameter_values(name):
    """``{parameter: default}`` of the method form of pysmooth filter
    ``name``: the function's parameters with ``lam`` spelt ``lambda_`` and
    ``inplace`` defaulting to True (what ``ms.filter_parameter_values(name)``
    answers after ``register()``)."""
    out = {}
    for param, default in filters.filter_parameter_values(name).items():
        out[_RENAMED.get(param, param)] = True if param == "inplace" else default
    return out


def _function_kwargs(name, params):
    """The method's keyword arguments as the function's."""
    f = _filter_function(name)
    accepted = inspect.signature(f).parameters
    kwargs = dict(params)
    for old, new in _RENAMED.items():
        if old in accepted and new in kwargs:
            if old in kwargs:
                raise TypeError(f"{name}() got both {new}= and {old}= (the same parameter)")
            kwargs[old] = kwargs.pop(new)
    kwargs.setdefault("inplace", True)
    return f, kwargs


def call_filter(ms, name, **params):
    """Run pysmooth filter ``name`` on ``ms`` as the MeshSet method does
    (in place unless ``inplace=False``; ``lambda_`` or ``lam``), whether or
    not the methods are registered.  Returns the filter's dict."""
    f, kwargs = _function_kwargs(name, params)
    return f(ms, **kwargs)


def _method_signature(name):
    params = [inspect.Parameter("self", inspect.Parameter.POSITIONAL_OR_KEYWORD)]
    for param, default in method_parameter_values(name).items():
        params.append(inspect.Parameter(param, inspect.Parameter.KEYWORD_ONLY, default=default))
    return inspect.Signature(params)


def _make_method(name):
    def method(self, **kwargs):
        return call_filter(self, name, **kwargs)

    method.__name__ = name
    method.__qualname__ = f"MeshSet.{name}"
    method.__module__ = __name__
    method.__signature__ = _method_signature(name)
    method.__doc__ = (
        f"pysmooth's ``{name}`` as a MeshSet method (``pysmooth.meshlab.register()``): "
        "in place on the current mesh unless ``inplace=False``, lambda spelt "
        "``lambda_`` as in MeshLab's filters (``lam`` accepted), keyword arguments only.\n\n"
        + (inspect.getdoc(_filter_function(name)) or "")
    )
    return method


def _apply_filter(self, filter_name, **kwargs):
    """``MeshSet.apply_filter`` after ``pysmooth.meshlab.register()``:
    pysmooth's filters by name (as their methods: in place, ``lambda_``),
    every other name to pymeshlab's own ``apply_filter``."""
    if filter_name in _methods:
        return call_filter(self, filter_name, **kwargs)
    return _state["originals"]["apply_filter"](self, filter_name, **kwargs)


def _filter_parameter_values(self, filter_name, *args, **kwargs):
    """``MeshSet.filter_parameter_values`` after
    ``pysmooth.meshlab.register()``: pysmooth's filters answer with their
    method parameters, every other name goes to pymeshlab's own."""
    if filter_name in _methods:
        return method_parameter_values(filter_name)
    return _state["originals"]["filter_parameter_values"](self, filter_name, *args, **kwargs)


_WRAPPERS = {"apply_filter": _apply_filter, "filter_parameter_values": _filter_parameter_values}


def is_registered():
    """Whether ``register()`` is in effect."""
    return bool(_state)


def register():
    """Bind pysmooth's filters (``filter_list()``) as ``pymeshlab.MeshSet``
    methods and teach ``MeshSet.apply_filter`` / ``filter_parameter_values``
    their names.  Opt-in: importing pysmooth changes nothing.

    Calling it again is harmless.  A name that pymeshlab already uses (one
    of its filters, or any MeshSet attribute) is a RuntimeError, raised
    before anything is bound.  Returns the names bound.
    """
    pymeshlab = require("pymeshlab", "meshlab")
    cls = pymeshlab.MeshSet
    with _lock:
        if _state:
            if _state["cls"] is not cls:
                raise RuntimeError("pysmooth's filters are registered on another pymeshlab.MeshSet class")
            return sorted(_methods)
        names = filters.filter_list()
        theirs = set(pymeshlab.filter_list())
        clashes = [n for n in names if n in theirs or hasattr(cls, n)]
        if clashes:
            raise RuntimeError(
                "cannot register pysmooth's filters: pymeshlab.MeshSet already has "
                + ", ".join(clashes)
                + " (a pymeshlab filter or attribute of the same name); nothing was registered"
            )
        originals = {attr: inspect.getattr_static(cls, attr) for attr in _WRAPPERS}
        methods = {n: _make_method(n) for n in names}
        for n, m in methods.items():
            setattr(cls, n, m)
        for attr, wrapper in _WRAPPERS.items():
            setattr(cls, attr, wrapper)
        _methods.update(methods)
        _state.update(cls=cls, originals=originals)
        return sorted(methods)


def unregister():
    """Undo ``register()``: remove the methods and give ``apply_filter`` and
    ``filter_parameter_values`` back to pymeshlab.  Harmless when nothing is
    registered.  Returns the names removed."""
    with _lock:
        if not _state:
            return []
        cls = _state["cls"]
        for n, m in _methods.items():
            if inspect.getattr_static(cls, n, None) is m:
                delattr(cls, n)
        for attr, original in _state["originals"].items():
            if inspect.getattr_static(cls, attr, None) is _WRAPPERS[attr]:
                setattr(cls, attr, original)
        names = sorted(_methods)
        _methods.clear()
        _state.clear()
        return names
