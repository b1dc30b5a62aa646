"""MeshLab filter scripts (``.mlx``) that mix MeshLab's filters and pysmooth's.

A script is MeshLab's own XML form (what *Filters > Show current filter
script > Save* and ``MeshSet.save_filter_script`` write); pysmooth's filters
are ``<filter>`` elements of the same form, named as in
``pysmooth.meshlab.register.MESHLAB_NAMES``::

    <!DOCTYPE FilterScript>
    <FilterScript>
     <filter name="Taubin Smooth">
      <Param name="lambda" value="0.5" type="RichFloat"/>
      <Param name="mu" value="-0.53" type="RichFloat"/>
      <Param name="stepSmoothNum" value="5" type="RichInt"/>
     </filter>
     <filter name="pysmooth: Spectral Denoising">
      <Param name="degree" value="128" type="RichInt"/>
     </filter>
    </FilterScript>

- A MeshLab filter is named by its MeshLab name ("Taubin Smooth") and its
  parameters by MeshLab's names ("lambda", "stepSmoothNum", "Selected"),
  with MeshLab's types (``RichFloat``, ``RichInt``, ``RichBool``,
  ``RichEnum`` (an index), ``RichAbsPerc`` (an absolute value),
  ``RichDynamicFloat``, ``RichString``, ``RichMesh`` (a layer id),
  ``RichColor`` (r, g, b, a), ``RichPosition`` / ``RichDirection``
  (x, y, z), ``RichMatrix44f`` (val0..val15, row by row)).  pymeshlab's
  Python names follow from them the way pymeshlab derives them: a filter's
  through its own table (``pymeshlab/keys.txt``: "Taubin Smooth" ->
  ``taubin_smooth`` -> ``apply_coord_taubin_smoothing``), a parameter's by
  lower case, ``_`` for blanks and ``-``, and a ``_`` after a Python
  keyword ("lambda" -> ``lambda_``, "stepSmoothNum" -> ``stepsmoothnum``).
  pymeshlab's Python name of a filter is accepted too (MeshLab itself
  does not read that form).
- A pysmooth filter is named "pysmooth: Lambda-Mu Smoothing" (or by its
  Python name, ``apply_coord_lambda_mu_smoothing``).  Its parameters are
  the method's (``pysmooth.meshlab.register``) with MeshLab's spelling of
  the ones MeshLab's smoothers share: "lambda" (``lam`` also accepted),
  "stepSmoothNum", "Selected"; the others by their Python names ("mu",
  "k_pb", "degree", "window", ...).  Types: numbers ``RichFloat``, counts
  ``RichInt``, flags ``RichBool`` ("true" / "false"), choices
  ``RichString`` ("cotangent", "hamming"); ``sigma`` and ``kmax`` are a
  ``RichFloat`` or the ``RichString`` "auto"; ``features`` (the crease
  angle in degrees) is a ``RichFloat``, left out for none.  ``fixed``, ``inplace`` and
  ``progress`` have no place in a script: as MeshLab's filters do, every
  filter of a script works in place on the current mesh (select vertices
  with MeshLab's selection filters and set "Selected" to fix the others).
- A parameter left out keeps the filter's default (for MeshLab's, computed
  on the current mesh, as in MeshLab).

``read_script(path)`` checks a whole script before ``run_script`` applies
anything: malformed XML, an unknown filter, an unknown, repeated,
mistyped or unreadable parameter, and for pysmooth's filters any value
the filter refuses (tried on a small test sphere), are ValueErrors naming
the file and the filter.  Values only MeshLab can judge (ranges, layer
ids) and meshes that lack what a filter needs fail when the filter runs;
the filters before it have then been applied.
"""

import ctypes
import functools
import math
import numbers
import os
import re
import sys
import tempfile
import threading
import warnings
import xml.etree.ElementTree as ET

import numpy as np

from .._core.optional import require
from . import filters
from .register import MESHLAB_NAMES, call_filter, method_parameter_values

__all__ = ["meshlab_filter_name", "python_name", "read_script", "run_script", "write_script"]

