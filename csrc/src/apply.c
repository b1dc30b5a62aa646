/*
 * apply.c -- y = f(K) x for a design given in product form (Fig. 3) or as a
 * Chebyshev series (Fig. 9), on double and float signals.  The kernels are
 * in apply_impl.h, instantiated here once per signal type.
 */
#include "pysmooth.h"
#include "checks.h"
#include "threads.h"

#include <float.h>
#include <math.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Row loops run in parallel when the library is built with OpenMP (and the
 * operator is large enough to pay for it), on the threads
 * ps_internal_parallel_threads allows (threads.c: one when the stacks of
 * more cannot be had).  Each row is computed by one thread in the same
 * order as serially, so results are bitwise identical for every thread
 * count. */

/* Signals wider than 3 are gathered PS_COLUMN_BLOCK columns at a time: one
 * sweep over a row's neighbours per block (probes of 16 columns: one). */
#define PS_COLUMN_BLOCK 32

/* A Chebyshev series whose coefficients sum to 1 within this is taken to
 * have f(0) = 1: empty rows then keep the input's bits (the header's
 * "Empty rows" paragraph; the Python layer used the same tolerance). */
#define PS_UNIT_GAIN_TOL 1e-12

/* Row i of K has no entries and a zero diagonal: (K x)_i = 0 for every x,
 * so f(K) x is f(0) x_i there. */
static inline int empty_row(const ps_operator *K, int64_t i)
{
    return K->rowptr[i] == K->rowptr[i + 1] && K->diag[i] == 0.0;
}

/* The gathers must be inlined into each row loop (a call per row costs
 * more than the row's arithmetic); -O3 alone does not inline the
 * width-dispatching gather. */
#if defined(__GNUC__) || defined(__clang__)
#define PS_ROW_INLINE inline __attribute__((always_inline))
#else
#define PS_ROW_INLINE inline
#endif

#define REAL double
#define SUFFIX _f64
#include "apply_impl.h"
#undef REAL
#undef SUFFIX

#define REAL float
#define SUFFIX _f32
#include "apply_impl.h"
#undef REAL
#undef SUFFIX

/* Checks shared by every kernel: pointers and sizes, not the whole operator
 * (use ps_operator_check once after building it).  elem: bytes of one
 * signal value; the (n, d) signal must fit in memory. */
static int check_signal(const ps_operator *K, int64_t d, size_t elem, const void *x,
                        const void *y)
{
    if (K == NULL || x == NULL || y == NULL)
        return PS_ENULL;
    if (K->n < 0 || K->n > INT32_MAX || d < 1)
        return PS_EINVAL;
    if (K->rowptr == NULL || K->diag == NULL || (K->val == NULL && K->rowscale == NULL))
        return PS_ENULL;
    if (K->n > 0 && K->rowptr[K->n] > 0 && K->col == NULL)
        return PS_ENULL;
    if (!ps_fits2(K->n, d, elem))
        return PS_EINVAL;
    return PS_OK;
}

/* count finite coefficients c (an array that must fit in memory). */
static int check_coefficients(int64_t count, const double *c)
{
    if (count < 0 || !ps_fits(count, sizeof(double)))
        return PS_EINVAL;
    if (count > 0 && c == NULL)
        return PS_ENULL;
    for (int64_t j = 0; j < count; j++)
        if (!isfinite(c[j]))
            return PS_ENONFINITE;
    return PS_OK;
}

/* The aliasing rules of the filters, for signals of `bytes` bytes: y is x
 * or apart from it, the work of `nwork` signals (0: none is used) overlaps
 * neither, and neither output overlaps an array of K or the ncoef
 * coefficients c. */
static int check_aliasing(const ps_operator *K, const void *x, const void *y,
                          const void *work, int nwork, uint64_t bytes, const double *c,
                          int64_t ncoef)
{
    ps_range w[2] = {{y, bytes}, {work, (uint64_t)nwork * bytes}}, r[6];
    const int nk = ps_operator_ranges(K, r);
    if (nk < 0)
        return PS_EINVAL;
    r[nk].p = x != y ? x : NULL;
    r[nk].bytes = bytes;
    r[nk + 1].p = c;
    r[nk + 1].bytes = (uint64_t)ncoef * sizeof(double);
    return ps_apart(w, 2, r, nk + 2) ? PS_OK : PS_EINVAL;
}

