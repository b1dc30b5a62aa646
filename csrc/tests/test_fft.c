/* test_fft.c -- the FFT against a naive O(n^2) DFT summed in long double,
 * round trips, real transforms against complex ones, strided batches and
 * argument errors. */
#include "pysmooth.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>

static const long double PI_L = 3.141592653589793238462643383279502884L;

static unsigned long long rng_state = 88172645463325252ULL;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static void naive_dft(int64_t n, const double *x, double *y, int sign)
{
    long double *cs = malloc(2 * (size_t)n * sizeof(long double));
    for (int64_t j = 0; j < n; j++) {
        long double a = 2 * PI_L * (long double)j / (long double)n;
        cs[2 * j] = cosl(a);
        cs[2 * j + 1] = sign * sinl(a);
    }
    for (int64_t k = 0; k < n; k++) {
        long double sr = 0, si = 0;
        int64_t e = 0;
        for (int64_t j = 0; j < n; j++) {
            long double c = cs[2 * e], s = cs[2 * e + 1];
            sr += x[2 * j] * c - x[2 * j + 1] * s;
            si += x[2 * j] * s + x[2 * j + 1] * c;
            e += k;
            if (e >= n)
                e -= n;
        }
        y[2 * k] = (double)sr;
        y[2 * k + 1] = (double)si;
    }
    free(cs);
}

static double rel_err(int64_t len, const double *a, const double *b)
{
    double num = 0, den = 0;
    for (int64_t i = 0; i < len; i++) {
        num += (a[i] - b[i]) * (a[i] - b[i]);
        den += b[i] * b[i];
    }
    return den > 0 ? sqrt(num / den) : sqrt(num);
}

static void test_length(check_state *st, int64_t n)
{
    ps_fft_plan *p = NULL;
    CHECK(st, ps_fft_plan_create(n, PS_FFT_COMPLEX, &p) == PS_OK);
    if (!p)
        return;
    CHECK(st, ps_fft_plan_length(p) == n);
    size_t ws = ps_fft_work_size(p);
    double *w = malloc(ws);
    double *x = malloc(2 * n * sizeof(double)), *y = malloc(2 * n * sizeof(double)),
           *ref = malloc(2 * n * sizeof(double));
    for (int64_t i = 0; i < 2 * n; i++)
        x[i] = y[i] = urand();
    for (int sign = -1; sign <= 1; sign += 2) {
        memcpy(y, x, 2 * n * sizeof(double));
        naive_dft(n, x, ref, sign);
        CHECK(st, ps_fft_c2c(p, 1, 1, 0, 1, 0, y, sign, 1.0, w, ws) == PS_OK);
        double e = rel_err(2 * n, y, ref);
        if (!(e < 1e-13))
            fprintf(stderr, "n=%lld sign=%d err=%g\n", (long long)n, sign, e);
        CHECK(st, e < 1e-13);
    }
    /* round trip */
    memcpy(y, x, 2 * n * sizeof(double));
    ps_fft_c2c(p, 1, 1, 0, 1, 0, y, -1, 1.0, w, ws);
    ps_fft_c2c(p, 1, 1, 0, 1, 0, y, +1, 1.0 / (double)n, w, ws);
    CHECK(st, rel_err(2 * n, y, x) < 1e-14);
    /* out of place: same result, input untouched */
    {
        double *z = malloc(2 * n * sizeof(double)), *x0 = malloc(2 * n * sizeof(double));
        memcpy(x0, x, 2 * n * sizeof(double));
        naive_dft(n, x, ref, -1);
        CHECK(st, ps_fft_c2c_out(p, 1, 1, 0, 1, 0, x, z, -1, 1.0, w, ws) == PS_OK);
        CHECK(st, rel_err(2 * n, z, ref) < 1e-13);
        CHECK(st, memcmp(x, x0, 2 * n * sizeof(double)) == 0);
        CHECK(st, ps_fft_c2c_out(p, 1, 1, 0, 1, 0, x, z, 1, 1.0, w, ws - 1) == PS_ECAPACITY);
        free(z); free(x0);
    }
    /* work too small */
    CHECK(st, ps_fft_c2c(p, 1, 1, 0, 1, 0, y, -1, 1.0, w, ws - 1) == PS_ECAPACITY);
    CHECK(st, ps_fft_c2c(p, 1, 1, 0, 1, 0, y, 0, 1.0, w, ws) == PS_EINVAL);
    ps_fft_plan_destroy(p);

    /* real transforms against the complex DFT of the real signal */
    CHECK(st, ps_fft_plan_create(n, PS_FFT_REAL, &p) == PS_OK);
    ws = ps_fft_work_size(p);
    w = realloc(w, ws);
    double *r = malloc(n * sizeof(double)), *r2 = malloc(n * sizeof(double));
    for (int64_t i = 0; i < n; i++) {
        r[i] = urand();
        x[2 * i] = r[i];
        x[2 * i + 1] = 0;
    }
    naive_dft(n, x, ref, -1);
    int64_t h = n / 2 + 1;
    CHECK(st, ps_fft_r2c(p, 1, 1, 0, 1, 0, r, 0, 1, 0, y, 1.0, w, ws) == PS_OK);
    double e = rel_err(2 * h, y, ref);
    if (!(e < 1e-13))
        fprintf(stderr, "real n=%lld err=%g\n", (long long)n, e);
    CHECK(st, e < 1e-13);
    CHECK(st, ps_fft_c2r(p, 1, 1, 0, 1, 0, y, 0, 1, 0, r2, 1.0 / (double)n, w, ws) == PS_OK);
    CHECK(st, rel_err(n, r2, r) < 1e-14);
    CHECK(st, ps_fft_c2c(p, 1, 1, 0, 1, 0, y, -1, 1.0, w, ws) == PS_EINVAL);
    ps_fft_plan_destroy(p);
    free(r); free(r2); free(w); free(x); free(y); free(ref);
}