# pysmooth parameters MeshLab's smoothers also have, in MeshLab's spelling
_PYSMOOTH_XML = {"lambda_": "lambda", "stepsmoothnum": "stepSmoothNum", "selected": "Selected"}
_PYSMOOTH_ALIASES = {"lam": "lambda_"}
_NOT_IN_SCRIPTS = ("fixed", "inplace", "progress")
_BY_XML_NAME = {xml: name for name, xml in MESHLAB_NAMES.items()}

# the XML types a parameter of each kind may have (the first is written)
_XML_TYPES = {
    "bool": ("RichBool",),
    "int": ("RichInt",),
    "int_or_mesh": ("RichInt", "RichMesh"),
    "enum": ("RichEnum",),
    "float": ("RichFloat", "RichDynamicFloat"),
    "percentage": ("RichAbsPerc",),
    "str": ("RichString", "RichOpenFile", "RichSaveFile"),
    "color": ("RichColor",),
    "point": ("RichPosition", "RichDirection", "RichPoint3f"),
    "matrix": ("RichMatrix44f",),
    # pysmooth's sigma and kmax: a number or "auto"
    "float_or_auto": ("RichFloat", "RichString"),
    # when pymeshlab's own type names could not be read
    "int_or_enum": ("RichInt", "RichMesh", "RichEnum"),
    "float_or_percentage": ("RichFloat", "RichDynamicFloat", "RichAbsPerc"),
    "unsupported": (),
}

_lock = threading.RLock()


# ------------------------------------------------------------------ names
def python_name(name):
    """pymeshlab's Python name of a MeshLab name, as pymeshlab computes it
    (``FunctionSet::toPythonName``): lower case, blanks, ``/`` and ``-``
    to ``_``, ``().,'":+`` dropped, ``_`` after a Python keyword.
    "stepSmoothNum" -> "stepsmoothnum", "lambda" -> "lambda_"."""
    out = name.lower().replace(" ", "_").replace("/", "_").replace("-", "_")
    out = re.sub(r"[().,'\":+]+", "", out)
    return out + "_" if out in _PY_KEYWORDS else out


# pymeshlab's list (helpers/common.h), not Python's keyword module
_PY_KEYWORDS = frozenset(
    "False await else import pass None break except in raise True class finally is return "
    "and continue for lambda try as def from nonlocal while assert del global not with "
    "async elif if or yield".split()
)


def _pymeshlab():
    return require("pymeshlab", "meshlab")


@functools.cache
def _renamed():
    """pymeshlab's table of its 2022.2 renaming (``keys.txt``): the name it
    derives from a MeshLab name ("taubin_smooth") -> the filter's name
    ("apply_coord_taubin_smoothing")."""
    path = os.path.join(os.path.dirname(_pymeshlab().__file__), "keys.txt")
    table = {}
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2:
                    table[parts[0]] = parts[1]
    except OSError:
        pass  # a pymeshlab without the table: derived names only
    return table


def meshlab_filter_name(name):
    """pymeshlab's name of the MeshLab filter called ``name`` in scripts
    ("Taubin Smooth" -> "apply_coord_taubin_smoothing"), or None when the
    installed pymeshlab has no such filter.  pymeshlab's own name is
    accepted as well."""
    available = set(_pymeshlab().filter_list())
    derived = python_name(name)
    for candidate in (_renamed().get(derived), derived, name):
        if candidate in available:
            return candidate
    return None


def _resolve(xml_name):
    """(python name, is pysmooth's) of a script's filter name, or (None, False)."""
    if xml_name in _BY_XML_NAME:
        return _BY_XML_NAME[xml_name], True
    if xml_name in filters.filter_list():
        return xml_name, True
    return meshlab_filter_name(xml_name), False


# ------------------------------------------------------------------ parameter kinds
def _default_kind(default):
    if isinstance(default, bool):
        return "bool"
    if isinstance(default, numbers.Integral):
        return "int"
    if default is None or isinstance(default, numbers.Real):
        return "float"
    if default == "auto":
        return "float_or_auto"
    if isinstance(default, str):
        return "str"
    return "unsupported"


