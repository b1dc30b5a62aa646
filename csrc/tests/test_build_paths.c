/*
 * test_build_paths.c -- the operator builder's paths against each other and
 * against a naive reference (csrc/src/laplacian.c):
 *  - triangles given as an (m, 3) array (the triangle fast path) and as
 *    CSR polygons of three vertices (the general path) give bitwise the
 *    same operator, for every weight and boundary rule;
 *  - one thread and two (a mesh past the builder's serial threshold) give
 *    bitwise the same operator;
 *  - rows short and long (merged by search, and by per-vertex markers past
 *    64 scattered entries) match a reference that merges each row by a
 *    quadratic scan: columns in order of first appearance, multiplicities
 *    (boundary edges), the MeshLab weights;
 * on meshes with repeated faces, degenerate faces (repeated vertices),
 * non-manifold edges, unreferenced vertices, fans of high degree, polygons
 * and two-vertex faces; and the first bad face is reported as a serial
 * scan would.
 */
#include "pysmooth.h"
#include "check.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

typedef struct mesh {
    int64_t n, nf;
    int64_t *fstart; /* nf + 1 */
    int32_t *fvert;
    double *xyz;     /* 3 n */
} mesh;

typedef struct built {
    int code;
    int64_t n, nnz, nempty;
    int uniform;
    int64_t *rowptr;
    int32_t *col;
    double *val, *rowscale, *diag, *mass;
    unsigned char *bflag;
} built;

static void set_threads(int t)
{
#ifdef _OPENMP
    omp_set_num_threads(t);
#else
    (void)t;
#endif
}

/* Builds with the given options; triangles as an (m, 3) array when
 * as_array (every face must have 3 vertices), else as CSR polygons.  val
 * is passed unless `no_val` (uniform weights may then fail with
 * PS_ECAPACITY). */
static built build_mesh(const mesh *m, int weights, int boundary, const unsigned char *fixed,
                        int as_array, int no_val)
{
    built b;
    memset(&b, 0, sizeof b);
    b.n = m->n;
    ps_faces f = {m->nf, as_array ? NULL : m->fstart, m->fvert, as_array ? 3 : 0};
    int64_t bound = 0;
    b.code = ps_faces_entry_bound(&f, &bound);
    if (b.code != PS_OK)
        return b;
    b.rowptr = malloc((size_t)(m->n + 1) * sizeof(int64_t));
    b.col = malloc((size_t)(bound + 1) * sizeof(int32_t));
    b.val = no_val ? NULL : malloc((size_t)(bound + 1) * sizeof(double));
    b.rowscale = malloc((size_t)(m->n + 1) * sizeof(double));
    b.diag = malloc((size_t)(m->n + 1) * sizeof(double));
    b.mass = malloc((size_t)(m->n + 1) * sizeof(double));
    b.bflag = malloc((size_t)(m->n + 1));
    const size_t ws = ps_laplacian_work_size(m->n);
    void *work = malloc(ws + 1);
    ps_build_options opt;
    ps_build_options_init(&opt);
    opt.weights = weights;
    opt.boundary = boundary;
    opt.vertices = m->xyz;
    opt.fixed = fixed;
    ps_build_output out = {b.rowptr, b.col, b.val, bound, b.rowscale, b.diag, b.mass, b.bflag, 0, 0, 0};
    b.code = ps_laplacian_from_faces(m->n, &f, &opt, work, ws, &out);
    free(work);
    b.nnz = out.nnz;
    b.nempty = out.nempty;
    b.uniform = out.uniform;
    return b;
}

static void built_free(built *b)
{
    free(b->rowptr);
    free(b->col);
    free(b->val);
    free(b->rowscale);
    free(b->diag);
    free(b->mass);
    free(b->bflag);
}

static int same_bits(const void *a, const void *b, size_t bytes)
{
    return bytes == 0 || (a != NULL && b != NULL && memcmp(a, b, bytes) == 0);
}

