/* test_thread_limit.c -- the library's parallel loops under an address-space
 * limit that leaves no room for a second thread's stack.  libgomp exits the
 * process ("libgomp: Thread creation failed") when it cannot start a
 * thread; the library now checks that the stacks can be had and otherwise
 * runs the loop on one thread (src/threads.c), with the same bits.
 *
 * A child process builds a 530k-vertex path graph and computes every
 * kernel's result on one thread, then asks for two threads, limits its
 * address space (RLIMIT_AS) to what it already uses plus 1 MB, and runs the
 * builder and the kernels again: they must succeed and give the same bits.
 * Linux only (the limit is set from /proc/self/statm), with a library built
 * with OpenMP, and not under valgrind. */
#if defined(__linux__)
#define _DEFAULT_SOURCE 1
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#include "pysmooth.h"
#include "check.h"

#include <stdlib.h>
#include <string.h>

#if defined(__linux__)
#define N ((int64_t)(1 << 19) + 1000) /* rows and 2^20 + half-edges: every loop may go parallel */

static void say(const char *s)
{
    ssize_t r = write(2, s, strlen(s));
    (void)r;
}

#define MUST(cond)                                                                         \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            say("test_thread_limit child: failed: " #cond "\n");                           \
            _exit(2);                                                                      \
        }                                                                                  \
    } while (0)

/* Bytes of address space the process uses now. */
static size_t vm_size(void)
{
    char buf[128];
    FILE *f = fopen("/proc/self/statm", "r");
    if (f == NULL)
        return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return (size_t)strtoull(buf, NULL, 10) * (size_t)sysconf(_SC_PAGESIZE);
}

typedef struct outputs {
    int64_t *rowptr;
    int32_t *col;
    double *val, *rs, *diag;
} outputs;

static int alloc_outputs(outputs *o)
{
    o->rowptr = malloc(sizeof(int64_t) * (size_t)(N + 1));
    o->col = malloc(sizeof(int32_t) * (size_t)(2 * N));
    o->val = malloc(sizeof(double) * (size_t)(2 * N));
    o->rs = malloc(sizeof(double) * (size_t)N);
    o->diag = malloc(sizeof(double) * (size_t)N);
    return o->rowptr && o->col && o->val && o->rs && o->diag;
}

static int same(const outputs *a, const outputs *b, int64_t nnz)
{
    return memcmp(a->rowptr, b->rowptr, sizeof(int64_t) * (size_t)(N + 1)) == 0 &&
           memcmp(a->col, b->col, sizeof(int32_t) * (size_t)nnz) == 0 &&
           memcmp(a->rs, b->rs, sizeof(double) * (size_t)N) == 0 &&
           memcmp(a->diag, b->diag, sizeof(double) * (size_t)N) == 0;
}