def _pysmooth_kinds(name):
    """{method parameter: kind} of the parameters a script may give."""
    return {p: _default_kind(d) for p, d in method_parameter_values(name).items() if p not in _NOT_IN_SCRIPTS}


def _scratch():
    """A small MeshSet with every per-vertex and per-face attribute a
    filter may ask for (colour, quality): the test mesh of the checks."""
    ms = _pymeshlab().MeshSet()
    ms.create_sphere(subdiv=1)
    ms.compute_color_by_function_per_vertex()
    ms.compute_color_by_function_per_face()
    ms.compute_scalar_by_function_per_vertex(q="1")
    ms.compute_scalar_by_function_per_face(q="1")
    return ms


@functools.lru_cache(maxsize=1)
def _reference_meshset():
    return _scratch()


def _captured_stdout(fn, *args):
    """What ``fn(*args)`` writes to the process's standard output (file
    descriptor 1: pymeshlab prints from C++), or "" where that cannot be
    captured."""
    try:
        fflush = ctypes.CDLL(None).fflush
        fflush.argtypes = [ctypes.c_void_p]
    except (OSError, AttributeError, TypeError):
        return ""
    with _lock, tempfile.TemporaryFile() as out:
        if sys.stdout is not None:
            sys.stdout.flush()
        fflush(None)
        try:
            saved = os.dup(1)
        except OSError:
            return ""
        try:
            os.dup2(out.fileno(), 1)
            try:
                fn(*args)
            finally:
                fflush(None)
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        out.seek(0)
        return out.read().decode("utf-8", "replace")


def _printed_types(name):
    """pymeshlab's type names of the parameters of filter ``name``
    ("PercentageValue", "str" for an enum, "float (bounded)", ...), as
    ``print_filter_parameter_list`` prints them; {} if unreadable."""
    try:
        text = _captured_stdout(_pymeshlab().print_filter_parameter_list, name)
    except Exception:  # pymeshlab refused: fall back on the values' types
        return {}
    return dict(re.findall(r"^\t(\S+) : (.*?) = ", text, flags=re.M))


def _meshlab_kind(value, printed):
    pymeshlab = _pymeshlab()
    if printed is not None and printed.startswith("Shot"):
        return "unsupported"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, numbers.Integral):
        if printed is None:
            return "int_or_enum"
        return "enum" if printed == "str" else "int_or_mesh"
    if isinstance(value, numbers.Real):
        if printed is None:
            return "float_or_percentage"
        return "percentage" if printed.startswith("Percentage") else "float"
    if isinstance(value, str):
        return "str"
    if isinstance(value, pymeshlab.Color):
        return "color"
    if isinstance(value, np.ndarray):
        return {(3,): "point", (4, 4): "matrix"}.get(value.shape, "unsupported")
    return "unsupported"


@functools.cache
def _meshlab_kinds(name):
    """{parameter: kind} of pymeshlab filter ``name`` (from its parameter
    list on the test mesh: nothing is run)."""
    with _lock:
        values = _reference_meshset().filter_parameter_values(name)
    printed = _printed_types(name)
    if set(printed) != set(values):
        printed = {}
    return {p: _meshlab_kind(v, printed.get(p)) for p, v in values.items()}


# ------------------------------------------------------------------ reading values
_INT = re.compile(r"[+-]?\d+")


def _attr(elem, key, what):
    v = elem.get(key)
    if v is None:
        raise ValueError(f"{what}: no {key}= attribute")
    return v.strip()


def _int(text, what):
    if not _INT.fullmatch(text):
        raise ValueError(f"{what}: {text!r} is not an integer")
    return int(text)


