/* fuzz_reorder.c -- libFuzzer target: ps_bfs_order, ps_operator_bfs_renumber,
 * ps_operator_bfs_renumber_parts, ps_split_vertices,
 * ps_operator_permute, ps_operator_sort_windows and ps_gather_rows on operators built from fuzzed
 * edges and on raw CSR graphs that may be broken (rowptr not starting at 0
 * or decreasing, columns out of range), with orders that are permutations
 * or not (a repeat, an entry out of range, an inverse that does not match),
 * row sizes from 0 to beyond memory and gathers in place or into a shifted
 * copy of their input.  Checks: the documented error, found before anything
 * is written (outputs keep their sentinels); on success the order of a
 * plain breadth-first search, a permutation with its inverse, the one-sweep
 * renumbering equal to order + permute (in parts: to a plain search within
 * each part + permute), halves of fuzzed points split at a bin boundary
 * (non-finite coordinates refused), a permuted operator equal to a
 * plain permutation, rows sorted in windows equal to a permutation by a
 * plain stable sort (the numbering composed with it), gathered rows equal to a plain copy, and a filter
 * giving bitwise the same result in either numbering. */
#include "pysmooth.h"
#include "fuzz_input.h"

#define MAXN 48
#define MAXE 160
#define MAXROW 40 /* bytes per gathered row */

static int64_t rowptr[MAXN + 1];
static int32_t col[2 * MAXE + 2];
static double val[2 * MAXE + 2], rowscale[MAXN], diag[MAXN];

/* The order of ps_operator_bfs_renumber_parts: parts in increasing value,
 * each a plain breadth-first search over its own edges. */
static void plain_bfs_parts(int64_t n, const int64_t *rp, const int32_t *c,
                            const unsigned char *part, int32_t *order)
{
    static int seen[MAXN];
    int64_t tail = 0;
    for (int64_t i = 0; i < n; i++)
        seen[i] = 0;
    for (int p = 0; p < 256; p++)
        for (int64_t s = 0; s < n; s++) {
            if (seen[s] || part[s] != p)
                continue;
            int64_t head = tail;
            seen[s] = 1;
            order[tail++] = (int32_t)s;
            while (head < tail) {
                const int32_t v = order[head++];
                for (int64_t k = rp[v]; k < rp[v + 1]; k++)
                    if (!seen[c[k]] && part[c[k]] == p) {
                        seen[c[k]] = 1;
                        order[tail++] = c[k];
                    }
            }
        }
}

/* The order of a plain breadth-first search (what ps_bfs_order promises):
 * the search in parts with a single part. */
static void plain_bfs(int64_t n, const int64_t *rp, const int32_t *c, int32_t *order)
{
    static const unsigned char one_part[MAXN];
    plain_bfs_parts(n, rp, c, one_part, order);
}

/* ps_split_vertices on fuzzed points: PS_ENONFINITE (nothing written) for
 * a coordinate that is not finite, else at least half the points in part
 * 0, none of part 1 below one of part 0 along the first longest side. */
