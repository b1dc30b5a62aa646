/*
 * ps_smooth.c -- smooths an OFF or ASCII PLY mesh with a Chebyshev or
 * lambda-mu design given on the command line, using only the public API of
 * libpysmooth.
 *
 *   ps_smooth [options] INPUT OUTPUT
 *
 * Design (one of):
 *   --coeffs c0,c1,...,cN   Chebyshev coefficients of f(k) = sum c_j T_j(1 - 2k/kmax)
 *   --k-pb K --degree N     a windowed Fourier low-pass (Taubin, Zhang, Golub,
 *                           eqs. 5.2-5.3, sigma = 0) computed here, scaled so
 *                           that f(0) = 1 (the centroid is kept)
 *   --taubin LAM,MU         the lambda-mu filter ((1 - LAM k)(1 - MU k))^steps
 *                           (section 4), applied in product form; with
 *                           --boundary meshlab LAM and MU are rounded to float
 *                           first, as MeshLab's Taubin filter takes them
 * Other options:
 *   --window NAME    rectangular | hanning | hamming (default) | blackman
 *   --kmax X|auto    design interval [0, X] (default 2; auto: the operator's
 *                    Gershgorin bound)
 *   --steps S        lambda|mu pairs of --taubin (default 10)
 *   --power M        apply the filter M times (default 1)
 *   --weights W      uniform (default) | cotangent | inverse_length
 *   --boundary B     graph (default) | fixed | meshlab
 *   --force          replace OUTPUT if it exists (also needed for OUTPUT = INPUT)
 *
 * The output has the input's format and keeps every line of it except the
 * vertex coordinates (other vertex properties, faces, comments and other
 * elements are copied).  One record per line is assumed, as every common
 * writer does; the counts of the header must match the records (a vertex
 * or face too many, or anything but blank lines and, in OFF, comments after
 * the last record, is an error naming the file and line).
 * The output is written to a temporary file OUTPUT.tmp.XXXXXX (six random
 * characters) next to OUTPUT and moved into place only when complete, so
 * an error or a kill never leaves a partial OUTPUT.  A new OUTPUT gets the
 * mode 0666 less the umask, as any new file; a replaced one (--force) keeps
 * its permission bits.  SIGINT, SIGTERM and SIGHUP remove the temporary
 * file and exit with status 128 + the signal number; SIGKILL (or a power
 * cut) cannot be caught and may leave OUTPUT.tmp.XXXXXX behind: such a
 * file is an incomplete output, safe to delete.
 * Exit status: 0 success, 1 error, 2 usage, 128 + N killed by signal N.
 *
 * Matches the Python layer: the result equals
 *   pysmooth.filter(L, V, pysmooth.window(k_pb=K, degree=N, window=W, kmax=X, power=M))
 * (to rounding: the coefficients are computed here), and bit for bit
 *   pysmooth.filter(L, V, pysmooth.chebyshev([c0, ..., cN], kmax=X, power=M))
 *   pysmooth.filter(L, V, pysmooth.taubin(lam=LAM, mu=MU, steps=S * M))
 * with L = pysmooth.Laplacian.from_mesh(V, F, weights=..., boundary=...).
 * Vertices no face uses keep their coordinates exactly.
 */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#define PS_HAVE_POSIX 1
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#endif

#include "pysmooth.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const char *prog = "ps_smooth";

static int fail(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 1;
}

static void usage(void)
{
    fprintf(stderr,
            "usage: %s [--coeffs c0,c1,... | --k-pb K --degree N [--window NAME] |\n"
            "           --taubin LAM,MU [--steps S]]\n"
            "          [--kmax X|auto] [--power M] [--weights uniform|cotangent|inverse_length]\n"
            "          [--boundary graph|fixed|meshlab] [--force] INPUT OUTPUT\n"
            "Reads an OFF or ASCII PLY mesh, smooths its vertex coordinates with a\n"
            "Chebyshev or lambda-mu filter and writes the mesh in the same format.\n",
            prog);
}

/* ------------------------------------------------------------ signals */

#ifdef PS_HAVE_POSIX
/* The temporary output while it exists (set and cleared with the signals
 * below blocked, so a handler sees either no file or the complete name). */
static const char *volatile temp_path = NULL;

static void on_signal(int sig)
{
    const char *t = temp_path;
    if (t != NULL)
        unlink(t); /* async-signal-safe, as is _exit */
    _exit(128 + sig);
}

static const int caught_signals[] = {SIGINT, SIGTERM, SIGHUP};
#define NCAUGHT (sizeof caught_signals / sizeof caught_signals[0])

