/* fuzz_fft.c -- libFuzzer target: FFT plans of arbitrary lengths (primes,
 * smooth and awkward composites) and kinds; c2c, r2c and c2r on strided
 * batches with fuzzed layouts, signs, scales and work sizes; ps_fft_c2c_out;
 * negative strides.  Checks: documented error codes; forward then backward
 * with scale 1/n returns the input (bounded data, so the tolerance is
 * meaningful); the out-of-place transform and a view with a negative outer
 * stride agree with the in-place one; the documented conditions broken on
 * purpose (an output overlapping its input, the scratch inside the data,
 * strides whose offsets exceed memory) are refused with PS_EINVAL and
 * nothing written. */
#include "pysmooth.h"
#include "fuzz_input.h"

#define MAXLEN 3000
#define MAXBATCH 3

static double buf[2 * (MAXLEN + 8) * MAXBATCH * MAXBATCH * 2];
static double orig[sizeof buf / sizeof buf[0]];
static double spec[2 * (MAXLEN + 8) * MAXBATCH * MAXBATCH * 2];
static double obuf[sizeof buf / sizeof buf[0]], ref[sizeof buf / sizeof buf[0]];

/* The documented conditions of the transforms, broken on purpose: each
 * call must return PS_EINVAL without writing (buf keeps orig). */