static void check_split(fuzz_input *in, int64_t n)
{
    static double pts[3 * MAXN];
    static unsigned char part[MAXN];
    int finite = 1;
    for (int64_t k = 0; k < 3 * n; k++) {
        pts[k] = take_u8(in) < 200 ? (double)take_u8(in) - 100.0 : take_double(in);
        finite &= isfinite(pts[k]) != 0;
    }
    memset(part, 0xA5, sizeof part);
    const int err = ps_split_vertices(n, pts, part);
    if (n == 0) {
        FUZZ_ASSERT(err == PS_OK);
        return;
    }
    FUZZ_ASSERT(err == (finite ? PS_OK : PS_ENONFINITE));
    if (err != PS_OK) {
        for (int64_t i = 0; i < n; i++)
            FUZZ_ASSERT(part[i] == 0xA5);
        return;
    }
    double lo[3], hi[3];
    for (int c = 0; c < 3; c++) {
        lo[c] = hi[c] = pts[c];
        for (int64_t i = 0; i < n; i++) {
            lo[c] = pts[3 * i + c] < lo[c] ? pts[3 * i + c] : lo[c];
            hi[c] = pts[3 * i + c] > hi[c] ? pts[3 * i + c] : hi[c];
        }
    }
    int axis = 0;
    for (int c = 1; c < 3; c++)
        if (hi[c] - lo[c] > hi[axis] - lo[axis])
            axis = c;
    int64_t n0 = 0;
    for (int64_t i = 0; i < n; i++) {
        FUZZ_ASSERT(part[i] <= 1);
        n0 += part[i] == 0;
        for (int64_t j = 0; j < n; j++)
            if (part[i] == 0 && part[j] == 1)
                FUZZ_ASSERT(pts[3 * i + axis] <= pts[3 * j + axis]);
    }
    FUZZ_ASSERT(2 * n0 >= n);
}

/* The error a graph check must report: rowptr first, then the columns. */
static int graph_error(int64_t n, const int64_t *rp, const int32_t *c)
{
    if (n == 0)
        return PS_OK;
    if (rp[0] != 0)
        return PS_EINVAL;
    for (int64_t i = 0; i < n; i++)
        if (rp[i + 1] < rp[i])
            return PS_EINVAL;
    for (int64_t k = 0; k < rp[n]; k++)
        if (c[k] < 0 || c[k] >= n)
            return PS_EINDEX;
    return PS_OK;
}

typedef struct permuted {
    int64_t rowptr[MAXN + 1];
    int32_t col[2 * MAXE + 2];
    double val[2 * MAXE + 2], rowscale[MAXN], diag[MAXN];
} permuted;

static void sentinel(permuted *p)
{
    memset(p, 0xA5, sizeof *p);
}

static int untouched(const permuted *p)
{
    static permuted s;
    sentinel(&s);
    return memcmp(p, &s, sizeof s) == 0;
}

/* K renumbered by order / inverse, the slow way. */
static void plain_permute(const ps_operator *K, const int32_t *order, const int32_t *inverse,
                          permuted *p)
{
    p->rowptr[0] = 0;
    for (int64_t r = 0; r < K->n; r++) {
        const int32_t old = order[r];
        int64_t out = p->rowptr[r];
        for (int64_t k = K->rowptr[old]; k < K->rowptr[old + 1]; k++, out++) {
            p->col[out] = inverse[K->col[k]];
            if (K->val != NULL)
                p->val[out] = K->val[k];
        }
        p->rowptr[r + 1] = out;
        p->rowscale[r] = K->rowscale != NULL ? K->rowscale[old] : 0.0;
        p->diag[r] = K->diag[old];
    }
}

/* The order of ps_operator_sort_windows, the slow way: in each window of
 * PS_ORDER_WINDOW rows, row r goes to the window's start plus the number of
 * rows before it by (length, row). */
static void plain_window_sort(int64_t n, const int64_t *rp, int32_t *order, int32_t *inverse)
{
    for (int64_t r = 0; r < n; r++) {
        const int64_t w0 = r - r % PS_ORDER_WINDOW;
        const int64_t w1 = w0 + PS_ORDER_WINDOW < n ? w0 + PS_ORDER_WINDOW : n;
        const int64_t len = rp[r + 1] - rp[r];
        int64_t f = w0;
        for (int64_t q = w0; q < w1; q++) {
            const int64_t lq = rp[q + 1] - rp[q];
            f += lq < len || (lq == len && q < r);
        }
        inverse[r] = (int32_t)f;
        order[f] = (int32_t)r;
    }
}

