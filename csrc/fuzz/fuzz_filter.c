/* fuzz_filter.c -- libFuzzer target: ps_matvec, ps_filter_product and
 * ps_filter_chebyshev (double and float) with arbitrary coefficients (any
 * bit pattern: NaN, inf, huge; now and then scaled to sum to 1, or rounded
 * to float by ps_round_to_float), scales, degrees, signal widths, progress
 * cancellation, on an operator built from fuzzed edges with fixed vertices.
 * Checks: documented error codes only; x is never written; in-place and
 * out-of-place runs give the same bits; a non-finite coefficient is always
 * reported; rows without neighbours keep the bits of x whenever f(0) = 1
 * (the product form, a series summing to 1); rounded factors are floats.
 * Then the aliasing rules, broken on purpose (work overlapping x or y, y a
 * shifted x, the operator's arrays as output: PS_EINVAL, nothing written),
 * the moment step and the Lanczos step against plain loops (and their own
 * size and overlap errors), ps_vertex_normals against its definition (an
 * eigenvector of the least eigenvalue; its errors), the thread count
 * functions, ps_strerror and ps_version. */
#include "pysmooth.h"
#include "fuzz_input.h"

#define MAXN 40
#define MAXE 160
#define MAXD 10
#define MAXDEG 64

typedef struct cancel_ctx { int64_t calls, stop_after; } cancel_ctx;

static int cancel_cb(void *ctx, int64_t done, int64_t total)
{
    cancel_ctx *c = ctx;
    FUZZ_ASSERT(done >= 1 && done <= total);
    return ++c->calls >= c->stop_after;
}

/* A filter or ps_matvec with a written buffer overlapping another one:
 * refused with PS_EINVAL before anything is written. */
static void check_aliasing(fuzz_input *in, const ps_operator *K, int64_t n, int64_t d,
                           int64_t count, const double *c, double alpha)
{
    if (count < 1 || !isfinite(alpha))
        return;
    for (int64_t j = 0; j <= count; j++)
        if (!isfinite(c[j]))
            return;
    const int64_t nd = n * d;
    static double buf[4 * MAXN * MAXD], before[4 * MAXN * MAXD];
    static float fbuf[4 * MAXN * MAXD], fbefore[4 * MAXN * MAXD];
    for (int64_t k = 0; k < 4 * nd; k++) {
        buf[k] = (double)(int8_t)take_u8(in) / 8.0;
        fbuf[k] = (float)buf[k];
    }
    memcpy(before, buf, sizeof(double) * (size_t)(4 * nd));
    memcpy(fbefore, fbuf, sizeof(float) * (size_t)(4 * nd));
    const uint8_t how = take_u8(in);
    const int64_t shift = 1 + take_below(in, nd); /* 1 .. nd: overlaps below nd */
    double *x = buf, *y = buf + 2 * nd, *w = buf + nd; /* Chebyshev: w over y if 2 nd */
    float *xf = fbuf, *yf = fbuf + 2 * nd, *wf = fbuf + nd;
    int want = PS_EINVAL;
    switch (how % 6) {
    case 0: w = x + shift - 1; wf = xf + shift - 1; break; /* work over x */
    case 1: /* y a shifted x (adjacent at shift = nd: apart), the work after both */
        y = x + shift; yf = xf + shift; w = buf + 2 * nd; wf = fbuf + 2 * nd;
        if (shift == nd)
            want = -1;
        break;
    case 2: w = y - shift; wf = yf - shift; break; /* work (one or two signals) into y */
    case 3: y = (double *)(void *)(uintptr_t)K->diag; break; /* y over the operator */
    case 4: w = (double *)(void *)(uintptr_t)K->rowptr; break; /* work over the operator */
    default: /* y = x (in place: legal) or shifted */
        y = x + shift - 1; yf = xf + shift - 1; want = shift == 1 ? -2 : PS_EINVAL; break;
    }
    if (how % 6 == 3 || how % 6 == 4) {
        if (n == 0)
            return;
        xf = NULL; /* double only: the float kernels would read K's arrays as signals */
    }
    const int product = (how >> 3) & 1, single = (how >> 4) & 1 && xf != NULL;
    /* case 2 with the product form: one signal of work ending at y + nd - shift:
     * overlaps y only when shift < nd */
    if (how % 6 == 2 && product)
        want = shift < nd ? PS_EINVAL : -1;
    if (how % 6 == 2 && !product)
        want = PS_EINVAL; /* two signals from y - shift: always over y */
    int err;
    if (single) {
        err = product ? ps_filter_product_f32(K, d, count, c, xf, yf, wf, NULL, NULL, 0)
                      : ps_filter_chebyshev_f32(K, d, count, c, alpha, xf, yf, wf, NULL, NULL, 0);
    } else {
        err = product ? ps_filter_product(K, d, count, c, x, y, w, NULL, NULL, 0)
                      : ps_filter_chebyshev(K, d, count, c, alpha, x, y, w, NULL, NULL, 0);
    }
    if (want == -1 || want == -2) { /* a legal layout (apart, or in place) */
        FUZZ_ASSERT(err == PS_OK);
        return;
    }
    if (err != want)
        fprintf(stderr, "aliasing: case %d product %d single %d shift %lld nd %lld err %d\n",
                how % 6, product, single, (long long)shift, (long long)nd, err);
    FUZZ_ASSERT(err == want);
    FUZZ_ASSERT(memcmp(before, buf, sizeof(double) * (size_t)(4 * nd)) == 0);
    FUZZ_ASSERT(memcmp(fbefore, fbuf, sizeof(float) * (size_t)(4 * nd)) == 0);
    /* ps_matvec: x and y apart, never equal */
    if (shift < nd)
        FUZZ_ASSERT(ps_matvec(K, d, buf, buf + shift) == PS_EINVAL);
    FUZZ_ASSERT(ps_matvec(K, d, buf, buf) == PS_EINVAL);
    FUZZ_ASSERT(memcmp(before, buf, sizeof(double) * (size_t)(4 * nd)) == 0);
}

