/*
 * normals.c -- PCA vertex normals: at each row of an operator, the least
 * principal axis of the row's point and its neighbours' points (the header
 * comment of ps_vertex_normals gives the contract).
 */
#include "pysmooth.h"
#include "checks.h"
#include "threads.h"

#include <float.h>
#include <math.h>
#include <stdint.h>

/* Jacobi sweeps at most: a 3x3 matrix converges (quadratically) in four to
 * six; the cap only bounds the loop. */
#define PS_JACOBI_SWEEPS 32

/* DBL_EPSILON^2: an off-diagonal entry with a_pq^2 <= this a_pp a_qq is
 * negligible (rotating it away would change the eigenvectors by less than
 * a rounding of the entries). */
#define PS_EPS2 (DBL_EPSILON * DBL_EPSILON)

/* Entry k of row i is a neighbour: another vertex with a non-zero weight
 * (Laplacian.internal_pattern in pysmooth/operator/laplacian.py). */
static inline int is_neighbour(const ps_operator *K, int64_t i, int64_t k)
{
    const double w = K->val != NULL ? K->val[k] : K->rowscale[i];
    return K->col[k] != i && w != 0.0;
}

/* One Jacobi rotation zeroing a[p][q] (p < q, r the third index) of the
 * symmetric a, accumulated into the columns p, q of v: t = tan of the
 * smaller angle, the root of t^2 + 2 theta t - 1 = 0 with theta =
 * (a_qq - a_pp) / (2 a_pq) of least magnitude, written so that nothing
 * overflows (h^2 + 4 a_pq^2 > 0: a_pq^2 did not underflow, see
 * least_axis). */
static inline void rotate(double a[3][3], double v[3][3], int p, int q, int r)
{
    const double apq = a[p][q], h = a[q][q] - a[p][p];
    const double t = (h >= 0.0 ? 2.0 : -2.0) * apq / (fabs(h) + sqrt(h * h + 4.0 * apq * apq));
    const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
    a[p][p] -= t * apq;
    a[q][q] += t * apq;
    a[p][q] = a[q][p] = 0.0;
    const double arp = a[r][p], arq = a[r][q];
    a[r][p] = a[p][r] = c * arp - s * arq;
    a[r][q] = a[q][r] = s * arp + c * arq;
    for (int j = 0; j < 3; j++) {
        const double vp = v[j][p], vq = v[j][q];
        v[j][p] = c * vp - s * vq;
        v[j][q] = s * vp + c * vq;
    }
}

/* u = v / norm, its sign making the largest-magnitude component (the
 * first of equal ones) positive.  The component is chosen after the
 * division: two magnitudes that differ in v can round to equal ones. */
static inline void signed_unit(const double v[3], double norm, double u[3])
{
    const double f = 1.0 / norm;
    for (int j = 0; j < 3; j++)
        u[j] = f * v[j];
    int big = 0;
    for (int j = 1; j < 3; j++)
        if (fabs(u[j]) > fabs(u[big]))
            big = j;
    if (u[big] < 0.0)
        for (int j = 0; j < 3; j++)
            u[j] = -u[j];
}

/* The unit eigenvector of the least eigenvalue of the symmetric a
 * (overwritten), into u: cyclic Jacobi rotations until every off-diagonal
 * entry is zero or negligible against its diagonal entries
 * (|a_pq| <= eps sqrt(|a_pp a_qq|), which keeps the eigenvectors accurate
 * to about eps times the norm over the gap); the sign makes the
 * largest-magnitude component (the first of equal ones) positive. */
static inline void least_axis(double a[3][3], double u[3])
{
    static const int pq[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};
    double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int sweep = 0; sweep < PS_JACOBI_SWEEPS; sweep++) {
        int rotated = 0;
        for (int m = 0; m < 3; m++) {
            const int p = pq[m][0], q = pq[m][1], r = pq[m][2];
            const double apq = a[p][q];
            if (apq == 0.0)
                continue;
            /* negligible (or its square underflows): zero */
            if (apq * apq <= PS_EPS2 * fabs(a[p][p]) * fabs(a[q][q])) {
                a[p][q] = a[q][p] = 0.0;
                continue;
            }
            rotate(a, v, p, q, r);
            rotated = 1;
        }
        if (!rotated)
            break;
    }
    int k = 0;
    if (a[1][1] < a[k][k])
        k = 1;
    if (a[2][2] < a[k][k])
        k = 2;
    const double axis[3] = {v[0][k], v[1][k], v[2][k]};
    signed_unit(axis, sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]), u);
}

