/* fft.c -- exact discrete Fourier transforms of any length.
 *
 * Lengths whose prime factors are all <= FFT_MAX_DIRECT_PRIME run a
 * self-sorting (Stockham) mixed-radix Cooley-Tukey transform with radix-4,
 * 2, 3, 5 butterflies and a generic odd-radix butterfly; all twiddles are
 * computed once in the plan.  A single line runs its middle stages on
 * pairs of complex values (cunits).  Other lengths use Bluestein's chirp-z
 * algorithm: the length-n DFT becomes a circular convolution of length
 * m >= 2n - 1, m 5-smooth, done with an inner mixed-radix plan.  Nothing is
 * zero-padded in a way that changes the period: the result is the exact
 * length-n DFT (docs/splines.md).
 *
 * Conventions: complex arrays are interleaved (re, im) doubles;
 * sign = -1 is the forward transform X_k = sum_j x_j exp(-2 pi i jk/n),
 * sign = +1 the unnormalised backward one.
 */
#include "pysmooth.h"
#include "checks.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FFT_MAX_DIRECT_PRIME 53
#define FFT_MAX_FACTORS 64

static const double PS_TWO_PI = 6.283185307179586476925286766559;

typedef struct cplan {
    int64_t n;
    int nfact;
    int fact[FFT_MAX_FACTORS];   /* radices in the order they are applied */
    double *tw[FFT_MAX_FACTORS]; /* per stage: m * (p - 1) twiddles        */
    double *roots[FFT_MAX_FACTORS]; /* generic radix: p roots of unity     */
    /* Bluestein */
    int64_t m;                   /* convolution length (0: direct)         */
    double *chirp;               /* n complex: exp(-i pi j^2 / n)          */
    double *bk;                  /* m complex: DFT of the conjugate chirp / m */
    struct cplan *inner;         /* length-m direct plan                   */
} cplan;

struct ps_fft_plan {
    int64_t n;
    int kind;            /* PS_FFT_COMPLEX or PS_FFT_REAL                   */
    cplan *c;            /* complex plan: length n, or n/2 for even real     */
    double *rtw;         /* real, even n: n/2 + 1 twiddles exp(-2 pi i k/n)  */
    size_t work;         /* doubles of scratch the transforms need           */
    int64_t block;       /* lines per block in the strided (blocked) paths   */
};

/* ------------------------------------------------------------ planning */

static void cplan_free(cplan *p)
{
    if (!p)
        return;
    for (int s = 0; s < p->nfact; s++) {
        free(p->tw[s]);
        free(p->roots[s]);
    }
    free(p->chirp);
    free(p->bk);
    cplan_free(p->inner);
    free(p);
}

static int largest_prime_factor_ok(int64_t n)
{
    for (int64_t p = 2; p * p <= n; p++)
        while (n % p == 0) {
            if (p > FFT_MAX_DIRECT_PRIME)
                return 0;
            n /= p;
        }
    return n <= FFT_MAX_DIRECT_PRIME;
}

/* exp(-2 pi i num / den) with the argument reduced exactly first. */
static void unit_root(int64_t num, int64_t den, double *re, double *im)
{
    num %= den;
    if (num < 0)
        num += den;
    /* use symmetry to keep the angle in [0, pi/4] for accuracy */
    double a = PS_TWO_PI * (double)num / (double)den;
    if (8 * num == den) {
        *re = sqrt(0.5); *im = -sqrt(0.5); return;
    }
    if (4 * num == den) { *re = 0.0; *im = -1.0; return; }
    if (2 * num == den) { *re = -1.0; *im = 0.0; return; }
    if (4 * num == 3 * den) { *re = 0.0; *im = 1.0; return; }
    if (num == 0) { *re = 1.0; *im = 0.0; return; }
    if (2 * num > den) {           /* angle in (pi, 2pi): conjugate */
        unit_root(den - num, den, re, im);
        *im = -*im;
        return;
    }
    if (4 * num > den) {           /* (pi/2, pi): reflect */
        unit_root(den - 2 * num, 2 * den, re, im);
        *re = -*re;
        return;
    }
    *re = cos(a);
    *im = -sin(a);
}

static int cplan_make(int64_t n, cplan **out);

static int cplan_make_direct(cplan *p)
{
    int64_t n = p->n, r = n;
    p->nfact = 0;
    /* radix 4 first: radix 8 (its 16 power-of-two strides thrash L1, and
     * its 16 values do not fit in SSE2 registers) was slower everywhere */
    while (r % 4 == 0) { p->fact[p->nfact++] = 4; r /= 4; }
    if (r % 2 == 0) { p->fact[p->nfact++] = 2; r /= 2; }
    for (int64_t q = 3; q * q <= r; q += 2)
        while (r % q == 0) { p->fact[p->nfact++] = (int)q; r /= q; }
    if (r > 1)
        p->fact[p->nfact++] = (int)r;
    /* stage s: s_prod = product of earlier radices, ncur = n / s_prod,
     * m = ncur / radix; twiddles w^(j1 k2), w = exp(-2 pi i / ncur) */
    int64_t sprod = 1;
    for (int s = 0; s < p->nfact; s++) {
        int rad = p->fact[s];
        int64_t ncur = n / sprod, m = ncur / rad;
        p->tw[s] = malloc(sizeof(double) * 2 * (size_t)(m * (rad - 1) + 1));
        if (!p->tw[s])
            return PS_ENOMEM;
        for (int64_t j = 0; j < m; j++)
            for (int k = 1; k < rad; k++) {
                double *w = p->tw[s] + 2 * (j * (rad - 1) + (k - 1));
                unit_root(j * k, ncur, &w[0], &w[1]);
            }
        if (rad != 2 && rad != 3 && rad != 4 && rad != 5) {
            p->roots[s] = malloc(sizeof(double) * 2 * (size_t)rad);
            if (!p->roots[s])
                return PS_ENOMEM;
            for (int k = 0; k < rad; k++)
                unit_root(k, rad, &p->roots[s][2 * k], &p->roots[s][2 * k + 1]);
        }
        sprod *= rad;
    }
    return PS_OK;
}

/* The 5-smooth convolution length m >= n that is quickest to transform:
 * the least m (sum of its passes' costs), a radix-4 pass costing 1, a
 * radix-2 one 0.8, radix 3 1 and radix 5 1.6 (measured per element;
 * radix 5 vectorises worst).  The next power of two bounds the search. */
static int64_t bluestein_length(int64_t n)
{
    int64_t best = 0;
    double best_cost = 0.0;
    for (int64_t m = n; best == 0 || m <= 2 * best; m++) {
        int64_t r = m;
        int e[3] = {0, 0, 0};
        while (r % 2 == 0) { r /= 2; e[0]++; }
        while (r % 3 == 0) { r /= 3; e[1]++; }
        while (r % 5 == 0) { r /= 5; e[2]++; }
        if (r != 1)
            continue;
        double cost = (double)m * (e[0] / 2 + 0.8 * (e[0] % 2) + e[1] + 1.6 * e[2]);
        if (best == 0 || cost < best_cost) {
            best = m;
            best_cost = cost;
        }
        if ((m & (m - 1)) == 0)
            break; /* a power of two: no larger m is cheaper */
    }
    return best;
}

static void cexec(const cplan *p, double *x, double *work, int sign);

