/* test_core.c -- unit tests of the operator builders and filter kernels
 * against small hand-computed cases and naive reference loops. */
#include "pysmooth.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>

typedef struct built {
    int64_t n, rowptr[16];
    int32_t col[64];
    double val[64], rowscale[16], diag[16], mass[16];
    unsigned char bflag[16];
    int uniform;
    ps_operator K;
} built;

static char work_buf[4096];

/* ps_operator_check with scratch for up to 1024 rows. */
static int op_check(const ps_operator *K)
{
    static int32_t marks[1024];
    return ps_operator_check(K, marks, sizeof marks);
}

static ps_build_options rules(int weights, int boundary, const double *v,
                              const unsigned char *fixed)
{
    ps_build_options opt = {0};
    opt.weights = weights;
    opt.boundary = boundary;
    opt.vertices = v;
    opt.fixed = fixed;
    return opt;
}

static int build_faces(built *b, int64_t n, int64_t nf, const int64_t *fs,
                       const int32_t *fv, const double *v, int weights,
                       int boundary, const unsigned char *fixed)
{
    ps_faces faces = {nf, fs, fv, 0};
    b->n = n;
    ps_build_options opt = rules(weights, boundary, v, fixed);
    ps_build_output out = {b->rowptr, b->col, b->val, 64, b->rowscale, b->diag,
                           b->mass, b->bflag, 0, 0, 0};
    int err = ps_laplacian_from_faces(n, &faces, &opt, work_buf, sizeof work_buf, &out);
    b->uniform = out.uniform;
    ps_operator K = {n, b->rowptr, b->col, b->val, b->rowscale, b->diag};
    b->K = K;
    return err;
}

/* Dense K from an operator, for reference computations. */
static void dense(const ps_operator *K, double *A)
{
    memset(A, 0, (size_t)(K->n * K->n) * sizeof(double));
    for (int64_t i = 0; i < K->n; i++) {
        A[i * K->n + i] = K->diag[i];
        for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++)
            A[i * K->n + K->col[k]] -= K->val ? K->val[k] : K->rowscale[i];
    }
}

/* One Chebyshev degree with the dense K (n x n, signals n x d):
 * out = 2 (I - a K) t1 - t0. */
static void dense_chebyshev_step(const double *A, int n, int d, double a, const double *t1,
                                 const double *t0, double *out)
{
    for (int i = 0; i < n; i++)
        for (int c = 0; c < d; c++) {
            double kx = 0;
            for (int j = 0; j < n; j++)
                kx += A[i * n + j] * t1[j * d + c];
            out[i * d + c] = 2.0 * (t1[i * d + c] - a * kx) - t0[i * d + c];
        }
}

/* tetrahedron: every vertex has three neighbours, no boundary */
static const int64_t tet_fs[] = {0, 3, 6, 9, 12};
static const int32_t tet_fv[] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0};
static const double tet_v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

/* two triangles sharing edge 1-2: a square with an open boundary */
static const int64_t sq_fs[] = {0, 3, 6};
static const int32_t sq_fv[] = {0, 1, 2, 2, 1, 3};
static const double sq_v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};

static void test_uniform(check_state *st)
{
    built b;
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    CHECK(st, b.rowptr[4] == 12);
    CHECK(st, b.uniform == 1);
    CHECK(st, op_check(&b.K) == PS_OK);
    for (int i = 0; i < 4; i++) {
        CHECK(st, b.diag[i] == 1.0);
        CHECK(st, b.mass[i] == 3.0);
        CHECK(st, b.bflag[i] == 0);
        CHECK_CLOSE(st, b.rowscale[i], 1.0 / 3.0, 1e-16);
    }
    /* rows are sorted and hold the other three vertices */
    CHECK(st, b.col[0] == 1 && b.col[1] == 2 && b.col[2] == 3);
}

static void test_meshlab_rule(check_state *st)
{
    built b;
    CHECK(st, build_faces(&b, 4, 2, sq_fs, sq_fv, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_MESHLAB, NULL) == PS_OK);
    /* every vertex is on the boundary: the shared edge 1-2 is dropped and
     * vertex 1 averages itself with 0 and 3: diag 2/3, weights 1/3 */
    for (int i = 0; i < 4; i++) {
        CHECK(st, b.bflag[i] == 1);
        CHECK(st, b.rowptr[i + 1] - b.rowptr[i] == 2);
        CHECK_CLOSE(st, b.diag[i], 2.0 / 3.0, 1e-16);
    }
    CHECK(st, b.col[b.rowptr[1]] == 0 && b.col[b.rowptr[1] + 1] == 3);

    /* without val: the same rows, weights in rowscale only */
    {
        ps_faces faces = {2, sq_fs, sq_fv, 0};
        int64_t rp[5];
        int32_t col[32];
        double rs[4], dg[4];
        ps_build_options ml = rules(PS_WEIGHTS_UNIFORM, PS_BOUNDARY_MESHLAB, NULL, NULL);
        ps_build_output out = {rp, col, NULL, 12, rs, dg, NULL, NULL, 0, 0, 0};
        CHECK(st, ps_laplacian_from_faces(4, &faces, &ml, work_buf, sizeof work_buf, &out)
                      == PS_OK);
        CHECK(st, out.uniform == 1 && rp[4] == b.rowptr[4] && dg[1] == b.diag[1]);
        CHECK_CLOSE(st, rs[1], 1.0 / 3.0, 1e-16);
        /* the tetrahedron with face 0-1-2 twice: edges in three faces make
         * row 0 non-uniform under the MESHLAB rule, so val is needed */
        int64_t dup_fs[] = {0, 3, 6, 9, 12, 15};
        int32_t dup_fv[] = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0, 0, 1, 2};
        out.capacity = 30;
        CHECK(st, ps_laplacian_from_faces(4, &(ps_faces){5, dup_fs, dup_fv, 0}, &ml, work_buf,
                                          sizeof work_buf, &out) == PS_ECAPACITY);
    }

    /* tetrahedron: closed, so MESHLAB equals the plain graph rule */
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_MESHLAB, NULL) == PS_OK);
    CHECK(st, b.rowptr[4] == 12 && b.uniform == 1);
}

