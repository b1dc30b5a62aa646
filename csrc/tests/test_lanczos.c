/* test_lanczos.c -- ps_lanczos_step against a dense reference (the
 * combination, K r_next, the two mass-weighted sums), the recurrence its
 * header comment gives (M-orthonormal vectors, alpha and beta the entries of
 * V^T M K V), its argument and aliasing errors, and the same bits for one
 * and two threads on an operator past PS_PARALLEL_ROWS; and
 * ps_weighted_gram, the other block-summed kernel of the analysis, the same
 * ways; and ps_chebyshev_normal_step against the moment step. */
#include "pysmooth.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>

enum { N = 7, NE = 9 };

/* A small graph: a 6-cycle with two chords, and vertex 6 isolated (an
 * empty row). */
static const int32_t edges[2 * NE] = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0, 0, 3, 1, 4, 2, 5};
static const double coords[3 * N] = {0, 0, 0, 1, 0, 0, 2, 1, 0, 2, 2, 1,
                                     1, 3, 0, 0, 2, 1, 5, 5, 5};

typedef struct graph {
    int64_t rowptr[N + 1];
    int32_t col[2 * NE];
    double val[2 * NE], rowscale[N], diag[N], mass[N];
    ps_operator K;
} graph;

/* weights: PS_WEIGHTS_*; uniform ones are given by rowscale (val NULL). */
static int build(graph *g, int weights)
{
    static unsigned char work[4096];
    ps_build_options opt = {0};
    opt.weights = weights;
    opt.vertices = coords;
    ps_build_output out = {g->rowptr, g->col, g->val, 2 * NE, g->rowscale, g->diag,
                           g->mass, NULL, 0, 0, 0};
    const int err = ps_laplacian_from_edges(N, NE, edges, &opt, work, sizeof work, &out);
    ps_operator K = {N, g->rowptr, g->col, weights == PS_WEIGHTS_UNIFORM ? NULL : g->val,
                     g->rowscale, g->diag};
    g->K = K;
    g->mass[N - 1] = 1.0; /* the isolated vertex: any positive weight */
    return err;
}

/* y = K x with the dense matrix of K. */
static void dense_matvec(const ps_operator *K, const double *x, double *y)
{
    double A[N * N];
    memset(A, 0, sizeof A);
    for (int64_t i = 0; i < N; i++) {
        A[i * N + i] = K->diag[i];
        for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++)
            A[i * N + K->col[k]] -= K->val != NULL ? K->val[k] : K->rowscale[i];
    }
    for (int i = 0; i < N; i++) {
        y[i] = 0.0;
        for (int j = 0; j < N; j++)
            y[i] += A[i * N + j] * x[j];
    }
}

static double dot_m(const double *m, const double *x, const double *y)
{
    double s = 0.0;
    for (int i = 0; i < N; i++)
        s += m[i] * x[i] * y[i];
    return s;
}

/* One step against the dense reference, with and without the mass, for
 * uniform (val NULL) and inverse-length weights. */
