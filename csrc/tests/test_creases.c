/* test_creases.c -- ps_crease_laplacian: the three kinds of rows on meshes
 * whose dihedral angles are known (a flat square, a regular tetrahedron, a
 * folded strip), orientation, given normals, fixed vertices, sorted columns,
 * and every documented error leaving the outputs untouched; ps_crease_normals
 * on flat, closed and degenerate meshes and its errors. */
#include "check.h"
#include "pysmooth.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 16
#define MAXE 64

typedef struct built {
    int64_t rowptr[MAXN + 1];
    int32_t col[MAXE];
    double val[MAXE], rowscale[MAXN], diag[MAXN], mass[MAXN];
    unsigned char bflag[MAXN], cls[MAXN];
    ps_build_output out;
} built;

static int build(built *b, int64_t n, int64_t nf, const int32_t *F, int arity,
                 const ps_crease_options *opt, int64_t capacity)
{
    memset(b, 0x5a, sizeof *b);
    ps_faces faces = {nf, NULL, F, arity};
    b->out = (ps_build_output){b->rowptr, b->col,  b->val,   capacity, b->rowscale,
                               b->diag,   b->mass, b->bflag, 0,        0,
                               0};
    size_t bytes = ps_crease_work_size(n, nf, nf * arity);
    void *work = malloc(bytes > 0 ? bytes : 1);
    int err = ps_crease_laplacian(n, &faces, opt, work, bytes, &b->out, b->cls);
    free(work);
    return err;
}

/* row i holds exactly the columns cols[0 .. len-1], in that order */
static int row_is(const built *b, int64_t i, int len, const int32_t *cols)
{
    if (b->rowptr[i + 1] - b->rowptr[i] != len)
        return 0;
    for (int k = 0; k < len; k++)
        if (b->col[b->rowptr[i] + k] != cols[k] || b->val[b->rowptr[i] + k] != 1.0 / len)
            return 0;
    return b->diag[i] == (len > 0 ? 1.0 : 0.0) && b->mass[i] == (double)len;
}

static const double tet_v[] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
static const int32_t tet_f[] = {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2};

static void test_flat_square(check_state *st)
{
    /* two triangles: four boundary edges, the diagonal 1-2 flat */
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const int32_t F[] = {0, 1, 2, 1, 3, 2};
    ps_crease_options opt;
    CHECK(st, ps_crease_options_init(&opt) == PS_OK && opt.angle == 45.0);
    opt.vertices = V;
    built b;
    CHECK(st, build(&b, 4, 2, F, 3, &opt, MAXE) == PS_OK);
    const int32_t r0[] = {1, 2}, r1[] = {0, 3}, r2[] = {0, 3}, r3[] = {1, 2};
    CHECK(st, row_is(&b, 0, 2, r0) && row_is(&b, 1, 2, r1));
    CHECK(st, row_is(&b, 2, 2, r2) && row_is(&b, 3, 2, r3));
    CHECK(st, b.out.nnz == 8 && b.out.nempty == 0 && b.out.uniform == 1);
    for (int i = 0; i < 4; i++)
        CHECK(st, b.bflag[i] == 1 && b.cls[i] == PS_CREASE_CURVE && b.rowscale[i] == 0.5);
}