static void test_fixed(check_state *st)
{
    built b;
    unsigned char fixed[4] = {0, 1, 0, 0};
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_GRAPH, fixed) == PS_OK);
    CHECK(st, b.rowptr[2] - b.rowptr[1] == 0);
    CHECK(st, b.diag[1] == 0.0);
    CHECK(st, b.diag[0] == 1.0);
    /* boundary "fixed" on the open square empties every row */
    CHECK(st, build_faces(&b, 4, 2, sq_fs, sq_fv, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_FIXED, NULL) == PS_OK);
    CHECK(st, b.rowptr[4] == 0);
}

static void test_cotangent(check_state *st)
{
    built b;
    CHECK(st, build_faces(&b, 4, 2, sq_fs, sq_fv, sq_v, PS_WEIGHTS_COTANGENT,
                          PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    /* right isosceles triangles: the diagonal 1-2 faces two right angles
     * (cot 0), the sides face 45 degree angles (cot 1, half of it each) */
    for (int64_t k = b.rowptr[1]; k < b.rowptr[2]; k++) {
        if (b.col[k] == 2)
            CHECK_CLOSE(st, b.val[k], 0.0, 1e-15);
        else
            CHECK_CLOSE(st, b.val[k], 0.5, 1e-15);
    }
    CHECK_CLOSE(st, b.mass[1], 1.0, 1e-15);
    int64_t quad_fs[] = {0, 4};
    int32_t quad_fv[] = {0, 1, 3, 2};
    CHECK(st, build_faces(&b, 4, 1, quad_fs, quad_fv, sq_v,
                          PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH,
                          NULL) == PS_ENOTTRI);
    CHECK(st, build_faces(&b, 4, 1, quad_fs, quad_fv, NULL,
                          PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH,
                          NULL) == PS_OK);
    CHECK(st, b.rowptr[4] == 8);
}

static void test_errors(check_state *st)
{
    built b;
    int32_t bad[] = {0, 1, 7};
    int64_t fs[] = {0, 3};
    CHECK(st, build_faces(&b, 4, 1, fs, bad, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_GRAPH, NULL) == PS_EINDEX);
    bad[2] = -1;
    CHECK(st, build_faces(&b, 4, 1, fs, bad, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_GRAPH, NULL) == PS_EINDEX);
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, NULL, 9,
                          PS_BOUNDARY_GRAPH, NULL) == PS_EINVAL);
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, NULL,
                          PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH,
                          NULL) == PS_ENULL);
    double nanv[12];
    memcpy(nanv, tet_v, sizeof nanv);
    nanv[4] = NAN;
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, nanv,
                          PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH,
                          NULL) == PS_ENONFINITE);
    double same[12] = {0};
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, same,
                          PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH,
                          NULL) == PS_EDEGENERATE);
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, tet_v,
                          PS_WEIGHTS_COTANGENT, PS_BOUNDARY_MESHLAB,
                          NULL) == PS_EINVAL);
    ps_faces faces = {4, tet_fs, tet_fv, 0};
    int64_t rp[5];
    int32_t col[4];
    double val[4], rs[4], dg[4];
    ps_build_output out = {rp, col, val, 4, rs, dg, NULL, NULL, 0, 0, 0};
    CHECK(st, ps_laplacian_from_faces(4, &faces, NULL, work_buf, sizeof work_buf, &out)
                  == PS_ECAPACITY);
    out.capacity = 64; /* a lie, but the scratch is checked first */
    CHECK(st, ps_laplacian_from_faces(4, &faces, NULL, work_buf, 8, &out) == PS_ECAPACITY);
    CHECK(st, strcmp(ps_strerror(PS_EINDEX), ps_strerror(PS_OK)) != 0);
    CHECK(st, ps_strerror(12345) != NULL);
    CHECK(st, ps_version() == PS_VERSION_MAJOR * 1000 + PS_VERSION_MINOR);
}

