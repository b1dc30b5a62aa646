/* test_spline.c -- B-spline samples, condition numbers, poles, the
 * recursive and Fourier prefilters (interpolation conditions checked by
 * convolving the coefficients with the exact samples), evaluation, errors. */
#include "pysmooth.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>

static unsigned long long rng_state = 0x9E3779B97F4A7C15ULL;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static int64_t wrap(int64_t i, int64_t n, int boundary)
{
    if (boundary == PS_SPLINE_PERIODIC)
        return ((i % n) + n) % n;
    int64_t p = 2 * n - 2;
    i = ((i % p) + p) % p;
    return i >= n ? p - i : i;
}

/* max |sum_k beta(k) c_{i-k} - f_i| / max |f| along the middle axis */
static double interp_residual(int degree, int boundary, int64_t outer, int64_t n,
                              int64_t inner, const double *c, const double *f)
{
    int64_t num[16], den;
    ps_bspline_samples(degree, num, &den);
    double worst = 0, fmax = 0;
    int m = degree / 2;
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++)
            for (int64_t j = 0; j < n; j++) {
                double s = 0;
                for (int k = -m; k <= m; k++) {
                    int64_t jj = wrap(j - k, n, boundary);
                    s += (double)num[k < 0 ? -k : k] / (double)den *
                         c[(o * n + jj) * inner + i];
                }
                double fv = f[(o * n + j) * inner + i];
                if (fabs(s - fv) > worst) worst = fabs(s - fv);
                if (fabs(fv) > fmax) fmax = fabs(fv);
            }
    return worst / fmax;
}

static void test_samples(check_state *st)
{
    int64_t num[16], den;
    CHECK(st, ps_bspline_samples(3, num, &den) == PS_OK);
    CHECK(st, den == 48 && num[0] == 32 && num[1] == 8);
    CHECK(st, ps_bspline_samples(4, num, &den) == PS_OK);
    CHECK(st, den == 384 && num[0] == 230 && num[1] == 76 && num[2] == 1);
    for (int d = 1; d <= PS_BSPLINE_MAX_DEGREE; d++) {
        CHECK(st, ps_bspline_samples(d, num, &den) == PS_OK);
        int64_t sum = num[0];
        for (int k = 1; k <= d / 2; k++) {
            sum += 2 * num[k];
            CHECK(st, num[k] > 0 && num[k] < num[k - 1]);
        }
        CHECK(st, sum == den);   /* partition of unity, exactly */
    }
    CHECK(st, ps_bspline_samples(0, num, &den) == PS_EINVAL);
    CHECK(st, ps_bspline_samples(16, num, &den) == PS_EINVAL);
    CHECK(st, ps_bspline_samples(3, NULL, &den) == PS_ENULL);
}

static void test_condition(check_state *st)
{
    double k;
    static const double exact[] = {0, 1, 2, 3, 4.8, 7.5};
    for (int d = 1; d <= 5; d++) {
        CHECK(st, ps_bspline_condition_number(d, &k) == PS_OK);
        CHECK_CLOSE(st, k, exact[d], 1e-14 * exact[d]);
    }
    /* symbol: Phi(0) = 1, Phi(1/2) = 1 / kappa */
    for (int d = 1; d <= PS_BSPLINE_MAX_DEGREE; d++) {
        double f[2] = {0.0, 0.5}, v[2];
        CHECK(st, ps_bspline_symbol(d, 2, f, v) == PS_OK);
        ps_bspline_condition_number(d, &k);
        CHECK_CLOSE(st, v[0], 1.0, 1e-15);
        CHECK_CLOSE(st, v[1] * k, 1.0, 1e-13);
    }
}

static void test_poles(check_state *st)
{
    double z[8];
    int np;
    CHECK(st, ps_bspline_poles(3, z, &np) == PS_OK && np == 1);
    CHECK_CLOSE(st, z[0], sqrt(3.0) - 2.0, 1e-15);
    CHECK(st, ps_bspline_poles(2, z, &np) == PS_OK && np == 1);
    CHECK_CLOSE(st, z[0], sqrt(8.0) - 3.0, 1e-15);
    CHECK(st, ps_bspline_poles(1, z, &np) == PS_OK && np == 0);
    for (int d = 2; d <= PS_BSPLINE_MAX_DEGREE; d++) {
        int64_t num[16], den;
        ps_bspline_samples(d, num, &den);
        CHECK(st, ps_bspline_poles(d, z, &np) == PS_OK && np == d / 2);
        for (int p = 0; p < np; p++) {
            CHECK(st, z[p] > -1.0 && z[p] < 0.0);
            if (p > 0)
                CHECK(st, fabs(z[p]) < fabs(z[p - 1]));
            /* Phi(z) = 0: sum_k beta(k) (z^k + z^-k) */
            double v = (double)num[0];
            for (int k = 1; k <= d / 2; k++)
                v += (double)num[k] * (pow(z[p], k) + pow(z[p], -k));
            CHECK(st, fabs(v) * pow(fabs(z[p]), d / 2) < 1e-13 * (double)den);
        }
    }
}

