/*
 * laplacian.c -- builds the sparse operator K = diag(s) - W of a mesh or a
 * graph (paper section 2, eq. 2.2): CSR of the off-diagonal weights plus the
 * diagonal.  Phases, each O(entries):
 *   1. count (checking each face on the way) and scatter every directed
 *      half-edge (a -> b) into row a (a counting sort; with T threads each
 *      thread takes a contiguous range of faces and owns, in every row,
 *      the slots after those of the threads before it, so rows hold their
 *      entries in face order exactly as a serial scatter would put them;
 *      triangle arrays have a path of their own, same order);
 *   2. merge the repeats within each row, keeping how many faces
 *      contributed to each entry (1 = boundary edge) and summed weights;
 *   3. turn multiplicities / cotangents / lengths into row weights;
 *   4. move the rows together.
 * Phases 2 and 3 work row by row, so threads split the rows; each thread
 * packs its rows together as it merges them (in place: a row only moves
 * down), and phase 4 only moves the T blocks.  The result is bitwise the
 * same for every thread count (csrc/tests/test_build_paths.c).
 */
#include "pysmooth.h"
#include "checks.h"
#include "threads.h"

#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* At most this many threads build an operator; below PS_BUILD_SERIAL
 * half-edges one thread does it all. */
#define PS_BUILD_MAX_THREADS 8
#define PS_BUILD_SERIAL 1048576

/* A row's weights are normalised by their sum.  Cotangent weights of
 * obtuse angles are negative; when they cancel to less than this fraction
 * of their absolute sum (a sliver triangle at a boundary), the normalised
 * weights exceed 1 / PS_CANCELLATION in size and their sum is no longer 1
 * to working precision, so the row is rejected as degenerate. */
#define PS_CANCELLATION 1e-6

static int build_threads_wanted(void)
{
#ifdef _OPENMP
    int t = omp_get_max_threads();
    return t < 1 ? 1 : (t > PS_BUILD_MAX_THREADS ? PS_BUILD_MAX_THREADS : t);
#else
    return 1;
#endif
}

/* Scratch for t threads: per thread n int64 cursors (reused as the
 * merge's markers and positions) and n int32 multiplicities of the row
 * being merged; n int64 row lengths.  SIZE_MAX when that does not fit in
 * size_t.  The capacity does not enter: rows are merged in place. */
static size_t scratch_bytes(int64_t n, int t)
{
    if (n < 0)
        return 0;
    const uint64_t per_n = (uint64_t)t * (sizeof(int64_t) + sizeof(int32_t)) + sizeof(int64_t);
    if ((uint64_t)n > SIZE_MAX / per_n)
        return SIZE_MAX;
    return (size_t)n * (size_t)per_n;
}

size_t ps_laplacian_work_size(int64_t n)
{
    return scratch_bytes(n, build_threads_wanted());
}

int ps_build_options_init(ps_build_options *opt)
{
    if (opt == NULL)
        return PS_ENULL;
    memset(opt, 0, sizeof *opt);
    opt->weights = PS_WEIGHTS_UNIFORM;
    opt->boundary = PS_BOUNDARY_GRAPH;
    opt->vertices = NULL;
    opt->fixed = NULL;
    return PS_OK;
}

typedef struct build_work {
    int threads;      /* threads the build uses                        */
    int64_t *cursor;  /* threads x n: scatter cursors, then markers     */
    int64_t *length;  /* n: entries of each row after phases 2 and 3    */
    int32_t *count;   /* threads x n: how many faces / edges gave each
                       * entry of the row a thread is merging          */
} build_work;

/* Splits the caller's scratch; as many threads as the buffer allows (at
 * least one), one thread for small inputs. */
static int split_work(int64_t n, int64_t entries, void *work, size_t work_size,
                      build_work *w)
{
    int t = entries < PS_BUILD_SERIAL ? 1 : build_threads_wanted();
    while (t > 1 && scratch_bytes(n, t) > work_size)
        t--;
    t = ps_internal_threads_affordable(t); /* one when more stacks cannot be had */
    if (work_size < scratch_bytes(n, 1))
        return PS_ECAPACITY;
    if (work == NULL && scratch_bytes(n, 1) > 0)
        return PS_ENULL;
    w->threads = t;
    /* work is NULL only for n == 0, and no offset may be added to NULL */
    w->cursor = (int64_t *)work;
    w->length = work != NULL ? w->cursor + (size_t)t * (size_t)n : NULL;
    w->count = work != NULL ? (int32_t *)(void *)(w->length + n) : NULL;
    return PS_OK;
}

