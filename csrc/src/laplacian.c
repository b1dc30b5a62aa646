/*
 * laplacian.c -- builds the sparse operator K = diag(s) - W of a mesh or a
 * graph (paper section 2, eq. 2.2): CSR of the off-diagonal weights plus the
 * diagonal.  Three phases, each O(entries):
 *   1. scatter every directed half-edge (a -> b) into row a (counting sort);
 *   2. merge the repeats within each row, keeping how many faces
 *      contributed to each entry (1 = boundary edge) and summed weights;
 *   3. turn multiplicities / cotangents / lengths into row weights.
 */
#include "pysmooth.h"

#include <math.h>
#include <string.h>

/* Scratch layout shared by both builders. */
typedef struct build_work {
    int64_t *cursor;  /* n: next free slot per row during the scatter */
    int32_t *mark;    /* n: the merge's markers (reuses cursor's space) */
    int32_t *pos;     /* n: the merge's positions (idem)               */
    int32_t *count;   /* cap: how many faces / edges gave this entry  */
} build_work;

size_t ps_laplacian_work_size(int64_t n, int64_t cap)
{
    if (n < 0 || cap < 0)
        return 0;
    /* saturate rather than wrap: no buffer of SIZE_MAX bytes exists */
    if ((uint64_t)n > SIZE_MAX / sizeof(int64_t) ||
        (uint64_t)cap > SIZE_MAX / sizeof(int32_t) ||
        (size_t)n * sizeof(int64_t) > SIZE_MAX - (size_t)cap * sizeof(int32_t))
        return SIZE_MAX;
    return (size_t)n * sizeof(int64_t) + (size_t)cap * sizeof(int32_t);
}

static int split_work(int64_t n, int64_t cap, void *work, size_t work_size,
                      build_work *w)
{
    if (work_size < ps_laplacian_work_size(n, cap))
        return PS_ECAPACITY;
    if (work == NULL && ps_laplacian_work_size(n, cap) > 0)
        return PS_ENULL;
    w->cursor = (int64_t *)work;
    w->mark = (int32_t *)work;
    w->pos = (int32_t *)work + n;
    w->count = (int32_t *)(void *)((char *)work + (size_t)n * sizeof(int64_t));
    return PS_OK;
}

int ps_faces_entry_bound(const ps_faces *faces, int64_t *bound)
{
    if (faces == NULL || bound == NULL)
        return PS_ENULL;
    if (faces->nfaces < 0)
        return PS_EINVAL;
    if (faces->nfaces > 0 && (faces->fstart == NULL || faces->fvert == NULL))
        return PS_ENULL;
    int64_t total = faces->nfaces > 0 ? faces->fstart[faces->nfaces] : 0;
    if (total < 0 || (faces->nfaces > 0 && faces->fstart[0] != 0))
        return PS_EINVAL;
    if (total > INT64_MAX / 2)
        return PS_EINVAL;
    *bound = 2 * total;
    return PS_OK;
}

/* ------------------------------------------------------------ row merging */

/*
 * Phase 2 without sorting: a row's repeated columns are found with a
 * per-vertex marker (mark[j] == i: column j was already seen in row i, at
 * relative position pos[j]).  Rows keep the order of first appearance, which
 * is deterministic (face order).  cnt[k] counts how many times the column
 * was scattered (faces sharing the edge); acc, when not NULL, is summed.
 * mark and pos are scratch of n entries each; rows are compacted to the
 * front and rowptr is rewritten.
 */