static void install_signal_handlers(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t k = 0; k < NCAUGHT; k++)
        sigaddset(&sa.sa_mask, caught_signals[k]);
    for (size_t k = 0; k < NCAUGHT; k++) {
        struct sigaction old;
        /* a signal the parent ignores (nohup, a background job) stays ignored */
        if (sigaction(caught_signals[k], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(caught_signals[k], &sa, NULL);
    }
}

/* Blocks the caught signals (saving the old mask) or restores the mask,
 * around a change of temp_path and of the file it names. */
static void hold_signals(int block, sigset_t *saved)
{
    if (block) {
        sigset_t set;
        sigemptyset(&set);
        for (size_t k = 0; k < NCAUGHT; k++)
            sigaddset(&set, caught_signals[k]);
        sigprocmask(SIG_BLOCK, &set, saved);
    } else {
        sigprocmask(SIG_SETMASK, saved, NULL);
    }
}
#endif

/* ------------------------------------------------------------ mesh text */

/* The input file, split into lines.  text is the original, lines[i] the
 * offset of line i (without its newline) in text. */
typedef struct mesh_text {
    char *text;
    size_t size;
    size_t *line_start, *line_len;
    size_t nlines;
} mesh_text;

typedef struct mesh {
    int is_ply;
    int64_t nv, nf;
    double *v;          /* nv x 3 */
    int64_t *fstart;    /* nf + 1 */
    int32_t *fvert;
    size_t *vline;      /* line number of each vertex record */
    int xyz_tok[3];     /* token positions of x, y, z in a vertex record */
} mesh;

static int read_file(const char *path, mesh_text *t)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return fail("cannot open %s: %s", path, strerror(errno));
    size_t cap = 1 << 16, size = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (buf == NULL) {
            fclose(f);
            return fail("out of memory reading %s", path);
        }
        size += fread(buf + size, 1, cap - size, f);
        if (size < cap)
            break;
        char *nb = cap > ((size_t)-1) / 2 ? NULL : realloc(buf, cap * 2);
        if (nb == NULL)
            free(buf);
        buf = nb;
        cap *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return fail("error reading %s", path);
    }
    if (memchr(buf, '\0', size) != NULL) {
        free(buf);
        return fail("%s is not a text file (binary PLY/OFF is not supported)", path);
    }
    size_t n = 1;
    for (size_t i = 0; i < size; i++)
        n += buf[i] == '\n';
    t->line_start = malloc(n * sizeof(size_t));
    t->line_len = malloc(n * sizeof(size_t));
    if (t->line_start == NULL || t->line_len == NULL) {
        free(buf);
        return fail("out of memory reading %s", path);
    }
    size_t k = 0, start = 0;
    for (size_t i = 0; i <= size; i++) {
        if (i == size || buf[i] == '\n') {
            size_t end = i;
            if (end > start && buf[end - 1] == '\r')
                end--;
            if (i < size || end > start) {
                t->line_start[k] = start;
                t->line_len[k] = end - start;
                k++;
            }
            start = i + 1;
        }
    }
    t->text = buf;
    t->size = size;
    t->nlines = k;
    return 0;
}

/* Splits line `i` into at most maxtok whitespace-separated tokens, copied
 * into scratch (which must hold line_len + 1 bytes).  Returns the count
 * (maxtok + 1 if there are more). */
static int tokens(const mesh_text *t, size_t i, char *scratch, char **tok,
                  int maxtok)
{
    memcpy(scratch, t->text + t->line_start[i], t->line_len[i]);
    scratch[t->line_len[i]] = '\0';
    int nt = 0;
    char *p = scratch;
    for (;;) {
        while (*p && isspace((unsigned char)*p))
            p++;
        if (!*p)
            return nt;
        if (nt == maxtok)
            return maxtok + 1;
        tok[nt++] = p;
        while (*p && !isspace((unsigned char)*p))
            p++;
        if (*p)
            *p++ = '\0';
    }
}

static int parse_double(const char *s, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    return end != s && *end == '\0';
}

static int parse_int(const char *s, long long *x)
{
    char *end;
    errno = 0;
    *x = strtoll(s, &end, 10);
    return end != s && *end == '\0' && errno == 0;
}

static int is_blank_or_comment(const mesh_text *t, size_t i)
{
    const char *p = t->text + t->line_start[i];
    for (size_t k = 0; k < t->line_len[i]; k++) {
        if (p[k] == '#')
            return 1;
        if (!isspace((unsigned char)p[k]))
            return 0;
    }
    return 1;
}

/* Reads the faces of lines [line, ...) into m; face records are
 * "k i_1 .. i_k [extra]" with extra_min .. extra_max extra tokens (other
 * face properties, colours).  *next receives the line after the last face. */
