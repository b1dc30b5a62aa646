/*
 * creases.c -- the crease-preserving uniform Laplacian of a polygon mesh
 * (ps_crease_laplacian; docs/domains.md, "Creases"; the Python rule is
 * pysmooth/operator/creases.py).
 *
 * An edge is a feature edge when it is not in exactly two faces, or when the
 * angle between the unit normals of its two faces (one flipped if the faces
 * traverse the edge in the same direction) exceeds the feature angle.  A
 * vertex on exactly two feature edges averages its two neighbours along
 * them; a vertex on one, or on three or more, has an empty row; every other
 * vertex averages all its neighbours.
 *
 * The edges are found by two stable counting sorts of the corner edges (by
 * the larger end, then by the smaller), which orders them as the Python
 * rule's stable argsort of lo * n + hi does, so each edge sees its two faces
 * in the same order and every floating-point operation on its normals is
 * the same, in the same order, as numpy's.  O(n + corners) time, no
 * allocation, no threads.
 */
#include "pysmooth.h"
#include "checks.h"
#include "threads.h"

#include <math.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* At most this many threads filter normals (each needs 8 bytes a face). */
#define PS_NORMALS_MAX_THREADS 8

/* numpy's NPY_PI, so that degrees are computed as np.degrees does */
#define PS_PI 3.141592653589793238462643383279502884

/* One corner edge: its ends, lo < hi, and face * 2 + (it runs lo -> hi). */
typedef struct corner_edge {
    int32_t lo, hi;
    int64_t fd;
} corner_edge;

/* flags of an edge after the walk (stored in fd of the compacted list) */
#define EDGE_FEATURE 1
#define EDGE_BOUNDARY 2

static size_t round8(uint64_t bytes)
{
    return (size_t)((bytes + 7u) & ~(uint64_t)7u);
}

int ps_crease_options_init(ps_crease_options *opt)
{
    if (opt == NULL)
        return PS_ENULL;
    memset(opt, 0, sizeof *opt);
    opt->angle = 45.0;
    return PS_OK;
}

size_t ps_crease_work_size(int64_t n, int64_t nfaces, int64_t ncorners)
{
    if (n < 0 || nfaces < 0 || ncorners < 0)
        return 0;
    if (!ps_fits2(ncorners, 2, sizeof(corner_edge)) || !ps_fits(n + 1, sizeof(int64_t)) ||
        !ps_fits2(nfaces, 3, sizeof(double)))
        return SIZE_MAX;
    const uint64_t total = (uint64_t)ncorners * 2u * sizeof(corner_edge) +
                           (uint64_t)(n + 1) * sizeof(int64_t) + round8((uint64_t)n) +
                           (uint64_t)nfaces * 3u * sizeof(double);
    if (total > PS_MAX_BYTES)
        return SIZE_MAX;
    return (size_t)total;
}

/* Stable counting sort of src[0 .. m-1] into dst by the key lo (by_lo) or
 * hi, with cnt of n + 1 entries as the bucket offsets. */
static void counting_sort(int64_t n, int64_t m, const corner_edge *src, corner_edge *dst,
                          int64_t *cnt, int by_lo)
{
    memset(cnt, 0, (size_t)(n + 1) * sizeof *cnt);
    for (int64_t k = 0; k < m; k++)
        cnt[(by_lo ? src[k].lo : src[k].hi) + 1]++;
    for (int64_t i = 0; i < n; i++)
        cnt[i + 1] += cnt[i];
    for (int64_t k = 0; k < m; k++)
        dst[cnt[by_lo ? src[k].lo : src[k].hi]++] = src[k];
}

/* Newell's area vector of each face, as pysmooth.operator.creases does it:
 * the sum over the corners, in order from 0.0, of cross(v_c, v_next). */
static void face_normals(const ps_faces *faces, const double *V, double *N)
{
    const int64_t nf = faces->nfaces;
    for (int64_t f = 0; f < nf; f++) {
        const int64_t s = faces->fstart ? faces->fstart[f] : f * faces->arity;
        const int64_t e = faces->fstart ? faces->fstart[f + 1] : s + faces->arity;
        double x = 0.0, y = 0.0, z = 0.0;
        for (int64_t c = s; c < e; c++) {
            const double *a = V + 3 * (int64_t)faces->fvert[c];
            const double *b = V + 3 * (int64_t)faces->fvert[c + 1 < e ? c + 1 : s];
            x += a[1] * b[2] - a[2] * b[1];
            y += a[2] * b[0] - a[0] * b[2];
            z += a[0] * b[1] - a[1] * b[0];
        }
        N[3 * f] = x;
        N[3 * f + 1] = y;
        N[3 * f + 2] = z;
    }
}