static void check_refusals(fuzz_input *in, const ps_fft_plan *plan, int kind, int64_t n,
                           int64_t outer, int64_t inner, int64_t s_outer, int64_t s_axis,
                           int64_t s_inner, int64_t span, double *work, size_t wsize)
{
    /* an offset in doubles inside the view's extent (complex: 2 span
     * doubles, real: span) */
    const int64_t sh = take_below(in, kind == PS_FFT_COMPLEX ? 2 * span : span);
    /* a stride whose offsets exceed PTRDIFF_MAX bytes for one step */
    const int64_t big = (int64_t)1 << (61 + take_below(in, 2)), sgn = take_u8(in) & 1 ? -1 : 1;
    if (kind == PS_FFT_COMPLEX) {
        FUZZ_ASSERT(ps_fft_c2c_out(plan, outer, inner, s_outer, s_axis, s_inner, buf, buf + sh,
                                   -1, 1.0, work, wsize) == PS_EINVAL);
        FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, 1, 1.0,
                               buf + sh, wsize) == PS_EINVAL); /* the scratch in the data */
        if (n >= 2)
            FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, s_outer, sgn * big, s_inner, buf, -1, 1.0,
                                   work, wsize) == PS_EINVAL);
        if (outer >= 2)
            FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, sgn * big, s_axis, s_inner, buf, -1, 1.0,
                                   work, wsize) == PS_EINVAL);
        FUZZ_ASSERT(ps_fft_c2c(plan, INT64_MAX / 2, 3, s_outer, s_axis, s_inner, buf, -1, 1.0,
                               work, wsize) == PS_EINVAL); /* outer * inner lines overflow */
    } else {
        const int64_t h = n / 2 + 1;
        /* a spectrum written over the real input, a real line over the spectrum */
        FUZZ_ASSERT(ps_fft_r2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, 0, 1, h,
                               buf + sh, 1.0, work, wsize) == PS_EINVAL);
        FUZZ_ASSERT(ps_fft_r2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, h * inner, 1, h,
                               spec, 1.0, buf + sh, wsize) == PS_EINVAL);
        FUZZ_ASSERT(ps_fft_c2r(plan, 1, 1, 0, 1, 0, buf, 0, 1, 0, buf + take_below(in, 2 * h),
                               1.0, work, wsize) == PS_EINVAL);
        if (n >= 2)
            FUZZ_ASSERT(ps_fft_r2c(plan, outer, inner, s_outer, sgn * big, s_inner, buf, h * inner,
                                   1, h, spec, 1.0, work, wsize) == PS_EINVAL);
        FUZZ_ASSERT(ps_fft_c2c_out(plan, 1, 1, 0, 1, 0, buf, obuf, -1, 1.0, work, wsize) ==
                    PS_EINVAL); /* a real plan */
    }
    FUZZ_ASSERT(memcmp(buf, orig, sizeof(double) * (size_t)(2 * span)) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    const uint8_t mode = take_u8(&in);
    int64_t n = 1 + take_below(&in, MAXLEN);
    if ((mode & 7) == 7) /* out-of-range lengths: <= 0 or beyond 2^40 */
        n = (take_u8(&in) & 1) ? -(int64_t)take_u32(&in) : ((int64_t)1 << 40) + 1 + take_u32(&in);
    const int kind = (mode & 8) ? PS_FFT_REAL : PS_FFT_COMPLEX;
    ps_fft_plan *plan = (ps_fft_plan *)&in; /* must be overwritten */
    int err = ps_fft_plan_create(n, (mode & 0x30) == 0x30 ? 5 : kind, &plan);
    if ((mode & 7) == 7 || (mode & 0x30) == 0x30) {
        FUZZ_ASSERT(err == PS_EINVAL && plan == NULL);
        return 0;
    }
    FUZZ_ASSERT(err == PS_OK && plan != NULL);
    FUZZ_ASSERT(ps_fft_plan_length(plan) == n);
    size_t wsize = ps_fft_work_size(plan);
    double *work = malloc(wsize + sizeof(double)); /* bytes */
    FUZZ_ASSERT(work != NULL);
    const int64_t outer = 1 + take_below(&in, MAXBATCH), inner = 1 + take_below(&in, MAXBATCH);
    const int axis_first = take_u8(&in) & 1; /* layout (outer, n, inner) or (outer, inner, n) */
    const int64_t pad = take_below(&in, 3);   /* gaps between lines */
    int64_t s_axis, s_inner, s_outer;
    if (axis_first) {
        s_axis = 1; s_inner = n + pad; s_outer = inner * (n + pad);
    } else {
        s_inner = 1; s_axis = inner + pad; s_outer = n * (inner + pad);
    }
    const int64_t span = (outer - 1) * s_outer + (n - 1) * s_axis + (inner - 1) * s_inner + 1;
    FUZZ_ASSERT(2 * span <= (int64_t)(sizeof buf / sizeof buf[0]));
    double maxabs = 0.0;
    for (int64_t k = 0; k < 2 * span; k++) {
        buf[k] = (double)(int8_t)take_u8(&in) / 8.0;
        maxabs = fmax(maxabs, fabs(buf[k]));
    }
    memcpy(orig, buf, sizeof(double) * (size_t)(2 * span));
    const size_t wgive = (take_u8(&in) & 15) == 0 && wsize > 0 ? wsize - 1 : wsize;
    const double tol = 1e-11 * (1.0 + maxabs) * (1.0 + log((double)n));

    if (kind == PS_FFT_COMPLEX) {
        const int sign = (mode & 0x40) ? 1 : -1;
        err = ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, sign, 1.0, work,
                         wgive);
        if (wgive < wsize) {
            FUZZ_ASSERT(err == PS_ECAPACITY);
        } else {
            FUZZ_ASSERT(err == PS_OK);
            err = ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, -sign,
                             1.0 / (double)n, work, wsize);
            FUZZ_ASSERT(err == PS_OK);
            for (int64_t o = 0; o < outer; o++)
                for (int64_t j = 0; j < n; j++)
                    for (int64_t i = 0; i < inner; i++) {
                        int64_t at = 2 * (o * s_outer + j * s_axis + i * s_inner);
                        FUZZ_ASSERT(fabs(buf[at] - orig[at]) <= tol);
                        FUZZ_ASSERT(fabs(buf[at + 1] - orig[at + 1]) <= tol);
                    }
        }
        FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, 0, 1.0, work,
                               wsize) == PS_EINVAL);
        if (wgive >= wsize) {
            /* out of place, and the outer lines in reverse through a negative
             * stride: the in-place transform's values */
            const int sign = (mode & 0x40) ? 1 : -1;
            const double big_tol = tol * (double)n * (1.0 + maxabs);
            memcpy(buf, orig, sizeof(double) * (size_t)(2 * span));
            FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, sign, 0.5,
                                   work, wsize) == PS_OK);
            memcpy(ref, buf, sizeof(double) * (size_t)(2 * span));
            memcpy(buf, orig, sizeof(double) * (size_t)(2 * span));
            FUZZ_ASSERT(ps_fft_c2c_out(plan, outer, inner, s_outer, s_axis, s_inner, buf, obuf,
                                       sign, 0.5, work, wsize) == PS_OK);
            FUZZ_ASSERT(memcmp(buf, orig, sizeof(double) * (size_t)(2 * span)) == 0);
            for (int64_t o = 0; o < outer; o++)
                for (int64_t j = 0; j < n; j++)
                    for (int64_t i = 0; i < inner; i++) {
                        int64_t at = 2 * (o * s_outer + j * s_axis + i * s_inner);
                        FUZZ_ASSERT(fabs(obuf[at] - ref[at]) <= big_tol);
                        FUZZ_ASSERT(fabs(obuf[at + 1] - ref[at + 1]) <= big_tol);
                    }
            if (outer >= 2) {
                double *last = buf + 2 * (outer - 1) * s_outer;
                FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, -s_outer, s_axis, s_inner, last, sign,
                                       0.5, work, wsize) == PS_OK);
                for (int64_t k = 0; k < 2 * span; k++)
                    FUZZ_ASSERT(fabs(buf[k] - ref[k]) <= big_tol);
            }
            memcpy(buf, orig, sizeof(double) * (size_t)(2 * span));
        }
    } else {
        /* real lines in buf (strides in doubles), spectrum in spec (complex) */
        const int64_t h = n / 2 + 1;
        const int64_t os_axis = axis_first ? 1 : inner;
        const int64_t os_inner = axis_first ? h : 1;
        const int64_t os_outer = h * inner;
        err = ps_fft_r2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, os_outer, os_axis,
                         os_inner, spec, 1.0, work, wgive);
        if (wgive < wsize) {
            FUZZ_ASSERT(err == PS_ECAPACITY);
        } else {
            FUZZ_ASSERT(err == PS_OK);
            FUZZ_ASSERT(memcmp(buf, orig, sizeof(double) * (size_t)span) == 0);
            /* X_0 is the sum of the line, and real */
            double sum0 = 0.0;
            for (int64_t j = 0; j < n; j++)
                sum0 += buf[j * s_axis];
            FUZZ_ASSERT(fabs(spec[0] - sum0) <= tol * (double)n);
            FUZZ_ASSERT(fabs(spec[1]) <= tol * (double)n);
            static double back[sizeof buf / sizeof buf[0]];
            err = ps_fft_c2r(plan, outer, inner, os_outer, os_axis, os_inner, spec, s_outer,
                             s_axis, s_inner, back, 1.0 / (double)n, work, wsize);
            FUZZ_ASSERT(err == PS_OK);
            for (int64_t o = 0; o < outer; o++)
                for (int64_t j = 0; j < n; j++)
                    for (int64_t i = 0; i < inner; i++) {
                        int64_t at = o * s_outer + j * s_axis + i * s_inner;
                        FUZZ_ASSERT(fabs(back[at] - orig[at]) <= tol);
                    }
        }
        /* a complex transform with a real plan is refused */
        FUZZ_ASSERT(ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, buf, -1, 1.0,
                               work, wsize) == PS_EINVAL);
    }
    FUZZ_ASSERT(ps_fft_c2c(plan, -1, inner, s_outer, s_axis, s_inner, buf, -1, 1.0, work,
                           wsize) == PS_EINVAL || kind == PS_FFT_REAL);
    memcpy(buf, orig, sizeof(double) * (size_t)(2 * span));
    check_refusals(&in, plan, kind, n, outer, inner, s_outer, s_axis, s_inner, span, work, wsize);
    free(work);
    ps_fft_plan_destroy(plan);
    return 0;
}