static int parse_faces(const mesh_text *t, size_t line, int skip_comments,
                       const char *path, mesh *m, char *scratch, char **tok,
                       int maxtok, int extra_min, int extra_max, size_t *next)
{
    m->fstart = malloc((size_t)(m->nf + 1) * sizeof(int64_t));
    size_t fcap = (size_t)(3 * m->nf + 1);
    m->fvert = malloc(fcap * sizeof(int32_t));
    if (m->fstart == NULL || m->fvert == NULL)
        return fail("out of memory");
    m->fstart[0] = 0;
    for (int64_t f = 0; f < m->nf; f++, line++) {
        while (skip_comments && line < t->nlines && is_blank_or_comment(t, line))
            line++;
        if (line >= t->nlines)
            return fail("%s: file ends after %lld of %lld faces", path, (long long)f,
                        (long long)m->nf);
        int nt = tokens(t, line, scratch, tok, maxtok);
        long long k;
        if (nt < 1 || !parse_int(tok[0], &k) || k < 0 || k >= maxtok || nt < k + 1)
            return fail("%s:%zu: bad face record (expected a vertex count and that many indices)",
                        path, line + 1);
        if (nt > maxtok || nt - 1 - k < extra_min || nt - 1 - k > extra_max)
            return fail("%s:%zu: bad face record (%d values after the vertex count %lld; "
                        "do the header's counts match the file?)",
                        path, line + 1, (nt > maxtok ? maxtok : nt) - 1, k);
        if (m->fstart[f] + k > (int64_t)fcap) {
            size_t ncap = 2 * fcap + (size_t)k;
            int32_t *nv = realloc(m->fvert, ncap * sizeof(int32_t));
            if (nv == NULL)
                return fail("out of memory");
            m->fvert = nv;
            fcap = ncap;
        }
        for (long long j = 0; j < k; j++) {
            long long idx;
            if (!parse_int(tok[1 + j], &idx))
                return fail("%s:%zu: face vertex '%s' is not an integer", path, line + 1,
                            tok[1 + j]);
            if (idx < 0 || idx >= m->nv)
                return fail("%s:%zu: face vertex index %lld is out of range 0..%lld", path,
                            line + 1, idx, (long long)m->nv - 1);
            m->fvert[m->fstart[f] + j] = (int32_t)idx;
        }
        m->fstart[f + 1] = m->fstart[f] + k;
    }
    *next = line;
    return 0;
}

static int read_vertex(const mesh_text *t, size_t line, const char *path,
                       mesh *m, int64_t i, char *scratch, char **tok, int maxtok,
                       int want_tokens)
{
    int nt = tokens(t, line, scratch, tok, maxtok);
    if ((want_tokens > 0 && nt != want_tokens) || nt < 3 || nt > maxtok)
        return fail("%s:%zu: bad vertex record", path, line + 1);
    for (int c = 0; c < 3; c++) {
        double x;
        if (!parse_double(tok[m->xyz_tok[c]], &x))
            return fail("%s:%zu: vertex coordinate '%s' is not a number", path, line + 1,
                        tok[m->xyz_tok[c]]);
        if (!isfinite(x))
            return fail("%s:%zu: vertex %lld has a NaN or infinite coordinate", path,
                        line + 1, (long long)i);
        m->v[3 * i + c] = x;
    }
    m->vline[i] = line;
    return 0;
}

static int alloc_vertices(mesh *m)
{
    if (m->nv < 1 || m->nv > INT32_MAX || m->nf < 0 || m->nf > INT32_MAX)
        return fail("unsupported element counts: %lld vertices, %lld faces",
                    (long long)m->nv, (long long)m->nf);
    m->v = malloc((size_t)m->nv * 3 * sizeof(double));
    m->vline = malloc((size_t)m->nv * sizeof(size_t));
    if (m->v == NULL || m->vline == NULL)
        return fail("out of memory");
    return 0;
}

#define MAXTOK 4096

static int parse_off(const mesh_text *t, const char *path, mesh *m, char *scratch,
                     char **tok)
{
    size_t line = 0;
    while (line < t->nlines && is_blank_or_comment(t, line))
        line++;
    if (line >= t->nlines)
        return fail("%s: empty file", path);
    int nt = tokens(t, line, scratch, tok, MAXTOK);
    const char *kw = tok[0];
    size_t kl = strlen(kw);
    if (kl < 3 || strcmp(kw + kl - 3, "OFF") != 0 || strchr(kw, '4') || strchr(kw, 'n'))
        return fail("%s: not an OFF file (first keyword '%s')", path, kw);
    if (nt > 1 && strcmp(tok[1], "BINARY") == 0)
        return fail("%s: binary OFF is not supported", path);
    int first = 1;
    if (nt == 1) {
        line++;
        while (line < t->nlines && is_blank_or_comment(t, line))
            line++;
        if (line >= t->nlines)
            return fail("%s: missing vertex and face counts", path);
        nt = tokens(t, line, scratch, tok, MAXTOK);
        first = 0;
    }
    long long nv, nf;
    if (nt < first + 2 || !parse_int(tok[first], &nv) || !parse_int(tok[first + 1], &nf) ||
        nv < 0 || nf < 0)
        return fail("%s:%zu: bad OFF counts line", path, line + 1);
    m->nv = nv;
    m->nf = nf;
    m->xyz_tok[0] = 0; m->xyz_tok[1] = 1; m->xyz_tok[2] = 2;
    if (alloc_vertices(m))
        return 1;
    line++;
    for (int64_t i = 0; i < m->nv; i++, line++) {
        while (line < t->nlines && is_blank_or_comment(t, line))
            line++;
        if (line >= t->nlines)
            return fail("%s: file ends after %lld of %lld vertices", path, (long long)i, nv);
        if (read_vertex(t, line, path, m, i, scratch, tok, MAXTOK, 0))
            return 1;
    }
    size_t next;
    if (parse_faces(t, line, 1, path, m, scratch, tok, MAXTOK, 0, MAXTOK, &next))
        return 1;
    /* blank lines and comments may follow the last face, nothing else */
    for (; next < t->nlines; next++)
        if (!is_blank_or_comment(t, next))
            return fail("%s:%zu: unexpected data after the last face (the counts line "
                        "says %lld vertices and %lld faces)",
                        path, next + 1, nv, nf);
    return 0;
}