/* Two builds bitwise the same (both failed with the same code counts). */
static int same_build(const built *a, const built *b)
{
    if (a->code != b->code)
        return 0;
    if (a->code != PS_OK)
        return 1;
    const size_t n = (size_t)a->n, nnz = (size_t)a->nnz;
    return a->nnz == b->nnz && a->nempty == b->nempty && a->uniform == b->uniform &&
           same_bits(a->rowptr, b->rowptr, (n + 1) * sizeof(int64_t)) &&
           same_bits(a->col, b->col, nnz * sizeof(int32_t)) &&
           ((a->val == NULL) == (b->val == NULL)) &&
           (a->val == NULL || same_bits(a->val, b->val, nnz * sizeof(double))) &&
           same_bits(a->rowscale, b->rowscale, n * sizeof(double)) &&
           same_bits(a->diag, b->diag, n * sizeof(double)) &&
           same_bits(a->mass, b->mass, n * sizeof(double)) && same_bits(a->bflag, b->bflag, n);
}

/* ------------------------------------------------------------ reference */

/* The rows as the documented rule makes them: every edge (consecutive
 * vertices, last-first; one edge for a two-vertex face) of every face in
 * order, self-edges dropped, both directions; a row keeps its distinct
 * columns in order of first appearance, ref_cnt their multiplicities. */
typedef struct reference {
    int64_t *rowptr; /* n + 1, distinct entries */
    int32_t *col;
    int32_t *cnt;
} reference;

static reference reference_rows(const mesh *m)
{
    const int64_t n = m->n;
    int64_t *len = calloc((size_t)n + 1, sizeof(int64_t));
    for (int64_t f = 0; f < m->nf; f++) {
        const int64_t s = m->fstart[f], k = m->fstart[f + 1] - s;
        for (int64_t e = 0; e < (k == 2 ? 1 : (k < 2 ? 0 : k)); e++) {
            const int32_t a = m->fvert[s + e], b = m->fvert[s + (e + 1) % k];
            if (a != b) {
                len[a]++;
                len[b]++;
            }
        }
    }
    int64_t *raw = malloc(((size_t)n + 1) * sizeof(int64_t));
    raw[0] = 0;
    for (int64_t i = 0; i < n; i++)
        raw[i + 1] = raw[i] + len[i];
    int32_t *rcol = malloc((size_t)raw[n] * sizeof(int32_t) + 4);
    memset(len, 0, (size_t)n * sizeof(int64_t));
    for (int64_t f = 0; f < m->nf; f++) {
        const int64_t s = m->fstart[f], k = m->fstart[f + 1] - s;
        for (int64_t e = 0; e < (k == 2 ? 1 : (k < 2 ? 0 : k)); e++) {
            const int32_t a = m->fvert[s + e], b = m->fvert[s + (e + 1) % k];
            if (a != b) {
                rcol[raw[a] + len[a]++] = b;
                rcol[raw[b] + len[b]++] = a;
            }
        }
    }
    reference r;
    r.rowptr = malloc(((size_t)n + 1) * sizeof(int64_t));
    r.col = malloc((size_t)raw[n] * sizeof(int32_t) + 4);
    r.cnt = malloc((size_t)raw[n] * sizeof(int32_t) + 4);
    r.rowptr[0] = 0;
    for (int64_t i = 0; i < n; i++) {
        int64_t out = r.rowptr[i];
        for (int64_t k = raw[i]; k < raw[i + 1]; k++) {
            int64_t q = r.rowptr[i];
            while (q < out && r.col[q] != rcol[k])
                q++;
            if (q < out) {
                r.cnt[q]++;
            } else {
                r.col[out] = rcol[k];
                r.cnt[out++] = 1;
            }
        }
        r.rowptr[i + 1] = out;
    }
    free(len);
    free(raw);
    free(rcol);
    return r;
}

static void reference_free(reference *r)
{
    free(r->rowptr);
    free(r->col);
    free(r->cnt);
}

/* The uniform graph-rule operator and its boundary flags against the
 * reference rows. */
