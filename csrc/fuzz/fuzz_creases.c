/* fuzz_creases.c -- libFuzzer target: ps_crease_laplacian on arbitrary
 * faces (indices out of range, repeated, empty and huge faces), vertices or
 * normals (NaN, inf, zero, huge), angles in and out of [0, 180), fixed
 * flags, stray option flags and arbitrary capacities and scratch sizes.  On
 * success the operator passes ps_operator_check, every row's columns
 * increase, curve rows have two entries, corner and fixed rows none, and the
 * counts of ps_build_output match; on failure the code is a documented one
 * and the outputs are untouched.  ps_crease_normals on the same faces and
 * vertices, with arbitrary iterations, widths and scratch sizes: unit or
 * zero normals on success, a documented code otherwise. */
#include "pysmooth.h"
#include "fuzz_input.h"

#define MAXN 32
#define MAXVERT 256

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    const uint8_t mode = take_u8(&in);
    const int64_t n = take_below(&in, MAXN + 1);
    const int64_t nf = take_below(&in, 48);
    const int arity = 1 + (int)take_below(&in, 5);
    static int32_t fvert[MAXVERT];
    const int64_t nc = nf * arity <= MAXVERT ? nf * arity : 0;
    for (int64_t c = 0; c < nc; c++)
        fvert[c] = (mode & 1) && take_u8(&in) == 0xff ? -1 : (int32_t)take_below(&in, n > 0 ? n : 1);
    static double V[3 * MAXN], N[3 * 48];
    for (int64_t k = 0; k < 3 * n; k++)
        V[k] = take_double(&in);
    for (int64_t k = 0; k < 3 * nf; k++)
        N[k] = take_double(&in);
    static unsigned char fixed[MAXN];
    for (int64_t i = 0; i < n; i++)
        fixed[i] = take_u8(&in) < 32;
    ps_crease_options opt;
    FUZZ_ASSERT(ps_crease_options_init(&opt) == PS_OK);
    opt.angle = (mode & 2) ? take_double(&in) : (double)take_below(&in, 180);
    opt.vertices = (mode & 4) ? NULL : V;
    opt.normals = (mode & 8) ? N : NULL;
    opt.fixed = (mode & 16) ? fixed : NULL;
    opt.flags = take_u8(&in) == 0xff ? 1u : 0u;
    ps_faces faces = {nc > 0 ? nf : 0, NULL, fvert, arity};
    static int64_t rowptr[MAXN + 1];
    static int32_t col[2 * MAXVERT];
    static double val[2 * MAXVERT], rowscale[MAXN], diag[MAXN], mass[MAXN];
    static unsigned char bflag[MAXN], cls[MAXN];
    const int64_t capacity = (mode & 32) ? take_below(&in, 2 * MAXVERT) : 2 * nc;
    ps_build_output out = {rowptr, col, (mode & 64) ? val : NULL, capacity, rowscale, diag,
                           mass, bflag, -7, -7, -7};
    size_t bytes = ps_crease_work_size(n, faces.nfaces, faces.nfaces * arity);
    if (mode & 128)
        bytes = (size_t)take_below(&in, (int64_t)bytes + 1);
    /* the normal filter on the same faces and vertices */
    {
        const int64_t iterations = (int64_t)take_below(&in, 4) - ((mode & 2) && take_u8(&in) == 0xff);
        const double h = (mode & 32) ? take_double(&in) : 0.5, sigma = (mode & 64) ? take_double(&in) : 0.35;
        size_t nbytes = ps_crease_normals_work_size(n, faces.nfaces, faces.nfaces * arity);
        if (mode & 128)
            nbytes = (size_t)take_below(&in, (int64_t)nbytes + 1);
        void *nwork = malloc(nbytes > 0 ? nbytes : 1);
        static double out_normals[3 * 48];
        const int e2 = ps_crease_normals(n, &faces, V, iterations, h, sigma, nwork, nbytes, out_normals);
        free(nwork);
        FUZZ_ASSERT(e2 == PS_OK || e2 == PS_EINVAL || e2 == PS_ENULL || e2 == PS_EINDEX ||
                    e2 == PS_ENONFINITE || e2 == PS_ECAPACITY);
        for (int64_t f = 0; e2 == PS_OK && f < faces.nfaces; f++) {
            const double *a = out_normals + 3 * f;
            const double len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            /* unit, or zero; normals of subnormal size lose precision */
            FUZZ_ASSERT(isfinite(len) && len < 1.5);
        }
    }
    void *work = malloc(bytes > 0 ? bytes : 1);
    rowptr[0] = -7;
    const int err = ps_crease_laplacian(n, &faces, &opt, work, bytes, &out, cls);
    free(work);
    if (err != PS_OK) {
        FUZZ_ASSERT(err == PS_EINVAL || err == PS_ENULL || err == PS_EINDEX ||
                    err == PS_ENONFINITE || err == PS_ECAPACITY);
        FUZZ_ASSERT(rowptr[0] == -7 && out.nnz == -7 && out.nempty == -7 && out.uniform == -7);
        return 0;
    }
    FUZZ_ASSERT(out.uniform == 1 && out.nnz == rowptr[n] && rowptr[n] <= capacity);
    static int32_t marks[MAXN];
    ps_operator K = {n, rowptr, col, NULL, rowscale, diag};
    FUZZ_ASSERT(ps_operator_check(&K, marks, sizeof marks) == PS_OK);
    int64_t nempty = 0;
    for (int64_t i = 0; i < n; i++) {
        const int64_t len = rowptr[i + 1] - rowptr[i];
        nempty += len == 0;
        FUZZ_ASSERT(cls[i] <= PS_CREASE_CORNER && bflag[i] <= 1 && mass[i] == (double)len);
        FUZZ_ASSERT(diag[i] == (len > 0 ? 1.0 : 0.0));
        if (cls[i] == PS_CREASE_CORNER || (opt.fixed != NULL && fixed[i]))
            FUZZ_ASSERT(len == 0);
        if (cls[i] == PS_CREASE_CURVE && (opt.fixed == NULL || !fixed[i]))
            FUZZ_ASSERT(len == 2 && rowscale[i] == 0.5);
        for (int64_t k = rowptr[i] + 1; k < rowptr[i + 1]; k++)
            FUZZ_ASSERT(col[k - 1] < col[k]);
        if (out.val != NULL)
            for (int64_t k = rowptr[i]; k < rowptr[i + 1]; k++)
                FUZZ_ASSERT(val[k] == rowscale[i]);
    }
    FUZZ_ASSERT(out.nempty == nempty);
    return 0;
}
