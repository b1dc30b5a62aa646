/*
 * reorder.c -- a locality-improving vertex order for the operator, and the
 * operator renumbered in that order.  Mat-vecs gather neighbour rows; when
 * neighbours have nearby numbers those rows share cache lines, which on
 * meshes whose vertices were appended out of order (subdivision, merging)
 * makes a pass several times faster.  Breadth-first (Cuthill-McKee) order:
 * O(n + entries); ps_operator_bfs_renumber finds it and writes the
 * renumbered operator in the same sweep.  ps_split_vertices halves a mesh
 * along its longest side, and ps_operator_bfs_renumber_parts numbers such
 * parts one after the other, each swept by its own thread.
 */
#include "pysmooth.h"
#include "checks.h"
#include "threads.h"

#include <math.h>
#include <string.h>

/* The graph of n >= 1 rows (rowptr, col) as the functions below read it:
 * rowptr starts at 0 and never decreases (PS_EINVAL; *nnz receives
 * rowptr[n]), every column lies in 0 .. n-1 (PS_EINDEX), col is there when
 * there are entries (PS_ENULL).  O(n + entries), before anything is
 * written, so that an error leaves the outputs as they were. */
static int check_graph(int64_t n, const int64_t *rowptr, const int32_t *col, int64_t *nnz)
{
    if (rowptr[0] != 0)
        return PS_EINVAL;
    int bad = 0;
    const int T = ps_internal_parallel_threads(n);
    (void)T; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(| : bad) num_threads(T) if (T > 1)
#endif
    for (int64_t i = 0; i < n; i++)
        bad |= rowptr[i + 1] < rowptr[i];
    if (bad)
        return PS_EINVAL;
    const int64_t m = rowptr[n];
    if (!ps_fits(m, sizeof(double)))
        return PS_EINVAL; /* more entries than memory holds */
    if (m > 0 && col == NULL)
        return PS_ENULL;
    const int Tm = m > n ? ps_internal_parallel_threads(m) : T;
    (void)Tm; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(| : bad) num_threads(Tm) if (Tm > 1)
#endif
    for (int64_t k = 0; k < m; k++)
        bad |= (uint32_t)col[k] >= (uint32_t)n; /* negative ones wrap: n <= INT32_MAX */
    if (bad)
        return PS_EINDEX;
    *nnz = m;
    return PS_OK;
}

/* The written arrays of a renumbering (order, inverse, and the operator
 * outputs when rowptr is not NULL) apart from each other, from K's and
 * from part (n bytes read; NULL: none). */
static int renumber_apart(const ps_operator *K, int64_t nnz, const int32_t *order,
                          const int32_t *inverse, int written_order, const int64_t *rowptr,
                          const int32_t *col, const double *val, const double *rowscale,
                          const double *diag, const unsigned char *part)
{
    const uint64_t n = (uint64_t)K->n;
    ps_range w[7] = {{rowptr, (n + 1) * sizeof(int64_t)},
                     {col, (uint64_t)nnz * sizeof(int32_t)},
                     {val, (uint64_t)nnz * sizeof(double)},
                     {rowscale, n * sizeof(double)},
                     {diag, n * sizeof(double)},
                     {order, n * sizeof(int32_t)},
                     {inverse, n * sizeof(int32_t)}};
    ps_range r[8];
    int nr = ps_operator_ranges(K, r);
    if (nr < 0)
        return PS_EINVAL;
    r[nr].p = K->rowscale; /* copied when given, whatever val is */
    r[nr++].bytes = n * sizeof(double);
    r[nr].p = part;
    r[nr++].bytes = n;
    if (!written_order) { /* ps_operator_permute reads them */
        r[nr++] = w[5];
        r[nr++] = w[6];
    }
    return ps_apart(w, written_order ? 7 : 5, r, nr) ? PS_OK : PS_EINVAL;
}

