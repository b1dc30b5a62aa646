/* test_normals.c -- ps_vertex_normals against analytic normals (a tilted
 * plane, rings on a sphere, a rotated box of points whose covariance is
 * known exactly, also with its two larger axes equal), the neighbour rule
 * (rows with 0 or 1 neighbours, zero weights, uniform rows of weight 0,
 * the diagonal entry), the sign rule (also for magnitudes equal only
 * after rounding), power-of-two scale invariance, the argument errors with
 * nothing written, and the same bits for one and two threads on an
 * operator past PS_PARALLEL_ROWS. */
#include "pysmooth.h"
#include "check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A small deterministic generator: uniform in [0, 1). */
static double uniform(unsigned *seed)
{
    *seed = *seed * 1103515245u + 12345u;
    return (double)((*seed >> 8) & 0xffffffu) / 16777216.0;
}

#define PI 3.14159265358979323846

/* A CSR operator built entry by entry (weights val; diag unused). */
typedef struct csr {
    int64_t n, nnz, cap;
    int64_t *rowptr;
    int32_t *col;
    double *val, *rowscale, *diag;
} csr;

static void csr_init(csr *g, int64_t n, int64_t cap)
{
    g->n = n;
    g->nnz = 0;
    g->cap = cap;
    g->rowptr = calloc((size_t)n + 1, sizeof(int64_t));
    g->col = malloc((size_t)cap * sizeof(int32_t));
    g->val = malloc((size_t)cap * sizeof(double));
    g->rowscale = calloc((size_t)n, sizeof(double));
    g->diag = calloc((size_t)n, sizeof(double));
}

static void csr_free(csr *g)
{
    free(g->rowptr);
    free(g->col);
    free(g->val);
    free(g->rowscale);
    free(g->diag);
}

/* Rows must be added in order: entry (i, j) with weight w. */
static void csr_add(csr *g, int64_t i, int64_t j, double w)
{
    g->col[g->nnz] = (int32_t)j;
    g->val[g->nnz++] = w;
    for (int64_t r = i + 1; r <= g->n; r++)
        g->rowptr[r] = g->nnz;
}

static ps_operator csr_op(const csr *g)
{
    ps_operator K = {g->n, g->rowptr, g->col, g->val, g->rowscale, g->diag};
    return K;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* u is a unit vector whose largest-magnitude component is positive. */
static int signed_unit(const double *u)
{
    int big = 0;
    for (int j = 1; j < 3; j++)
        if (fabs(u[j]) > fabs(u[big]))
            big = j;
    return fabs(dot3(u, u) - 1.0) < 1e-14 && u[big] > 0.0;
}

/* A random rotation (Gram-Schmidt of a random matrix), columns R[.][k]. */
static void rotation(unsigned *seed, double R[3][3])
{
    double v[3][3];
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 3; j++)
            v[k][j] = uniform(seed) - 0.5;
    for (int k = 0; k < 3; k++) {
        for (int m = 0; m < k; m++) {
            const double d = dot3(v[k], v[m]);
            for (int j = 0; j < 3; j++)
                v[k][j] -= d * v[m][j];
        }
        const double s = sqrt(dot3(v[k], v[k]));
        for (int j = 0; j < 3; j++)
            R[j][k] = v[k][j] /= s;
    }
}

/* A 20 x 20 grid on the plane z = 0.3 x - 0.2 y + 1, 8-neighbourhoods:
 * every normal is the plane's, (-0.3, 0.2, 1) normalised. */