static void test_edges(check_state *st)
{
    /* open polyline 0-1-2-3 with a duplicate and a self edge */
    int32_t e[] = {0, 1, 1, 2, 2, 3, 2, 1, 3, 3};
    int64_t rp[5];
    int32_t col[10];
    double val[10], rs[4], dg[4], mass[4];
    unsigned char bf[4];
    ps_build_options fixed_ends = rules(PS_WEIGHTS_UNIFORM, PS_BOUNDARY_FIXED, NULL, NULL);
    ps_build_output out = {rp, col, val, 10, rs, dg, mass, bf, 0, 0, 0};
    CHECK(st, ps_laplacian_from_edges(4, 5, e, &fixed_ends, work_buf, sizeof work_buf, &out)
                  == PS_OK);
    CHECK(st, out.nnz == 4 && out.nempty == 2 && out.uniform == 1);
    CHECK(st, bf[0] == 1 && bf[3] == 1 && bf[1] == 0);
    CHECK(st, rp[1] - rp[0] == 0 && rp[2] - rp[1] == 2 && rp[4] == 4);
    CHECK(st, dg[0] == 0.0 && dg[1] == 1.0 && mass[1] == 2.0);
}

/* naive dense reference of the kernels on the tetrahedron with fixed row */
static void test_kernels(check_state *st)
{
    built b;
    unsigned char fixed[4] = {0, 0, 1, 0};
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, tet_v,
                          PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH,
                          fixed) == PS_OK);
    const int64_t n = 4, d = 2;
    double A[16], x[8], y[8], ref[8], tmp[8], work[16];
    dense(&b.K, A);
    for (int k = 0; k < 8; k++)
        x[k] = sin(1.0 + 3.0 * k);
    /* matvec */
    CHECK(st, ps_matvec(&b.K, d, x, y) == PS_OK);
    for (int i = 0; i < n; i++)
        for (int c = 0; c < d; c++) {
            double s = 0;
            for (int j = 0; j < n; j++)
                s += A[i * n + j] * x[j * d + c];
            CHECK_CLOSE(st, y[i * d + c], s, 1e-14);
        }
    CHECK(st, ps_matvec(&b.K, d, x, x) == PS_EINVAL);
    /* product form with 3 factors, in place and out of place */
    double s3[3] = {0.5, -0.53, 0.25};
    memcpy(ref, x, sizeof ref);
    for (int f = 0; f < 3; f++) {
        for (int i = 0; i < n; i++)
            for (int c = 0; c < d; c++) {
                double kx = 0;
                for (int j = 0; j < n; j++)
                    kx += A[i * n + j] * ref[j * d + c];
                tmp[i * d + c] = ref[i * d + c] - s3[f] * kx;
            }
        memcpy(ref, tmp, sizeof ref);
    }
    CHECK(st, ps_filter_product(&b.K, d, 3, s3, x, y, work, NULL, NULL, 0) == PS_OK);
    for (int k = 0; k < 8; k++)
        CHECK_CLOSE(st, y[k], ref[k], 1e-14);
    memcpy(y, x, sizeof y);
    CHECK(st, ps_filter_product(&b.K, d, 3, s3, y, y, work, NULL, NULL, 0) == PS_OK);
    for (int k = 0; k < 8; k++)
        CHECK_CLOSE(st, y[k], ref[k], 1e-14);
    memcpy(y, x, sizeof y);
    CHECK(st, ps_filter_product(&b.K, d, 2, s3, y, y, work, NULL, NULL, 0) == PS_OK);
    /* Chebyshev series, degree 4, against T_j built densely */
    double c[5] = {0.3, -0.2, 0.15, 0.1, -0.05}, alpha = 2.0 / 3.0;
    double T0[8], T1[8], T2[8];
    memcpy(T0, x, sizeof T0);
    for (int k = 0; k < 8; k++)
        ref[k] = c[0] * T0[k];
    for (int i = 0; i < n; i++)
        for (int cc = 0; cc < d; cc++) {
            double kx = 0;
            for (int j = 0; j < n; j++)
                kx += A[i * n + j] * T0[j * d + cc];
            T1[i * d + cc] = T0[i * d + cc] - alpha * kx;
        }
    for (int k = 0; k < 8; k++)
        ref[k] += c[1] * T1[k];
    for (int deg = 2; deg <= 4; deg++) {
        dense_chebyshev_step(A, n, d, alpha, T1, T0, T2);
        for (int k = 0; k < 8; k++)
            ref[k] += c[deg] * T2[k];
        memcpy(T0, T1, sizeof T0);
        memcpy(T1, T2, sizeof T1);
    }
    CHECK(st, ps_filter_chebyshev(&b.K, d, 4, c, alpha, x, y, work, NULL, NULL, 0) == PS_OK);
    for (int k = 0; k < 8; k++)
        CHECK_CLOSE(st, y[k], ref[k], 1e-14);
    float xf[8], yf[8], wf[16];
    for (int k = 0; k < 8; k++)
        xf[k] = (float)x[k];
    CHECK(st, ps_filter_chebyshev_f32(&b.K, d, 4, c, alpha, xf, yf, wf, NULL, NULL, 0) == PS_OK);
    for (int k = 0; k < 8; k++)
        CHECK_CLOSE(st, yf[k], ref[k], 1e-5);
    /* the fixed vertex gets f(0) x = (sum c) x: f(0) = 0.3 is not 1, so not x */
    CHECK_CLOSE(st, y[2 * d], 0.3 * x[2 * d] * (0.3 - 0.2 + 0.15 + 0.1 - 0.05) / 0.3, 1e-14);
    /* errors */
    CHECK(st, ps_filter_chebyshev(&b.K, d, -1, c, alpha, x, y, work, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev(&b.K, 0, 4, c, alpha, x, y, work, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, ps_filter_chebyshev(&b.K, d, 4, NULL, alpha, x, y, work, NULL, NULL, 0) == PS_ENULL);
    c[2] = NAN;
    CHECK(st, ps_filter_chebyshev(&b.K, d, 4, c, alpha, x, y, work, NULL, NULL, 0) == PS_ENONFINITE);
    CHECK(st, ps_filter_product(NULL, d, 3, s3, x, y, work, NULL, NULL, 0) == PS_ENULL);
}

static int cancel_after_two(void *ctx, int64_t done, int64_t total)
{
    (void)total;
    *(int64_t *)ctx = done;
    return done >= 2;
}

/* One moment step against the dense K: t_new = 2 (I - a K) t1 - t0 and the
 * mass-weighted column dot products, for d = 10 (more than one column
 * block of the gather). */
static void test_moment_step(check_state *st)
{
    built b;
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, tet_v, PS_WEIGHTS_INVERSE_LENGTH,
                          PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    enum { n = 4, d = 10 };
    double A[16], t1[n * d], t0[n * d], ref[n * d], dots[2 * d], work[2 * d];
    const size_t wb = sizeof work;
    const double a = 0.7, mass[n] = {1.5, 0.5, 2.0, 1.0};
    dense(&b.K, A);
    for (int k = 0; k < n * d; k++) {
        t1[k] = sin(0.3 + 1.7 * k);
        t0[k] = cos(0.9 * k);
    }
    dense_chebyshev_step(A, n, d, a, t1, t0, ref);
    CHECK(st, ps_moment_work_size(n, d) == 2 * d * sizeof(double));
    double t1copy[n * d];
    memcpy(t1copy, t1, sizeof t1);
    CHECK(st, ps_chebyshev_moment_step(&b.K, d, a, t1, t0, mass, dots, work, wb) == PS_OK);
    for (int c = 0; c < d; c++) {
        double s1 = 0, s2 = 0;
        for (int i = 0; i < n; i++) {
            CHECK_CLOSE(st, t0[i * d + c], ref[i * d + c], 1e-14);
            s1 += mass[i] * ref[i * d + c] * t1[i * d + c];
            s2 += mass[i] * ref[i * d + c] * ref[i * d + c];
        }
        CHECK_CLOSE(st, dots[c], s1, 1e-13);
        CHECK_CLOSE(st, dots[d + c], s2, 1e-13);
    }
    CHECK(st, memcmp(t1, t1copy, sizeof t1) == 0); /* t1 is only read */
    /* no mass: weights one */
    memcpy(t0, ref, sizeof t0);
    CHECK(st, ps_chebyshev_moment_step(&b.K, 1, a, t1, t0, NULL, dots, work, wb) == PS_OK);
    CHECK(st, ps_chebyshev_moment_step(&b.K, d, a, t1, t1, NULL, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_chebyshev_moment_step(&b.K, d, a, t1, t0, NULL, NULL, work, wb) == PS_ENULL);
    CHECK(st, ps_chebyshev_moment_step(&b.K, d, a, t1, t0, NULL, dots, NULL, wb) == PS_ENULL);
    CHECK(st, ps_chebyshev_moment_step(&b.K, d, NAN, t1, t0, NULL, dots, work, wb) == PS_ENONFINITE);
    CHECK(st, ps_chebyshev_moment_step(&b.K, 0, a, t1, t0, NULL, dots, work, wb) == PS_EINVAL);
    CHECK(st, ps_chebyshev_moment_step(&b.K, d, a, t1, t0, NULL, dots, work, wb - 1)
                  == PS_ECAPACITY);
    CHECK(st, ps_moment_work_size(-1, 3) == 0 && ps_moment_work_size(5, 0) == 0);
    CHECK(st, ps_moment_work_size(PS_MOMENT_BLOCK + 1, 3) == 2 * 2 * 3 * sizeof(double));
}

static void test_progress(check_state *st)
{
    built b;
    CHECK(st, build_faces(&b, 4, 4, tet_fs, tet_fv, NULL, PS_WEIGHTS_UNIFORM,
                          PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    double x[4] = {1, 2, 3, 4}, y[4], work[8], s[6] = {.5, -.5, .5, -.5, .5, -.5};
    int64_t seen = 0;
    CHECK(st, ps_filter_product(&b.K, 1, 6, s, x, y, work, cancel_after_two,
                                &seen, 1) == PS_ECANCELLED);
    CHECK(st, seen == 2);
    double c[6] = {1, 0, 0, 0, 0, 0};
    seen = 0;
    CHECK(st, ps_filter_chebyshev(&b.K, 1, 5, c, 1.0, x, y, work,
                                  cancel_after_two, &seen, 1) == PS_ECANCELLED);
    CHECK(st, seen == 2);
}

/* The one-sweep renumbering writes exactly what ps_bfs_order followed by
 * ps_operator_permute writes, on a scrambled graph of several components
 * with empty rows and rows of every length from 0 to 6. */
/* A valid operator of n rows (n even, at most 7 entries a row): two
 * components, the even and the odd vertices, neighbours scattered,
 * distinct and not the row itself, and some empty rows. */
static void random_graph(int n, int64_t *rp, int32_t *col, double *val, double *rs, double *dg)
{
    uint32_t seed = 12345u;
    rp[0] = 0;
    for (int i = 0; i < n; i++) {
        seed = seed * 1103515245u + 12345u;
        const int len = (i % 97 == 0) ? 0 : (int)(seed >> 16) % 7;
        for (int k = 0; k < len; k++) {
            int j, repeat;
            do {
                seed = seed * 1103515245u + 12345u;
                j = (int)((seed >> 8) % (uint32_t)(n / 2)) * 2 + (i & 1);
                repeat = j == i;
                for (int l = 0; l < k; l++)
                    repeat |= col[rp[i] + l] == j;
            } while (repeat);
            col[rp[i] + k] = j;
            val[rp[i] + k] = 0.125 * (k + 1) + 1e-3 * i;
        }
        rp[i + 1] = rp[i] + len;
        rs[i] = 1.0 / (1 + i % 5);
        dg[i] = 0.5 + i % 3;
    }
}

static void test_bfs_renumber(check_state *st)
{
    enum { N = 600, CAP = 8 * N };
    static int64_t rp[N + 1], rp1[N + 1], rp2[N + 1];
    static int32_t col[CAP], col1[CAP], col2[CAP], ord1[N], inv1[N], ord2[N], inv2[N];
    static double val[CAP], val1[CAP], val2[CAP], rs[N], dg[N], rs1[N], dg1[N], rs2[N], dg2[N];
    random_graph(N, rp, col, val, rs, dg);
    ps_operator K = {N, rp, col, val, rs, dg};
    CHECK(st, op_check(&K) == PS_OK);
    CHECK(st, ps_bfs_order(N, rp, col, ord1, inv1) == PS_OK);
    CHECK(st, ps_operator_permute(&K, ord1, inv1, rp1, col1, val1, rs1, dg1) == PS_OK);
    CHECK(st, ps_operator_bfs_renumber(&K, ord2, inv2, rp2, col2, val2, rs2, dg2) == PS_OK);
    CHECK(st, memcmp(ord1, ord2, sizeof ord1) == 0 && memcmp(inv1, inv2, sizeof inv1) == 0);
    CHECK(st, memcmp(rp1, rp2, sizeof rp1) == 0);
    CHECK(st, memcmp(col1, col2, (size_t)rp[N] * sizeof(int32_t)) == 0);
    CHECK(st, memcmp(val1, val2, (size_t)rp[N] * sizeof(double)) == 0);
    CHECK(st, memcmp(rs1, rs2, sizeof rs1) == 0 && memcmp(dg1, dg2, sizeof dg1) == 0);
    /* without values, and the errors */
    ps_operator U = {N, rp, col, NULL, rs, dg};
    CHECK(st, ps_operator_bfs_renumber(&U, ord2, inv2, rp2, col2, NULL, rs2, dg2) == PS_OK);
    CHECK(st, memcmp(col1, col2, (size_t)rp[N] * sizeof(int32_t)) == 0);
    CHECK(st, ps_operator_bfs_renumber(&U, ord2, inv2, rp2, col2, val2, rs2, dg2) == PS_EINVAL);
    CHECK(st, ps_operator_bfs_renumber(&K, NULL, inv2, rp2, col2, val2, rs2, dg2) == PS_ENULL);
    col[5] = N; /* out of range */
    CHECK(st, ps_operator_bfs_renumber(&K, ord2, inv2, rp2, col2, val2, rs2, dg2) == PS_EINDEX);
    ps_operator E = {0, rp, NULL, NULL, rs, dg};
    CHECK(st, ps_operator_bfs_renumber(&E, ord2, inv2, rp2, NULL, NULL, rs2, dg2) == PS_OK);
    CHECK(st, rp2[0] == 0);
}

/* The vertices of part p in the plain breadth-first order over the edges
 * within the part, parts in increasing value: the reference numbering of
 * ps_operator_bfs_renumber_parts. */
static void reference_bfs_parts(int n, const int64_t *rp, const int32_t *col,
                                const unsigned char *part, int32_t *ord, int32_t *inv)
{
    int tail = 0;
    for (int i = 0; i < n; i++)
        inv[i] = -1;
    for (int p = 0; p < 256; p++)
        for (int s = 0; s < n; s++) {
            if (part[s] != p || inv[s] >= 0)
                continue;
            int head = tail;
            inv[s] = tail;
            ord[tail++] = s;
            while (head < tail) {
                const int v = ord[head++];
                for (int64_t k = rp[v]; k < rp[v + 1]; k++)
                    if (part[col[k]] == p && inv[col[k]] < 0) {
                        inv[col[k]] = tail;
                        ord[tail++] = col[k];
                    }
            }
        }
}

/* The renumbering in parts: ps_operator_permute by the reference order,
 * ps_operator_bfs_renumber's result for a single part, the errors; and
 * the split of a point set into halves. */
static void test_bfs_renumber_parts(check_state *st)
{
    enum { N = 600, CAP = 8 * N };
    static int64_t rp[N + 1], rp1[N + 1], rp2[N + 1];
    static int32_t col[CAP], col1[CAP], col2[CAP], ord1[N], inv1[N], ord2[N], inv2[N];
    static double val[CAP], val1[CAP], val2[CAP], rs[N], dg[N], rs1[N], dg1[N], rs2[N], dg2[N];
    static unsigned char part[N];
    random_graph(N, rp, col, val, rs, dg);
    ps_operator K = {N, rp, col, val, rs, dg};
    for (int i = 0; i < N; i++) /* three parts, values with gaps */
        part[i] = (unsigned char)((i * 7919) % 3 == 0 ? 200 : (i % 5 == 0 ? 3 : 0));
    reference_bfs_parts(N, rp, col, part, ord1, inv1);
    CHECK(st, ps_operator_permute(&K, ord1, inv1, rp1, col1, val1, rs1, dg1) == PS_OK);
    CHECK(st, ps_operator_bfs_renumber_parts(&K, part, ord2, inv2, rp2, col2, val2, rs2, dg2) ==
                  PS_OK);
    CHECK(st, memcmp(ord1, ord2, sizeof ord1) == 0 && memcmp(inv1, inv2, sizeof inv1) == 0);
    CHECK(st, memcmp(rp1, rp2, sizeof rp1) == 0);
    CHECK(st, memcmp(col1, col2, (size_t)rp[N] * sizeof(int32_t)) == 0);
    CHECK(st, memcmp(val1, val2, (size_t)rp[N] * sizeof(double)) == 0);
    CHECK(st, memcmp(rs1, rs2, sizeof rs1) == 0 && memcmp(dg1, dg2, sizeof dg1) == 0);
    /* one part: the plain renumbering */
    memset(part, 9, sizeof part);
    CHECK(st, ps_operator_bfs_renumber(&K, ord1, inv1, rp1, col1, val1, rs1, dg1) == PS_OK);
    CHECK(st, ps_operator_bfs_renumber_parts(&K, part, ord2, inv2, rp2, col2, val2, rs2, dg2) ==
                  PS_OK);
    CHECK(st, memcmp(ord1, ord2, sizeof ord1) == 0 && memcmp(rp1, rp2, sizeof rp1) == 0);
    CHECK(st, memcmp(col1, col2, (size_t)rp[N] * sizeof(int32_t)) == 0);
    CHECK(st, ps_operator_bfs_renumber_parts(&K, NULL, ord2, inv2, rp2, col2, val2, rs2, dg2) ==
                  PS_ENULL);
    CHECK(st, ps_operator_bfs_renumber_parts(&K, (const unsigned char *)(void *)col2, ord2, inv2,
                                             rp2, col2, val2, rs2, dg2) == PS_EINVAL);
    col[5] = N; /* out of range */
    CHECK(st, ps_operator_bfs_renumber_parts(&K, part, ord2, inv2, rp2, col2, val2, rs2, dg2) ==
                  PS_EINDEX);

    /* the halves of points on a slanted line, longest along y */
    static double pts[3 * N];
    for (int i = 0; i < N; i++) {
        pts[3 * i] = 0.001 * (i % 7);
        pts[3 * i + 1] = 0.01 * ((i * 37) % N); /* every y once, scattered */
        pts[3 * i + 2] = -0.5;
    }
    CHECK(st, ps_split_vertices(N, pts, part) == PS_OK);
    int n0 = 0;
    double top0 = -1.0, bottom1 = 1e9;
    for (int i = 0; i < N; i++) {
        n0 += part[i] == 0;
        if (part[i] == 0 && pts[3 * i + 1] > top0)
            top0 = pts[3 * i + 1];
        if (part[i] == 1 && pts[3 * i + 1] < bottom1)
            bottom1 = pts[3 * i + 1];
    }
    CHECK(st, n0 >= N / 2 && n0 <= N / 2 + 2 && top0 < bottom1);
    memset(part, 7, sizeof part);
    pts[3 * 9 + 2] = NAN;
    CHECK(st, ps_split_vertices(N, pts, part) == PS_ENONFINITE && part[0] == 7);
    CHECK(st, ps_split_vertices(N, NULL, part) == PS_ENULL);
    CHECK(st, ps_split_vertices(0, NULL, NULL) == PS_OK);
    CHECK(st, ps_split_vertices(N, pts, (unsigned char *)(void *)pts) == PS_EINVAL);
}

/* Rows sorted by length within windows: equal to ps_operator_permute by a
 * plain stable sort of each window, the numbering composed with it, a
 * filter bitwise the same; the errors leave every output as it was. */
static void test_sort_windows(check_state *st)
{
    enum { N = 600, CAP = 8 * N }; /* 37 full windows and one of 8 rows */
    static int64_t rp[N + 1], rp1[N + 1], rp2[N + 1];
    static int32_t col[CAP], col1[CAP], col2[CAP], ord[N], inv[N], ref[N], refinv[N];
    static int32_t ord2[N], inv2[N], work[N];
    static double val[CAP], val1[CAP], val2[CAP], rs[N], dg[N], rs1[N], dg1[N], rs2[N], dg2[N];
    uint32_t seed = 777u;
    rp[0] = 0;
    for (int i = 0; i < N; i++) {
        seed = seed * 1103515245u + 12345u;
        const int len = (i % 89 == 0) ? 0 : 1 + (int)(seed >> 16) % 7;
        for (int k = 0; k < len; k++) {
            int j, repeat;
            do {
                seed = seed * 1103515245u + 12345u;
                j = (int)((seed >> 8) % N);
                repeat = j == i;
                for (int l = 0; l < k; l++)
                    repeat |= col[rp[i] + l] == j;
            } while (repeat);
            col[rp[i] + k] = j;
            val[rp[i] + k] = 0.25 * (k + 1) + 1e-3 * i;
        }
        rp[i + 1] = rp[i] + len;
        rs[i] = 1.0 / (1 + i % 5);
        dg[i] = 0.5 + i % 3;
    }
    ps_operator K = {N, rp, col, val, rs, dg};
    CHECK(st, op_check(&K) == PS_OK);
    /* the reference: in each window, row r goes after the rows shorter than
     * it and the rows of its length before it */
    for (int r = 0; r < N; r++) {
        const int w0 = r - r % PS_ORDER_WINDOW;
        const int w1 = w0 + PS_ORDER_WINDOW < N ? w0 + PS_ORDER_WINDOW : N;
        int f = w0;
        for (int q = w0; q < w1; q++) {
            const int64_t lq = rp[q + 1] - rp[q], lr = rp[r + 1] - rp[r];
            f += lq < lr || (lq == lr && q < r);
        }
        ref[f] = r;
        refinv[r] = f;
    }
    CHECK(st, ps_operator_permute(&K, ref, refinv, rp1, col1, val1, rs1, dg1) == PS_OK);
    /* a numbering to compose with: vertex 7 r mod N owns row r */
    for (int r = 0; r < N; r++) {
        ord[r] = (int32_t)((7 * r) % N);
        inv[ord[r]] = r;
    }
    memcpy(ord2, ord, sizeof ord);
    memcpy(inv2, inv, sizeof inv);
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, val2, rs2, dg2, work,
                                       sizeof work) == PS_OK);
    CHECK(st, memcmp(rp1, rp2, sizeof rp1) == 0);
    CHECK(st, memcmp(col1, col2, (size_t)rp[N] * sizeof(int32_t)) == 0);
    CHECK(st, memcmp(val1, val2, (size_t)rp[N] * sizeof(double)) == 0);
    CHECK(st, memcmp(rs1, rs2, sizeof rs1) == 0 && memcmp(dg1, dg2, sizeof dg1) == 0);
    int composed = 1, sorted = 1;
    for (int f = 0; f < N; f++) {
        composed &= ord2[f] == ord[ref[f]] && inv2[ord2[f]] == f;
        if (f % PS_ORDER_WINDOW)
            sorted &= rp2[f + 1] - rp2[f] >= rp2[f] - rp2[f - 1];
    }
    CHECK(st, composed && sorted);
    /* a filter in either numbering: bitwise the same */
    static double x[N], xs[N], y[N], ys[N], w[N];
    for (int i = 0; i < N; i++)
        x[i] = sin(0.37 * i) + 1e-3 * i;
    ps_operator S = {N, rp2, col2, val2, rs2, dg2};
    const double s[4] = {0.5, -0.53, 0.5, -0.53};
    CHECK(st, ps_gather_rows(N, sizeof(double), ref, x, xs) == PS_OK);
    CHECK(st, ps_filter_product(&K, 1, 4, s, x, y, w, NULL, NULL, 0) == PS_OK);
    CHECK(st, ps_filter_product(&S, 1, 4, s, xs, ys, w, NULL, NULL, 0) == PS_OK);
    int same = 1;
    for (int f = 0; f < N; f++)
        same &= memcmp(&ys[f], &y[ref[f]], sizeof(double)) == 0;
    CHECK(st, same);
    /* without values */
    ps_operator U = {N, rp, col, NULL, rs, dg};
    CHECK(st, ps_operator_sort_windows(&U, ord, inv, rp2, col2, NULL, rs2, dg2, work,
                                       sizeof work) == PS_OK);
    CHECK(st, memcmp(col1, col2, (size_t)rp[N] * sizeof(int32_t)) == 0);
    /* errors: nothing written */
    memcpy(ord2, ord, sizeof ord);
    memset(rp2, 0x5A, sizeof rp2);
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, val2, rs2, dg2, work,
                                       sizeof work - 1) == PS_ECAPACITY);
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, val2, rs2, dg2, NULL,
                                       sizeof work) == PS_ENULL);
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, val2, rs2, dg2,
                                       (void *)inv2, sizeof work) == PS_EINVAL);
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, NULL, rs2, dg2, work,
                                       sizeof work) == PS_EINVAL);
    ord2[7] = N; /* not a permutation */
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, val2, rs2, dg2, work,
                                       sizeof work) == PS_EINDEX);
    ord2[7] = ord2[8];
    CHECK(st, ps_operator_sort_windows(&K, ord2, inv2, rp2, col2, val2, rs2, dg2, work,
                                       sizeof work) == PS_EINVAL);
    CHECK(st, rp2[0] == (int64_t)0x5A5A5A5A5A5A5A5A && rp2[N] == (int64_t)0x5A5A5A5A5A5A5A5A);
    ps_operator E = {0, rp, NULL, NULL, rs, dg};
    CHECK(st, ps_operator_sort_windows(&E, ord2, inv2, rp2, NULL, NULL, rs2, dg2, NULL, 0) ==
                  PS_OK);
    CHECK(st, rp2[0] == 0);
}