static int parse_ply(const mesh_text *t, const char *path, mesh *m, char *scratch,
                     char **tok)
{
    /* header: remember the elements and the vertex / face layouts */
    enum { MAXEL = 64 };
    char names[MAXEL][64];
    long long counts[MAXEL];
    int nprops[MAXEL], nel = 0, ascii = 0;
    int face_list_first = 1;
    m->xyz_tok[0] = m->xyz_tok[1] = m->xyz_tok[2] = -1;
    size_t line = 1;
    for (;; line++) {
        if (line >= t->nlines)
            return fail("%s: PLY header has no end_header", path);
        int nt = tokens(t, line, scratch, tok, 16);
        if (nt == 0)
            continue;
        if (strcmp(tok[0], "end_header") == 0)
            break;
        if (strcmp(tok[0], "format") == 0) {
            if (nt < 2 || strcmp(tok[1], "ascii") != 0)
                return fail("%s: only ASCII PLY is supported (format %s)", path,
                            nt > 1 ? tok[1] : "?");
            ascii = 1;
        } else if (strcmp(tok[0], "element") == 0) {
            long long c;
            if (nt != 3 || !parse_int(tok[2], &c) || c < 0 || nel == MAXEL ||
                strlen(tok[1]) >= sizeof names[0])
                return fail("%s:%zu: bad element line", path, line + 1);
            strcpy(names[nel], tok[1]);
            counts[nel] = c;
            nprops[nel] = 0;
            nel++;
        } else if (strcmp(tok[0], "property") == 0) {
            if (nel == 0 || nt < 3)
                return fail("%s:%zu: property outside an element", path, line + 1);
            int is_list = strcmp(tok[1], "list") == 0;
            const char *pname = tok[nt - 1];
            if (strcmp(names[nel - 1], "vertex") == 0) {
                if (is_list)
                    return fail("%s:%zu: list properties of vertices are not supported", path,
                                line + 1);
                for (int c = 0; c < 3; c++)
                    if (strcmp(pname, (const char *[]){"x", "y", "z"}[c]) == 0)
                        m->xyz_tok[c] = nprops[nel - 1];
            } else if (strcmp(names[nel - 1], "face") == 0) {
                if (is_list != (nprops[nel - 1] == 0))
                    face_list_first = 0; /* the list first, scalars after it */
                if (is_list && strcmp(pname, "vertex_indices") != 0 &&
                    strcmp(pname, "vertex_index") != 0)
                    face_list_first = 0;
            }
            nprops[nel - 1]++;
        } else if (strcmp(tok[0], "comment") != 0 && strcmp(tok[0], "obj_info") != 0) {
            return fail("%s:%zu: unknown PLY header line '%s'", path, line + 1, tok[0]);
        }
    }
    if (!ascii)
        return fail("%s: PLY header has no format line", path);
    int vel = -1, fel = -1;
    for (int e = 0; e < nel; e++) {
        if (strcmp(names[e], "vertex") == 0 && vel < 0)
            vel = e;
        if (strcmp(names[e], "face") == 0 && fel < 0)
            fel = e;
    }
    if (vel < 0 || m->xyz_tok[0] < 0 || m->xyz_tok[1] < 0 || m->xyz_tok[2] < 0)
        return fail("%s: PLY has no vertex element with x, y, z", path);
    if (fel >= 0 && (!face_list_first || nprops[fel] < 1))
        return fail("%s: the face element must start with a vertex_indices list", path);
    m->nv = counts[vel];
    m->nf = fel >= 0 ? counts[fel] : 0;
    if (alloc_vertices(m))
        return 1;
    line++;
    for (int e = 0; e < nel; e++) {
        if (e == vel) {
            for (int64_t i = 0; i < m->nv; i++, line++) {
                if (line >= t->nlines)
                    return fail("%s: file ends after %lld of %lld vertices", path,
                                (long long)i, (long long)m->nv);
                if (read_vertex(t, line, path, m, i, scratch, tok, MAXTOK, nprops[vel]))
                    return 1;
            }
        } else if (e == fel) {
            /* the other face properties are scalars: one token each */
            const int others = nprops[fel] - 1;
            if (parse_faces(t, line, 0, path, m, scratch, tok, MAXTOK, others, others, &line))
                return 1;
        } else {
            if ((size_t)counts[e] > t->nlines - line)
                return fail("%s: file ends inside element %s", path, names[e]);
            line += (size_t)counts[e];
        }
    }
    /* only blank lines may follow the last element */
    for (; line < t->nlines; line++) {
        int nt = tokens(t, line, scratch, tok, 1);
        if (nt > 0)
            return fail("%s:%zu: unexpected data after the last element (do the header's "
                        "element counts match the file?)",
                        path, line + 1);
    }
    return 0;
}