def _float(text, what):
    try:
        x = float(text)
    except ValueError:
        raise ValueError(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(x):
        raise ValueError(f"{what}: {text!r} is not a finite number")
    return x


def _pure_value(x):
    pymeshlab = _pymeshlab()
    cls = getattr(pymeshlab, "PureValue", None) or pymeshlab.AbsoluteValue
    return cls(x)


def _described(elem, xml_type, what):
    """MeshLab (and pymeshlab's loader) silently ignore the value of these
    types without their description: refuse instead."""
    keys = ("enum_cardinality",) if xml_type == "RichEnum" else ("min", "max")
    for key in keys:
        text = elem.get(key)
        if text is None:
            raise ValueError(
                f"{what}: a {xml_type} needs {' and '.join(k + '=' for k in keys)} "
                "(without them MeshLab ignores the value)"
            )
        if xml_type == "RichEnum":
            _int(text.strip(), f"{what}: {key}")
        else:
            _float(text.strip(), f"{what}: {key}")


def _parse_value(elem, kind, what):
    """The Python value of one <Param> element of a parameter of ``kind``."""
    accepted = _XML_TYPES[kind]
    if not accepted:
        raise ValueError(f"{what}: pymeshlab cannot set parameters of this type")
    xml_type = elem.get("type")
    if xml_type is None:  # MeshLab always writes it; a hand-written script may not
        xml_type = "RichString" if kind == "float_or_auto" and elem.get("value") == "auto" else accepted[0]
    if xml_type not in accepted:
        raise ValueError(f"{what}: type {xml_type!r}, but the filter takes {' or '.join(accepted)}")
    if xml_type == "RichBool":
        text = _attr(elem, "value", what).lower()
        if text not in ("true", "false"):
            raise ValueError(f"{what}: RichBool value must be 'true' or 'false', got {text!r}")
        return text == "true"
    if xml_type in ("RichDynamicFloat", "RichAbsPerc", "RichEnum"):
        _described(elem, xml_type, what)
    if xml_type in ("RichInt", "RichMesh", "RichEnum"):
        value = _int(_attr(elem, "value", what), what)
        if xml_type == "RichEnum" and not 0 <= value < int(elem.get("enum_cardinality", "0")):
            raise ValueError(f"{what}: enum index {value} is not below enum_cardinality")
        return value
    if xml_type in ("RichFloat", "RichDynamicFloat"):
        return _float(_attr(elem, "value", what), what)
    if xml_type == "RichAbsPerc":
        return _pure_value(_float(_attr(elem, "value", what), what))
    if xml_type in ("RichString", "RichOpenFile", "RichSaveFile"):
        text = elem.get("value", "")
        if kind == "float_or_auto" and text != "auto":
            raise ValueError(f"{what}: a RichString value must be 'auto' (give a number as RichFloat)")
        return text
    if xml_type == "RichColor":
        rgba = [_int(_attr(elem, c, what), what) for c in "rgba"]
        if not all(0 <= c <= 255 for c in rgba):
            raise ValueError(f"{what}: colour components must be in 0..255, got {rgba}")
        return _pymeshlab().Color(*rgba)
    if xml_type in ("RichPosition", "RichDirection", "RichPoint3f"):
        return np.array([_float(_attr(elem, c, what), what) for c in "xyz"])
    # RichMatrix44f: val0..val15, row by row
    return np.array([_float(_attr(elem, f"val{i}", what), what) for i in range(16)]).reshape(4, 4)


# ------------------------------------------------------------------ reading scripts
def _dry_run(name, params, what, state):
    """pysmooth's filter ``name`` on a small test sphere: the values the
    filter refuses are refused before anything is applied."""
    if "scratch" not in state:
        state["scratch"] = _scratch()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            call_filter(state["scratch"], name, **params)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{what}: {e}") from None


def _read_filter(elem, index, where, state):
    if elem.tag == "xmlfilter":
        raise ValueError(
            f"{where}: filter {index} <xmlfilter name={elem.get('name')!r}>: MeshLab's XML-plugin "
            "filters (before MeshLab 2020.03) are not supported by pymeshlab; save the script again "
            "with a current MeshLab"
        )
    if elem.tag != "filter":
        raise ValueError(f"{where}: element {index} <{elem.tag}> (a filter script holds <filter> elements)")
    xml_name = elem.get("name")
    if not xml_name:
        raise ValueError(f"{where}: filter {index} has no name= attribute")
    what = f"{where}: filter {index} {xml_name!r}"
    name, ours = _resolve(xml_name)
    if name is None:
        raise ValueError(
            f"{what}: unknown filter: not one of pysmooth's ({', '.join(map(repr, MESHLAB_NAMES.values()))}) "
            "and not a MeshLab filter of the installed pymeshlab"
        )
    kinds = _pysmooth_kinds(name) if ours else _meshlab_kinds(name)
    params = {}
    for p in elem:
        if p.tag != "Param":
            raise ValueError(f"{what}: element <{p.tag}> (a filter holds <Param> elements)")
        pname = p.get("name")
        if not pname:
            raise ValueError(f"{what}: a <Param> has no name= attribute")
        key = python_name(pname)
        if ours:
            key = _PYSMOOTH_ALIASES.get(pname, key)
        pwhat = f"{what}: parameter {pname!r}"
        if key not in kinds:
            if ours and key in _NOT_IN_SCRIPTS:
                raise ValueError(
                    f"{pwhat} has no place in a script (filters of a script work in place on the "
                    "current mesh; fix vertices with a selection and Selected)"
                )
            known = [_PYSMOOTH_XML.get(k, k) for k in kinds] if ours else list(kinds)
            raise ValueError(f"{pwhat}: unknown parameter; the filter's are {', '.join(known)}")
        if key in params:
            raise ValueError(f"{pwhat} is given twice")
        params[key] = _parse_value(p, kinds[key], pwhat)
    if ours:
        _dry_run(name, params, what, state)
    return name, params, what


def _parse_root(root, where):
    if root.tag != "FilterScript":
        raise ValueError(f"{where}: not a MeshLab filter script (root <{root.tag}>, expected <FilterScript>)")
    state = {}  # the test sphere of the dry runs, made when first needed
    return [_read_filter(elem, i, where, state) for i, elem in enumerate(root, 1)]


def _parse(path):
    where = os.fspath(path)
    try:
        root = ET.parse(where).getroot()
    except ET.ParseError as e:
        raise ValueError(f"{where}: malformed XML: {e}") from None
    return _parse_root(root, where)


def read_script(path):
    """The filters of a filter script as ``[(name, params), ...]``:
    pymeshlab's or pysmooth's Python name and the keyword arguments of
    ``ms.apply_filter(name, **params)`` (pysmooth's in their method form,
    ``lambda_``...).  Every check of ``run_script`` is made here; a bad
    script is a ValueError naming the file and the filter."""
    return [(name, params) for name, params, _ in _parse(path)]


def run_script(ms, path):
    """Apply the filter script at ``path`` (MeshLab's filters and
    pysmooth's, in order) to ``ms``, a ``pymeshlab.MeshSet``; registration
    (``register()``) is not needed.  As in MeshLab, each filter works on
    the current mesh, pysmooth's in place.

    The whole script is checked first (``read_script``): a malformed or
    wrong script is a ValueError naming the file and the filter, and
    nothing is applied.  A filter failing on the mesh raises ValueError /
    TypeError (pysmooth's) or RuntimeError (pymeshlab's), naming the file
    and the filter, with the filters before it applied.  Returns the list
    of the filters' results (pymeshlab's output dicts, pysmooth's info
    dicts)."""
    pymeshlab = _pymeshlab()
    if not isinstance(ms, pymeshlab.MeshSet):
        raise TypeError(f"ms must be a pymeshlab.MeshSet, got {type(ms).__name__}")
    steps = _parse(path)
    results = []
    for name, params, what in steps:
        try:
            if name in MESHLAB_NAMES:
                out = call_filter(ms, name, **params)
            else:
                out = ms.apply_filter(name, **params)
        except (ValueError, TypeError) as e:
            raise type(e)(f"{what} failed (the filters before it were applied): {e}") from e
        except Exception as e:
            raise RuntimeError(f"{what} failed (the filters before it were applied): {e}") from e
        results.append(out)
    return results


# ------------------------------------------------------------------ writing scripts
def _number_text(x):
    return repr(float(x))  # the shortest text that reads back to the same double


@functools.cache
def _learned(name):
    """MeshLab's names and types for pymeshlab filter ``name``: what
    pymeshlab records when it runs the filter (at its defaults, on the test
    sphere): (filter name, {python parameter: <Param> element})."""
    ms = _scratch()
    ms.clear_filter_script()
    try:
        ms.apply_filter(name)
    except Exception as e:
        raise ValueError(
            f"cannot learn MeshLab's names for {name}: pymeshlab could not run it on a test sphere "
            f"({e}); save such a script from MeshLab or with MeshSet.save_filter_script"
        ) from None
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "learned.mlx")
        ms.save_filter_script(path)
        elems = ET.parse(path).getroot().findall("filter")
    if not elems:
        raise ValueError(f"cannot learn MeshLab's names for {name}: pymeshlab recorded nothing")
    elem = elems[-1]
    return elem.get("name"), {python_name(p.get("name")): p for p in elem.findall("Param")}


