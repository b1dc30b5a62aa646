/* bspline.c -- cardinal B-splines: exact samples, symbol, condition number,
 * poles, the interpolation prefilter (recursive and Fourier routes) and
 * evaluation on regular grids or at scattered points (Gross & Kleiner,
 * "Wiener Splines", sections 3.1-3.3). */
#include "pysmooth.h"
#include "checks.h"

#include <math.h>
#include <string.h>

#define MAXD PS_BSPLINE_MAX_DEGREE
#define CHUNK 64                 /* inner columns filtered together        */
#define POLE_TOL 1e-19           /* truncation of the initial-value sums   */
#define LANES 8                  /* independent pieces of a long line      */

static const double PS_2PI = 6.283185307179586476925286766559;

static int degree_ok(int degree) { return degree >= 1 && degree <= MAXD; }

/*
 * N_p(m) = p! 2^p beta^p(m / 2) for integer m are integers with
 * N_1(m) = 2 - |m| and N_p(m) = (m + p + 1) N_{p-1}(m + 1)
 *                              + (p + 1 - m) N_{p-1}(m - 1),
 * the Cox-de Boor recursion of the centred B-spline on the half-integers.
 */
int ps_bspline_samples(int degree, int64_t *num, int64_t *den)
{
    if (!num || !den)
        return PS_ENULL;
    if (!degree_ok(degree))
        return PS_EINVAL;
    enum { OFF = MAXD + 3, LEN = 2 * (MAXD + 3) + 1 };
    int64_t a[LEN], b[LEN];
    memset(a, 0, sizeof a);
    for (int m = -2; m <= 2; m++)
        a[m + OFF] = 2 - (m < 0 ? -m : m);
    int64_t d = 2;
    for (int p = 2; p <= degree; p++) {
        memset(b, 0, sizeof b);
        for (int m = -(p + 1); m <= p + 1; m++)
            b[m + OFF] = (int64_t)(m + p + 1) * a[m + 1 + OFF] +
                         (int64_t)(p + 1 - m) * a[m - 1 + OFF];
        memcpy(a, b, sizeof a);
        d *= 2 * p;
    }
    for (int k = 0; k <= degree / 2; k++)
        num[k] = a[2 * k + OFF];
    *den = d;
    return PS_OK;
}

static void samples_double(int degree, double *s)
{
    int64_t num[MAXD / 2 + 1], den;
    ps_bspline_samples(degree, num, &den);
    for (int k = 0; k <= degree / 2; k++)
        s[k] = (double)num[k] / (double)den;
}

int ps_bspline_symbol(int degree, int64_t nf, const double *f, double *out)
{
    if ((nf > 0 && (!f || !out)))
        return PS_ENULL;
    if (!degree_ok(degree) || nf < 0 || !ps_fits(nf, sizeof(double)))
        return PS_EINVAL;
    if (f != out && ps_overlap(f, (uint64_t)nf * sizeof(double), out, (uint64_t)nf * sizeof(double)))
        return PS_EINVAL; /* in place or apart */
    double s[MAXD / 2 + 1];
    samples_double(degree, s);
    for (int64_t i = 0; i < nf; i++) {
        double v = 0.0;
        for (int k = degree / 2; k >= 1; k--)
            v += 2.0 * s[k] * cos(PS_2PI * k * f[i]);
        out[i] = s[0] + v;
    }
    return PS_OK;
}

int ps_bspline_condition_number(int degree, double *kappa)
{
    if (!kappa)
        return PS_ENULL;
    if (!degree_ok(degree))
        return PS_EINVAL;
    int64_t num[MAXD / 2 + 1], den, alt;
    ps_bspline_samples(degree, num, &den);
    alt = num[0];
    for (int k = 1; k <= degree / 2; k++)
        alt += (k % 2 ? -2 : 2) * num[k];
    *kappa = (double)den / (double)alt;
    return PS_OK;
}

/* P(z) = sum_i a[i] z^i and P'(z) by Horner */
static void horner(int deg, const double *a, double z, double *p, double *dp)
{
    double v = a[deg], d = 0.0;
    for (int i = deg - 1; i >= 0; i--) {
        d = d * z + v;
        v = v * z + a[i];
    }
    *p = v;
    *dp = d;
}

static double newton(int deg, const double *a, double z)
{
    for (int it = 0; it < 200; it++) {
        double p, dp;
        horner(deg, a, z, &p, &dp);
        if (dp == 0.0)
            break;
        double step = p / dp;
        z -= step;
        if (fabs(step) <= 1e-17 * fabs(z))
            break;
    }
    return z;
}