static int read_mesh(const char *path, mesh_text *t, mesh *m, char **scratch,
                     char **tok)
{
    if (read_file(path, t))
        return 1;
    size_t longest = 0;
    for (size_t i = 0; i < t->nlines; i++)
        if (t->line_len[i] > longest)
            longest = t->line_len[i];
    *scratch = malloc(longest + 1);
    if (*scratch == NULL)
        return fail("out of memory");
    if (t->nlines > 0 && t->line_len[0] >= 3 && memcmp(t->text, "ply", 3) == 0 &&
        (t->line_len[0] == 3 || isspace((unsigned char)t->text[3]))) {
        m->is_ply = 1;
        return parse_ply(t, path, m, *scratch, tok);
    }
    return parse_off(t, path, m, *scratch, tok);
}

/* ------------------------------------------------------------ output */

static int write_mesh(FILE *out, const mesh_text *t, const mesh *m, char *scratch,
                      char **tok)
{
    int64_t next_v = 0;
    for (size_t line = 0; line < t->nlines; line++) {
        if (next_v < m->nv && m->vline[next_v] == line) {
            int nt = tokens(t, line, scratch, tok, MAXTOK);
            for (int k = 0; k < nt; k++) {
                if (k)
                    fputc(' ', out);
                int c = k == m->xyz_tok[0] ? 0 : k == m->xyz_tok[1] ? 1 : k == m->xyz_tok[2] ? 2 : -1;
                if (c >= 0)
                    fprintf(out, "%.17g", m->v[3 * next_v + c]);
                else
                    fputs(tok[k], out);
            }
            fputc('\n', out);
            next_v++;
        } else {
            fwrite(t->text + t->line_start[line], 1, t->line_len[line], out);
            fputc('\n', out);
        }
    }
    return ferror(out);
}

#ifdef PS_HAVE_POSIX
/* Removes the temporary output and forgets it, with the signals held. */
static void drop_temp(char *tmp)
{
    sigset_t saved;
    hold_signals(1, &saved);
    remove(tmp);
    temp_path = NULL;
    hold_signals(0, &saved);
}

/* The permission bits a new `path` gets: those of the file it replaces
 * (with --force), else 0666 less the umask, as open(2) would give. */
static mode_t output_mode(const char *path, int force)
{
    struct stat st;
    if (force && stat(path, &st) == 0 && S_ISREG(st.st_mode))
        return st.st_mode & 0777;
    const mode_t mask = umask(0); /* reading it means setting it: put it back */
    umask(mask);
    return 0666 & ~mask;
}
#else
static void drop_temp(char *tmp)
{
    remove(tmp);
}
#endif

/* Writes to a temporary file next to `path`, then moves it into place:
 * without `force` the move fails if `path` exists (no clobbering). */