static int cplan_make_bluestein(cplan *p)
{
    int64_t n = p->n, m = bluestein_length(2 * n - 1);
    p->m = m;
    int err = cplan_make(m, &p->inner);
    if (err)
        return err;
    p->chirp = malloc(sizeof(double) * 2 * (size_t)n);
    p->bk = malloc(sizeof(double) * 2 * (size_t)m);
    double *tmp = malloc(sizeof(double) * 4 * (size_t)m);
    if (!p->chirp || !p->bk || !tmp) {
        free(tmp);
        return PS_ENOMEM;
    }
    /* chirp_j = exp(-i pi j^2 / n) = exp(-2 pi i (j^2 mod 2n) / 2n) */
    for (int64_t j = 0; j < n; j++) {
        int64_t e = (int64_t)(((uint64_t)j * (uint64_t)j) % (uint64_t)(2 * n));
        unit_root(e, 2 * n, &p->chirp[2 * j], &p->chirp[2 * j + 1]);
    }
    memset(p->bk, 0, sizeof(double) * 2 * (size_t)m);
    for (int64_t j = 0; j < n; j++) {
        double re = p->chirp[2 * j], im = -p->chirp[2 * j + 1];
        p->bk[2 * j] = re;
        p->bk[2 * j + 1] = im;
        if (j > 0) {
            p->bk[2 * (m - j)] = re;
            p->bk[2 * (m - j) + 1] = im;
        }
    }
    cexec(p->inner, p->bk, tmp, -1);
    for (int64_t j = 0; j < 2 * m; j++)
        p->bk[j] /= (double)m;
    free(tmp);
    return PS_OK;
}

static int cplan_make(int64_t n, cplan **out)
{
    cplan *p = calloc(1, sizeof *p);
    if (!p)
        return PS_ENOMEM;
    p->n = n;
    int err = largest_prime_factor_ok(n) ? cplan_make_direct(p)
                                         : cplan_make_bluestein(p);
    if (err) {
        cplan_free(p);
        return err;
    }
    *out = p;
    return PS_OK;
}

/* doubles of scratch cexec needs */
static size_t cwork(const cplan *p)
{
    if (p->m == 0)
        return 2 * (size_t)p->n;
    return 2 * (size_t)p->m + cwork(p->inner);
}

/* ----------------------------------------------------------- execution */

/* Butterflies.  bflyR reads the R complex inputs a, a + as, a + 2 as, ...
 * (offsets in doubles) and writes the outputs to b, b + bs, ...; output k
 * is multiplied by the twiddle w[k - 1] (imaginary part times sg) when TW
 * (TW = 0: all twiddles one).  All inputs are read before any output is
 * written, so a == b is allowed.  The arithmetic is written on (re, im)
 * pairs so that gcc's SLP vectoriser keeps one complex value per SSE2
 * register. */
static inline void put(double *b, double cr, double ci, const double *w, int k,
                       double sg, int TW)
{
    if (TW) { /* w is NULL when not TW: no offset is formed from it then */
        double wr = w[2 * k], wi = sg * w[2 * k + 1];
        b[0] = wr * cr - wi * ci;
        b[1] = wr * ci + wi * cr;
    } else {
        b[0] = cr;
        b[1] = ci;
    }
}

static inline void bfly2(const double *a, int64_t as, double *b, int64_t bs,
                         const double *w, double sg, int TW)
{
    double r0 = a[0], i0 = a[1], r1 = a[as], i1 = a[as + 1];
    b[0] = r0 + r1;
    b[1] = i0 + i1;
    put(b + bs, r0 - r1, i0 - i1, w, 0, sg, TW);
}

static inline void bfly4(const double *a, int64_t as, double *b, int64_t bs,
                         const double *w, double sg, int TW)
{
    double r0 = a[0], i0 = a[1], r1 = a[as], i1 = a[as + 1];
    double r2 = a[2 * as], i2 = a[2 * as + 1], r3 = a[3 * as], i3 = a[3 * as + 1];
    double sr02 = r0 + r2, si02 = i0 + i2, dr02 = r0 - r2, di02 = i0 - i2;
    double sr13 = r1 + r3, si13 = i1 + i3, dr13 = r1 - r3, di13 = i1 - i3;
    /* forward: c1 = d02 - i d13, c3 = d02 + i d13 (sg = 1) */
    b[0] = sr02 + sr13;
    b[1] = si02 + si13;
    put(b + bs, dr02 + sg * di13, di02 - sg * dr13, w, 0, sg, TW);
    put(b + 2 * bs, sr02 - sr13, si02 - si13, w, 1, sg, TW);
    put(b + 3 * bs, dr02 - sg * di13, di02 + sg * dr13, w, 2, sg, TW);
}

static inline void bfly3(const double *a, int64_t as, double *b, int64_t bs,
                         const double *w, double sg, int TW)
{
    const double s3 = -0.86602540378443864676372317075294 * sg;
    double r0 = a[0], i0 = a[1], r1 = a[as], i1 = a[as + 1];
    double r2 = a[2 * as], i2 = a[2 * as + 1];
    double sr = r1 + r2, si = i1 + i2;
    double mr = r0 - 0.5 * sr, mi = i0 - 0.5 * si;
    double dr = s3 * (r1 - r2), di = s3 * (i1 - i2);
    /* c1 = m + i s3 (a1 - a2), s3 = -sqrt(3)/2 forward */
    b[0] = r0 + sr;
    b[1] = i0 + si;
    put(b + bs, mr - di, mi + dr, w, 0, sg, TW);
    put(b + 2 * bs, mr + di, mi - dr, w, 1, sg, TW);
}

static inline void bfly5(const double *a, int64_t as, double *b, int64_t bs,
                         const double *w, double sg, int TW)
{
    const double c1 = 0.30901699437494742410229341718282,   /* cos 2pi/5 */
                 c2 = -0.80901699437494742410229341718282,  /* cos 4pi/5 */
                 s1 = -0.95105651629515357211643933337938 * sg,  /* -sin 2pi/5 */
                 s2 = -0.58778525229247312916870595463907 * sg;  /* -sin 4pi/5 */
    double r0 = a[0], i0 = a[1], r1 = a[as], i1 = a[as + 1];
    double r2 = a[2 * as], i2 = a[2 * as + 1], r3 = a[3 * as], i3 = a[3 * as + 1];
    double r4 = a[4 * as], i4 = a[4 * as + 1];
    double p1r = r1 + r4, p1i = i1 + i4, m1r = r1 - r4, m1i = i1 - i4;
    double p2r = r2 + r3, p2i = i2 + i3, m2r = r2 - r3, m2i = i2 - i3;
    double ar = r0 + c1 * p1r + c2 * p2r, ai = i0 + c1 * p1i + c2 * p2i;
    double br = r0 + c2 * p1r + c1 * p2r, bi = i0 + c2 * p1i + c1 * p2i;
    /* sin terms times i: i*(s m) = (-s m_i, s m_r) */
    double er = -(s1 * m1i + s2 * m2i), ei = s1 * m1r + s2 * m2r;
    double fr = -(s2 * m1i - s1 * m2i), fi = s2 * m1r - s1 * m2r;
    b[0] = r0 + p1r + p2r;
    b[1] = i0 + p1i + p2i;
    put(b + bs, ar + er, ai + ei, w, 0, sg, TW);
    put(b + 2 * bs, br + fr, bi + fi, w, 1, sg, TW);
    put(b + 3 * bs, br - fr, bi - fi, w, 2, sg, TW);
    put(b + 4 * bs, ar - er, ai - ei, w, 3, sg, TW);
}

/* One Stockham stage of radix R: x holds sp interleaved sub-problems of
 * length R * m (element j of sub-problem q at q + sp * j); writes y, which
 * must not overlap x.  lastR is the stage with m == 1 (no twiddles), which
 * may run in place.  The direction is a constant in each instance (forward
 * _f: sg = 1, backward _b: sg = -1), so the compiler specialises it. */
