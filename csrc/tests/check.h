/* check.h -- a tiny test harness for the C unit tests: CHECK(cond) records a
 * pass or a failure with its line; check_summary() prints
 * "C tests: N passed, N failed" and gives the exit status. */
#ifndef PS_CHECK_H
#define PS_CHECK_H

#include <math.h>
#include <stdio.h>

typedef struct check_state { int passed, failed; } check_state;

#define CHECK(st, cond)                                                       \
    do {                                                                      \
        if (cond) {                                                           \
            (st)->passed++;                                                   \
        } else {                                                              \
            (st)->failed++;                                                   \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__,  \
                    #cond);                                                   \
        }                                                                     \
    } while (0)

#define CHECK_CLOSE(st, a, b, tol) CHECK(st, fabs((double)(a) - (double)(b)) <= (tol))

static int check_summary(const check_state *st, const char *name)
{
    printf("%s: %d passed, %d failed\n", name, st->passed, st->failed);
    return st->failed == 0 ? 0 : 1;
}

#endif