int ps_bspline_poles(int degree, double *poles, int *npoles)
{
    if (!poles || !npoles)
        return PS_ENULL;
    if (!degree_ok(degree))
        return PS_EINVAL;
    int m = degree / 2;
    *npoles = m;
    if (m == 0)
        return PS_OK;
    double s[MAXD / 2 + 1], a[MAXD + 1], q[MAXD + 1];
    samples_double(degree, s);
    /* z^m Phi(z): real-rooted, roots z_i and 1/z_i in (-inf, 0).  Newton
     * from z = 0 (right of every root) converges monotonically to the
     * largest remaining root; roots of smallest magnitude are found and
     * deflated first, then each is polished on the undeflated P. */
    for (int i = 0; i <= 2 * m; i++)
        a[i] = s[i > m ? i - m : m - i];
    memcpy(q, a, sizeof a);
    int dq = 2 * m;
    double r[MAXD];
    for (int k = 0; k < m; k++) {
        double z = newton(dq, q, 0.0);
        r[k] = newton(2 * m, a, z);
        /* forward deflation q(z) / (z - z_k) */
        double carry = q[dq];
        for (int i = dq - 1; i >= 0; i--) {
            double t = q[i];
            q[i] = carry;
            carry = t + carry * z;
        }
        dq--;
    }
    /* decreasing magnitude */
    for (int k = 0; k < m; k++)
        poles[k] = r[m - 1 - k];
    return PS_OK;
}