/* ps_chebyshev_moment_step against the plain recurrence, and its errors. */
static void check_moments(fuzz_input *in, const ps_operator *K, int64_t n, int64_t d,
                          double alpha)
{
    static double t1[MAXN * MAXD], t0[MAXN * MAXD], ref[MAXN * MAXD], mass[MAXN];
    static double dots[2 * MAXD], want[2 * MAXD], mag[2 * MAXD], work[2 * MAXD + 8];
    const double a = isfinite(alpha) && fabs(alpha) < 4.0 ? alpha : 0.5;
    for (int64_t k = 0; k < n * d; k++) {
        t1[k] = (double)(int8_t)take_u8(in) / 16.0;
        t0[k] = (double)(int8_t)take_u8(in) / 16.0;
    }
    const int with_mass = take_u8(in) & 1;
    for (int64_t i = 0; i < n; i++)
        mass[i] = 0.25 + (double)take_u8(in) / 64.0;
    const size_t ws = ps_moment_work_size(n, d);
    FUZZ_ASSERT(ws == (n > 0 ? 2 * (size_t)d * sizeof(double) : 0)); /* n <= one block */
    FUZZ_ASSERT(ps_moment_work_size(-1, d) == 0 && ps_moment_work_size(n, 0) == 0);
    /* the plain recurrence, row by row */
    for (int64_t c = 0; c < 2 * d; c++)
        want[c] = mag[c] = 0.0;
    for (int64_t i = 0; i < n; i++) {
        const double mi = with_mass ? mass[i] : 1.0;
        for (int64_t c = 0; c < d; c++) {
            double sum = 0.0;
            for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++)
                sum += (K->val != NULL ? K->val[k] : K->rowscale[i]) * t1[K->col[k] * d + c];
            const double tn = 2.0 * (t1[i * d + c] - a * (K->diag[i] * t1[i * d + c] - sum)) -
                              t0[i * d + c];
            ref[i * d + c] = tn;
            want[c] += mi * tn * t1[i * d + c];
            want[d + c] += mi * tn * tn;
            mag[c] += fabs(mi * tn * t1[i * d + c]);
            mag[d + c] += mi * tn * tn;
        }
    }
    static double t0c[MAXN * MAXD];
    memcpy(t0c, t0, sizeof(double) * (size_t)(n * d));
    /* errors first: nothing written */
    if (ws > 0) {
        FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, a, t1, t0, NULL, dots, work, ws - 1) ==
                    PS_ECAPACITY);
        FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, a, t1, t0, NULL, dots, t0, ws) == PS_EINVAL);
    }
    if (n > 0) {
        FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, a, t1, t1, NULL, dots, work, ws) == PS_EINVAL);
        FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, a, t1, t0, NULL, t0 + (n * d) / 2, work, ws) ==
                    PS_EINVAL);
        FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, a, t1, t0, t0, dots, work, ws) == PS_EINVAL);
    }
    FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, NAN, t1, t0, NULL, dots, work, ws) ==
                PS_ENONFINITE);
    FUZZ_ASSERT(ps_chebyshev_moment_step(K, INT64_MAX / 4, a, t1, t0, NULL, dots, work, ws) ==
                PS_EINVAL);
    FUZZ_ASSERT(memcmp(t0, t0c, sizeof(double) * (size_t)(n * d)) == 0);
    /* ps_chebyshev_normal_step (d = 3) on a copy of t0: components in
     * their order, and below the moment step's bits of t0 */
    static double tn[MAXN * 3], dirs[MAXN * 3], comp[MAXN];
    if (d == 3) {
        memcpy(tn, t0, sizeof(double) * (size_t)(n * 3));
        for (int64_t k = 0; k < n * 3; k++)
            dirs[k] = (double)(int8_t)take_u8(in) / 32.0;
        FUZZ_ASSERT(ps_chebyshev_normal_step(K, NAN, t1, tn, dirs, comp) == PS_ENONFINITE);
        if (n > 0)
            FUZZ_ASSERT(ps_chebyshev_normal_step(K, a, t1, tn, tn, comp) == PS_EINVAL);
        FUZZ_ASSERT(ps_chebyshev_normal_step(K, a, t1, tn, dirs, comp) == PS_OK);
        for (int64_t i = 0; i < n; i++) {
            const double p0 = tn[3 * i] * dirs[3 * i], p1 = tn[3 * i + 1] * dirs[3 * i + 1];
            const double p2 = tn[3 * i + 2] * dirs[3 * i + 2], s02 = p0 + p2;
            FUZZ_ASSERT(comp[i] == s02 + p1);
        }
    }
    FUZZ_ASSERT(ps_chebyshev_moment_step(K, d, a, t1, t0, with_mass ? mass : NULL, dots,
                                         n > 0 ? work : NULL, ws) == PS_OK);
    if (d == 3)
        FUZZ_ASSERT(memcmp(tn, t0, sizeof(double) * (size_t)(n * 3)) == 0);
    for (int64_t k = 0; k < n * d; k++)
        FUZZ_ASSERT(fabs(t0[k] - ref[k]) <= 1e-12 * (1.0 + fabs(ref[k])));
    for (int64_t c = 0; c < 2 * d; c++)
        FUZZ_ASSERT(fabs(dots[c] - want[c]) <= 1e-12 * (1.0 + mag[c]));
}

