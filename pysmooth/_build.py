"""cffi build script (out-of-line API mode) for the pysmooth C kernels.

The declarations come from the block between ``PS_CDEF_BEGIN`` and
``PS_CDEF_END`` in ``csrc/include/pysmooth.h``, and the sources are every
``csrc/src/*.c`` file, so the C library, its tests and this extension always
compile the same code from one header.

Flags: the list in ``csrc/cflags.txt``, which ``csrc/Makefile`` and
``csrc/CMakeLists.txt`` read too (``tests/test_packaging.py`` checks the
three).  The library sources are compiled with all of it as a static library
(setuptools' ``build_clib``, see ``setup.py``) that is linked into the
extension; the wrapper cffi generates (``_kernels.c``) gets the same list
without ``-pedantic``, because cffi's own code converts between function and
object pointers (POSIX allows it, ISO C does not), about a thousand
``-Wpedantic`` warnings with gcc that no change of ours can remove.
``PYSMOOTH_WERROR=1`` adds ``-Werror`` to both (CI sets it);
``PYSMOOTH_OPENMP=0`` builds the serial library.

``python pysmooth/_build.py`` builds the extension in place through the same
setuptools commands (``csrc/tools/sanitize.sh`` does this with sanitizer
``CFLAGS``).
"""

from __future__ import annotations

import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

from cffi import FFI

ROOT = pathlib.Path(__file__).resolve().parent.parent
HEADER = ROOT / "csrc" / "include" / "pysmooth.h"
CFLAGS_FILE = ROOT / "csrc" / "cflags.txt"
MODULE = "pysmooth._kernels"
LIBRARY_NAME = "pysmooth_c"
# flags of csrc/cflags.txt the cffi-generated wrapper cannot compile clean with
WRAPPER_EXCLUDED = ("-pedantic",)


def cdef_text() -> str:
    """The cffi-readable part of the public header."""
    text = HEADER.read_text()
    match = re.search(r"/\* PS_CDEF_BEGIN \*/(.*)/\* PS_CDEF_END \*/", text, re.S)
    if match is None:
        raise RuntimeError(f"{HEADER} has no PS_CDEF_BEGIN/PS_CDEF_END block")
    return match.group(1)


def sources() -> list[str]:
    """All C sources of the library, relative to the project root."""
    return sorted(str(p.relative_to(ROOT).as_posix()) for p in (ROOT / "csrc" / "src").glob("*.c"))


def cflags() -> list[str]:
    """The flag list of ``csrc/cflags.txt`` (comment lines start with '#')."""
    flags = []
    for line in CFLAGS_FILE.read_text().splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            flags.extend(line.split())
    if not flags:
        raise RuntimeError(f"no flags in {CFLAGS_FILE}")
    return flags


def _msvc() -> bool:
    """True when setuptools will compile with MSVC (no GCC-style flags)."""
    return sys.platform == "win32" and not os.environ.get("CC")


def openmp_flags() -> list[str]:
    """["-fopenmp"] when the C compiler accepts it, else [] (serial build).
    PYSMOOTH_OPENMP=0 turns OpenMP off."""
    if os.environ.get("PYSMOOTH_OPENMP", "1") == "0" or _msvc():
        return []
    cc = (os.environ.get("CC") or "cc").split()
    if shutil.which(cc[0]) is None:
        return []
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "omp.c"
        src.write_text("#include <omp.h>\nint main(void) { return omp_get_max_threads() > 0 ? 0 : 1; }\n")
        try:
            done = subprocess.run(
                [*cc, "-fopenmp", str(src), "-o", str(pathlib.Path(tmp) / "omp")],
                capture_output=True,
                timeout=60,
            )
        except (OSError, subprocess.SubprocessError):
            return []
        return ["-fopenmp"] if done.returncode == 0 else []


OPENMP = openmp_flags()


def library_flags() -> list[str]:
    """Compiler flags of ``csrc/src/*.c``: csrc/cflags.txt, -Werror when
    PYSMOOTH_WERROR=1, OpenMP."""
    if _msvc():
        return []
    werror = ["-Werror"] if os.environ.get("PYSMOOTH_WERROR", "0") == "1" else []
    return cflags() + werror + OPENMP


def wrapper_flags() -> list[str]:
    """Compiler flags of the cffi-generated wrapper: the library's without
    WRAPPER_EXCLUDED."""
    return [f for f in library_flags() if f not in WRAPPER_EXCLUDED]


def library() -> tuple[str, dict]:
    """The C library as a setuptools ``libraries`` entry (``build_clib``)."""
    private = sorted(str(p.relative_to(ROOT).as_posix()) for p in (ROOT / "csrc" / "src").glob("*.h"))
    return (
        LIBRARY_NAME,
        {
            "sources": sources(),
            "include_dirs": ["csrc/include"],
            "cflags": library_flags(),
            # every object is rebuilt when a header or the flag list changes
            "obj_deps": {"": ["csrc/include/pysmooth.h", "csrc/cflags.txt", *private]},
        },
    )


ffibuilder = FFI()
ffibuilder.cdef(cdef_text() + '\nextern "Python" int _ps_progress_trampoline(void *, int64_t, int64_t);\n')
ffibuilder.set_source(
    MODULE,
    '#include "pysmooth.h"\n',
    include_dirs=["csrc/include"],
    extra_compile_args=wrapper_flags(),
    extra_link_args=OPENMP,
    # build_clib's library first, then libm, which it needs
    libraries=[LIBRARY_NAME] + ([] if _msvc() else ["m"]),
)


def build_inplace(verbose: bool = False) -> None:
    """Build ``pysmooth/_kernels*.so`` next to this file with setuptools'
    build_clib + build_ext, the commands ``pip install`` runs (CC, CFLAGS and
    LDFLAGS from the environment are honoured)."""
    from setuptools import Distribution

    os.chdir(ROOT)
    dist = Distribution(
        {
            "name": "pysmooth-kernels",
            "libraries": [library()],
            "cffi_modules": ["pysmooth/_build.py:ffibuilder"],
        }
    )
    dist.script_args = ([] if verbose else ["--quiet"]) + ["build_clib", "build_ext", "--inplace"]
    dist.parse_command_line()
    dist.run_commands()


if __name__ == "__main__":
    build_inplace(verbose="-v" in sys.argv[1:])
