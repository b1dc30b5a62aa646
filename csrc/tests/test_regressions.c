/* test_regressions.c -- one test per bug found by review, fuzzing or the
 * sanitizers, so that it stays fixed.  Each names what went wrong. */
#include "pysmooth.h"
#include "check.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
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
    /* the largest capacity a val array can have (0.3 refuses larger ones
     * with PS_EINVAL: such an array cannot exist) */
    const int64_t cap = (int64_t)(PTRDIFF_MAX / 8);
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
    out.capacity = (int64_t)1 << 62;
    CHECK(st, ps_laplacian_from_faces(3, &f, NULL, work, sizeof work, &out) == PS_EINVAL);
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

/* ------------------------------------------------ adversarial pass (0.3) */

/* The fan of four triangles around vertex 0 (vertices 0..4), built with
 * uniform weights into *f. */
typedef struct fan_op {
    int64_t rowptr[6];
    int32_t col[24];
    double val[24], rowscale[5], diag[5];
    ps_operator K;
} fan_op;

static int build_fan(fan_op *f)
{
    static const int32_t fv[] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1};
    ps_faces faces = {4, NULL, fv, 3};
    unsigned char work[PS_TEST_THREADS_MAX * 5 * 12 + 5 * 8];
    ps_build_output out = {f->rowptr, f->col, f->val, 24, f->rowscale, f->diag,
                           NULL, NULL, 0, 0, 0};
    int err = ps_laplacian_from_faces(5, &faces, NULL, work, sizeof work, &out);
    ps_operator K = {5, f->rowptr, f->col, f->val, f->rowscale, f->diag};
    f->K = K;
    return err;
}

/* ps_filter_chebyshev with degree = INT64_MAX computed degree + 1 in
 * check_chebyshev: signed overflow (UBSan aborted; an optimiser may assume
 * the count positive and read past c).  Found by the adversarial pass; the
 * counts of coefficients are now checked against the size of an array
 * before any arithmetic (PS_EINVAL). */
