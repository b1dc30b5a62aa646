"""cffi build script (out-of-line API mode) for the pysmooth C kernels.

The declarations come from the block between ``PS_CDEF_BEGIN`` and
``PS_CDEF_END`` in ``csrc/include/pysmooth.h``, and the sources are every
``csrc/src/*.c`` file, so the C library, its tests and this extension always
compile the same code from one header.
"""
import os
import pathlib
import re
import shutil
import subprocess
import tempfile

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


def openmp_flags():
    """["-fopenmp"] when the C compiler accepts it, else [] (serial build).
    PYSMOOTH_OPENMP=0 turns OpenMP off."""
    if os.environ.get("PYSMOOTH_OPENMP", "1") == "0":
        return []
    cc = (os.environ.get("CC") or "cc").split()
    if shutil.which(cc[0]) is None:
        return []
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "omp.c"
        src.write_text("#include <omp.h>\nint main(void) { return omp_get_max_threads() > 0 ? 0 : 1; }\n")
        try:
            done = subprocess.run(cc + ["-fopenmp", str(src), "-o", str(pathlib.Path(tmp) / "omp")],
                                  capture_output=True, timeout=60)
        except (OSError, subprocess.SubprocessError):
            return []
        return ["-fopenmp"] if done.returncode == 0 else []


OPENMP = openmp_flags()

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
    extra_compile_args=["-O3", "-std=c99"] + OPENMP,
    extra_link_args=OPENMP,
    libraries=["m"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