/* batch along the middle axis of a (3, n, 5) complex array */
static void test_strided(check_state *st, int64_t n)
{
    int64_t outer = 3, inner = 5, tot = outer * n * inner;
    double *a = malloc(2 * tot * sizeof(double)), *b = malloc(2 * tot * sizeof(double));
    double *line = malloc(2 * n * sizeof(double)), *ref = malloc(2 * n * sizeof(double));
    for (int64_t i = 0; i < 2 * tot; i++)
        a[i] = b[i] = urand();
    ps_fft_plan *p;
    ps_fft_plan_create(n, PS_FFT_COMPLEX, &p);
    size_t ws = ps_fft_work_size(p);
    double *w = malloc(ws);
    CHECK(st, ps_fft_c2c(p, outer, inner, n * inner, inner, 1, b, -1, 2.0, w, ws) == PS_OK);
    /* out of place along the same axis gives the same bits */
    double *c = malloc(2 * tot * sizeof(double));
    CHECK(st, ps_fft_c2c_out(p, outer, inner, n * inner, inner, 1, a, c, -1, 2.0, w, ws) == PS_OK);
    CHECK(st, memcmp(b, c, 2 * tot * sizeof(double)) == 0);
    free(c);
    double worst = 0;
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++) {
            for (int64_t j = 0; j < n; j++) {
                int64_t at = (o * n + j) * inner + i;
                line[2 * j] = a[2 * at];
                line[2 * j + 1] = a[2 * at + 1];
            }
            naive_dft(n, line, ref, -1);
            for (int64_t j = 0; j < n; j++) {
                int64_t at = (o * n + j) * inner + i;
                line[2 * j] = b[2 * at] / 2.0;
                line[2 * j + 1] = b[2 * at + 1] / 2.0;
            }
            double e = rel_err(2 * n, line, ref);
            if (e > worst)
                worst = e;
        }
    CHECK(st, worst < 1e-13);
    ps_fft_plan_destroy(p);
    free(a); free(b); free(line); free(ref); free(w);
}

/* real transforms along the middle axis of a (outer, n, inner) array:
 * the blocked paths (strided axis), including a partial last block, and
 * the per-line paths (inner = 1), against the naive DFT; then back. */
static void test_real_strided(check_state *st, int64_t n, int64_t outer, int64_t inner)
{
    int64_t h = n / 2 + 1, tot = outer * n * inner;
    double *a = malloc(tot * sizeof(double)), *back = malloc(tot * sizeof(double));
    double *f = malloc(2 * outer * h * inner * sizeof(double));
    double *line = malloc(2 * n * sizeof(double)), *ref = malloc(2 * n * sizeof(double));
    for (int64_t i = 0; i < tot; i++)
        a[i] = urand();
    ps_fft_plan *p;
    CHECK(st, ps_fft_plan_create(n, PS_FFT_REAL, &p) == PS_OK);
    size_t ws = ps_fft_work_size(p);
    double *w = malloc(ws);
    CHECK(st, ps_fft_r2c(p, outer, inner, n * inner, inner, 1, a, h * inner, inner, 1,
                         f, 0.5, w, ws) == PS_OK);
    double worst = 0;
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++) {
            for (int64_t j = 0; j < n; j++) {
                line[2 * j] = a[(o * n + j) * inner + i];
                line[2 * j + 1] = 0;
            }
            naive_dft(n, line, ref, -1);
            for (int64_t k = 0; k < h; k++) {
                int64_t at = (o * h + k) * inner + i;
                line[2 * k] = 2.0 * f[2 * at];
                line[2 * k + 1] = 2.0 * f[2 * at + 1];
            }
            double e = rel_err(2 * h, line, ref);
            if (e > worst)
                worst = e;
        }
    if (!(worst < 1e-13))
        fprintf(stderr, "real strided n=%lld inner=%lld err=%g\n", (long long)n,
                (long long)inner, worst);
    CHECK(st, worst < 1e-13);
    CHECK(st, ps_fft_c2r(p, outer, inner, h * inner, inner, 1, f, n * inner, inner, 1,
                         back, 2.0 / (double)n, w, ws) == PS_OK);
    CHECK(st, rel_err(tot, back, a) < 1e-14);
    ps_fft_plan_destroy(p);
    free(a); free(back); free(f); free(line); free(ref); free(w);
}