static int same_operator(int64_t n, const permuted *a, const permuted *b, int with_val)
{
    const int64_t m = a->rowptr[n];
    return memcmp(a->rowptr, b->rowptr, sizeof(int64_t) * (size_t)(n + 1)) == 0 &&
           memcmp(a->col, b->col, sizeof(int32_t) * (size_t)m) == 0 &&
           (!with_val || memcmp(a->val, b->val, sizeof(double) * (size_t)m) == 0) &&
           memcmp(a->rowscale, b->rowscale, sizeof(double) * (size_t)n) == 0 &&
           memcmp(a->diag, b->diag, sizeof(double) * (size_t)n) == 0;
}

static void check_gather(fuzz_input *in, int64_t n)
{
    static unsigned char buf[2 * MAXN * MAXROW + 64], before[sizeof buf];
    static int32_t index[MAXN];
    static const size_t sizes[] = {0, 1, 3, 8, 24, 7, 40, 16};
    const uint8_t how = take_u8(in);
    size_t row_bytes = sizes[how % 8];
    const int big = (how >> 3) % 8 == 7;
    if (big) { /* byte counts beyond memory, or at least beyond these buffers */
        static const size_t huge[] = {SIZE_MAX, (size_t)PTRDIFF_MAX, (size_t)PTRDIFF_MAX / 2 + 1};
        row_bytes = huge[take_below(in, 3)];
    }
    int bad_index = 0;
    for (int64_t r = 0; r < n; r++) {
        const uint8_t t = take_u8(in);
        index[r] = t < 240 ? (int32_t)(t % n) : (t % 2 ? (int32_t)n : -1 - (int32_t)(t % 3));
        bad_index |= index[r] < 0 || index[r] >= n;
    }
    for (size_t k = 0; k < sizeof buf; k++)
        buf[k] = take_u8(in);
    const unsigned char *x = buf;
    unsigned char *y;
    const size_t bytes = big ? 0 : (size_t)n * row_bytes;
    const uint8_t alias = (how >> 6) & 3;
    int overlap = 0;
    if (alias == 0) { /* y = x */
        y = buf;
        overlap = bytes > 0;
    } else if (alias == 1 && bytes > 0) { /* y a shifted copy of x */
        const size_t shift = 1 + (size_t)take_below(in, (int64_t)bytes);
        y = buf + shift;
        overlap = shift < bytes;
    } else {
        y = buf + MAXN * MAXROW + 8;
    }
    memcpy(before, buf, sizeof buf);
    const int err = ps_gather_rows(n, row_bytes, index, x, y);
    int want;
    if (n == 0 || row_bytes == 0)
        want = PS_OK;
    else if (big) /* too large for memory, or overlapping x (no such buffers exist) */
        want = PS_EINVAL;
    else if (overlap)
        want = PS_EINVAL;
    else if (bad_index)
        want = PS_EINDEX;
    else
        want = PS_OK;
    if (err != want)
        fprintf(stderr, "gather: n %lld row_bytes %zu alias %d overlap %d big %d bad %d err %d\n",
                (long long)n, row_bytes, alias, overlap, big, bad_index, err);
    FUZZ_ASSERT(err == want);
    if (err != PS_OK || n == 0 || row_bytes == 0) {
        FUZZ_ASSERT(memcmp(buf, before, sizeof buf) == 0); /* nothing written */
        return;
    }
    for (int64_t r = 0; r < n; r++)
        FUZZ_ASSERT(memcmp(y + (size_t)r * row_bytes, before + (size_t)index[r] * row_bytes,
                           row_bytes) == 0);
    FUZZ_ASSERT(memcmp(buf, before, (size_t)(y - buf)) == 0); /* x untouched */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    const uint8_t mode = take_u8(&in);
    const int64_t n = take_below(&in, MAXN + 1);
    const int built = mode & 1;
    const int use_val = (mode >> 1) & 1;
    if (built) {
        /* a valid operator from fuzzed edges (uniform or inverse lengths) */
        const int64_t ne = n > 0 ? take_below(&in, MAXE + 1) : 0;
        static int32_t e[2 * MAXE];
        for (int64_t k = 0; k < 2 * ne; k++)
            e[k] = (int32_t)take_below(&in, n);
        static double v[3 * MAXN];
        for (int64_t k = 0; k < 3 * n; k++)
            v[k] = (double)take_u8(&in) + 0.5 * (double)k;
        static unsigned char fixed[MAXN], work[8 * MAXN * 12 + MAXN * 8];
        for (int64_t i = 0; i < n; i++)
            fixed[i] = (take_u8(&in) & 15) == 0;
        ps_build_options opt;
        FUZZ_ASSERT(ps_build_options_init(&opt) == PS_OK);
        opt.weights = (mode >> 2) & 1 ? PS_WEIGHTS_INVERSE_LENGTH : PS_WEIGHTS_UNIFORM;
        opt.vertices = v;
        opt.fixed = (mode >> 3) & 1 ? fixed : NULL;
        ps_build_output out = {rowptr, col, val, 2 * ne, rowscale, diag, NULL, NULL, 0, 0, 0};
        FUZZ_ASSERT(ps_laplacian_work_size(n) <= sizeof work);
        if (ps_laplacian_from_edges(n, ne, e, &opt, work, sizeof work, &out) != PS_OK)
            return 0; /* coincident vertices with inverse lengths */
    } else {
        /* raw CSR: row lengths, columns, now and then broken */
        rowptr[0] = 0;
        for (int64_t i = 0; i < n; i++) {
            int64_t len = take_below(&in, 6);
            if (rowptr[i] + len > 2 * MAXE)
                len = 0;
            rowptr[i + 1] = rowptr[i] + len;
        }
        for (int64_t k = 0; k < rowptr[n]; k++) {
            const uint8_t t = take_u8(&in);
            col[k] = t < 245 || n == 0 ? (int32_t)(n > 0 ? t % n : 0)
                                       : (t % 2 ? (int32_t)n : (t % 4 ? -1 : INT32_MIN));
            val[k] = take_double(&in);
        }
        for (int64_t i = 0; i < n; i++) {
            rowscale[i] = take_double(&in);
            diag[i] = take_double(&in);
        }
        const uint8_t breakage = take_u8(&in);
        if (n > 0 && breakage < 8)
            rowptr[0] = breakage % 2 ? 1 : -1;
        else if (n > 1 && breakage < 16 && rowptr[n] > 0) {
            const int64_t i = 1 + take_below(&in, n - 1);
            if (rowptr[i] > 0)
                rowptr[i] = rowptr[i + 1] + 1; /* rows i-1 and i decrease */
        }
    }
    const int gerr = graph_error(n, rowptr, col);
    if (built)
        FUZZ_ASSERT(gerr == PS_OK);
    ps_operator K = {n, rowptr, col, use_val ? val : NULL, rowscale, diag};

    /* ps_bfs_order */
    static int32_t order[MAXN], inverse[MAXN], ref[MAXN];
    memset(order, 0xA5, sizeof order);
    memset(inverse, 0xA5, sizeof inverse);
    int err = ps_bfs_order(n, rowptr, col, order, inverse);
    FUZZ_ASSERT(err == gerr);
    if (err != PS_OK) {
        for (int64_t i = 0; i < n; i++)
            FUZZ_ASSERT(order[i] == (int32_t)0xA5A5A5A5 && inverse[i] == (int32_t)0xA5A5A5A5);
    } else {
        plain_bfs(n, rowptr, col, ref);
        FUZZ_ASSERT(memcmp(order, ref, sizeof(int32_t) * (size_t)n) == 0);
        for (int64_t r = 0; r < n; r++)
            FUZZ_ASSERT(order[r] >= 0 && order[r] < n && inverse[order[r]] == r);
    }

    /* the one sweep equals order + permute */
    static permuted sweep, perm, plain;
    static int32_t order2[MAXN], inverse2[MAXN];
    sentinel(&sweep);
    memset(order2, 0xA5, sizeof order2);
    err = ps_operator_bfs_renumber(&K, order2, inverse2, sweep.rowptr, sweep.col,
                                   use_val ? sweep.val : NULL, sweep.rowscale, sweep.diag);
    FUZZ_ASSERT(err == gerr);
    if (err != PS_OK) {
        FUZZ_ASSERT(untouched(&sweep));
    } else {
        FUZZ_ASSERT(memcmp(order2, order, sizeof(int32_t) * (size_t)n) == 0);
        FUZZ_ASSERT(memcmp(inverse2, inverse, sizeof(int32_t) * (size_t)n) == 0);
        plain_permute(&K, order, inverse, &plain);
        FUZZ_ASSERT(same_operator(n, &sweep, &plain, use_val));
    }
    /* val given exactly when K has it */
    if (n > 0)
        FUZZ_ASSERT(ps_operator_bfs_renumber(&K, order2, inverse2, sweep.rowptr, sweep.col,
                                             use_val ? NULL : sweep.val, sweep.rowscale,
                                             sweep.diag) == PS_EINVAL);

    /* in parts (fuzzed part values): a plain search within each part,
     * then permute */
    {
        static unsigned char part[MAXN];
        static int32_t po2[MAXN], pi2[MAXN], ref2[MAXN];
        const uint8_t spread = take_u8(&in);
        for (int64_t i = 0; i < n; i++)
            part[i] = (unsigned char)(spread < 64 ? 0 : take_u8(&in) % (spread < 128 ? 2 : 5) * 50);
        sentinel(&perm);
        memset(po2, 0xA5, sizeof po2);
        err = ps_operator_bfs_renumber_parts(&K, part, po2, pi2, perm.rowptr, perm.col,
                                             use_val ? perm.val : NULL, perm.rowscale, perm.diag);
        FUZZ_ASSERT(err == gerr);
        if (err != PS_OK) {
            FUZZ_ASSERT(untouched(&perm));
        } else if (n > 0) {
            plain_bfs_parts(n, rowptr, col, part, ref2);
            FUZZ_ASSERT(memcmp(po2, ref2, sizeof(int32_t) * (size_t)n) == 0);
            for (int64_t r = 0; r < n; r++)
                FUZZ_ASSERT(pi2[po2[r]] == (int32_t)r);
            plain_permute(&K, po2, pi2, &plain);
            FUZZ_ASSERT(same_operator(n, &perm, &plain, use_val));
            if (spread < 64) /* one part: the plain renumbering */
                FUZZ_ASSERT(same_operator(n, &perm, &sweep, use_val));
        }
        if (n > 0)
            FUZZ_ASSERT(ps_operator_bfs_renumber_parts(&K, NULL, po2, pi2, perm.rowptr, perm.col,
                                                       use_val ? perm.val : NULL, perm.rowscale,
                                                       perm.diag) == PS_ENULL);
    }
    check_split(&in, n);

    /* ps_operator_permute with an order that is a permutation or not */
    static int32_t po[MAXN], pi[MAXN];
    for (int64_t i = 0; i < n; i++)
        po[i] = (int32_t)i;
    for (int64_t i = n - 1; i > 0; i--) { /* a fuzzed shuffle */
        const int64_t j = take_below(&in, i + 1);
        const int32_t t = po[i];
        po[i] = po[j];
        po[j] = t;
    }
    for (int64_t r = 0; r < n; r++)
        pi[po[r]] = (int32_t)r;
    const uint8_t spoil = take_u8(&in) % 5;
    int want = PS_OK;
    if (spoil == 1 && n >= 2) { /* inverse not the inverse */
        const int32_t t = pi[0];
        pi[0] = pi[n - 1];
        pi[n - 1] = t;
        want = PS_EINVAL;
    } else if (spoil == 2 && n >= 2) { /* a row named twice, one missing */
        const int64_t a = take_below(&in, n), b = (a + 1 + take_below(&in, n - 1)) % n;
        po[a] = po[b];
        want = PS_EINVAL;
    } else if (spoil == 3 && n >= 1) { /* an entry out of range */
        po[take_below(&in, n)] = take_u8(&in) % 2 ? (int32_t)n : -1;
        want = PS_EINDEX;
    }
    sentinel(&perm);
    err = ps_operator_permute(&K, po, pi, perm.rowptr, perm.col, use_val ? perm.val : NULL,
                              perm.rowscale, perm.diag);
    if (n > 0 && gerr != PS_OK)
        want = gerr; /* the graph is checked first */
    if (n == 0)
        want = PS_OK;
    if (err != want)
        fprintf(stderr, "permute: n %lld spoil %d gerr %d err %d want %d\n", (long long)n,
                spoil, gerr, err, want);
    FUZZ_ASSERT(err == want);
    if (err != PS_OK) {
        FUZZ_ASSERT(untouched(&perm));
    } else if (n > 0) {
        plain_permute(&K, po, pi, &plain);
        FUZZ_ASSERT(same_operator(n, &perm, &plain, use_val));
    }

    /* ps_operator_sort_windows, composing the numbering po / pi (spoilt
     * or not) with its sort; with work too small now and then */
    {
        static int32_t so[MAXN], si[MAXN], ro[MAXN], ri[MAXN], work[MAXN];
        static permuted sorted;
        memcpy(so, po, sizeof so);
        memcpy(si, pi, sizeof si);
        sentinel(&sorted);
        const int short_work = n > 0 && take_u8(&in) < 16;
        err = ps_operator_sort_windows(&K, so, si, sorted.rowptr, sorted.col,
                                       use_val ? sorted.val : NULL, sorted.rowscale,
                                       sorted.diag, work,
                                       sizeof(int32_t) * (size_t)n - (short_work ? 1 : 0));
        int want_sorted = want;
        if (want_sorted == PS_OK && short_work)
            want_sorted = PS_ECAPACITY;
        FUZZ_ASSERT(err == want_sorted);
        if (err != PS_OK) {
            FUZZ_ASSERT(untouched(&sorted));
            FUZZ_ASSERT(memcmp(so, po, sizeof so) == 0 && memcmp(si, pi, sizeof si) == 0);
        } else if (n > 0) {
            plain_window_sort(n, rowptr, ro, ri);
            plain_permute(&K, ro, ri, &plain);
            FUZZ_ASSERT(same_operator(n, &sorted, &plain, use_val));
            for (int64_t f = 0; f < n; f++)
                FUZZ_ASSERT(so[f] == po[ro[f]] && si[so[f]] == (int32_t)f);
        }
    }

    /* a filter in either numbering: bitwise the same */
    if (built && n > 0) {
        static double x[3 * MAXN], xr[3 * MAXN], y[3 * MAXN], yr[3 * MAXN], back[3 * MAXN],
            w[3 * MAXN];
        for (int64_t k = 0; k < 3 * n; k++)
            x[k] = take_double(&in);
        const double s[2] = {0.5, -0.53};
        ps_operator R = {n, sweep.rowptr, sweep.col, use_val ? sweep.val : NULL,
                         sweep.rowscale, sweep.diag};
        FUZZ_ASSERT(ps_gather_rows(n, 3 * sizeof(double), order, x, xr) == PS_OK);
        FUZZ_ASSERT(ps_filter_product(&K, 3, 2, s, x, y, w, NULL, NULL, 0) == PS_OK);
        FUZZ_ASSERT(ps_filter_product(&R, 3, 2, s, xr, yr, w, NULL, NULL, 0) == PS_OK);
        FUZZ_ASSERT(ps_gather_rows(n, 3 * sizeof(double), inverse, yr, back) == PS_OK);
        FUZZ_ASSERT(memcmp(back, y, sizeof(double) * (size_t)(3 * n)) == 0);
    }

    check_gather(&in, n);
    return 0;
}