int ps_bfs_order(int64_t n, const int64_t *rowptr, const int32_t *col,
                 int32_t *order, int32_t *inverse)
{
    if (n < 0 || n > INT32_MAX)
        return PS_EINVAL;
    if (n == 0)
        return PS_OK;
    if (rowptr == NULL || order == NULL || inverse == NULL)
        return PS_ENULL;
    int64_t nnz;
    int err = check_graph(n, rowptr, col, &nnz);
    if (err)
        return err;
    ps_range w[2] = {{order, (uint64_t)n * sizeof(int32_t)},
                     {inverse, (uint64_t)n * sizeof(int32_t)}};
    ps_range r[2] = {{rowptr, (uint64_t)(n + 1) * sizeof(int64_t)},
                     {col, (uint64_t)nnz * sizeof(int32_t)}};
    if (!ps_apart(w, 2, r, 2))
        return PS_EINVAL;
    for (int64_t i = 0; i < n; i++)
        inverse[i] = -1;
    int64_t tail = 0; /* order[0 .. tail) is numbered; it doubles as the queue */
    for (int64_t seed = 0; seed < n; seed++) {
        if (inverse[seed] >= 0)
            continue;
        int64_t head = tail;
        inverse[seed] = (int32_t)tail;
        order[tail++] = (int32_t)seed;
        while (head < tail) {
            const int32_t v = order[head++];
            for (int64_t k = rowptr[v]; k < rowptr[v + 1]; k++) {
                const int32_t j = col[k];
                if (inverse[j] < 0) {
                    inverse[j] = (int32_t)tail;
                    order[tail++] = j;
                }
            }
        }
    }
    return PS_OK;
}

/* Software prefetch where the compiler has it (a hint: no effect on
 * results). */
#if defined(__GNUC__) || defined(__clang__)
#define PS_PREFETCH(addr) __builtin_prefetch(addr)
#else
#define PS_PREFETCH(addr) ((void)0)
#endif

/* How far ahead in the queue the breadth-first sweeps prefetch: the
 * row offsets of the vertex 16 places on, the entries of the one 8 on. */
#define PS_AHEAD_ROWPTR 16
#define PS_AHEAD_ROW 8

/* a[i] = map[a[i]] for the count entries of a, threaded. */
static void relabel(int32_t *a, int64_t count, const int32_t *map)
{
    const int T = ps_internal_parallel_threads(count);
    (void)T; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
#endif
    for (int64_t i = 0; i < count; i++)
        a[i] = map[a[i]];
}

/* ----------------------------------------------------------- in parts */

/* Bins of the coordinate histogram ps_split_vertices splits at. */
#define PS_SPLIT_BINS 1024

/* The histogram bin of coordinate x (lo: the least, scale: bins per unit). */
static int split_bin(double x, double lo, double scale)
{
    if (scale == 0.0)
        return 0;
    const int64_t b = (int64_t)((x - lo) * scale); /* 0 <= x - lo <= the width */
    return b < PS_SPLIT_BINS ? (int)b : PS_SPLIT_BINS - 1;
}

int ps_split_vertices(int64_t n, const double *vertices, unsigned char *part)
{
    if (n < 0 || n > INT32_MAX)
        return PS_EINVAL;
    if (n == 0)
        return PS_OK;
    if (vertices == NULL || part == NULL)
        return PS_ENULL;
    if (!ps_apart(&(ps_range){part, (uint64_t)n}, 1,
                  &(ps_range){vertices, 3 * (uint64_t)n * sizeof(double)}, 1))
        return PS_EINVAL;
    const int T = ps_internal_parallel_threads(n);
    (void)T; /* without OpenMP */
    double lo0 = vertices[0], lo1 = vertices[1], lo2 = vertices[2];
    double hi0 = lo0, hi1 = lo1, hi2 = lo2;
    int bad = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1) \
    reduction(min : lo0, lo1, lo2) reduction(max : hi0, hi1, hi2) reduction(| : bad)