/* BFS renumbering: a permutation, and filters give bitwise equal results */
static void test_reorder(check_state *st)
{
    built b;
    CHECK(st, build_faces(&b, 4, 2, sq_fs, sq_fv, sq_v, PS_WEIGHTS_INVERSE_LENGTH,
                          PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    int32_t order[4], inv[4];
    CHECK(st, ps_bfs_order(4, b.rowptr, b.col, order, inv) == PS_OK);
    int seen[4] = {0, 0, 0, 0};
    for (int r = 0; r < 4; r++) {
        seen[order[r]]++;
        CHECK(st, inv[order[r]] == r);
    }
    CHECK(st, seen[0] == 1 && seen[1] == 1 && seen[2] == 1 && seen[3] == 1);
    CHECK(st, order[0] == 0);
    int64_t rp[5];
    int32_t col[64];
    double val[64], rs[4], dg[4];
    CHECK(st, ps_operator_permute(&b.K, order, inv, rp, col, val, rs, dg) == PS_OK);
    ps_operator P = {4, rp, col, val, rs, dg};
    CHECK(st, op_check(&P) == PS_OK);
    double x[8], xp[8], y[8], yp[8], work[16];
    double c[4] = {0.4, 0.3, 0.2, 0.1};
    for (int k = 0; k < 8; k++)
        x[k] = cos(0.7 * k);
    for (int r = 0; r < 4; r++)
        for (int cc = 0; cc < 2; cc++)
            xp[2 * r + cc] = x[2 * order[r] + cc];
    CHECK(st, ps_filter_chebyshev(&b.K, 2, 3, c, 1.0, x, y, work, NULL, NULL, 0) == PS_OK);
    CHECK(st, ps_filter_chebyshev(&P, 2, 3, c, 1.0, xp, yp, work, NULL, NULL, 0) == PS_OK);
    for (int r = 0; r < 4; r++)
        for (int cc = 0; cc < 2; cc++)
            CHECK(st, yp[2 * r + cc] == y[2 * order[r] + cc]);
    /* val must be given exactly when the operator has one */
    CHECK(st, ps_operator_permute(&b.K, order, inv, rp, col, NULL, rs, dg) == PS_EINVAL);
    CHECK(st, ps_bfs_order(4, b.rowptr, b.col, NULL, inv) == PS_ENULL);
    CHECK(st, ps_bfs_order(-1, b.rowptr, b.col, order, inv) == PS_EINVAL);
    /* rows of a signal follow the order, for any row size */
    double g[8];
    CHECK(st, ps_gather_rows(4, 2 * sizeof(double), order, x, g) == PS_OK);
    for (int r = 0; r < 4; r++)
        CHECK(st, g[2 * r] == xp[2 * r] && g[2 * r + 1] == xp[2 * r + 1]);
    double x3[12], g3[12];
    for (int k = 0; k < 12; k++)
        x3[k] = k;
    CHECK(st, ps_gather_rows(4, 3 * sizeof(double), inv, x3, g3) == PS_OK);
    for (int r = 0; r < 4; r++)
        CHECK(st, g3[3 * r + 2] == x3[3 * inv[r] + 2]);
    int32_t bad_index[4] = {0, 1, 2, 4};
    CHECK(st, ps_gather_rows(4, 8, bad_index, x, g) == PS_EINDEX);
    CHECK(st, ps_gather_rows(4, 8, NULL, x, g) == PS_ENULL);
}

int main(void)
{
    check_state st = {0, 0};
    test_uniform(&st);
    test_meshlab_rule(&st);
    test_fixed(&st);
    test_cotangent(&st);
    test_errors(&st);
    test_edges(&st);
    test_kernels(&st);
    test_progress(&st);
    test_reorder(&st);
    test_moment_step(&st);
    test_bfs_renumber(&st);
    test_bfs_renumber_parts(&st);
    test_sort_windows(&st);
    return check_summary(&st, "C core tests");
}