#define FFT_PASS(R, D, SG)                                                     \
    static void pass##R##D(int64_t sp, int64_t m, const double *restrict x,   \
                           double *restrict y, const double *restrict tw)     \
    {                                                                          \
        const int64_t as = 2 * sp * m, bs = 2 * sp;                            \
        for (int64_t q = 0; q < sp; q++) /* j = 0: twiddles are one */         \
            bfly##R(x + 2 * q, as, y + 2 * q, bs, tw, SG, 0);                  \
        for (int64_t j = 1; j < m; j++) {                                      \
            const double *w = tw + 2 * (R - 1) * j;                            \
            const double *a = x + 2 * sp * j;                                  \
            double *b = y + 2 * sp * R * j;                                    \
            if (sp == 1)                                                       \
                bfly##R(a, as, b, bs, w, SG, 1);                               \
            else                                                               \
                for (int64_t q = 0; q < sp; q++)                               \
                    bfly##R(a + 2 * q, as, b + 2 * q, bs, w, SG, 1);           \
        }                                                                      \
    }                                                                          \
    static void last##R##D(int64_t sp, const double *x, double *y)             \
    {                                                                          \
        for (int64_t q = 0; q < sp; q++)                                       \
            bfly##R(x + 2 * q, 2 * sp, y + 2 * q, 2 * sp, NULL, SG, 0);        \
    }
#define FFT_PASSES(R) FFT_PASS(R, _f, 1.0) FFT_PASS(R, _b, -1.0)
FFT_PASSES(2)
FFT_PASSES(3)
FFT_PASSES(4)
FFT_PASSES(5)

static void passg(int rad, int64_t sp, int64_t m, const double *x, double *y,
                  const double *tw, const double *roots, double sg)
{
    for (int64_t j = 0; j < m; j++) {
        const double *w = tw + 2 * (rad - 1) * j;
        double *b0 = y + 2 * sp * rad * j;
        for (int64_t q = 0; q < sp; q++) {
            for (int k = 0; k < rad; k++) {
                double sr = 0.0, si = 0.0;
                int e = 0;
                for (int t = 0; t < rad; t++) {
                    const double *a = x + 2 * (sp * (j + t * m) + q);
                    double rr = roots[2 * e], ri = sg * roots[2 * e + 1];
                    sr += a[0] * rr - a[1] * ri;
                    si += a[0] * ri + a[1] * rr;
                    e += k;
                    if (e >= rad)
                        e -= rad;
                }
                double *b = b0 + 2 * (sp * k + q);
                if (k == 0) {
                    b[0] = sr;
                    b[1] = si;
                } else {
                    double wr = w[2 * (k - 1)], wi = sg * w[2 * (k - 1) + 1];
                    b[0] = wr * sr - wi * si;
                    b[1] = wr * si + wi * sr;
                }
            }
        }
    }
}

/* One Stockham stage s of the direct plan p over B interleaved lines:
 * spl = product of the earlier radices, so sp = spl * B sub-problems.
 * src == dst only for the last stage (m == 1) of the radices 2..5. */
static void stage(const cplan *p, int s, int64_t spl, int64_t B,
                  const double *src, double *dst, double sg)
{
    int rad = p->fact[s];
    int64_t m = p->n / (spl * rad), sp = spl * B;
    const double *tw = p->tw[s];
    if (m == 1) {
        switch (rad) {
        case 2: (sg > 0 ? last2_f : last2_b)(sp, src, dst); return;
        case 3: (sg > 0 ? last3_f : last3_b)(sp, src, dst); return;
        case 4: (sg > 0 ? last4_f : last4_b)(sp, src, dst); return;
        case 5: (sg > 0 ? last5_f : last5_b)(sp, src, dst); return;
        default: break;
        }
    }
    switch (rad) {
    case 2: (sg > 0 ? pass2_f : pass2_b)(sp, m, src, dst, tw); break;
    case 3: (sg > 0 ? pass3_f : pass3_b)(sp, m, src, dst, tw); break;
    case 4: (sg > 0 ? pass4_f : pass4_b)(sp, m, src, dst, tw); break;
    case 5: (sg > 0 ? pass5_f : pass5_b)(sp, m, src, dst, tw); break;
    default: passg(rad, sp, m, src, dst, tw, p->roots[s], sg); break;
    }
}

/* Transforms B interleaved lines of the direct plan p (element j of line b
 * at complex index b + B j) from in to out; tmp is scratch of 2 B n
 * doubles.  in may equal out; neither may overlap tmp.  sg = -sign. */
static void cdirect(const cplan *p, int64_t B, const double *in, double *out,
                    double *tmp, double sg)
{
    int nf = p->nfact, npp = nf, last_inplace = 0;
    size_t len = sizeof(double) * 2 * (size_t)(B * p->n);
    const double *src = in;
    if (nf == 0) {
        if (in != out)
            memcpy(out, in, len);
        return;
    }
    if (in == out && nf % 2) {
        int r = p->fact[nf - 1];
        if (r <= 5) {                   /* last stage (m == 1) in place */
            last_inplace = 1;
            npp = nf - 1;
        } else {
            memcpy(tmp, in, len);
            src = tmp;
        }
    }
    /* ping-pong between out and tmp so that stage npp - 1 writes out */
    double *dst = (npp % 2) ? out : tmp;
    int64_t spl = 1;
    for (int s = 0; s < npp; s++) {
        stage(p, s, spl, B, src, dst, sg);
        spl *= p->fact[s];
        src = dst;
        dst = (dst == out) ? tmp : out;
    }
    if (last_inplace)
        stage(p, nf - 1, spl, B, out, out, sg);
}

/* ------------------------------------------------- one line, in units
 *
 * A single line runs its middle stages on units of four doubles (re_q,
 * re_q+1, im_q, im_q+1): after the first stage every sub-problem count sp
 * is even and sub-problems q, q+1 share their twiddles, so the butterflies
 * work on pairs of like parts, which the compiler turns into SSE2
 * arithmetic with no shuffles (one complex value per register, as in
 * bflyR, needs shuffles for every twiddle product).  The first stage (sp =
 * 1, an even radix) packs outputs k, k+1 of each butterfly into a unit;
 * the last one (m = 1) unpacks to (re, im) pairs.  Element e of a stage's
 * array is in unit e / 2 (lane e % 2), so a stage is cdirect's layout with
 * units for complex values and sp / 2 sub-problems.  qbflyR does the sp
 * unit butterflies of one j: inputs at a + t as (t < R), outputs at bk
 * (separate pointers: stores through one pointer at unknown offsets defeat
 * the vectoriser). */
typedef double *restrict outp;

/* unit y = w c (TW) or c */
static inline void qput(double *y, const double *c, double wr, double wi, int TW)
{
    y[0] = TW ? wr * c[0] - wi * c[2] : c[0];
    y[1] = TW ? wr * c[1] - wi * c[3] : c[1];
    y[2] = TW ? wr * c[2] + wi * c[0] : c[2];
    y[3] = TW ? wr * c[3] + wi * c[1] : c[3];
}

static inline void qbfly2(int64_t sp, const double *restrict a, int64_t as,
                          outp b0, outp b1, const double *w, double sg, int TW)
{
    double wr = TW ? w[0] : 1.0, wi = TW ? sg * w[1] : 0.0;
    for (int64_t q = 0; q < 4 * sp; q += 4) {
        const double *x0 = a + q, *x1 = x0 + as;
        double c0[4], c1[4];
        for (int l = 0; l < 4; l++) {
            c0[l] = x0[l] + x1[l];
            c1[l] = x0[l] - x1[l];
        }
        qput(b0 + q, c0, 1.0, 0.0, 0);
        qput(b1 + q, c1, wr, wi, TW);
    }
}