def _is_int(v):
    return isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_))


def _is_real(v):
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def _set_value(elem, xml_type, value, what, template=None):
    """Fill <Param> ``elem`` of ``xml_type`` with Python ``value``; a
    ``template`` (the <Param> pymeshlab recorded) gives the attributes
    MeshLab needs besides the value (enum names, min / max)."""
    pymeshlab = _pymeshlab()
    elem.set("type", xml_type)
    if template is not None:
        for key in sorted(template.keys()):
            if key not in ("name", "type", "description", "tooltip"):
                elem.set(key, template.get(key, ""))
    if xml_type == "RichBool":
        if not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"{what}: expected True or False, got {value!r}")
        elem.set("value", "true" if value else "false")
    elif xml_type in ("RichInt", "RichMesh"):
        if not _is_int(value):
            raise ValueError(f"{what}: expected an integer, got {value!r}")
        elem.set("value", str(int(value)))
    elif xml_type == "RichEnum":
        names = []
        if template is not None:
            count = int(template.get("enum_cardinality", "0"))
            names = [template.get(f"enum_val{i}") for i in range(count)]
        if isinstance(value, str) and value in names:
            value = names.index(value)
        if not _is_int(value):
            raise ValueError(f"{what}: expected an enum index or one of {names}, got {value!r}")
        elem.set("value", str(int(value)))
    elif xml_type in ("RichFloat", "RichDynamicFloat"):
        if not _is_real(value):
            raise ValueError(f"{what}: expected a number, got {value!r}")
        elem.set("value", _number_text(value))
    elif xml_type == "RichAbsPerc":
        if isinstance(value, pymeshlab.PercentageValue):
            raise ValueError(
                f"{what}: MeshLab scripts hold absolute values (RichAbsPerc); give a number or "
                "pymeshlab.PureValue, not a PercentageValue"
            )
        if not _is_real(value):
            if not hasattr(value, "value"):
                raise ValueError(f"{what}: expected a number or pymeshlab.PureValue, got {value!r}")
            value = value.value()
        elem.set("value", _number_text(value))
    elif xml_type in ("RichString", "RichOpenFile", "RichSaveFile"):
        if not isinstance(value, str):
            raise ValueError(f"{what}: expected a string, got {value!r}")
        elem.set("value", value)
    elif xml_type == "RichColor":
        if isinstance(value, pymeshlab.Color):
            value = (value.red(), value.green(), value.blue(), value.alpha())
        rgba = list(value) if isinstance(value, (list, tuple, np.ndarray)) else []
        if len(rgba) == 3:
            rgba.append(255)
        if len(rgba) != 4 or not all(_is_int(c) and 0 <= c <= 255 for c in rgba):
            raise ValueError(f"{what}: expected a pymeshlab.Color or 3-4 integers in 0..255, got {value!r}")
        for c, v in zip("rgba", rgba):
            elem.set(c, str(int(v)))
    elif xml_type in ("RichPosition", "RichDirection", "RichPoint3f", "RichMatrix44f"):
        shape = (4, 4) if xml_type == "RichMatrix44f" else (3,)
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            arr = np.zeros(0)
        if arr.shape != shape or not np.isfinite(arr).all():
            raise ValueError(f"{what}: expected finite numbers of shape {shape}, got {value!r}")
        keys = [f"val{i}" for i in range(16)] if shape == (4, 4) else list("xyz")
        for key, v in zip(keys, arr.ravel()):
            elem.set(key, _number_text(v))
    else:
        raise ValueError(f"{what}: parameters of type {xml_type} cannot be written")


