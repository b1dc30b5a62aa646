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
    const double norm = sqrt(v[0][k] * v[0][k] + v[1][k] * v[1][k] + v[2][k] * v[2][k]);
    int big = 0;
    for (int j = 1; j < 3; j++)
        if (fabs(v[j][k]) > fabs(v[big][k]))
            big = j;
    const double f = (v[big][k] < 0.0 ? -1.0 : 1.0) / norm;
    for (int j = 0; j < 3; j++)
        u[j] = f * v[j][k];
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