static inline void qbfly3(int64_t sp, const double *restrict a, int64_t as,
                          outp b0, outp b1, outp b2, const double *w, double sg,
                          int TW)
{
    const double s3 = -0.86602540378443864676372317075294 * sg;
    double w1r = TW ? w[0] : 1.0, w1i = TW ? sg * w[1] : 0.0;
    double w2r = TW ? w[2] : 1.0, w2i = TW ? sg * w[3] : 0.0;
    for (int64_t q = 0; q < 4 * sp; q += 4) {
        const double *x0 = a + q, *x1 = x0 + as, *x2 = x0 + 2 * as;
        double c0[4], c1[4], c2[4];
        for (int l = 0; l < 2; l++) {
            double r0 = x0[l], i0 = x0[2 + l], r1 = x1[l], i1 = x1[2 + l];
            double r2 = x2[l], i2 = x2[2 + l];
            double sr = r1 + r2, si = i1 + i2;
            double mr = r0 - 0.5 * sr, mi = i0 - 0.5 * si;
            double dr = s3 * (r1 - r2), di = s3 * (i1 - i2);
            /* c1 = m + i s3 (a1 - a2), s3 = -sqrt(3)/2 forward */
            c0[l] = r0 + sr; c0[2 + l] = i0 + si;
            c1[l] = mr - di; c1[2 + l] = mi + dr;
            c2[l] = mr + di; c2[2 + l] = mi - dr;
        }
        qput(b0 + q, c0, 1.0, 0.0, 0);
        qput(b1 + q, c1, w1r, w1i, TW);
        qput(b2 + q, c2, w2r, w2i, TW);
    }
}

static inline void qbfly4(int64_t sp, const double *restrict a, int64_t as,
                          outp b0, outp b1, outp b2, outp b3, const double *w,
                          double sg, int TW)
{
    double w1r = TW ? w[0] : 1.0, w1i = TW ? sg * w[1] : 0.0;
    double w2r = TW ? w[2] : 1.0, w2i = TW ? sg * w[3] : 0.0;
    double w3r = TW ? w[4] : 1.0, w3i = TW ? sg * w[5] : 0.0;
    for (int64_t q = 0; q < 4 * sp; q += 4) {
        const double *x0 = a + q, *x1 = x0 + as, *x2 = x0 + 2 * as, *x3 = x0 + 3 * as;
        double c0[4], c1[4], c2[4], c3[4];
        for (int l = 0; l < 2; l++) {
            double r0 = x0[l], i0 = x0[2 + l], r1 = x1[l], i1 = x1[2 + l];
            double r2 = x2[l], i2 = x2[2 + l], r3 = x3[l], i3 = x3[2 + l];
            double sr02 = r0 + r2, si02 = i0 + i2, dr02 = r0 - r2, di02 = i0 - i2;
            double sr13 = r1 + r3, si13 = i1 + i3, dr13 = r1 - r3, di13 = i1 - i3;
            /* forward: c1 = d02 - i d13, c3 = d02 + i d13 (sg = 1) */
            c0[l] = sr02 + sr13; c0[2 + l] = si02 + si13;
            c1[l] = dr02 + sg * di13; c1[2 + l] = di02 - sg * dr13;
            c2[l] = sr02 - sr13; c2[2 + l] = si02 - si13;
            c3[l] = dr02 - sg * di13; c3[2 + l] = di02 + sg * dr13;
        }
        qput(b0 + q, c0, 1.0, 0.0, 0);
        qput(b1 + q, c1, w1r, w1i, TW);
        qput(b2 + q, c2, w2r, w2i, TW);
        qput(b3 + q, c3, w3r, w3i, TW);
    }
}

static inline void qbfly5(int64_t sp, const double *restrict a, int64_t as,
                          outp b0, outp b1, outp b2, outp b3, outp b4,
                          const double *w, double sg, int TW)
{
    const double c1 = 0.30901699437494742410229341718282,   /* cos 2pi/5 */
                 c2 = -0.80901699437494742410229341718282,  /* cos 4pi/5 */
                 s1 = -0.95105651629515357211643933337938 * sg,  /* -sin 2pi/5 */
                 s2 = -0.58778525229247312916870595463907 * sg;  /* -sin 4pi/5 */
    double w1r = TW ? w[0] : 1.0, w1i = TW ? sg * w[1] : 0.0;
    double w2r = TW ? w[2] : 1.0, w2i = TW ? sg * w[3] : 0.0;
    double w3r = TW ? w[4] : 1.0, w3i = TW ? sg * w[5] : 0.0;
    double w4r = TW ? w[6] : 1.0, w4i = TW ? sg * w[7] : 0.0;
    for (int64_t q = 0; q < 4 * sp; q += 4) {
        const double *x0 = a + q, *x1 = x0 + as, *x2 = x0 + 2 * as,
                     *x3 = x0 + 3 * as, *x4 = x0 + 4 * as;
        double y0[4], y1[4], y2[4], y3[4], y4[4];
        for (int l = 0; l < 2; l++) {
            double r0 = x0[l], i0 = x0[2 + l], r1 = x1[l], i1 = x1[2 + l];
            double r2 = x2[l], i2 = x2[2 + l], r3 = x3[l], i3 = x3[2 + l];
            double r4 = x4[l], i4 = x4[2 + l];
            double p1r = r1 + r4, p1i = i1 + i4, m1r = r1 - r4, m1i = i1 - i4;
            double p2r = r2 + r3, p2i = i2 + i3, m2r = r2 - r3, m2i = i2 - i3;
            double ar = r0 + c1 * p1r + c2 * p2r, ai = i0 + c1 * p1i + c2 * p2i;
            double br = r0 + c2 * p1r + c1 * p2r, bi = i0 + c2 * p1i + c1 * p2i;
            /* sin terms times i: i*(s m) = (-s m_i, s m_r) */
            double er = -(s1 * m1i + s2 * m2i), ei = s1 * m1r + s2 * m2r;
            double fr = -(s2 * m1i - s1 * m2i), fi = s2 * m1r - s1 * m2r;
            y0[l] = r0 + p1r + p2r; y0[2 + l] = i0 + p1i + p2i;
            y1[l] = ar + er; y1[2 + l] = ai + ei;
            y2[l] = br + fr; y2[2 + l] = bi + fi;
            y3[l] = br - fr; y3[2 + l] = bi - fi;
            y4[l] = ar - er; y4[2 + l] = ai - ei;
        }
        qput(b0 + q, y0, 1.0, 0.0, 0);
        qput(b1 + q, y1, w1r, w1i, TW);
        qput(b2 + q, y2, w2r, w2i, TW);
        qput(b3 + q, y3, w3r, w3i, TW);
        qput(b4 + q, y4, w4r, w4i, TW);
    }
}

#define FFT_OUT2(y, bs) y, y + (bs)
#define FFT_OUT3(y, bs) FFT_OUT2(y, bs), y + 2 * (bs)
#define FFT_OUT4(y, bs) FFT_OUT3(y, bs), y + 3 * (bs)
#define FFT_OUT5(y, bs) FFT_OUT4(y, bs), y + 4 * (bs)

/* A Stockham stage of radix R on units (as pass##R). */
#define FFT_QPASS(R, D, SG)                                                    \
    static void qpass##R##D(int64_t sp, int64_t m, const double *restrict x,  \
                            double *restrict y, const double *restrict tw)    \
    {                                                                          \
        const int64_t as = 4 * sp * m, bs = 4 * sp;                            \
        qbfly##R(sp, x, as, FFT_OUT##R(y, bs), tw, SG, 0);                     \
        for (int64_t j = 1; j < m; j++)                                        \
            qbfly##R(sp, x + bs * j, as, FFT_OUT##R(y + bs * R * j, bs),       \
                     tw + 2 * (R - 1) * j, SG, 1);                             \
    }