int ps_matvec(const ps_operator *K, int64_t d, const double *x, double *y)
{
    int err = check_signal(K, d, sizeof(double), x, y);
    if (err)
        return err;
    const uint64_t bytes = (uint64_t)K->n * (uint64_t)d * sizeof(double);
    if (x == y || check_aliasing(K, x, y, NULL, 0, bytes, NULL, 0))
        return PS_EINVAL;
    const int T = ps_internal_parallel_threads(K->n);
    if (d == 3) {
        PS_PARALLEL_FOR(T)
        for (int64_t i = 0; i < K->n; i++) {
            double g[3];
            gather3_f64(K, i, x, &g[0], &g[1], &g[2]);
            for (int c = 0; c < 3; c++)
                y[3 * i + c] = K->diag[i] * x[3 * i + c] - g[c];
        }
        return PS_OK;
    }
    PS_PARALLEL_FOR(T)
    for (int64_t i = 0; i < K->n; i++) {
        double sum[PS_COLUMN_BLOCK];
        for (int64_t c0 = 0; c0 < d; c0 += PS_COLUMN_BLOCK) {
            const int64_t nc = d - c0 < PS_COLUMN_BLOCK ? d - c0 : PS_COLUMN_BLOCK;
            gather_f64(K, i, d, c0, nc, x, sum);
            for (int64_t c = 0; c < nc; c++)
                y[i * d + c0 + c] = K->diag[i] * x[i * d + c0 + c] - sum[c];
        }
    }
    return PS_OK;
}

/* Argument checks of the product kernels: nsteps factors s, work (one
 * signal) needed for nsteps > 0. */
static int check_product(const ps_operator *K, int64_t d, int64_t nsteps,
                         const double *s, const void *x, const void *y,
                         const void *work, size_t elem)
{
    int err = check_signal(K, d, elem, x, y);
    if (!err)
        err = check_coefficients(nsteps, s);
    if (!err && nsteps > 0 && work == NULL)
        err = PS_ENULL;
    if (!err)
        err = check_aliasing(K, x, y, work, nsteps > 0 ? 1 : 0,
                             (uint64_t)K->n * (uint64_t)d * elem, s, nsteps);
    return err;
}

/* Argument checks of the Chebyshev kernels: degree + 1 coefficients, a
 * finite alpha, work (two signals) needed for degree > 0. */
static int check_chebyshev(const ps_operator *K, int64_t d, int64_t degree,
                           const double *c, double alpha, const void *x,
                           const void *y, const void *work, size_t elem)
{
    int err = check_signal(K, d, elem, x, y);
    if (!err && (degree < 0 || degree == INT64_MAX))
        err = PS_EINVAL; /* degree + 1 coefficients: no overflow below */
    if (!err)
        err = check_coefficients(degree + 1, c);
    if (!err && !(isfinite(alpha)))
        err = PS_ENONFINITE;
    if (!err && degree > 0 && work == NULL)
        err = PS_ENULL;
    if (!err && degree > 0 && !ps_fits3(K->n, d, 2, elem))
        err = PS_EINVAL; /* the two signals of work */
    if (!err)
        err = check_aliasing(K, x, y, work, degree > 0 ? 2 : 0,
                             (uint64_t)K->n * (uint64_t)d * elem, c, degree + 1);
    return err;
}

int ps_filter_product(const ps_operator *K, int64_t d, int64_t nsteps,
                      const double *s, const double *x, double *y,
                      double *work, ps_progress_fn progress, void *ctx,
                      int64_t chunk)
{
    int err = check_product(K, d, nsteps, s, x, y, work, sizeof *x);
    return err ? err : filter_product_f64(K, d, nsteps, s, x, y, work, progress, ctx, chunk);
}

/* Whether empty rows keep x exactly: f(0) = sum_j c_j T_j(1) = sum_j c_j
 * is 1 to within PS_UNIT_GAIN_TOL. */
