#!/usr/bin/env bash
# Runs the C unit tests under valgrind (memcheck); any error or definite
# leak fails the run.  Builds into $OUT (default: a fresh temp dir) without
# optimisation surprises (-O1 -g).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-$(mktemp -d "${TMPDIR:-/tmp}/pysmooth-valgrind.XXXXXX")}
command -v valgrind >/dev/null || { echo "valgrind.sh: valgrind not found (apt-get install valgrind)"; exit 2; }
make -s -C "$ROOT/csrc" BUILD="$OUT" CFLAGS="-O1 -g" all
status=0
for t in "$OUT"/test_*; do
    [ -x "$t" ] || continue
    echo "== valgrind $(basename "$t")"
    # libgomp keeps its thread pool until exit: only definite leaks count
    # from csrc/, as `make test` runs them (test_fuzz_coverage reads the header
    # by the relative path the compiler saw)
    if ! (cd "$ROOT/csrc" && valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
            --track-origins=yes "$t") > "$OUT/$(basename "$t").valgrind.log" 2>&1; then
        echo "   FAILED: $OUT/$(basename "$t").valgrind.log"; tail -20 "$OUT/$(basename "$t").valgrind.log"
        status=1
    else
        tail -1 "$OUT/$(basename "$t").valgrind.log"
    fi
done
exit $status
