/* test_regressions.c -- one test per bug found by review, fuzzing or the
 * sanitizers, so that it stays fixed.  Each names what went wrong. */
#include "pysmooth.h"
#include "check.h"

#include <stdint.h>
#include <string.h>

/* ps_laplacian_work_size wrapped around for a huge capacity: with
 * cap = 2^62 the size n * 8 + cap * 4 overflowed size_t to a few bytes, so a
 * tiny scratch buffer passed the check and the builder wrote past it.
 * Found by review; the size saturates at SIZE_MAX, and since rows are merged
 * in place it no longer depends on the capacity at all. */
#define PS_TEST_THREADS_MAX 8

static void work_size_overflow(check_state *st)
{
    const int64_t fs[] = {0, 3};
    const int32_t fv[] = {0, 1, 2};
    ps_faces f = {1, fs, fv, 0};
    const int64_t cap = (int64_t)1 << 62;
    CHECK(st, ps_laplacian_work_size(3, cap) == ps_laplacian_work_size(3, 6));
    CHECK(st, ps_laplacian_work_size(INT64_MAX, INT64_MAX) == SIZE_MAX);
    CHECK(st, ps_laplacian_work_size((int64_t)(SIZE_MAX / 8 + 1), 1) == SIZE_MAX);
    int64_t rowptr[4];
    int32_t col[6];
    double val[6], rowscale[3], diag[3];
    unsigned char work[PS_TEST_THREADS_MAX * 3 * 12 + 3 * 8]; /* any build thread count */
    const size_t one_thread = 3 * 20;
    CHECK(st, ps_laplacian_work_size(3, 6) <= sizeof work);
    /* the scratch the old code accepted: too small for one thread */
    CHECK(st, ps_laplacian_from_faces(3, &f, NULL, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL,
                                      cap, work, one_thread - 1, rowptr, col, val, rowscale,
                                      diag, NULL, NULL, NULL) == PS_ECAPACITY);
    /* the honest size works, whatever capacity the caller states */
    CHECK(st, ps_laplacian_from_faces(3, &f, NULL, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL,
                                      cap, work, ps_laplacian_work_size(3, cap), rowptr, col,
                                      val, rowscale, diag, NULL, NULL, NULL) == PS_OK);
    CHECK(st, rowptr[3] == 6);
}

int main(void)
{
    check_state st = {0, 0};
    work_size_overflow(&st);
    return check_summary(&st, "C regression tests");
}