/* Thread t's block of n values in a threads x n scratch array; base (NULL
 * when n == 0: no offset may be added to NULL) for empty blocks. */
static int64_t *block64(int64_t *base, int t, int64_t n)
{
    return n > 0 ? base + (size_t)t * (size_t)n : base;
}

static int32_t *block32(int32_t *base, int t, int64_t n)
{
    return n > 0 ? base + (size_t)t * (size_t)n : base;
}

/* Faces as the builder reads them: fstart NULL means every face has arity
 * vertices, fvert[arity f ..] (ps_laplacian_from_edges: arity 2). */
typedef struct face_view {
    int64_t nf;
    const int64_t *fstart;
    const int32_t *fvert;
    int64_t arity;
} face_view;

static int64_t face_begin(const face_view *v, int64_t f)
{
    return v->fstart != NULL ? v->fstart[f] : v->arity * f;
}

static int64_t face_size(const face_view *v, int64_t f)
{
    return v->fstart != NULL ? v->fstart[f + 1] - v->fstart[f] : v->arity;
}

/* Edges of a face of m vertices: consecutive pairs and last-first; a
 * two-vertex face is one edge. */
static int64_t face_edges(int64_t m)
{
    return m < 2 ? 0 : (m == 2 ? 1 : m);
}

int ps_faces_entry_bound(const ps_faces *faces, int64_t *bound)
{
    if (faces == NULL || bound == NULL)
        return PS_ENULL;
    const int64_t nf = faces->nfaces;
    if (nf < 0 || !ps_fits(nf, sizeof(int64_t)))
        return PS_EINVAL;
    if (nf > 0 && (faces->fvert == NULL || (faces->fstart == NULL && faces->arity < 1)))
        return PS_ENULL;
    int64_t total = 0;
    if (nf > 0 && faces->fstart == NULL) {
        if (!ps_fits2(nf, faces->arity, sizeof(int32_t)))
            return PS_EINVAL; /* fvert would not fit in memory */
        total = nf * faces->arity;
    } else if (nf > 0) {
        /* offsets that never decrease: each face's size is then >= 0 and
         * the sizes add up to fstart[nfaces], which the bound counts */
        const int64_t *fs = faces->fstart;
        if (fs[0] != 0)
            return PS_EINVAL;
        for (int64_t f = 0; f < nf; f++)
            if (fs[f + 1] < fs[f])
                return PS_EINVAL;
        total = fs[nf];
        if (!ps_fits(total, sizeof(int32_t)))
            return PS_EINVAL;
    }
    *bound = 2 * total; /* total * 4 bytes fit: no overflow */
    return PS_OK;
}

/* ------------------------------------------------------------ row merging */

/* Rows of at most this many scattered entries, every row of a usual
 * mesh, are merged by searching the entries kept so far, the latest first
 * (consecutive faces around a vertex share a neighbour: often found at
 * once); longer ones with per-vertex markers.  Measured on 10^6 vertices
 * (benchmarks/bench_build.py): the markers cost a cache miss per entry,
 * 3-4x slower, and a fixed-width branch-free compare with every slot was
 * slower still. */
#define PS_MERGE_SEARCH 64

/*
 * Phase 2 for row i: the row's scattered entries rowptr[i] .. rowptr[i+1]
 * are merged and written from position dst (<= rowptr[i]: every write lands
 * at or before the entry being read, so the merge is in place and moves the
 * row down in the same sweep).  The distinct columns keep their order of
 * first appearance (face order); cnt[r] counts how many times the r-th was
 * scattered (faces sharing the edge) and acc, when not NULL, is summed in
 * scatter order.  Returns the distinct count.  Long rows use mark and pos
 * (n entries each, private to the calling thread; mark[j] == i: column j
 * was seen in row i, at relative position pos[j]), which *marks_ready
 * tells whether they have been set to -1 yet.
 */
static int64_t merge_row(int64_t i, const int64_t *rowptr, int64_t dst, int32_t *col,
                         double *acc, int32_t *cnt, int64_t n, int32_t *mark, int32_t *pos,
                         int *marks_ready)
{
    const int64_t start = rowptr[i], end = rowptr[i + 1];
    if (end - start <= PS_MERGE_SEARCH) {
        int32_t *kept = col + dst;
        int64_t out = 0;
        for (int64_t k = start; k < end; k++) {
            const int32_t j = col[k];
            int64_t r = out - 1;
            while (r >= 0 && kept[r] != j)
                r--;
            if (r >= 0) {
                cnt[r]++;
                if (acc != NULL)
                    acc[dst + r] += acc[k];
            } else {
                kept[out] = j;
                cnt[out] = 1;
                if (acc != NULL)
                    acc[dst + out] = acc[k];
                out++;
            }
        }
        return out;
    }
    int64_t out = 0;
    if (!*marks_ready) {
        for (int64_t j = 0; j < n; j++)
            mark[j] = -1;
        *marks_ready = 1;
    }
    for (int64_t k = start; k < end; k++) {
        const int32_t j = col[k];
        if (mark[j] == (int32_t)i) {
            cnt[pos[j]]++;
            if (acc != NULL)
                acc[dst + pos[j]] += acc[k];
        } else {
            mark[j] = (int32_t)i;
            pos[j] = (int32_t)out;
            col[dst + out] = j;
            cnt[out] = 1;
            if (acc != NULL)
                acc[dst + out] = acc[k];
            out++;
        }
    }
    return out;
}