#define FFT_QPASSES(R) FFT_QPASS(R, _f, 1.0) FFT_QPASS(R, _b, -1.0)
FFT_QPASSES(2)
FFT_QPASSES(3)
FFT_QPASSES(4)
FFT_QPASSES(5)

/* First stage (sp = 1, radix R even) from (re, im) pairs to units, and
 * last stage (m = 1) from units to pairs; the last may run in place. */
#define FFT_UFIRST(R, D, SG)                                                   \
    static void ufirst##R##D(int64_t m, const double *restrict x,             \
                             double *restrict y, const double *restrict tw)   \
    {                                                                          \
        for (int64_t j = 0; j < m; j++) {                                      \
            double c[2 * R];                                                   \
            bfly##R(x + 2 * j, 2 * m, c, 2, tw + 2 * (R - 1) * j, SG, 1);      \
            double *b = y + 2 * R * j;                                         \
            for (int k = 0; k < R; k += 2) {                                   \
                b[2 * k] = c[2 * k];                                           \
                b[2 * k + 1] = c[2 * k + 2];                                   \
                b[2 * k + 2] = c[2 * k + 1];                                   \
                b[2 * k + 3] = c[2 * k + 3];                                   \
            }                                                                  \
        }                                                                      \
    }
#define FFT_ULAST(R, D, SG)                                                    \
    static void ulast##R##D(int64_t spu, const double *x, double *y)           \
    {                                                                          \
        for (int64_t q = 0; q < 4 * spu; q += 4) {                             \
            double u[4 * R], v[4 * R];                                         \
            for (int t = 0; t < R; t++)                                        \
                for (int l = 0; l < 4; l++)                                    \
                    u[4 * t + l] = x[q + 4 * spu * t + l];                     \
            qbfly##R(1, u, 4, FFT_OUT##R(v, 4), NULL, SG, 0);                  \
            for (int k = 0; k < R; k++) {                                      \
                double *b = y + q + 4 * spu * k;                               \
                b[0] = v[4 * k];                                               \
                b[1] = v[4 * k + 2];                                           \
                b[2] = v[4 * k + 1];                                           \
                b[3] = v[4 * k + 3];                                           \
            }                                                                  \
        }                                                                      \
    }
FFT_UFIRST(2, _f, 1.0)
FFT_UFIRST(2, _b, -1.0)
FFT_UFIRST(4, _f, 1.0)
FFT_UFIRST(4, _b, -1.0)
FFT_ULAST(2, _f, 1.0)
FFT_ULAST(2, _b, -1.0)
FFT_ULAST(3, _f, 1.0)
FFT_ULAST(3, _b, -1.0)
FFT_ULAST(4, _f, 1.0)
FFT_ULAST(4, _b, -1.0)
FFT_ULAST(5, _f, 1.0)
FFT_ULAST(5, _b, -1.0)

/* Whether cunits can do the direct plan p: two stages or more, the first
 * of radix 2 or 4, all of radix 2 .. 5. */
static int units_ok(const cplan *p)
{
    if (p->nfact < 2 || (p->fact[0] != 2 && p->fact[0] != 4))
        return 0;
    for (int s = 1; s < p->nfact; s++)
        if (p->fact[s] > 5)
            return 0;
    return 1;
}

/* One line of the direct plan p (units_ok) from in to out, in units; tmp
 * is scratch of 2 n doubles.  in may equal out. */
static void cunits(const cplan *p, const double *in, double *out, double *tmp,
                   double sg)
{
    const int nf = p->nfact, first = p->fact[0], last = p->fact[nf - 1];
    const int64_t n = p->n;
    /* stage s writes out when nf - 1 - s is even, else tmp; with in == out
     * the first stage may not write out, and then the last runs in place */
    int inplace = (in == out && (nf - 1) % 2 == 0);
    double *dst = ((nf - 1 - inplace) % 2 == 0) ? out : tmp;
    int64_t m = n / first;
    if (first == 4)
        (sg > 0 ? ufirst4_f : ufirst4_b)(m, in, dst, p->tw[0]);
    else
        (sg > 0 ? ufirst2_f : ufirst2_b)(m, in, dst, p->tw[0]);
    int64_t spl = first;
    const double *src = dst;
    for (int s = 1; s < nf - 1; s++) {
        const int rad = p->fact[s];
        const int64_t sp = spl / 2;
        const double *tw = p->tw[s];
        m = n / (spl * rad);
        dst = (dst == out) ? tmp : out;
        switch (rad) {
        case 2: (sg > 0 ? qpass2_f : qpass2_b)(sp, m, src, dst, tw); break;
        case 3: (sg > 0 ? qpass3_f : qpass3_b)(sp, m, src, dst, tw); break;
        case 4: (sg > 0 ? qpass4_f : qpass4_b)(sp, m, src, dst, tw); break;
        default: (sg > 0 ? qpass5_f : qpass5_b)(sp, m, src, dst, tw); break;
        }
        spl *= rad;
        src = dst;
    }
    const int64_t spu = spl / 2;
    switch (last) {
    case 2: (sg > 0 ? ulast2_f : ulast2_b)(spu, src, out); break;
    case 3: (sg > 0 ? ulast3_f : ulast3_b)(spu, src, out); break;
    case 4: (sg > 0 ? ulast4_f : ulast4_b)(spu, src, out); break;
    default: (sg > 0 ? ulast5_f : ulast5_b)(spu, src, out); break;
    }
}

/* One line of the plan p without Bluestein (p->m == 0) from in to out
 * (in may equal out); tmp holds cwork(p) doubles.  sg = -sign. */
static void cline(const cplan *p, const double *in, double *out, double *tmp,
                  double sg)
{
    if (units_ok(p))
        cunits(p, in, out, tmp, sg);
    else
        cdirect(p, 1, in, out, tmp, sg);
}

/* In-place transform of the n complex values x; work holds cwork(p). */
static void cexec(const cplan *p, double *x, double *work, int sign)
{
    int64_t n = p->n;
    double sg = sign < 0 ? 1.0 : -1.0; /* twiddles are stored forward */
    if (n <= 1)
        return;
    if (p->m == 0) {
        cline(p, x, x, work, sg);
        return;
    }
    /* Bluestein: X_k = c_k sum_j (x_j c_j) conj(c_{k-j}), c = chirp
     * (conjugated throughout for the backward direction). */
    int64_t m = p->m;
    double *a = work, *iw = work + 2 * m;
    const double *c = p->chirp;
    for (int64_t j = 0; j < n; j++) {
        double cr = c[2 * j], ci = sg * c[2 * j + 1];
        double xr = x[2 * j], xi = x[2 * j + 1];
        a[2 * j] = xr * cr - xi * ci;
        a[2 * j + 1] = xr * ci + xi * cr;
    }
    memset(a + 2 * n, 0, sizeof(double) * 2 * (size_t)(m - n));
    cexec(p->inner, a, iw, -1);
    for (int64_t j = 0; j < m; j++) {
        /* backward needs the DFT of conj(b); b is even, so that is conj(bk) */
        double br = p->bk[2 * j], bi = sg * p->bk[2 * j + 1];
        double ar = a[2 * j], ai = a[2 * j + 1];
        a[2 * j] = ar * br - ai * bi;
        a[2 * j + 1] = ar * bi + ai * br;
    }
    cexec(p->inner, a, iw, +1);
    for (int64_t k = 0; k < n; k++) {
        double cr = c[2 * k], ci = sg * c[2 * k + 1];
        double ar = a[2 * k], ai = a[2 * k + 1];
        x[2 * k] = ar * cr - ai * ci;
        x[2 * k + 1] = ar * ci + ai * cr;
    }
}

/* --------------------------------------------------------- public API */

/* Lines transformed together by the blocked (strided-axis) paths: as many
 * as keep the two block buffers within FFT_BLOCK_ELEMS complex values
 * each (L2-sized), at most FFT_MAX_BLOCK. */