static void test_dense(check_state *st)
{
    for (int pass = 0; pass < 4; pass++) {
        graph g;
        CHECK(st, build(&g, pass < 2 ? PS_WEIGHTS_UNIFORM : PS_WEIGHTS_INVERSE_LENGTH) == PS_OK);
        const double *mass = pass % 2 ? g.mass : NULL, ones[N] = {1, 1, 1, 1, 1, 1, 1};
        double z[N], r[N], rp[N], rn[N], zn[N], ref[N], kref[N], y[N], dots[2];
        double work[2];
        const double coef[3] = {0.7, -0.3, 0.2};
        for (int i = 0; i < N; i++) {
            z[i] = sin(1.0 + 2.0 * i);
            r[i] = cos(0.5 + 1.3 * i);
            rp[i] = sin(0.2 * i) - 0.4;
            ref[i] = coef[0] * z[i] + coef[1] * r[i] + coef[2] * rp[i];
        }
        dense_matvec(&g.K, ref, kref);
        CHECK(st, ps_moment_work_size(N, 1) == sizeof work);
        CHECK(st, ps_lanczos_step(&g.K, mass, coef, z, r, rp, rn, zn, dots, work, sizeof work)
                      == PS_OK);
        const double *m = mass != NULL ? mass : ones;
        for (int i = 0; i < N; i++) {
            CHECK_CLOSE(st, rn[i], ref[i], 1e-15); /* not the bits: a compiler may fuse */
            CHECK_CLOSE(st, zn[i], kref[i], 1e-14);
        }
        CHECK(st, zn[N - 1] == 0.0); /* the empty row */
        CHECK_CLOSE(st, dots[0], dot_m(m, ref, ref), 1e-13);
        CHECK_CLOSE(st, dots[1], dot_m(m, ref, kref), 1e-13);
        /* z_next is ps_matvec of r_next, to the bit */
        CHECK(st, ps_matvec(&g.K, 1, rn, y) == PS_OK);
        int same = 1;
        for (int i = 0; i < N; i++)
            same &= y[i] == zn[i];
        CHECK(st, same);

        /* a NULL vector is zero and its coefficient is not read */
        const double first[3] = {1.0, NAN, NAN};
        CHECK(st, ps_lanczos_step(&g.K, mass, first, z, NULL, NULL, rn, zn, dots, work,
                                  sizeof work) == PS_OK);
        CHECK(st, memcmp(rn, z, sizeof z) == 0);
        dense_matvec(&g.K, z, kref);
        for (int i = 0; i < N; i++)
            CHECK_CLOSE(st, zn[i], kref[i], 1e-14);
        CHECK_CLOSE(st, dots[0], dot_m(m, z, z), 1e-13);
        const double skip[3] = {0.5, INFINITY, 2.0};
        CHECK(st, ps_lanczos_step(&g.K, mass, skip, z, NULL, rp, rn, zn, dots, work,
                                  sizeof work) == PS_OK);
        for (int i = 0; i < N; i++)
            CHECK_CLOSE(st, rn[i], 0.5 * z[i] + 2.0 * rp[i], 1e-15);

        /* z_next NULL: r_next and its norm only */
        memcpy(zn, z, sizeof z);
        CHECK(st, ps_lanczos_step(&g.K, mass, coef, z, r, rp, rn, NULL, dots, work,
                                  sizeof work) == PS_OK);
        CHECK(st, memcmp(zn, z, sizeof z) == 0);
        for (int i = 0; i < N; i++)
            CHECK_CLOSE(st, rn[i], ref[i], 1e-15);
        CHECK(st, dots[1] == 0.0);
        CHECK_CLOSE(st, dots[0], dot_m(m, ref, ref), 1e-13);
    }
}

/* The recurrence of the header comment, run for five steps: the vectors
 * v_j = r_j / s_j are M-orthonormal and alpha_j, beta_j are the entries of
 * V^T M K V. */
static void test_recurrence(check_state *st)
{
    graph g;
    CHECK(st, build(&g, PS_WEIGHTS_INVERSE_LENGTH) == PS_OK);
    enum { STEPS = 5 };
    double r[STEPS + 1][N], z[2][N], v[STEPS + 1][N], kv[N], dots[2], work[2];
    double alpha[STEPS], beta[STEPS], s[STEPS + 1];
    double start[N];
    for (int i = 0; i < N; i++)
        start[i] = 1.0 + sin(3.0 * i);
    double coef[3] = {1.0, 0.0, 0.0};
    CHECK(st, ps_lanczos_step(&g.K, g.mass, coef, start, NULL, NULL, r[0], z[0], dots, work,
                              sizeof work) == PS_OK);
    for (int j = 0; j < STEPS; j++) {
        s[j] = sqrt(dots[0]);
        alpha[j] = dots[1] / dots[0];
        coef[0] = 1.0 / s[j];
        coef[1] = -alpha[j] / s[j];
        coef[2] = j > 0 ? -s[j] / s[j - 1] : 0.0;
        CHECK(st, ps_lanczos_step(&g.K, g.mass, coef, z[j % 2], r[j], j > 0 ? r[j - 1] : NULL,
                                  r[j + 1], z[(j + 1) % 2], dots, work, sizeof work) == PS_OK);
        beta[j] = sqrt(dots[0]);
    }
    s[STEPS] = sqrt(dots[0]);
    for (int j = 0; j <= STEPS; j++)
        for (int i = 0; i < N; i++)
            v[j][i] = r[j][i] / s[j];
    for (int j = 0; j <= STEPS; j++)
        for (int k = 0; k <= STEPS; k++)
            CHECK_CLOSE(st, dot_m(g.mass, v[j], v[k]), j == k ? 1.0 : 0.0, 1e-10);
    for (int j = 0; j < STEPS; j++) {
        dense_matvec(&g.K, v[j], kv);
        CHECK_CLOSE(st, dot_m(g.mass, v[j], kv), alpha[j], 1e-12);
        CHECK_CLOSE(st, dot_m(g.mass, v[j + 1], kv), beta[j], 1e-12);
        CHECK(st, beta[j] > 0.1); /* a real step, not a vanishing residual */
    }
}