static void test_prefilter(check_state *st)
{
    static const int64_t lens[] = {10, 17, 64, 100, 257};
    double *f = malloc(3 * 257 * 3 * sizeof(double)), *c = malloc(3 * 257 * 3 * sizeof(double)),
           *c2 = malloc(3 * 257 * 3 * sizeof(double));
    for (int d = 1; d <= 9; d++)
        for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++)
            for (int b = 0; b < 2; b++)
                for (int inner = 1; inner <= 3; inner += 2) {
                    int64_t n = lens[li], outer = 2, tot = outer * n * inner;
                    if (n < d + 1)
                        continue;
                    for (int64_t i = 0; i < tot; i++)
                        f[i] = c[i] = urand();
                    CHECK(st, ps_bspline_prefilter(d, b, outer, n, inner, c) == PS_OK);
                    double r = interp_residual(d, b, outer, n, inner, c, f);
                    if (!(r < 1e-13))
                        fprintf(stderr, "d=%d n=%lld b=%d inner=%d res=%g\n", d,
                                (long long)n, b, inner, r);
                    CHECK(st, r < 1e-13);
                    if (b == PS_SPLINE_PERIODIC) {
                        ps_fft_plan *p;
                        ps_fft_plan_create(n, PS_FFT_REAL, &p);
                        size_t ws = ps_bspline_prefilter_fft_work_size(p);
                        double *w = malloc(ws);
                        memcpy(c2, f, tot * sizeof(double));
                        CHECK(st, ps_bspline_prefilter_fft(p, d, outer, inner, c2, w, ws) == PS_OK);
                        double worst = 0;
                        for (int64_t i = 0; i < tot; i++)
                            worst = fmax(worst, fabs(c2[i] - c[i]));
                        CHECK(st, worst < 1e-12);
                        CHECK(st, ps_bspline_prefilter_fft(p, d, outer, inner, c2, w, ws - 1) == PS_ECAPACITY);
                        free(w);
                        ps_fft_plan_destroy(p);
                    }
                    /* evaluation at the knots gives the data back */
                    double *u = malloc(n * sizeof(double));
                    for (int64_t k = 0; k < n; k++)
                        u[k] = (double)k;
                    CHECK(st, ps_bspline_eval_axis(d, b, outer, n, inner, c, n, u, c2) == PS_OK);
                    double worst = 0;
                    for (int64_t i = 0; i < tot; i++)
                        worst = fmax(worst, fabs(c2[i] - f[i]));
                    CHECK(st, worst < 1e-12);
                    free(u);
                }
    /* errors */
    CHECK(st, ps_bspline_prefilter(3, 2, 1, 10, 1, f) == PS_EINVAL);
    CHECK(st, ps_bspline_prefilter(0, 0, 1, 10, 1, f) == PS_EINVAL);
    CHECK(st, ps_bspline_prefilter(5, 0, 1, 5, 1, f) == PS_EINVAL);
    CHECK(st, ps_bspline_prefilter(3, 0, 1, 10, 1, NULL) == PS_ENULL);
    f[3] = NAN;
    CHECK(st, ps_bspline_prefilter(3, 0, 1, 10, 1, f) == PS_ENONFINITE);
    free(f); free(c); free(c2);
}

/* 2-D scattered evaluation against two separable axis passes */
static void test_evaluate(check_state *st)
{
    enum { N0 = 9, N1 = 11, M = 7 };
    double c[N0 * N1 * 2], u[M * 2], out[M * 2];
    for (int i = 0; i < N0 * N1 * 2; i++)
        c[i] = urand();
    for (int i = 0; i < 2 * M; i++)
        u[i] = 15.0 * urand();
    int64_t shape[2] = {N0, N1};
    for (int b = 0; b < 2; b++)
        for (int d = 1; d <= 5; d++) {
            int bb[2] = {b, b};
            CHECK(st, ps_bspline_evaluate(d, bb, 2, shape, 2, c, M, u, out) == PS_OK);
            for (int p = 0; p < M; p++) {
                double t1[N1 * 2], t2[2];
                /* along axis 0 at u0, then axis 1 at u1 */
                CHECK(st, ps_bspline_eval_axis(d, b, 1, N0, N1 * 2, c, 1, &u[2 * p], t1) == PS_OK);
                CHECK(st, ps_bspline_eval_axis(d, b, 1, N1, 2, t1, 1, &u[2 * p + 1], t2) == PS_OK);
                CHECK_CLOSE(st, out[2 * p], t2[0], 1e-13);
                CHECK_CLOSE(st, out[2 * p + 1], t2[1], 1e-13);
            }
        }
    /* partition of unity: constant coefficients give the constant */
    int b0[2] = {PS_SPLINE_PERIODIC, PS_SPLINE_MIRROR};
    for (int i = 0; i < N0 * N1 * 2; i++)
        c[i] = 2.5;
    CHECK(st, ps_bspline_evaluate(7, b0, 2, shape, 2, c, M, u, out) == PS_OK);
    for (int p = 0; p < 2 * M; p++)
        CHECK_CLOSE(st, out[p], 2.5, 1e-13);
    u[0] = NAN;
    CHECK(st, ps_bspline_evaluate(3, b0, 2, shape, 2, c, M, u, out) == PS_ENONFINITE);
    CHECK(st, ps_bspline_evaluate(3, b0, 5, shape, 2, c, M, u, out) == PS_EINVAL);
}

int main(void)
{
    check_state st = {0, 0};
    test_samples(&st);
    test_condition(&st);
    test_poles(&st);
    test_prefilter(&st);
    test_evaluate(&st);
    return check_summary(&st, "C tests (spline)");
}