/* ps_lanczos_step against a plain loop (r_next the same expression, z_next
 * ps_matvec of it, 0 on empty rows), with vectors left out, and its
 * errors. */
static void check_lanczos(fuzz_input *in, const ps_operator *K, int64_t n)
{
    static double v[5 * MAXN], ref[MAXN], kref[MAXN], mass[MAXN], work[2 * MAXD + 8];
    double coef[3], dots[2], want[2] = {0.0, 0.0}, mag[2] = {0.0, 0.0};
    for (int64_t k = 0; k < 5 * n; k++)
        v[k] = (double)(int8_t)take_u8(in) / 16.0;
    for (int t = 0; t < 3; t++)
        coef[t] = (double)(int8_t)take_u8(in) / 32.0;
    const uint8_t how = take_u8(in);
    const double *z = v, *r = how & 1 ? v + n : NULL, *rp = how & 2 ? v + 2 * n : NULL;
    double *rn = v + 3 * n, *zn = how & 4 ? NULL : v + 4 * n;
    const double *m = how & 8 ? mass : NULL;
    for (int64_t i = 0; i < n; i++)
        mass[i] = 0.25 + (double)take_u8(in) / 64.0;
    if (how & 16) { /* a left-out vector's coefficient is not read */
        if (r == NULL)
            coef[1] = NAN;
        if (rp == NULL)
            coef[2] = INFINITY;
    }
    for (int64_t i = 0; i < n; i++) {
        ref[i] = coef[0] * z[i];
        if (r != NULL)
            ref[i] += coef[1] * r[i];
        if (rp != NULL)
            ref[i] += coef[2] * rp[i];
    }
    FUZZ_ASSERT(ps_matvec(K, 1, ref, kref) == PS_OK);
    for (int64_t i = 0; i < n; i++) {
        const double mi = m != NULL ? m[i] : 1.0;
        if (K->rowptr[i] == K->rowptr[i + 1])
            kref[i] = 0.0;
        want[0] += mi * ref[i] * ref[i];
        mag[0] += mi * ref[i] * ref[i];
        if (zn != NULL) {
            want[1] += mi * ref[i] * kref[i];
            mag[1] += fabs(mi * ref[i] * kref[i]);
        }
    }
    const size_t ws = ps_moment_work_size(n, 1);
    /* errors first: nothing written */
    static double before[5 * MAXN];
    memcpy(before, v, sizeof(double) * (size_t)(5 * n));
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, rn, zn, dots, work, ws - 1) ==
                PS_ECAPACITY);
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, rn, zn, dots, NULL, ws) == PS_ENULL);
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, v + take_below(in, n), zn, dots, work,
                                ws) == PS_EINVAL); /* r_next over z */
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, rn, rn + take_below(in, n), dots, work,
                                ws) == PS_EINVAL);
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, rn, zn, rn + take_below(in, n), work,
                                ws) == PS_EINVAL);
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, rn, zn, dots, rn, ws) == PS_EINVAL);
    FUZZ_ASSERT(ps_lanczos_step(K, rn, coef, z, r, rp, rn, zn, dots, work, ws) == PS_EINVAL);
    FUZZ_ASSERT(memcmp(before, v, sizeof(double) * (size_t)(5 * n)) == 0);
    FUZZ_ASSERT(ps_lanczos_step(K, m, coef, z, r, rp, rn, zn, dots, work, ws) == PS_OK);
    for (int64_t i = 0; i < n; i++) {
        FUZZ_ASSERT(rn[i] == ref[i]);
        if (zn != NULL)
            FUZZ_ASSERT(zn[i] == kref[i]);
    }
    for (int c = 0; c < 2; c++)
        FUZZ_ASSERT(fabs(dots[c] - want[c]) <= 1e-12 * (1.0 + mag[c]));
    if (zn == NULL)
        FUZZ_ASSERT(dots[1] == 0.0);
}