/* Whether the edge between faces f1, f2 (same: they run it the same way)
 * is sharper than angle degrees; 0 next to a face of zero normal. */
static int sharp(const double *N, int64_t f1, int64_t f2, int same, double angle)
{
    const double *a = N + 3 * f1, *b = N + 3 * f2;
    const double la = sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2]);
    const double lb = sqrt((b[0] * b[0] + b[1] * b[1]) + b[2] * b[2]);
    if (!(la > 0.0) || !(lb > 0.0))
        return 0;
    const double ua[3] = {a[0] / la, a[1] / la, a[2] / la};
    const double ub[3] = {b[0] / lb, b[1] / lb, b[2] / lb};
    double c = (ua[0] * ub[0] + ua[1] * ub[1]) + ua[2] * ub[2];
    if (same)
        c *= -1.0;
    c = c < -1.0 ? -1.0 : (c > 1.0 ? 1.0 : c);
    const double degrees = acos(c) * (180.0 / PS_PI);
    return degrees > angle; /* NaN (a NaN normal) is not sharp */
}

int ps_crease_laplacian(int64_t n, const ps_faces *faces, const ps_crease_options *opt,
                        void *work, size_t work_bytes, ps_build_output *out,
                        unsigned char *vertex_class)
{
    if (faces == NULL || opt == NULL || out == NULL)
        return PS_ENULL;
    if (out->rowptr == NULL || out->rowscale == NULL || out->diag == NULL)
        return PS_ENULL;
    if (opt->vertices == NULL && opt->normals == NULL)
        return PS_ENULL;
    if (n < 0 || n > INT32_MAX || out->capacity < 0 || opt->flags != 0)
        return PS_EINVAL;
    if (!(opt->angle >= 0.0 && opt->angle < 180.0))
        return PS_EINVAL;
    int64_t bound = 0;
    int err = ps_faces_entry_bound(faces, &bound);
    if (err != PS_OK)
        return err;
    const int64_t nf = faces->nfaces, nc = bound / 2;
    if (out->capacity > 0 && out->col == NULL)
        return PS_ENULL;
    if (!ps_fits(out->capacity, sizeof(double)) || !ps_fits(n + 1, sizeof(int64_t)))
        return PS_EINVAL;
    const size_t need = ps_crease_work_size(n, nf, nc);
    if (need == SIZE_MAX || work_bytes < need)
        return PS_ECAPACITY;
    if (need > 0 && work == NULL)
        return PS_ENULL;
    /* the buffers written must be apart from each other and from the inputs */
    const uint64_t nb = (uint64_t)n, cap = (uint64_t)out->capacity;
    const ps_range w[] = {
        {out->rowptr, (nb + 1) * sizeof(int64_t)}, {out->col, cap * sizeof(int32_t)},
        {out->val, cap * sizeof(double)},          {out->rowscale, nb * sizeof(double)},
        {out->diag, nb * sizeof(double)},          {out->mass, nb * sizeof(double)},
        {out->boundary_flag, nb},                  {vertex_class, nb},
        {work, (uint64_t)need},
    };
    const ps_range r[] = {
        {faces->fstart, faces->fstart ? (uint64_t)(nf + 1) * sizeof(int64_t) : 0},
        {faces->fvert, (uint64_t)nc * sizeof(int32_t)},
        {opt->vertices, opt->normals ? 0 : nb * 3u * sizeof(double)},
        {opt->normals, (uint64_t)nf * 3u * sizeof(double)},
        {opt->fixed, nb},
    };
    if (!ps_apart(w, (int)(sizeof w / sizeof *w), r, (int)(sizeof r / sizeof *r)))
        return PS_EINVAL;
    for (int64_t c = 0; c < nc; c++)
        if (faces->fvert[c] < 0 || faces->fvert[c] >= n)
            return PS_EINDEX;
    if (opt->normals == NULL) {
        for (int64_t k = 0; k < 3 * n; k++)
            if (!isfinite(opt->vertices[k]))
                return PS_ENONFINITE;
    } else {
        for (int64_t k = 0; k < 3 * nf; k++)
            if (!isfinite(opt->normals[k]))
                return PS_ENONFINITE;
    }

    /* the scratch: two corner-edge lists, n + 1 counters, n classes, normals */
    corner_edge *A = (corner_edge *)work;
    corner_edge *B = A + nc;
    int64_t *cnt = (int64_t *)(void *)(B + nc);
    unsigned char *cls = (unsigned char *)(cnt + n + 1);
    double *N = (double *)(void *)(cls + round8(nb));
    const double *normals = opt->normals;
    if (normals == NULL) {
        face_normals(faces, opt->vertices, N);
        normals = N;
    }

    /* corner edges without self-edges, in corner order */
    int64_t m = 0;
    for (int64_t f = 0; f < nf; f++) {
        const int64_t s = faces->fstart ? faces->fstart[f] : f * faces->arity;
        const int64_t e = faces->fstart ? faces->fstart[f + 1] : s + faces->arity;
        for (int64_t c = s; c < e; c++) {
            const int32_t u = faces->fvert[c], v = faces->fvert[c + 1 < e ? c + 1 : s];
            if (u == v)
                continue;
            A[m].lo = u < v ? u : v;
            A[m].hi = u < v ? v : u;
            A[m].fd = 2 * f + (u < v);
            m++;
        }
    }
    counting_sort(n, m, A, B, cnt, 0);
    counting_sort(n, m, B, A, cnt, 1);

    /* one pass over the runs of equal (lo, hi): the edges, compacted into B
     * (fd holds EDGE_* flags), and the feature edges of each vertex */
    int64_t ne = 0;
    memset(cnt, 0, (size_t)(n + 1) * sizeof *cnt);
    for (int64_t k = 0; k < m;) {
        int64_t l = k + 1;
        while (l < m && A[l].lo == A[k].lo && A[l].hi == A[k].hi)
            l++;
        int64_t flag = 0;
        if (l - k != 2) {
            flag = EDGE_FEATURE | (l - k == 1 ? EDGE_BOUNDARY : 0);
        } else if (sharp(normals, A[k].fd >> 1, A[k + 1].fd >> 1,
                         (A[k].fd & 1) == (A[k + 1].fd & 1), opt->angle)) {
            flag = EDGE_FEATURE;
        }
        B[ne].lo = A[k].lo;
        B[ne].hi = A[k].hi;
        B[ne].fd = flag;
        if (flag & EDGE_FEATURE) {
            cnt[A[k].lo]++;
            cnt[A[k].hi]++;
        }
        ne++;
        k = l;
    }
    for (int64_t i = 0; i < n; i++)
        cls[i] = cnt[i] == 0 ? PS_CREASE_FREE : (cnt[i] == 2 ? PS_CREASE_CURVE : PS_CREASE_CORNER);

    /* entries per row: free rows every edge, curve rows their feature
     * edges, corners and fixed vertices none */
    memset(cnt, 0, (size_t)(n + 1) * sizeof *cnt);
#define PS_KEEPS(row, flag)                                                      \
    (cls[row] != PS_CREASE_CORNER && (opt->fixed == NULL || !opt->fixed[row]) && \
     (cls[row] == PS_CREASE_FREE || ((flag) & EDGE_FEATURE)))
    for (int64_t k = 0; k < ne; k++) {
        cnt[B[k].lo] += PS_KEEPS(B[k].lo, B[k].fd);
        cnt[B[k].hi] += PS_KEEPS(B[k].hi, B[k].fd);
    }
    int64_t nnz = 0;
    for (int64_t i = 0; i < n; i++)
        nnz += cnt[i];
    if (nnz > out->capacity)
        return PS_ECAPACITY;

    /* the outputs; rows get their columns in increasing order, since the
     * edges are sorted by (lo, hi): first the edges (c, i), c < i, then (i, c) */
    int64_t nempty = 0;
    out->rowptr[0] = 0;
    for (int64_t i = 0; i < n; i++) {
        const int64_t len = cnt[i];
        out->rowptr[i + 1] = out->rowptr[i] + len;
        cnt[i] = out->rowptr[i]; /* the row's write cursor */
        out->rowscale[i] = len > 0 ? 1.0 / (double)len : 0.0;
        out->diag[i] = len > 0 ? 1.0 : 0.0;
        if (out->mass != NULL)
            out->mass[i] = (double)len;
        if (out->boundary_flag != NULL)
            out->boundary_flag[i] = 0;
        if (vertex_class != NULL)
            vertex_class[i] = cls[i];
        nempty += len == 0;
    }
    for (int64_t k = 0; k < ne; k++) {
        const int32_t lo = B[k].lo, hi = B[k].hi;
        if (PS_KEEPS(lo, B[k].fd))
            out->col[cnt[lo]++] = hi;
        if (PS_KEEPS(hi, B[k].fd))
            out->col[cnt[hi]++] = lo;
        if (out->boundary_flag != NULL && (B[k].fd & EDGE_BOUNDARY))
            out->boundary_flag[lo] = out->boundary_flag[hi] = 1;
    }
#undef PS_KEEPS
    if (out->val != NULL)
        for (int64_t i = 0; i < n; i++)
            for (int64_t k = out->rowptr[i]; k < out->rowptr[i + 1]; k++)
                out->val[k] = out->rowscale[i];
    out->nnz = nnz;
    out->nempty = nempty;
    out->uniform = 1;
    return PS_OK;
}