/* The fast path of least_axis, for a least eigenvalue well apart from the
 * other two (a surface's covariance, the usual case): 1 with the axis in
 * u, 0 (u untouched) when it does not apply.
 *
 * The least eigenvalue l0 of the positive semi-definite a is the least root
 * of q(l) = l^3 - t l^2 + m l - det (t the trace, m the sum of the
 * principal 2 x 2 minors).  Left of l0 q is increasing and concave, so
 * Newton's steps from below rise monotonically to it, quadratically once
 * near; they start at det / m, below l0 and close to it when l0 is small
 * against l1 and l2.  The axis is then the null vector of b = a - l0 I:
 * the largest of the cross products of two of its rows.  An error e in l0 (rounding makes
 * it about eps t) turns the axis by about e / (l1 - l0), so the path is
 * taken only when the gap l1 - l0 (from the quadratic l0 leaves) is at
 * least t / 64: the axis is then accurate to about 64 eps, as Jacobi's.
 * Otherwise, and when the steps do not settle, least_axis rotates. */
static inline int least_axis_fast(double a[3][3], double u[3])
{
    const double t = a[0][0] + a[1][1] + a[2][2];
    if (!(t > 0.0))
        return 0;
    const double m01 = a[0][0] * a[1][1] - a[0][1] * a[0][1];
    const double m02 = a[0][0] * a[2][2] - a[0][2] * a[0][2];
    const double m12 = a[1][1] * a[2][2] - a[1][2] * a[1][2];
    const double m = m01 + m02 + m12;
    const double det = a[0][0] * m12 - a[0][1] * (a[0][1] * a[2][2] - a[0][2] * a[1][2]) +
                       a[0][2] * (a[0][1] * a[1][2] - a[0][2] * a[1][1]);
    if (!(m >= DBL_MIN)) /* rank one or zero (l0 = l1 = 0), or too small to tell */
        return 0;
    /* start from det / m = l0 / (1 + l0 / l1 + l0 / l2) <= l0 */
    double l = det > 0.0 ? det / m : 0.0;
    int settled = 0;
    for (int it = 0; it < 8; it++) {
        const double q = ((l - t) * l + m) * l - det;
        const double dq = (3.0 * l - 2.0 * t) * l + m;
        if (!(q < 0.0) || !(dq > 0.0)) { /* at the root (or rounding past it) */
            settled = 1;
            break;
        }
        const double step = q / dq;
        l -= step;
        if (-step <= DBL_EPSILON * t) {
            settled = 1;
            break;
        }
    }
    if (!settled)
        return 0;
    /* l1 l2 = m - l0 (l1 + l2), l1 + l2 = t - l0: l1 the smaller root */
    const double s = t - l, p = m - l * s, disc = s * s - 4.0 * p;
    const double l1 = 2.0 * p / (s + sqrt(disc > 0.0 ? disc : 0.0));
    if (!(l1 - l >= t / 64.0))
        return 0;
    const double b[3][3] = {{a[0][0] - l, a[0][1], a[0][2]},
                            {a[1][0], a[1][1] - l, a[1][2]},
                            {a[2][0], a[2][1], a[2][2] - l}};
    static const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    double best[3] = {0.0, 0.0, 0.0}, best2 = 0.0;
    for (int k = 0; k < 3; k++) {
        const double *x = b[pairs[k][0]], *y = b[pairs[k][1]];
        const double c[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2],
                             x[0] * y[1] - x[1] * y[0]};
        const double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        if (c2 > best2) {
            best2 = c2;
            best[0] = c[0];
            best[1] = c[1];
            best[2] = c[2];
        }
    }
    /* |b0 x b1|^2 + ... = (l1 - l0)^2 (l2 - l0)^2 in exact arithmetic: the
     * best holds at least a third of it */
    if (!(best2 >= DBL_MIN))
        return 0;
    signed_unit(best, sqrt(best2), u);
    return 1;
}

