/* test_api.c -- every public function of the core (errors, operator, apply)
 * through every documented error path, plus the contracts a caller relies
 * on: outputs untouched on argument errors, inputs never written, aliasing
 * rules, progress and cancellation, the float32 twins. */
#include "pysmooth.h"
#include "check.h"

#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------- fixtures */

/* two triangles sharing edge 1-2 (open boundary) plus an unused vertex 4 */
static const int64_t sq_fs[] = {0, 3, 6};
static const int32_t sq_fv[] = {0, 1, 2, 2, 1, 3};
static const double sq_v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 7, 7, 7};

typedef struct op {
    int64_t rowptr[8];
    int32_t col[32];
    double val[32], rowscale[8], diag[8], mass[8];
    unsigned char bflag[8];
    int uniform;
    ps_operator K;
} op;

static unsigned char wbuf[4096];

/* ps_operator_check with a scratch large enough for every operator here. */
static int op_check(const ps_operator *K)
{
    static int32_t marks[1024];
    return ps_operator_check(K, marks, sizeof marks);
}

static ps_build_options options(int weights, int boundary, const double *v,
                                const unsigned char *fixed)
{
    ps_build_options opt;
    ps_build_options_init(&opt);
    opt.weights = weights;
    opt.boundary = boundary;
    opt.vertices = v;
    opt.fixed = fixed;
    return opt;
}

/* The outputs into o: the required buffers and val with capacity cap,
 * mass and the boundary flags too when `all`. */
static ps_build_output outputs(op *o, int64_t cap, int all)
{
    ps_build_output out;
    memset(&out, 0, sizeof out);
    out.rowptr = o->rowptr;
    out.col = o->col;
    out.val = o->val;
    out.capacity = cap;
    out.rowscale = o->rowscale;
    out.diag = o->diag;
    out.mass = all ? o->mass : NULL;
    out.boundary_flag = all ? o->bflag : NULL;
    out.nnz = out.nempty = -1;
    out.uniform = -1;
    return out;
}

static int build_sq(op *o, int weights, int boundary, const unsigned char *fixed)
{
    ps_faces f = {2, sq_fs, sq_fv, 0};
    ps_build_options opt = options(weights, boundary, sq_v, fixed);
    ps_build_output out = outputs(o, 32, 1);
    int err = ps_laplacian_from_faces(5, &f, &opt, wbuf, sizeof wbuf, &out);
    o->uniform = out.uniform;
    ps_operator K = {5, o->rowptr, o->col, o->val, o->rowscale, o->diag};
    o->K = K;
    return err;
}

/* Calls ps_laplacian_from_faces with the square's outputs; a sentinel in
 * rowptr[0] shows whether an argument error wrote anything. */
static int faces_call(int64_t n, const ps_faces *f, const double *v, int weights,
                      int boundary, int64_t cap, void *work, size_t wsize, op *o)
{
    ps_build_options opt = options(weights, boundary, v, NULL);
    ps_build_output out = outputs(o, cap, 0);
    return ps_laplacian_from_faces(n, f, &opt, work, wsize, &out);
}

/* ------------------------------------------------------------- errors */

static void test_strerror_version(check_state *st)
{
    const int codes[] = {PS_OK, PS_EINVAL, PS_ENULL, PS_EINDEX, PS_ENONFINITE,
                         PS_ECAPACITY, PS_ENOTTRI, PS_EDEGENERATE, PS_ECANCELLED,
                         PS_ENOMEM};
    const int nc = (int)(sizeof codes / sizeof codes[0]);
    const char *unknown = ps_strerror(-1);
    CHECK(st, unknown != NULL && strlen(unknown) > 0);
    CHECK(st, ps_strerror(1000) == unknown || strcmp(ps_strerror(1000), unknown) == 0);
    CHECK(st, ps_strerror(INT32_MIN) != NULL);
    for (int a = 0; a < nc; a++) {
        const char *s = ps_strerror(codes[a]);
        CHECK(st, s != NULL && strlen(s) > 5);
        CHECK(st, strcmp(s, unknown) != 0);
        for (int b = 0; b < a; b++)
            CHECK(st, strcmp(s, ps_strerror(codes[b])) != 0);
    }
    CHECK(st, ps_version() == PS_VERSION_MAJOR * 1000 + PS_VERSION_MINOR);
    CHECK(st, ps_version() >= 1); /* 0.1 or later */
}

/* ------------------------------------------------------------- operator */

static void test_entry_bound(check_state *st)
{
    int64_t bound = -7;
    ps_faces f = {2, sq_fs, sq_fv, 0};
    CHECK(st, ps_faces_entry_bound(&f, &bound) == PS_OK && bound == 12);
    CHECK(st, ps_faces_entry_bound(NULL, &bound) == PS_ENULL);
    CHECK(st, ps_faces_entry_bound(&f, NULL) == PS_ENULL);
    ps_faces neg = {-1, sq_fs, sq_fv, 0};
    CHECK(st, ps_faces_entry_bound(&neg, &bound) == PS_EINVAL);
    ps_faces nofs = {2, NULL, sq_fv, 0}, nofv = {2, sq_fs, NULL, 0};
    CHECK(st, ps_faces_entry_bound(&nofs, &bound) == PS_ENULL);
    CHECK(st, ps_faces_entry_bound(&nofv, &bound) == PS_ENULL);
    ps_faces none = {0, NULL, NULL, 0};
    bound = -7;
    CHECK(st, ps_faces_entry_bound(&none, &bound) == PS_OK && bound == 0);
    const int64_t off1[] = {1, 3, 6};
    ps_faces bad0 = {2, off1, sq_fv, 0};
    CHECK(st, ps_faces_entry_bound(&bad0, &bound) == PS_EINVAL);
    const int64_t negtot[] = {0, 3, -3};
    ps_faces badn = {2, negtot, sq_fv, 0};
    CHECK(st, ps_faces_entry_bound(&badn, &bound) == PS_EINVAL);
    const int64_t huge[] = {0, INT64_MAX / 2 + 1};
    ps_faces badh = {1, huge, sq_fv, 0};
    bound = -7;
    CHECK(st, ps_faces_entry_bound(&badh, &bound) == PS_EINVAL && bound == -7);
    /* fixed arity instead of offsets: the same bound; arity < 1 is missing
     * offsets, and nfaces * arity must not overflow */
    ps_faces tri = {2, NULL, sq_fv, 3};
    CHECK(st, ps_faces_entry_bound(&tri, &bound) == PS_OK && bound == 12);
    ps_faces noar = {2, NULL, sq_fv, -3}, hugear = {4, NULL, sq_fv, INT64_MAX / 3};
    CHECK(st, ps_faces_entry_bound(&noar, &bound) == PS_ENULL);
    CHECK(st, ps_faces_entry_bound(&hugear, &bound) == PS_EINVAL);
}

/* A triangle mesh given by arity 3 builds exactly the operator its CSR
 * offsets build, for every weight and boundary rule. */
static void test_fixed_arity(check_state *st)
{
    static const int64_t fs[] = {0, 3, 6, 9, 12};
    static const int32_t fv[] = {0, 1, 2, 1, 3, 2, 2, 3, 4, 0, 2, 4};
    static const double v[] = {0, 0, 0, 1, 0, 0.1, 0.4, 1, 0, 1.5, 1, 0.2, 0.2, 1.4, 0.3};
    unsigned char wbuf[8 * 5 * 12 + 5 * 8];
    for (int w = 0; w < 3; w++)
        for (int b = 0; b < 3; b++) {
            if (b == PS_BOUNDARY_MESHLAB && w != PS_WEIGHTS_UNIFORM)
                continue;
            ps_faces csr = {4, fs, fv, 0}, tri = {4, NULL, fv, 3};
            int64_t rp1[6], rp2[6];
            int32_t c1[24], c2[24];
            double v1[24], v2[24], rs1[5], rs2[5], d1[5], d2[5], m1[5], m2[5];
            unsigned char b1[5], b2[5];
            ps_build_options opt = options(w, b, v, NULL);
            ps_build_output o1 = {rp1, c1, v1, 24, rs1, d1, m1, b1, 0, 0, 0};
            ps_build_output o2 = {rp2, c2, v2, 24, rs2, d2, m2, b2, 0, 0, 0};
            CHECK(st, ps_laplacian_from_faces(5, &csr, &opt, wbuf, sizeof wbuf, &o1) == PS_OK);
            CHECK(st, ps_laplacian_from_faces(5, &tri, &opt, wbuf, sizeof wbuf, &o2) == PS_OK);
            CHECK(st, memcmp(rp1, rp2, sizeof rp1) == 0 && o1.uniform == o2.uniform);
            CHECK(st, o1.nnz == rp1[5] && o2.nnz == o1.nnz && o2.nempty == o1.nempty);
            CHECK(st, memcmp(c1, c2, (size_t)rp1[5] * sizeof(int32_t)) == 0);
            CHECK(st, memcmp(v1, v2, (size_t)rp1[5] * sizeof(double)) == 0);
            CHECK(st, memcmp(rs1, rs2, sizeof rs1) == 0 && memcmp(d1, d2, sizeof d1) == 0);
            CHECK(st, memcmp(m1, m2, sizeof m1) == 0 && memcmp(b1, b2, sizeof b1) == 0);
        }
    /* a face index out of range is found in the fixed-arity form too */
    static const int32_t bad[] = {0, 1, 2, 1, 3, 9};
    ps_faces tri = {2, NULL, bad, 3};
    int64_t rp[6];
    int32_t c[24];
    double rs[5], d[5];
    ps_build_output out = {rp, c, NULL, 24, rs, d, NULL, NULL, 0, 0, 0};
    CHECK(st, ps_laplacian_from_faces(5, &tri, NULL, wbuf, sizeof wbuf, &out) == PS_EINDEX);
}

