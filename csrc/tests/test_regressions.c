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
 * in place it no longer depends on the capacity at all (0.3 dropped the
 * argument). */
#define PS_TEST_THREADS_MAX 8

static void work_size_overflow(check_state *st)
{
    const int64_t fs[] = {0, 3};
    const int32_t fv[] = {0, 1, 2};
    ps_faces f = {1, fs, fv, 0};
    const int64_t cap = (int64_t)1 << 62;
    CHECK(st, ps_laplacian_work_size(INT64_MAX) == SIZE_MAX);
    CHECK(st, ps_laplacian_work_size((int64_t)(SIZE_MAX / 8 + 1)) == SIZE_MAX);
    int64_t rowptr[4];
    int32_t col[6];
    double val[6], rowscale[3], diag[3];
    unsigned char work[PS_TEST_THREADS_MAX * 3 * 12 + 3 * 8]; /* any build thread count */
    const size_t one_thread = 3 * 20;
    CHECK(st, ps_laplacian_work_size(3) <= sizeof work);
    ps_build_output out = {rowptr, col, val, cap, rowscale, diag, NULL, NULL, 0, 0, 0};
    /* the scratch the old code accepted: too small for one thread */
    CHECK(st, ps_laplacian_from_faces(3, &f, NULL, work, one_thread - 1, &out) == PS_ECAPACITY);
    /* the honest size works, whatever capacity the caller states */
    CHECK(st, ps_laplacian_from_faces(3, &f, NULL, work, ps_laplacian_work_size(3), &out)
                  == PS_OK);
    CHECK(st, rowptr[3] == 6 && out.nnz == 6);
}

/* ps_smooth moved a vertex that no face uses by an ulp where the Python
 * layer did not: the Chebyshev recurrence forms f(0) x of an empty row as
 * the running sum c_0 x + c_1 x + ..., which misses x even when the
 * coefficients were scaled to sum to 1, and only Python wrote such rows
 * back.  Found by review; the kernels now keep them (0.3).  The mesh: a fan
 * of four triangles around vertex 0 and vertex 5 in no face, the design
 * ps_smooth's --k-pb 0.2 --degree 12 (Hamming) low-pass, in place on the
 * coordinates as ps_smooth runs it. */
static void unreferenced_vertex_moved(check_state *st)
{
    const int32_t fv[] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1};
    ps_faces f = {4, NULL, fv, 3};
    double v[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0.5, 0.1, 0.7, -0.3};
    const double v5[3] = {0.1, 0.7, -0.3};
    int64_t rowptr[7];
    int32_t col[24];
    double val[24], rowscale[6], diag[6];
    unsigned char work[PS_TEST_THREADS_MAX * 6 * 12 + 6 * 8];
    ps_build_output out = {rowptr, col, val, 24, rowscale, diag, NULL, NULL, 0, 0, 0};
    CHECK(st, ps_laplacian_from_faces(6, &f, NULL, work, sizeof work, &out) == PS_OK);
    CHECK(st, out.nempty == 1 && rowptr[5] == rowptr[6]);
    ps_operator K = {6, rowptr, col, out.uniform ? NULL : val, rowscale, diag};
    enum { DEG = 12 };
    const double pi = 3.14159265358979323846, theta = acos(1.0 - 2.0 * 0.2 / 2.0);
    double c[DEG + 1], dc = 0.0;
    for (int j = 0; j <= DEG; j++) {
        const double w = 0.54 + 0.46 * cos(j * pi / (DEG + 1));
        c[j] = w * (j == 0 ? theta / pi : 2.0 * sin(j * theta) / (j * pi));
        dc += c[j];
    }
    for (int j = 0; j <= DEG; j++)
        c[j] /= dc;
    double naive[3];
    for (int k = 0; k < 3; k++) {
        naive[k] = c[0] * v5[k] + c[1] * v5[k];
        for (int j = 2; j <= DEG; j++)
            naive[k] = naive[k] + c[j] * v5[k];
    }
    CHECK(st, memcmp(naive, v5, sizeof naive) != 0); /* what 0.2 wrote */
    double w2[2 * 18], v0[18];
    memcpy(v0, v, sizeof v0);
    CHECK(st, ps_filter_chebyshev(&K, 3, DEG, c, 1.0, v, v, w2, NULL, NULL, 0) == PS_OK);
    CHECK(st, memcmp(v + 15, v5, sizeof v5) == 0);
    CHECK(st, memcmp(v, v0, 15 * sizeof(double)) != 0); /* the fan itself was smoothed */
}

/* ps_operator_check accepted a row naming a column twice, or itself, though
 * the header promises distinct columns that differ from the row (the
 * Python layer's from_matrix and custom operators rely on the check).
 * Found by review; the check now finds both with per-column markers. */
static void operator_check_repeats(check_state *st)
{
    const int64_t rowptr[4] = {0, 2, 3, 4};
    int32_t col[4] = {1, 1, 0, 1};
    const double rs[3] = {0.5, 1, 1}, diag[3] = {1, 1, 1};
    ps_operator K = {3, rowptr, col, NULL, rs, diag};
    int32_t marks[3];
    CHECK(st, ps_operator_check(&K, marks, sizeof marks) == PS_EINVAL); /* 1 twice */
    col[1] = 2;
    CHECK(st, ps_operator_check(&K, marks, sizeof marks) == PS_OK);
    col[3] = 2; /* row 2 names itself */
    CHECK(st, ps_operator_check(&K, marks, sizeof marks) == PS_EINVAL);
}

int main(void)
{
    check_state st = {0, 0};
    work_size_overflow(&st);
    unreferenced_vertex_moved(&st);
    operator_check_repeats(&st);
    return check_summary(&st, "C regression tests");
}