static int unit_gain(int64_t degree, const double *c)
{
    double f0 = 0.0;
    for (int64_t j = 0; j <= degree; j++)
        f0 += c[j];
    return fabs(f0 - 1.0) < PS_UNIT_GAIN_TOL;
}

int ps_filter_chebyshev(const ps_operator *K, int64_t d, int64_t degree,
                        const double *c, double alpha, const double *x,
                        double *y, double *work, ps_progress_fn progress,
                        void *ctx, int64_t chunk)
{
    int err = check_chebyshev(K, d, degree, c, alpha, x, y, work, sizeof *x);
    return err ? err : filter_chebyshev_f64(K, d, degree, c, alpha, unit_gain(degree, c), x,
                                            y, work, progress, ctx, chunk);
}

int ps_filter_product_f32(const ps_operator *K, int64_t d, int64_t nsteps,
                          const double *s, const float *x, float *y,
                          float *work, ps_progress_fn progress, void *ctx,
                          int64_t chunk)
{
    int err = check_product(K, d, nsteps, s, x, y, work, sizeof *x);
    return err ? err : filter_product_f32(K, d, nsteps, s, x, y, work, progress, ctx, chunk);
}

int ps_filter_chebyshev_f32(const ps_operator *K, int64_t d, int64_t degree,
                            const double *c, double alpha, const float *x,
                            float *y, float *work, ps_progress_fn progress,
                            void *ctx, int64_t chunk)
{
    int err = check_chebyshev(K, d, degree, c, alpha, x, y, work, sizeof *x);
    return err ? err : filter_chebyshev_f32(K, d, degree, c, alpha, unit_gain(degree, c), x,
                                            y, work, progress, ctx, chunk);
}

size_t ps_moment_work_size(int64_t n, int64_t d)
{
    if (n < 0 || d < 1)
        return 0;
    const uint64_t blocks = ((uint64_t)n + PS_MOMENT_BLOCK - 1) / PS_MOMENT_BLOCK;
    if (blocks > 0 && (uint64_t)d > SIZE_MAX / (2 * sizeof(double)) / blocks)
        return SIZE_MAX;
    return (size_t)(blocks * 2 * (uint64_t)d) * sizeof(double);
}

/* Rows [r0, r1) of one moment step: t0 <- 2 (t1 - alpha K t1) - t0 and the
 * block's sums part = (<t0, t1>_M, <t0, t0>_M) per column, accumulated in
 * row order.  The sums live in locals (registers) while the rows run; the
 * narrow widths are constants so the column loops unroll.  Any width gives
 * the same sums in the same order as the general loop. */
static inline void moment_rows_n(const ps_operator *K, int64_t d, int64_t nc, double alpha,
                                 const double *t1, double *t0, const double *mass,
                                 int64_t r0, int64_t r1, double *part)
{
    double dot01[PS_COLUMN_BLOCK], dot00[PS_COLUMN_BLOCK], sum[PS_COLUMN_BLOCK];
    for (int64_t c = 0; c < nc; c++)
        dot01[c] = dot00[c] = 0.0;
    for (int64_t i = r0; i < r1; i++) {
        const double di = K->diag[i], mi = mass != NULL ? mass[i] : 1.0;
        if (nc == 3 && d == 3)
            gather3_f64(K, i, t1, &sum[0], &sum[1], &sum[2]);
        else
            gather_f64(K, i, d, 0, nc, t1, sum);
        const double *restrict t1i = t1 + i * d;
        double *restrict t0i = t0 + i * d;
        for (int64_t c = 0; c < nc; c++) {
            const double tn = 2.0 * (t1i[c] - alpha * (di * t1i[c] - sum[c])) - t0i[c];
            t0i[c] = tn;
            dot01[c] += mi * tn * t1i[c];
            dot00[c] += mi * tn * tn;
        }
    }
    for (int64_t c = 0; c < nc; c++) {
        part[c] = dot01[c];
        part[d + c] = dot00[c];
    }
}

typedef struct moment_args {
    const ps_operator *K;
    int64_t d;
    double alpha;
    const double *t1;
    double *t0;
    const double *mass;
} moment_args;

