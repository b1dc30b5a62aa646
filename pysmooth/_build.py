"""cffi build script (out-of-line API mode) for the pysmooth C kernels.

The declarations come from the block between ``PS_CDEF_BEGIN`` and
``PS_CDEF_END`` in ``csrc/include/pysmooth.h``, and the sources are every
``csrc/src/*.c`` file, so the C library, its tests and this extension always
compile the same code from one header.
"""
import pathlib
import re

from cffi import FFI

ROOT = pathlib.Path(__file__).resolve().parent.parent
HEADER = ROOT / "csrc" / "include" / "pysmooth.h"


def cdef_text():
    """The cffi-readable part of the public header."""
    text = HEADER.read_text()
    match = re.search(r"/\* PS_CDEF_BEGIN \*/(.*)/\* PS_CDEF_END \*/", text, re.S)
    if match is None:
        raise RuntimeError(f"{HEADER} has no PS_CDEF_BEGIN/PS_CDEF_END block")
    return match.group(1)


def sources():
    """All C sources of the library, relative to the project root."""
    return sorted(str(p.relative_to(ROOT)) for p in (ROOT / "csrc" / "src").glob("*.c"))


ffibuilder = FFI()
ffibuilder.cdef(
    cdef_text()
    + '\nextern "Python" int _ps_progress_trampoline(void *, int64_t, int64_t);\n'
)
ffibuilder.set_source(
    "pysmooth._kernels",
    '#include "pysmooth.h"\n',
    sources=sources(),
    include_dirs=["csrc/include"],
    extra_compile_args=["-O3", "-std=c99"],
    libraries=["m"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