#endif
    for (int64_t i = 0; i < n; i++) {
        const double *v = vertices + 3 * i;
        bad |= !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]);
        lo0 = v[0] < lo0 ? v[0] : lo0;
        lo1 = v[1] < lo1 ? v[1] : lo1;
        lo2 = v[2] < lo2 ? v[2] : lo2;
        hi0 = v[0] > hi0 ? v[0] : hi0;
        hi1 = v[1] > hi1 ? v[1] : hi1;
        hi2 = v[2] > hi2 ? v[2] : hi2;
    }
    if (bad)
        return PS_ENONFINITE;
    const double lo[3] = {lo0, lo1, lo2}, hi[3] = {hi0, hi1, hi2};
    int axis = 0;
    for (int c = 1; c < 3; c++)
        if (hi[c] - lo[c] > hi[axis] - lo[axis])
            axis = c;
    const double low = lo[axis], width = hi[axis] - lo[axis];
    double scale = width > 0.0 ? PS_SPLIT_BINS / width : 0.0;
    if (!isfinite(scale) || !isfinite(width))
        scale = 0.0; /* a width that overflows or underflows: one bin */
    /* part 0: the bins up to the one where half the vertices are reached
     * (whole counts: the same split for any thread count) */
    int64_t count[PS_SPLIT_BINS] = {0};
#ifdef _OPENMP
#pragma omp parallel num_threads(T) if (T > 1)
#endif
    {
        int64_t mine[PS_SPLIT_BINS] = {0};
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
        for (int64_t i = 0; i < n; i++)
            mine[split_bin(vertices[3 * i + axis], low, scale)]++;
#ifdef _OPENMP
#pragma omp critical(ps_split_vertices)
#endif
        for (int b = 0; b < PS_SPLIT_BINS; b++)
            count[b] += mine[b];
    }
    int64_t below = 0;
    int split = 0;
    while (split < PS_SPLIT_BINS - 1 && (below += count[split]) < (n + 1) / 2)
        split++;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
#endif
    for (int64_t i = 0; i < n; i++)
        part[i] = (unsigned char)(split_bin(vertices[3 * i + axis], low, scale) > split);
    return PS_OK;
}

/* The checks ps_operator_bfs_renumber and ps_operator_bfs_renumber_parts
 * share (part NULL for the first): PS_OK with *nnz = K's entry count, or
 * an error; for n = 0 rowptr[0] is written and *nnz is -1 (nothing more to
 * do). */
static int bfs_renumber_args(const ps_operator *K, const unsigned char *part,
                             const int32_t *order, const int32_t *inverse, int64_t *rowptr,
                             const int32_t *col, const double *val, const double *rowscale,
                             const double *diag, int64_t *nnz)
{
    if (K == NULL || order == NULL || inverse == NULL || rowptr == NULL ||
        rowscale == NULL || diag == NULL)
        return PS_ENULL;
    const int64_t n = K->n;
    if (n < 0 || n > INT32_MAX)
        return PS_EINVAL;
    if (K->rowptr == NULL || K->diag == NULL)
        return PS_ENULL;
    if ((K->val != NULL) != (val != NULL))
        return PS_EINVAL;
    if (n == 0) {
        rowptr[0] = 0;
        *nnz = -1;
        return PS_OK;
    }
    int err = check_graph(n, K->rowptr, K->col, nnz);
    if (err)
        return err;
    if (*nnz > 0 && col == NULL)
        return PS_ENULL;
    return renumber_apart(K, *nnz, order, inverse, 1, rowptr, col, val, rowscale, diag, part);
}

/* The breadth-first sweep of part p (part NULL: of the whole graph): its
 * vertices numbered from first on, seeds in index order, over the edges
 * within the part, and their rows written from entry efirst on.  The queue
 * is order itself: order[first .. head) have had their rows written,
 * order[head .. tail) are numbered and waiting.  When vertex order[head]
 * leaves the queue every neighbour in the part has just been numbered, so
 * its row can be written at once.  Its columns are then in the new
 * numbering for the whole graph, in K's numbering for a part (neighbours
 * in other parts are numbered by other threads: their inverse entries are
 * not read). */