/* Argument errors: nothing is written. */
static void test_errors(check_state *st)
{
    graph g;
    CHECK(st, build(&g, PS_WEIGHTS_INVERSE_LENGTH) == PS_OK);
    double buf[6 * N], dots[2] = {-1.0, -1.0}, work[4], before[6 * N];
    for (int k = 0; k < 6 * N; k++)
        buf[k] = 0.25 * k;
    memcpy(before, buf, sizeof buf);
    double *z = buf, *r = buf + N, *rp = buf + 2 * N, *rn = buf + 3 * N, *zn = buf + 4 * N;
    const double coef[3] = {1.0, 0.5, 0.25}, bad[3] = {1.0, NAN, 0.25};
    const size_t wb = ps_moment_work_size(N, 1);
    const ps_operator *K = &g.K;
    CHECK(st, ps_lanczos_step(NULL, NULL, coef, z, r, rp, rn, zn, dots, work, wb) == PS_ENULL);
    CHECK(st, ps_lanczos_step(K, NULL, NULL, z, r, rp, rn, zn, dots, work, wb) == PS_ENULL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, NULL, r, rp, rn, zn, dots, work, wb) == PS_ENULL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, NULL, zn, dots, work, wb) == PS_ENULL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, zn, NULL, work, wb) == PS_ENULL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, zn, dots, NULL, wb) == PS_ENULL);
    CHECK(st, ps_lanczos_step(K, NULL, bad, z, r, rp, rn, zn, dots, work, wb) == PS_ENONFINITE);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, zn, dots, work, wb - 1)
                  == PS_ECAPACITY);
    /* overlaps of what is written with each other and with the inputs */
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, z, zn, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rp + 1, zn, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, rn, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, r, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, zn, rn + 2, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, zn, dots, zn + 3, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, rn + 1, coef, z, r, rp, rn, zn, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, (double *)(void *)(uintptr_t)K->diag,
                              zn, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_lanczos_step(K, NULL, coef, z, r, rp, rn, zn, dots,
                              (void *)(uintptr_t)K->rowptr, wb) == PS_EINVAL);
    CHECK(st, memcmp(buf, before, sizeof buf) == 0 && dots[0] == -1.0 && dots[1] == -1.0);
    /* a broken operator */
    ps_operator E = g.K;
    E.n = -1;
    CHECK(st, ps_lanczos_step(&E, NULL, coef, z, r, rp, rn, zn, dots, work, wb) == PS_EINVAL);
    E = g.K;
    E.diag = NULL;
    CHECK(st, ps_lanczos_step(&E, NULL, coef, z, r, rp, rn, zn, dots, work, wb) == PS_ENULL);
    /* no rows: no work needed, the sums are 0 */
    const int64_t rowptr0[1] = {0};
    const double none[1] = {0.0};
    ps_operator Z = {0, rowptr0, NULL, NULL, none, none};
    CHECK(st, ps_lanczos_step(&Z, NULL, coef, z, NULL, NULL, rn, zn, dots, NULL, 0) == PS_OK);
    CHECK(st, dots[0] == 0.0 && dots[1] == 0.0);
}

/* The same bits for one and two threads on a path graph past
 * PS_PARALLEL_ROWS (several blocks of PS_MOMENT_BLOCK rows). */