/* The normal of row i into u (3 values). */
static inline void row_normal(const ps_operator *K, int64_t i, const double *pts, double *u)
{
    const int64_t k0 = K->rowptr[i], k1 = K->rowptr[i + 1];
    const double *pi = pts + 3 * i;
    /* the largest magnitude of the row's points, to scale them by a power
     * of two (exact) so that no sum or square overflows or underflows */
    double big = fmax(fabs(pi[0]), fmax(fabs(pi[1]), fabs(pi[2])));
    int64_t cnt = 0;
    for (int64_t k = k0; k < k1; k++)
        if (is_neighbour(K, i, k)) {
            const double *pj = pts + 3 * (int64_t)K->col[k];
            big = fmax(big, fmax(fabs(pj[0]), fmax(fabs(pj[1]), fabs(pj[2]))));
            cnt++;
        }
    if (cnt < 2) {
        u[0] = 0.0;
        u[1] = 0.0;
        u[2] = 1.0;
        return;
    }
    /* sc = 2^-e, e the exponent of big clamped so that sc stays a normal
     * number: the scaled points are below 2^24 and not all below 2^-73 */
    int e = 0;
    if (big > 0.0)
        (void)frexp(big, &e);
    e = e < -1000 ? -1000 : e > 1000 ? 1000 : e;
    const double sc = ldexp(1.0, -e);
    /* the mean */
    double c[3] = {sc * pi[0], sc * pi[1], sc * pi[2]};
    for (int64_t k = k0; k < k1; k++)
        if (is_neighbour(K, i, k)) {
            const double *pj = pts + 3 * (int64_t)K->col[k];
            for (int j = 0; j < 3; j++)
                c[j] += sc * pj[j];
        }
    for (int j = 0; j < 3; j++)
        c[j] /= (double)(cnt + 1);
    /* the covariance of the centred (scaled) points */
    double d[3] = {sc * pi[0] - c[0], sc * pi[1] - c[1], sc * pi[2] - c[2]};
    double s00 = d[0] * d[0], s01 = d[0] * d[1], s02 = d[0] * d[2];
    double s11 = d[1] * d[1], s12 = d[1] * d[2], s22 = d[2] * d[2];
    for (int64_t k = k0; k < k1; k++)
        if (is_neighbour(K, i, k)) {
            const double *pj = pts + 3 * (int64_t)K->col[k];
            for (int j = 0; j < 3; j++)
                d[j] = sc * pj[j] - c[j];
            s00 += d[0] * d[0];
            s01 += d[0] * d[1];
            s02 += d[0] * d[2];
            s11 += d[1] * d[1];
            s12 += d[1] * d[2];
            s22 += d[2] * d[2];
        }
    double a[3][3] = {{s00, s01, s02}, {s01, s11, s12}, {s02, s12, s22}};
    if (!least_axis_fast(a, u))
        least_axis(a, u);
}

int ps_vertex_normals(const ps_operator *K, const double *points, double *normals)
{
    if (K == NULL || points == NULL || normals == NULL)
        return PS_ENULL;
    if (K->n < 0 || K->n > INT32_MAX)
        return PS_EINVAL;
    if (K->rowptr == NULL || K->diag == NULL || (K->val == NULL && K->rowscale == NULL))
        return PS_ENULL;
    const int64_t n = K->n;
    if (n > 0 && K->rowptr[n] > 0 && K->col == NULL)
        return PS_ENULL;
    if (!ps_fits2(n, 3, sizeof(double)))
        return PS_EINVAL;
    /* normals (written) apart from points and the arrays of K */
    const uint64_t bytes = (uint64_t)n * 3u * sizeof(double);
    ps_range w[1] = {{normals, bytes}}, r[5];
    const int nk = ps_operator_ranges(K, r);
    if (nk < 0)
        return PS_EINVAL;
    r[nk].p = points;
    r[nk].bytes = bytes;
    if (!ps_apart(w, 1, r, nk + 1))
        return PS_EINVAL;
    for (int64_t j = 0; j < 3 * n; j++)
        if (!isfinite(points[j]))
            return PS_ENONFINITE;
    const int T = ps_internal_parallel_threads(n);
    PS_PARALLEL_FOR(T)
    for (int64_t i = 0; i < n; i++)
        row_normal(K, i, points, normals + 3 * i);
    return PS_OK;
}