/* ------------------------------------------------------------ geometry */

static double dist3(const double *a, const double *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* cot of the angle at c in triangle (a, b, c); 0 for a degenerate one. */
static double cot_at(const double *a, const double *b, const double *c)
{
    double u[3] = {a[0] - c[0], a[1] - c[1], a[2] - c[2]};
    double v[3] = {b[0] - c[0], b[1] - c[1], b[2] - c[2]};
    double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    double cx = u[1] * v[2] - u[2] * v[1];
    double cy = u[2] * v[0] - u[0] * v[2];
    double cz = u[0] * v[1] - u[1] * v[0];
    double area2 = sqrt(cx * cx + cy * cy + cz * cz);
    if (!(area2 > 0.0) || !isfinite(dot / area2))
        return 0.0;
    return dot / area2;
}

static int check_vertices(int64_t n, const double *vertices)
{
    if (vertices == NULL)
        return PS_ENULL;
    for (int64_t i = 0; i < 3 * n; i++)
        if (!isfinite(vertices[i]))
            return PS_ENONFINITE;
    return PS_OK;
}

/* ------------------------------------------------------------ weights */

typedef struct weight_rule {
    int weights;
    int boundary;
    int from_faces;
    const double *vertices;
    const unsigned char *fixed;
} weight_rule;

/* assign_row for a row that keeps every entry with a weight that counts
 * (uniform weights: 1 per entry, or with `counted` 1 per incident face,
 * the MeshLab rule for a vertex off the boundary); the same values as the
 * general loop below (the weights are whole numbers, summed exactly), with
 * no entry to move. */
static int assign_counted_row(int counted, int64_t i, int64_t start, double *val,
                              const int32_t *cnt, int64_t len, double *rowscale,
                              double *diag, double *mass, int *row_uniform)
{
    int64_t total = len;
    int equal = 1;
    if (counted) {
        total = 0;
        for (int64_t r = 0; r < len; r++) {
            total += cnt[r];
            equal &= cnt[r] == cnt[0];
        }
    }
    const double sum = (double)total;
    if (mass != NULL)
        mass[i] = sum;
    *row_uniform = equal;
    if (len == 0) {
        diag[i] = 0.0;
        rowscale[i] = 0.0;
        return PS_OK;
    }
    if (val == NULL && !equal)
        return PS_ECAPACITY; /* unequal weights need the val array */
    rowscale[i] = equal ? 1.0 / (double)len : 0.0;
    diag[i] = 1.0;
    if (val != NULL)
        for (int64_t r = 0; r < len; r++) {
            val[start + r] = (counted ? (double)cnt[r] : 1.0) / sum;
            if (val[start + r] != rowscale[i]) /* uniform only if exactly 1/len */
                *row_uniform = 0;
        }
    return PS_OK;
}

/* Phase 3 for row i, whose length[i] merged entries start at `start`
 * (acc in val = summed cotangent weight, cnt[k - start] = multiplicity of
 * entry k): writes the row's weights in place (the MESHLAB rule drops the
 * interior edges of boundary vertices, a fixed row is emptied), its new
 * length, rowscale, diag, mass and boundary flag.  *row_uniform tells
 * whether the row's weights are all equal to rowscale[i] exactly.  Returns
 * an error code. */
static int assign_row(const weight_rule *r, int64_t i, int64_t start, int32_t *col,
                      double *val, const int32_t *cnt, int64_t *length,
                      double *rowscale, double *diag, double *mass,
                      unsigned char *bflag, int *row_uniform)
{
    const int64_t end = start + length[i];
    int on_boundary = 0;
    if (r->from_faces) {
        for (int64_t k = start; k < end; k++)
            if (cnt[k - start] == 1)
                on_boundary = 1;
    } else {
        on_boundary = (end - start) == 1;
    }
    if (bflag != NULL)
        bflag[i] = (unsigned char)on_boundary;

    const int emptied = (r->fixed != NULL && r->fixed[i]) ||
                        (r->boundary == PS_BOUNDARY_FIXED && on_boundary);
    const int meshlab_border = r->boundary == PS_BOUNDARY_MESHLAB && on_boundary;
    if (r->weights == PS_WEIGHTS_UNIFORM && !emptied && !meshlab_border)
        return assign_counted_row(r->boundary == PS_BOUNDARY_MESHLAB, i, start, val, cnt,
                                  length[i], rowscale, diag, mass, row_uniform);
    int64_t out = start;
    double sum = 0.0, sumabs = 0.0, first = 0.0;
    int equal = 1;
    for (int64_t k = start; k < end && !emptied; k++) {
        double a;
        if (meshlab_border && cnt[k - start] != 1)
            continue; /* border vertices average along border edges only */
        if (r->weights == PS_WEIGHTS_COTANGENT)
            a = val[k];
        else if (r->weights == PS_WEIGHTS_INVERSE_LENGTH) {
            double len = dist3(r->vertices + 3 * (int64_t)i,
                               r->vertices + 3 * (int64_t)col[k]);
            if (!(len > 0.0))
                return PS_EDEGENERATE;
            a = 1.0 / len;
        } else if (r->boundary == PS_BOUNDARY_MESHLAB && !meshlab_border)
            a = (double)cnt[k - start]; /* one count per incident face */
        else
            a = 1.0;
        if (out == start)
            first = a;
        else if (a != first)
            equal = 0;
        col[out] = col[k];
        if (val != NULL)
            val[out] = a;
        sum += a;
        sumabs += fabs(a);
        out++;
    }
    const int64_t len = out - start;
    length[i] = len;
    if (mass != NULL)
        mass[i] = sum;
    *row_uniform = equal;
    if (len == 0) {
        diag[i] = 0.0;
        rowscale[i] = 0.0;
        return PS_OK;
    }
    if (meshlab_border) {
        /* (x_i + sum_b x_b) / (1 + nb): the vertex itself is one of the
         * terms, so the off-diagonal weight is 1 / (1 + nb). */
        const double w = 1.0 / (1.0 + (double)len);
        if (val != NULL)
            for (int64_t k = start; k < out; k++)
                val[k] = w;
        rowscale[i] = w;
        diag[i] = (double)len * w;
        if (mass != NULL)
            mass[i] = 1.0 + (double)len;
        return PS_OK;
    }
    if (!(sum > 0.0) || !isfinite(sum) || sum <= PS_CANCELLATION * sumabs)
        return PS_EDEGENERATE;
    if (val == NULL && !equal)
        return PS_ECAPACITY; /* unequal weights need the val array */
    rowscale[i] = equal ? 1.0 / (double)len : 0.0;
    diag[i] = 1.0;
    if (val != NULL)
        for (int64_t k = start; k < out; k++) {
            val[k] /= sum;
            if (val[k] != rowscale[i]) /* uniform only if exactly 1/len */
                *row_uniform = 0;
        }
    return PS_OK;
}

/* ------------------------------------------------------------ builders */

/* The checks both builders share, in the order of the 0.2 argument list
 * (n, rules, capacity, then the output buffers); *opt receives the options
 * to use (the defaults for NULL). */
static int check_common(int64_t n, const ps_build_options *given,
                        const ps_build_output *out, ps_build_options *opt)
{
    if (given != NULL)
        *opt = *given;
    else
        ps_build_options_init(opt);
    if (out == NULL)
        return PS_ENULL;
    if (n < 0 || n > INT32_MAX || out->capacity < 0)
        return PS_EINVAL;
    if (opt->weights < PS_WEIGHTS_UNIFORM || opt->weights > PS_WEIGHTS_INVERSE_LENGTH)
        return PS_EINVAL;
    if (opt->boundary < PS_BOUNDARY_GRAPH || opt->boundary > PS_BOUNDARY_MESHLAB)
        return PS_EINVAL;
    if (opt->flags != 0)
        return PS_EINVAL;
    if (out->rowptr == NULL || out->rowscale == NULL || out->diag == NULL)
        return PS_ENULL;
    if (out->capacity > 0 &&
        (out->col == NULL || (out->val == NULL && opt->weights != PS_WEIGHTS_UNIFORM)))
        return PS_ENULL;
    if (!ps_fits(out->capacity, out->val != NULL ? sizeof(double) : sizeof(int32_t)))
        return PS_EINVAL; /* col (and val) would not fit in memory */
    return PS_OK;
}

/* The buffers a build writes (the outputs, at most `entries` of col and
 * val, and the scratch it uses) apart from each other and from those it
 * reads (the faces, the options' arrays). */
static int build_apart(int64_t n, const face_view *v, int64_t entries, const weight_rule *rule,
                       const void *work, size_t work_used, const ps_build_output *out)
{
    const uint64_t un = (uint64_t)n, ne = (uint64_t)entries;
    const uint64_t nidx = v->fstart != NULL ? (uint64_t)v->fstart[v->nf]
                                            : (uint64_t)v->nf * (uint64_t)v->arity;
    const ps_range w[8] = {{out->rowptr, (un + 1) * sizeof(int64_t)},
                           {out->col, ne * sizeof(int32_t)},
                           {out->val, ne * sizeof(double)},
                           {out->rowscale, un * sizeof(double)},
                           {out->diag, un * sizeof(double)},
                           {out->mass, un * sizeof(double)},
                           {out->boundary_flag, un},
                           {work, work_used}};
    const ps_range r[4] = {
        {v->fvert, nidx * sizeof(int32_t)},
        {v->fstart, v->fstart != NULL ? ((uint64_t)v->nf + 1) * sizeof(int64_t) : 0},
        {rule->weights != PS_WEIGHTS_UNIFORM ? rule->vertices : NULL, 3 * un * sizeof(double)},
        {rule->fixed, un}};
    return ps_apart(w, 8, r, 4) ? PS_OK : PS_EINVAL;
}

/* The first error of face f, in the order a serial check finds them. */
static int face_error(const face_view *v, int64_t n, int64_t f, int weights)
{
    const int64_t m = face_size(v, f);
    if (m < 0)
        return PS_EINVAL;
    if (weights == PS_WEIGHTS_COTANGENT && m != 3)
        return PS_ENOTTRI;
    const int64_t b = face_begin(v, f);
    for (int64_t k = b; k < b + m; k++)
        if (v->fvert[k] < 0 || (int64_t)v->fvert[k] >= n)
            return PS_EINDEX;
    return PS_OK;
}

/* Faces [f0, f1) of thread chunk t of T. */
static void chunk(int64_t count, int t, int T, int64_t *lo, int64_t *hi)
{
    *lo = count * t / T;
    *hi = count * (t + 1) / T;
}

/* Phase 1a, one thread's faces f0 .. f1-1: checks each (face_error) and
 * counts its half-edges into cur, up to the first bad face, whose number
 * it returns (f1 when there is none: the counts are then complete). */
static int64_t count_faces(const face_view *v, int64_t n, int64_t f0, int64_t f1,
                           int64_t *cur, int weights)
{
    if (v->fstart == NULL && v->arity == 3) { /* triangles: the common case */
        const uint32_t un = (uint32_t)n;
        for (int64_t f = f0; f < f1; f++) {
            const int32_t *face = v->fvert + 3 * f;
            const int32_t a = face[0], b = face[1], c = face[2];
            if ((uint32_t)a >= un || (uint32_t)b >= un || (uint32_t)c >= un)
                return f; /* a negative index wraps to a large one */
            const int64_t ab = a != b, bc = b != c, ca = c != a;
            cur[a] += ab + ca;
            cur[b] += ab + bc;
            cur[c] += bc + ca;
        }
        return f1;
    }
    for (int64_t f = f0; f < f1; f++) {
        if (face_error(v, n, f, weights) != PS_OK)
            return f;
        const int64_t m = face_size(v, f);
        const int32_t *face = v->fvert + face_begin(v, f);
        for (int64_t k = 0; k < face_edges(m); k++) {
            const int32_t a = face[k], b = face[k + 1 < m ? k + 1 : 0];
            if (a == b)
                continue; /* self-edges of repeated vertices are dropped */
            cur[a]++;
            cur[b]++;
        }
    }
    return f1;
}

/* One half-edge pair of edge (a, b) of a face, opposite vertex c: b into
 * row a, a into row b, with the cotangent weight at c when val is used. */
static inline void scatter_edge(int32_t a, int32_t b, int32_t c, int64_t *cur, int32_t *col,
                                double *val, const double *vertices, int weights)
{
    if (a == b)
        return; /* self-edges of repeated vertices are dropped */
    const int64_t pa = cur[a]++, pb = cur[b]++;
    col[pa] = b;
    col[pb] = a;
    if (weights == PS_WEIGHTS_COTANGENT) {
        const double cot = 0.5 * cot_at(vertices + 3 * (int64_t)a, vertices + 3 * (int64_t)b,
                                        vertices + 3 * (int64_t)c);
        val[pa] = cot;
        val[pb] = cot;
    }
}

/* A triangle of three distinct vertices: each vertex's two entries side
 * by side, where its edges ab, bc, ca in turn (scatter_edge) would put
 * them (row a: b, c; row b: a, c; row c: b, a), with one cursor update a
 * vertex instead of two.  The same entries in the same slots, so the same
 * operator bit for bit, and a few per cent faster (docs/core.md, "memory
 * layout and threads"). */
static inline void scatter_triangle(int32_t a, int32_t b, int32_t c, int64_t *cur, int32_t *col,
                                    double *val, const double *vertices, int weights)
{
    const int64_t pa = cur[a], pb = cur[b], pc = cur[c];
    cur[a] = pa + 2;
    cur[b] = pb + 2;
    cur[c] = pc + 2;
    col[pa] = b;
    col[pa + 1] = c;
    col[pb] = a;
    col[pb + 1] = c;
    col[pc] = b;
    col[pc + 1] = a;
    if (weights == PS_WEIGHTS_COTANGENT) {
        const double *xa = vertices + 3 * (int64_t)a, *xb = vertices + 3 * (int64_t)b,
                     *xc = vertices + 3 * (int64_t)c;
        const double wab = 0.5 * cot_at(xa, xb, xc); /* edge ab: the angle at c */
        const double wbc = 0.5 * cot_at(xb, xc, xa);
        const double wca = 0.5 * cot_at(xc, xa, xb);
        val[pa] = wab;
        val[pa + 1] = wca;
        val[pb] = wab;
        val[pb + 1] = wbc;
        val[pc] = wbc;
        val[pc + 1] = wca;
    }
}

/* Phase 1b, one thread's faces: scatters their half-edges with this
 * thread's cursors, edge k = (face[k], face[k+1]) of each face in turn. */
static void scatter_faces(const face_view *v, int64_t f0, int64_t f1, int64_t *cur,
                          int32_t *col, double *val, const double *vertices, int weights)
{
    if (v->fstart == NULL && v->arity == 3) {
        for (int64_t f = f0; f < f1; f++) {
            const int32_t *face = v->fvert + 3 * f;
            const int32_t a = face[0], b = face[1], c = face[2];
            if (a != b && b != c && c != a) {
                scatter_triangle(a, b, c, cur, col, val, vertices, weights);
                continue;
            }
            scatter_edge(a, b, c, cur, col, val, vertices, weights);
            scatter_edge(b, c, a, cur, col, val, vertices, weights);
            scatter_edge(c, a, b, cur, col, val, vertices, weights);
        }
        return;
    }
    for (int64_t f = f0; f < f1; f++) {
        const int64_t m = face_size(v, f);
        const int32_t *face = v->fvert + face_begin(v, f);
        for (int64_t k = 0; k < face_edges(m); k++) /* c is used for triangles only */
            scatter_edge(face[k], face[k + 1 < m ? k + 1 : 0], face[m == 3 ? (k + 2) % 3 : 0],
                         cur, col, val, vertices, weights);
    }
}

/* The builder behind ps_laplacian_from_faces and ps_laplacian_from_edges;
 * arguments are checked by the callers, except the faces themselves. */
static int build(int64_t n, const face_view *v, int64_t entries, const weight_rule *rule,
                 void *work, size_t work_size, ps_build_output *out)
{
    build_work w;
    int err = split_work(n, entries, work, work_size, &w);
    if (err != PS_OK)
        return err;
    const int T = w.threads;
    if ((err = build_apart(n, v, entries, rule, work, scratch_bytes(n, T), out)) != PS_OK)
        return err;
    const int64_t nf = v->nf;
    const double *vertices = rule->vertices;
    const int weights = rule->weights;
    int64_t *rowptr = out->rowptr;
    int32_t *col = out->col;
    double *val = out->val, *rowscale = out->rowscale, *diag = out->diag, *mass = out->mass;
    unsigned char *boundary_flag = out->boundary_flag;
    (void)T; /* without OpenMP */

    /* phase 1a: per-thread counts of a contiguous range of faces, checked
     * on the way; the first bad face is reported, as a serial scan would */
    int64_t bad = nf;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) reduction(min : bad) num_threads(T)
#endif
    for (int t = 0; t < T; t++) {
        int64_t f0, f1;
        chunk(nf, t, T, &f0, &f1);
        int64_t *cur = block64(w.cursor, t, n);
        if (n > 0)
            memset(cur, 0, (size_t)n * sizeof(int64_t));
        const int64_t b = count_faces(v, n, f0, f1, cur, weights);
        if (b < f1 && b < bad)
            bad = b;
    }
    if (bad < nf)
        return face_error(v, n, bad, weights);
    /* each thread's first slot per row: row i holds thread 0's entries,
     * then thread 1's, ...; rows split between the threads, which first
     * sum their rows' counts, then write the offsets from the sum of the
     * blocks before */
    int64_t block_base[PS_BUILD_MAX_THREADS];
    block_base[0] = 0; /* all one thread needs */
    if (T > 1) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(T)
#endif
        for (int t = 0; t < T; t++) {
            int64_t r0, r1, sum = 0;
            chunk(n, t, T, &r0, &r1);
            for (int u = 0; u < T; u++) {
                const int64_t *c = block64(w.cursor, u, n);
                for (int64_t i = r0; i < r1; i++)
                    sum += c[i];
            }
            block_base[t] = sum;
        }
        int64_t before = 0; /* the entries of the blocks before each */
        for (int t = 0; t < T; t++) {
            const int64_t here = block_base[t];
            block_base[t] = before;
            before += here;
        }
    }
    rowptr[0] = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(T)
