#!/usr/bin/env bash
# Builds the C tests and the Python extension with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs them; any report fails the run.
#
#   csrc/tools/sanitize.sh                 # C tests + the default Python tests
#   csrc/tools/sanitize.sh tests/test_x.py # C tests + the given Python tests
#
# Everything is built under $OUT (default: a fresh temp dir); the source tree
# and the installed package are not touched: the extension is built from a
# copy of csrc/ and pysmooth/ and imported from there through PYTHONPATH.
# Environment: CC (default gcc), OUT, SKIP_C=1, SKIP_PY=1.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-$(mktemp -d "${TMPDIR:-/tmp}/pysmooth-sanitize.XXXXXX")}
CC=${CC:-gcc}
SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# the flag list of every build (csrc/cflags.txt); -O1 -g given later wins
PS_CFLAGS=$(grep -v '^[[:space:]]*#' "$ROOT/csrc/cflags.txt" | tr '\n' ' ')
# intercept_tls_get_addr=0: LeakSanitizer's tracking of dynamic TLS blocks
# can take a range of a newer glibc's layout for an older one's and crash
# scanning it after every test has passed ("Tracer caught signal 11", DTLS
# range ending near 0x2000...), depending only on where the blocks land
# (clang's libomp uses such TLS).  The library itself keeps nothing in TLS.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:intercept_tls_get_addr=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
echo "sanitize: building in $OUT"

if [ "${SKIP_C:-0}" != 1 ]; then
    echo "== C tests with $SAN"
    make -C "$ROOT/csrc" BUILD="$OUT/c" CC="$CC" CFLAGS="-O1 -g $SAN" ${OPENMP+OPENMP="$OPENMP"} test
    # the example program on a small mesh, and one of its error paths
    "$CC" $PS_CFLAGS -Werror -O1 -g $SAN -I"$ROOT/csrc/include" \
        "$ROOT/csrc/examples/ps_smooth.c" "$OUT/c/libpysmooth.a" -lm ${OPENMP--fopenmp} -o "$OUT/c/ps_smooth"
    printf 'OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0.5\n3 0 1 2\n3 0 2 3\n3 0 3 4\n3 0 4 1\n' \
        > "$OUT/c/fan.off"
    "$OUT/c/ps_smooth" --force --k-pb 0.2 --degree 12 "$OUT/c/fan.off" "$OUT/c/fan_s.off"
    "$OUT/c/ps_smooth" --coeffs 0.5,0.5 --weights cotangent --boundary meshlab \
        "$OUT/c/fan.off" "$OUT/c/x.off" 2>/dev/null && { echo "expected an error"; exit 1; }
    echo "example: ok"
fi

if [ "${SKIP_PY:-0}" != 1 ]; then
    echo "== Python extension with $SAN"
    SRC="$OUT/py"
    rm -rf "$SRC" && mkdir -p "$SRC"
    cp -r "$ROOT/csrc" "$SRC/csrc"
    rm -rf "$SRC/csrc/build"
    cp -r "$ROOT/pysmooth" "$SRC/pysmooth"
    rm -f "$SRC"/pysmooth/_kernels*.so "$SRC"/pysmooth/_kernels.c
    # the setuptools commands pip runs (build_clib + build_ext, flags from
    # csrc/cflags.txt), in place; PYSMOOTH_WERROR=1 from the environment
    # makes warnings errors (CI sets it)
    (cd "$SRC" && CC="$CC" CFLAGS="-O1 -g $SAN" LDFLAGS="$SAN" python pysmooth/_build.py \
        > "$OUT/py_build.log" 2>&1) || { cat "$OUT/py_build.log"; exit 1; }
    ls "$SRC"/pysmooth/_kernels*.so >/dev/null
    # libstdc++ too: C++ extensions (matplotlib, pymeshlab) throw exceptions,
    # and ASan must see the real __cxa_throw when it starts
    LIBASAN="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
    export PYTHONPATH="$SRC${PYTHONPATH:+:$PYTHONPATH}"
    # LeakSanitizer would report CPython's own allocations
    PYASAN="detect_leaks=0:abort_on_error=1"
    if [ $# -gt 0 ]; then
        TESTS=("$@")
    else
        TESTS=(tests/test_hardening.py tests/test_threads.py tests/test_validation.py
               tests/test_filter_exact.py tests/test_design.py)
        for t in tests/test_fft.py tests/test_spline.py; do
            [ -f "$ROOT/$t" ] && TESTS+=("$t")
        done
    fi
    cd "$SRC"  # so that `import pysmooth` finds the sanitized build first
    LD_PRELOAD="$LIBASAN" ASAN_OPTIONS="$PYASAN" python -c \
        "import pysmooth._kernels as k; assert k.__file__.startswith('$SRC'), k.__file__; print('extension:', k.__file__)"
    ARGS=()
    for t in "${TESTS[@]}"; do ARGS+=("$ROOT/$t"); done
    LD_PRELOAD="$LIBASAN" ASAN_OPTIONS="$PYASAN" \
        python -m pytest -q -p no:cacheprovider "${ARGS[@]}"
fi
echo "sanitize: clean"