/* ------------------------------------------------ bilateral normal filter */

static int normals_threads_wanted(void)
{
#ifdef _OPENMP
    const int t = omp_get_max_threads();
    return t < 1 ? 1 : (t > PS_NORMALS_MAX_THREADS ? PS_NORMALS_MAX_THREADS : t);
#else
    return 1;
#endif
}

/* Scratch of the normal filter on t threads: the vertex-to-face index, the
 * centroids, areas and sums, and per thread a marker and a list per face.
 * SIZE_MAX when it does not fit. */
static size_t normals_bytes(int64_t n, int64_t nfaces, int64_t ncorners, int t)
{
    if (n < 0 || nfaces < 0 || ncorners < 0)
        return 0;
    if (!ps_fits(n + 1, sizeof(int64_t)) || !ps_fits(ncorners, sizeof(int32_t)) ||
        !ps_fits3(nfaces, 8, t, sizeof(double)))
        return SIZE_MAX;
    const uint64_t total = (uint64_t)(n + 1) * sizeof(int64_t) +
                           round8((uint64_t)ncorners * sizeof(int32_t)) +
                           (uint64_t)nfaces * 7u * sizeof(double) +
                           (uint64_t)t * (uint64_t)nfaces * 2u * sizeof(int32_t);
    if (total > PS_MAX_BYTES)
        return SIZE_MAX;
    return (size_t)total;
}