static int matches_graph(const built *b, const reference *r)
{
    if (b->code != PS_OK)
        return 0;
    for (int64_t i = 0; i <= b->n; i++)
        if (b->rowptr[i] != r->rowptr[i])
            return 0;
    for (int64_t i = 0; i < b->n; i++) {
        const int64_t len = r->rowptr[i + 1] - r->rowptr[i];
        int border = 0;
        for (int64_t k = r->rowptr[i]; k < r->rowptr[i + 1]; k++) {
            if (b->col[k] != r->col[k])
                return 0;
            border |= r->cnt[k] == 1;
        }
        if (b->bflag[i] != border || b->mass[i] != (double)len)
            return 0;
        if (b->rowscale[i] != (len ? 1.0 / (double)len : 0.0) || b->diag[i] != (len ? 1.0 : 0.0))
            return 0;
    }
    return 1;
}

/* The MeshLab rule (with val) against the reference rows: border rows keep
 * their border neighbours at 1 / (1 + nb), the others weigh each
 * neighbour by its face count. */
static int matches_meshlab(const built *b, const reference *r)
{
    if (b->code != PS_OK || b->val == NULL)
        return 0;
    int64_t at = 0;
    for (int64_t i = 0; i < b->n; i++) {
        if (b->rowptr[i] != at)
            return 0;
        int border = 0;
        int64_t total = 0;
        for (int64_t k = r->rowptr[i]; k < r->rowptr[i + 1]; k++) {
            border |= r->cnt[k] == 1;
            total += r->cnt[k];
        }
        int64_t nb = 0;
        for (int64_t k = r->rowptr[i]; k < r->rowptr[i + 1]; k++)
            nb += r->cnt[k] == 1;
        for (int64_t k = r->rowptr[i]; k < r->rowptr[i + 1]; k++) {
            if (border && r->cnt[k] != 1)
                continue;
            const double w = border ? 1.0 / (1.0 + (double)nb) : (double)r->cnt[k] / (double)total;
            if (b->col[at] != r->col[k] || b->val[at] != w)
                return 0;
            at++;
        }
        if (b->bflag[i] != border)
            return 0;
    }
    return b->rowptr[b->n] == at;
}

/* ------------------------------------------------------------ meshes */

static void add_face(mesh *m, int64_t *cap, int64_t *vcap, const int32_t *v, int k)
{
    if (m->nf + 1 >= *cap) {
        *cap *= 2;
        m->fstart = realloc(m->fstart, (size_t)*cap * sizeof(int64_t));
    }
    if (m->fstart[m->nf] + k >= *vcap) {
        *vcap *= 2;
        m->fvert = realloc(m->fvert, (size_t)*vcap * sizeof(int32_t));
    }
    memcpy(m->fvert + m->fstart[m->nf], v, (size_t)k * sizeof(int32_t));
    m->fstart[m->nf + 1] = m->fstart[m->nf] + k;
    m->nf++;
}

/* A g x g grid of triangles, vertices numbered by a fixed pseudo-random
 * permutation (rows far apart in memory), then: repeated faces, faces with
 * repeated vertices, triangles on existing edges (non-manifold), fans of
 * 20 and 100 triangles around new vertices (rows of 40 and over 200
 * scattered entries), `unused` vertices no face references, and, unless
 * triangles_only, quads, a pentagon and two-vertex faces. */