static void moment_block(const void *args, int64_t r0, int64_t r1, double *part)
{
    const moment_args *a = args;
    const ps_operator *K = a->K;
    const int64_t d = a->d;
    const double alpha = a->alpha, *t1 = a->t1, *mass = a->mass;
    double *t0 = a->t0;
    switch (d) {
    case 1: moment_rows_n(K, 1, 1, alpha, t1, t0, mass, r0, r1, part); return;
    case 3: moment_rows_n(K, 3, 3, alpha, t1, t0, mass, r0, r1, part); return;
    case 4: moment_rows_n(K, 4, 4, alpha, t1, t0, mass, r0, r1, part); return;
    default: break;
    }
    /* wide signals: column blocks, the sums in work */
    for (int64_t c = 0; c < 2 * d; c++)
        part[c] = 0.0;
    for (int64_t i = r0; i < r1; i++) {
        const double di = K->diag[i], mi = mass != NULL ? mass[i] : 1.0;
        double sum[PS_COLUMN_BLOCK];
        for (int64_t c0 = 0; c0 < d; c0 += PS_COLUMN_BLOCK) {
            const int64_t nc = d - c0 < PS_COLUMN_BLOCK ? d - c0 : PS_COLUMN_BLOCK;
            gather_f64(K, i, d, c0, nc, t1, sum);
            const double *restrict t1i = t1 + i * d + c0;
            double *restrict t0i = t0 + i * d + c0;
            for (int64_t c = 0; c < nc; c++) {
                const double tn = 2.0 * (t1i[c] - alpha * (di * t1i[c] - sum[c])) - t0i[c];
                t0i[c] = tn;
                part[c0 + c] += mi * tn * t1i[c];
                part[d + c0 + c] += mi * tn * tn;
            }
        }
    }
}

/* The kernels block_sums runs.  It calls them directly (not through a
 * pointer, which kept them from being inlined into the parallel loop:
 * 5 % of a moment step). */
typedef enum { PS_BLOCKS_MOMENT, PS_BLOCKS_LANCZOS, PS_BLOCKS_GRAM } ps_block_kind;

static void lanczos_block(const void *args, int64_t r0, int64_t r1, double *part);
static void gram_block(const void *args, int64_t r0, int64_t r1, double *part);

/* Runs the kernel of that kind over the blocks of PS_MOMENT_BLOCK rows of
 * an n-row operator (in parallel), each block's width sums into its own
 * slot of work, then dots[c] = the sum of the blocks' sums c in block
 * order: the same for any thread count. */
static void block_sums(int64_t n, int64_t width, ps_block_kind kind, const void *args,
                       double *work, double *dots)
{
    const int64_t nb = (n + PS_MOMENT_BLOCK - 1) / PS_MOMENT_BLOCK;
    const int T = ps_internal_parallel_threads(n);
    PS_PARALLEL_FOR(T)
    for (int64_t b = 0; b < nb; b++) {
        const int64_t r0 = b * PS_MOMENT_BLOCK;
        const int64_t r1 = n - r0 < PS_MOMENT_BLOCK ? n : r0 + PS_MOMENT_BLOCK;
        if (kind == PS_BLOCKS_MOMENT)
            moment_block(args, r0, r1, work + b * width);
        else if (kind == PS_BLOCKS_LANCZOS)
            lanczos_block(args, r0, r1, work + b * width);
        else
            gram_block(args, r0, r1, work + b * width);
    }
    for (int64_t c = 0; c < width; c++)
        dots[c] = 0.0;
    for (int64_t b = 0; b < nb; b++)
        for (int64_t c = 0; c < width; c++)
            dots[c] += work[b * width + c];
}

