/*
 * checks.h -- argument checks the public functions share: the byte counts of
 * the caller's arrays (products of sizes that must not overflow) and
 * overlaps between buffers.  Not a public header.
 *
 * No object is larger than PTRDIFF_MAX bytes (pointer differences within
 * one must be representable; malloc refuses more), so an array whose byte
 * count exceeds that cannot exist: a function given such sizes returns
 * PS_EINVAL before any arithmetic on them can wrap.  Every check here is
 * O(1).
 */
#ifndef PS_CHECKS_H
#define PS_CHECKS_H

#include "pysmooth.h"

#include <stddef.h>
#include <stdint.h>

/* The largest byte count of one array. */
#define PS_MAX_BYTES \
    ((uint64_t)PTRDIFF_MAX < (uint64_t)SIZE_MAX ? (uint64_t)PTRDIFF_MAX : (uint64_t)SIZE_MAX)

/* 1 when a * b elements of elem bytes each (a, b >= 0, elem >= 1) fit in
 * one array; 0 for a negative count.  No intermediate product wraps. */
static inline int ps_fits2(int64_t a, int64_t b, uint64_t elem)
{
    if (a < 0 || b < 0)
        return 0;
    if (a == 0 || b == 0)
        return 1;
    const uint64_t most = PS_MAX_BYTES / elem; /* elements */
    return (uint64_t)a <= most && (uint64_t)b <= most / (uint64_t)a;
}

/* ps_fits2 for count elements. */
static inline int ps_fits(int64_t count, uint64_t elem)
{
    return ps_fits2(count, 1, elem);
}

/* ps_fits2 for a * b * c elements. */
static inline int ps_fits3(int64_t a, int64_t b, int64_t c, uint64_t elem)
{
    if (a < 0 || b < 0 || c < 0)
        return 0;
    if (a == 0 || b == 0 || c == 0)
        return 1;
    return ps_fits2(a, b, elem) && ps_fits2(a * b, c, elem);
}

/* 1 when the byte ranges [a, a + abytes) and [b, b + bbytes), given by
 * their addresses, share a byte (empty ranges share none). */
static inline int ps_overlap_at(uintptr_t a, uint64_t abytes, uintptr_t b, uint64_t bbytes)
{
    if (abytes == 0 || bbytes == 0)
        return 0;
    return a <= b ? (uint64_t)(b - a) < abytes : (uint64_t)(a - b) < bbytes;
}

/* ps_overlap_at for buffers (NULL is an empty range).  Addresses are
 * compared as integers, which is what every flat-memory platform does and
 * is not undefined for pointers into different objects. */
static inline int ps_overlap(const void *a, uint64_t abytes, const void *b, uint64_t bbytes)
{
    if (a == NULL || b == NULL)
        return 0;
    return ps_overlap_at((uintptr_t)a, abytes, (uintptr_t)b, bbytes);
}

/* A buffer as a byte range. */
typedef struct ps_range {
    const void *p;
    uint64_t bytes;
} ps_range;

/* 1 when each of the nw written ranges is apart from the other written
 * ones and from the nr read ones (read ranges may overlap each other). */
static inline int ps_apart(const ps_range *w, int nw, const ps_range *r, int nr)
{
    for (int i = 0; i < nw; i++) {
        for (int j = i + 1; j < nw; j++)
            if (ps_overlap(w[i].p, w[i].bytes, w[j].p, w[j].bytes))
                return 0;
        for (int k = 0; k < nr; k++)
            if (ps_overlap(w[i].p, w[i].bytes, r[k].p, r[k].bytes))
                return 0;
    }
    return 1;
}

/* The byte ranges of the arrays of K a kernel reads into r (rowptr, col,
 * val or rowscale, diag) and their count; -1 when the entry count
 * rowptr[n] is negative or cannot fit in memory.  K->rowptr is not NULL,
 * 0 <= K->n <= INT32_MAX. */
static inline int ps_operator_ranges(const ps_operator *K, ps_range *r)
{
    const int64_t n = K->n, nnz = K->rowptr[n];
    if (nnz < 0 || !ps_fits(nnz, sizeof(double)))
        return -1;
    r[0].p = K->rowptr;
    r[0].bytes = (uint64_t)(n + 1) * sizeof(int64_t);
    r[1].p = K->col;
    r[1].bytes = (uint64_t)nnz * sizeof(int32_t);
    r[2].p = K->val != NULL ? (const void *)K->val : (const void *)K->rowscale;
    r[2].bytes = K->val != NULL ? (uint64_t)nnz * sizeof(double) : (uint64_t)n * sizeof(double);
    r[3].p = K->diag;
    r[3].bytes = (uint64_t)n * sizeof(double);
    return 4;
}

#endif