#define FFT_BLOCK_ELEMS 16384
#define FFT_MAX_BLOCK 16

static int64_t block_lines(int64_t len)
{
    int64_t b = FFT_BLOCK_ELEMS / (len > 0 ? len : 1);
    return b < 1 ? 1 : (b > FFT_MAX_BLOCK ? FFT_MAX_BLOCK : b);
}

int ps_fft_plan_create(int64_t n, int kind, ps_fft_plan **plan)
{
    if (!plan)
        return PS_ENULL;
    *plan = NULL;
    if (n < 1 || (kind != PS_FFT_COMPLEX && kind != PS_FFT_REAL))
        return PS_EINVAL;
    if (n > ((int64_t)1 << 40))
        return PS_EINVAL;
    ps_fft_plan *p = calloc(1, sizeof *p);
    if (!p)
        return PS_ENOMEM;
    p->n = n;
    p->kind = kind;
    int64_t cn = (kind == PS_FFT_REAL && n % 2 == 0) ? n / 2 : n;
    int err = cplan_make(cn, &p->c);
    if (!err && kind == PS_FFT_REAL && n % 2 == 0) {
        int64_t h = n / 2;
        p->rtw = malloc(sizeof(double) * 2 * (size_t)(h + 1));
        if (!p->rtw)
            err = PS_ENOMEM;
        else
            for (int64_t k = 0; k <= h; k++)
                unit_root(k, n, &p->rtw[2 * k], &p->rtw[2 * k + 1]);
    }
    if (err) {
        ps_fft_plan_destroy(p);
        return err;
    }
    /* line buffer (2 n doubles, or 2 (n/2+1) for even real) + transform */
    p->work = 2 * (size_t)n + 2 + cwork(p->c);
    p->block = 1;
    if (p->c->m == 0) {
        /* blocked paths: two buffers of block * cn complex values */
        p->block = block_lines(cn);
        size_t bw = 4 * (size_t)(p->block * cn);
        if (bw > p->work)
            p->work = bw;
    }
    *plan = p;
    return PS_OK;
}

void ps_fft_plan_destroy(ps_fft_plan *plan)
{
    if (!plan)
        return;
    cplan_free(plan->c);
    free(plan->rtw);
    free(plan);
}

int64_t ps_fft_plan_length(const ps_fft_plan *plan)
{
    return plan ? plan->n : 0;
}

/* k doubles in bytes, SIZE_MAX when that does not fit in size_t. */
static size_t doubles_bytes(size_t k)
{
    return k > SIZE_MAX / sizeof(double) ? SIZE_MAX : k * sizeof(double);
}

size_t ps_fft_work_size(const ps_fft_plan *plan)
{
    return plan ? doubles_bytes(plan->work) : 0;
}

/* Offsets (in elements) of lines l0 .. l0 + nb - 1 of an (outer, ., inner)
 * batch; returns 1 when they are evenly spaced by s_inner (same o). */
static int line_offsets(int64_t l0, int64_t nb, int64_t inner, int64_t s_outer,
                        int64_t s_inner, int64_t *off)
{
    int64_t o = l0 / inner, i = l0 % inner;
    int same = 1;
    for (int64_t b = 0; b < nb; b++) {
        off[b] = o * s_outer + i * s_inner;
        if (b > 0 && off[b] != off[0] + b * s_inner)
            same = 0;
        if (++i == inner) {
            i = 0;
            o++;
        }
    }
    return same;
}

static void c2c_blocked(const ps_fft_plan *plan, int64_t outer, int64_t inner,
                        int64_t s_outer, int64_t s_axis, int64_t s_inner,
                        double *data, double sg, double scale, double *work)
{
    int64_t n = plan->n, B = plan->block, nl = outer * inner;
    double *A = work, *T = work + 2 * B * n;
    int64_t off[FFT_MAX_BLOCK];
    for (int64_t l0 = 0; l0 < nl; l0 += B) {
        int64_t nb = nl - l0 < B ? nl - l0 : B;
        int even = line_offsets(l0, nb, inner, s_outer, s_inner, off);
        double *base = data + 2 * off[0];
        if (even && s_inner == 1) {
            for (int64_t j = 0; j < n; j++)
                memcpy(A + 2 * nb * j, base + 2 * j * s_axis,
                       sizeof(double) * 2 * (size_t)nb);
        } else {
            for (int64_t j = 0; j < n; j++)
                for (int64_t b = 0; b < nb; b++) {
                    const double *s = data + 2 * (off[b] + j * s_axis);
                    A[2 * (b + nb * j)] = s[0];
                    A[2 * (b + nb * j) + 1] = s[1];
                }
        }
        cdirect(plan->c, nb, A, A, T, sg);
        if (even && s_inner == 1) {
            for (int64_t j = 0; j < n; j++) {
                double *d = base + 2 * j * s_axis;
                const double *s = A + 2 * nb * j;
                for (int64_t t = 0; t < 2 * nb; t++)
                    d[t] = scale * s[t];
            }
        } else {
            for (int64_t j = 0; j < n; j++)
                for (int64_t b = 0; b < nb; b++) {
                    double *d = data + 2 * (off[b] + j * s_axis);
                    d[0] = scale * A[2 * (b + nb * j)];
                    d[1] = scale * A[2 * (b + nb * j) + 1];
                }
        }
    }
}

/* A strided (outer, len, inner) view of elements of elem bytes at base, as
 * an address range: from its lowest to one past its highest byte (strides
 * may be negative).  0 when an offset, or the whole range, does not fit in
 * memory (PS_MAX_BYTES).  outer, len, inner >= 1. */
typedef struct view_span {
    uintptr_t lo;
    uint64_t bytes;
} view_span;

static int span_of(const void *base, int64_t outer, int64_t len, int64_t inner, int64_t s_outer,
                   int64_t s_axis, int64_t s_inner, uint64_t elem, view_span *v)
{
    const int64_t count[3] = {outer, len, inner}, stride[3] = {s_outer, s_axis, s_inner};
    const uint64_t most = PS_MAX_BYTES / elem; /* elements */
    uint64_t below = 0, above = 0;             /* elements before and after base */
    for (int k = 0; k < 3; k++) {
        const uint64_t steps = (uint64_t)(count[k] - 1);
        const uint64_t s = stride[k] < 0 ? 0 - (uint64_t)stride[k] : (uint64_t)stride[k];
        if (steps > 0 && s > most / steps)
            return 0;
        if (stride[k] < 0)
            below += steps * s;
        else
            above += steps * s;
        if (below > most || above > most)
            return 0;
    }
    if (above >= most - below)
        return 0; /* below + above + 1 elements */
    v->lo = (uintptr_t)base - (uintptr_t)(below * elem);
    v->bytes = (below + above + 1) * elem;
    return 1;
}

/* The argument checks every transform shares; sign matters for complex
 * plans only.  in is a view of in_len elements of in_elem bytes along the
 * axis with strides is_*, out one of out_len elements of out_elem bytes
 * with strides os_*; out and the scratch must not overlap in or each
 * other, except that in == out is one view transformed in place when
 * in_place. */