static void test_work_size(check_state *st)
{
    CHECK(st, ps_laplacian_work_size(0) == 0);
    /* T n (int64 + int32) + n int64 bytes for T build threads, 1 <= T <= 8 */
    const size_t one = 5 * 20, per_thread = 5 * 12;
    CHECK(st, ps_laplacian_work_size(5) >= one);
    CHECK(st, ps_laplacian_work_size(5) <= one + 7 * per_thread);
    CHECK(st, (ps_laplacian_work_size(5) - one) % per_thread == 0);
    CHECK(st, ps_laplacian_work_size(-1) == 0);
    /* a size that does not fit size_t saturates instead of wrapping */
    CHECK(st, ps_laplacian_work_size(INT64_MAX) == SIZE_MAX);
    /* every work size counts bytes */
    CHECK(st, ps_operator_check_work_size(0) == 0);
    CHECK(st, ps_operator_check_work_size(5) == 5 * sizeof(int32_t));
    CHECK(st, ps_operator_check_work_size(-1) == 0);
    CHECK(st, ps_operator_check_work_size(INT64_MAX) == SIZE_MAX);
    CHECK(st, ps_moment_work_size(5, 3) == 2 * 3 * sizeof(double));
    CHECK(st, ps_moment_work_size(INT64_MAX, INT64_MAX) == SIZE_MAX);
    ps_fft_plan *p = NULL;
    CHECK(st, ps_fft_plan_create(16, PS_FFT_REAL, &p) == PS_OK);
    const size_t fw = ps_fft_work_size(p);
    CHECK(st, fw > 0 && fw % sizeof(double) == 0);
    CHECK(st, ps_bspline_prefilter_fft_work_size(p) == fw + 3 * 9 * sizeof(double));
    ps_fft_plan_destroy(p);
    CHECK(st, ps_bspline_prefilter_fft_work_size(NULL) == 0);
}

/* The option and output structs: the documented defaults, the reserved
 * flags, the counts written, and nothing written on an argument error. */
static void test_build_structs(check_state *st)
{
    ps_build_options zero = {0}, init;
    memset(&init, 0x5a, sizeof init);
    CHECK(st, ps_build_options_init(&init) == PS_OK);
    CHECK(st, init.weights == PS_WEIGHTS_UNIFORM && init.boundary == PS_BOUNDARY_GRAPH);
    CHECK(st, init.vertices == NULL && init.fixed == NULL && init.flags == 0);
    CHECK(st, zero.weights == init.weights && zero.boundary == init.boundary);
    CHECK(st, zero.vertices == NULL && zero.fixed == NULL && zero.flags == 0);
    CHECK(st, ps_build_options_init(NULL) == PS_ENULL);
    /* {0}, init and NULL build the same operator */
    ps_faces f = {2, sq_fs, sq_fv, 0};
    op a, b, c;
    ps_build_output oa = outputs(&a, 32, 1), ob = outputs(&b, 32, 1), oc = outputs(&c, 32, 1);
    CHECK(st, ps_laplacian_from_faces(5, &f, &zero, wbuf, sizeof wbuf, &oa) == PS_OK);
    CHECK(st, ps_laplacian_from_faces(5, &f, &init, wbuf, sizeof wbuf, &ob) == PS_OK);
    CHECK(st, ps_laplacian_from_faces(5, &f, NULL, wbuf, sizeof wbuf, &oc) == PS_OK);
    CHECK(st, memcmp(a.rowptr, b.rowptr, 6 * sizeof(int64_t)) == 0);
    CHECK(st, memcmp(a.rowptr, c.rowptr, 6 * sizeof(int64_t)) == 0);
    CHECK(st, memcmp(a.col, c.col, 10 * sizeof(int32_t)) == 0);
    CHECK(st, memcmp(a.rowscale, c.rowscale, 5 * sizeof(double)) == 0);
    /* the counts: 10 entries, vertex 4 alone, equal weights in every row */
    CHECK(st, oa.nnz == 10 && oa.nnz == a.rowptr[5] && oa.nempty == 1 && oa.uniform == 1);
    CHECK(st, oc.nnz == 10 && oc.nempty == 1 && oc.uniform == 1);
    unsigned char fixed[5] = {1, 0, 0, 1, 0};
    ps_build_options fx = options(PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH, sq_v, fixed);
    oa = outputs(&a, 32, 1);
    CHECK(st, ps_laplacian_from_faces(5, &f, &fx, wbuf, sizeof wbuf, &oa) == PS_OK);
    CHECK(st, oa.nempty == 3 && oa.nnz == a.rowptr[5] && oa.uniform == 0);
    /* the reserved flags must be 0 */
    ps_build_options bad = zero;
    bad.flags = 1;
    oa = outputs(&a, 32, 1);
    a.rowptr[0] = -99;
    CHECK(st, ps_laplacian_from_faces(5, &f, &bad, wbuf, sizeof wbuf, &oa) == PS_EINVAL);
    CHECK(st, a.rowptr[0] == -99 && oa.nnz == -1 && oa.nempty == -1 && oa.uniform == -1);
    const int32_t e[] = {0, 1, 1, 2};
    CHECK(st, ps_laplacian_from_edges(5, 2, e, &bad, wbuf, sizeof wbuf, &oa) == PS_EINVAL);
    /* a failing build leaves the counts alone too */
    CHECK(st, ps_laplacian_from_faces(5, &f, NULL, wbuf, sizeof wbuf, NULL) == PS_ENULL);
    CHECK(st, ps_laplacian_from_edges(5, 2, e, NULL, wbuf, sizeof wbuf, NULL) == PS_ENULL);
    oa = outputs(&a, 3, 1); /* capacity 3 < 12 */
    CHECK(st, ps_laplacian_from_faces(5, &f, NULL, wbuf, sizeof wbuf, &oa) == PS_ECAPACITY);
    CHECK(st, oa.nnz == -1 && oa.nempty == -1 && oa.uniform == -1);
    oa = outputs(&a, 4, 1);
    CHECK(st, ps_laplacian_from_edges(5, 2, e, NULL, wbuf, sizeof wbuf, &oa) == PS_OK);
    CHECK(st, oa.nnz == 4 && oa.nempty == 2 && oa.uniform == 1);
}

