/* fuzz_operator.c -- libFuzzer target: ps_laplacian_from_faces and
 * ps_laplacian_from_edges on arbitrary face / edge arrays (indices out of
 * range, negative, repeated; empty, huge and degenerate faces; NaN / inf /
 * coincident vertices; fixed flags; every weight and boundary rule; stray
 * option flags), with arbitrary capacities.  On success the operator must
 * satisfy the documented invariants and the counts of ps_build_output must
 * match it; on failure the code must be one of the documented ones and the
 * counts untouched.  Then ps_operator_check on the operator with one entry
 * changed must agree with a plain quadratic check.  Documented conditions
 * broken on purpose: a decreasing fstart (PS_EINVAL from the entry bound and
 * the builder), a capacity beyond memory, outputs overlapping each other,
 * the scratch or the faces (PS_EINVAL, nothing written). */
#include "pysmooth.h"
#include "fuzz_input.h"

#include <float.h>

#define MAXN 48
#define MAXVERT 512

static int32_t marks[MAXN];

/* What ps_operator_check must return, found the slow way: rows first, then
 * the entries in order, each compared with the earlier ones of its row. */
static int plain_check(const ps_operator *K)
{
    if (K->rowptr[0] != 0)
        return PS_EINVAL;
    for (int64_t i = 0; i < K->n; i++) {
        if (K->rowptr[i + 1] < K->rowptr[i])
            return PS_EINVAL;
        if (!isfinite(K->diag[i]))
            return PS_ENONFINITE;
        if (K->val == NULL && !isfinite(K->rowscale[i]))
            return PS_ENONFINITE;
    }
    for (int64_t i = 0; i < K->n; i++)
        for (int64_t k = K->rowptr[i]; k < K->rowptr[i + 1]; k++) {
            if (K->col[k] < 0 || K->col[k] >= K->n)
                return PS_EINDEX;
            if (K->val != NULL && !isfinite(K->val[k]))
                return PS_ENONFINITE;
            if (K->col[k] == i)
                return PS_EINVAL;
            for (int64_t l = K->rowptr[i]; l < k; l++)
                if (K->col[l] == K->col[k])
                    return PS_EINVAL;
        }
    return PS_OK;
}

static void check_operator(int64_t n, const int64_t *rowptr, const int32_t *col,
                           const double *val, const double *rowscale, const double *diag,
                           const double *mass, const unsigned char *bflag,
                           const ps_build_output *out, int weights, int boundary)
{
    const int uniform = out->uniform;
    FUZZ_ASSERT(rowptr[0] == 0 && rowptr[n] <= out->capacity && out->nnz == rowptr[n]);
    int64_t nempty = 0;
    for (int64_t i = 0; i < n; i++)
        nempty += rowptr[i + 1] == rowptr[i];
    FUZZ_ASSERT(out->nempty == nempty);
    ps_operator K = {n, rowptr, col, uniform ? NULL : val, rowscale, diag};
    FUZZ_ASSERT(ps_operator_check(&K, marks, sizeof marks) == PS_OK);
    ps_operator Kv = {n, rowptr, col, val, rowscale, diag};
    FUZZ_ASSERT(ps_operator_check(&Kv, marks, sizeof marks) == PS_OK);
    for (int64_t i = 0; i < n; i++) {
        FUZZ_ASSERT(rowptr[i + 1] >= rowptr[i]);
        FUZZ_ASSERT(bflag[i] <= 1);
        FUZZ_ASSERT(isfinite(diag[i]) && isfinite(rowscale[i]) && isfinite(mass[i]));
        double sum = 0.0, sumabs = 0.0;
        for (int64_t k = rowptr[i]; k < rowptr[i + 1]; k++) {
            FUZZ_ASSERT(col[k] != i);
            for (int64_t l = rowptr[i]; l < k; l++)
                FUZZ_ASSERT(col[l] != col[k]); /* distinct */
            FUZZ_ASSERT(isfinite(val[k]));
            if (uniform)
                FUZZ_ASSERT(val[k] == rowscale[i]);
            sum += val[k];
            sumabs += fabs(val[k]);
        }
        if (rowptr[i + 1] == rowptr[i]) {
            FUZZ_ASSERT(diag[i] == 0.0);
        } else {
            /* K 1 = 0: the diagonal is the sum of the row's weights, up to
             * the rounding of normalising and of summing here (which grows
             * with the absolute sum when cotangent weights cancel); rows
             * that cancel to 1e-6 are rejected, so that sum stays < 1e6 */
            const double len = (double)(rowptr[i + 1] - rowptr[i]);
            FUZZ_ASSERT(fabs(diag[i] - sum) <= 1e-9 * (1.0 + fabs(diag[i])) +
                                                   4.0 * (len + 1.0) * DBL_EPSILON * sumabs);
            FUZZ_ASSERT(sumabs <= 1e6 * (1.0 + 1e-9) * fabs(diag[i]));
            if (boundary != PS_BOUNDARY_MESHLAB || !bflag[i])
                FUZZ_ASSERT(diag[i] == 1.0);
            if (weights != PS_WEIGHTS_COTANGENT)
                for (int64_t k = rowptr[i]; k < rowptr[i + 1]; k++)
                    FUZZ_ASSERT(val[k] >= 0.0);
        }
    }
}