/* complex batch along the middle axis with outer > 1 and inner not a
 * multiple of the block, so blocks straddle two outer indices */
static void test_blocked_c2c(check_state *st, int64_t n, int64_t outer, int64_t inner)
{
    int64_t tot = outer * n * inner;
    double *a = malloc(2 * tot * sizeof(double)), *b = malloc(2 * tot * sizeof(double));
    double *line = malloc(2 * n * sizeof(double)), *ref = malloc(2 * n * sizeof(double));
    for (int64_t i = 0; i < 2 * tot; i++)
        a[i] = b[i] = urand();
    ps_fft_plan *p;
    ps_fft_plan_create(n, PS_FFT_COMPLEX, &p);
    size_t ws = ps_fft_work_size(p);
    double *w = malloc(ws);
    double worst = 0;
    for (int sign = -1; sign <= 1; sign += 2) {
        memcpy(b, a, 2 * tot * sizeof(double));
        CHECK(st, ps_fft_c2c(p, outer, inner, n * inner, inner, 1, b, sign, 1.0, w, ws) == PS_OK);
        for (int64_t o = 0; o < outer; o++)
            for (int64_t i = 0; i < inner; i++) {
                for (int64_t j = 0; j < n; j++) {
                    int64_t at = (o * n + j) * inner + i;
                    line[2 * j] = a[2 * at];
                    line[2 * j + 1] = a[2 * at + 1];
                }
                naive_dft(n, line, ref, sign);
                for (int64_t j = 0; j < n; j++) {
                    int64_t at = (o * n + j) * inner + i;
                    line[2 * j] = b[2 * at];
                    line[2 * j + 1] = b[2 * at + 1];
                }
                double e = rel_err(2 * n, line, ref);
                if (e > worst)
                    worst = e;
            }
    }
    if (!(worst < 1e-13))
        fprintf(stderr, "blocked c2c n=%lld inner=%lld err=%g\n", (long long)n,
                (long long)inner, worst);
    CHECK(st, worst < 1e-13);
    ps_fft_plan_destroy(p);
    free(a); free(b); free(line); free(ref); free(w);
}

int main(void)
{
    check_state st = {0, 0};
    static const int64_t lengths[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 15, 16, 25,
                                      49, 53, 59, 97, 100, 121, 128, 210, 257,
                                      1000, 1024, 2 * 127, 3 * 101, 4099};
    for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; i++)
        test_length(&st, lengths[i]);
    /* long lengths: 4^6 2, 4^6 3, 4^5 2 5 */
    static const int64_t long_lengths[] = {8192, 12288, 10240};
    for (size_t i = 0; i < sizeof long_lengths / sizeof long_lengths[0]; i++)
        test_length(&st, long_lengths[i]);
    test_strided(&st, 12);
    test_strided(&st, 61);
    /* blocked strided paths: direct lengths (incl. generic radices), a
     * Bluestein length (per-line fallback), partial blocks */
    test_blocked_c2c(&st, 16, 3, 21);
    test_blocked_c2c(&st, 60, 2, 7);
    test_blocked_c2c(&st, 77, 1, 5);
    test_blocked_c2c(&st, 8192, 1, 3);
    test_blocked_c2c(&st, 59, 2, 3);
    /* longer than a block: one line at a time, gathered into the scratch */
    test_blocked_c2c(&st, 8200, 1, 2);
    test_real_strided(&st, 16, 3, 21);
    test_real_strided(&st, 120, 2, 7);
    test_real_strided(&st, 8192, 1, 3);
    test_real_strided(&st, 15, 2, 5);
    test_real_strided(&st, 118, 2, 3);
    test_real_strided(&st, 64, 5, 1);
    ps_fft_plan *p = (ps_fft_plan *)&st;
    CHECK(&st, ps_fft_plan_create(0, PS_FFT_COMPLEX, &p) == PS_EINVAL && p == NULL);
    CHECK(&st, ps_fft_plan_create(8, 7, &p) == PS_EINVAL);
    CHECK(&st, ps_fft_plan_create(8, PS_FFT_COMPLEX, NULL) == PS_ENULL);
    CHECK(&st, ps_fft_work_size(NULL) == 0);
    ps_fft_plan_destroy(NULL);
    return check_summary(&st, "C tests (fft)");
}