static void chebyshev_degree_overflow(check_state *st)
{
    fan_op f;
    CHECK(st, build_fan(&f) == PS_OK);
    double c[2] = {0.5, 0.5}, x[15] = {0}, y[15], w[30];
    float xf[15] = {0}, yf[15], wf[30];
    CHECK(st, ps_filter_chebyshev(&f.K, 3, INT64_MAX, c, 1.0, x, y, w, NULL, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev_f32(&f.K, 3, INT64_MAX, c, 1.0, xf, yf, wf, NULL, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev(&f.K, 3, INT64_MAX / 8, c, 1.0, x, y, w, NULL, NULL, 0)
                  == PS_EINVAL); /* (degree + 1) doubles do not fit in memory */
    CHECK(st, ps_filter_product(&f.K, 3, INT64_MAX, c, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_product_f32(&f.K, 3, INT64_MAX / 4, c, xf, yf, wf, NULL, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_round_to_float(INT64_MAX / 4, c, c) == PS_EINVAL);
    CHECK(st, ps_bspline_symbol(3, INT64_MAX / 4, c, w) == PS_EINVAL);
}

/* Sizes whose byte counts overflow were not rejected: ps_gather_rows with
 * row_bytes = SIZE_MAX reached memcpy with a size of -1, and the filters
 * computed n * d * sizeof(REAL) in size_t, so a huge d wrapped to a small
 * memcpy and the row loops read far out of bounds.  Found by the
 * adversarial pass; every public function now checks the byte count of
 * every array it is given against PTRDIFF_MAX (PS_EINVAL) first. */
static void size_overflow(check_state *st)
{
    fan_op f;
    CHECK(st, build_fan(&f) == PS_OK);
    const int32_t idx[2] = {1, 0};
    double x[32] = {0}, y[32], w[64], c[2] = {0.5, 0.5}, dots[8];
    float xf[32] = {0}, yf[32], wf[64];
    CHECK(st, ps_gather_rows(2, SIZE_MAX, idx, x, y) == PS_EINVAL);
    CHECK(st, ps_gather_rows(2, (size_t)PTRDIFF_MAX / 2 + 1, idx, x, y) == PS_EINVAL);
    CHECK(st, ps_gather_rows(2, 8, idx, x, y) == PS_OK && y[0] == x[1]);
    /* n d elements fit in int64_t, their bytes do not */
    const int64_t d = ((int64_t)1 << 62) / 5;
    CHECK(st, ps_filter_product(&f.K, d, 2, c, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_product_f32(&f.K, d, 2, c, xf, yf, wf, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev(&f.K, d, 1, c, 1.0, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev_f32(&f.K, d, 1, c, 1.0, xf, yf, wf, NULL, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_matvec(&f.K, d, x, y) == PS_EINVAL);
    /* the signal fits, the Chebyshev work of two signals does not */
    const int64_t d2 = ((int64_t)1 << 62) / 5 / 8 + 1;
    CHECK(st, ps_filter_chebyshev(&f.K, d2, 1, c, 1.0, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    /* the moment step: dots of 2 d doubles even for an empty operator */
    ps_operator E = f.K;
    E.n = 0;
    CHECK(st, ps_chebyshev_moment_step(&E, INT64_MAX / 4, 1.0, x, y, NULL, dots, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_chebyshev_moment_step(&f.K, d, 1.0, x, y, NULL, dots, w, sizeof w)
                  == PS_EINVAL);
    /* the builders: edge and entry arrays beyond any memory */
    int64_t rowptr[6];
    int32_t col[16];
    double val[16], rs[5], diag[5];
    unsigned char bw[PS_TEST_THREADS_MAX * 5 * 12 + 5 * 8];
    ps_build_output out = {rowptr, col, val, INT64_MAX, rs, diag, NULL, NULL, 0, 0, 0};
    CHECK(st, ps_laplacian_from_edges(5, (int64_t)1 << 62, idx, NULL, bw, sizeof bw, &out)
                  == PS_EINVAL);
    const int32_t fv[] = {0, 1, 2};
    ps_faces huge = {(int64_t)1 << 40, NULL, fv, (int64_t)1 << 22};
    int64_t bound = -7;
    CHECK(st, ps_faces_entry_bound(&huge, &bound) == PS_EINVAL && bound == -7);
    CHECK(st, ps_laplacian_from_faces(5, &huge, NULL, bw, sizeof bw, &out) == PS_EINVAL);
    /* FFT views whose offsets overflow, batches whose line count does */
    ps_fft_plan *plan = NULL;
    CHECK(st, ps_fft_plan_create(8, PS_FFT_COMPLEX, &plan) == PS_OK);
    const size_t ws = ps_fft_work_size(plan);
    double *fw = malloc(ws), *fd = calloc(64, sizeof(double)), *fo = calloc(64, sizeof(double));
    CHECK(st, fw != NULL && fd != NULL && fo != NULL);
    CHECK(st, ps_fft_c2c(plan, 2, 1, (int64_t)1 << 62, 1, 0, fd, -1, 1.0, fw, ws) == PS_EINVAL);
    CHECK(st, ps_fft_c2c(plan, 1, 1, 0, INT64_MAX / 4, 0, fd, -1, 1.0, fw, ws) == PS_EINVAL);
    CHECK(st, ps_fft_c2c(plan, INT64_MAX / 2, 4, 0, 1, 0, fd, -1, 1.0, fw, ws) == PS_EINVAL);
    CHECK(st, ps_fft_c2c_out(plan, 2, 1, (int64_t)1 << 61, 1, 0, fd, fo, -1, 1.0, fw, ws)
                  == PS_EINVAL);
    CHECK(st, ps_fft_c2c(plan, 1, 1, 0, 1, 0, fd, -1, 1.0, fw, ws) == PS_OK);
    ps_fft_plan_destroy(plan);
    CHECK(st, ps_fft_plan_create(8, PS_FFT_REAL, &plan) == PS_OK);
    const size_t rws = ps_fft_work_size(plan);
    double *rw = malloc(rws);
    CHECK(st, rw != NULL);
    CHECK(st, ps_fft_r2c(plan, 1, 1, 0, (int64_t)1 << 61, 0, fd, 0, 1, 0, fo, 1.0, rw, rws)
                  == PS_EINVAL);
    CHECK(st, ps_fft_c2r(plan, 1, 1, 0, 1, 0, fd, 0, (int64_t)1 << 61, 0, fo, 1.0, rw, rws)
                  == PS_EINVAL);
    CHECK(st, ps_fft_r2c(plan, 1, 1, 0, 1, 0, fd, 0, 1, 0, fo, 1.0, rw, rws) == PS_OK);
    ps_fft_plan_destroy(plan);
    free(rw);
    free(fw);
    free(fd);
    free(fo);
    /* B-spline arrays of outer * n * inner elements beyond any memory */
    double sp[64] = {0}, u[4] = {0, 1, 2, 3}, so[64];
    CHECK(st, ps_bspline_prefilter(3, PS_SPLINE_PERIODIC, (int64_t)1 << 60, 4, 4, sp)
                  == PS_EINVAL);
    CHECK(st, ps_bspline_eval_axis(3, PS_SPLINE_PERIODIC, (int64_t)1 << 60, 4, 4, sp, 4, u, so)
                  == PS_EINVAL);
    const int bnd[4] = {0, 0, 0, 0};
    const int64_t shape[4] = {(int64_t)1 << 40, (int64_t)1 << 40, 4, 4};
    CHECK(st, ps_bspline_evaluate(3, bnd, 4, shape, 1, sp, 1, u, so) == PS_EINVAL);
    const int64_t small[1] = {4};
    CHECK(st, ps_bspline_evaluate(3, bnd, 1, small, 1, sp, INT64_MAX / 2, u, so) == PS_EINVAL);
    CHECK(st, ps_bspline_evaluate(3, bnd, 1, small, INT64_MAX / 2, sp, 1, u, so) == PS_EINVAL);
}

/* Documented conditions that were not checked: a decreasing fstart (the
 * entry bound, read from fstart[nfaces] only, then undercounted a face and
 * the builder read fvert past its end), an order that is not a permutation
 * in ps_operator_permute, a filter's work overlapping x or y, and
 * ps_gather_rows with x == y.  Found by the adversarial pass; all are
 * checked now (O(nfaces), O(n), O(1), O(1)) and return PS_EINVAL. */
static void unchecked_conditions(check_state *st)
{
    /* fstart {0, 5, 3}: face 0 claims 5 of the 3 indices there are */
    int32_t *fv = malloc(3 * sizeof(int32_t)); /* exactly 3: ASan sees a read past it */
    CHECK(st, fv != NULL);
    fv[0] = 0; fv[1] = 1; fv[2] = 2;
    const int64_t fs[] = {0, 5, 3};
    ps_faces bad = {2, fs, fv, 0};
    int64_t bound = -7;
    CHECK(st, ps_faces_entry_bound(&bad, &bound) == PS_EINVAL && bound == -7);
    int64_t rowptr[4] = {-9, -9, -9, -9};
    int32_t col[16];
    double val[16], rs[3], diag[3];
    unsigned char bw[PS_TEST_THREADS_MAX * 3 * 12 + 3 * 8];
    ps_build_output out = {rowptr, col, val, 16, rs, diag, NULL, NULL, 0, 0, 0};
    CHECK(st, ps_laplacian_from_faces(3, &bad, NULL, bw, sizeof bw, &out) == PS_EINVAL);
    CHECK(st, rowptr[0] == -9);
    free(fv);

    fan_op f;
    CHECK(st, build_fan(&f) == PS_OK);
    /* ps_operator_permute: order repeats a row, or inverse does not match */
    int32_t order[5] = {0, 1, 1, 3, 4}, inverse[5] = {0, 1, 2, 3, 4};
    int64_t prow[6] = {-9, -9, -9, -9, -9, -9};
    int32_t pcol[24];
    double pval[24], prs[5], pdiag[5];
    CHECK(st, ps_operator_permute(&f.K, order, inverse, prow, pcol, pval, prs, pdiag)
                  == PS_EINVAL);
    CHECK(st, prow[0] == -9); /* nothing written */
    order[2] = 2;
    inverse[3] = 4;
    inverse[4] = 3; /* order is the identity, inverse swaps 3 and 4 */
    CHECK(st, ps_operator_permute(&f.K, order, inverse, prow, pcol, pval, prs, pdiag)
                  == PS_EINVAL);
    inverse[3] = 3;
    inverse[4] = 4;
    CHECK(st, ps_operator_permute(&f.K, order, inverse, prow, pcol, pval, prs, pdiag) == PS_OK);
    CHECK(st, memcmp(prow, f.rowptr, sizeof prow) == 0);
    /* a column out of range reached inverse[] unchecked */
    const int32_t c0 = f.col[0];
    f.col[0] = 5;
    CHECK(st, ps_operator_permute(&f.K, order, inverse, prow, pcol, pval, prs, pdiag)
                  == PS_EINDEX);
    f.col[0] = c0;
    /* ps_operator_check: its markers inside the operator */
    CHECK(st, ps_operator_check(&f.K, f.val, 5 * sizeof(int32_t)) == PS_EINVAL);
    int32_t marks[5];
    CHECK(st, ps_operator_check(&f.K, marks, sizeof marks) == PS_OK);
    /* ps_bfs_order: a decreasing rowptr */
    const int64_t rp[4] = {0, 2, 1, 2};
    const int32_t rc[2] = {1, 0};
    int32_t o3[3], i3[3];
    CHECK(st, ps_bfs_order(3, rp, rc, o3, i3) == PS_EINVAL);

    /* filters: work overlapping x or y, x and y overlapping without being equal */
    double x[15], y[15], buf[64], c[3] = {0.25, 0.5, 0.25}, s[2] = {0.5, -0.53};
    float xf[15], yf[15], buff[64];
    for (int k = 0; k < 15; k++) {
        x[k] = (double)(k % 7) - 3.0;
        xf[k] = (float)x[k];
    }
    CHECK(st, ps_filter_product(&f.K, 3, 2, s, x, y, x, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_product(&f.K, 3, 2, s, x, y, y + 3, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_product(&f.K, 3, 2, s, x, x, x, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_product_f32(&f.K, 3, 2, s, xf, yf, yf, NULL, NULL, 0) == PS_EINVAL);
    memcpy(buf, x, sizeof x);
    CHECK(st, ps_filter_product(&f.K, 3, 2, s, buf, buf + 3, y, NULL, NULL, 0) == PS_EINVAL);
    /* Chebyshev work is two signals: its second half overlapping y counts */
    CHECK(st, ps_filter_chebyshev(&f.K, 3, 2, c, 1.0, x, buf + 20, buf, NULL, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev(&f.K, 3, 2, c, 1.0, x, y, y, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev_f32(&f.K, 3, 2, c, 1.0, xf, yf, buff + 1, NULL, NULL, 0)
                  == PS_OK);
    CHECK(st, ps_filter_chebyshev_f32(&f.K, 3, 2, c, 1.0, buff + 20, yf, buff, NULL, NULL, 0)
                  == PS_EINVAL);
    CHECK(st, ps_matvec(&f.K, 3, buf, buf + 1) == PS_EINVAL);
    CHECK(st, ps_matvec(&f.K, 3, x, y) == PS_OK);
    /* an output over the coefficients it reads */
    double cy[20];
    memcpy(cy + 2, s, sizeof s);
    CHECK(st, ps_filter_product(&f.K, 3, 2, cy + 2, x, cy, buf, NULL, NULL, 0) == PS_EINVAL);
    /* the work of a filter that needs none may be anything */
    CHECK(st, ps_filter_product(&f.K, 3, 0, s, x, y, y, NULL, NULL, 0) == PS_OK);
    CHECK(st, memcmp(x, y, sizeof x) == 0);
    /* ps_gather_rows: x == y and partial overlaps */
    const int32_t idx[5] = {4, 3, 2, 1, 0};
    memcpy(buf, x, sizeof x);
    CHECK(st, ps_gather_rows(5, 24, idx, buf, buf) == PS_EINVAL);
    CHECK(st, ps_gather_rows(5, 24, idx, buf, buf + 14) == PS_EINVAL);
    CHECK(st, memcmp(buf, x, sizeof x) == 0);
    CHECK(st, ps_gather_rows(5, 24, idx, buf, buf + 15) == PS_OK);
    /* the moment step: its four arrays pairwise apart */
    double t1[15], t0[15], dots[6], mw[64];
    memcpy(t1, x, sizeof t1);
    memcpy(t0, x, sizeof t0);
    CHECK(st, ps_chebyshev_moment_step(&f.K, 3, 0.5, t1, t0, NULL, t0 + 2, mw, sizeof mw)
                  == PS_EINVAL);
    CHECK(st, ps_chebyshev_moment_step(&f.K, 3, 0.5, t1, t0, NULL, dots, t1, sizeof t1)
                  == PS_EINVAL);
    CHECK(st, ps_chebyshev_moment_step(&f.K, 3, 0.5, t1, t1 + 1, NULL, dots, mw, sizeof mw)
                  == PS_EINVAL);
    CHECK(st, ps_chebyshev_moment_step(&f.K, 3, 0.5, t1, t0, NULL, dots, mw, sizeof mw)
                  == PS_OK);
}

/* Documented "must not overlap" rules of the FFT and B-spline functions
 * were not checked either (same review): ps_fft_c2c_out with out == in,
 * r2c / c2r with overlapping views, a scratch buffer inside the data, a
 * spline evaluated into its own coefficients. */
static void unchecked_overlaps_grids(check_state *st)
{
    ps_fft_plan *plan = NULL;
    CHECK(st, ps_fft_plan_create(8, PS_FFT_COMPLEX, &plan) == PS_OK);
    const size_t ws = ps_fft_work_size(plan);
    double *w = malloc(ws), *a = calloc(64, sizeof(double)), *b = calloc(64, sizeof(double));
    CHECK(st, w != NULL && a != NULL && b != NULL);
    CHECK(st, ps_fft_c2c_out(plan, 1, 1, 0, 1, 0, a, a, -1, 1.0, w, ws) == PS_EINVAL);
    CHECK(st, ps_fft_c2c_out(plan, 1, 1, 0, 1, 0, a, a + 15, -1, 1.0, w, ws) == PS_EINVAL);
    CHECK(st, ps_fft_c2c_out(plan, 1, 1, 0, 1, 0, a, a + 16, -1, 1.0, w, ws) == PS_OK);
    CHECK(st, ps_fft_c2c(plan, 1, 1, 0, 1, 0, a, -1, 1.0, a + 8, ws) == PS_EINVAL);
    ps_fft_plan_destroy(plan);
    CHECK(st, ps_fft_plan_create(8, PS_FFT_REAL, &plan) == PS_OK);
    const size_t rws = ps_fft_work_size(plan);
    double *rw = malloc(rws);
    CHECK(st, rw != NULL);
    /* real line: 8 doubles; spectrum 5 complex = 10 doubles */
    CHECK(st, ps_fft_r2c(plan, 1, 1, 0, 1, 0, a, 0, 1, 0, a + 7, 1.0, rw, rws) == PS_EINVAL);
    CHECK(st, ps_fft_r2c(plan, 1, 1, 0, 1, 0, a, 0, 1, 0, a + 8, 1.0, rw, rws) == PS_OK);
    CHECK(st, ps_fft_c2r(plan, 1, 1, 0, 1, 0, a, 0, 1, 0, a + 9, 1.0, rw, rws) == PS_EINVAL);
    CHECK(st, ps_fft_c2r(plan, 1, 1, 0, 1, 0, a, 0, 1, 0, a + 10, 1.0, rw, rws) == PS_OK);
    CHECK(st, ps_fft_c2r(plan, 1, 1, 0, 1, 0, a, 0, 1, 0, b, 1.0, a + 4, rws) == PS_EINVAL);
    /* the Fourier prefilter's scratch inside its data */
    const size_t pws = ps_bspline_prefilter_fft_work_size(plan);
    double *big = calloc(8 + pws / sizeof(double) + 1, sizeof(double));
    CHECK(st, big != NULL);
    for (int k = 0; k < 8; k++)
        big[k] = (double)k;
    CHECK(st, ps_bspline_prefilter_fft(plan, 3, 1, 1, big, big + 4, pws) == PS_EINVAL);
    CHECK(st, ps_bspline_prefilter_fft(plan, 3, 1, 1, big, big + 8, pws) == PS_OK);
    free(big);
    ps_fft_plan_destroy(plan);
    free(rw);
    free(w);
    free(a);
    free(b);
    /* spline evaluation into its own coefficients or parameters */
    double c[16], u[4] = {0.5, 1.5, 2.5, 3.5}, out[16];
    for (int k = 0; k < 16; k++)
        c[k] = (double)k;
    CHECK(st, ps_bspline_eval_axis(3, PS_SPLINE_MIRROR, 1, 8, 1, c, 4, u, c + 2) == PS_EINVAL);
    CHECK(st, ps_bspline_eval_axis(3, PS_SPLINE_MIRROR, 1, 8, 1, c, 4, u, u) == PS_EINVAL);
    CHECK(st, ps_bspline_eval_axis(3, PS_SPLINE_MIRROR, 1, 8, 1, c, 4, u, out) == PS_OK);
    const int bnd[1] = {PS_SPLINE_MIRROR};
    const int64_t shape[1] = {8};
    CHECK(st, ps_bspline_evaluate(3, bnd, 1, shape, 1, c, 4, u, c + 7) == PS_EINVAL);
    CHECK(st, ps_bspline_evaluate(3, bnd, 1, shape, 1, c, 4, u, u + 1) == PS_EINVAL);
    CHECK(st, ps_bspline_evaluate(3, bnd, 1, shape, 1, c, 4, u, out) == PS_OK);
    int64_t shape_in_out[8] = {8};
    CHECK(st, ps_bspline_evaluate(3, bnd, 1, shape_in_out, 1, c, 4, u,
                                  (double *)(void *)shape_in_out) == PS_EINVAL);
    /* the symbol may be computed in place, not shifted */
    double f[4] = {0.0, 0.1, 0.2, 0.3};
    CHECK(st, ps_bspline_symbol(3, 3, f, f + 1) == PS_EINVAL);
    CHECK(st, ps_bspline_symbol(3, 4, f, f) == PS_OK && f[0] == 1.0);
    double r[4] = {0.1, 0.2, 0.3, 0.4};
    CHECK(st, ps_round_to_float(3, r, r + 1) == PS_EINVAL);
    CHECK(st, ps_round_to_float(4, r, r) == PS_OK);
}

/* Offsets added to NULL (undefined behaviour even when the offset is 0),
 * found by clang's UBSan (gcc's does not flag them), which CI now runs on
 * the C tests: the builder split a NULL scratch for an empty mesh, the
 * Chebyshev filter of degree 0 (no work needed) offset a NULL work buffer,
 * and the FFT's twiddle-free last stage offset a NULL twiddle table (n = 3,
 * found by fuzz_fft).  The calls must succeed with exact results. */
static void null_offsets(check_state *st)
{
    int64_t rowptr[1] = {-1};
    double rowscale[1], diag[1];
    ps_faces none = {0, NULL, NULL, 0};
    ps_build_output out = {rowptr, NULL, NULL, 0, rowscale, diag, NULL, NULL, -1, -1, -1};
    CHECK(st, ps_laplacian_from_faces(0, &none, NULL, NULL, 0, &out) == PS_OK);
    CHECK(st, rowptr[0] == 0 && out.nnz == 0);
    const int64_t rp[3] = {0, 1, 2};
    const int32_t col[2] = {1, 0};
    const double rs[2] = {1.0, 1.0}, dg[2] = {1.0, 1.0};
    ps_operator K = {2, rp, col, NULL, rs, dg};
    const double c[1] = {0.5}, x[2] = {2.0, -4.0};
    double y[2] = {0.0, 0.0};
    CHECK(st, ps_filter_chebyshev(&K, 1, 0, c, 1.0, x, y, NULL, NULL, NULL, 0) == PS_OK);
    CHECK(st, y[0] == 1.0 && y[1] == -2.0);
    ps_fft_plan *plan = NULL;
    CHECK(st, ps_fft_plan_create(3, PS_FFT_COMPLEX, &plan) == PS_OK);
    double z[6] = {1.0, 0.0, 1.0, 0.0, 1.0, 0.0};
    const size_t ws = ps_fft_work_size(plan);
    double *w = malloc(ws > 0 ? ws : 1);
    CHECK(st, w != NULL && ps_fft_c2c(plan, 1, 1, 0, 1, 0, z, -1, 1.0, w, ws) == PS_OK);
    CHECK(st, fabs(z[0] - 3.0) < 1e-15 && fabs(z[2]) + fabs(z[3]) + fabs(z[4]) + fabs(z[5]) < 1e-15);
    free(w);
    ps_fft_plan_destroy(plan);
}

int main(void)
{
    check_state st = {0, 0};
    work_size_overflow(&st);
    unreferenced_vertex_moved(&st);
    operator_check_repeats(&st);
    chebyshev_degree_overflow(&st);
    size_overflow(&st);
    unchecked_conditions(&st);
    unchecked_overlaps_grids(&st);
    null_offsets(&st);
    return check_summary(&st, "C regression tests");
}