static int all_finite(int64_t len, const double *x)
{
    for (int64_t i = 0; i < len; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

/* One pole on w columns of rows x[k * inner], k < n (in place). */
static void pole_pass(double z, int boundary, int64_t n, int64_t inner, int w,
                      double *x)
{
    double acc[CHUNK];
    int64_t horizon = (int64_t)ceil(log(POLE_TOL) / log(fabs(z)));
    int64_t period = boundary == PS_SPLINE_PERIODIC ? n : 2 * n - 2;
    int full = horizon >= period;
    int64_t len = full ? period : horizon;
    /* causal initial value y_0 = sum_j z^j x_{-j} over the extension */
    for (int i = 0; i < w; i++)
        acc[i] = 0.0;
    double zj = 1.0;
    for (int64_t j = 0; j < len; j++) {
        int64_t r;
        if (boundary == PS_SPLINE_PERIODIC)
            r = j == 0 ? 0 : n - j;
        else
            r = j < n ? j : period - j;
        const double *row = x + r * inner;
        for (int i = 0; i < w; i++)
            acc[i] += zj * row[i];
        zj *= z;
    }
    double scale = full ? 1.0 / (1.0 - pow(z, (double)period)) : 1.0;
    for (int i = 0; i < w; i++)
        x[i] = acc[i] * scale;
    /* causal: y_k = x_k + z y_{k-1} */
    for (int64_t k = 1; k < n; k++) {
        double *row = x + k * inner;
        const double *prev = row - inner;
        for (int i = 0; i < w; i++)
            row[i] += z * prev[i];
    }
    /* anti-causal initial value c_{n-1} */
    double *end = x + (n - 1) * inner;
    if (boundary == PS_SPLINE_PERIODIC) {
        for (int i = 0; i < w; i++)
            acc[i] = 0.0;
        zj = 1.0;
        for (int64_t j = 0; j < len; j++) {
            const double *row = x + ((n - 1 + j) % n) * inner;
            for (int i = 0; i < w; i++)
                acc[i] += zj * row[i];
            zj *= z;
        }
        for (int i = 0; i < w; i++)
            end[i] = acc[i] * scale;
    } else {
        /* c_{n-1} = (y_{n-1} + z y_{n-2}) / (1 - z^2) */
        const double *prev = end - inner;
        for (int i = 0; i < w; i++)
            end[i] = (end[i] + z * prev[i]) / (1.0 - z * z);
    }
    /* anti-causal: c_k = y_k + z c_{k+1} */
    for (int64_t k = n - 2; k >= 0; k--) {
        double *row = x + k * inner;
        const double *next = row + inner;
        for (int i = 0; i < w; i++)
            row[i] += z * next[i];
    }
}

/*
 * The causal recursion y_k = x_k + z y_{k-1} over k in [1, n), y_0 given,
 * in place.  A first-order recursion is a chain of dependent multiply-adds
 * (one sample per latency of the FPU); on long lines the range is cut into
 * LANES pieces run side by side.  Piece p > 0 starts from
 * y_{s-1} = sum_{j < horizon} z^j x_{s-1-j}, the recursion's own value
 * with the terms below POLE_TOL dropped (as the boundary initial values
 * are), computed from the input before any piece overwrites it.  The
 * anti-causal recursion is the same on the reversed line (step = -1).
 */
static void recursion(double z, int64_t n, int64_t horizon, double *x, int64_t step)
{
    /* element k of the line in recursion order: x[base + k * step] */
    double *base = step > 0 ? x : x + (n - 1);
#define AT(k) base[(k) * step]
    const int64_t len = (n - 1) / LANES;
    if (len < 4 * horizon) {
        for (int64_t k = 1; k < n; k++)
            AT(k) += z * AT(k - 1);
        return;
    }
    double prev[LANES];
    prev[0] = AT(0);
    for (int p = 1; p < LANES; p++) {
        const int64_t s = 1 + p * len;
        double acc = 0.0, zj = 1.0;
        for (int64_t j = 0; j < horizon; j++) {
            acc += zj * AT(s - 1 - j);
            zj *= z;
        }
        prev[p] = acc;
    }
    for (int64_t t = 0; t < len; t++)
        for (int p = 0; p < LANES; p++) {
            double *xk = &AT(1 + p * len + t);
            prev[p] = *xk + z * prev[p];
            *xk = prev[p];
        }
    for (int64_t k = 1 + LANES * len; k < n; k++) /* the rest, after the last piece */
        AT(k) += z * AT(k - 1);
#undef AT
}

/* scalar version of pole_pass for inner == 1 (contiguous lines) */
static void pole_pass_line(double z, int boundary, int64_t n, double *x)
{
    int64_t horizon = (int64_t)ceil(log(POLE_TOL) / log(fabs(z)));
    int64_t period = boundary == PS_SPLINE_PERIODIC ? n : 2 * n - 2;
    int full = horizon >= period;
    int64_t len = full ? period : horizon;
    double acc = 0.0, zj = 1.0;
    for (int64_t j = 0; j < len; j++) {
        int64_t r;
        if (boundary == PS_SPLINE_PERIODIC)
            r = j == 0 ? 0 : n - j;
        else
            r = j < n ? j : period - j;
        acc += zj * x[r];
        zj *= z;
    }
    double scale = full ? 1.0 / (1.0 - pow(z, (double)period)) : 1.0;
    x[0] = acc * scale;
    recursion(z, n, horizon, x, 1);
    if (boundary == PS_SPLINE_PERIODIC) {
        acc = 0.0;
        zj = 1.0;
        for (int64_t j = 0; j < len; j++) {
            int64_t r = n - 1 + j;
            if (r >= n)
                r -= n;
            if (r >= n)
                r %= n;
            acc += zj * x[r];
            zj *= z;
        }
        x[n - 1] = acc * scale;
    } else {
        x[n - 1] = (x[n - 1] + z * x[n - 2]) / (1.0 - z * z);
    }
    recursion(z, n, horizon, x, -1);
}

int ps_bspline_prefilter(int degree, int boundary, int64_t outer, int64_t n,
                         int64_t inner, double *data)
{
    if (!degree_ok(degree) ||
        (boundary != PS_SPLINE_PERIODIC && boundary != PS_SPLINE_MIRROR) ||
        outer < 0 || inner < 0 || n < degree + 1 || !ps_fits3(outer, n, inner, sizeof(double)))
        return PS_EINVAL;
    if (outer == 0 || inner == 0)
        return PS_OK;
    if (!data)
        return PS_ENULL;
    if (!all_finite(outer * n * inner, data))
        return PS_ENONFINITE;
    double poles[MAXD / 2 + 1];
    int np;
    ps_bspline_poles(degree, poles, &np);
    if (np == 0)
        return PS_OK;  /* degree 1: the samples are the coefficients */
    double gain = 1.0;
    for (int p = 0; p < np; p++)
        gain *= (1.0 - poles[p]) * (1.0 - poles[p]);
    int64_t tot = outer * n * inner;
    for (int64_t i = 0; i < tot; i++)
        data[i] *= gain;
    for (int64_t o = 0; o < outer; o++) {
        double *base = data + o * n * inner;
        if (inner == 1) {
            for (int p = 0; p < np; p++)
                pole_pass_line(poles[p], boundary, n, base);
            continue;
        }
        for (int64_t i0 = 0; i0 < inner; i0 += CHUNK) {
            int w = (int)(inner - i0 < CHUNK ? inner - i0 : CHUNK);
            for (int p = 0; p < np; p++)
                pole_pass(poles[p], boundary, n, inner, w, base + i0);
        }
    }
    return PS_OK;
}

size_t ps_bspline_prefilter_fft_work_size(const ps_fft_plan *plan)
{
    if (!plan)
        return 0;
    /* the spectrum (2h doubles) and the divisors (h) before the FFT's own */
    const size_t h = (size_t)(ps_fft_plan_length(plan) / 2 + 1);
    const size_t fft = ps_fft_work_size(plan);
    if (h > (SIZE_MAX - fft) / (3 * sizeof(double)))
        return SIZE_MAX;
    return 3 * h * sizeof(double) + fft;
}

int ps_bspline_prefilter_fft(const ps_fft_plan *plan, int degree,
                             int64_t outer, int64_t inner, double *data,
                             void *work_buf, size_t work_bytes)
{
    if (!plan || !work_buf)
        return PS_ENULL;
    int64_t n = ps_fft_plan_length(plan);
    if (!degree_ok(degree) || outer < 0 || inner < 0 || n < degree + 1 ||
        !ps_fits3(outer, n, inner, sizeof(double)))
        return PS_EINVAL;
    const size_t need = ps_bspline_prefilter_fft_work_size(plan);
    if (work_bytes < need)
        return PS_ECAPACITY;
    double *work = (double *)work_buf;
    if (outer == 0 || inner == 0)
        return PS_OK;
    if (!data)
        return PS_ENULL;
    if (ps_overlap(work, need, data, (uint64_t)(outer * n * inner) * sizeof(double)))
        return PS_EINVAL;
    if (!all_finite(outer * n * inner, data))
        return PS_ENONFINITE;
    int64_t h = n / 2 + 1;
    double *spec = work, *inv = work + 2 * h, *fw = inv + h;
    size_t fws = ps_fft_work_size(plan);
    for (int64_t p = 0; p < h; p++)
        inv[p] = (double)p / (double)n;
    ps_bspline_symbol(degree, h, inv, inv);
    for (int64_t p = 0; p < h; p++)
        inv[p] = 1.0 / ((double)n * inv[p]);
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++) {
            double *line = data + o * n * inner + i;
            int err = ps_fft_r2c(plan, 1, 1, 0, inner, 0, line, 0, 1, 0, spec,
                                 1.0, fw, fws);
            if (err)
                return err;
            for (int64_t p = 0; p < h; p++) {
                spec[2 * p] *= inv[p];
                spec[2 * p + 1] *= inv[p];
            }
            err = ps_fft_c2r(plan, 1, 1, 0, 1, 0, spec, 0, inner, 0, line, 1.0,
                             fw, fws);
            if (err)
                return err;
        }
    return PS_OK;
}

/* Weights of the degree+1 coefficients imin .. imin+degree at u. */
static int64_t weights(int degree, double u, double *w)
{
    double half = 0.5 * (double)(degree - 1);
    double fl = floor(u - half);
    double tau = u - half - fl;
    double b[MAXD + 2];
    b[0] = 1.0;
    for (int p = 1; p <= degree; p++) {
        b[p] = 0.0;
        for (int k = p; k >= 0; k--) {
            double left = k > 0 ? b[k - 1] : 0.0;
            b[k] = ((tau + k) * b[k] + ((double)(p + 1) - tau - k) * left) / p;
        }
    }
    for (int j = 0; j <= degree; j++)
        w[j] = b[degree - j];
    return (int64_t)fl;
}

static int64_t wrap_index(int64_t i, int64_t n, int boundary)
{
    if (boundary == PS_SPLINE_PERIODIC) {
        i %= n;
        return i < 0 ? i + n : i;
    }
    if (n == 1)
        return 0;
    int64_t period = 2 * n - 2;
    i %= period;
    if (i < 0)
        i += period;
    return i >= n ? period - i : i;
}

static int params_ok(int64_t m, const double *u)
{
    for (int64_t k = 0; k < m; k++)
        if (!isfinite(u[k]))
            return PS_ENONFINITE;
        else if (fabs(u[k]) > 1e15)
            return PS_EINVAL;
    return PS_OK;
}

int ps_bspline_eval_axis(int degree, int boundary, int64_t outer, int64_t n,
                         int64_t inner, const double *coeffs, int64_t m,
                         const double *u, double *out)
{
    if (!degree_ok(degree) ||
        (boundary != PS_SPLINE_PERIODIC && boundary != PS_SPLINE_MIRROR) ||
        outer < 0 || inner < 0 || m < 0 || n < degree + 1 ||
        !ps_fits3(outer, n, inner, sizeof(double)) || !ps_fits3(outer, m, inner, sizeof(double)))
        return PS_EINVAL;
    if (outer == 0 || inner == 0 || m == 0)
        return PS_OK;
    if (!coeffs || !u || !out)
        return PS_ENULL;
    const ps_range wr[1] = {{out, (uint64_t)(outer * m * inner) * sizeof(double)}};
    const ps_range rr[2] = {{coeffs, (uint64_t)(outer * n * inner) * sizeof(double)},
                            {u, (uint64_t)m * sizeof(double)}};
    if (!ps_apart(wr, 1, rr, 2))
        return PS_EINVAL;
    int err = params_ok(m, u);
    if (err)
        return err;
    double w[MAXD + 1];
    int64_t idx[MAXD + 1];
    for (int64_t k = 0; k < m; k++) {
        int64_t i0 = weights(degree, u[k], w);
        for (int j = 0; j <= degree; j++)
            idx[j] = wrap_index(i0 + j, n, boundary);
        for (int64_t o = 0; o < outer; o++) {
            const double *c = coeffs + o * n * inner;
            double *y = out + (o * m + k) * inner;
            for (int64_t i = 0; i < inner; i++)
                y[i] = 0.0;
            for (int j = 0; j <= degree; j++) {
                const double *row = c + idx[j] * inner;
                double wj = w[j];
                for (int64_t i = 0; i < inner; i++)
                    y[i] += wj * row[i];
            }
        }
    }
    return PS_OK;
}

int ps_bspline_evaluate(int degree, const int *boundary, int ndim,
                        const int64_t *shape, int64_t nchan,
                        const double *coeffs, int64_t npts, const double *u,
                        double *out)
{
    if (!shape || !boundary)
        return PS_ENULL;
    if (!degree_ok(degree) || ndim < 1 || ndim > 4 || nchan < 1 || npts < 0)
        return PS_EINVAL;
    int64_t ncoef = nchan; /* shape[0] * .. * shape[ndim-1] * nchan */
    for (int d = 0; d < ndim; d++) {
        if (shape[d] < degree + 1 || (boundary[d] != PS_SPLINE_PERIODIC &&
                                      boundary[d] != PS_SPLINE_MIRROR))
            return PS_EINVAL;
        if (!ps_fits2(ncoef, shape[d], sizeof(double)))
            return PS_EINVAL; /* the coefficients would not fit in memory */
        ncoef *= shape[d];
    }
    if (!ps_fits2(npts, ndim, sizeof(double)) || !ps_fits2(npts, nchan, sizeof(double)))
        return PS_EINVAL;
    if (npts == 0)
        return PS_OK;
    if (!coeffs || !u || !out)
        return PS_ENULL;
    const ps_range wr[1] = {{out, (uint64_t)(npts * nchan) * sizeof(double)}};
    const ps_range rr[4] = {{coeffs, (uint64_t)ncoef * sizeof(double)},
                            {u, (uint64_t)(npts * ndim) * sizeof(double)},
                            {shape, (uint64_t)ndim * sizeof(int64_t)},
                            {boundary, (uint64_t)ndim * sizeof(int)}};
    if (!ps_apart(wr, 1, rr, 4))
        return PS_EINVAL;
    int err = params_ok(npts * ndim, u);
    if (err)
        return err;
    int64_t stride[4];
    stride[ndim - 1] = nchan;
    for (int d = ndim - 2; d >= 0; d--)
        stride[d] = stride[d + 1] * shape[d + 1];
    double w[4][MAXD + 1];
    int64_t off[4][MAXD + 1];
    int nt = degree + 1;
    for (int64_t p = 0; p < npts; p++) {
        for (int d = 0; d < ndim; d++) {
            int64_t i0 = weights(degree, u[p * ndim + d], w[d]);
            for (int j = 0; j < nt; j++)
                off[d][j] = wrap_index(i0 + j, shape[d], boundary[d]) * stride[d];
        }
        double *y = out + p * nchan;
        for (int64_t c = 0; c < nchan; c++)
            y[c] = 0.0;
        int j[4] = {0, 0, 0, 0};
        for (;;) {
            double wt = 1.0;
            int64_t at = 0;
            for (int d = 0; d < ndim; d++) {
                wt *= w[d][j[d]];
                at += off[d][j[d]];
            }
            const double *c0 = coeffs + at;
            for (int64_t c = 0; c < nchan; c++)
                y[c] += wt * c0[c];
            int d = ndim - 1;
            while (d >= 0 && ++j[d] == nt) {
                j[d] = 0;
                d--;
            }
            if (d < 0)
                break;
        }
    }
    return PS_OK;
}