static void test_plane(check_state *st)
{
    enum { W = 20, N = W * W };
    csr g;
    csr_init(&g, N, 8 * N);
    double pts[3 * N], nrm[3 * N];
    for (int64_t i = 0; i < N; i++) {
        const double x = (double)(i % W) * 0.1, y = (double)(i / W) * 0.13;
        pts[3 * i] = x;
        pts[3 * i + 1] = y;
        pts[3 * i + 2] = 0.3 * x - 0.2 * y + 1.0;
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                const int64_t cx = i % W + dx, cy = i / W + dy;
                if ((dx || dy) && cx >= 0 && cx < W && cy >= 0 && cy < W)
                    csr_add(&g, i, cy * W + cx, 0.125);
            }
    }
    const ps_operator K = csr_op(&g);
    CHECK(st, ps_vertex_normals(&K, pts, nrm) == PS_OK);
    const double s = sqrt(0.09 + 0.04 + 1.0), ref[3] = {-0.3 / s, 0.2 / s, 1.0 / s};
    double err = 0.0;
    for (int64_t i = 0; i < N; i++)
        for (int j = 0; j < 3; j++)
            err = fmax(err, fabs(nrm[3 * i + j] - ref[j]));
    CHECK(st, err < 1e-12);
    csr_free(&g);
}

/* Rings of 6 points at equal angles around random centres on the unit
 * sphere: the covariance of a centre's row is symmetric about its radius,
 * so the normal is the radius (up to sign).  Ring rows are empty. */
static void test_sphere(check_state *st)
{
    enum { C = 50, N = 7 * C };
    csr g;
    csr_init(&g, N, 6 * C);
    double pts[3 * N], nrm[3 * N];
    unsigned seed = 3;
    for (int64_t c = 0; c < C; c++) {
        double R[3][3];
        rotation(&seed, R);
        const double polar = 0.05 + 0.01 * (double)(c % 7);
        for (int j = 0; j < 3; j++)
            pts[3 * (7 * c) + j] = R[j][2];
        for (int k = 0; k < 6; k++) {
            const double phi = k * (PI / 3.0);
            const double e[3] = {sin(polar) * cos(phi), sin(polar) * sin(phi), cos(polar)};
            for (int j = 0; j < 3; j++)
                pts[3 * (7 * c + 1 + k) + j] = R[j][0] * e[0] + R[j][1] * e[1] + R[j][2] * e[2];
            csr_add(&g, 7 * c, 7 * c + 1 + k, 1.0 / 6.0);
        }
    }
    const ps_operator K = csr_op(&g);
    CHECK(st, ps_vertex_normals(&K, pts, nrm) == PS_OK);
    double err = 0.0;
    int empty_ok = 1, sign_ok = 1;
    for (int64_t i = 0; i < N; i++) {
        if (i % 7 == 0) {
            err = fmax(err, 1.0 - fabs(dot3(nrm + 3 * i, pts + 3 * i)));
            err = fmax(err, fabs(fabs(dot3(nrm + 3 * i, pts + 3 * i)) - 1.0));
            sign_ok &= signed_unit(nrm + 3 * i);
        } else {
            empty_ok &= nrm[3 * i] == 0.0 && nrm[3 * i + 1] == 0.0 && nrm[3 * i + 2] == 1.0;
        }
    }
    CHECK(st, err < 1e-12);
    CHECK(st, empty_ok);
    CHECK(st, sign_ok);
    csr_free(&g);
}

/* The 8 points sum_k s_k a_k R e_k (s_k = +-1) have mean 0 and covariance
 * 8 R diag(a_k^2) R^T exactly: the least axis is R e_2.  One row holds
 * them all (row 0's point and its 7 neighbours); the a are a box, then a
 * box whose two larger axes are equal or differ by 1e-9 relatively (the
 * case a closed-form eigenvector loses digits in), then a box of
 * coordinates 1e300 (covariance entries that would overflow unscaled),
 * then two whose least variance a_2^2 is apart from the middle one by just
 * above and just below 1/64 of the trace (the fast path and the Jacobi
 * rotations, normals.c). */
