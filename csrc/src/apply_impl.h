/*
 * apply_impl.h -- the filter kernels, written once for one signal type.
 * Included by apply.c with REAL (double or float) and SUFFIX (the suffix of
 * the function names) defined.  Not a public header.
 *
 * Every kernel is one pass over the rows: for row i it gathers the
 * neighbour values, forms (K x)_i and writes its outputs for row i only, so
 * each degree of a filter costs one sweep over the operator and the signal.
 *
 * Empty rows (empty_row in apply.c) are copied instead of computed when the
 * filter's f(0) is 1 (`keep`; always for the product form): their values in
 * every term of the recurrence, and in the result, are then the bits of x.
 * Their neighbours see the same sums either way (x - s (+-0) is x but for
 * the sign of a zero, which no sum starting from +0 can tell).
 */
#define PS_CAT2(a, b) a##b
#define PS_CAT(a, b) PS_CAT2(a, b)
#define FN(name) PS_CAT(name, SUFFIX)

/* sum_j w_ij x_j for columns [c0, c0 + nc) of row i, nc <= PS_COLUMN_BLOCK.
 * The sums run in a local array that nothing else can point into, so with
 * nc a constant (gather below) they stay in registers instead of being
 * stored and reloaded through `sum` at every neighbour. */
static PS_ROW_INLINE void FN(gather_n)(const ps_operator *K, int64_t i, int64_t d,
                                int64_t c0, int64_t nc, const REAL *x,
                                double *sum)
{
    const int64_t k0 = K->rowptr[i], k1 = K->rowptr[i + 1];
    double acc[PS_COLUMN_BLOCK];
    for (int64_t c = 0; c < nc; c++)
        acc[c] = 0.0;
    if (K->val == NULL) {
        for (int64_t k = k0; k < k1; k++) {
            const REAL *xj = x + (int64_t)K->col[k] * d + c0;
            for (int64_t c = 0; c < nc; c++)
                acc[c] += xj[c];
        }
        for (int64_t c = 0; c < nc; c++)
            sum[c] = acc[c] * K->rowscale[i];
    } else {
        for (int64_t k = k0; k < k1; k++) {
            const REAL *xj = x + (int64_t)K->col[k] * d + c0;
            const double wk = K->val[k];
            for (int64_t c = 0; c < nc; c++)
                acc[c] += wk * xj[c];
        }
        for (int64_t c = 0; c < nc; c++)
            sum[c] = acc[c];
    }
}

/* gather_n with the narrow widths (scalars, colours) as constants, so the
 * compiler unrolls their column loops; the same sums in the same order. */
static PS_ROW_INLINE void FN(gather)(const ps_operator *K, int64_t i, int64_t d,
                              int64_t c0, int64_t nc, const REAL *x,
                              double *sum)
{
    switch (nc) {
    case 1: FN(gather_n)(K, i, d, c0, 1, x, sum); break;
    case 2: FN(gather_n)(K, i, d, c0, 2, x, sum); break;
    case 3: FN(gather_n)(K, i, d, c0, 3, x, sum); break;
    case 4: FN(gather_n)(K, i, d, c0, 4, x, sum); break;
    case 8: FN(gather_n)(K, i, d, c0, 8, x, sum); break;
    case 16: FN(gather_n)(K, i, d, c0, 16, x, sum); break;
    default: FN(gather_n)(K, i, d, c0, nc, x, sum); break;
    }
}

/* The d == 3 case (coordinates), kept in registers: sum_j w_ij x_j. */
static PS_ROW_INLINE void FN(gather3)(const ps_operator *K, int64_t i, const REAL *x,
                               double *s0, double *s1, double *s2)
{
    const int64_t k0 = K->rowptr[i], k1 = K->rowptr[i + 1];
    const int32_t *col = K->col;
    double a = 0.0, b = 0.0, c = 0.0;
    if (K->val == NULL) {
        for (int64_t k = k0; k < k1; k++) {
            const REAL *xj = x + 3 * (int64_t)col[k];
            a += xj[0]; b += xj[1]; c += xj[2];
        }
        const double w = K->rowscale[i];
        a *= w; b *= w; c *= w;
    } else {
        const double *val = K->val;
        for (int64_t k = k0; k < k1; k++) {
            const REAL *xj = x + 3 * (int64_t)col[k];
            const double wk = val[k];
            a += wk * xj[0]; b += wk * xj[1]; c += wk * xj[2];
        }
    }
    *s0 = a; *s1 = b; *s2 = c;
}