static int check_transform(const ps_fft_plan *plan, int kind, int sign, int in_place,
                           int64_t outer, int64_t inner, const double *in, int64_t in_len, uint64_t in_elem,
                           int64_t is_outer, int64_t is_axis, int64_t is_inner,
                           const double *out, int64_t out_len, uint64_t out_elem,
                           int64_t os_outer, int64_t os_axis, int64_t os_inner,
                           const void *work, size_t work_bytes)
{
    if (!plan || !in || !out || !work)
        return PS_ENULL;
    if (plan->kind != kind || (kind == PS_FFT_COMPLEX && sign != -1 && sign != 1) ||
        outer < 0 || inner < 0)
        return PS_EINVAL;
    if (work_bytes < doubles_bytes(plan->work))
        return PS_ECAPACITY;
    if (outer == 0 || inner == 0)
        return PS_OK; /* no line */
    if (!ps_fits2(outer, inner, 1))
        return PS_EINVAL; /* more lines than int64_t counts */
    view_span vi, vo;
    if (!span_of(in, outer, in_len, inner, is_outer, is_axis, is_inner, in_elem, &vi) ||
        !span_of(out, outer, out_len, inner, os_outer, os_axis, os_inner, out_elem, &vo))
        return PS_EINVAL; /* offsets beyond any array */
    const uintptr_t w = (uintptr_t)work;
    const uint64_t wb = plan->work * sizeof(double); /* fits: work_bytes is that large */
    if (ps_overlap_at(w, wb, vi.lo, vi.bytes) || ps_overlap_at(w, wb, vo.lo, vo.bytes))
        return PS_EINVAL;
    if ((in != out || !in_place) && ps_overlap_at(vi.lo, vi.bytes, vo.lo, vo.bytes))
        return PS_EINVAL;
    return PS_OK;
}

int ps_fft_c2c(const ps_fft_plan *plan, int64_t outer, int64_t inner,
               int64_t s_outer, int64_t s_axis, int64_t s_inner,
               double *data, int sign, double scale, void *work_buf,
               size_t work_bytes)
{
    const int64_t len = plan ? plan->n : 0;
    int err = check_transform(plan, PS_FFT_COMPLEX, sign, 1, outer, inner, data, len, 16,
                              s_outer, s_axis, s_inner, data, len, 16, s_outer, s_axis, s_inner,
                              work_buf, work_bytes);
    if (err)
        return err;
    double *work = (double *)work_buf;
    int64_t n = plan->n;
    double sg = sign < 0 ? 1.0 : -1.0;
    if (s_axis != 1 && plan->block > 1 && n > 1) {
        c2c_blocked(plan, outer, inner, s_outer, s_axis, s_inner, data, sg,
                    scale, work);
        return PS_OK;
    }
    double *line = work, *cw = work + 2 * n + 2;
    int contig = (s_axis == 1);
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++) {
            double *base = data + 2 * (o * s_outer + i * s_inner);
            double *v = contig ? base : line;
            if (!contig)
                for (int64_t j = 0; j < n; j++) {
                    v[2 * j] = base[2 * j * s_axis];
                    v[2 * j + 1] = base[2 * j * s_axis + 1];
                }
            if (plan->c->m == 0 && n > 1)
                cline(plan->c, v, v, contig ? work : cw, sg);
            else
                cexec(plan->c, v, cw, sign);
            if (contig) {
                if (scale != 1.0)
                    for (int64_t j = 0; j < 2 * n; j++)
                        v[j] *= scale;
            } else {
                for (int64_t j = 0; j < n; j++) {
                    base[2 * j * s_axis] = scale * v[2 * j];
                    base[2 * j * s_axis + 1] = scale * v[2 * j + 1];
                }
            }
        }
    return PS_OK;
}

int ps_fft_c2c_out(const ps_fft_plan *plan, int64_t outer, int64_t inner,
                   int64_t s_outer, int64_t s_axis, int64_t s_inner,
                   const double *in, double *out, int sign, double scale,
                   void *work_buf, size_t work_bytes)
{
    const int64_t len = plan ? plan->n : 0;
    int err = check_transform(plan, PS_FFT_COMPLEX, sign, 0, outer, inner, in, len, 16, s_outer,
                              s_axis, s_inner, out, len, 16, s_outer, s_axis, s_inner, work_buf,
                              work_bytes);
    if (err)
        return err;
    double *work = (double *)work_buf;
    int64_t n = plan->n;
    if (s_axis == 1 && plan->c->m == 0 && n > 1) {
        /* contiguous lines: the first stage reads in, the last writes out */
        double sg = sign < 0 ? 1.0 : -1.0;
        for (int64_t o = 0; o < outer; o++)
            for (int64_t i = 0; i < inner; i++) {
                int64_t at = 2 * (o * s_outer + i * s_inner);
                double *v = out + at;
                cline(plan->c, in + at, v, work, sg);
                if (scale != 1.0)
                    for (int64_t j = 0; j < 2 * n; j++)
                        v[j] *= scale;
            }
        return PS_OK;
    }
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++)
            for (int64_t j = 0; j < n; j++) {
                int64_t at = 2 * (o * s_outer + i * s_inner + j * s_axis);
                out[at] = in[at];
                out[at + 1] = in[at + 1];
            }
    return ps_fft_c2c(plan, outer, inner, s_outer, s_axis, s_inner, out, sign,
                      scale, work_buf, work_bytes);
}

/* Real even-length post-pass: z holds the h-point DFT Z of the packed line
 * (complex stride zs); writes X_0 .. X_h times scale to dst (stride ds).
 * E = (Z_k + conj Z_{h-k}) / 2, O = (Z_k - conj Z_{h-k}) / 2i,
 * X_k = E + w^k O, with Z_h = Z_0; pairs (k, h-k) are done together, so z
 * may equal dst (with zs == ds) if it has room for X_h. */
static void r2c_post(int64_t h, const double *z, int64_t zs, double *dst,
                     int64_t ds, const double *w, double scale)
{
    double z0r = z[0], z0i = z[1];
    for (int64_t k = 0; 2 * k <= h; k++) {
        int64_t l = h - k;
        double zr = z[2 * k * zs], zi = z[2 * k * zs + 1];
        double yr = k ? z[2 * l * zs] : z0r, yi = k ? z[2 * l * zs + 1] : z0i;
        double er = 0.5 * (zr + yr), ei = 0.5 * (zi - yi);
        double or_ = 0.5 * (zi + yi), oi = -0.5 * (zr - yr);
        double wr = w[2 * k], wi = w[2 * k + 1];
        double xkr = er + wr * or_ - wi * oi, xki = ei + wr * oi + wi * or_;
        /* for l: E_l = conj E_k, O_l = conj O_k */
        double wlr = w[2 * l], wli = w[2 * l + 1];
        double xlr = er + wlr * or_ + wli * oi;
        double xli = -ei - wlr * oi + wli * or_;
        dst[2 * k * ds] = scale * xkr;
        dst[2 * k * ds + 1] = scale * xki;
        dst[2 * l * ds] = scale * xlr;
        dst[2 * l * ds + 1] = scale * xli;
    }
}

/* Real even-length pre-pass of the backward transform: from X_0 .. X_h
 * (stride xs) to the h values Z_k (stride zs) whose h-point backward DFT is
 * the packed line:  Z_k = (X_k + conj X_{h-k}) + i conj(w^k) (X_k - conj
 * X_{h-k}); the imaginary parts of X_0 and X_h are ignored. */
static void c2r_pre(int64_t h, const double *x, int64_t xs, double *z,
                    int64_t zs, const double *w)
{
    for (int64_t k = 0; k < h; k++) {
        int64_t l = h - k;
        double xr = x[2 * k * xs], xi = k ? x[2 * k * xs + 1] : 0.0;
        double yr = x[2 * l * xs], yi = (l == h) ? 0.0 : x[2 * l * xs + 1];
        double ar = xr + yr, ai = xi - yi;
        double dr = xr - yr, di = xi + yi;
        double wr = w[2 * k], wi = -w[2 * k + 1];   /* conj */
        double tr = wr * dr - wi * di, ti = wr * di + wi * dr;
        z[2 * k * zs] = ar - ti;
        z[2 * k * zs + 1] = ai + tr;
    }
}