int ps_chebyshev_moment_step(const ps_operator *K, int64_t d, double alpha,
                             const double *t1, double *t0, const double *mass,
                             double *dots, void *work_buf, size_t work_bytes)
{
    int err = check_signal(K, d, sizeof(double), t1, t0);
    if (err)
        return err;
    if (dots == NULL || (K->n > 0 && work_buf == NULL))
        return PS_ENULL;
    if (!isfinite(alpha))
        return PS_ENONFINITE;
    if (!ps_fits2(d, 2, sizeof(double)))
        return PS_EINVAL; /* dots */
    const size_t need = ps_moment_work_size(K->n, d);
    if (work_bytes < need)
        return PS_ECAPACITY;
    /* t0, dots and work (written) apart from each other, from t1, mass
     * and the arrays of K */
    ps_range w[3] = {{t0, (uint64_t)K->n * (uint64_t)d * sizeof(double)},
                     {dots, 2 * (uint64_t)d * sizeof(double)},
                     {work_buf, need}};
    ps_range r[6];
    const int nk = ps_operator_ranges(K, r);
    if (nk < 0)
        return PS_EINVAL;
    r[nk].p = t1;
    r[nk].bytes = w[0].bytes;
    r[nk + 1].p = mass;
    r[nk + 1].bytes = (uint64_t)K->n * sizeof(double);
    if (t1 == t0 || !ps_apart(w, 3, r, nk + 2))
        return PS_EINVAL;
    const moment_args args = {K, d, alpha, t1, t0, mass};
    block_sums(K->n, 2 * d, PS_BLOCKS_MOMENT, &args, (double *)work_buf, dots);
    return PS_OK;
}

int ps_chebyshev_normal_step(const ps_operator *K, double alpha, const double *t1,
                             double *t0, const double *dirs, double *comp)
{
    int err = check_signal(K, 3, sizeof(double), t1, t0);
    if (err)
        return err;
    if (dirs == NULL || comp == NULL)
        return PS_ENULL;
    if (!isfinite(alpha))
        return PS_ENONFINITE;
    /* t0 and comp (written) apart from each other, from t1, dirs and the
     * arrays of K */
    const uint64_t bytes = (uint64_t)K->n * 3u * sizeof(double);
    ps_range w[2] = {{t0, bytes}, {comp, (uint64_t)K->n * sizeof(double)}};
    ps_range r[6];
    const int nk = ps_operator_ranges(K, r);
    if (nk < 0)
        return PS_EINVAL;
    r[nk].p = t1;
    r[nk].bytes = bytes;
    r[nk + 1].p = dirs;
    r[nk + 1].bytes = bytes;
    if (t1 == t0 || !ps_apart(w, 2, r, nk + 2))
        return PS_EINVAL;
    const int T = ps_internal_parallel_threads(K->n);
    PS_PARALLEL_FOR(T)
    for (int64_t i = 0; i < K->n; i++) {
        /* the arithmetic of moment_rows_n for d = 3 */
        double g[3];
        gather3_f64(K, i, t1, &g[0], &g[1], &g[2]);
        const double di = K->diag[i];
        const double *t1i = t1 + 3 * i, *ni = dirs + 3 * i;
        double *t0i = t0 + 3 * i;
        for (int c = 0; c < 3; c++)
            t0i[c] = 2.0 * (t1i[c] - alpha * (di * t1i[c] - g[c])) - t0i[c];
        /* one product a statement: no fused multiply-add */
        const double p0 = t0i[0] * ni[0], p1 = t0i[1] * ni[1], p2 = t0i[2] * ni[2];
        const double s02 = p0 + p2;
        comp[i] = s02 + p1;
    }
    return PS_OK;
}

typedef struct lanczos_args {
    const ps_operator *K;
    int nt;             /* terms of the combination, 1 to 3 */
    const double *v[3]; /* its vectors (the given ones of z, r, r_prev) */
    double c[3];        /* and their coefficients */
    double *r_next, *z_next;
    const double *mass;
} lanczos_args;

/* Row j of the combination r_next = sum_t c_t v_t of nt terms: one
 * expression for a row and for the neighbours it gathers, so the gathered
 * values are the bits stored in r_next. */
static PS_ROW_INLINE double lanczos_value(int nt, const double *v0, const double *v1,
                                          const double *v2, double c0, double c1, double c2,
                                          int64_t j)
{
    double x = c0 * v0[j];
    if (nt > 1)
        x += c1 * v1[j];
    if (nt > 2)
        x += c2 * v2[j];
    return x;
}