/* Row i of y is row i of x (d values). */
static inline void FN(copy_row)(int64_t d, int64_t i, const REAL *x, REAL *y)
{
    for (int64_t c = 0; c < d; c++)
        y[i * d + c] = x[i * d + c];
}

/* One lambda-mu factor: y = x - s K x; empty rows are copied. */
static void FN(product_step)(const ps_operator *K, int64_t d, double s,
                             const REAL *x, REAL *y, int T)
{
    if (d == 3) {
        PS_PARALLEL_FOR(T)
        for (int64_t i = 0; i < K->n; i++) {
            if (empty_row(K, i)) {
                FN(copy_row)(3, i, x, y);
                continue;
            }
            const double di = K->diag[i];
            double g[3];
            FN(gather3)(K, i, x, &g[0], &g[1], &g[2]);
            const REAL *xi = x + 3 * i;
            REAL *yi = y + 3 * i;
            for (int c = 0; c < 3; c++)
                yi[c] = (REAL)(xi[c] - s * (di * xi[c] - g[c]));
        }
        return;
    }
    PS_PARALLEL_FOR(T)
    for (int64_t i = 0; i < K->n; i++) {
        if (empty_row(K, i)) {
            FN(copy_row)(d, i, x, y);
            continue;
        }
        const double di = K->diag[i];
        double sum[PS_COLUMN_BLOCK];
        for (int64_t c0 = 0; c0 < d; c0 += PS_COLUMN_BLOCK) {
            const int64_t nc = d - c0 < PS_COLUMN_BLOCK ? d - c0 : PS_COLUMN_BLOCK;
            FN(gather)(K, i, d, c0, nc, x, sum);
            const REAL *xi = x + i * d + c0;
            REAL *yi = y + i * d + c0;
            for (int64_t c = 0; c < nc; c++) {
                const double kx = di * xi[c] - sum[c];
                yi[c] = (REAL)(xi[c] - s * kx);
            }
        }
    }
}

/* One Chebyshev degree, fused: with S = I - alpha K,
 *   t_new = 2 S t1 - t0   (written over t0),   acc += c t_new.
 * keep: empty rows take t_new = t1 and leave acc as it is. */
static void FN(chebyshev_step)(const ps_operator *K, int64_t d, double alpha,
                               double c, int keep, const REAL *t1, REAL *t0, REAL *acc,
                               int T)
{
    if (d == 3) {
        PS_PARALLEL_FOR(T)
        for (int64_t i = 0; i < K->n; i++) {
            if (keep && empty_row(K, i)) {
                FN(copy_row)(3, i, t1, t0);
                continue;
            }
            const double di = K->diag[i];
            double g[3];
            FN(gather3)(K, i, t1, &g[0], &g[1], &g[2]);
            const REAL *t1i = t1 + 3 * i;
            REAL *t0i = t0 + 3 * i;
            REAL *ai = acc + 3 * i;
            for (int cc = 0; cc < 3; cc++) {
                const double tn = 2.0 * (t1i[cc] - alpha * (di * t1i[cc] - g[cc])) - t0i[cc];
                t0i[cc] = (REAL)tn;
                ai[cc] = (REAL)(ai[cc] + c * tn);
            }
        }
        return;
    }
    PS_PARALLEL_FOR(T)
    for (int64_t i = 0; i < K->n; i++) {
        if (keep && empty_row(K, i)) {
            FN(copy_row)(d, i, t1, t0);
            continue;
        }
        const double di = K->diag[i];
        double sum[PS_COLUMN_BLOCK];
        for (int64_t c0 = 0; c0 < d; c0 += PS_COLUMN_BLOCK) {
            const int64_t nc = d - c0 < PS_COLUMN_BLOCK ? d - c0 : PS_COLUMN_BLOCK;
            FN(gather)(K, i, d, c0, nc, t1, sum);
            const REAL *t1i = t1 + i * d + c0;
            REAL *t0i = t0 + i * d + c0;
            REAL *ai = acc + i * d + c0;
            for (int64_t cc = 0; cc < nc; cc++) {
                const double kx = di * t1i[cc] - sum[cc];
                const double tn = 2.0 * (t1i[cc] - alpha * kx) - t0i[cc];
                t0i[cc] = (REAL)tn;
                ai[cc] = (REAL)(ai[cc] + c * tn);
            }
        }
    }
}

/* First Chebyshev degree: t1 = S t0, acc = c0 t0 + c1 t1.
 * keep: empty rows take t1 = t0 and acc = t0. */