/* The points of row i's normal: the vertex itself, then each entry to
 * another vertex with a non-zero weight, in row order; returns how many. */
static int64_t row_points(const ps_operator *K, int64_t i, int64_t *pts)
{
    int64_t m = 0;
    pts[m++] = i;
    for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++) {
        const double w = K->val != NULL ? K->val[k] : K->rowscale[i];
        if (K->col[k] != i && w != 0.0)
            pts[m++] = K->col[k];
    }
    return m;
}

/* ps_vertex_normals: points of any magnitude (fuzzed bytes times 2^e,
 * e in -600 .. 600), then checked against the definition: rows with fewer
 * than 2 neighbours (entries to another vertex with a non-zero weight) get
 * (0, 0, 1); the others a unit eigenvector u of the covariance C of their
 * points (scaled by the same power of two, as the kernel) with
 * |C u - (u'Cu) u| and u'Cu - C_jj (an upper bound of the least
 * eigenvalue) within rounding of |C|, its largest component positive.
 * Errors: a non-finite point, the output over the points or the weights
 * (PS_EINVAL), NULL: nothing written. */
static void check_normals(fuzz_input *in, const ps_operator *K, int64_t n)
{
    static double p[3 * MAXN + 3], u[3 * MAXN + 3], before[3 * MAXN + 3];
    const int e = (int)take_below(in, 1201) - 600;
    for (int64_t k = 0; k < 3 * n; k++)
        p[k] = ldexp((double)(int8_t)take_u8(in) + (double)take_u8(in) / 256.0, e);
    for (int64_t k = 0; k < 3 * n + 3; k++)
        u[k] = before[k] = 9.0;
    FUZZ_ASSERT(ps_vertex_normals(NULL, p, u) == PS_ENULL);
    FUZZ_ASSERT(ps_vertex_normals(K, NULL, u) == PS_ENULL);
    FUZZ_ASSERT(ps_vertex_normals(K, p, NULL) == PS_ENULL);
    FUZZ_ASSERT(ps_vertex_normals(K, p, p + take_below(in, 3 * n)) == PS_EINVAL);
    FUZZ_ASSERT(ps_vertex_normals(K, u + take_below(in, 3 * n), u) == PS_EINVAL);
    if (K->val != NULL && K->rowptr[n] > 0)
        FUZZ_ASSERT(ps_vertex_normals(K, p, (double *)K->val) == PS_EINVAL);
    const int64_t bad = take_below(in, 3 * n);
    const double keep = p[bad];
    p[bad] = take_u8(in) & 1 ? NAN : -INFINITY;
    FUZZ_ASSERT(ps_vertex_normals(K, p, u) == PS_ENONFINITE);
    p[bad] = keep;
    FUZZ_ASSERT(memcmp(u, before, sizeof(double) * (size_t)(3 * n + 3)) == 0);
    FUZZ_ASSERT(ps_vertex_normals(K, p, u) == PS_OK);
    FUZZ_ASSERT(memcmp(u + 3 * n, before, 3 * sizeof(double)) == 0);
    const double sc = ldexp(1.0, -e);
    static int64_t pts[MAXN + 1];
    for (int64_t i = 0; i < n; i++) {
        const double *ui = u + 3 * i;
        const int64_t cnt = row_points(K, i, pts) - 1; /* neighbours */
        if (cnt < 2) {
            FUZZ_ASSERT(ui[0] == 0.0 && ui[1] == 0.0 && ui[2] == 1.0);
            continue;
        }
        double c[3] = {0.0, 0.0, 0.0};
        for (int64_t r = 0; r <= cnt; r++)
            for (int t = 0; t < 3; t++)
                c[t] += sc * p[3 * pts[r] + t];
        for (int t = 0; t < 3; t++)
            c[t] /= (double)(cnt + 1);
        double C[3][3] = {{0}};
        for (int64_t r = 0; r <= cnt; r++) {
            double dlt[3];
            for (int t = 0; t < 3; t++)
                dlt[t] = sc * p[3 * pts[r] + t] - c[t];
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    C[a][b] += dlt[a] * dlt[b];
        }
        const double norm = fabs(C[0][0]) + fabs(C[1][1]) + fabs(C[2][2]);
        double cu[3], ucu = 0.0;
        for (int a = 0; a < 3; a++) {
            cu[a] = C[a][0] * ui[0] + C[a][1] * ui[1] + C[a][2] * ui[2];
            ucu += ui[a] * cu[a];
        }
        FUZZ_ASSERT(fabs(ui[0] * ui[0] + ui[1] * ui[1] + ui[2] * ui[2] - 1.0) < 1e-14);
        for (int a = 0; a < 3; a++) {
            FUZZ_ASSERT(fabs(cu[a] - ucu * ui[a]) <= 1e-12 * norm);
            FUZZ_ASSERT(ucu <= C[a][a] + 1e-12 * norm);
        }
        int big = 0;
        for (int a = 1; a < 3; a++)
            if (fabs(ui[a]) > fabs(ui[big]))
                big = a;
        FUZZ_ASSERT(ui[big] > 0.0);
    }
}