static void bfs_sweep(const ps_operator *K, const unsigned char *part, unsigned char p,
                      int64_t first, int64_t efirst, int32_t *order, int32_t *inverse,
                      int64_t *rowptr, int32_t *col, double *val, double *rowscale, double *diag)
{
    const int64_t n = K->n;
    int64_t head = first, tail = first, out = efirst;
    for (int64_t seed = 0; seed < n; seed++) {
        if ((part != NULL && part[seed] != p) || inverse[seed] >= 0)
            continue;
        inverse[seed] = (int32_t)tail;
        order[tail++] = (int32_t)seed;
        while (head < tail) {
            if (head + PS_AHEAD_ROWPTR < tail)
                PS_PREFETCH(K->rowptr + order[head + PS_AHEAD_ROWPTR]);
            if (head + PS_AHEAD_ROW < tail) {
                const int32_t u = order[head + PS_AHEAD_ROW];
                PS_PREFETCH(K->col + K->rowptr[u]);
                PS_PREFETCH(K->diag + u);
            }
            const int32_t v = order[head];
            const int64_t k0 = K->rowptr[v], k1 = K->rowptr[v + 1];
            for (int64_t k = k0; k < k1; k++, out++) {
                const int32_t j = K->col[k]; /* in range: check_graph */
                if ((part == NULL || part[j] == p) && inverse[j] < 0) {
                    inverse[j] = (int32_t)tail;
                    order[tail++] = j;
                }
                col[out] = part == NULL ? inverse[j] : j;
                if (val != NULL)
                    val[out] = K->val[k];
            }
            rowptr[head + 1] = out;
            rowscale[head] = K->rowscale != NULL ? K->rowscale[v] : 0.0;
            diag[head] = K->diag[v];
            head++;
        }
    }
}

int ps_operator_bfs_renumber_parts(const ps_operator *K, const unsigned char *part,
                                   int32_t *order, int32_t *inverse, int64_t *rowptr,
                                   int32_t *col, double *val, double *rowscale, double *diag)
{
    if (part == NULL)
        return PS_ENULL;
    int64_t nnz;
    int err = bfs_renumber_args(K, part, order, inverse, rowptr, col, val, rowscale, diag, &nnz);
    if (err || nnz < 0)
        return err;
    const int64_t n = K->n;
    /* each part's first vertex number and first entry: parts in
     * increasing value, each after the ones before it */
    int64_t first[257] = {0}, efirst[257] = {0};
    for (int64_t i = 0; i < n; i++) {
        first[part[i] + 1]++;
        efirst[part[i] + 1] += K->rowptr[i + 1] - K->rowptr[i];
    }
    int used[256], nused = 0;
    for (int p = 0; p < 256; p++) {
        if (first[p + 1] > 0)
            used[nused++] = p;
        first[p + 1] += first[p];
        efirst[p + 1] += efirst[p];
    }
    for (int64_t i = 0; i < n; i++)
        inverse[i] = -1;
    int T = nused < 2 ? 1 : ps_internal_parallel_threads(n);
    if (T > 1) {
        /* the outputs' first touch by one thread: fresh pages faulted by
         * two threads at once took the sweeps from 41-44 to 60-95 ms on
         * the 1M-vertex bunny (a VM; docs/core.md) */
        memset(order, 0, (size_t)n * sizeof(int32_t));
        memset(rowptr, 0, (size_t)(n + 1) * sizeof(int64_t));
        memset(rowscale, 0, (size_t)n * sizeof(double));
        memset(diag, 0, (size_t)n * sizeof(double));
        if (nnz > 0) {
            memset(col, 0, (size_t)nnz * sizeof(int32_t));
            if (val != NULL)
                memset(val, 0, (size_t)nnz * sizeof(double));
        }
    }
    rowptr[0] = 0;
    T = T < nused ? T : nused;
    (void)T; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(T) if (T > 1)
#endif
    for (int u = 0; u < nused; u++) {
        const unsigned char p = (unsigned char)used[u];
        bfs_sweep(K, part, p, first[p], efirst[p], order, inverse, rowptr, col, val, rowscale,
                  diag);
    }
    relabel(col, nnz, inverse); /* the columns into the new numbering, now complete */
    return PS_OK;
}