static void test_threads(check_state *st)
{
    const int before = ps_get_num_threads();
    const int64_t n = PS_PARALLEL_ROWS + 3 * PS_MOMENT_BLOCK + 17, ne = n - 1;
    int32_t *e = malloc(sizeof(int32_t) * (size_t)(2 * ne));
    int64_t *rowptr = malloc(sizeof(int64_t) * (size_t)(n + 1));
    int32_t *col = malloc(sizeof(int32_t) * (size_t)(2 * ne));
    double *rs = malloc(sizeof(double) * (size_t)n), *diag = malloc(sizeof(double) * (size_t)n);
    double *mass = malloc(sizeof(double) * (size_t)n), *v = malloc(sizeof(double) * (size_t)(7 * n));
    const size_t wb = ps_moment_work_size(n, 1);
    void *work = malloc(wb), *bw = malloc(ps_laplacian_work_size(n));
    const int ok = e && rowptr && col && rs && diag && mass && v && work && bw;
    CHECK(st, ok);
    if (ok) {
        for (int64_t k = 0; k < ne; k++) {
            e[2 * k] = (int32_t)k;
            e[2 * k + 1] = (int32_t)(k + 1);
        }
        ps_build_output out = {rowptr, col, NULL, 2 * ne, rs, diag, mass, NULL, 0, 0, 0};
        CHECK(st, ps_laplacian_from_edges(n, ne, e, NULL, bw, ps_laplacian_work_size(n), &out)
                      == PS_OK);
        ps_operator K = {n, rowptr, col, NULL, rs, diag};
        double *z = v, *r = v + n, *rp = v + 2 * n, *rn1 = v + 3 * n, *zn1 = v + 4 * n;
        double *rn2 = v + 5 * n, *zn2 = v + 6 * n, dots1[2], dots2[2];
        for (int64_t i = 0; i < n; i++) {
            z[i] = sin(0.37 * (double)i);
            r[i] = cos(0.11 * (double)i) + 0.01 * (double)(i % 17);
            rp[i] = 0.3 - 0.02 * (double)(i % 29);
        }
        const double coef[3] = {0.9, -1.3, -0.4};
        CHECK(st, ps_set_num_threads(1) == PS_OK);
        CHECK(st, ps_lanczos_step(&K, mass, coef, z, r, rp, rn1, zn1, dots1, work, wb) == PS_OK);
        CHECK(st, ps_set_num_threads(2) == PS_OK);
        CHECK(st, ps_lanczos_step(&K, mass, coef, z, r, rp, rn2, zn2, dots2, work, wb) == PS_OK);
        CHECK(st, memcmp(rn1, rn2, sizeof(double) * (size_t)n) == 0);
        CHECK(st, memcmp(zn1, zn2, sizeof(double) * (size_t)n) == 0);
        CHECK(st, memcmp(dots1, dots2, sizeof dots1) == 0);
        CHECK(st, dots1[0] > 0.0);
    }
    free(e); free(rowptr); free(col); free(rs); free(diag); free(mass); free(v);
    free(work); free(bw);
    CHECK(st, ps_set_num_threads(before) == PS_OK);
}

/* ps_weighted_gram past PS_PARALLEL_ROWS: the block sums in their order
 * (a plain loop per block, then the blocks in order) bit for bit, on one
 * and on two threads; no weights = weights of 1; errors, nothing written. */
static void test_gram(check_state *st)
{
    const int before = ps_get_num_threads();
    const int64_t n = PS_PARALLEL_ROWS + 2 * PS_MOMENT_BLOCK + 5, k = 6, stride = n + 3;
    double *rows = malloc(sizeof(double) * (size_t)(k * stride));
    double *w = malloc(sizeof(double) * (size_t)n);
    const size_t ws = ps_weighted_gram_work_size(n, k);
    void *work = malloc(ws);
    double g1[36], g2[36], g3[36], ref[36], ones[36];
    const int ok = rows && w && work;
    const int64_t blocks = (n + PS_MOMENT_BLOCK - 1) / PS_MOMENT_BLOCK;
    CHECK(st, ok && ws == sizeof(double) * (size_t)(blocks * 21));
    if (ok) {
        for (int64_t j = 0; j < k * stride; j++)
            rows[j] = sin(0.013 * (double)j) + 0.001 * (double)(j % 7);
        for (int64_t i = 0; i < n; i++)
            w[i] = 1.0 + 0.5 * cos(0.7 * (double)i);
        for (int64_t p = 0; p < k; p++)
            for (int64_t q = p; q < k; q++) {
                double total = 0.0, total1 = 0.0;
                for (int64_t b0 = 0; b0 < n; b0 += PS_MOMENT_BLOCK) {
                    double part = 0.0, part1 = 0.0;
                    for (int64_t i = b0; i < n && i < b0 + PS_MOMENT_BLOCK; i++) {
                        part += (w[i] * rows[p * stride + i]) * rows[q * stride + i];
                        part1 += (1.0 * rows[p * stride + i]) * rows[q * stride + i];
                    }
                    total += part;
                    total1 += part1;
                }
                ref[p * k + q] = ref[q * k + p] = total;
                ones[p * k + q] = ones[q * k + p] = total1;
            }
        CHECK(st, ps_set_num_threads(1) == PS_OK);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, g1, work, ws) == PS_OK);
        CHECK(st, ps_set_num_threads(2) == PS_OK);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, g2, work, ws) == PS_OK);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, NULL, g3, work, ws) == PS_OK);
        CHECK(st, memcmp(g1, ref, sizeof g1) == 0 && memcmp(g2, ref, sizeof g2) == 0);
        CHECK(st, memcmp(g3, ones, sizeof g3) == 0);
        /* errors: nothing written */
        double keep[36];
        memcpy(keep, g1, sizeof keep);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, g1, work, ws - 1) == PS_ECAPACITY);
        CHECK(st, ps_weighted_gram(n, k, rows, n - 1, w, g1, work, ws) == PS_EINVAL);
        CHECK(st, ps_weighted_gram(-1, k, rows, stride, w, g1, work, ws) == PS_EINVAL);
        CHECK(st, ps_weighted_gram(n, 0, rows, stride, w, g1, work, ws) == PS_EINVAL);
        CHECK(st, ps_weighted_gram(n, k, NULL, stride, w, g1, work, ws) == PS_ENULL);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, NULL, work, ws) == PS_ENULL);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, g1, NULL, ws) == PS_ENULL);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, w + 10, work, ws) == PS_EINVAL);
        CHECK(st, ps_weighted_gram(n, k, rows, stride, w, g1, rows + 5, ws) == PS_EINVAL);
        CHECK(st, memcmp(keep, g1, sizeof keep) == 0);
    }
    /* no columns: zeros, no work needed */
    double z[4] = {1.0, 1.0, 1.0, 1.0};
    CHECK(st, ps_weighted_gram_work_size(0, 2) == 0);
    CHECK(st, ps_weighted_gram(0, 2, NULL, 0, NULL, z, NULL, 0) == PS_OK);
    CHECK(st, z[0] == 0.0 && z[1] == 0.0 && z[2] == 0.0 && z[3] == 0.0);
    free(rows); free(w); free(work);
    CHECK(st, ps_set_num_threads(before) == PS_OK);
}