size_t ps_crease_normals_work_size(int64_t n, int64_t nfaces, int64_t ncorners)
{
    return normals_bytes(n, nfaces, ncorners, normals_threads_wanted());
}

/* Restores the max-heap order of a[0 .. end-1] below root. */
static void sift_down(int32_t *a, int64_t root, int64_t end)
{
    for (;;) {
        int64_t child = 2 * root + 1;
        if (child >= end)
            return;
        if (child + 1 < end && a[child] < a[child + 1])
            child++;
        if (a[root] >= a[child])
            return;
        const int32_t t = a[root];
        a[root] = a[child];
        a[child] = t;
        root = child;
    }
}

/* Sorts a[0 .. len-1] increasingly (the faces around one face: a few
 * sorted runs, so insertion sort, with a heap sort for long lists). */
static void sort_faces(int32_t *a, int64_t len)
{
    if (len <= 64) {
        for (int64_t k = 1; k < len; k++) {
            const int32_t x = a[k];
            int64_t l = k;
            for (; l > 0 && a[l - 1] > x; l--)
                a[l] = a[l - 1];
            a[l] = x;
        }
        return;
    }
    /* heap sort: O(len log len), no scratch */
    for (int64_t start = len / 2 - 1; start >= 0; start--)
        sift_down(a, start, len);
    for (int64_t end = len - 1; end > 0; end--) {
        const int32_t t = a[0];
        a[0] = a[end];
        a[end] = t;
        sift_down(a, 0, end);
    }
}

/* One iteration's weighted sums for faces first .. last-1 into sum, with a
 * thread's own nf markers (mark) and neighbour list (list). */
