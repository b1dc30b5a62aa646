/*
 * threads.c -- how many threads a parallel loop of the library may use.
 *
 * OpenMP gives a program no way to hear that it could not start a thread:
 * libgomp prints "libgomp: Thread creation failed" and exits the process
 * when pthread_create fails, which under an address-space limit (ulimit -v,
 * prlimit --as) or strict overcommit happens as soon as the memory left is
 * less than a thread's stack (8 MB by default), though every buffer the
 * call needs is already allocated.  So before a parallel loop the library
 * asks the system for the stacks of the threads it is about to use (an
 * mmap of that size, as pthread_create makes, released at once) and runs
 * the loop on one thread when it cannot have them: the same result bit for
 * bit (every loop is), a little slower, instead of the process's end.
 *
 * The probe counts only the stacks (the dominant need: the team and the
 * thread-local data libgomp allocates are small) and memory taken by
 * another thread between the probe and the loop can still run out, so this
 * narrows the window rather than closing it; without OpenMP, or off POSIX,
 * it is not compiled and every count is 1 (or omp_get_max_threads()).
 */
#if defined(_OPENMP) && (defined(__unix__) || defined(__APPLE__))
#define _DEFAULT_SOURCE 1 /* MAP_ANONYMOUS under -std=c99 (glibc, musl) */
#define _DARWIN_C_SOURCE 1
#include <pthread.h>
#include <sys/mman.h>
#define PS_PROBE_STACKS 1
#ifndef MAP_ANONYMOUS
#define MAP_ANONYMOUS MAP_ANON
#endif
#endif

#include "pysmooth.h"
#include "threads.h"

#include <stdlib.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#ifdef PS_PROBE_STACKS
/* Room for a thread's guard page(s) and its share of libgomp's own data. */
#define PS_STACK_SLACK ((size_t)1 << 16)

/* The stack libgomp gives a new thread: OMP_STACKSIZE (or GOMP_STACKSIZE)
 * when set, "<number>[B|K|M|G]" with K the default unit, else the pthread
 * default (from RLIMIT_STACK, 8 MB on most systems). */
static size_t worker_stack_bytes(void)
{
    const char *s = getenv("OMP_STACKSIZE");
    if (s == NULL)
        s = getenv("GOMP_STACKSIZE");
    if (s != NULL) {
        char *end;
        const unsigned long long v = strtoull(s, &end, 10);
        while (*end == ' ' || *end == '\t')
            end++;
        unsigned shift = 10;
        switch (*end) {
        case 'b': case 'B': shift = 0; end++; break;
        case 'k': case 'K': shift = 10; end++; break;
        case 'm': case 'M': shift = 20; end++; break;
        case 'g': case 'G': shift = 30; end++; break;
        default: break;
        }
        while (*end == ' ' || *end == '\t')
            end++;
        if (end != s && *end == '\0' && v > 0 && v <= (SIZE_MAX >> shift) >> 1)
            return (size_t)v << shift;
    }
    size_t size = 0;
    pthread_attr_t attr;
    if (pthread_attr_init(&attr) == 0) {
        if (pthread_attr_getstacksize(&attr, &size) != 0)
            size = 0;
        pthread_attr_destroy(&attr);
    }
    return size > 0 ? size : (size_t)8 << 20;
}

/* Whether the address space has room for `extra` more thread stacks. */
static int stacks_available(int extra)
{
    const size_t one = worker_stack_bytes() + PS_STACK_SLACK;
    if ((size_t)extra > SIZE_MAX / 2 / one)
        return 0;
    const size_t bytes = (size_t)extra * one;
    void *p = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
        return 0;
    munmap(p, bytes);
    return 1;
}
#endif

int ps_internal_threads_affordable(int threads)
{
#ifdef PS_PROBE_STACKS
    /* a team of `threads` needs threads - 1 new ones at most (the calling
     * thread is one; libgomp may already have the others, and then the
     * probe only costs two system calls) */
    if (threads > 1 && !stacks_available(threads - 1))
        return 1;
#endif
    return threads < 1 ? 1 : threads;
}

int ps_internal_parallel_threads(int64_t rows)
{
#ifdef _OPENMP
    if (rows <= PS_PARALLEL_ROWS)
        return 1;
    return ps_internal_threads_affordable(omp_get_max_threads());
#else
    (void)rows;
    return 1;
#endif
}