static void test_from_faces_ok(check_state *st)
{
    op o;
    CHECK(st, build_sq(&o, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    CHECK(st, op_check(&o.K) == PS_OK);
    CHECK(st, o.rowptr[0] == 0 && o.rowptr[5] == 10 && o.uniform == 1);
    /* vertex 4 is no face's: empty row, zero diagonal, never moves */
    CHECK(st, o.rowptr[4] == o.rowptr[5] && o.diag[4] == 0.0 && o.mass[4] == 0.0);
    CHECK(st, o.bflag[0] == 1 && o.bflag[1] == 1 && o.bflag[4] == 0);
    for (int i = 0; i < 4; i++) {
        int64_t len = o.rowptr[i + 1] - o.rowptr[i];
        CHECK(st, o.diag[i] == 1.0 && o.mass[i] == (double)len);
        CHECK_CLOSE(st, o.rowscale[i], 1.0 / (double)len, 1e-16);
        for (int64_t k = o.rowptr[i]; k < o.rowptr[i + 1]; k++) {
            CHECK(st, o.col[k] != i && o.col[k] >= 0 && o.col[k] < 5);
            for (int64_t l = o.rowptr[i]; l < k; l++)
                CHECK(st, o.col[l] != o.col[k]); /* distinct */
        }
    }
    /* optional outputs may be NULL; the result is the same */
    op p;
    ps_faces f = {2, sq_fs, sq_fv, 0};
    ps_build_output out = outputs(&p, 32, 0);
    CHECK(st, ps_laplacian_from_faces(5, &f, NULL, wbuf, sizeof wbuf, &out) == PS_OK);
    CHECK(st, out.nnz == 10 && out.nempty == 1 && out.uniform == 1);
    CHECK(st, memcmp(p.rowptr, o.rowptr, sizeof o.rowptr[0] * 6) == 0);
    CHECK(st, memcmp(p.col, o.col, sizeof o.col[0] * 10) == 0); /* deterministic order */
    /* fixed flags and the FIXED rule empty rows */
    unsigned char fixed[5] = {0, 1, 0, 0, 0};
    CHECK(st, build_sq(&p, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, fixed) == PS_OK);
    CHECK(st, p.rowptr[2] == p.rowptr[1] && p.diag[1] == 0.0);
    CHECK(st, build_sq(&p, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_FIXED, NULL) == PS_OK);
    CHECK(st, p.rowptr[5] == 0); /* every vertex of the square is on the boundary */
    /* every weight rule on the square builds a valid operator with K 1 = 0 */
    const int rules[][2] = {{PS_WEIGHTS_UNIFORM, PS_BOUNDARY_MESHLAB},
                            {PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH},
                            {PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH}};
    for (int r = 0; r < 3; r++) {
        CHECK(st, build_sq(&p, rules[r][0], rules[r][1], NULL) == PS_OK);
        CHECK(st, op_check(&p.K) == PS_OK);
        double ones[5] = {1, 1, 1, 1, 1}, k1[5];
        CHECK(st, ps_matvec(&p.K, 1, ones, k1) == PS_OK);
        for (int i = 0; i < 5; i++)
            CHECK_CLOSE(st, k1[i], 0.0, 1e-15);
    }
    /* n = 0, no faces: a valid empty operator */
    ps_faces none = {0, NULL, NULL, 0};
    ps_build_output empty = {p.rowptr, NULL, NULL, 0, p.rowscale, p.diag, NULL, NULL, -1, -1, -1};
    CHECK(st, ps_laplacian_from_faces(0, &none, NULL, NULL, 0, &empty) == PS_OK);
    CHECK(st, p.rowptr[0] == 0 && empty.nnz == 0 && empty.nempty == 0 && empty.uniform == 1);
}

static void test_from_faces_errors(check_state *st)
{
    op o;
    ps_faces f = {2, sq_fs, sq_fv, 0};
    const size_t ws = sizeof wbuf;
    CHECK(st, faces_call(-1, &f, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call((int64_t)INT32_MAX + 1, &f, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call(5, &f, sq_v, 0, 0, -1, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call(5, &f, sq_v, -1, 0, 32, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call(5, &f, sq_v, 3, 0, 32, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call(5, &f, sq_v, 0, -1, 32, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call(5, &f, sq_v, 0, 3, 32, wbuf, ws, &o) == PS_EINVAL);
    CHECK(st, faces_call(5, &f, sq_v, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_MESHLAB, 32, wbuf, ws,
                         &o) == PS_EINVAL);
    CHECK(st, faces_call(5, NULL, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_ENULL);
    /* required outputs */
    ps_build_options uni = options(PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, sq_v, NULL);
    ps_build_options cot = options(PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, sq_v, NULL);
    ps_build_output out = outputs(&o, 32, 0);
    out.rowptr = NULL;
    CHECK(st, ps_laplacian_from_faces(5, &f, &uni, wbuf, ws, &out) == PS_ENULL);
    out = outputs(&o, 32, 0);
    out.col = NULL;
    CHECK(st, ps_laplacian_from_faces(5, &f, &uni, wbuf, ws, &out) == PS_ENULL);
    /* val may be NULL for uniform weights only */
    out = outputs(&o, 32, 0);
    out.val = NULL;
    CHECK(st, ps_laplacian_from_faces(5, &f, &cot, wbuf, ws, &out) == PS_ENULL);
    CHECK(st, ps_laplacian_from_faces(5, &f, &uni, wbuf, ws, &out) == PS_OK);
    out = outputs(&o, 32, 0);
    out.rowscale = NULL;
    CHECK(st, ps_laplacian_from_faces(5, &f, &uni, wbuf, ws, &out) == PS_ENULL);
    out = outputs(&o, 32, 0);
    out.diag = NULL;
    CHECK(st, ps_laplacian_from_faces(5, &f, &uni, wbuf, ws, &out) == PS_ENULL);
    CHECK(st, ps_laplacian_from_faces(5, &f, &uni, wbuf, ws, NULL) == PS_ENULL);
    /* capacity of the entries and of the scratch buffer */
    CHECK(st, faces_call(5, &f, sq_v, 0, 0, 11, wbuf, ws, &o) == PS_ECAPACITY);
    /* the one-thread minimum: n (2 int64 + int32) */
    CHECK(st, faces_call(5, &f, sq_v, 0, 0, 12, wbuf, 5 * 20 - 1, &o) == PS_ECAPACITY);
    CHECK(st, faces_call(5, &f, sq_v, 0, 0, 12, wbuf, 5 * 20, &o) == PS_OK);
    CHECK(st, faces_call(5, &f, sq_v, 0, 0, 12, NULL, ws, &o) == PS_ENULL);
    CHECK(st, faces_call(5, &f, sq_v, 0, 0, 12, wbuf, ps_laplacian_work_size(5), &o)
                  == PS_OK);
    /* geometry: needed by the geometric weights only, and finite */
    CHECK(st, faces_call(5, &f, NULL, PS_WEIGHTS_COTANGENT, 0, 32, wbuf, ws, &o) == PS_ENULL);
    CHECK(st, faces_call(5, &f, NULL, PS_WEIGHTS_INVERSE_LENGTH, 0, 32, wbuf, ws, &o)
                  == PS_ENULL);
    double v[15];
    memcpy(v, sq_v, sizeof v);
    v[13] = NAN; /* even on the unused vertex */
    CHECK(st, faces_call(5, &f, v, PS_WEIGHTS_COTANGENT, 0, 32, wbuf, ws, &o) == PS_ENONFINITE);
    v[13] = -INFINITY;
    CHECK(st, faces_call(5, &f, v, PS_WEIGHTS_INVERSE_LENGTH, 0, 32, wbuf, ws, &o)
                  == PS_ENONFINITE);
    CHECK(st, faces_call(5, &f, v, PS_WEIGHTS_UNIFORM, 0, 32, wbuf, ws, &o) == PS_OK);
    /* topology */
    const int64_t dec[] = {0, 4, 3, 6};
    const int32_t fv6[] = {0, 1, 2, 3, 1, 2};
    ps_faces fdec = {3, dec, fv6, 0};
    CHECK(st, faces_call(5, &fdec, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINVAL);
    const int64_t quad_fs[] = {0, 4};
    const int32_t quad_fv[] = {0, 1, 3, 2};
    ps_faces quad = {1, quad_fs, quad_fv, 0};
    CHECK(st, faces_call(5, &quad, sq_v, PS_WEIGHTS_COTANGENT, 0, 32, wbuf, ws, &o)
                  == PS_ENOTTRI);
    CHECK(st, faces_call(5, &quad, sq_v, PS_WEIGHTS_UNIFORM, 0, 32, wbuf, ws, &o) == PS_OK);
    int32_t badv[6];
    memcpy(badv, sq_fv, sizeof badv);
    ps_faces fb = {2, sq_fs, badv, 0};
    badv[4] = -1;
    CHECK(st, faces_call(5, &fb, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINDEX);
    badv[4] = 5;
    CHECK(st, faces_call(5, &fb, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINDEX);
    badv[4] = INT32_MAX;
    CHECK(st, faces_call(5, &fb, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINDEX);
    badv[4] = INT32_MIN;
    CHECK(st, faces_call(5, &fb, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINDEX);
    /* degenerate geometry */
    double same[15] = {0};
    CHECK(st, faces_call(5, &f, same, PS_WEIGHTS_INVERSE_LENGTH, 0, 32, wbuf, ws, &o)
                  == PS_EDEGENERATE);
    CHECK(st, faces_call(5, &f, same, PS_WEIGHTS_COTANGENT, 0, 32, wbuf, ws, &o)
                  == PS_EDEGENERATE);
    /* a sliver triangle (0, 1, 2): the angle at 0 is about d, at 1 obtuse,
     * so row 0's cotangents +-1/2 cancel to about d of their absolute sum */
    const int64_t tri_fs[] = {0, 3};
    const int32_t tri_fv[] = {0, 1, 2};
    ps_faces tri = {1, tri_fs, tri_fv, 0};
    const double d[2] = {1e-4, 1e-8};
    for (int a = 0; a < 2; a++) {
        double sliver[15] = {0, 0, 0, 1, 0, 0, 1 + d[a], d[a], 0};
        int err = faces_call(5, &tri, sliver, PS_WEIGHTS_COTANGENT, 0, 32, wbuf, ws, &o);
        if (a == 1) {
            CHECK(st, err == PS_EDEGENERATE); /* weights ~ 5e7: sum 1 only to ~1e-8 */
            continue;
        }
        CHECK(st, err == PS_OK); /* weights ~ 5e3, still summing to 1 */
        CHECK(st, o.rowptr[1] == 2 && o.diag[0] == 1.0);
        if (err == PS_OK && o.rowptr[1] == 2)
            CHECK(st, fabs(o.val[0] + o.val[1] - 1.0) < 1e-11 && fabs(o.val[0]) > 4e3);
    }
    /* an argument error writes no output */
    o.rowptr[0] = -99;
    CHECK(st, faces_call(5, &fb, sq_v, 0, 0, 32, wbuf, ws, &o) == PS_EINDEX);
    CHECK(st, o.rowptr[0] == -99);
}

static void test_from_edges(check_state *st)
{
    /* a path 0-1-2-3 with a duplicate and a self-edge, plus vertex 4 alone */
    const int32_t e[] = {0, 1, 1, 2, 2, 1, 2, 3, 3, 3};
    const double v[] = {0, 0, 0, 1, 0, 0, 3, 0, 0, 4, 0, 0, 9, 9, 9};
    op o;
    ps_build_options inv = options(PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH, v, NULL);
    ps_build_output out = outputs(&o, 10, 1);
    CHECK(st, ps_laplacian_from_edges(5, 5, e, &inv, wbuf, sizeof wbuf, &out) == PS_OK);
    CHECK(st, o.rowptr[5] == 6 && out.nnz == 6 && out.uniform == 0 && out.nempty == 1);
    const unsigned char *bflag = o.bflag;
    CHECK(st, bflag[0] == 1 && bflag[1] == 0 && bflag[3] == 1 && bflag[4] == 0);
    /* row 1: neighbours 0 (distance 1) and 2 (distance 2): weights 2/3, 1/3 */
    CHECK_CLOSE(st, o.val[o.rowptr[1]], 2.0 / 3.0, 1e-15);
    CHECK_CLOSE(st, o.val[o.rowptr[1] + 1], 1.0 / 3.0, 1e-15);
    ps_build_options fixed_ends = options(PS_WEIGHTS_UNIFORM, PS_BOUNDARY_FIXED, NULL, NULL);
    out = outputs(&o, 10, 0);
    CHECK(st, ps_laplacian_from_edges(5, 5, e, &fixed_ends, wbuf, sizeof wbuf, &out) == PS_OK);
    CHECK(st, o.rowptr[1] == 0 && o.rowptr[4] - o.rowptr[3] == 0); /* ends fixed */
    CHECK(st, out.nempty == 3);
    ps_build_output none = {o.rowptr, NULL, NULL, 0, o.rowscale, o.diag, NULL, NULL, 0, 0, 0};
    CHECK(st, ps_laplacian_from_edges(0, 0, NULL, NULL, NULL, 0, &none) == PS_OK);

    ps_build_options eo;
    ps_build_output eout;
#define EDGES(n, ne, edges, verts, w, b, cap, work, wsize)                    \
    (eo = options(w, b, verts, NULL), eout = outputs(&o, cap, 0),              \
     ps_laplacian_from_edges(n, ne, edges, &eo, work, wsize, &eout))
    const size_t ws = sizeof wbuf;
    CHECK(st, EDGES(-1, 5, e, v, 0, 0, 10, wbuf, ws) == PS_EINVAL);
    CHECK(st, EDGES(5, -1, e, v, 0, 0, 10, wbuf, ws) == PS_EINVAL);
    CHECK(st, EDGES(5, 5, e, v, PS_WEIGHTS_COTANGENT, 0, 10, wbuf, ws) == PS_EINVAL);
    CHECK(st, EDGES(5, 5, e, v, 0, PS_BOUNDARY_MESHLAB, 10, wbuf, ws) == PS_EINVAL);
    CHECK(st, EDGES(5, 5, e, v, 7, 0, 10, wbuf, ws) == PS_EINVAL);
    CHECK(st, EDGES(5, 5, e, v, 0, 9, 10, wbuf, ws) == PS_EINVAL);
    CHECK(st, EDGES(5, 5, NULL, v, 0, 0, 10, wbuf, ws) == PS_ENULL);
    CHECK(st, EDGES(5, 5, e, v, 0, 0, 9, wbuf, ws) == PS_ECAPACITY);
    CHECK(st, EDGES(5, 5, e, NULL, PS_WEIGHTS_INVERSE_LENGTH, 0, 10, wbuf, ws) == PS_ENULL);
    CHECK(st, EDGES(5, 5, e, v, 0, 0, 10, wbuf, 8) == PS_ECAPACITY);
    CHECK(st, EDGES(5, 5, e, v, 0, 0, 10, NULL, ws) == PS_ENULL);
    double vn[15];
    memcpy(vn, v, sizeof vn);
    vn[7] = NAN;
    CHECK(st, EDGES(5, 5, e, vn, PS_WEIGHTS_INVERSE_LENGTH, 0, 10, wbuf, ws) == PS_ENONFINITE);
    vn[7] = 0.0;
    memcpy(vn + 3, vn, 3 * sizeof(double)); /* vertex 1 on vertex 0 */
    CHECK(st, EDGES(5, 5, e, vn, PS_WEIGHTS_INVERSE_LENGTH, 0, 10, wbuf, ws) == PS_EDEGENERATE);
    int32_t eb[10];
    memcpy(eb, e, sizeof eb);
    eb[3] = 5;
    CHECK(st, EDGES(5, 5, eb, v, 0, 0, 10, wbuf, ws) == PS_EINDEX);
    eb[3] = -2;
    CHECK(st, EDGES(5, 5, eb, v, 0, 0, 10, wbuf, ws) == PS_EINDEX);
#undef EDGES
}

static void test_operator_check(check_state *st)
{
    op o;
    CHECK(st, build_sq(&o, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    CHECK(st, op_check(NULL) == PS_ENULL);
    ps_operator K = o.K;
    CHECK(st, op_check(&K) == PS_OK);
    K.n = -1;
    CHECK(st, op_check(&K) == PS_EINVAL);
    K.n = (int64_t)INT32_MAX + 1;
    CHECK(st, op_check(&K) == PS_EINVAL);
    K = o.K; K.rowptr = NULL;
    CHECK(st, op_check(&K) == PS_ENULL);
    K = o.K; K.diag = NULL;
    CHECK(st, op_check(&K) == PS_ENULL);
    K = o.K; K.val = NULL; K.rowscale = NULL;
    CHECK(st, op_check(&K) == PS_ENULL);
    K = o.K; K.col = NULL;
    CHECK(st, op_check(&K) == PS_ENULL);
    int64_t rp[6];
    memcpy(rp, o.rowptr, sizeof rp);
    K = o.K; K.rowptr = rp;
    rp[0] = 1;
    CHECK(st, op_check(&K) == PS_EINVAL);
    rp[0] = 0; rp[2] = rp[1] - 1;
    CHECK(st, op_check(&K) == PS_EINVAL);
    int32_t col[32];
    double val[32], diag[5], rs[5];
    memcpy(col, o.col, sizeof col);
    memcpy(val, o.val, sizeof val);
    memcpy(diag, o.diag, sizeof diag);
    memcpy(rs, o.rowscale, sizeof rs);
    K = o.K; K.col = col;
    col[3] = 5;
    CHECK(st, op_check(&K) == PS_EINDEX);
    col[3] = -1;
    CHECK(st, op_check(&K) == PS_EINDEX);
    K = o.K; K.val = val;
    val[2] = NAN;
    CHECK(st, op_check(&K) == PS_ENONFINITE);
    K = o.K; K.diag = diag;
    diag[4] = INFINITY;
    CHECK(st, op_check(&K) == PS_ENONFINITE);
    K = o.K; K.val = NULL; K.rowscale = rs;
    CHECK(st, op_check(&K) == PS_OK);
    rs[1] = NAN;
    CHECK(st, op_check(&K) == PS_ENONFINITE);
    /* the empty operator */
    int64_t zero = 0;
    ps_operator E = {0, &zero, NULL, NULL, diag, diag};
    CHECK(st, op_check(&E) == PS_OK);
    CHECK(st, ps_operator_check(&E, NULL, 0) == PS_OK); /* no scratch needed */
    /* the scratch: n int32 markers, checked before anything is read */
    int32_t marks[5];
    K = o.K;
    CHECK(st, ps_operator_check(&K, marks, sizeof marks) == PS_OK);
    CHECK(st, ps_operator_check(&K, marks, sizeof marks - 1) == PS_ECAPACITY);
    CHECK(st, ps_operator_check(&K, NULL, sizeof marks) == PS_ENULL);
    CHECK(st, ps_operator_check(&K, marks, ps_operator_check_work_size(5)) == PS_OK);
    /* the columns of a row are distinct and differ from the row */
    memcpy(col, o.col, sizeof col);
    K = o.K; K.col = col;
    col[o.rowptr[1] + 1] = col[o.rowptr[1]]; /* row 1 names a column twice */
    CHECK(st, op_check(&K) == PS_EINVAL);
    memcpy(col, o.col, sizeof col);
    col[o.rowptr[2]] = 2; /* row 2 names itself */
    CHECK(st, op_check(&K) == PS_EINVAL);
    /* a column repeated in another row is fine; so are unsorted rows */
    memcpy(col, o.col, sizeof col);
    const int64_t r0 = o.rowptr[0], len0 = o.rowptr[1] - o.rowptr[0];
    CHECK(st, len0 == 2);
    col[r0] = o.col[r0 + 1];
    col[r0 + 1] = o.col[r0];
    CHECK(st, op_check(&K) == PS_OK);
    /* a repeat in the last row and in a long row */
    enum { N = 300 };
    static int64_t rp_long[N + 1];
    static int32_t col_long[N];
    static double dg_long[N], rs_long[N];
    static int32_t marks_long[N];
    rp_long[0] = 0;
    for (int r = 0; r < N; r++) {
        rp_long[r + 1] = r == N - 1 ? N - 1 : 0; /* everything in the last row */
        dg_long[r] = 0.0;
        rs_long[r] = 0.0;
    }
    for (int k = 0; k < N - 1; k++)
        col_long[k] = (int32_t)((k * 7) % (N - 1)); /* 0 .. N-2, scrambled */
    ps_operator L = {N, rp_long, col_long, NULL, rs_long, dg_long};
    CHECK(st, ps_operator_check(&L, marks_long, sizeof marks_long) == PS_OK);
    col_long[N - 2] = col_long[0];
    CHECK(st, ps_operator_check(&L, marks_long, sizeof marks_long) == PS_EINVAL);
    col_long[N - 2] = N - 1; /* the row itself */
    CHECK(st, ps_operator_check(&L, marks_long, sizeof marks_long) == PS_EINVAL);
}

/* ------------------------------------------------------------- apply */

static void dense_apply(const ps_operator *K, int64_t d, const double *x, double *y)
{
    for (int64_t i = 0; i < K->n; i++)
        for (int64_t c = 0; c < d; c++) {
            double s = K->diag[i] * x[i * d + c];
            for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++)
                s -= (K->val ? K->val[k] : K->rowscale[i]) * x[K->col[k] * d + c];
            y[i * d + c] = s;
        }
}

static void fill(double *x, int64_t count, double seed)
{
    for (int64_t k = 0; k < count; k++)
        x[k] = sin(seed + 1.7 * (double)k) * 3.0;
}

static void test_matvec(check_state *st)
{
    op o;
    CHECK(st, build_sq(&o, PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    enum { D = 11 }; /* wider than the kernels' column block */
    double x[5 * D], y[5 * D], r[5 * D], x0[5 * D];
    fill(x, 5 * D, 0.3);
    memcpy(x0, x, sizeof x);
    CHECK(st, ps_matvec(&o.K, D, x, y) == PS_OK);
    dense_apply(&o.K, D, x, r);
    for (int k = 0; k < 5 * D; k++)
        CHECK_CLOSE(st, y[k], r[k], 1e-14);
    CHECK(st, memcmp(x, x0, sizeof x) == 0);
    CHECK(st, ps_matvec(NULL, D, x, y) == PS_ENULL);
    CHECK(st, ps_matvec(&o.K, D, NULL, y) == PS_ENULL);
    CHECK(st, ps_matvec(&o.K, D, x, NULL) == PS_ENULL);
    CHECK(st, ps_matvec(&o.K, 0, x, y) == PS_EINVAL);
    CHECK(st, ps_matvec(&o.K, -3, x, y) == PS_EINVAL);
    CHECK(st, ps_matvec(&o.K, D, x, x) == PS_EINVAL);
    CHECK(st, ps_matvec(&o.K, INT64_MAX / 2, x, y) == PS_EINVAL); /* n * d overflows */
    ps_operator K = o.K;
    K.n = -1;
    CHECK(st, ps_matvec(&K, D, x, y) == PS_EINVAL);
    K = o.K; K.rowptr = NULL;
    CHECK(st, ps_matvec(&K, D, x, y) == PS_ENULL);
    K = o.K; K.diag = NULL;
    CHECK(st, ps_matvec(&K, D, x, y) == PS_ENULL);
    K = o.K; K.col = NULL;
    CHECK(st, ps_matvec(&K, D, x, y) == PS_ENULL);
    K = o.K; K.val = NULL; K.rowscale = NULL;
    CHECK(st, ps_matvec(&K, D, x, y) == PS_ENULL);
}

typedef struct progress_log {
    int calls, stop_at;
    int64_t last_done, total;
    int monotone;
} progress_log;

static int log_progress(void *ctx, int64_t done, int64_t total)
{
    progress_log *p = ctx;
    p->calls++;
    if (done <= p->last_done)
        p->monotone = 0;
    p->last_done = done;
    p->total = total;
    return p->stop_at > 0 && p->calls >= p->stop_at;
}

/* The four filter kernels behind one signature, for double signals
 * (float ones are converted inside). */
typedef int (*filter_fn)(const ps_operator *, int64_t, int64_t, const double *, double,
                         const double *, double *, double *, ps_progress_fn, void *,
                         int64_t);

static int product64(const ps_operator *K, int64_t d, int64_t m, const double *c,
                     double alpha, const double *x, double *y, double *w,
                     ps_progress_fn p, void *ctx, int64_t chunk)
{
    (void)alpha;
    return ps_filter_product(K, d, m, c, x, y, w, p, ctx, chunk);
}

static int cheb64(const ps_operator *K, int64_t d, int64_t m, const double *c,
                  double alpha, const double *x, double *y, double *w,
                  ps_progress_fn p, void *ctx, int64_t chunk)
{
    return ps_filter_chebyshev(K, d, m, c, alpha, x, y, w, p, ctx, chunk);
}

/* float twins: x, y, work reinterpreted as float buffers (they are large
 * enough); the test compares them to the double results separately. */
static int product32(const ps_operator *K, int64_t d, int64_t m, const double *c,
                     double alpha, const double *x, double *y, double *w,
                     ps_progress_fn p, void *ctx, int64_t chunk)
{
    (void)alpha;
    return ps_filter_product_f32(K, d, m, c, (const float *)(const void *)x,
                                 (float *)(void *)y, (float *)(void *)w, p, ctx, chunk);
}

static int cheb32(const ps_operator *K, int64_t d, int64_t m, const double *c,
                  double alpha, const double *x, double *y, double *w,
                  ps_progress_fn p, void *ctx, int64_t chunk)
{
    return ps_filter_chebyshev_f32(K, d, m, c, alpha, (const float *)(const void *)x,
                                   (float *)(void *)y, (float *)(void *)w, p, ctx, chunk);
}

/* Error paths shared by the four kernels; `is_cheb` kernels read m + 1
 * coefficients and alpha. */
static void filter_errors(check_state *st, filter_fn f, int is_cheb)
{
    op o;
    CHECK(st, build_sq(&o, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    double x[15], y[15], w[30], c[4] = {0.5, 0.3, 0.2, 0.1};
    fill(x, 15, 1.0);
    const double a = 1.0;
    CHECK(st, f(NULL, 3, 3, c, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    CHECK(st, f(&o.K, 3, 3, c, a, NULL, y, w, NULL, NULL, 0) == PS_ENULL);
    CHECK(st, f(&o.K, 3, 3, c, a, x, NULL, w, NULL, NULL, 0) == PS_ENULL);
    CHECK(st, f(&o.K, 3, 3, NULL, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    CHECK(st, f(&o.K, 3, 3, c, a, x, y, NULL, NULL, NULL, 0) == PS_ENULL);
    CHECK(st, f(&o.K, 0, 3, c, a, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, f(&o.K, -1, 3, c, a, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, f(&o.K, 3, -1, c, a, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    CHECK(st, f(&o.K, INT64_MAX / 4, 3, c, a, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    ps_operator K = o.K;
    K.n = -2;
    CHECK(st, f(&K, 3, 3, c, a, x, y, w, NULL, NULL, 0) == PS_EINVAL);
    K = o.K; K.rowptr = NULL;
    CHECK(st, f(&K, 3, 3, c, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    K = o.K; K.diag = NULL;
    CHECK(st, f(&K, 3, 3, c, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    K = o.K; K.col = NULL;
    CHECK(st, f(&K, 3, 3, c, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    K = o.K; K.val = NULL; K.rowscale = NULL;
    CHECK(st, f(&K, 3, 3, c, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    /* a non-finite coefficient anywhere, including the last one read */
    double cn[4];
    for (int j = 0; j < (is_cheb ? 4 : 3); j++) {
        memcpy(cn, c, sizeof cn);
        cn[j] = j % 2 ? INFINITY : NAN;
        CHECK(st, f(&o.K, 3, 3, cn, a, x, y, w, NULL, NULL, 0) == PS_ENONFINITE);
    }
    if (is_cheb) {
        CHECK(st, f(&o.K, 3, 3, c, NAN, x, y, w, NULL, NULL, 0) == PS_ENONFINITE);
        CHECK(st, f(&o.K, 3, 3, c, INFINITY, x, y, w, NULL, NULL, 0) == PS_ENONFINITE);
    }
    /* an argument error leaves y as it was */
    for (int k = 0; k < 15; k++)
        y[k] = -5.0;
    CHECK(st, f(&o.K, 3, 3, NULL, a, x, y, w, NULL, NULL, 0) == PS_ENULL);
    int untouched = 1;
    for (int k = 0; k < 15; k++)
        untouched &= y[k] == -5.0;
    CHECK(st, untouched);
    /* zero work needs no scratch: product with no factor copies x,
     * Chebyshev of degree 0 scales by c0 */
    CHECK(st, f(&o.K, 3, 0, c, a, x, y, NULL, NULL, NULL, 0) == PS_OK);
    /* progress: monotone, ends at total, and cancels */
    progress_log p = {0, 0, 0, 0, 1};
    CHECK(st, f(&o.K, 3, 3, c, a, x, y, w, log_progress, &p, 1) == PS_OK);
    CHECK(st, p.calls >= 1 && p.monotone && p.last_done == 3 && p.total == 3);
    progress_log q = {0, 1, 0, 0, 1};
    CHECK(st, f(&o.K, 3, 3, c, a, x, y, w, log_progress, &q, 1) == PS_ECANCELLED);
    CHECK(st, q.calls == 1);
    progress_log r = {0, 0, 0, 0, 1};
    CHECK(st, f(&o.K, 3, 3, c, a, x, y, w, log_progress, &r, 0) == PS_OK && r.calls == 0);
    CHECK(st, f(&o.K, 3, 3, c, a, x, y, w, NULL, &r, 1) == PS_OK);
}

static void test_filters(check_state *st)
{
    filter_errors(st, product64, 0);
    filter_errors(st, cheb64, 1);
    filter_errors(st, product32, 0);
    filter_errors(st, cheb32, 1);

    op o;
    CHECK(st, build_sq(&o, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, NULL) == PS_OK);
    enum { D = 10, N = 5 * D };
    double x[N], x0[N], y[N], y2[N], ref[N], t[N], w[2 * N];
    fill(x, N, 2.0);
    memcpy(x0, x, sizeof x);
    /* product: reference by repeated dense mat-vecs */
    const double s[5] = {0.6, -0.64, 0.6, -0.64, 0.3};
    for (int m = 0; m <= 5; m++) {
        memcpy(ref, x, sizeof x);
        for (int j = 0; j < m; j++) {
            dense_apply(&o.K, D, ref, t);
            for (int k = 0; k < N; k++)
                ref[k] -= s[j] * t[k];
        }
        CHECK(st, ps_filter_product(&o.K, D, m, s, x, y, w, NULL, NULL, 0) == PS_OK);
        CHECK(st, memcmp(x, x0, sizeof x) == 0); /* x is read only */
        double err = 0;
        for (int k = 0; k < N; k++)
            err = fmax(err, fabs(y[k] - ref[k]));
        CHECK(st, err < 1e-13);
        memcpy(y2, x, sizeof x); /* in place: the same bits */
        CHECK(st, ps_filter_product(&o.K, D, m, s, y2, y2, w, NULL, NULL, 0) == PS_OK);
        CHECK(st, memcmp(y, y2, sizeof y) == 0);
    }
    /* Chebyshev: reference by the explicit recurrence on dense products */
    const double c[5] = {0.4, 0.3, 0.2, 0.07, 0.03};
    const double alpha = 0.8;
    for (int m = 0; m <= 4; m++) {
        double t0[N], t1[N], t2[N];
        memcpy(t0, x, sizeof x);
        for (int k = 0; k < N; k++)
            ref[k] = c[0] * t0[k];
        if (m >= 1) {
            dense_apply(&o.K, D, t0, t);
            for (int k = 0; k < N; k++) {
                t1[k] = t0[k] - alpha * t[k];
                ref[k] += c[1] * t1[k];
            }
        }
        for (int j = 2; j <= m; j++) {
            dense_apply(&o.K, D, t1, t);
            for (int k = 0; k < N; k++) {
                t2[k] = 2.0 * (t1[k] - alpha * t[k]) - t0[k];
                ref[k] += c[j] * t2[k];
            }
            memcpy(t0, t1, sizeof t0);
            memcpy(t1, t2, sizeof t1);
        }
        CHECK(st, ps_filter_chebyshev(&o.K, D, m, c, alpha, x, y, w, NULL, NULL, 0) == PS_OK);
        CHECK(st, memcmp(x, x0, sizeof x) == 0);
        double err = 0;
        for (int k = 0; k < N; k++)
            err = fmax(err, fabs(y[k] - ref[k]));
        CHECK(st, err < 1e-13);
        memcpy(y2, x, sizeof x);
        CHECK(st, ps_filter_chebyshev(&o.K, D, m, c, alpha, y2, y2, w, NULL, NULL, 0) == PS_OK);
        CHECK(st, memcmp(y, y2, sizeof y) == 0);
        /* float32 twin: same result to single precision, input untouched */
        float xf[N], xf0[N], yf[N], wf[2 * N];
        for (int k = 0; k < N; k++)
            xf[k] = (float)x[k];
        memcpy(xf0, xf, sizeof xf);
        CHECK(st, ps_filter_chebyshev_f32(&o.K, D, m, c, alpha, xf, yf, wf, NULL, NULL, 0)
                      == PS_OK);
        CHECK(st, memcmp(xf, xf0, sizeof xf) == 0);
        err = 0;
        for (int k = 0; k < N; k++)
            err = fmax(err, fabs((double)yf[k] - ref[k]));
        CHECK(st, err < 1e-5);
        CHECK(st, ps_filter_product_f32(&o.K, D, 3, s, xf, yf, wf, NULL, NULL, 0) == PS_OK);
        CHECK(st, ps_filter_product_f32(&o.K, D, 3, s, xf, xf, wf, NULL, NULL, 0) == PS_OK);
        CHECK(st, memcmp(xf, yf, sizeof xf) == 0);
    }
    /* empty operator: nothing to do, success */
    int64_t zero = 0;
    double dz = 0;
    ps_operator E = {0, &zero, NULL, NULL, &dz, &dz};
    CHECK(st, ps_filter_chebyshev(&E, 3, 4, c, 1.0, x, y, w, NULL, NULL, 0) == PS_OK);
    CHECK(st, ps_filter_product(&E, 3, 4, s, x, y, w, NULL, NULL, 0) == PS_OK);
    CHECK(st, ps_matvec(&E, 3, x, y) == PS_OK);
}


/* A windowed (Hamming) Fourier low-pass of the given degree, scaled to
 * f(0) = sum c = 1 as ps_smooth scales it: the sum is 1 only to rounding. */
static void lowpass(int64_t degree, double *c)
{
    const double pi = 3.14159265358979323846, theta = acos(1.0 - 2.0 * 0.1 / 2.0);
    double dc = 0.0;
    for (int64_t j = 0; j <= degree; j++) {
        const double w = 0.54 + 0.46 * cos((double)j * pi / (double)(degree + 1));
        c[j] = w * (j == 0 ? theta / pi : 2.0 * sin((double)j * theta) / ((double)j * pi));
        dc += c[j];
    }
    for (int64_t j = 0; j <= degree; j++)
        c[j] /= dc;
}

/* What the Chebyshev recurrence gives an empty row without the exact
 * rule: T_j(1) x = x, summed as c_0 x + c_1 x + ... (double and float). */
static double running_sum(int64_t degree, const double *c, double x)
{
    if (degree == 0)
        return c[0] * x;
    double acc = c[0] * x + c[1] * x;
    for (int64_t j = 2; j <= degree; j++)
        acc = acc + c[j] * x;
    return acc;
}

static float running_sum_f(int64_t degree, const double *c, float x)
{
    if (degree == 0)
        return (float)(c[0] * x);
    float acc = (float)(c[0] * x + c[1] * (double)x);
    for (int64_t j = 2; j <= degree; j++)
        acc = (float)(acc + c[j] * (double)x);
    return acc;
}

/*
 * Rows with no neighbours -- vertex 4, which no face uses, vertex 1, fixed,
 * and with the FIXED rule every vertex of the square -- keep the bits of the
 * input through the product filter and through a Chebyshev filter with
 * f(0) = 1, in double and float, for every signal width (the kernels' d = 3
 * and column-block paths), in place and out of place, -0.0 included.  A
 * series with f(0) != 1 gives them the computed f(0) x_i.  The test first
 * shows that the plain recurrence would not have been exact here.
 */
static void test_empty_rows_exact(check_state *st)
{
    enum { DEG = 20, MAXD = 33, N = 5 };
    static const double special[] = {0.1, -0.0, 0.7, 1e-300, -2.5e7, 0.3, 123.456, -1.0 / 3.0};
    const int ns = (int)(sizeof special / sizeof special[0]);
    double c[DEG + 1], c_off[DEG + 1];
    lowpass(DEG, c);
    for (int j = 0; j <= DEG; j++)
        c_off[j] = c[j] * (1.0 + 1e-9); /* f(0) = 1 + 1e-9: not kept */
    int naive_moves = 0, naive_moves_f = 0;
    for (int k = 0; k < ns; k++) {
        naive_moves |= memcmp(&(double){running_sum(DEG, c, special[k])}, &special[k],
                              sizeof(double)) != 0;
        const float xf = (float)special[k];
        naive_moves_f |= memcmp(&(float){running_sum_f(DEG, c, xf)}, &xf, sizeof(float)) != 0;
    }
    CHECK(st, naive_moves && naive_moves_f); /* the plain sums miss x by an ulp */

    const double s[8] = {0.5, -0.53, 0.5, -0.53, 0.5, -0.53, 0.5, -0.53};
    const int64_t degrees[] = {0, 1, 2, DEG}, steps[] = {0, 1, 7, 8};
    const int64_t widths[] = {1, 2, 3, 4, 5, 11, 33};
    unsigned char fixed[N] = {0, 1, 0, 0, 0};
    for (int rule = 0; rule < 3; rule++) {
        op o;
        const int weights = rule == 1 ? PS_WEIGHTS_COTANGENT : PS_WEIGHTS_UNIFORM;
        const int boundary = rule == 2 ? PS_BOUNDARY_FIXED : PS_BOUNDARY_GRAPH;
        CHECK(st, build_sq(&o, weights, boundary, rule == 2 ? NULL : fixed) == PS_OK);
        if (rule == 0)
            o.K.val = NULL; /* uniform: rowscale only */
        int empty[N];
        for (int i = 0; i < N; i++)
            empty[i] = o.rowptr[i] == o.rowptr[i + 1];
        CHECK(st, empty[1] && empty[4] && !empty[0] == (rule != 2));
        for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            const int64_t d = widths[wi], nd = N * d;
            double x[N * MAXD], y[N * MAXD], z[N * MAXD], w[2 * N * MAXD];
            float xf[N * MAXD], yf[N * MAXD], zf[N * MAXD], wf[2 * N * MAXD];
            fill(x, nd, 0.1 * (double)d);
            for (int64_t k = 0; k < nd; k++)
                if (empty[k / d])
                    x[k] = special[k % ns];
            for (int64_t k = 0; k < nd; k++)
                xf[k] = (float)x[k];
            for (int t = 0; t < 4; t++) {
                /* product: nsteps factors; Chebyshev: degree with f(0) = 1 */
                int ok = 1, okf = 1, same = 1, samef = 1;
                for (int kind = 0; kind < 2; kind++) {
                    if (kind == 0) {
                        ok &= ps_filter_product(&o.K, d, steps[t], s, x, y, w, NULL, NULL, 0) == 0;
                        memcpy(z, x, (size_t)nd * sizeof(double));
                        ok &= ps_filter_product(&o.K, d, steps[t], s, z, z, w, NULL, NULL, 0) == 0;
                        okf &= ps_filter_product_f32(&o.K, d, steps[t], s, xf, yf, wf, NULL, NULL,
                                                     0) == 0;
                        memcpy(zf, xf, (size_t)nd * sizeof(float));
                        okf &= ps_filter_product_f32(&o.K, d, steps[t], s, zf, zf, wf, NULL, NULL,
                                                     0) == 0;
                    } else {
                        double cd[DEG + 1];
                        memcpy(cd, c, sizeof cd);
                        if (degrees[t] < DEG) { /* a shorter series, renormalised */
                            double sum = 0.0;
                            for (int64_t j = 0; j <= degrees[t]; j++)
                                sum += cd[j];
                            for (int64_t j = 0; j <= degrees[t]; j++)
                                cd[j] /= sum;
                        }
                        ok &= ps_filter_chebyshev(&o.K, d, degrees[t], cd, 0.9, x, y, w, NULL,
                                                  NULL, 0) == 0;
                        memcpy(z, x, (size_t)nd * sizeof(double));
                        ok &= ps_filter_chebyshev(&o.K, d, degrees[t], cd, 0.9, z, z, w, NULL,
                                                  NULL, 0) == 0;
                        okf &= ps_filter_chebyshev_f32(&o.K, d, degrees[t], cd, 0.9, xf, yf, wf,
                                                       NULL, NULL, 0) == 0;
                        memcpy(zf, xf, (size_t)nd * sizeof(float));
                        okf &= ps_filter_chebyshev_f32(&o.K, d, degrees[t], cd, 0.9, zf, zf, wf,
                                                       NULL, NULL, 0) == 0;
                    }
                    CHECK(st, ok && okf);
                    same &= memcmp(y, z, (size_t)nd * sizeof(double)) == 0;
                    samef &= memcmp(yf, zf, (size_t)nd * sizeof(float)) == 0;
                    int exact = 1, exactf = 1, moved = 0;
                    for (int i = 0; i < N; i++) {
                        if (empty[i]) {
                            exact &= memcmp(y + i * d, x + i * d, (size_t)d * sizeof(double)) == 0;
                            exactf &= memcmp(yf + i * d, xf + i * d, (size_t)d * sizeof(float)) == 0;
                        } else {
                            for (int64_t k = 0; k < d; k++)
                                moved |= y[i * d + k] != x[i * d + k];
                        }
                    }
                    CHECK(st, exact && exactf);
                    /* the other rows were smoothed (one factor or degree at least) */
                    CHECK(st, moved || rule == 2 || (kind == 0 ? steps[t] : degrees[t]) == 0);
                }
                CHECK(st, same && samef);
            }
            /* f(0) = 1 + 1e-9: the empty rows get the computed f(0) x_i */
            CHECK(st, ps_filter_chebyshev(&o.K, d, DEG, c_off, 0.9, x, y, w, NULL, NULL, 0) == 0);
            CHECK(st, ps_filter_chebyshev_f32(&o.K, d, DEG, c_off, 0.9, xf, yf, wf, NULL, NULL,
                                              0) == 0);
            int computed = 1, computedf = 1;
            for (int64_t k = 0; k < nd; k++)
                if (empty[k / d] && x[k] != 0.0) { /* the sign of a zero is not kept */
                    const double r = running_sum(DEG, c_off, x[k]);
                    const float rf = running_sum_f(DEG, c_off, xf[k]);
                    computed &= memcmp(&y[k], &r, sizeof r) == 0;
                    computedf &= memcmp(&yf[k], &rf, sizeof rf) == 0;
                }
            CHECK(st, computed && computedf);
            /* degree 0: c_0 = 1 + 1e-13 counts as 1, c_0 = 0.5 does not */
            const double one[1] = {1.0 + 1e-13}, half[1] = {0.5};
            CHECK(st, ps_filter_chebyshev(&o.K, d, 0, one, 0.9, x, y, NULL, NULL, NULL, 0) == 0);
            int kept = 1, scaled = 1;
            for (int64_t k = 0; k < nd; k++)
                kept &= empty[k / d] ? memcmp(&y[k], &x[k], sizeof(double)) == 0
                                     : y[k] == one[0] * x[k];
            CHECK(st, ps_filter_chebyshev(&o.K, d, 0, half, 0.9, x, y, NULL, NULL, NULL, 0) == 0);
            for (int64_t k = 0; k < nd; k++)
                scaled &= y[k] == 0.5 * x[k];
            CHECK(st, kept && scaled);
        }
    }
}

/* ps_round_to_float: round to nearest float, ties to even, back to double. */
static void test_round_to_float(check_state *st)
{
    const double x[] = {0.5, -0.53, 0.1, -0.0, 1e-50, 1e-40, 1.0 + 0x1p-24, 1.0 + 0x3p-24,
                        FLT_MAX, -(FLT_MAX + 0x1p102), 0x1.fffffefffffffp127};
    const double want[] = {0.5, (double)-0.53f, (double)0.1f, -0.0, 0.0, (double)1e-40f, 1.0,
                           1.0 + 0x1p-22, FLT_MAX, -FLT_MAX, FLT_MAX};
    enum { K = sizeof x / sizeof x[0] };
    double y[K];
    CHECK(st, ps_round_to_float(K, x, y) == PS_OK);
    for (int k = 0; k < K; k++)
        CHECK(st, memcmp(&y[k], &want[k], sizeof(double)) == 0);
    CHECK(st, y[1] != -0.53 && signbit(y[3]));
    /* in place, and the float rounding of a float is itself */
    double z[K];
    memcpy(z, x, sizeof z);
    CHECK(st, ps_round_to_float(K, z, z) == PS_OK && memcmp(z, y, sizeof z) == 0);
    CHECK(st, ps_round_to_float(K, y, z) == PS_OK && memcmp(z, y, sizeof z) == 0);
    /* values that are or become infinite: an error, nothing written */
    const double bad[] = {NAN, INFINITY, -INFINITY, FLT_MAX + 0x1p103, -0x1p200, DBL_MAX};
    for (int b = 0; b < 6; b++) {
        double in[3] = {0.25, bad[b], 0.75}, out[3] = {-7, -7, -7};
        CHECK(st, ps_round_to_float(3, in, out) == PS_ENONFINITE);
        CHECK(st, out[0] == -7 && out[1] == -7 && out[2] == -7);
    }
    CHECK(st, ps_round_to_float(-1, x, y) == PS_EINVAL);
    CHECK(st, ps_round_to_float(1, NULL, y) == PS_ENULL);
    CHECK(st, ps_round_to_float(1, x, NULL) == PS_ENULL);
    CHECK(st, ps_round_to_float(0, NULL, NULL) == PS_OK);
}

/* ps_set_num_threads / ps_get_num_threads, and bitwise equal results for 1
 * and 2 threads on an operator past PS_PARALLEL_ROWS (a path graph). */
static void test_threads(check_state *st)
{
    const int before = ps_get_num_threads();
    CHECK(st, before >= 1);
    CHECK(st, ps_set_num_threads(0) == PS_EINVAL && ps_set_num_threads(-3) == PS_EINVAL);
    CHECK(st, ps_get_num_threads() == before);
    CHECK(st, ps_set_num_threads(2) == PS_OK);
    /* 2 with a library built with OpenMP, else 1: the test program's own
     * flags (a CMake test target may be compiled without -fopenmp) do not
     * say which, so ask the library for a third count as well */
    const int two = ps_get_num_threads();
    CHECK(st, ps_set_num_threads(3) == PS_OK);
    const int three = ps_get_num_threads();
    CHECK(st, (two == 2 && three == 3) || (two == 1 && three == 1));
    CHECK(st, ps_set_num_threads(2) == PS_OK);
    const int64_t n = PS_PARALLEL_ROWS + 1000, ne = n - 1;
    int32_t *e = malloc(sizeof(int32_t) * (size_t)(2 * ne));
    int64_t *rowptr = malloc(sizeof(int64_t) * (size_t)(n + 1));
    int32_t *col = malloc(sizeof(int32_t) * (size_t)(2 * ne));
    double *rs = malloc(sizeof(double) * (size_t)n), *diag = malloc(sizeof(double) * (size_t)n);
    double *x = malloc(sizeof(double) * (size_t)(3 * n)), *y1 = malloc(sizeof(double) * (size_t)(3 * n));
    double *y2 = malloc(sizeof(double) * (size_t)(3 * n)), *w = malloc(sizeof(double) * (size_t)(6 * n));
    void *bw = malloc(ps_laplacian_work_size(n));
    CHECK(st, e && rowptr && col && rs && diag && x && y1 && y2 && w && bw);
    if (e && rowptr && col && rs && diag && x && y1 && y2 && w && bw) {
        for (int64_t k = 0; k < ne; k++) {
            e[2 * k] = (int32_t)k;
            e[2 * k + 1] = (int32_t)(k + 1);
        }
        for (int64_t k = 0; k < 3 * n; k++)
            x[k] = sin(0.37 * (double)k) + 0.01 * (double)(k % 17);
        ps_build_output out = {rowptr, col, NULL, 2 * ne, rs, diag, NULL, NULL, 0, 0, 0};
        CHECK(st, ps_laplacian_from_edges(n, ne, e, NULL, bw, ps_laplacian_work_size(n), &out)
                      == PS_OK);
        ps_operator K = {n, rowptr, col, NULL, rs, diag};
        const double c[4] = {0.4, 0.3, 0.2, 0.1};
        CHECK(st, ps_set_num_threads(1) == PS_OK);
        CHECK(st, ps_filter_chebyshev(&K, 3, 3, c, 1.0, x, y1, w, NULL, NULL, 0) == PS_OK);
        CHECK(st, ps_set_num_threads(2) == PS_OK);
        CHECK(st, ps_filter_chebyshev(&K, 3, 3, c, 1.0, x, y2, w, NULL, NULL, 0) == PS_OK);
        CHECK(st, memcmp(y1, y2, sizeof(double) * (size_t)(3 * n)) == 0);
    }
    free(e); free(rowptr); free(col); free(rs); free(diag);
    free(x); free(y1); free(y2); free(w); free(bw);
    CHECK(st, ps_set_num_threads(before) == PS_OK && ps_get_num_threads() == before);
}

int main(void)
{
    check_state st = {0, 0};
    test_strerror_version(&st);
    test_entry_bound(&st);
    test_work_size(&st);
    test_build_structs(&st);
    test_fixed_arity(&st);
    test_from_faces_ok(&st);
    test_from_faces_errors(&st);
    test_from_edges(&st);
    test_operator_check(&st);
    test_matvec(&st);
    test_filters(&st);
    test_empty_rows_exact(&st);
    test_round_to_float(&st);
    test_threads(&st);
    return check_summary(&st, "C API tests");
}