static int save_mesh(const char *path, int force, const mesh_text *t, const mesh *m,
                     char *scratch, char **tok)
{
    size_t pl = strlen(path);
    char *tmp = malloc(pl + 16);
    if (tmp == NULL)
        return fail("out of memory");
    memcpy(tmp, path, pl);
    FILE *out = NULL;
    int e = 0;
#ifdef PS_HAVE_POSIX
    memcpy(tmp + pl, ".tmp.XXXXXX", 12);
    const mode_t mode = output_mode(path, force);
    sigset_t saved;
    hold_signals(1, &saved); /* a signal now would find no name or a whole one */
    int fd = mkstemp(tmp);
    e = errno;
    if (fd >= 0)
        temp_path = tmp;
    hold_signals(0, &saved);
    if (fd >= 0) {
        /* mkstemp makes 0600; the output is an ordinary file */
        if (fchmod(fd, mode) != 0 || (out = fdopen(fd, "wb")) == NULL) {
            e = errno;
            close(fd);
            drop_temp(tmp);
        }
    }
#else
    memcpy(tmp + pl, ".tmp", 5);
    out = fopen(tmp, "wb");
    e = errno;
#endif
    if (out == NULL) {
        free(tmp);
        return fail("cannot create a temporary file next to %s: %s", path, strerror(e));
    }
    int err = write_mesh(out, t, m, scratch, tok);
    err |= fflush(out) != 0;
    err |= fclose(out) != 0;
    if (err) {
        drop_temp(tmp);
        free(tmp);
        return fail("error writing %s", path);
    }
#ifdef PS_HAVE_POSIX
    if (!force) {
        if (link(tmp, path) != 0) {
            e = errno;
            drop_temp(tmp);
            free(tmp);
            if (e == EEXIST)
                return fail("%s exists; use --force to replace it", path);
            return fail("cannot create %s: %s", path, strerror(e));
        }
        drop_temp(tmp);
        free(tmp);
        return 0;
    }
    hold_signals(1, &saved);
    const int moved = rename(tmp, path) == 0;
    e = errno;
    if (moved)
        temp_path = NULL;
    hold_signals(0, &saved);
#else
    if (!force) {
        FILE *probe = fopen(path, "rb");
        if (probe != NULL) {
            fclose(probe);
            remove(tmp);
            free(tmp);
            return fail("%s exists; use --force to replace it", path);
        }
    }
    const int moved = rename(tmp, path) == 0;
    e = errno;
#endif
    if (!moved) {
        drop_temp(tmp);
        free(tmp);
        return fail("cannot replace %s: %s", path, strerror(e));
    }
    free(tmp);
    return 0;
}

/* ------------------------------------------------------------ design */

/* The window w_0..w_N of eq. (5.3). */
static int window_weight(const char *name, int64_t n, int64_t degree, double *w)
{
    double x = (double)n * M_PI / (double)(degree + 1);
    if (strcmp(name, "rectangular") == 0)
        *w = 1.0;
    else if (strcmp(name, "hanning") == 0)
        *w = 0.5 + 0.5 * cos(x);
    else if (strcmp(name, "hamming") == 0)
        *w = 0.54 + 0.46 * cos(x);
    else if (strcmp(name, "blackman") == 0)
        *w = 0.42 + 0.5 * cos(x) + 0.08 * cos(2.0 * x);
    else
        return 0;
    return 1;
}

/* Windowed Fourier coefficients of the ideal low-pass with pass-band k_pb on
 * [0, kmax] (eq. 5.2 with k = kmax (1 - cos theta) / 2), scaled so that
 * f(0) = sum c_j = 1. */
static int lowpass_design(double k_pb, int64_t degree, const char *window,
                          double kmax, double *c)
{
    double theta = acos(1.0 - 2.0 * k_pb / kmax);
    for (int64_t n = 0; n <= degree; n++) {
        double w;
        if (!window_weight(window, n, degree, &w))
            return fail("unknown window '%s' (rectangular, hanning, hamming, blackman)", window);
        c[n] = w * (n == 0 ? theta / M_PI : 2.0 * sin((double)n * theta) / ((double)n * M_PI));
    }
    double dc = 0.0;
    for (int64_t n = 0; n <= degree; n++)
        dc += c[n];
    if (dc == 0.0)
        return fail("this design has f(0) = 0 and cannot be normalised");
    for (int64_t n = 0; n <= degree; n++)
        c[n] /= dc;
    return 0;
}

/* A comma-separated list of finite numbers (the value of option `what`). */
static int parse_coeffs(const char *s, const char *what, double **c, int64_t *count)
{
    int64_t n = 1;
    for (const char *p = s; *p; p++)
        n += *p == ',';
    *c = malloc((size_t)n * sizeof(double));
    if (*c == NULL)
        return fail("out of memory");
    const char *p = s;
    for (int64_t k = 0; k < n; k++) {
        char *end;
        errno = 0;
        (*c)[k] = strtod(p, &end);
        if (end == p || (*end != ',' && *end != '\0') || !isfinite((*c)[k]))
            return fail("%s: value %lld is not a finite number", what, (long long)k);
        p = end + 1;
    }
    *count = n;
    return 0;
}

/* ------------------------------------------------------------ main */

typedef struct options {
    const char *coeffs, *taubin, *window, *weights, *boundary, *input, *output;
    double k_pb, kmax;
    int kmax_auto, force;
    long long degree, power, steps;
} options;