static void test_tetrahedron(check_state *st)
{
    /* the normals of two faces of a regular tetrahedron meet at 109.47 degrees */
    ps_crease_options opt;
    ps_crease_options_init(&opt);
    opt.vertices = tet_v;
    opt.angle = 100.0;
    built b;
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, MAXE) == PS_OK);
    CHECK(st, b.out.nnz == 0 && b.out.nempty == 4);
    for (int i = 0; i < 4; i++)
        CHECK(st, b.cls[i] == PS_CREASE_CORNER && b.rowscale[i] == 0.0 && b.bflag[i] == 0);
    opt.angle = 110.0;
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, MAXE) == PS_OK);
    CHECK(st, b.out.nnz == 12 && b.out.nempty == 0);
    const int32_t r0[] = {1, 2, 3}, r2[] = {0, 1, 3};
    CHECK(st, row_is(&b, 0, 3, r0) && row_is(&b, 2, 3, r2));
    CHECK_CLOSE(st, b.rowscale[1], 1.0 / 3.0, 0.0);
    /* a face turned round (inconsistent orientation): the same operator */
    int32_t flipped[12];
    memcpy(flipped, tet_f, sizeof flipped);
    flipped[1] = tet_f[2];
    flipped[2] = tet_f[1];
    built c;
    CHECK(st, build(&c, 4, 4, flipped, 3, &opt, MAXE) == PS_OK);
    CHECK(st, memcmp(c.rowptr, b.rowptr, 5 * sizeof(int64_t)) == 0);
    CHECK(st, memcmp(c.col, b.col, 12 * sizeof(int32_t)) == 0);
    /* given normals of other lengths: the same decisions */
    double N[12];
    for (int f = 0; f < 4; f++) {
        const double *a = tet_v + 3 * tet_f[3 * f], *p = tet_v + 3 * tet_f[3 * f + 1],
                     *q = tet_v + 3 * tet_f[3 * f + 2];
        const double s = 0.25 + f; /* any positive scale */
        N[3 * f] = s * (a[0] + p[0] + q[0]);
        N[3 * f + 1] = s * (a[1] + p[1] + q[1]);
        N[3 * f + 2] = s * (a[2] + p[2] + q[2]); /* outward: the face centroid */
    }
    opt.vertices = NULL;
    opt.normals = N;
    opt.angle = 100.0;
    CHECK(st, build(&c, 4, 4, tet_f, 3, &opt, MAXE) == PS_OK && c.out.nnz == 0);
    opt.angle = 110.0;
    CHECK(st, build(&c, 4, 4, tet_f, 3, &opt, MAXE) == PS_OK && c.out.nnz == 12);
    /* a fixed vertex: its row empties, the others keep theirs */
    unsigned char fixed[4] = {0, 0, 1, 0};
    opt.fixed = fixed;
    CHECK(st, build(&c, 4, 4, tet_f, 3, &opt, MAXE) == PS_OK);
    const int32_t none[1] = {0};
    CHECK(st, row_is(&c, 2, 0, none) && row_is(&c, 0, 3, r0) && c.out.nempty == 1);
    CHECK(st, c.cls[2] == PS_CREASE_FREE);
}

static void test_folded_strip(check_state *st)
{
    /* a strip of 3 x 1 quads (as triangles), folded by 90 degrees along the
     * line x = 1 (vertices 1 and 5): the fold is a feature curve through
     * the strip's boundary, so 1 and 5 are corners (fold + two boundary
     * edges), the other boundary vertices curves */
    const double V[] = {0, 0, 0, 1, 0, 0, 1, 0, 1, 1, 0, 2, /* */
                        0, 1, 0, 1, 1, 0, 1, 1, 1, 1, 1, 2};
    const int32_t F[] = {0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6};
    ps_crease_options opt;
    ps_crease_options_init(&opt);
    opt.vertices = V;
    built b;
    CHECK(st, build(&b, 8, 6, F, 3, &opt, MAXE) == PS_OK);
    CHECK(st, b.cls[1] == PS_CREASE_CORNER && b.cls[5] == PS_CREASE_CORNER);
    CHECK(st, b.cls[0] == PS_CREASE_CURVE && b.cls[2] == PS_CREASE_CURVE);
    const int32_t r2[] = {1, 3}, r6[] = {5, 7};
    CHECK(st, row_is(&b, 2, 2, r2) && row_is(&b, 6, 2, r6));
    /* at 95 degrees the fold is no feature: 1 and 5 are boundary curves */
    opt.angle = 95.0;
    CHECK(st, build(&b, 8, 6, F, 3, &opt, MAXE) == PS_OK);
    const int32_t r1[] = {0, 2};
    CHECK(st, b.cls[1] == PS_CREASE_CURVE && row_is(&b, 1, 2, r1));
}

static void test_errors(check_state *st)
{
    ps_crease_options opt;
    ps_crease_options_init(&opt);
    opt.vertices = tet_v;
    built b;
    const double angles[] = {-1.0, 180.0, NAN, INFINITY};
    for (int k = 0; k < 4; k++) {
        opt.angle = angles[k];
        CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, MAXE) == PS_EINVAL);
        CHECK(st, b.rowptr[0] == 0x5a5a5a5a5a5a5a5a); /* untouched */
    }
    opt.angle = 45.0;
    opt.flags = 1;
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, MAXE) == PS_EINVAL);
    opt.flags = 0;
    CHECK(st, build(&b, 3, 4, tet_f, 3, &opt, MAXE) == PS_EINDEX);
    opt.angle = 110.0;
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, 11) == PS_ECAPACITY);
    CHECK(st, b.rowptr[0] == 0x5a5a5a5a5a5a5a5a && b.col[0] == 0x5a5a5a5a);
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, 12) == PS_OK);
    opt.vertices = NULL;
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, MAXE) == PS_ENULL);
    double bad[12];
    memcpy(bad, tet_v, sizeof bad);
    bad[4] = NAN;
    opt.vertices = bad;
    CHECK(st, build(&b, 4, 4, tet_f, 3, &opt, MAXE) == PS_ENONFINITE);
    opt.vertices = tet_v;
    CHECK(st, ps_crease_laplacian(4, NULL, &opt, NULL, 0, &b.out, NULL) == PS_ENULL);
    CHECK(st, ps_crease_options_init(NULL) == PS_ENULL);
    /* work too small, and work overlapping an output */
    ps_faces faces = {4, NULL, tet_f, 3};
    const size_t bytes = ps_crease_work_size(4, 4, 12);
    unsigned char *work = malloc(bytes + sizeof b.col);
    CHECK(st, ps_crease_laplacian(4, &faces, &opt, work, bytes - 1, &b.out, NULL) == PS_ECAPACITY);
    ps_build_output o = b.out;
    o.col = (int32_t *)(void *)(work + 8);
    CHECK(st, ps_crease_laplacian(4, &faces, &opt, work, bytes, &o, NULL) == PS_EINVAL);
    free(work);
    CHECK(st, ps_crease_work_size(-1, 0, 0) == 0 && ps_crease_work_size(0, 0, 0) == 8);
    CHECK(st, ps_crease_work_size(INT64_MAX / 2, 0, INT64_MAX / 2) == SIZE_MAX);
    /* no faces: every row empty */
    CHECK(st, build(&b, 4, 0, tet_f, 3, &opt, 0) == PS_OK && b.out.nempty == 4 && b.out.nnz == 0);
}