int ps_operator_bfs_renumber(const ps_operator *K, int32_t *order,
                             int32_t *inverse, int64_t *rowptr, int32_t *col,
                             double *val, double *rowscale, double *diag)
{
    int64_t nnz;
    int err = bfs_renumber_args(K, NULL, order, inverse, rowptr, col, val, rowscale, diag, &nnz);
    if (err || nnz < 0)
        return err;
    rowptr[0] = 0;
    for (int64_t i = 0; i < K->n; i++)
        inverse[i] = -1;
    /* one sweep does both the breadth-first order and the permutation */
    bfs_sweep(K, NULL, 0, 0, 0, order, inverse, rowptr, col, val, rowscale, diag);
    return PS_OK;
}

/* order a permutation of 0 .. n-1 with inverse its inverse: PS_OK, else
 * PS_EINDEX (an entry of order out of range) or PS_EINVAL.
 * inverse[order[r]] = r for every r makes order one-to-one, so onto, and
 * inverse the same. */
static int check_permutation(int64_t n, const int32_t *order, const int32_t *inverse)
{
    int bad_index = 0, bad_perm = 0;
    const int T = ps_internal_parallel_threads(n);
    (void)T; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(| : bad_index, bad_perm) num_threads(T) if (T > 1)
#endif
    for (int64_t r = 0; r < n; r++) {
        const int32_t old = order[r];
        if (old < 0 || (int64_t)old >= n)
            bad_index = 1;
        else if ((int64_t)inverse[old] != r)
            bad_perm = 1;
    }
    if (bad_index)
        return PS_EINDEX;
    return bad_perm ? PS_EINVAL : PS_OK;
}

/* The arguments of a renumbering by order / inverse (ps_operator_permute,
 * ps_operator_sort_windows), checked in the documented order: PS_OK with
 * *nnz = K's entry count, or an error; for n = 0 rowptr[0] is written and
 * *nnz is -1 (nothing more to do). */
static int renumbering_args(const ps_operator *K, const int32_t *order, const int32_t *inverse,
                            int64_t *rowptr, const int32_t *col, const double *val,
                            const double *rowscale, const double *diag, int64_t *nnz)
{
    if (K == NULL || order == NULL || inverse == NULL || rowptr == NULL ||
        rowscale == NULL || diag == NULL)
        return PS_ENULL;
    const int64_t n = K->n;
    if (n < 0 || n > INT32_MAX)
        return PS_EINVAL;
    if (K->rowptr == NULL || K->diag == NULL)
        return PS_ENULL;
    if ((K->val != NULL) != (val != NULL))
        return PS_EINVAL;
    if (n == 0) {
        rowptr[0] = 0;
        *nnz = -1;
        return PS_OK;
    }
    int err = check_graph(n, K->rowptr, K->col, nnz);
    if (err)
        return err;
    if (*nnz > 0 && col == NULL)
        return PS_ENULL;
    return check_permutation(n, order, inverse);
}

/* Row `from` of K written as row r of a renumbered operator from entry
 * out on, its columns mapped through map (entries kept in their order:
 * sums run in the same order, so a filter gives bitwise the same result
 * in either numbering); returns the entry after it. */