/* Rows [r0, r1) of a Lanczos step with nt terms: r_next and z_next = K
 * r_next, and the block's sums part = (<r_next, r_next>_M,
 * <r_next, z_next>_M) in row order.  (K r)_i as ps_matvec computes it, 0
 * for an empty row.  weighted (K->val given) and massed (mass given) are
 * constants where this is inlined: the row loop tests neither (testing
 * both there cost 8 %).  Everything the rows read is in locals (stores to
 * r_next could alias the coefficients for all the compiler knows). */
static PS_ROW_INLINE void lanczos_rows(const lanczos_args *a, int nt, int weighted, int massed,
                                       int64_t r0, int64_t r1, double *part)
{
    const double *const v0 = a->v[0], *const v1 = a->v[1], *const v2 = a->v[2];
    const double c0 = a->c[0], c1 = a->c[1], c2 = a->c[2];
    const double *const mass = a->mass, *const diag = a->K->diag;
    const double *const val = a->K->val, *const rowscale = a->K->rowscale;
    const int64_t *const rowptr = a->K->rowptr;
    const int32_t *const col = a->K->col;
    double *const r_next = a->r_next, *const z_next = a->z_next;
    double nn = 0.0, nz = 0.0;
    for (int64_t i = r0; i < r1; i++) {
        const double x = lanczos_value(nt, v0, v1, v2, c0, c1, c2, i);
        const double mi = massed ? mass[i] : 1.0;
        r_next[i] = x;
        nn += mi * x * x;
        const int64_t k0 = rowptr[i], k1 = rowptr[i + 1];
        double acc = 0.0, kx;
        if (!weighted) {
            for (int64_t k = k0; k < k1; k++)
                acc += lanczos_value(nt, v0, v1, v2, c0, c1, c2, col[k]);
            const double sum = acc * rowscale[i];
            kx = diag[i] * x - sum; /* the statements of ps_matvec: its bits */
        } else {
            for (int64_t k = k0; k < k1; k++)
                acc += val[k] * lanczos_value(nt, v0, v1, v2, c0, c1, c2, col[k]);
            kx = diag[i] * x - acc;
        }
        if (k0 == k1 && diag[i] == 0.0)
            kx = 0.0; /* an empty row */
        z_next[i] = kx;
        nz += mi * x * kx;
    }
    part[0] = nn;
    part[1] = nz;
}

/* lanczos_rows with weighted and massed constants. */
static PS_ROW_INLINE void lanczos_rows_nt(const lanczos_args *a, int nt, int64_t r0,
                                          int64_t r1, double *part)
{
    if (a->K->val == NULL) {
        if (a->mass != NULL)
            lanczos_rows(a, nt, 0, 1, r0, r1, part);
        else
            lanczos_rows(a, nt, 0, 0, r0, r1, part);
    } else {
        if (a->mass != NULL)
            lanczos_rows(a, nt, 1, 1, r0, r1, part);
        else
            lanczos_rows(a, nt, 1, 0, r0, r1, part);
    }
}

/* lanczos_rows without z_next: r_next and <r_next, r_next>_M only (a
 * separate loop: the test for z_next in the row loop cost 8 %). */
static PS_ROW_INLINE void lanczos_norm_rows(const lanczos_args *a, int nt, int64_t r0,
                                            int64_t r1, double *part)
{
    const double *const v0 = a->v[0], *const v1 = a->v[1], *const v2 = a->v[2];
    const double c0 = a->c[0], c1 = a->c[1], c2 = a->c[2], *const mass = a->mass;
    double *const r_next = a->r_next;
    double nn = 0.0;
    for (int64_t i = r0; i < r1; i++) {
        const double x = lanczos_value(nt, v0, v1, v2, c0, c1, c2, i);
        r_next[i] = x;
        nn += (mass != NULL ? mass[i] : 1.0) * x * x;
    }
    part[0] = nn;
    part[1] = 0.0;
}

/* lanczos_rows or lanczos_norm_rows with the number of terms a constant. */
static void lanczos_block(const void *args, int64_t r0, int64_t r1, double *part)
{
    const lanczos_args *a = args;
    if (a->z_next == NULL) {
        switch (a->nt) {
        case 1: lanczos_norm_rows(a, 1, r0, r1, part); return;
        case 2: lanczos_norm_rows(a, 2, r0, r1, part); return;
        default: lanczos_norm_rows(a, 3, r0, r1, part); return;
        }
    }
    switch (a->nt) {
    case 1: lanczos_rows_nt(a, 1, r0, r1, part); return;
    case 2: lanczos_rows_nt(a, 2, r0, r1, part); return;
    default: lanczos_rows_nt(a, 3, r0, r1, part); return;
    }
}