static void child(void)
{
    const int64_t ne = N - 1;
    int32_t *e = malloc(sizeof(int32_t) * (size_t)(2 * ne));
    double *x = malloc(sizeof(double) * (size_t)(3 * N)), *y1 = malloc(sizeof(double) * (size_t)(3 * N));
    double *y2 = malloc(sizeof(double) * (size_t)(3 * N)), *w = malloc(sizeof(double) * (size_t)(6 * N));
    int32_t *order = malloc(sizeof(int32_t) * (size_t)N), *inverse = malloc(sizeof(int32_t) * (size_t)N);
    const size_t ws = ps_laplacian_work_size(N) > ps_moment_work_size(N, 3)
                          ? ps_laplacian_work_size(N) : ps_moment_work_size(N, 3);
    void *bw = malloc(ws);
    outputs o1, o2, p1, p2;
    double *lz = malloc(sizeof(double) * (size_t)(2 * N)); /* a Lanczos step's r_next, z_next */
    double *nv = malloc(sizeof(double) * (size_t)(3 * N)); /* vertex normals */
    MUST(e && x && y1 && y2 && w && lz && nv && order && inverse && bw);
    MUST(alloc_outputs(&o1) && alloc_outputs(&o2) && alloc_outputs(&p1) && alloc_outputs(&p2));
    for (int64_t k = 0; k < ne; k++) { /* a path, numbered in a scattered order */
        e[2 * k] = (int32_t)((k * 7919) % N);
        e[2 * k + 1] = (int32_t)(((k + 1) * 7919) % N);
    }
    for (int64_t k = 0; k < 3 * N; k++)
        x[k] = (double)(k % 101) - 50.0;
    double dots1[6], dots2[6];
    const double c[4] = {0.4, 0.3, 0.2, 0.1}, s[2] = {0.5, -0.53};

    /* references on one thread: no thread is created */
    MUST(ps_set_num_threads(1) == PS_OK);
    ps_build_output out1 = {o1.rowptr, o1.col, o1.val, 2 * ne, o1.rs, o1.diag, NULL, NULL, 0, 0, 0};
    MUST(ps_laplacian_from_edges(N, ne, e, NULL, bw, ws, &out1) == PS_OK);
    ps_operator K = {N, o1.rowptr, o1.col, NULL, o1.rs, o1.diag};
    MUST(ps_filter_chebyshev(&K, 3, 3, c, 1.0, x, y1, w, NULL, NULL, 0) == PS_OK);
    MUST(ps_filter_product(&K, 3, 2, s, y1, y1, w, NULL, NULL, 0) == PS_OK);
    memcpy(w, x, sizeof(double) * (size_t)(3 * N)); /* t0 of a moment step */
    MUST(ps_chebyshev_moment_step(&K, 3, 0.5, x, w, NULL, dots1, bw, ws) == PS_OK);
    const double lc[3] = {0.5, -0.25, 0.125};
    double ld1[2], ld2[2];
    MUST(ps_lanczos_step(&K, NULL, lc, x, x + N, x + 2 * N, lz, lz + N, ld1, bw, ws) == PS_OK);
    MUST(ps_vertex_normals(&K, x, nv) == PS_OK);
    MUST(ps_operator_bfs_renumber(&K, order, inverse, p1.rowptr, p1.col, NULL, p1.rs,
                                  p1.diag) == PS_OK);

    /* two threads, and no room for a second stack */
    MUST(ps_set_num_threads(2) == PS_OK);
    const size_t used = vm_size();
    MUST(used > 0);
    struct rlimit lim = {used + ((size_t)1 << 20), used + ((size_t)1 << 20)};
    MUST(setrlimit(RLIMIT_AS, &lim) == 0);
    ps_build_output out2 = {o2.rowptr, o2.col, o2.val, 2 * ne, o2.rs, o2.diag, NULL, NULL, 0, 0, 0};
    MUST(ps_laplacian_from_edges(N, ne, e, NULL, bw, ws, &out2) == PS_OK);
    MUST(out2.nnz == out1.nnz && same(&o1, &o2, out1.nnz));
    MUST(ps_filter_chebyshev(&K, 3, 3, c, 1.0, x, y2, w, NULL, NULL, 0) == PS_OK);
    MUST(ps_filter_product(&K, 3, 2, s, y2, y2, w, NULL, NULL, 0) == PS_OK);
    MUST(memcmp(y1, y2, sizeof(double) * (size_t)(3 * N)) == 0);
    MUST(ps_matvec(&K, 3, x, y2) == PS_OK);
    memcpy(w, x, sizeof(double) * (size_t)(3 * N));
    MUST(ps_chebyshev_moment_step(&K, 3, 0.5, x, w, NULL, dots2, bw, ws) == PS_OK);
    MUST(memcmp(dots1, dots2, sizeof dots1) == 0);
    MUST(ps_lanczos_step(&K, NULL, lc, x, x + N, x + 2 * N, w, w + N, ld2, bw, ws) == PS_OK);
    MUST(memcmp(lz, w, sizeof(double) * (size_t)(2 * N)) == 0);
    MUST(memcmp(ld1, ld2, sizeof ld1) == 0);
    MUST(ps_vertex_normals(&K, x, w) == PS_OK);
    MUST(memcmp(nv, w, sizeof(double) * (size_t)(3 * N)) == 0);
    MUST(ps_operator_permute(&K, order, inverse, p2.rowptr, p2.col, NULL, p2.rs, p2.diag) ==
         PS_OK);
    MUST(same(&p1, &p2, out1.nnz));
    MUST(ps_gather_rows(N, 3 * sizeof(double), order, x, y2) == PS_OK);
    MUST(ps_bfs_order(N, o1.rowptr, o1.col, order, inverse) == PS_OK);
    _exit(0);
}
#endif

int main(void)
{
    check_state st = {0, 0};
#if defined(__linux__)
    /* a library built without OpenMP has nothing to test (the test itself
     * may be compiled without it, as CMake does: ask the library) */
    const int before = ps_get_num_threads();
    if (ps_set_num_threads(2) != PS_OK || ps_get_num_threads() != 2) {
        puts("thread limit test: skipped (the library has no OpenMP)");
        return 0;
    }
    ps_set_num_threads(before);
    /* valgrind runs in the process's own address space and needs room
     * there: the limit would stop it, not the library */
    const char *pre = getenv("LD_PRELOAD");
    if (pre != NULL && strstr(pre, "vgpreload") != NULL) {
        puts("thread limit test: skipped under valgrind");
        return 0;
    }
    fflush(NULL);
    const pid_t pid = fork();
    CHECK(&st, pid >= 0);
    if (pid == 0)
        child();
    int status = 0;
    CHECK(&st, pid > 0 && waitpid(pid, &status, 0) == pid);
    if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
        fprintf(stderr, "the child %s %d (1: libgomp gave up starting a thread)\n",
                WIFEXITED(status) ? "exited with" : "died of signal",
                WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
    CHECK(&st, WIFEXITED(status) && WEXITSTATUS(status) == 0);
#else
    puts("thread limit test: skipped (needs Linux)");
#endif
    return check_summary(&st, "thread limit test");
}