static inline int64_t copy_row(const ps_operator *K, int64_t from, const int32_t *map, int64_t r,
                               int64_t out, int32_t *col, double *val, double *rowscale,
                               double *diag)
{
    for (int64_t k = K->rowptr[from]; k < K->rowptr[from + 1]; k++, out++) {
        col[out] = map[K->col[k]];
        if (val != NULL)
            val[out] = K->val[k];
    }
    rowscale[r] = K->rowscale != NULL ? K->rowscale[from] : 0.0;
    diag[r] = K->diag[from];
    return out;
}

int ps_operator_permute(const ps_operator *K, const int32_t *order,
                        const int32_t *inverse, int64_t *rowptr, int32_t *col,
                        double *val, double *rowscale, double *diag)
{
    int64_t nnz;
    int err = renumbering_args(K, order, inverse, rowptr, col, val, rowscale, diag, &nnz);
    if (err || nnz < 0)
        return err;
    const int64_t n = K->n;
    const int T = ps_internal_parallel_threads(n);
    (void)T; /* without OpenMP */
    if ((err = renumber_apart(K, nnz, order, inverse, 0, rowptr, col, val, rowscale, diag,
                              NULL)))
        return err;
    rowptr[0] = 0;
    for (int64_t r = 0; r < n; r++) {
        const int32_t old = order[r];
        rowptr[r + 1] = rowptr[r] + (K->rowptr[old + 1] - K->rowptr[old]);
    }
    /* rows are independent once their offsets are known */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
#endif
    for (int64_t r = 0; r < n; r++)
        copy_row(K, order[r], inverse, r, rowptr[r], col, val, rowscale, diag);
    return PS_OK;
}

int ps_gather_rows(int64_t n, size_t row_bytes, const int32_t *index,
                   const void *x, void *y)
{
    if (n < 0 || n > (int64_t)INT32_MAX + 1)
        return PS_EINVAL;
    if (n == 0 || row_bytes == 0)
        return PS_OK;
    if (index == NULL || x == NULL || y == NULL)
        return PS_ENULL;
    if (!ps_fits2(n, 1, row_bytes))
        return PS_EINVAL; /* n rows of row_bytes do not fit in memory */
    const uint64_t bytes = (uint64_t)n * row_bytes;
    ps_range w[1] = {{y, bytes}};
    ps_range r[2] = {{x, bytes}, {index, (uint64_t)n * sizeof(int32_t)}};
    if (!ps_apart(w, 1, r, 2))
        return PS_EINVAL; /* x == y included */
    int bad = 0;
    const int T = ps_internal_parallel_threads(n);
    (void)T; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(| : bad) num_threads(T) if (T > 1)
#endif
    for (int64_t r = 0; r < n; r++)
        bad |= index[r] < 0 || (int64_t)index[r] >= n;
    if (bad)
        return PS_EINDEX;
    const char *src = (const char *)x;
    char *dst = (char *)y;
    /* rows are independent; the parallel loop only splits the copying */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
#endif
    for (int64_t r = 0; r < n; r++) {
        const size_t i = (size_t)index[r];
        if (row_bytes == 3 * sizeof(double)) /* coordinates: a fixed-size copy, inlined */
            memcpy(dst + (size_t)r * 24, src + i * 24, 24);
        else
            memcpy(dst + (size_t)r * row_bytes, src + i * row_bytes, row_bytes);
    }
    return PS_OK;
}

/* Rows [w0, w1) of K (at most PS_ORDER_WINDOW): rank[r] = the position of
 * row r once they are sorted by length, rows of equal length in their
 * order: w0 plus the number of rows of a smaller key, length * 16 + its
 * place in the window (counted without branches: a sort's compares would
 * mispredict as often as the row loops this is for). */
static void rank_window(const int64_t *rowptr, int64_t w0, int64_t w1, int32_t *rank)
{
    uint64_t key[PS_ORDER_WINDOW];
    const int m = (int)(w1 - w0);
    for (int a = 0; a < m; a++)
        key[a] = (uint64_t)(rowptr[w0 + a + 1] - rowptr[w0 + a]) * PS_ORDER_WINDOW + (uint64_t)a;
    for (int a = 0; a < m; a++) {
        int before = 0;
        for (int b = 0; b < m; b++)
            before += key[b] < key[a];
        rank[w0 + a] = (int32_t)(w0 + before);
    }
}