/* ps_weighted_gram against a plain loop in the same order (block sums of
 * PS_MOMENT_BLOCK columns: one block here), rows with a fuzzed stride and
 * weights or none, and its errors, with nothing written. */
static void check_gram(fuzz_input *in, int64_t n)
{
    enum { MAXK = 9 };
    static double rows[MAXK * (MAXN + 3)], w[MAXN], gram[MAXK * MAXK], ref[MAXK * MAXK];
    static double work[MAXK * (MAXK + 1) / 2 + 4];
    const int64_t k = 1 + take_below(in, MAXK), stride = n + take_below(in, 4);
    for (int64_t j = 0; j < k * stride; j++)
        rows[j] = (double)(int8_t)take_u8(in) / 8.0;
    for (int64_t i = 0; i < n; i++)
        w[i] = (double)take_u8(in) / 32.0;
    const double *wt = take_u8(in) & 1 ? w : NULL;
    for (int64_t p = 0; p < k; p++)
        for (int64_t q = p; q < k; q++) {
            double sum = 0.0;
            for (int64_t i = 0; i < n; i++)
                sum += ((wt != NULL ? wt[i] : 1.0) * rows[p * stride + i]) * rows[q * stride + i];
            ref[p * k + q] = ref[q * k + p] = sum;
        }
    const size_t ws = ps_weighted_gram_work_size(n, k);
    FUZZ_ASSERT(ws <= sizeof work && ps_weighted_gram_work_size(n, 0) == 0);
    for (int64_t c = 0; c < k * k; c++)
        gram[c] = -1.0;
    FUZZ_ASSERT(ps_weighted_gram(n, k, rows, stride, wt, gram, work, ws - 1) == PS_ECAPACITY);
    FUZZ_ASSERT(ps_weighted_gram(n, k, rows, n - 1, wt, gram, work, ws) == PS_EINVAL);
    FUZZ_ASSERT(ps_weighted_gram(n, 0, rows, stride, wt, gram, work, ws) == PS_EINVAL);
    FUZZ_ASSERT(ps_weighted_gram(n, k, NULL, stride, wt, gram, work, ws) == PS_ENULL);
    FUZZ_ASSERT(ps_weighted_gram(n, k, rows, stride, wt, gram, NULL, ws) == PS_ENULL);
    FUZZ_ASSERT(ps_weighted_gram(n, k, rows, stride, wt, rows + take_below(in, n), work, ws) ==
                PS_EINVAL); /* gram over the rows */
    FUZZ_ASSERT(ps_weighted_gram(n, k, rows, stride, wt, gram, gram + take_below(in, k * k), ws) ==
                PS_EINVAL);
    for (int64_t c = 0; c < k * k; c++)
        FUZZ_ASSERT(gram[c] == -1.0);
    FUZZ_ASSERT(ps_weighted_gram(n, k, rows, stride, wt, gram, work, ws) == PS_OK);
    FUZZ_ASSERT(memcmp(gram, ref, sizeof(double) * (size_t)(k * k)) == 0);
}