static void test_box(check_state *st)
{
    static const double axes[6][3] = {{3.0, 2.0, 0.1},        {1.0, 1.0, 0.01},
                                      {1.0, 1.0 + 1e-9, 0.2}, {3e300, 2e300, 1e299},
                                      {1.0, 0.7071, 0.68},    {1.0, 0.7071, 0.691}};
    unsigned seed = 11;
    for (int t = 0; t < 6; t++)
        for (int rep = 0; rep < 20; rep++) {
            double R[3][3], pts[24], nrm[24];
            rotation(&seed, R);
            csr g;
            csr_init(&g, 8, 7);
            for (int p = 0; p < 8; p++) {
                for (int j = 0; j < 3; j++) {
                    pts[3 * p + j] = 0.0;
                    for (int k = 0; k < 3; k++)
                        pts[3 * p + j] += ((p >> k) & 1 ? 1.0 : -1.0) * axes[t][k] * R[j][k];
                }
                if (p > 0)
                    csr_add(&g, 0, p, 1.0);
            }
            const ps_operator K = csr_op(&g);
            CHECK(st, ps_vertex_normals(&K, pts, nrm) == PS_OK);
            const double ref[3] = {R[0][2], R[1][2], R[2][2]};
            CHECK(st, 1.0 - fabs(dot3(nrm, ref)) < 1e-13);
            CHECK(st, fabs(nrm[0] - (dot3(nrm, ref) > 0 ? ref[0] : -ref[0])) < 1e-12);
            CHECK(st, signed_unit(nrm));
            csr_free(&g);
        }
}

/* Which entries count: 0 and 1 neighbours give (0, 0, 1); zero weights
 * and an entry equal to the row are skipped (the same bits as without
 * them); a uniform row of weight 0 is empty; coincident points give
 * (1, 0, 0); scaling every point by 2^-600 or 2^600 keeps the bits. */
static void test_neighbours(check_state *st)
{
    enum { N = 8 };
    const double pts[3 * N] = {0, 0, 0, 1, 0, 0.1, 0, 1, -0.1, -1, -1, 0.05,
                               50, 60, 70, 2, 2, 2, 2, 2, 2, 2, 2, 2};
    double a[3 * N], b[3 * N];
    csr g, h;
    csr_init(&g, N, 16);
    csr_init(&h, N, 16);
    /* g: row 0 has 1, 2, 3, an entry to itself and a zero-weight one to the
     * outlier 4; row 1 one neighbour; row 2 one neighbour and a zero
     * weight; row 5 the coincident 6, 7; rows 3, 4, 6, 7 empty */
    csr_add(&g, 0, 1, 0.5);
    csr_add(&g, 0, 4, 0.0);
    csr_add(&g, 0, 0, 0.5);
    csr_add(&g, 0, 2, 0.25);
    csr_add(&g, 0, 3, 0.25);
    csr_add(&g, 1, 0, 1.0);
    csr_add(&g, 2, 3, 1.0);
    csr_add(&g, 2, 4, 0.0);
    csr_add(&g, 5, 6, 0.5);
    csr_add(&g, 5, 7, 0.5);
    /* h: row 0 with its three neighbours only, in the same order */
    csr_add(&h, 0, 1, 0.5);
    csr_add(&h, 0, 2, 0.25);
    csr_add(&h, 0, 3, 0.25);
    ps_operator G = csr_op(&g), H = csr_op(&h);
    CHECK(st, ps_vertex_normals(&G, pts, a) == PS_OK);
    CHECK(st, ps_vertex_normals(&H, pts, b) == PS_OK);
    CHECK(st, memcmp(a, b, 3 * sizeof(double)) == 0);
    CHECK(st, signed_unit(a));
    for (int i = 1; i < N; i++)
        if (i != 5)
            CHECK(st, a[3 * i] == 0.0 && a[3 * i + 1] == 0.0 && a[3 * i + 2] == 1.0);
    CHECK(st, a[15] == 1.0 && a[16] == 0.0 && a[17] == 0.0);
    /* the outlier with a weight: another normal */
    g.val[1] = 0.1;
    CHECK(st, ps_vertex_normals(&G, pts, b) == PS_OK);
    CHECK(st, fabs(dot3(a, b)) < 0.999);
    g.val[1] = 0.0;
    /* uniform weights: rowscale 0 makes row 0 empty */
    G.val = NULL;
    for (int i = 0; i < N; i++)
        g.rowscale[i] = 1.0;
    g.rowscale[0] = 0.0;
    CHECK(st, ps_vertex_normals(&G, pts, b) == PS_OK);
    CHECK(st, b[0] == 0.0 && b[1] == 0.0 && b[2] == 1.0);
    g.rowscale[0] = 0.5; /* then the outlier counts */
    CHECK(st, ps_vertex_normals(&G, pts, b) == PS_OK);
    CHECK(st, fabs(dot3(a, b)) < 0.999);
    /* power-of-two scale invariance */
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        double q[3 * N], c[3 * N];
        for (int j = 0; j < 3 * N; j++)
            q[j] = ldexp(pts[j], sgn * 600);
        CHECK(st, ps_vertex_normals(&H, q, c) == PS_OK);
        CHECK(st, memcmp(a, c, 3 * sizeof(double)) == 0);
    }
    csr_free(&g);
    csr_free(&h);
}