int ps_operator_sort_windows(const ps_operator *K, int32_t *order, int32_t *inverse,
                             int64_t *rowptr, int32_t *col, double *val, double *rowscale,
                             double *diag, void *work, size_t work_bytes)
{
    int64_t nnz;
    int err = renumbering_args(K, order, inverse, rowptr, col, val, rowscale, diag, &nnz);
    if (err || nnz < 0)
        return err;
    const int64_t n = K->n;
    if (work == NULL)
        return PS_ENULL;
    const uint64_t ibytes = (uint64_t)n * sizeof(int32_t);
    if (work_bytes < ibytes)
        return PS_ECAPACITY;
    /* the operator's outputs apart from each other, from K's arrays, from
     * order and inverse (read, then rewritten) and from work; order,
     * inverse and work apart from each other and from K */
    if ((err = renumber_apart(K, nnz, order, inverse, 0, rowptr, col, val, rowscale, diag,
                              NULL)))
        return err;
    {
        ps_range w[3] = {{order, ibytes}, {inverse, ibytes}, {work, ibytes}};
        ps_range r[8];
        const int nr = ps_operator_ranges(K, r);
        if (nr < 0)
            return PS_EINVAL;
        r[nr].p = rowptr;
        r[nr].bytes = (uint64_t)(n + 1) * sizeof(int64_t);
        r[nr + 1].p = col;
        r[nr + 1].bytes = (uint64_t)nnz * sizeof(int32_t);
        if (!ps_apart(w, 3, r, nr + 2) || !ps_apart(w, 1, w + 1, 2) || !ps_apart(w + 1, 1, w + 2, 1))
            return PS_EINVAL;
        ps_range v[3] = {{val, (uint64_t)nnz * sizeof(double)},
                         {rowscale, (uint64_t)n * sizeof(double)},
                         {diag, (uint64_t)n * sizeof(double)}};
        if (!ps_apart(w, 3, v, 3))
            return PS_EINVAL;
    }
    int32_t *rank = (int32_t *)work; /* row r of K becomes row rank[r] */
    const int64_t nw = (n + PS_ORDER_WINDOW - 1) / PS_ORDER_WINDOW;
    const int T = ps_internal_parallel_threads(n);
    (void)T; /* without OpenMP */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
#endif
    for (int64_t w = 0; w < nw; w++) {
        const int64_t w0 = w * PS_ORDER_WINDOW;
        rank_window(K->rowptr, w0, w0 + PS_ORDER_WINDOW < n ? w0 + PS_ORDER_WINDOW : n, rank);
    }
    /* each window's rows keep the window's span of entries: its offsets
     * are its own; rows keep their entries in their order, so filters give
     * bitwise the same results */
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
#endif
    for (int64_t w = 0; w < nw; w++) {
        const int64_t w0 = w * PS_ORDER_WINDOW;
        const int64_t w1 = w0 + PS_ORDER_WINDOW < n ? w0 + PS_ORDER_WINDOW : n;
        int32_t src[PS_ORDER_WINDOW], v[PS_ORDER_WINDOW];
        for (int64_t r = w0; r < w1; r++) {
            src[rank[r] - w0] = (int32_t)r;
            v[rank[r] - w0] = order[r];
        }
        int64_t out = K->rowptr[w0];
        for (int64_t f = w0; f < w1; f++) {
            rowptr[f] = out;
            out = copy_row(K, src[f - w0], rank, f, out, col, val, rowscale, diag);
            order[f] = v[f - w0]; /* the vertex of row f */
        }
    }
    rowptr[n] = K->rowptr[n];
    relabel(inverse, n, rank); /* the numbering's inverse through rank */
    return PS_OK;
}
