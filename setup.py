"""Build of the pysmooth package: metadata lives in pyproject.toml; this file
only hooks in the C code.

- ``libraries``: csrc/src/*.c as a static library (setuptools' build_clib),
  compiled with the flag list of csrc/cflags.txt (see pysmooth/_build.py);
- ``cffi_modules``: the extension pysmooth._kernels, cffi's wrapper of
  csrc/include/pysmooth.h linked with that library;
- ``bdist_wheel.py_limited_api``: cffi builds the extension against the
  stable ABI (``_kernels.abi3.so``), so the wheel is tagged cp39-abi3 and
  serves every CPython >= 3.9.  Not for debug or free-threaded builds,
  where cffi does not use the stable ABI.
"""

import os
import runpy
import sys
import sysconfig

from setuptools import setup

HERE = os.path.dirname(os.path.abspath(__file__))
_build = runpy.run_path(os.path.join(HERE, "pysmooth", "_build.py"))

options = {}
if not hasattr(sys, "gettotalrefcount") and not sysconfig.get_config_var("Py_GIL_DISABLED"):
    options["bdist_wheel"] = {"py_limited_api": "cp39"}

setup(
    libraries=[_build["library"]()],
    cffi_modules=["pysmooth/_build.py:ffibuilder"],
    options=options,
)