def _pysmooth_element(name, params, what):
    elem = ET.Element("filter", name=MESHLAB_NAMES[name])
    kinds = _pysmooth_kinds(name)
    for key, value in params.items():
        key = _PYSMOOTH_ALIASES.get(key, key)
        pwhat = f"{what}: parameter {key!r}"
        if key not in kinds:
            if key in _NOT_IN_SCRIPTS:
                raise ValueError(f"{pwhat} has no place in a script (filters of a script work in place)")
            raise ValueError(f"{pwhat}: unknown parameter; the filter's are {', '.join(kinds)}")
        if value is None:
            continue  # the default (noise=None: estimated)
        kind = kinds[key]
        xml_type = _XML_TYPES[kind][0]
        if kind == "float_or_auto" and isinstance(value, str):
            xml_type = "RichString"
        p = ET.SubElement(elem, "Param", name=_PYSMOOTH_XML.get(key, key))
        _set_value(p, xml_type, value, pwhat)
    return elem


def _meshlab_element(name, params, what):
    xml_name, learned = _learned(name)
    elem = ET.Element("filter", name=xml_name)
    for key, value in params.items():
        pwhat = f"{what}: parameter {key!r}"
        if key not in learned:
            raise ValueError(f"{pwhat}: unknown parameter; the filter's are {', '.join(learned)}")
        template = learned[key]
        p = ET.SubElement(elem, "Param", name=template.get("name"))
        _set_value(p, template.get("type"), value, pwhat, template)
    return elem


