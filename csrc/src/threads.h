/*
 * threads.h -- the thread counts of the library's parallel loops
 * (threads.c).  Not a public header; the functions are hidden from the
 * shared library's symbol table where the compiler allows it.
 */
#ifndef PS_THREADS_H
#define PS_THREADS_H

#include <stdint.h>

#if defined(__GNUC__) || defined(__clang__)
#define PS_INTERNAL __attribute__((visibility("hidden")))
#else
#define PS_INTERNAL
#endif

/* The threads a parallel loop over `rows` rows should use: 1 for
 * PS_PARALLEL_ROWS rows or fewer, else the calling thread's OpenMP count
 * when the stacks of the threads to start are available (1 otherwise). */
PS_INTERNAL int ps_internal_parallel_threads(int64_t rows);

/* `threads` (>= 1) when the stacks of threads - 1 new threads are
 * available, else 1. */
PS_INTERNAL int ps_internal_threads_affordable(int threads);

/* Before a for statement: the loop on T threads (serial for T = 1; without
 * OpenMP, a statement that only uses T). */
#ifdef _OPENMP
#define PS_PRAGMA(x) _Pragma(#x)
#define PS_PARALLEL_FOR(T) PS_PRAGMA(omp parallel for schedule(static) num_threads(T) if ((T) > 1))
#else
#define PS_PARALLEL_FOR(T) (void)(T);
#endif

#endif