int ps_lanczos_step(const ps_operator *K, const double *mass, const double *coef,
                    const double *z, const double *r, const double *r_prev,
                    double *r_next, double *z_next, double *dots, void *work_buf,
                    size_t work_bytes)
{
    int err = check_signal(K, 1, sizeof(double), z, r_next);
    if (err)
        return err;
    if (coef == NULL || dots == NULL || (K->n > 0 && work_buf == NULL))
        return PS_ENULL;
    /* the vectors given, with their coefficients */
    lanczos_args a = {K, 0, {NULL, NULL, NULL}, {0.0, 0.0, 0.0}, r_next, z_next, mass};
    const double *given[3] = {z, r, r_prev};
    for (int t = 0; t < 3; t++)
        if (given[t] != NULL) {
            if (!isfinite(coef[t]))
                return PS_ENONFINITE;
            a.v[a.nt] = given[t];
            a.c[a.nt++] = coef[t];
        }
    const size_t need = ps_moment_work_size(K->n, 1);
    if (work_bytes < need)
        return PS_ECAPACITY;
    /* r_next, z_next, dots and work (written) apart from each other, from
     * z, r, r_prev, mass and the arrays of K */
    const uint64_t bytes = (uint64_t)K->n * sizeof(double);
    ps_range w[4] = {{r_next, bytes}, {z_next, bytes}, {dots, 2 * sizeof(double)},
                     {work_buf, need}};
    ps_range rd[8];
    const int nk = ps_operator_ranges(K, rd);
    if (nk < 0)
        return PS_EINVAL;
    const void *read[4] = {z, r, r_prev, mass};
    for (int t = 0; t < 4; t++) {
        rd[nk + t].p = read[t];
        rd[nk + t].bytes = bytes;
    }
    if (!ps_apart(w, 4, rd, nk + 4))
        return PS_EINVAL;
    block_sums(K->n, 2, PS_BLOCKS_LANCZOS, &a, (double *)work_buf, dots);
    return PS_OK;
}

typedef struct gram_args {
    int64_t k, stride;
    const double *rows, *w;
} gram_args;

/* Columns [r0, r1) of the Gram sums, the pairs p <= q in order into part:
 * four q at a time, so that four independent sums share each load of
 * w_i x_p[i] (one sum alone waits for its additions); each sum still runs
 * over i in order. */
static void gram_block(const void *args, int64_t r0, int64_t r1, double *part)
{
    const gram_args *a = args;
    const int64_t k = a->k, stride = a->stride;
    const double *const w = a->w;
    int64_t s = 0;
    for (int64_t p = 0; p < k; p++) {
        const double *const xp = a->rows + p * stride;
        int64_t q = p;
        for (; q + 4 <= k; q += 4) {
            const double *const x0 = a->rows + q * stride, *const x1 = x0 + stride;
            const double *const x2 = x1 + stride, *const x3 = x2 + stride;
            double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
            for (int64_t i = r0; i < r1; i++) {
                const double wx = (w != NULL ? w[i] : 1.0) * xp[i];
                s0 += wx * x0[i];
                s1 += wx * x1[i];
                s2 += wx * x2[i];
                s3 += wx * x3[i];
            }
            part[s] = s0;
            part[s + 1] = s1;
            part[s + 2] = s2;
            part[s + 3] = s3;
            s += 4;
        }
        for (; q < k; q++) {
            const double *const xq = a->rows + q * stride;
            double sum = 0.0;
            for (int64_t i = r0; i < r1; i++)
                sum += ((w != NULL ? w[i] : 1.0) * xp[i]) * xq[i];
            part[s++] = sum;
        }
    }
}

