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
    int uniform;
    CHECK(st, ps_laplacian_from_faces(6, &f, NULL, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL,
                                      24, work, sizeof work, rowptr, col, val, rowscale, diag,
                                      NULL, NULL, &uniform) == PS_OK);
    CHECK(st, rowptr[5] == rowptr[6]);
    ps_operator K = {6, rowptr, col, uniform ? NULL : val, rowscale, diag};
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

int main(void)
{
    check_state st = {0, 0};
    work_size_overflow(&st);
    unreferenced_vertex_moved(&st);
    return check_summary(&st, "C regression tests");
}