#endif
    for (int t = 0; t < T; t++) {
        int64_t r0, r1, base = block_base[t];
        chunk(n, t, T, &r0, &r1);
        for (int64_t i = r0; i < r1; i++) {
            for (int u = 0; u < T; u++) {
                int64_t *c = block64(w.cursor, u, n) + i;
                const int64_t here = *c;
                *c = base;
                base += here;
            }
            rowptr[i + 1] = base;
        }
    }
    /* phase 1b: the scatter, in face order within each row */
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(T)
#endif
    for (int t = 0; t < T; t++) {
        int64_t f0, f1;
        chunk(nf, t, T, &f0, &f1);
        scatter_faces(v, f0, f1, block64(w.cursor, t, n), col, val, vertices, weights);
    }

    /* phases 2 and 3, rows split between the threads: each thread merges
     * its rows and packs them together from the start of its first row,
     * rows r0 .. r1-1 ending at block_end[t] */
    int first_err[PS_BUILD_MAX_THREADS];
    int64_t block_end[PS_BUILD_MAX_THREADS];
    int64_t block_empty[PS_BUILD_MAX_THREADS];
    int all_uniform = 1;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) reduction(& : all_uniform) num_threads(T)
#endif
    for (int t = 0; t < T; t++) {
        int64_t r0, r1;
        chunk(n, t, T, &r0, &r1);
        int32_t *mark = (int32_t *)(void *)block64(w.cursor, t, n);
        int32_t *cnt = block32(w.count, t, n);
        int marks_ready = 0, e = PS_OK;
        int64_t at = r0 < r1 ? rowptr[r0] : 0, nempty = 0;
        for (int64_t i = r0; i < r1; i++) {
            int row_uniform = 1;
            w.length[i] = merge_row(i, rowptr, at, col, weights == PS_WEIGHTS_COTANGENT ? val : NULL,
                                    cnt, n, mark, mark + n, &marks_ready);
            e = assign_row(rule, i, at, col, val, cnt, w.length, rowscale, diag, mass,
                           boundary_flag, &row_uniform);
            if (e != PS_OK)
                break;
            all_uniform &= row_uniform;
            at += w.length[i];
            nempty += w.length[i] == 0;
        }
        first_err[t] = e;
        block_end[t] = at;
        block_empty[t] = nempty;
    }
    for (int t = 0; t < T; t++) /* the lowest row's error, as serially */
        if (first_err[t] != PS_OK)
            return first_err[t];

    /* phase 4: the blocks moved together, in order (each lands at or below
     * where it is, after the one before it has moved), then the rows'
     * offsets */
    int64_t block_at[PS_BUILD_MAX_THREADS + 1];
    block_at[0] = 0;
    int64_t nempty = 0;
    for (int t = 0; t < T; t++) {
        int64_t r0, r1;
        chunk(n, t, T, &r0, &r1);
        const int64_t from = r0 < r1 ? rowptr[r0] : 0;
        const int64_t len = r0 < r1 ? block_end[t] - from : 0;
        if (len > 0 && from != block_at[t]) {
            memmove(col + block_at[t], col + from, (size_t)len * sizeof(int32_t));
            if (val != NULL)
                memmove(val + block_at[t], val + from, (size_t)len * sizeof(double));
        }
        block_at[t + 1] = block_at[t] + len;
        nempty += block_empty[t];
    }
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(T)
#endif
    for (int t = 0; t < T; t++) {
        int64_t r0, r1;
        chunk(n, t, T, &r0, &r1);
        int64_t at = block_at[t];
        for (int64_t i = r0; i < r1; i++) {
            rowptr[i] = at;
            at += w.length[i];
        }
    }
    rowptr[n] = block_at[T];
    out->nnz = block_at[T];
    out->nempty = nempty;
    out->uniform = all_uniform;
    return PS_OK;
}