size_t ps_weighted_gram_work_size(int64_t n, int64_t k)
{
    if (n < 0 || k < 1)
        return 0;
    const uint64_t blocks = ((uint64_t)n + PS_MOMENT_BLOCK - 1) / PS_MOMENT_BLOCK;
    if ((uint64_t)k > (uint64_t)INT32_MAX)
        return SIZE_MAX;
    const uint64_t pairs = (uint64_t)k * ((uint64_t)k + 1) / 2;
    if (blocks > 0 && pairs > SIZE_MAX / sizeof(double) / blocks)
        return SIZE_MAX;
    return (size_t)(blocks * pairs) * sizeof(double);
}

int ps_weighted_gram(int64_t n, int64_t k, const double *rows, int64_t stride,
                     const double *weights, double *gram, void *work, size_t work_bytes)
{
    if (n < 0 || k < 1 || stride < n || !ps_fits2(k, k, sizeof(double)))
        return PS_EINVAL;
    /* the rows span (k - 1) stride + n values */
    if (!ps_fits2(k - 1, stride, sizeof(double)) || !ps_fits((k - 1) * stride + n, sizeof(double)))
        return PS_EINVAL;
    if (gram == NULL || (n > 0 && rows == NULL))
        return PS_ENULL;
    const size_t need = ps_weighted_gram_work_size(n, k);
    if (need == SIZE_MAX)
        return PS_EINVAL;
    if (work_bytes < need)
        return PS_ECAPACITY;
    if (need > 0 && work == NULL)
        return PS_ENULL;
    const uint64_t row_bytes = (uint64_t)((k - 1) * stride + n) * sizeof(double);
    ps_range w[2] = {{gram, (uint64_t)(k * k) * sizeof(double)}, {work, need}};
    ps_range r[2] = {{rows, n > 0 ? row_bytes : 0}, {weights, (uint64_t)n * sizeof(double)}};
    if (!ps_apart(w, 2, r, 2))
        return PS_EINVAL;
    if (n == 0) {
        for (int64_t c = 0; c < k * k; c++)
            gram[c] = 0.0;
        return PS_OK;
    }
    /* the packed sums of the pairs p <= q go to the first k (k + 1) / 2
     * entries of gram, then out to their two places, from the last pair
     * back (each lands at or after its packed place) */
    const int64_t pairs = k * (k + 1) / 2;
    const gram_args a = {k, stride, rows, weights};
    block_sums(n, pairs, PS_BLOCKS_GRAM, &a, (double *)work, gram);
    int64_t s = pairs;
    for (int64_t p = k - 1; p >= 0; p--)
        for (int64_t q = k - 1; q >= p; q--) {
            const double v = gram[--s];
            gram[p * k + q] = v;
            gram[q * k + p] = v;
        }
    return PS_OK;
}

/* The largest double that rounds to a finite float: FLT_MAX plus just
 * under half its ulp (2^103); from FLT_MAX + 2^103 on, rounding to nearest
 * (ties to even) gives infinity. */
#define PS_FLOAT_ROUNDS_FINITE 0x1.ffffffp127

int ps_round_to_float(int64_t count, const double *x, double *y)
{
    if (count < 0 || !ps_fits(count, sizeof(double)))
        return PS_EINVAL;
    if (count > 0 && (x == NULL || y == NULL))
        return PS_ENULL;
    if (x != y && ps_overlap(x, (uint64_t)count * sizeof(double), y,
                             (uint64_t)count * sizeof(double)))
        return PS_EINVAL;
    for (int64_t j = 0; j < count; j++)
        if (!(fabs(x[j]) < PS_FLOAT_ROUNDS_FINITE))
            return PS_ENONFINITE; /* NaN, infinite, or rounds to infinity */
    for (int64_t j = 0; j < count; j++) {
        /* a double beyond FLT_MAX is outside float's range (undefined in
         * C), though it rounds to FLT_MAX */
        const double a = fabs(x[j]) > FLT_MAX ? copysign((double)FLT_MAX, x[j]) : x[j];
        y[j] = (double)(float)a;
    }
    return PS_OK;
}

int ps_set_num_threads(int nthreads)
{
    if (nthreads < 1)
        return PS_EINVAL;
#ifdef _OPENMP
    omp_set_num_threads(nthreads);
#endif
    return PS_OK;
}

int ps_get_num_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