static int documented(int err)
{
    return err == PS_OK || err == PS_EINVAL || err == PS_ENULL || err == PS_EINDEX ||
           err == PS_ENONFINITE || err == PS_ECAPACITY || err == PS_ENOTTRI ||
           err == PS_EDEGENERATE;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    const uint8_t mode = take_u8(&in);
    const int use_edges = mode & 1;
    /* out-of-range rule codes now and then */
    int weights = (mode >> 1) % 4 == 3 ? (int)(int8_t)take_u8(&in) : (mode >> 1) % 4;
    int boundary = (mode >> 3) % 4 == 3 ? (int)(int8_t)take_u8(&in) : (mode >> 3) % 4;
    const int with_fixed = (mode >> 5) & 1, with_outputs = !((mode >> 6) & 1);
    const int same_size = (mode >> 7) & 1; /* every face as large as the first */
    const int64_t n = take_below(&in, MAXN + 1);
    const unsigned int flags = take_u8(&in) == 0xff ? 1u << take_below(&in, 32) : 0u;

    static double v[3 * MAXN];
    for (int64_t k = 0; k < 3 * n; k++)
        v[k] = take_double(&in);
    /* coincident vertices are common in real data */
    if (n >= 2 && (take_u8(&in) & 3) == 0)
        memcpy(v + 3, v, 3 * sizeof(double));
    unsigned char fixed[MAXN];
    for (int64_t i = 0; i < n; i++)
        fixed[i] = (unsigned char)(with_fixed && (take_u8(&in) & 7) == 0);

    /* indices: mostly valid, sometimes -1, n or an extreme value */
    static int32_t idx[MAXVERT];
    static int64_t fstart[MAXVERT + 1];
    int64_t nidx = 0, nfaces = 0;
    const int64_t want = take_below(&in, MAXVERT);
    fstart[0] = 0;
    int64_t first_size = -1;
    while (nidx < want && nfaces < MAXVERT) {
        int64_t m = use_edges ? 2 : take_below(&in, 7); /* faces of 0..6 vertices */
        if (same_size && first_size >= 0)
            m = first_size;
        first_size = m;
        if (nidx + m > MAXVERT)
            break;
        for (int64_t k = 0; k < m; k++) {
            uint8_t t = take_u8(&in);
            int32_t x;
            if (t < 240 || n == 0)
                x = n > 0 ? (int32_t)(t % n) : (int32_t)t - 120;
            else if (t < 246)
                x = (int32_t)n;
            else if (t < 252)
                x = -1;
            else
                x = t % 2 ? INT32_MAX : INT32_MIN;
            idx[nidx++] = x;
        }
        fstart[++nfaces] = nidx;
    }

    int64_t cap;
    ps_faces faces = {nfaces, fstart, idx, 0};
    if (use_edges) {
        cap = 2 * (nidx / 2);
    } else {
        int err = ps_faces_entry_bound(&faces, &cap);
        FUZZ_ASSERT(err == PS_OK && cap == 2 * nidx);
    }
    /* a decreasing fstart: refused by the bound and by the builder */
    const uint8_t squeeze = take_u8(&in);
    if ((squeeze & 15) == 2 && !use_edges && nfaces >= 2) {
        const int64_t f = 1 + take_below(&in, nfaces - 1);
        const int64_t keep = fstart[f];
        fstart[f] = fstart[f + 1] + 1 + take_below(&in, 4); /* face f - 1 grows, f shrinks below 0 */
        int64_t b = -7;
        FUZZ_ASSERT(ps_faces_entry_bound(&faces, &b) == PS_EINVAL && b == -7);
        static int64_t rp[MAXN + 1];
        static int32_t cc[2 * MAXVERT + 1];
        static double vv[2 * MAXVERT + 1], rs[MAXN], dg[MAXN];
        static unsigned char wk[8 * MAXN * 12 + MAXN * 8];
        ps_build_output o = {rp, cc, vv, 2 * MAXVERT, rs, dg, NULL, NULL, -1, -1, -1};
        const int err = ps_laplacian_from_faces(n, &faces, NULL, wk, sizeof wk, &o);
        FUZZ_ASSERT(err == PS_EINVAL && o.nnz == -1);
        fstart[f] = keep;
    }
    /* sometimes a capacity or scratch buffer that is too small, or a
     * capacity no array can have */
    if ((squeeze & 15) == 0 && cap > 0)
        cap -= 1 + (int64_t)(squeeze >> 4) % cap;
    static int64_t rowptr[MAXN + 1];
    static int32_t col[2 * MAXVERT + 1];
    static double val[2 * MAXVERT + 1], rowscale[MAXN], diag[MAXN], mass[MAXN];
    static unsigned char bflag[MAXN];
    /* the scratch of up to 8 build threads: T n (int64 + int32) + n int64 */
    static unsigned char work[8 * MAXN * 12 + MAXN * 8];
    size_t wsize = ps_laplacian_work_size(n);
    FUZZ_ASSERT(wsize <= sizeof work);
    if ((squeeze & 15) == 1 && wsize > 0)
        wsize--;
    const int huge_cap = (squeeze & 15) == 3;
    if (huge_cap)
        cap = (int64_t)(PTRDIFF_MAX / 8) + 1 + take_below(&in, 1000);
    ps_build_options opt = {weights, boundary, v, with_fixed ? fixed : NULL, flags};
    ps_build_options dflt;
    FUZZ_ASSERT(ps_build_options_init(&dflt) == PS_OK && ps_build_options_init(NULL) == PS_ENULL);
    FUZZ_ASSERT(dflt.weights == 0 && dflt.boundary == 0 && dflt.vertices == NULL &&
                dflt.fixed == NULL && dflt.flags == 0);
    ps_build_output out = {rowptr, col, val, cap, rowscale, diag, with_outputs ? mass : NULL,
                           with_outputs ? bflag : NULL, -1, -1, -1};
    int err;
    if (use_edges)
        err = ps_laplacian_from_edges(n, nidx / 2, nidx ? idx : NULL, &opt, work, wsize, &out);
    else
        err = ps_laplacian_from_faces(n, &faces, &opt, work, wsize, &out);
    FUZZ_ASSERT(documented(err));
    if (flags != 0 || huge_cap)
        FUZZ_ASSERT(err == PS_EINVAL);
    if (err != PS_OK)
        FUZZ_ASSERT(out.nnz == -1 && out.nempty == -1 && out.uniform == -1);
    if (err == PS_OK && with_outputs) {
        FUZZ_ASSERT(out.uniform == 0 || out.uniform == 1);
        check_operator(n, rowptr, col, val, rowscale, diag, mass, bflag, &out, weights,
                       boundary);
        /* deterministic: a second build gives the same bits; faces of one
         * size are given the second time by their arity, without offsets */
        int64_t arity = nfaces > 0 ? fstart[1] : 0;
        for (int64_t f = 1; f < nfaces; f++)
            if (fstart[f + 1] - fstart[f] != arity)
                arity = 0;
        ps_faces by_arity = {nfaces, NULL, idx, arity};
        const ps_faces *again = arity >= 1 ? &by_arity : &faces;
        static int64_t rowptr2[MAXN + 1];
        static int32_t col2[2 * MAXVERT + 1];
        static double val2[2 * MAXVERT + 1], rs2[MAXN], diag2[MAXN];
        ps_build_output out2 = {rowptr2, col2, val2, cap, rs2, diag2, NULL, NULL, -1, -1, -1};
        int err2 = use_edges
            ? ps_laplacian_from_edges(n, nidx / 2, nidx ? idx : NULL, &opt, work, wsize, &out2)
            : ps_laplacian_from_faces(n, again, &opt, work, wsize, &out2);
        FUZZ_ASSERT(err2 == PS_OK);
        FUZZ_ASSERT(out2.nnz == out.nnz && out2.nempty == out.nempty &&
                    out2.uniform == out.uniform);
        FUZZ_ASSERT(memcmp(rowptr, rowptr2, (size_t)(n + 1) * sizeof(int64_t)) == 0);
        FUZZ_ASSERT(memcmp(col, col2, (size_t)rowptr[n] * sizeof(int32_t)) == 0);
        FUZZ_ASSERT(memcmp(val, val2, (size_t)rowptr[n] * sizeof(double)) == 0);
        FUZZ_ASSERT(memcmp(diag, diag2, (size_t)n * sizeof(double)) == 0);

        /* the same build with two outputs, an output and the scratch, or
         * an output and the faces in one buffer: refused, nothing written */
        const uint8_t clash = take_u8(&in) % 3;
        int64_t entries = use_edges ? nidx / 2 * 2 : cap;
        memset(rowptr2, 0xA5, sizeof rowptr2);
        ps_build_output out3 = {rowptr2, col2, val2, cap, rs2, diag2, NULL, NULL, -1, -1, -1};
        int expect_clash = 0;
        if (clash == 0 && n > 0) {
            out3.diag = rs2; /* rowscale and diag */
            expect_clash = 1;
        } else if (clash == 1 && n > 0 && wsize > 0) {
            out3.rowscale = (double *)(void *)work; /* rowscale in the scratch */
            expect_clash = 1;
        } else if (clash == 2 && entries > 0 && nidx > 0 && cap > 0) {
            out3.col = idx; /* col over the indices it reads */
            expect_clash = 1;
        }
        if (expect_clash) {
            int32_t keep[MAXVERT];
            memcpy(keep, idx, sizeof(int32_t) * (size_t)nidx);
            const int err3 = use_edges
                ? ps_laplacian_from_edges(n, nidx / 2, idx, &opt, work, wsize, &out3)
                : ps_laplacian_from_faces(n, &faces, &opt, work, wsize, &out3);
            FUZZ_ASSERT(err3 == PS_EINVAL && out3.nnz == -1);
            FUZZ_ASSERT(rowptr2[0] == (int64_t)0xA5A5A5A5A5A5A5A5);
            FUZZ_ASSERT(memcmp(keep, idx, sizeof(int32_t) * (size_t)nidx) == 0);
        }

        /* one entry changed (a column anywhere in -1 .. n, or a weight
         * made NaN): ps_operator_check finds what the plain check finds */
        if (rowptr[n] > 0) {
            const int64_t k = take_below(&in, rowptr[n]);
            const uint8_t what = take_u8(&in);
            const int32_t old_col = col[k];
            const double old_val = val[k];
            if (what < 200)
                col[k] = (int32_t)take_below(&in, n + 2) - 1;
            else
                val[k] = NAN;
            ps_operator M = {n, rowptr, col, val, rowscale, diag};
            FUZZ_ASSERT(ps_operator_check(&M, marks, sizeof marks) == plain_check(&M));
            if (n > 0)
                FUZZ_ASSERT(ps_operator_check(&M, marks, ps_operator_check_work_size(n) - 1)
                            == PS_ECAPACITY);
            col[k] = old_col;
            val[k] = old_val;
        }
    }
    return 0;
}