static void merge_rows(int64_t n, int64_t *rowptr, int32_t *col, double *acc,
                       int32_t *cnt, int32_t *mark, int32_t *pos)
{
    for (int64_t j = 0; j < n; j++)
        mark[j] = -1;
    int64_t out = 0;
    int64_t start = rowptr[0];
    for (int64_t i = 0; i < n; i++) {
        const int64_t end = rowptr[i + 1];
        const int64_t row0 = out;
        rowptr[i] = out;
        for (int64_t k = start; k < end; k++) {
            const int32_t j = col[k];
            if (mark[j] == (int32_t)i) {
                const int64_t at = row0 + pos[j];
                cnt[at]++;
                if (acc != NULL)
                    acc[at] += acc[k];
            } else {
                mark[j] = (int32_t)i;
                pos[j] = (int32_t)(out - row0);
                col[out] = j;
                cnt[out] = 1;
                if (acc != NULL)
                    acc[out] = acc[k];
                out++;
            }
        }
        start = end;
    }
    rowptr[n] = out;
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

/* Phase 3: turns merged entries (acc = summed cotangent weight, cnt =
 * multiplicity) into the final operator.  Rows are rewritten in place and
 * compacted again when the MESHLAB rule drops interior edges of boundary
 * vertices or a fixed row is emptied. */
static int assign_weights(int64_t n, const weight_rule *r, int64_t *rowptr,
                          int32_t *col, double *val, int32_t *cnt,
                          double *rowscale, double *diag, double *mass,
                          unsigned char *bflag, int *uniform)
{
    int all_uniform = 1;
    int64_t out = 0;
    int64_t start = rowptr[0];
    for (int64_t i = 0; i < n; i++) {
        int64_t end = rowptr[i + 1];
        int on_boundary = 0;
        if (r->from_faces) {
            for (int64_t k = start; k < end; k++)
                if (cnt[k] == 1)
                    on_boundary = 1;
        } else {
            on_boundary = (end - start) == 1;
        }
        if (bflag != NULL)
            bflag[i] = (unsigned char)on_boundary;

        int emptied = (r->fixed != NULL && r->fixed[i]) ||
                      (r->boundary == PS_BOUNDARY_FIXED && on_boundary);
        int meshlab_border = r->boundary == PS_BOUNDARY_MESHLAB && on_boundary;
        int64_t row0 = out;
        double sum = 0.0, first = 0.0;
        int row_uniform = 1;
        for (int64_t k = start; k < end && !emptied; k++) {
            double a;
            if (meshlab_border && cnt[k] != 1)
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
                a = (double)cnt[k]; /* one count per incident face */
            else
                a = 1.0;
            if (out == row0)
                first = a;
            else if (a != first)
                row_uniform = 0;
            col[out] = col[k];
            if (val != NULL)
                val[out] = a;
            sum += a;
            out++;
        }
        int64_t len = out - row0;
        if (mass != NULL)
            mass[i] = sum;
        if (len == 0) {
            diag[i] = 0.0;
            rowscale[i] = 0.0;
        } else if (meshlab_border) {
            /* (x_i + sum_b x_b) / (1 + nb): the vertex itself is one of
             * the terms, so the off-diagonal weight is 1 / (1 + nb). */
            double w = 1.0 / (1.0 + (double)len);
            if (val != NULL)
                for (int64_t k = row0; k < out; k++)
                    val[k] = w;
            rowscale[i] = w;
            diag[i] = (double)len * w;
            if (mass != NULL)
                mass[i] = 1.0 + (double)len;
        } else {
            if (!(sum > 0.0) || !isfinite(sum))
                return PS_EDEGENERATE;
            if (val != NULL)
                for (int64_t k = row0; k < out; k++)
                    val[k] /= sum;
            else if (!row_uniform)
                return PS_ECAPACITY; /* unequal weights need the val array */
            if (!row_uniform)
                all_uniform = 0;
            rowscale[i] = row_uniform ? 1.0 / (double)len : 0.0;
            diag[i] = 1.0;
        }
        rowptr[i] = row0;
        start = end;
    }
    rowptr[n] = out;
    /* uniform weights are exact only if every row is 1/len exactly */
    if (all_uniform && val != NULL)
        for (int64_t i = 0; i < n && all_uniform; i++)
            for (int64_t k = rowptr[i]; k < rowptr[i + 1]; k++)
                if (val[k] != rowscale[i]) {
                    all_uniform = 0;
                    break;
                }
    if (uniform != NULL)
        *uniform = all_uniform;
    return PS_OK;
}

/* ------------------------------------------------------------ builders */

static int check_common(int64_t n, int weights, int boundary, int64_t cap,
                        const int64_t *rowptr, const int32_t *col,
                        const double *val, const double *rowscale,
                        const double *diag)
{
    if (n < 0 || n > INT32_MAX || cap < 0)
        return PS_EINVAL;
    if (weights < PS_WEIGHTS_UNIFORM || weights > PS_WEIGHTS_INVERSE_LENGTH)
        return PS_EINVAL;
    if (boundary < PS_BOUNDARY_GRAPH || boundary > PS_BOUNDARY_MESHLAB)
        return PS_EINVAL;
    if (rowptr == NULL || rowscale == NULL || diag == NULL)
        return PS_ENULL;
    if (cap > 0 && (col == NULL || (val == NULL && weights != PS_WEIGHTS_UNIFORM)))
        return PS_ENULL;
    return PS_OK;
}

int ps_laplacian_from_faces(int64_t n, const ps_faces *faces,
                            const double *vertices, int weights, int boundary,
                            const unsigned char *fixed, int64_t cap,
                            void *work, size_t work_size,
                            int64_t *rowptr, int32_t *col, double *val,
                            double *rowscale, double *diag, double *mass,
                            unsigned char *boundary_flag, int *uniform)
{
    int err = check_common(n, weights, boundary, cap, rowptr, col, val,
                           rowscale, diag);
    if (err)
        return err;
    if (boundary == PS_BOUNDARY_MESHLAB && weights != PS_WEIGHTS_UNIFORM)
        return PS_EINVAL;
    int64_t bound;
    if ((err = ps_faces_entry_bound(faces, &bound)) != PS_OK)
        return err;
    if (bound > cap)
        return PS_ECAPACITY;
    if (weights != PS_WEIGHTS_UNIFORM && (err = check_vertices(n, vertices)))
        return err;
    build_work w;
    if ((err = split_work(n, cap, work, work_size, &w)) != PS_OK)
        return err;

    const int64_t nf = faces->nfaces;
    const int64_t *fs = faces->fstart;
    const int32_t *fv = faces->fvert;
    for (int64_t f = 0; f < nf; f++) {
        if (fs[f + 1] < fs[f])
            return PS_EINVAL;
        int64_t m = fs[f + 1] - fs[f];
        if (weights == PS_WEIGHTS_COTANGENT && m != 3)
            return PS_ENOTTRI;
        for (int64_t k = fs[f]; k < fs[f + 1]; k++)
            if (fv[k] < 0 || (int64_t)fv[k] >= n)
                return PS_EINDEX;
    }

    /* phase 1: count and scatter the half-edges of every face */
    memset(rowptr, 0, (size_t)(n + 1) * sizeof(int64_t));
    for (int64_t f = 0; f < nf; f++) {
        int64_t m = fs[f + 1] - fs[f];
        if (m < 2)
            continue;
        for (int64_t k = 0; k < m; k++) {
            int32_t a = fv[fs[f] + k], b = fv[fs[f] + (k + 1) % m];
            if (m == 2 && k == 1)
                break; /* a two-vertex face is a single edge */
            if (a == b)
                continue;
            rowptr[a + 1]++;
            rowptr[b + 1]++;
        }
    }
    for (int64_t i = 0; i < n; i++) {
        rowptr[i + 1] += rowptr[i];
        w.cursor[i] = rowptr[i];
    }
    for (int64_t f = 0; f < nf; f++) {
        int64_t m = fs[f + 1] - fs[f];
        if (m < 2)
            continue;
        for (int64_t k = 0; k < m; k++) {
            if (m == 2 && k == 1)
                break;
            const int32_t *face = fv + fs[f];
            int32_t a = face[k], b = face[(k + 1) % m];
            if (a == b)
                continue;
            double cot = 0.0;
            if (weights == PS_WEIGHTS_COTANGENT) {
                int32_t c = face[(k + 2) % 3];
                cot = 0.5 * cot_at(vertices + 3 * (int64_t)a,
                                   vertices + 3 * (int64_t)b,
                                   vertices + 3 * (int64_t)c);
            }
            int64_t pa = w.cursor[a]++, pb = w.cursor[b]++;
            col[pa] = b;
            col[pb] = a;
            if (weights == PS_WEIGHTS_COTANGENT) {
                val[pa] = cot;
                val[pb] = cot;
            }
        }
    }

    /* phases 2 and 3 */
    merge_rows(n, rowptr, col, weights == PS_WEIGHTS_COTANGENT ? val : NULL,
               w.count, w.mark, w.pos);
    weight_rule rule = {weights, boundary, 1, vertices, fixed};
    return assign_weights(n, &rule, rowptr, col, val, w.count, rowscale, diag,
                          mass, boundary_flag, uniform);
}

int ps_laplacian_from_edges(int64_t n, int64_t ne, const int32_t *edges,
                            const double *vertices, int weights, int boundary,
                            const unsigned char *fixed, int64_t cap,
                            void *work, size_t work_size,
                            int64_t *rowptr, int32_t *col, double *val,
                            double *rowscale, double *diag, double *mass,
                            unsigned char *boundary_flag, int *uniform)
{
    int err = check_common(n, weights, boundary, cap, rowptr, col, val,
                           rowscale, diag);
    if (err)
        return err;
    if (weights == PS_WEIGHTS_COTANGENT || boundary == PS_BOUNDARY_MESHLAB)
        return PS_EINVAL;
    if (ne < 0)
        return PS_EINVAL;
    if (ne > 0 && edges == NULL)
        return PS_ENULL;
    if (ne > cap / 2)
        return PS_ECAPACITY;
    if (weights != PS_WEIGHTS_UNIFORM && (err = check_vertices(n, vertices)))
        return err;
    build_work w;
    if ((err = split_work(n, cap, work, work_size, &w)) != PS_OK)
        return err;
    for (int64_t e = 0; e < 2 * ne; e++)
        if (edges[e] < 0 || (int64_t)edges[e] >= n)
            return PS_EINDEX;

    memset(rowptr, 0, (size_t)(n + 1) * sizeof(int64_t));
    for (int64_t e = 0; e < ne; e++) {
        int32_t a = edges[2 * e], b = edges[2 * e + 1];
        if (a == b)
            continue;
        rowptr[a + 1]++;
        rowptr[b + 1]++;
    }
    for (int64_t i = 0; i < n; i++) {
        rowptr[i + 1] += rowptr[i];
        w.cursor[i] = rowptr[i];
    }
    for (int64_t e = 0; e < ne; e++) {
        int32_t a = edges[2 * e], b = edges[2 * e + 1];
        if (a == b)
            continue;
        int64_t pa = w.cursor[a]++, pb = w.cursor[b]++;
        col[pa] = b;
        col[pb] = a;
    }
    merge_rows(n, rowptr, col, NULL, w.count, w.mark, w.pos);
    weight_rule rule = {weights, boundary, 0, vertices, fixed};
    return assign_weights(n, &rule, rowptr, col, val, w.count, rowscale, diag,
                          mass, boundary_flag, uniform);
}

int ps_operator_check(const ps_operator *K)
{
    if (K == NULL)
        return PS_ENULL;
    if (K->n < 0 || K->n > INT32_MAX)
        return PS_EINVAL;
    if (K->rowptr == NULL || K->diag == NULL)
        return PS_ENULL;
    if (K->val == NULL && K->rowscale == NULL)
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
    for (int64_t k = 0; k < K->rowptr[K->n]; k++) {
        if (K->col[k] < 0 || (int64_t)K->col[k] >= K->n)
            return PS_EINDEX;
        if (K->val != NULL && !isfinite(K->val[k]))
            return PS_ENONFINITE;
    }
    return PS_OK;
}