static int normals_of(int64_t n, int64_t nf, const int32_t *F, int arity, const double *V,
                      int64_t iterations, double *N)
{
    ps_faces faces = {nf, NULL, F, arity};
    size_t bytes = ps_crease_normals_work_size(n, nf, nf * arity);
    void *work = malloc(bytes > 0 ? bytes : 1);
    int err = ps_crease_normals(n, &faces, V, iterations, 0.5, 0.35, work, bytes, N);
    free(work);
    return err;
}

static void test_normals(check_state *st)
{
    /* no iterations: the unit Newell normals (outward for this winding) */
    double N[3 * 8];
    CHECK(st, normals_of(4, 4, tet_f, 3, tet_v, 0, N) == PS_OK);
    for (int f = 0; f < 4; f++) {
        const double *a = tet_v + 3 * tet_f[3 * f], *b = tet_v + 3 * tet_f[3 * f + 1],
                     *c = tet_v + 3 * tet_f[3 * f + 2];
        double g[3], len = 0.0;
        for (int d = 0; d < 3; d++) {
            g[d] = a[d] + b[d] + c[d]; /* the centroid direction: the face's normal */
            len += g[d] * g[d];
        }
        len = sqrt(len);
        const double dot = (N[3 * f] * g[0] + N[3 * f + 1] * g[1] + N[3 * f + 2] * g[2]) / len;
        CHECK(st, fabs(fabs(dot) - 1.0) < 1e-15);
    }
    /* a flat square stays flat, exactly; a tetrahedron's normals hardly
     * move (109 degrees between neighbours weigh exp(-(1 + 1/3) / 0.1225)) */
    const double V[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    const int32_t F[] = {0, 1, 2, 1, 3, 2};
    CHECK(st, normals_of(4, 2, F, 3, V, 7, N) == PS_OK);
    CHECK(st, N[0] == 0.0 && N[1] == 0.0 && N[2] == 1.0 && N[3] == 0.0 && N[5] == 1.0);
    double M[12];
    CHECK(st, normals_of(4, 4, tet_f, 3, tet_v, 0, N) == PS_OK);
    CHECK(st, normals_of(4, 4, tet_f, 3, tet_v, 5, M) == PS_OK);
    for (int f = 0; f < 4; f++) {
        const double dot = N[3 * f] * M[3 * f] + N[3 * f + 1] * M[3 * f + 1] + N[3 * f + 2] * M[3 * f + 2];
        CHECK(st, dot > 0.9999 && dot <= 1.0 + 1e-15);
    }
    /* a zero-area face ends with a zero normal; the others are unit */
    const int32_t G[] = {0, 1, 2, 1, 3, 2, 0, 1, 1};
    CHECK(st, normals_of(4, 3, G, 3, V, 3, N) == PS_OK);
    CHECK(st, N[6] == 0.0 && N[7] == 0.0 && N[8] == 0.0 && N[2] == 1.0);
    /* errors */
    ps_faces faces = {4, NULL, tet_f, 3};
    const size_t bytes = ps_crease_normals_work_size(4, 4, 12);
    unsigned char *work = malloc(bytes + 96);
    const double bad_h[] = {0.0, -1.0, NAN, INFINITY};
    for (int k = 0; k < 4; k++) {
        CHECK(st, ps_crease_normals(4, &faces, tet_v, 1, bad_h[k], 0.35, work, bytes, N) == PS_EINVAL);
        CHECK(st, ps_crease_normals(4, &faces, tet_v, 1, 0.5, bad_h[k], work, bytes, N) == PS_EINVAL);
    }
    CHECK(st, ps_crease_normals(4, &faces, tet_v, -1, 0.5, 0.35, work, bytes, N) == PS_EINVAL);
    CHECK(st, ps_crease_normals(3, &faces, tet_v, 1, 0.5, 0.35, work, bytes, N) == PS_EINDEX);
    const int was = ps_get_num_threads();
    ps_set_num_threads(1);
    const size_t one = ps_crease_normals_work_size(4, 4, 12); /* one thread's scratch */
    ps_set_num_threads(was);
    CHECK(st, one <= bytes);
    CHECK(st, ps_crease_normals(4, &faces, tet_v, 1, 0.5, 0.35, work, one - 1, N) == PS_ECAPACITY);
    CHECK(st, ps_crease_normals(4, &faces, tet_v, 1, 0.5, 0.35, work, one, N) == PS_OK);
    CHECK(st, ps_crease_normals(4, &faces, tet_v, 1, 0.5, 0.35, work, bytes,
                                (double *)(void *)(work + 8)) == PS_EINVAL);
    CHECK(st, ps_crease_normals(4, NULL, tet_v, 1, 0.5, 0.35, work, bytes, N) == PS_ENULL);
    CHECK(st, ps_crease_normals(4, &faces, NULL, 1, 0.5, 0.35, work, bytes, N) == PS_ENULL);
    double nanv[12];
    memcpy(nanv, tet_v, sizeof nanv);
    nanv[7] = NAN;
    CHECK(st, ps_crease_normals(4, &faces, nanv, 1, 0.5, 0.35, work, bytes, N) == PS_ENONFINITE);
    free(work);
    CHECK(st, ps_crease_normals_work_size(-1, 0, 0) == 0 && ps_crease_normals_work_size(0, 0, 0) == 8);
    CHECK(st, ps_crease_normals_work_size(0, INT64_MAX / 4, 0) == SIZE_MAX);
}

/* A wavy 201 x 201 grid (80000 triangles, above the serial limit): the
 * normals are bitwise the same on one thread, on every thread, and with a
 * scratch that holds markers for two threads only. */
static void test_normals_threads(check_state *st)
{
    enum { G = 201 };
    const int64_t n = (int64_t)G * G, nf = 2 * (int64_t)(G - 1) * (G - 1);
    double *V = malloc((size_t)n * 3 * sizeof *V);
    int32_t *F = malloc((size_t)nf * 3 * sizeof *F);
    double *N1 = malloc((size_t)nf * 3 * sizeof *N1), *N2 = malloc((size_t)nf * 3 * sizeof *N2);
    for (int i = 0; i < G; i++)
        for (int j = 0; j < G; j++) {
            double *v = V + 3 * ((int64_t)i * G + j);
            v[0] = i;
            v[1] = j;
            v[2] = 0.3 * sin(0.7 * i) * cos(1.3 * j) + (i > G / 2 ? 0.5 * (i - G / 2) : 0.0);
        }
    int64_t k = 0;
    for (int i = 0; i + 1 < G; i++)
        for (int j = 0; j + 1 < G; j++) {
            const int32_t a = i * G + j, b = a + 1, c = a + G, d = c + 1;
            const int32_t tri[6] = {a, b, d, a, d, c};
            memcpy(F + k, tri, sizeof tri);
            k += 6;
        }
    const int was = ps_get_num_threads();
    ps_set_num_threads(1);
    CHECK(st, normals_of(n, nf, F, 3, V, 3, N1) == PS_OK);
    ps_set_num_threads(was > 1 ? was : 2);
    CHECK(st, normals_of(n, nf, F, 3, V, 3, N2) == PS_OK);
    CHECK(st, memcmp(N1, N2, (size_t)nf * 3 * sizeof *N1) == 0);
    ps_set_num_threads(1);
    const size_t one = ps_crease_normals_work_size(n, nf, 3 * nf);
    ps_set_num_threads(4);
    ps_faces faces = {nf, NULL, F, 3};
    const size_t bytes = ps_crease_normals_work_size(n, nf, 3 * nf);
    /* markers for 2 of 4 threads (a serial build wants one thread's) */
    const size_t two = bytes > one ? one + (size_t)nf * 8 : one;
    void *work = malloc(bytes);
    CHECK(st, ps_crease_normals(n, &faces, V, 3, 0.5, 0.35, work, two, N2) == PS_OK);
    CHECK(st, memcmp(N1, N2, (size_t)nf * 3 * sizeof *N1) == 0);
    ps_set_num_threads(was);
    free(work);
    free(V);
    free(F);
    free(N1);
    free(N2);
}

int main(void)
{
    check_state st = {0, 0};
    test_flat_square(&st);
    test_tetrahedron(&st);
    test_folded_strip(&st);
    test_errors(&st);
    test_normals(&st);
    test_normals_threads(&st);
    return check_summary(&st, "test_creases");
}