int ps_laplacian_from_faces(int64_t n, const ps_faces *faces,
                            const ps_build_options *options, void *work,
                            size_t work_bytes, ps_build_output *out)
{
    ps_build_options opt;
    int err = check_common(n, options, out, &opt);
    if (err)
        return err;
    if (opt.boundary == PS_BOUNDARY_MESHLAB && opt.weights != PS_WEIGHTS_UNIFORM)
        return PS_EINVAL;
    int64_t bound;
    if ((err = ps_faces_entry_bound(faces, &bound)) != PS_OK)
        return err;
    if (bound > out->capacity)
        return PS_ECAPACITY;
    if (opt.weights != PS_WEIGHTS_UNIFORM && (err = check_vertices(n, opt.vertices)))
        return err;
    face_view v = {faces->nfaces, faces->fstart, faces->fvert,
                   faces->fstart != NULL ? 0 : faces->arity};
    weight_rule rule = {opt.weights, opt.boundary, 1, opt.vertices, opt.fixed};
    return build(n, &v, bound, &rule, work, work_bytes, out);
}

int ps_laplacian_from_edges(int64_t n, int64_t ne, const int32_t *edges,
                            const ps_build_options *options, void *work,
                            size_t work_bytes, ps_build_output *out)
{
    ps_build_options opt;
    int err = check_common(n, options, out, &opt);
    if (err)
        return err;
    if (opt.weights == PS_WEIGHTS_COTANGENT || opt.boundary == PS_BOUNDARY_MESHLAB)
        return PS_EINVAL;
    if (ne < 0 || !ps_fits2(ne, 2, sizeof(int32_t)))
        return PS_EINVAL;
    if (ne > 0 && edges == NULL)
        return PS_ENULL;
    if (ne > out->capacity / 2)
        return PS_ECAPACITY;
    if (opt.weights != PS_WEIGHTS_UNIFORM && (err = check_vertices(n, opt.vertices)))
        return err;
    face_view v = {ne, NULL, edges, 2};
    weight_rule rule = {opt.weights, opt.boundary, 0, opt.vertices, opt.fixed};
    return build(n, &v, 2 * ne, &rule, work, work_bytes, out);
}