static void FN(chebyshev_first)(const ps_operator *K, int64_t d, double alpha,
                                double cz, double c1, int keep, const REAL *t0,
                                REAL *t1, REAL *acc, int T)
{
    PS_PARALLEL_FOR(T)
    for (int64_t i = 0; i < K->n; i++) {
        if (keep && empty_row(K, i)) {
            FN(copy_row)(d, i, t0, t1);
            FN(copy_row)(d, i, t0, acc);
            continue;
        }
        const double di = K->diag[i];
        double sum[PS_COLUMN_BLOCK];
        for (int64_t c0 = 0; c0 < d; c0 += PS_COLUMN_BLOCK) {
            const int64_t nc = d - c0 < PS_COLUMN_BLOCK ? d - c0 : PS_COLUMN_BLOCK;
            FN(gather)(K, i, d, c0, nc, t0, sum);
            const REAL *t0i = t0 + i * d + c0;
            REAL *t1i = t1 + i * d + c0;
            REAL *ai = acc + i * d + c0;
            for (int64_t cc = 0; cc < nc; cc++) {
                const double kx = di * t0i[cc] - sum[cc];
                const double tn = t0i[cc] - alpha * kx;
                t1i[cc] = (REAL)tn;
                ai[cc] = (REAL)(cz * t0i[cc] + c1 * tn);
            }
        }
    }
}

static int FN(filter_product)(const ps_operator *K, int64_t d, int64_t nsteps,
                              const double *s, const REAL *x, REAL *y,
                              REAL *work, ps_progress_fn progress, void *ctx,
                              int64_t chunk)
{
    const size_t bytes = (size_t)K->n * (size_t)d * sizeof(REAL);
    const REAL *src = x;
    const int T = ps_internal_parallel_threads(K->n); /* once per call */
    if (nsteps == 0) {
        if (y != x)
            memmove(y, x, bytes);
        return PS_OK;
    }
    /* Alternate the destinations so that the last factor lands in y: the
     * first goes to y when nsteps is odd.  In place (x == y) that first
     * step would overwrite what it gathers from, so x is copied to work
     * first; for an even nsteps it goes to work and no copy is needed. */
    if (x == y && nsteps % 2 == 1) {
        memcpy(work, x, bytes);
        src = work;
    }
    int to_y = (int)(nsteps % 2);
    for (int64_t j = 0; j < nsteps; j++) {
        REAL *dst = to_y ? y : work;
        FN(product_step)(K, d, s[j], src, dst, T);
        src = dst;
        to_y = !to_y;
        if (progress != NULL && chunk > 0 && ((j + 1) % chunk == 0 || j + 1 == nsteps))
            if (progress(ctx, j + 1, nsteps))
                return PS_ECANCELLED;
    }
    if (src != y)
        memcpy(y, src, bytes);
    return PS_OK;
}

/* keep: f(0) = 1, empty rows of y are those of x (see the top). */
static int FN(filter_chebyshev)(const ps_operator *K, int64_t d,
                                int64_t degree, const double *c, double alpha,
                                int keep, const REAL *x, REAL *y, REAL *work,
                                ps_progress_fn progress, void *ctx,
                                int64_t chunk)
{
    const int64_t nd = K->n * d;
    /* degree 0 needs no work (it may be NULL: no offset is added then) */
    REAL *t0 = work, *t1 = degree > 0 ? work + nd : NULL;
    const int T = ps_internal_parallel_threads(K->n); /* once per call */
    if (degree == 0) {
        PS_PARALLEL_FOR(T)
        for (int64_t i = 0; i < K->n; i++) {
            if (keep && empty_row(K, i)) {
                FN(copy_row)(d, i, x, y); /* a no-op in place */
                continue;
            }
            for (int64_t k = i * d; k < (i + 1) * d; k++)
                y[k] = (REAL)(c[0] * x[k]);
        }
        return PS_OK;
    }
    memcpy(t0, x, (size_t)nd * sizeof(REAL)); /* y may alias x */
    FN(chebyshev_first)(K, d, alpha, c[0], c[1], keep, t0, t1, y, T);
    for (int64_t j = 2; j <= degree; j++) {
        FN(chebyshev_step)(K, d, alpha, c[j], keep, t1, t0, y, T);
        REAL *t = t0; t0 = t1; t1 = t; /* newest term becomes t1 */
        if (progress != NULL && chunk > 0 && (j % chunk == 0 || j == degree))
            if (progress(ctx, j, degree))
                return PS_ECANCELLED;
    }
    return PS_OK;
}

#undef FN
#undef PS_CAT
#undef PS_CAT2