static mesh make_mesh(int g, int unused, int triangles_only)
{
    mesh m;
    const int64_t grid = (int64_t)g * g;
    m.n = grid + 3 + unused;
    m.nf = 0;
    int64_t cap = 16, vcap = 64;
    m.fstart = malloc((size_t)cap * sizeof(int64_t));
    m.fvert = malloc((size_t)vcap * sizeof(int32_t));
    m.fstart[0] = 0;
    int32_t *perm = malloc((size_t)m.n * sizeof(int32_t));
    for (int64_t i = 0; i < m.n; i++)
        perm[i] = (int32_t)i;
    uint64_t s = 12345;
    for (int64_t i = grid - 1; i > 0; i--) { /* shuffle the grid vertices only */
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        const int64_t j = (int64_t)((s >> 33) % (uint64_t)(i + 1));
        const int32_t t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
    m.xyz = malloc((size_t)m.n * 3 * sizeof(double));
    for (int64_t y = 0; y < g; y++)
        for (int64_t x = 0; x < g; x++) {
            double *p = m.xyz + 3 * (int64_t)perm[y * g + x];
            p[0] = (double)x;
            p[1] = (double)y;
            p[2] = 0.1 * (double)((x * 7 + y * 13) % 5);
        }
    for (int64_t i = grid; i < m.n; i++) { /* fan centres and unused vertices */
        m.xyz[3 * i] = (double)(i - grid) + 0.5;
        m.xyz[3 * i + 1] = -3.0;
        m.xyz[3 * i + 2] = 1.0;
    }
#define V(x, y) perm[(int64_t)(y) * g + (x)]
    for (int y = 0; y + 1 < g; y++)
        for (int x = 0; x + 1 < g; x++) {
            const int32_t t1[3] = {V(x, y), V(x + 1, y), V(x + 1, y + 1)};
            const int32_t t2[3] = {V(x, y), V(x + 1, y + 1), V(x, y + 1)};
            add_face(&m, &cap, &vcap, t1, 3);
            add_face(&m, &cap, &vcap, t2, 3);
        }
    const int64_t base = m.nf;
    for (int64_t f = 0; f < 300; f++) { /* repeated faces */
        const int64_t src = (f * 7919) % base;
        int32_t t[3];
        memcpy(t, m.fvert + m.fstart[src], sizeof t); /* add_face may move fvert */
        add_face(&m, &cap, &vcap, t, 3);
    }
    for (int x = 0; x + 2 < g && x < 60; x += 3) { /* degenerate faces */
        const int32_t d1[3] = {V(x, 2), V(x, 2), V(x + 1, 3)};
        const int32_t d2[3] = {V(x, 4), V(x, 4), V(x, 4)};
        add_face(&m, &cap, &vcap, d1, 3);
        add_face(&m, &cap, &vcap, d2, 3);
    }
    const int32_t c1 = (int32_t)grid, c2 = (int32_t)grid + 1, c3 = (int32_t)grid + 2;
    for (int x = 0; x < 20 && x + 1 < g; x++) { /* a fan of 20: non-manifold grid edges */
        const int32_t t[3] = {c1, V(x, g / 2), V(x + 1, g / 2)};
        add_face(&m, &cap, &vcap, t, 3);
    }
    const int spokes = g - 1 < 100 ? g - 1 : 100;
    for (int x = 0; x < spokes; x++) { /* a closed fan, one spoke in 3 faces */
        const int32_t t[3] = {V((x + 1) % spokes, g / 3), c2, V(x, g / 3)};
        add_face(&m, &cap, &vcap, t, 3);
    }
    const int32_t spoke[3] = {c2, V(0, g / 3), V(2, g / 3)}; /* no new boundary */
    add_face(&m, &cap, &vcap, spoke, 3);
    const int32_t t3[3] = {c3, V(g - 1, g - 1), V(g - 2, g - 1)}; /* on a boundary edge */
    add_face(&m, &cap, &vcap, t3, 3);
    if (!triangles_only) {
        const int32_t q[4] = {V(0, 1), V(1, 1), V(1, 2), V(0, 2)};
        const int32_t p[5] = {V(3, 3), V(4, 3), V(5, 4), V(4, 5), V(3, 5)};
        const int32_t e1[2] = {V(7, 7), V(9, 9)};
        const int32_t e2[2] = {c3, V(0, 0)};
        add_face(&m, &cap, &vcap, q, 4);
        add_face(&m, &cap, &vcap, p, 5);
        add_face(&m, &cap, &vcap, e1, 2);
        add_face(&m, &cap, &vcap, e2, 2);
        add_face(&m, &cap, &vcap, q, 4); /* a repeated quad */
    }
#undef V
    free(perm);
    return m;
}

static void mesh_free(mesh *m)
{
    free(m->fstart);
    free(m->fvert);
    free(m->xyz);
}

/* ------------------------------------------------------------ tests */

static const int RULES[][2] = {
    {PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH},      {PS_WEIGHTS_UNIFORM, PS_BOUNDARY_FIXED},
    {PS_WEIGHTS_UNIFORM, PS_BOUNDARY_MESHLAB},    {PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH},
    {PS_WEIGHTS_COTANGENT, PS_BOUNDARY_FIXED},    {PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_GRAPH},
    {PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_FIXED},
};
#define NRULES ((int)(sizeof RULES / sizeof RULES[0]))

/* Fast path against the general path, one thread against two, the
 * reference rows, on a triangle mesh of g x g grid vertices. */
static void test_triangles(check_state *st, int g, int all_rules)
{
    mesh m = make_mesh(g, 5, 1);
    unsigned char *fixed = calloc((size_t)m.n, 1);
    for (int64_t i = 0; i < m.n; i += 11)
        fixed[i] = 1;
    reference ref = reference_rows(&m);
    for (int r = 0; r < NRULES; r++)
        for (int fx = 0; fx < 2; fx++) {
            const int w = RULES[r][0], b = RULES[r][1];
            if (!all_rules && !(r == 3 ? fx : (!fx && r % 2 == 0))) /* 0, 2, 3 fixed, 4, 6 */
                continue;
            const unsigned char *fmask = fx ? fixed : NULL;
            set_threads(2);
            built fast2 = build_mesh(&m, w, b, fmask, 1, 0);
            built general2 = build_mesh(&m, w, b, fmask, 0, 0);
            set_threads(1);
            built fast1 = build_mesh(&m, w, b, fmask, 1, 0);
            built general1 = build_mesh(&m, w, b, fmask, 0, 0);
            CHECK(st, same_build(&fast2, &general2));
            CHECK(st, same_build(&fast1, &general1));
            CHECK(st, same_build(&fast1, &fast2));
            if (w == PS_WEIGHTS_UNIFORM) /* uniform rules cannot be degenerate */
                CHECK(st, fast2.code == PS_OK);
            if (w == PS_WEIGHTS_UNIFORM && b == PS_BOUNDARY_GRAPH && !fx)
                CHECK(st, matches_graph(&fast2, &ref));
            if (w == PS_WEIGHTS_UNIFORM && b == PS_BOUNDARY_MESHLAB && !fx)
                CHECK(st, matches_meshlab(&fast2, &ref));
            built_free(&fast2);
            built_free(&general2);
            built_free(&fast1);
            built_free(&general1);
        }
    /* uniform weights without val: the rows that need unequal weights
     * (MeshLab rule, non-manifold edges) make it fail with PS_ECAPACITY,
     * the others give the same operator as with val */
    for (int b = PS_BOUNDARY_GRAPH; b <= PS_BOUNDARY_MESHLAB; b++) {
        set_threads(2);
        built noval = build_mesh(&m, PS_WEIGHTS_UNIFORM, b, NULL, 1, 1);
        built withval = build_mesh(&m, PS_WEIGHTS_UNIFORM, b, NULL, 1, 0);
        if (b == PS_BOUNDARY_MESHLAB) {
            CHECK(st, noval.code == PS_ECAPACITY && withval.code == PS_OK && !withval.uniform);
        } else {
            CHECK(st, noval.code == PS_OK && withval.uniform);
            withval.val = (free(withval.val), NULL);
            CHECK(st, same_build(&noval, &withval));
        }
        built_free(&noval);
        built_free(&withval);
    }
    reference_free(&ref);
    free(fixed);
    mesh_free(&m);
}

/* Polygons and two-vertex faces (the general path only): one thread
 * against two and the reference. */
static void test_polygons(check_state *st, int g)
{
    mesh m = make_mesh(g, 2, 0);
    reference ref = reference_rows(&m);
    set_threads(2);
    built two = build_mesh(&m, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL, 0, 0);
    built ml = build_mesh(&m, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_MESHLAB, NULL, 0, 0);
    built inv2 = build_mesh(&m, PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_FIXED, NULL, 0, 0);
    set_threads(1);
    built one = build_mesh(&m, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL, 0, 0);
    built inv1 = build_mesh(&m, PS_WEIGHTS_INVERSE_LENGTH, PS_BOUNDARY_FIXED, NULL, 0, 0);
    built cot = build_mesh(&m, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, NULL, 0, 0);
    CHECK(st, matches_graph(&two, &ref));
    CHECK(st, matches_meshlab(&ml, &ref));
    CHECK(st, same_build(&one, &two));
    CHECK(st, inv1.code == PS_OK && same_build(&inv1, &inv2));
    CHECK(st, cot.code == PS_ENOTTRI); /* a quad */
    built_free(&two);
    built_free(&ml);
    built_free(&inv2);
    built_free(&one);
    built_free(&inv1);
    built_free(&cot);
    reference_free(&ref);
    mesh_free(&m);
}

/* A bad index reported as a serial scan would: the first bad face's
 * error, wherever the threads' ranges split the faces. */
static void test_first_bad_face(check_state *st, int g)
{
    mesh m = make_mesh(g, 0, 1);
    const int64_t at[3] = {m.nf - 1, m.nf / 2 + 1, 3};
    for (int a = 0; a < 3; a++)
        for (int t = 1; t <= 2; t++) {
            set_threads(t);
            const int32_t keep = m.fvert[3 * at[a] + 1];
            m.fvert[3 * at[a] + 1] = a == 1 ? -1 : (int32_t)m.n;
            built fast = build_mesh(&m, PS_WEIGHTS_UNIFORM, PS_BOUNDARY_GRAPH, NULL, 1, 0);
            built general = build_mesh(&m, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, NULL, 0, 0);
            CHECK(st, fast.code == PS_EINDEX && general.code == PS_EINDEX);
            built_free(&fast);
            built_free(&general);
            m.fvert[3 * at[a] + 1] = keep;
        }
    /* a quad after a bad index: the index is the first error; before it,
     * the quad (cotangent weights need triangles) */
    mesh p = make_mesh(g, 0, 0);
    const int64_t quad = p.nf - 5; /* make_mesh's first quad */
    CHECK(st, p.fstart[quad + 1] - p.fstart[quad] == 4);
    set_threads(2);
    const int64_t before = quad - 1, after = quad + 3;
    int32_t keep = p.fvert[p.fstart[before]];
    p.fvert[p.fstart[before]] = (int32_t)p.n;
    built e1 = build_mesh(&p, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, NULL, 0, 0);
    CHECK(st, e1.code == PS_EINDEX);
    p.fvert[p.fstart[before]] = keep;
    keep = p.fvert[p.fstart[after]];
    p.fvert[p.fstart[after]] = -5;
    built e2 = build_mesh(&p, PS_WEIGHTS_COTANGENT, PS_BOUNDARY_GRAPH, NULL, 0, 0);
    CHECK(st, e2.code == PS_ENOTTRI);
    p.fvert[p.fstart[after]] = keep;
    built_free(&e1);
    built_free(&e2);
    mesh_free(&p);
    mesh_free(&m);
}

int main(void)
{
    check_state st = {0, 0};
    /* 300 x 300: 179k triangles, past the builder's serial threshold of
     * 2^20 half-edges, so two threads split the work */
    test_triangles(&st, 300, 0);
    test_triangles(&st, 12, 1); /* one thread whatever is asked */
    test_triangles(&st, 40, 1);
    test_polygons(&st, 300);
    test_polygons(&st, 12);
    test_first_bad_face(&st, 300);
    set_threads(1);
    return check_summary(&st, "C build path tests");
}