size_t ps_operator_check_work_size(int64_t n)
{
    if (n < 0)
        return 0;
    if ((uint64_t)n > SIZE_MAX / sizeof(int32_t))
        return SIZE_MAX;
    return (size_t)n * sizeof(int32_t);
}

int ps_operator_check(const ps_operator *K, void *work, size_t work_bytes)
{
    if (K == NULL)
        return PS_ENULL;
    if (K->n < 0 || K->n > INT32_MAX)
        return PS_EINVAL;
    if (K->rowptr == NULL || K->diag == NULL)
        return PS_ENULL;
    if (K->val == NULL && K->rowscale == NULL)
        return PS_ENULL;
    const size_t need = ps_operator_check_work_size(K->n);
    if (work_bytes < need)
        return PS_ECAPACITY;
    if (work == NULL && need > 0)
        return PS_ENULL;
    if (K->rowptr[0] != 0)
        return PS_EINVAL;
    for (int64_t i = 0; i < K->n; i++) {
        if (K->rowptr[i + 1] < K->rowptr[i])
            return PS_EINVAL;
        if (!isfinite(K->diag[i]))
            return PS_ENONFINITE;
        if (K->val == NULL && !isfinite(K->rowscale[i]))
            return PS_ENONFINITE;
    }
    if (K->rowptr[K->n] > 0 && K->col == NULL)
        return PS_ENULL;
    ps_range r[4];
    const int nk = ps_operator_ranges(K, r);
    const ps_range w[1] = {{work, need}};
    if (nk < 0 || !ps_apart(w, 1, r, nk))
        return PS_EINVAL; /* entries beyond memory, or the markers inside K */
    /* mark[j] == i: column j was seen in row i (rows are < INT32_MAX) */
    int32_t *mark = (int32_t *)work;
    for (int64_t j = 0; j < K->n; j++)
        mark[j] = -1;
    for (int64_t i = 0; i < K->n; i++)
        for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++) {
            const int32_t j = K->col[k];
            if (j < 0 || (int64_t)j >= K->n)
                return PS_EINDEX;
            if (K->val != NULL && !isfinite(K->val[k]))
                return PS_ENONFINITE;
            if ((int64_t)j == i || mark[j] == (int32_t)i)
                return PS_EINVAL; /* a loop or a repeated column */
            mark[j] = (int32_t)i;
        }
    return PS_OK;
}