/* The sign rule where two components are equal only after rounding:
 * three points (integers, exact) whose axis has |x| and |y| a few ulps
 * apart before its division by the norm and equal after it.  The
 * component that decides the sign is the output's (found by the fuzzer;
 * before, -0.6966 0.6966 -0.1718 came out). */
static void test_sign_tie(check_state *st)
{
    const double pts[9] = {-287872, -704,    876544,  -287872, -287872,
                           -287872, 411200,  411200,  -287872};
    double u[9];
    csr g;
    csr_init(&g, 3, 2);
    csr_add(&g, 0, 1, 1.0);
    csr_add(&g, 0, 2, 1.0);
    const ps_operator K = csr_op(&g);
    CHECK(st, ps_vertex_normals(&K, pts, u) == PS_OK);
    CHECK(st, fabs(u[0]) == fabs(u[1]) && u[0] > 0.0 && u[1] < 0.0);
    CHECK(st, signed_unit(u));
    csr_free(&g);
}

/* Errors, with the output untouched. */
static void test_errors(check_state *st)
{
    enum { N = 4 };
    double pts[3 * N] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0.5};
    double out[3 * N + 3];
    csr g;
    csr_init(&g, N, 3);
    csr_add(&g, 0, 1, 1.0);
    csr_add(&g, 0, 2, 1.0);
    csr_add(&g, 0, 3, 1.0);
    ps_operator K = csr_op(&g);
    for (int j = 0; j < 3 * N + 3; j++)
        out[j] = 7.0;
    CHECK(st, ps_vertex_normals(NULL, pts, out) == PS_ENULL);
    CHECK(st, ps_vertex_normals(&K, NULL, out) == PS_ENULL);
    CHECK(st, ps_vertex_normals(&K, pts, NULL) == PS_ENULL);
    ps_operator bad = K;
    bad.rowptr = NULL;
    CHECK(st, ps_vertex_normals(&bad, pts, out) == PS_ENULL);
    bad = K;
    bad.col = NULL;
    CHECK(st, ps_vertex_normals(&bad, pts, out) == PS_ENULL);
    bad = K;
    bad.diag = NULL;
    CHECK(st, ps_vertex_normals(&bad, pts, out) == PS_ENULL);
    bad = K;
    bad.n = -1;
    CHECK(st, ps_vertex_normals(&bad, pts, out) == PS_EINVAL);
    bad.n = (int64_t)INT32_MAX + 1;
    CHECK(st, ps_vertex_normals(&bad, pts, out) == PS_EINVAL);
    /* overlaps: the output on the points (shifted or not), on the weights */
    CHECK(st, ps_vertex_normals(&K, pts, pts) == PS_EINVAL);
    CHECK(st, ps_vertex_normals(&K, pts, pts + 3) == PS_EINVAL);
    CHECK(st, ps_vertex_normals(&K, out + 3, out) == PS_EINVAL);
    CHECK(st, ps_vertex_normals(&K, pts, g.val) == PS_EINVAL);
    CHECK(st, ps_vertex_normals(&K, pts, g.diag) == PS_EINVAL);
    int untouched = 1;
    for (int j = 0; j < 3 * N + 3; j++)
        untouched &= out[j] == 7.0;
    CHECK(st, untouched);
    /* a non-finite point, even one no row reads */
    for (int t = 0; t < 2; t++) {
        double q[3 * N];
        memcpy(q, pts, sizeof q);
        q[t ? 11 : 4] = t ? INFINITY : NAN;
        g.rowptr[1] = g.rowptr[2] = g.rowptr[3] = g.rowptr[4] = t ? 2 : 3;
        CHECK(st, ps_vertex_normals(&K, q, out) == PS_ENONFINITE);
    }
    untouched = 1;
    for (int j = 0; j < 3 * N + 3; j++)
        untouched &= out[j] == 7.0;
    CHECK(st, untouched);
    /* n = 0: nothing to do */
    bad = K;
    bad.n = 0;
    CHECK(st, ps_vertex_normals(&bad, pts, out) == PS_OK);
    csr_free(&g);
}