/* ps_chebyshev_normal_step: t0 the bits of ps_chebyshev_moment_step, comp
 * the components in their stated order, on uniform and weighted rows and
 * an empty one; its errors leave everything as it was. */
static void test_normal_step(check_state *st)
{
    for (int w = 0; w < 2; w++) {
        graph g;
        CHECK(st, build(&g, w ? PS_WEIGHTS_INVERSE_LENGTH : PS_WEIGHTS_UNIFORM) == PS_OK);
        double t1[3 * N], t0[3 * N], ref[3 * N], dirs[3 * N], comp[N], dots[6], work[6];
        for (int k = 0; k < 3 * N; k++) {
            t1[k] = sin(1.0 + k);
            t0[k] = ref[k] = cos(2.0 * k);
            dirs[k] = 0.3 + 0.1 * k;
        }
        const double a = 0.8;
        CHECK(st, ps_chebyshev_moment_step(&g.K, 3, a, t1, ref, NULL, dots, work, sizeof work)
                      == PS_OK);
        CHECK(st, ps_chebyshev_normal_step(&g.K, a, t1, t0, dirs, comp) == PS_OK);
        CHECK(st, memcmp(t0, ref, sizeof t0) == 0);
        for (int i = 0; i < N; i++) {
            const double p0 = ref[3 * i] * dirs[3 * i], p1 = ref[3 * i + 1] * dirs[3 * i + 1];
            const double p2 = ref[3 * i + 2] * dirs[3 * i + 2], s02 = p0 + p2;
            CHECK(st, comp[i] == s02 + p1);
        }
        /* errors: nothing written */
        double before[3 * N], cb[N];
        memcpy(before, t0, sizeof t0);
        memcpy(cb, comp, sizeof comp);
        const ps_operator *K = &g.K;
        CHECK(st, ps_chebyshev_normal_step(NULL, a, t1, t0, dirs, comp) == PS_ENULL);
        CHECK(st, ps_chebyshev_normal_step(K, a, NULL, t0, dirs, comp) == PS_ENULL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, NULL, dirs, comp) == PS_ENULL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, NULL, comp) == PS_ENULL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, dirs, NULL) == PS_ENULL);
        CHECK(st, ps_chebyshev_normal_step(K, NAN, t1, t0, dirs, comp) == PS_ENONFINITE);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t1, dirs, comp) == PS_EINVAL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, t0, comp) == PS_EINVAL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, dirs, t0 + 5) == PS_EINVAL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, dirs, t1 + 2) == PS_EINVAL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, dirs, dirs) == PS_EINVAL);
        CHECK(st, ps_chebyshev_normal_step(K, a, t1, t0, dirs,
                                           (double *)(void *)(uintptr_t)K->diag) == PS_EINVAL);
        CHECK(st, memcmp(before, t0, sizeof t0) == 0 && memcmp(cb, comp, sizeof comp) == 0);
    }
}

int main(void)
{
    check_state st = {0, 0};
    test_dense(&st);
    test_recurrence(&st);
    test_errors(&st);
    test_threads(&st);
    test_gram(&st);
    test_normal_step(&st);
    return check_summary(&st, "C Lanczos tests");
}
