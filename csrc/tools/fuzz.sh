#!/usr/bin/env bash
# Builds the libFuzzer targets of csrc/fuzz/ with clang (ASan + UBSan) and
# runs each for FUZZ_TIME seconds (default 60).  A crash, a sanitizer report
# or a failed invariant stops the target and fails the run; the input is
# kept in $OUT/artifacts/ (replay: $OUT/<target> <file>).
#
#   csrc/tools/fuzz.sh                      # every target, 60 s each
#   FUZZ_TIME=10 csrc/tools/fuzz.sh fuzz_fft
#   csrc/tools/fuzz.sh --coverage           # only the coverage check below
#
# First it checks that every public function of pysmooth.h is called by a
# fuzz target and by a C test, and that TARGETS_ALL lists every
# csrc/fuzz/fuzz_*.c (csrc/tests/test_fuzz_coverage.c, also run by
# `make test`); a gap fails the run before any fuzzing.
#
# Environment: CLANG (default clang), OUT (default csrc/build/fuzz, which is
# git-ignored; the corpus there grows from run to run), FUZZ_TIME, FUZZ_ARGS.
# Needs Debian's clang (its compiler-rt ships libFuzzer): apt-get install clang
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
CSRC="$ROOT/csrc"
CLANG=${CLANG:-clang}
OUT=${OUT:-$CSRC/build/fuzz}
FUZZ_TIME=${FUZZ_TIME:-60}
command -v "$CLANG" >/dev/null || { echo "fuzz.sh: $CLANG not found (apt-get install clang)"; exit 2; }
mkdir -p "$OUT/artifacts"
# the flag list of every build (csrc/cflags.txt) with -Werror; -O1 -g win
PS_CFLAGS=$(grep -v '^[[:space:]]*#' "$CSRC/cflags.txt" | tr '\n' ' ')
FLAGS="$PS_CFLAGS -Werror -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all"
# The targets (csrc/fuzz/<name>.c) and what they reach:
#   fuzz_operator  builders, entry bound, options, operator check
#   fuzz_filter    filters (double, float), mat-vec, moment step, Lanczos
#                  step, vertex normals, round to float, thread counts,
#                  error strings, version
#   fuzz_reorder   BFS order, renumbering, permutation, gathering rows
#   fuzz_fft       plans, c2c in and out of place, r2c, c2r
#   fuzz_creases   the crease builder, its options and scratch size
#   fuzz_bspline   samples, symbol, poles, condition number, prefilters,
#                  evaluation on axes and at points
TARGETS_ALL=(fuzz_operator fuzz_filter fuzz_reorder fuzz_fft fuzz_bspline fuzz_creases)

mkdir -p "$OUT"
"$CLANG" -std=c99 -O1 -g -Wall -Wextra -pedantic -Werror "$CSRC/tests/test_fuzz_coverage.c" \
    -o "$OUT/test_fuzz_coverage"
"$OUT/test_fuzz_coverage" || { echo "fuzz.sh: coverage check failed"; exit 1; }
if [ "${1:-}" = --coverage ]; then
    exit 0
fi
if [ $# -gt 0 ]; then
    TARGETS=("$@")
else
    TARGETS=("${TARGETS_ALL[@]}")
fi
# the library once, with the same instrumentation minus the fuzzer main
LIBFLAGS="${FLAGS/fuzzer,/fuzzer-no-link,}"
mkdir -p "$OUT/obj"
OBJS=()
for src in "$CSRC"/src/*.c; do
    obj="$OUT/obj/$(basename "$src" .c).o"
    "$CLANG" $LIBFLAGS -I"$CSRC/include" -c "$src" -o "$obj"
    OBJS+=("$obj")
done
status=0
for t in "${TARGETS[@]}"; do
    "$CLANG" $FLAGS -I"$CSRC/include" "$CSRC/fuzz/$t.c" "${OBJS[@]}" -lm -o "$OUT/$t"
    mkdir -p "$OUT/corpus/$t"
    echo "== $t: ${FUZZ_TIME}s"
    start=$(date +%s)
    if ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:detect_leaks=1} \
       UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
       "$OUT/$t" -max_total_time="$FUZZ_TIME" -max_len=4096 -timeout=10 -rss_limit_mb=1024 \
           -print_final_stats=1 -artifact_prefix="$OUT/artifacts/$t-" ${FUZZ_ARGS:-} \
           "$OUT/corpus/$t" > "$OUT/$t.log" 2>&1; then
        echo "   ok after $(( $(date +%s) - start ))s: $(grep -E '^stat::number_of_executed_units' "$OUT/$t.log" | awk '{print $2}') runs, corpus $(ls "$OUT/corpus/$t" | wc -l)"
    else
        echo "   FAILED after $(( $(date +%s) - start ))s; log: $OUT/$t.log"
        grep -E "ERROR|invariant failed|runtime error|Test unit written" "$OUT/$t.log" | head -5 | sed 's/^/   /'
        status=1
    fi
done
exit $status