int ps_fft_r2c(const ps_fft_plan *plan, int64_t outer, int64_t inner,
               int64_t is_outer, int64_t is_axis, int64_t is_inner,
               const double *in, int64_t os_outer, int64_t os_axis,
               int64_t os_inner, double *out, double scale, void *work_buf,
               size_t work_bytes)
{
    const int64_t len = plan ? plan->n : 0;
    int err = check_transform(plan, PS_FFT_REAL, 0, 0, outer, inner, in, len, 8, is_outer, is_axis,
                              is_inner, out, len / 2 + 1, 16, os_outer, os_axis, os_inner,
                              work_buf, work_bytes);
    if (err)
        return err;
    double *work = (double *)work_buf;
    int64_t n = plan->n, nout = n / 2 + 1;
    double *line = work, *cw = work + 2 * n + 2;
    if (n % 2 == 0 && plan->c->m == 0 && is_axis != 1 && plan->block > 1) {
        /* blocked: gather nb packed lines interleaved, transform, post-pass */
        int64_t h = n / 2, B = plan->block, nl = outer * inner;
        double *A = work, *T = work + 2 * B * h;
        int64_t off[FFT_MAX_BLOCK];
        for (int64_t l0 = 0; l0 < nl; l0 += B) {
            int64_t nb = nl - l0 < B ? nl - l0 : B;
            int even = line_offsets(l0, nb, inner, is_outer, is_inner, off);
            if (even && is_inner == 1) {
                const double *s = in + off[0];
                for (int64_t j = 0; j < h; j++) {
                    const double *s0 = s + 2 * j * is_axis, *s1 = s0 + is_axis;
                    double *a = A + 2 * nb * j;
                    for (int64_t b = 0; b < nb; b++) {
                        a[2 * b] = s0[b];
                        a[2 * b + 1] = s1[b];
                    }
                }
            } else {
                for (int64_t j = 0; j < h; j++)
                    for (int64_t b = 0; b < nb; b++) {
                        const double *s = in + off[b] + 2 * j * is_axis;
                        A[2 * (b + nb * j)] = s[0];
                        A[2 * (b + nb * j) + 1] = s[is_axis];
                    }
            }
            cdirect(plan->c, nb, A, A, T, 1.0);
            line_offsets(l0, nb, inner, os_outer, os_inner, off);
            for (int64_t b = 0; b < nb; b++)
                r2c_post(h, A + 2 * b, nb, out + 2 * off[b], os_axis, plan->rtw,
                         scale);
        }
        return PS_OK;
    }
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++) {
            const double *src = in + o * is_outer + i * is_inner;
            double *dst = out + 2 * (o * os_outer + i * os_inner);
            if (n % 2) {
                for (int64_t j = 0; j < n; j++) {
                    line[2 * j] = src[j * is_axis];
                    line[2 * j + 1] = 0.0;
                }
                cexec(plan->c, line, cw, -1);
                for (int64_t k = 0; k < nout; k++) {
                    dst[2 * k * os_axis] = scale * line[2 * k];
                    dst[2 * k * os_axis + 1] = scale * line[2 * k + 1];
                }
                continue;
            }
            int64_t h = n / 2;
            if (plan->c->m == 0 && is_axis == 1) {
                /* the packed line is the input itself: no gather */
                double *z = (os_axis == 1) ? dst : line;
                cline(plan->c, src, z, cw, 1.0);
                r2c_post(h, z, 1, dst, os_axis, plan->rtw, scale);
                continue;
            }
            for (int64_t j = 0; j < h; j++) {
                line[2 * j] = src[2 * j * is_axis];
                line[2 * j + 1] = src[(2 * j + 1) * is_axis];
            }
            cexec(plan->c, line, cw, -1);
            r2c_post(h, line, 1, dst, os_axis, plan->rtw, scale);
        }
    return PS_OK;
}

int ps_fft_c2r(const ps_fft_plan *plan, int64_t outer, int64_t inner,
               int64_t is_outer, int64_t is_axis, int64_t is_inner,
               const double *in, int64_t os_outer, int64_t os_axis,
               int64_t os_inner, double *out, double scale, void *work_buf,
               size_t work_bytes)
{
    const int64_t len = plan ? plan->n : 0;
    int err = check_transform(plan, PS_FFT_REAL, 0, 0, outer, inner, in, len / 2 + 1, 16, is_outer,
                              is_axis, is_inner, out, len, 8, os_outer, os_axis, os_inner,
                              work_buf, work_bytes);
    if (err)
        return err;
    double *work = (double *)work_buf;
    int64_t n = plan->n;
    double *line = work, *cw = work + 2 * n + 2;
    if (n % 2 == 0 && plan->c->m == 0 && os_axis != 1 && plan->block > 1) {
        int64_t h = n / 2, B = plan->block, nl = outer * inner;
        double *A = work, *T = work + 2 * B * h;
        int64_t off[FFT_MAX_BLOCK];
        for (int64_t l0 = 0; l0 < nl; l0 += B) {
            int64_t nb = nl - l0 < B ? nl - l0 : B;
            line_offsets(l0, nb, inner, is_outer, is_inner, off);
            for (int64_t b = 0; b < nb; b++)
                c2r_pre(h, in + 2 * off[b], is_axis, A + 2 * b, nb, plan->rtw);
            cdirect(plan->c, nb, A, A, T, -1.0);
            int even = line_offsets(l0, nb, inner, os_outer, os_inner, off);
            if (even && os_inner == 1) {
                double *d = out + off[0];
                for (int64_t j = 0; j < h; j++) {
                    double *d0 = d + 2 * j * os_axis, *d1 = d0 + os_axis;
                    const double *a = A + 2 * nb * j;
                    for (int64_t b = 0; b < nb; b++) {
                        d0[b] = scale * a[2 * b];
                        d1[b] = scale * a[2 * b + 1];
                    }
                }
            } else {
                for (int64_t j = 0; j < h; j++)
                    for (int64_t b = 0; b < nb; b++) {
                        double *d = out + off[b] + 2 * j * os_axis;
                        d[0] = scale * A[2 * (b + nb * j)];
                        d[os_axis] = scale * A[2 * (b + nb * j) + 1];
                    }
            }
        }
        return PS_OK;
    }
    for (int64_t o = 0; o < outer; o++)
        for (int64_t i = 0; i < inner; i++) {
            const double *src = in + 2 * (o * is_outer + i * is_inner);
            double *dst = out + o * os_outer + i * os_inner;
            if (n % 2) {
                int64_t nin = n / 2 + 1;
                line[0] = src[0];
                line[1] = 0.0;
                for (int64_t k = 1; k < nin; k++) {
                    double re = src[2 * k * is_axis], im = src[2 * k * is_axis + 1];
                    line[2 * k] = re;
                    line[2 * k + 1] = im;
                    line[2 * (n - k)] = re;
                    line[2 * (n - k) + 1] = -im;
                }
                cexec(plan->c, line, cw, +1);
                for (int64_t j = 0; j < n; j++)
                    dst[j * os_axis] = scale * line[2 * j];
                continue;
            }
            int64_t h = n / 2;
            c2r_pre(h, src, is_axis, line, 1, plan->rtw);
            if (plan->c->m == 0 && os_axis == 1) {
                /* the packed output line is dst itself */
                cline(plan->c, line, dst, cw, -1.0);
                if (scale != 1.0)
                    for (int64_t j = 0; j < n; j++)
                        dst[j] *= scale;
                continue;
            }
            cexec(plan->c, line, cw, +1);
            for (int64_t j = 0; j < h; j++) {
                dst[2 * j * os_axis] = scale * line[2 * j];
                dst[(2 * j + 1) * os_axis] = scale * line[2 * j + 1];
            }
        }
    return PS_OK;
}
