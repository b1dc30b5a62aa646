/* fuzz_bspline.c -- libFuzzer target: the B-spline functions with arbitrary
 * degrees, boundary rules, sizes, data and evaluation parameters (NaN, inf,
 * huge, far outside the knots).  Checks: documented error codes; the
 * prefilter followed by evaluation at the knots gives the data back; the
 * recursive and the Fourier prefilters agree for periodic data; the symbol
 * in place equals the symbol out of place.  Documented conditions broken
 * on purpose (outputs overlapping their inputs, the Fourier prefilter's
 * scratch inside its data, shapes whose byte counts exceed memory) are
 * refused with PS_EINVAL and nothing written. */
#include "pysmooth.h"
#include "fuzz_input.h"

#define MAXN 64
#define MAXB 3
#define MAXM 32

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    const uint8_t mode = take_u8(&in);
    int degree = (int)take_below(&in, 18) - 1; /* -1 .. 16: a few invalid */
    int boundary = (mode & 3) == 3 ? 7 : (mode & 1);
    const int valid_degree = degree >= 1 && degree <= PS_BSPLINE_MAX_DEGREE;

    int64_t num[PS_BSPLINE_MAX_DEGREE / 2 + 1], den;
    double kappa, poles[PS_BSPLINE_MAX_DEGREE / 2 + 1];
    int npoles;
    int err = ps_bspline_samples(degree, num, &den);
    FUZZ_ASSERT(valid_degree ? err == PS_OK : err == PS_EINVAL);
    err = ps_bspline_condition_number(degree, &kappa);
    FUZZ_ASSERT(valid_degree ? err == PS_OK && kappa >= 1.0 && isfinite(kappa)
                             : err == PS_EINVAL);
    err = ps_bspline_poles(degree, poles, &npoles);
    FUZZ_ASSERT(valid_degree ? err == PS_OK && npoles == degree / 2 : err == PS_EINVAL);
    if (!valid_degree)
        return 0;
    for (int k = 0; k < npoles; k++)
        FUZZ_ASSERT(poles[k] > -1.0 && poles[k] < 0.0);
    double f[4], sym[4];
    for (int k = 0; k < 4; k++)
        f[k] = take_double(&in);
    err = ps_bspline_symbol(degree, 4, f, sym);
    FUZZ_ASSERT(err == PS_OK || err == PS_EINVAL || err == PS_ENONFINITE);
    if (err == PS_OK) { /* in place: the same values; shifted: refused */
        double g[5];
        memcpy(g, f, sizeof f);
        FUZZ_ASSERT(ps_bspline_symbol(degree, 4, g, g) == PS_OK);
        FUZZ_ASSERT(memcmp(g, sym, sizeof sym) == 0);
        memcpy(g, f, sizeof f);
        FUZZ_ASSERT(ps_bspline_symbol(degree, 4, g, g + 1) == PS_EINVAL);
        FUZZ_ASSERT(memcmp(g, f, sizeof f) == 0);
    }
    FUZZ_ASSERT(ps_bspline_symbol(degree, INT64_MAX / 4, f, sym) == PS_EINVAL);

    const int64_t outer = 1 + take_below(&in, MAXB), inner = 1 + take_below(&in, MAXB);
    const int64_t n = 1 + take_below(&in, MAXN);
    static double dat[MAXB * MAXN * MAXB], coef[MAXB * MAXN * MAXB], coef2[MAXB * MAXN * MAXB];
    double maxabs = 0.0;
    for (int64_t k = 0; k < outer * n * inner; k++) {
        dat[k] = (double)(int8_t)take_u8(&in) / 4.0;
        maxabs = fmax(maxabs, fabs(dat[k]));
    }
    if ((take_u8(&in) & 31) == 0)
        dat[0] = NAN;
    const int bad_data = isnan(dat[0]);
    memcpy(coef, dat, sizeof(double) * (size_t)(outer * n * inner));
    err = ps_bspline_prefilter(degree, boundary, outer, n, inner, coef);
    if (boundary > 1 || n < degree + 1) {
        FUZZ_ASSERT(err == PS_EINVAL);
        return 0;
    }
    if (bad_data) {
        FUZZ_ASSERT(err == PS_ENONFINITE);
        FUZZ_ASSERT(isnan(coef[0])); /* data untouched */
        return 0;
    }
    FUZZ_ASSERT(err == PS_OK);
    /* interpolation: the spline of the coefficients at the knots is the data */
    static double u[MAXN], out[MAXB * MAXN * MAXB];
    for (int64_t j = 0; j < n; j++)
        u[j] = (double)j;
    err = ps_bspline_eval_axis(degree, boundary, outer, n, inner, coef, n, u, out);
    FUZZ_ASSERT(err == PS_OK);
    const double tol = 1e-12 * kappa * (1.0 + maxabs) * 16.0;
    for (int64_t k = 0; k < outer * n * inner; k++)
        FUZZ_ASSERT(fabs(out[k] - dat[k]) <= tol);
    if (boundary == PS_SPLINE_PERIODIC) {
        ps_fft_plan *plan;
        FUZZ_ASSERT(ps_fft_plan_create(n, PS_FFT_REAL, &plan) == PS_OK);
        size_t ws = ps_bspline_prefilter_fft_work_size(plan);
        double *work = malloc(ws + sizeof(double)); /* bytes */
        FUZZ_ASSERT(work != NULL);
        memcpy(coef2, dat, sizeof(double) * (size_t)(outer * n * inner));
        err = ps_bspline_prefilter_fft(plan, degree, outer, inner, coef2, work, ws);
        FUZZ_ASSERT(err == PS_OK);
        for (int64_t k = 0; k < outer * n * inner; k++)
            FUZZ_ASSERT(fabs(coef2[k] - coef[k]) <= tol * (1.0 + log((double)n)));
        if (ws > 0)
            FUZZ_ASSERT(ps_bspline_prefilter_fft(plan, degree, outer, inner, coef2, work,
                                                 ws - 1) == PS_ECAPACITY);
        /* its scratch inside the data, and lines beyond memory */
        static double big[MAXB * MAXN * MAXB + 1024];
        memcpy(big, dat, sizeof(double) * (size_t)(outer * n * inner));
        const int64_t at = take_below(&in, outer * n * inner);
        FUZZ_ASSERT(ps_bspline_prefilter_fft(plan, degree, outer, inner, big, big + at, ws) ==
                    PS_EINVAL);
        FUZZ_ASSERT(memcmp(big, dat, sizeof(double) * (size_t)(outer * n * inner)) == 0);
        FUZZ_ASSERT(ps_bspline_prefilter_fft(plan, degree, (int64_t)1 << 60, 1 + inner, big,
                                             work, ws) == PS_EINVAL);
        free(work);
        ps_fft_plan_destroy(plan);
    }
    /* evaluation anywhere: arbitrary parameters never crash */
    const int64_t m = take_below(&in, MAXM + 1);
    int any_bad = 0;
    for (int64_t j = 0; j < m; j++) {
        u[j] = (take_u8(&in) & 1) ? take_raw_double(&in) : take_double(&in) * 8.0;
        any_bad |= !isfinite(u[j]);
    }
    err = ps_bspline_eval_axis(degree, boundary, outer, n, inner, coef, m, u, out);
    /* the first bad parameter decides: NaN/inf or beyond the supported range */
    if (any_bad ? (err != PS_ENONFINITE && err != PS_EINVAL) : (err != PS_OK && err != PS_EINVAL))
        fprintf(stderr, "eval_axis: degree %d boundary %d n %lld m %lld err %d\n", degree,
                boundary, (long long)n, (long long)m, err);
    FUZZ_ASSERT(any_bad ? (err == PS_ENONFINITE || err == PS_EINVAL)
                        : (err == PS_OK || err == PS_EINVAL));
    if (err == PS_OK)
        for (int64_t k = 0; k < outer * m * inner; k++)
            FUZZ_ASSERT(isfinite(out[k]));
    /* scattered evaluation of a tensor-product spline on the same data */
    const int ndim = 1 + (int)take_below(&in, 2);
    int64_t shape[2] = {n, ndim == 2 ? outer : 1};
    if (ndim == 2 && shape[1] < degree + 1)
        shape[1] = 0; /* invalid on purpose: must be refused */
    const int64_t npts = take_below(&in, 8);
    static double pts[16], vals[8 * MAXB];
    for (int64_t k = 0; k < npts * ndim; k++)
        pts[k] = take_double(&in) * 4.0;
    const int bnd[2] = {boundary, (mode & 4) ? 1 - boundary : boundary};
    err = ps_bspline_evaluate(degree, bnd, ndim, shape, inner, coef, npts, pts, vals);
    FUZZ_ASSERT(err == PS_OK || err == PS_EINVAL || err == PS_ENONFINITE);

    /* outputs over their inputs, and sizes beyond memory: refused before
     * anything is read or written */
    static double keep[MAXB * MAXN * MAXB];
    memcpy(keep, coef, sizeof(double) * (size_t)(outer * n * inner));
    const int64_t m2 = 1 + take_below(&in, n);
    for (int64_t j = 0; j < m2; j++)
        u[j] = (double)j * 0.5;
    const int64_t at = take_below(&in, outer * n * inner);
    FUZZ_ASSERT(ps_bspline_eval_axis(degree, boundary, outer, n, inner, coef, m2, u, coef + at) ==
                PS_EINVAL);
    FUZZ_ASSERT(ps_bspline_eval_axis(degree, boundary, outer, n, inner, coef, m2, u, u) ==
                PS_EINVAL);
    FUZZ_ASSERT(ps_bspline_eval_axis(degree, boundary, outer, n, inner, coef, INT64_MAX / 2, u,
                                     out) == PS_EINVAL);
    FUZZ_ASSERT(ps_bspline_eval_axis(degree, boundary, (int64_t)1 << 61, n, inner, coef, m2, u,
                                     out) == PS_EINVAL);
    FUZZ_ASSERT(ps_bspline_prefilter(degree, boundary, (int64_t)1 << 61, n, inner, coef) ==
                PS_EINVAL);
    const int64_t one[1] = {n}; /* the first n * inner coefficients */
    FUZZ_ASSERT(ps_bspline_evaluate(degree, bnd, 1, one, inner, coef, 1, u,
                                    coef + take_below(&in, n * inner)) == PS_EINVAL);
    FUZZ_ASSERT(ps_bspline_evaluate(degree, bnd, 1, one, inner, coef, m2, u, u) == PS_EINVAL);
    FUZZ_ASSERT(ps_bspline_evaluate(degree, bnd, 1, one, inner, coef, INT64_MAX / 2, u, out) ==
                PS_EINVAL);
    const int64_t wide[4] = {(int64_t)1 << 31, (int64_t)1 << 31, n, 16};
    const int b4[4] = {boundary, boundary, boundary, boundary};
    FUZZ_ASSERT(ps_bspline_evaluate(degree, b4, 4, wide, inner, coef, 1, u, out) == PS_EINVAL);
    FUZZ_ASSERT(memcmp(keep, coef, sizeof(double) * (size_t)(outer * n * inner)) == 0);
    return 0;
}