static void filter_faces(const ps_faces *faces, int64_t first, int64_t last,
                         const int64_t *vstart, const int32_t *vface, const double *normals,
                         const double *cent, const double *area, double two_h2, double inv_s2,
                         int32_t *mark, int32_t *list, double *sum)
{
    for (int64_t f = 0; f < faces->nfaces; f++)
        mark[f] = -1;
    for (int64_t f = first; f < last; f++) {
        /* the faces sharing a vertex with f (f too), increasing */
        const int64_t s = faces->fstart ? faces->fstart[f] : f * faces->arity;
        const int64_t e = faces->fstart ? faces->fstart[f + 1] : s + faces->arity;
        int64_t len = 0;
        for (int64_t c = s; c < e; c++) {
            const int32_t v = faces->fvert[c];
            for (int64_t k = vstart[v]; k < vstart[v + 1]; k++) {
                const int32_t g = vface[k];
                if (mark[g] != (int32_t)f) {
                    mark[g] = (int32_t)f;
                    list[len++] = g;
                }
            }
        }
        sort_faces(list, len);
        const double *ni = normals + 3 * f, *ci = cent + 3 * f;
        double x = 0.0, y = 0.0, z = 0.0;
        for (int64_t k = 0; k < len; k++) {
            const int64_t g = list[k];
            const double *nj = normals + 3 * g, *cj = cent + 3 * g;
            const double g0 = ci[0] - cj[0], g1 = ci[1] - cj[1], g2 = ci[2] - cj[2];
            const double spatial = area[g] * exp(-((g0 * g0 + g1 * g1) + g2 * g2) / two_h2);
            const double dot = (ni[0] * nj[0] + ni[1] * nj[1]) + ni[2] * nj[2];
            const double wgt = spatial * exp((dot - 1.0) * inv_s2);
            x += wgt * nj[0];
            y += wgt * nj[1];
            z += wgt * nj[2];
        }
        sum[3 * f] = x;
        sum[3 * f + 1] = y;
        sum[3 * f + 2] = z;
    }
}