/* A noisy 320 x 320 grid surface (past PS_PARALLEL_ROWS): the same bits
 * on one and two threads, every row a signed unit vector, near the
 * surface's normal. */
static void test_threads(check_state *st)
{
    enum { W = 320, N = W * W };
    csr g;
    csr_init(&g, N, 4 * (int64_t)N);
    double *pts = malloc(3 * sizeof(double) * N), *a = malloc(3 * sizeof(double) * N),
           *b = malloc(3 * sizeof(double) * N);
    unsigned seed = 5;
    for (int64_t i = 0; i < N; i++) {
        const double x = (double)(i % W) / W, y = (double)(i / W) / W;
        pts[3 * i] = x;
        pts[3 * i + 1] = y;
        pts[3 * i + 2] = 0.2 * sin(3 * x) * cos(2 * y) + 1e-4 * (uniform(&seed));
        const int64_t nb[4] = {i - 1, i + 1, i - W, i + W};
        const int ok[4] = {i % W > 0, i % W < W - 1, i >= W, i < N - W};
        for (int k = 0; k < 4; k++)
            if (ok[k])
                csr_add(&g, i, nb[k], 0.25);
    }
    const ps_operator K = csr_op(&g);
    CHECK(st, ps_set_num_threads(1) == PS_OK);
    CHECK(st, ps_vertex_normals(&K, pts, a) == PS_OK);
    CHECK(st, ps_set_num_threads(2) == PS_OK);
    CHECK(st, ps_vertex_normals(&K, pts, b) == PS_OK);
    CHECK(st, memcmp(a, b, 3 * sizeof(double) * N) == 0);
    int ok = 1;
    double worst = 1.0;
    for (int64_t i = 0; i < N; i++) {
        ok &= signed_unit(a + 3 * i);
        const double x = pts[3 * i], y = pts[3 * i + 1];
        double ref[3] = {-0.6 * cos(3 * x) * cos(2 * y), 0.4 * sin(3 * x) * sin(2 * y), 1.0};
        const double s = sqrt(dot3(ref, ref));
        worst = fmin(worst, fabs(dot3(a + 3 * i, ref)) / s);
    }
    CHECK(st, ok);
    CHECK(st, worst > 0.99);
    free(pts);
    free(a);
    free(b);
    csr_free(&g);
}

int main(void)
{
    check_state st = {0, 0};
    test_plane(&st);
    test_sphere(&st);
    test_box(&st);
    test_neighbours(&st);
    test_sign_tie(&st);
    test_errors(&st);
    test_threads(&st);
    return check_summary(&st, "C normals tests");
}