def write_script(steps, path):
    """Save a pipeline as a filter script ``run_script`` runs (and whose
    MeshLab filters MeshLab reads).  ``steps``: ``(name, params)`` pairs
    (or bare names) as ``read_script`` returns them: pymeshlab's or
    pysmooth's Python name and the keyword arguments of
    ``ms.apply_filter(name, **params)``.  Only the parameters given are
    written (the others keep the filter's defaults).  Numbers are written
    so that they read back exactly.

    MeshLab's names of a MeshLab filter and its parameters are learned from
    what pymeshlab records when it runs the filter at its defaults on a
    small test sphere; a filter that cannot run there is a ValueError.  The
    script is checked as ``run_script`` checks it before the file is
    written (atomically).  Returns ``path``."""
    pymeshlab = _pymeshlab()
    where = os.fspath(path)
    theirs = set(pymeshlab.filter_list())
    root = ET.Element("FilterScript")
    for i, step in enumerate(steps, 1):
        name, params = (step, {}) if isinstance(step, str) else step
        what = f"{where}: step {i} {name!r}"
        if not isinstance(params, dict):
            raise ValueError(f"{what}: parameters must be a dict, got {type(params).__name__}")
        if name in MESHLAB_NAMES:
            root.append(_pysmooth_element(name, params, what))
        elif name in theirs:
            root.append(_meshlab_element(name, params, what))
        else:
            raise ValueError(f"{what}: unknown filter (neither pysmooth's nor pymeshlab's)")
    ET.indent(root, space=" ")
    text = "<!DOCTYPE FilterScript>\n" + ET.tostring(root, encoding="unicode") + "\n"
    _parse_root(ET.fromstring(text), where)  # what run_script will accept
    folder = os.path.dirname(os.path.abspath(where))
    fd, tmp = tempfile.mkstemp(prefix=".pysmooth-", suffix=".mlx", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, where)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return path