static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->window = "hamming";
    o->weights = "uniform";
    o->boundary = "graph";
    o->kmax = 2.0;
    o->degree = -1;
    o->power = 1;
    o->steps = -1;
    o->k_pb = -1.0;
    int npos = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--force") == 0) {
            o->force = 1;
            continue;
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage();
            exit(0);
        }
        if (strncmp(a, "--", 2) == 0) {
            if (i + 1 >= argc) {
                fail("option %s needs a value", a);
                return 2;
            }
            const char *v = argv[++i];
            long long iv;
            if (strcmp(a, "--coeffs") == 0)
                o->coeffs = v;
            else if (strcmp(a, "--taubin") == 0)
                o->taubin = v;
            else if (strcmp(a, "--window") == 0)
                o->window = v;
            else if (strcmp(a, "--weights") == 0)
                o->weights = v;
            else if (strcmp(a, "--boundary") == 0)
                o->boundary = v;
            else if (strcmp(a, "--k-pb") == 0) {
                if (!parse_double(v, &o->k_pb) || !(o->k_pb > 0) || !isfinite(o->k_pb)) {
                    fail("--k-pb must be a positive number, got '%s'", v);
                    return 2;
                }
            } else if (strcmp(a, "--kmax") == 0) {
                if (strcmp(v, "auto") == 0)
                    o->kmax_auto = 1;
                else if (!parse_double(v, &o->kmax) || !(o->kmax > 0) || !isfinite(o->kmax)) {
                    fail("--kmax must be a positive number or 'auto', got '%s'", v);
                    return 2;
                }
            } else if (strcmp(a, "--degree") == 0 || strcmp(a, "--power") == 0 ||
                       strcmp(a, "--steps") == 0) {
                const int least = strcmp(a, "--power") == 0 ? 1 : 0;
                if (!parse_int(v, &iv) || iv < least || iv > 100000000) {
                    fail("%s must be an integer >= %d, got '%s'", a, least, v);
                    return 2;
                }
                *(a[2] == 'd' ? &o->degree : a[2] == 'p' ? &o->power : &o->steps) = iv;
            } else {
                fail("unknown option %s", a);
                return 2;
            }
            continue;
        }
        if (npos == 0)
            o->input = a;
        else if (npos == 1)
            o->output = a;
        npos++;
    }
    if (npos != 2) {
        usage();
        return 2;
    }
    const int lowpass = o->k_pb > 0 || o->degree >= 0;
    if ((o->coeffs != NULL) + lowpass + (o->taubin != NULL) != 1) {
        fail("give one of --coeffs, --k-pb with --degree, or --taubin");
        return 2;
    }
    if (lowpass && (o->k_pb <= 0 || o->degree < 0)) {
        fail("--k-pb and --degree go together");
        return 2;
    }
    if (o->steps >= 0 && o->taubin == NULL) {
        fail("--steps goes with --taubin");
        return 2;
    }
    if (o->steps < 0)
        o->steps = 10;
    return 0;
}

static int lookup(const char *what, const char *v, const char *const *names,
                  const int *values, int count)
{
    for (int k = 0; k < count; k++)
        if (strcmp(v, names[k]) == 0)
            return values[k];
    fail("unknown %s '%s'", what, v);
    return -1;
}