/* The functions without data: thread counts, error strings, the version. */
static void check_misc(fuzz_input *in)
{
    const int t = (int)take_below(in, 12) - 2; /* -2 .. 9 */
    const int before = ps_get_num_threads();
    FUZZ_ASSERT(before >= 1);
    FUZZ_ASSERT(ps_set_num_threads(t) == (t < 1 ? PS_EINVAL : PS_OK));
    const int now = ps_get_num_threads();
    FUZZ_ASSERT(now >= 1 && (t < 1 ? now == before : (now == t || now == 1)));
    FUZZ_ASSERT(ps_set_num_threads(before) == PS_OK);
    const int code = (int)(int32_t)take_u32(in);
    const char *msg = ps_strerror(code);
    FUZZ_ASSERT(msg != NULL && msg[0] != '\0');
    for (int k = PS_OK; k <= PS_ENOMEM; k++) /* each code has its own sentence */
        FUZZ_ASSERT(ps_strerror(k)[0] != '\0' && strcmp(ps_strerror(k), ps_strerror(-1)) != 0);
    FUZZ_ASSERT(ps_version() == PS_VERSION_MAJOR * 1000 + PS_VERSION_MINOR);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    const uint8_t mode = take_u8(&in);
    const int64_t n = 1 + take_below(&in, MAXN);
    const int64_t ne = take_below(&in, MAXE + 1);
    static int32_t e[2 * MAXE];
    for (int64_t k = 0; k < 2 * ne; k++)
        e[k] = (int32_t)take_below(&in, n);
    static double v[3 * MAXN];
    for (int64_t k = 0; k < 3 * n; k++)
        v[k] = (double)take_u8(&in) + 0.25 * (double)k;
    static int64_t rowptr[MAXN + 1];
    static int32_t col[2 * MAXE + 1];
    static double val[2 * MAXE + 1], rowscale[MAXN], diag[MAXN];
    static unsigned char work_b[8 * MAXN * 12 + MAXN * 8];
    static unsigned char fixed[MAXN];
    const uint8_t extra = take_u8(&in);
    for (int64_t i = 0; i < n; i++)
        fixed[i] = (extra & 1) && (take_u8(&in) & 7) == 0;
    const int weights = (mode & 1) ? PS_WEIGHTS_INVERSE_LENGTH : PS_WEIGHTS_UNIFORM;
    ps_build_options opt = {weights, (mode >> 1) & 1, v, fixed, 0};
    ps_build_output out = {rowptr, col, val, 2 * ne, rowscale, diag, NULL, NULL, 0, 0, 0};
    FUZZ_ASSERT(ps_laplacian_work_size(n) <= sizeof work_b);
    int err = ps_laplacian_from_edges(n, ne, e, &opt, work_b, sizeof work_b, &out);
    if (err != PS_OK) /* coincident vertices with inverse lengths */
        return 0;
    ps_operator K = {n, rowptr, col, (out.uniform && (mode & 4)) ? NULL : val, rowscale, diag};
    static int32_t marks[MAXN];
    FUZZ_ASSERT(ps_operator_check(&K, marks, sizeof marks) == PS_OK);

    const int64_t d = 1 + take_below(&in, MAXD);
    int64_t count = (int64_t)(int8_t)take_u8(&in) % (MAXDEG + 1); /* may be negative */
    static double c[MAXDEG + 1];
    int nonfinite = 0; /* bit 0: a factor read by a product; bit 1: by Chebyshev */
    for (int64_t j = 0; j < MAXDEG + 1; j++) {
        c[j] = (mode & 8) ? take_raw_double(&in) : take_double(&in);
        if (!isfinite(c[j]) && j <= count) /* Chebyshev reads c[0..count] */
            nonfinite |= j < count ? 3 : 2; /* products read s[0..count-1] */
    }
    /* f(0) = 1 now and then: the coefficients read scaled to sum to 1 */
    if ((extra & 6) == 2 && count >= 0 && !nonfinite) {
        double sum = 0.0;
        for (int64_t j = 0; j <= count; j++)
            sum += c[j];
        if (isfinite(sum) && fabs(sum) > 1e-3)
            for (int64_t j = 0; j <= count; j++)
                c[j] /= sum;
        for (int64_t j = 0; j <= count; j++)
            if (!isfinite(c[j]))
                nonfinite |= j < count ? 3 : 2;
    }
    /* or the factors rounded to float (MeshLab's lambda and mu) */
    if ((extra & 6) == 4 && count > 0) {
        static double r[MAXDEG + 1];
        int bad = 0;
        for (int64_t j = 0; j < count; j++)
            bad |= !(fabs(c[j]) < 0x1.ffffffp127);
        err = ps_round_to_float(count, c, r);
        FUZZ_ASSERT(err == (bad ? PS_ENONFINITE : PS_OK));
        if (err == PS_OK) {
            for (int64_t j = 0; j < count; j++) {
                FUZZ_ASSERT((double)(float)r[j] == r[j]); /* a float */
                FUZZ_ASSERT(signbit(r[j]) == signbit(c[j]));
                /* within half a float ulp (2^-24 relative; 2^-150 below)
                 * and the nearest one: no float lies strictly closer */
                const double dist = fabs(r[j] - c[j]);
                FUZZ_ASSERT(dist <= fmax(fabs(c[j]) * 0x1p-24, 0x1p-150));
                const float up = nextafterf((float)r[j], INFINITY);
                const float dn = nextafterf((float)r[j], -INFINITY);
                FUZZ_ASSERT(!(fabs((double)up - c[j]) < dist) && !(fabs((double)dn - c[j]) < dist));
            }
            memcpy(c, r, sizeof(double) * (size_t)count);
        }
    }
    const double alpha = (mode & 16) ? take_raw_double(&in) : take_double(&in);
    static double x[MAXN * MAXD], x0[MAXN * MAXD], y[MAXN * MAXD], y2[MAXN * MAXD];
    static double work[2 * MAXN * MAXD];
    for (int64_t k = 0; k < n * d; k++)
        x[k] = take_double(&in);
    memcpy(x0, x, sizeof(double) * (size_t)(n * d));
    static float xf[MAXN * MAXD], xf0[MAXN * MAXD], yf[MAXN * MAXD], yf2[MAXN * MAXD];
    static float workf[2 * MAXN * MAXD];
    for (int64_t k = 0; k < n * d; k++)
        xf[k] = (float)(x[k] > 1e30 ? 1e30 : x[k] < -1e30 ? -1e30 : x[k]);
    memcpy(xf0, xf, sizeof(float) * (size_t)(n * d));

    cancel_ctx cc = {0, 1 + take_below(&in, 8)};
    const int use_progress = (mode >> 5) & 1;
    const int64_t chunk = take_below(&in, 4);
    const int kind = (mode >> 6) & 3;
    int err2;
    switch (kind) {
    case 0: /* product, double */
        err = ps_filter_product(&K, d, count, c, x, y, work, use_progress ? cancel_cb : NULL,
                                &cc, chunk);
        memcpy(y2, x, sizeof(double) * (size_t)(n * d));
        cc.calls = 0;
        err2 = ps_filter_product(&K, d, count, c, y2, y2, work,
                                 use_progress ? cancel_cb : NULL, &cc, chunk);
        break;
    case 1: /* Chebyshev, double */
        err = ps_filter_chebyshev(&K, d, count, c, alpha, x, y, work,
                                  use_progress ? cancel_cb : NULL, &cc, chunk);
        memcpy(y2, x, sizeof(double) * (size_t)(n * d));
        cc.calls = 0;
        err2 = ps_filter_chebyshev(&K, d, count, c, alpha, y2, y2, work,
                                   use_progress ? cancel_cb : NULL, &cc, chunk);
        break;
    case 2: /* product, float */
        err = ps_filter_product_f32(&K, d, count, c, xf, yf, workf,
                                    use_progress ? cancel_cb : NULL, &cc, chunk);
        memcpy(yf2, xf, sizeof(float) * (size_t)(n * d));
        cc.calls = 0;
        err2 = ps_filter_product_f32(&K, d, count, c, yf2, yf2, workf,
                                     use_progress ? cancel_cb : NULL, &cc, chunk);
        break;
    default: /* Chebyshev, float, and a mat-vec */
        err = ps_filter_chebyshev_f32(&K, d, count, c, alpha, xf, yf, workf,
                                      use_progress ? cancel_cb : NULL, &cc, chunk);
        memcpy(yf2, xf, sizeof(float) * (size_t)(n * d));
        cc.calls = 0;
        err2 = ps_filter_chebyshev_f32(&K, d, count, c, alpha, yf2, yf2, workf,
                                       use_progress ? cancel_cb : NULL, &cc, chunk);
        FUZZ_ASSERT(ps_matvec(&K, d, x, y) == PS_OK);
        break;
    }
    nonfinite = (kind & 1) ? (nonfinite & 2) || !isfinite(alpha) : nonfinite & 1;
    if (err != err2 || (count >= 0 && nonfinite && err != PS_ENONFINITE))
        fprintf(stderr, "kind %d count %lld d %lld err %d err2 %d alpha %g nonfinite %d\n",
                kind, (long long)count, (long long)d, err, err2, alpha, nonfinite);
    FUZZ_ASSERT(err == err2);
    FUZZ_ASSERT(err == PS_OK || err == PS_EINVAL || err == PS_ENONFINITE ||
                err == PS_ECANCELLED);
    if (count < 0)
        FUZZ_ASSERT(err == PS_EINVAL);
    else if (nonfinite)
        FUZZ_ASSERT(err == PS_ENONFINITE);
    else if (!use_progress || chunk == 0)
        FUZZ_ASSERT(err == PS_OK);
    /* the input signal is read only */
    FUZZ_ASSERT(memcmp(x, x0, sizeof(double) * (size_t)(n * d)) == 0);
    FUZZ_ASSERT(memcmp(xf, xf0, sizeof(float) * (size_t)(n * d)) == 0);
    if (err == PS_OK) {
        if (kind < 2)
            FUZZ_ASSERT(memcmp(y, y2, sizeof(double) * (size_t)(n * d)) == 0);
        else
            FUZZ_ASSERT(memcmp(yf, yf2, sizeof(float) * (size_t)(n * d)) == 0);
        /* empty rows keep x when f(0) = 1 */
        int keep = kind % 2 == 0;
        if (kind % 2 == 1) {
            double f0 = 0.0;
            for (int64_t j = 0; j <= count; j++)
                f0 += c[j];
            keep = fabs(f0 - 1.0) < 1e-12;
        }
        for (int64_t i = 0; i < n && keep; i++) /* y2 / yf2: ps_matvec wrote y */
            if (rowptr[i] == rowptr[i + 1]) {
                if (kind < 2)
                    FUZZ_ASSERT(memcmp(y2 + i * d, x + i * d, sizeof(double) * (size_t)d) == 0);
                else
                    FUZZ_ASSERT(memcmp(yf2 + i * d, xf + i * d, sizeof(float) * (size_t)d) == 0);
            }
    }
    check_aliasing(&in, &K, n, d, count, c, alpha);
    check_moments(&in, &K, n, d, alpha);
    check_lanczos(&in, &K, n);
    check_normals(&in, &K, n);
    check_gram(&in, n);
    check_misc(&in);
    return 0;
}
