/* fuzz_filter.c -- libFuzzer target: ps_matvec, ps_filter_product and
 * ps_filter_chebyshev (double and float) with arbitrary coefficients (any
 * bit pattern: NaN, inf, huge; now and then scaled to sum to 1, or rounded
 * to float by ps_round_to_float), scales, degrees, signal widths, progress
 * cancellation, on an operator built from fuzzed edges with fixed vertices.
 * Checks: documented error codes only; x is never written; in-place and
 * out-of-place runs give the same bits; a non-finite coefficient is always
 * reported; rows without neighbours keep the bits of x whenever f(0) = 1
 * (the product form, a series summing to 1); rounded factors are floats. */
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
    return 0;
}