int ps_crease_normals(int64_t n, const ps_faces *faces, const double *vertices,
                      int64_t iterations, double h, double sigma_normal, void *work,
                      size_t work_bytes, double *normals)
{
    if (faces == NULL || vertices == NULL || normals == NULL)
        return PS_ENULL;
    if (n < 0 || n > INT32_MAX || iterations < 0 || !(h > 0.0) || !isfinite(h) ||
        !(sigma_normal > 0.0) || !isfinite(sigma_normal))
        return PS_EINVAL;
    int64_t bound = 0;
    int err = ps_faces_entry_bound(faces, &bound);
    if (err != PS_OK)
        return err;
    const int64_t nf = faces->nfaces, nc = bound / 2;
    if (nf > INT32_MAX)
        return PS_EINVAL;
    const size_t need = normals_bytes(n, nf, nc, 1);
    if (need == SIZE_MAX || work_bytes < need)
        return PS_ECAPACITY;
    if (need > 0 && work == NULL)
        return PS_ENULL;
    /* threads: as many as the scratch holds markers for (the result does
     * not depend on it: every face is summed by one thread, in order) */
    int threads = nf > 65536 ? normals_threads_wanted() : 1;
    while (threads > 1 && normals_bytes(n, nf, nc, threads) > work_bytes)
        threads--;
    threads = ps_internal_threads_affordable(threads);
    const uint64_t nb = (uint64_t)n;
    const ps_range w[] = {{normals, (uint64_t)nf * 3u * sizeof(double)},
                          {work, (uint64_t)normals_bytes(n, nf, nc, threads)}};
    const ps_range r[] = {
        {faces->fstart, faces->fstart ? (uint64_t)(nf + 1) * sizeof(int64_t) : 0},
        {faces->fvert, (uint64_t)nc * sizeof(int32_t)},
        {vertices, nb * 3u * sizeof(double)},
    };
    if (!ps_apart(w, 2, r, 3))
        return PS_EINVAL;
    for (int64_t c = 0; c < nc; c++)
        if (faces->fvert[c] < 0 || faces->fvert[c] >= n)
            return PS_EINDEX;
    for (int64_t k = 0; k < 3 * n; k++)
        if (!isfinite(vertices[k]))
            return PS_ENONFINITE;

    int64_t *vstart = (int64_t *)work;                    /* n + 1        */
    int32_t *vface = (int32_t *)(void *)(vstart + n + 1); /* nc           */
    double *cent = (double *)(void *)((unsigned char *)vface + round8((uint64_t)nc * 4u));
    double *area = cent + 3 * nf;                         /* nf           */
    double *sum = area + nf;                              /* 3 nf         */
    int32_t *marks = (int32_t *)(void *)(sum + 3 * nf);   /* threads x 2 nf */

    /* areas (the lengths of Newell's vectors, in sum first: coordinates so
     * large that they overflow are refused before normals is written) */
    face_normals(faces, vertices, sum);
    for (int64_t f = 0; f < nf; f++) {
        const double *a = sum + 3 * f;
        area[f] = sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2]);
        if (!isfinite(area[f]))
            return PS_ENONFINITE;
    }
    for (int64_t f = 0; f < nf; f++) {
        const int64_t s = faces->fstart ? faces->fstart[f] : f * faces->arity;
        const int64_t e = faces->fstart ? faces->fstart[f + 1] : s + faces->arity;
        double x = 0.0, y = 0.0, z = 0.0;
        for (int64_t c = s; c < e; c++) {
            const double *v = vertices + 3 * (int64_t)faces->fvert[c];
            x += v[0];
            y += v[1];
            z += v[2];
        }
        const double size = (double)(e - s > 1 ? e - s : 1);
        cent[3 * f] = x / size;
        cent[3 * f + 1] = y / size;
        cent[3 * f + 2] = z / size;
        if (!isfinite(cent[3 * f]) || !isfinite(cent[3 * f + 1]) || !isfinite(cent[3 * f + 2]))
            return PS_ENONFINITE;
    }
    /* the unit normals */
    for (int64_t f = 0; f < nf; f++) {
        const double *a = sum + 3 * f, len = area[f];
        double *u = normals + 3 * f;
        if (len > 0.0) {
            u[0] = a[0] / len;
            u[1] = a[1] / len;
            u[2] = a[2] / len;
        } else {
            u[0] = u[1] = u[2] = 0.0;
        }
    }
    if (iterations == 0 || nf == 0)
        return PS_OK;
    /* the faces of each vertex, in increasing order */
    memset(vstart, 0, (size_t)(n + 1) * sizeof *vstart);
    for (int64_t c = 0; c < nc; c++)
        vstart[faces->fvert[c] + 1]++;
    for (int64_t i = 0; i < n; i++)
        vstart[i + 1] += vstart[i];
    for (int64_t f = 0; f < nf; f++) {
        const int64_t s = faces->fstart ? faces->fstart[f] : f * faces->arity;
        const int64_t e = faces->fstart ? faces->fstart[f + 1] : s + faces->arity;
        for (int64_t c = s; c < e; c++)
            vface[vstart[faces->fvert[c]]++] = (int32_t)f;
    }
    for (int64_t i = n; i > 0; i--)
        vstart[i] = vstart[i - 1];
    vstart[0] = 0;

    const double inv_s2 = 1.0 / (sigma_normal * sigma_normal), two_h2 = 2.0 * h * h;
    for (int64_t it = 0; it < iterations; it++) {
        PS_PARALLEL_FOR(threads)
        for (int t = 0; t < threads; t++) {
            int32_t *mark = marks + (int64_t)t * 2 * nf;
            const int64_t rest = nf % threads;
            const int64_t first = nf / threads * t + (t < rest ? t : rest);
            const int64_t last = first + nf / threads + (t < rest);
            filter_faces(faces, first, last, vstart, vface, normals, cent, area, two_h2, inv_s2,
                         mark, mark + nf, sum);
        }
        for (int64_t f = 0; f < nf; f++) {
            const double *a = sum + 3 * f;
            const double len = sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2]);
            if (!isfinite(len))
                return PS_ENONFINITE; /* weights overflowed: normals are undefined */
            if (len > 0.0) { /* else the normal stays as it was */
                normals[3 * f] = a[0] / len;
                normals[3 * f + 1] = a[1] / len;
                normals[3 * f + 2] = a[2] / len;
            }
        }
    }
    for (int64_t f = 0; f < nf; f++)
        if (!(area[f] > 0.0))
            normals[3 * f] = normals[3 * f + 1] = normals[3 * f + 2] = 0.0;
    return PS_OK;
}