static int run(const options *o)
{
    static const char *const weight_names[] = {"uniform", "cotangent", "inverse_length"};
    static const int weight_values[] = {PS_WEIGHTS_UNIFORM, PS_WEIGHTS_COTANGENT,
                                        PS_WEIGHTS_INVERSE_LENGTH};
    static const char *const boundary_names[] = {"graph", "fixed", "meshlab"};
    static const int boundary_values[] = {PS_BOUNDARY_GRAPH, PS_BOUNDARY_FIXED,
                                          PS_BOUNDARY_MESHLAB};
    int weights = lookup("--weights", o->weights, weight_names, weight_values, 3);
    int boundary = lookup("--boundary", o->boundary, boundary_names, boundary_values, 3);
    if (weights < 0 || boundary < 0)
        return 2;
    if (!o->force && strcmp(o->input, o->output) == 0)
        return fail("OUTPUT is INPUT; use --force to overwrite the input");

    mesh_text t;
    mesh m;
    memset(&t, 0, sizeof t);
    memset(&m, 0, sizeof m);
    char *scratch = NULL;
    char **tok = malloc((MAXTOK + 1) * sizeof(char *));
    int64_t *rowptr = NULL;
    int32_t *col = NULL;
    double *val = NULL, *rowscale = NULL, *diag = NULL, *c = NULL, *work = NULL;
    void *bwork = NULL;
    int status = 1, err;
    if (tok == NULL) {
        fail("out of memory");
        goto done;
    }
    if (read_mesh(o->input, &t, &m, &scratch, tok))
        goto done;

    ps_faces faces = {m.nf, m.fstart, m.fvert, 0};
    int64_t cap;
    if ((err = ps_faces_entry_bound(&faces, &cap)) != PS_OK) {
        fail("faces: %s", ps_strerror(err));
        goto done;
    }
    size_t wsize = ps_laplacian_work_size(m.nv);
    const size_t check_size = ps_operator_check_work_size(m.nv);
    rowptr = malloc((size_t)(m.nv + 1) * sizeof(int64_t));
    col = malloc((size_t)(cap + 1) * sizeof(int32_t));
    val = malloc((size_t)(cap + 1) * sizeof(double));
    rowscale = malloc((size_t)m.nv * sizeof(double));
    diag = malloc((size_t)m.nv * sizeof(double));
    bwork = malloc((wsize > check_size ? wsize : check_size) + 1);
    if (!rowptr || !col || !val || !rowscale || !diag || !bwork) {
        fail("out of memory");
        goto done;
    }
    ps_build_options opt;
    ps_build_options_init(&opt);
    opt.weights = weights;
    opt.boundary = boundary;
    opt.vertices = m.v;
    ps_build_output out = {rowptr, col, val, cap, rowscale, diag, NULL, NULL, 0, 0, 0};
    err = ps_laplacian_from_faces(m.nv, &faces, &opt, bwork, wsize, &out);
    if (err != PS_OK) {
        fail("cannot build the %s Laplacian of %s: %s", o->weights, o->input,
             ps_strerror(err));
        goto done;
    }
    ps_operator K = {m.nv, rowptr, col, out.uniform ? NULL : val, rowscale, diag};
    if ((err = ps_operator_check(&K, bwork, check_size)) != PS_OK) {
        fail("invalid operator: %s", ps_strerror(err));
        goto done;
    }
    free(bwork);
    bwork = NULL;

    double kmax = o->kmax;
    if (o->kmax_auto) { /* Gershgorin: max_i |s_i| + sum_j |w_ij| */
        kmax = 0.0;
        for (int64_t i = 0; i < m.nv; i++) {
            double r = fabs(diag[i]);
            for (int64_t k = rowptr[i]; k < rowptr[i + 1]; k++)
                r += fabs(K.val ? K.val[k] : rowscale[i]);
            if (r > kmax)
                kmax = r;
        }
        if (!(kmax > 0))
            kmax = 2.0;
    }
    int64_t ncoef = 0;
    if (o->taubin != NULL) {
        /* lambda, mu: [lam, mu] * steps factors, rounded to float for
         * MeshLab's rule (pymeshlab passes them as C floats) */
        double lm[2];
        if (parse_coeffs(o->taubin, "--taubin", &c, &ncoef))
            goto done;
        if (ncoef != 2) {
            fail("--taubin takes two numbers LAM,MU, got %lld", (long long)ncoef);
            goto done;
        }
        memcpy(lm, c, sizeof lm);
        if (boundary == PS_BOUNDARY_MESHLAB && (err = ps_round_to_float(2, lm, lm)) != PS_OK) {
            fail("--taubin: %s (lambda and mu must fit a float)", ps_strerror(err));
            goto done;
        }
        free(c);
        ncoef = 2 * o->steps;
        c = malloc((size_t)(ncoef + 1) * sizeof(double));
        if (c == NULL) {
            fail("out of memory");
            goto done;
        }
        for (int64_t j = 0; j < ncoef; j++)
            c[j] = lm[j % 2];
    } else if (o->coeffs != NULL) {
        if (parse_coeffs(o->coeffs, "--coeffs", &c, &ncoef))
            goto done;
    } else {
        if (o->k_pb > kmax) {
            fail("--k-pb %g is outside (0, kmax] = (0, %g]", o->k_pb, kmax);
            goto done;
        }
        ncoef = o->degree + 1;
        c = malloc((size_t)ncoef * sizeof(double));
        if (c == NULL) {
            fail("out of memory");
            goto done;
        }
        if (lowpass_design(o->k_pb, o->degree, o->window, kmax, c))
            goto done;
    }
    work = malloc((size_t)m.nv * 3 * 2 * sizeof(double));
    if (work == NULL) {
        fail("out of memory");
        goto done;
    }
    for (long long p = 0; p < o->power; p++) {
        if (o->taubin != NULL)
            err = ps_filter_product(&K, 3, ncoef, c, m.v, m.v, work, NULL, NULL, 0);
        else
            err = ps_filter_chebyshev(&K, 3, ncoef - 1, c, 2.0 / kmax, m.v, m.v, work, NULL,
                                      NULL, 0);
        if (err != PS_OK) {
            fail("filter: %s", ps_strerror(err));
            goto done;
        }
    }
    for (int64_t i = 0; i < 3 * m.nv; i++)
        if (!isfinite(m.v[i])) {
            fail("the filter overflowed (non-finite result); is the design stable?");
            goto done;
        }
    if (save_mesh(o->output, o->force, &t, &m, scratch, tok))
        goto done;
    status = 0;
done:
    free(tok); free(scratch); free(rowptr); free(col); free(val); free(rowscale);
    free(diag); free(c); free(work); free(bwork);
    free(t.text); free(t.line_start); free(t.line_len);
    free(m.v); free(m.fstart); free(m.fvert); free(m.vline);
    return status;
}

int main(int argc, char **argv)
{
#ifdef PS_HAVE_POSIX
    install_signal_handlers();
#endif
    options o;
    int err = parse_args(argc, argv, &o);
    if (err)
        return err;
    return run(&o);
}
