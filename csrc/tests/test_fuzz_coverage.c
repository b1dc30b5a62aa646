/* test_fuzz_coverage.c -- every public function of pysmooth.h is called by
 * at least one fuzz target (csrc/fuzz/fuzz_*.c) and by at least one C test
 * (csrc/tests/test_*.c, which csrc/tools/sanitize.sh runs under ASan and
 * UBSan), and every fuzz target is in the TARGETS list of
 * csrc/tools/fuzz.sh.  The public functions are the names declared in the
 * header's PS_CDEF block (what the Python layer and other programs can
 * call); a call is the name followed by "(" outside comments.  Fails,
 * naming what is missing, when a function is added without a fuzz target
 * or a test that reaches it.
 *
 * The sources are found from this file's own path (__FILE__), so the test
 * runs from csrc/ (make test) or from a CMake build directory alike. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#define PS_HAVE_DIRENT 1
#endif

#include "check.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXFUNCS 128
#define MAXFILES 64

/* The whole file, NUL-terminated, or NULL. */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return NULL;
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    while (buf != NULL) {
        len += fread(buf + len, 1, cap - len - 1, f);
        if (len < cap - 1)
            break;
        char *more = realloc(buf, 2 * cap);
        if (more == NULL)
            free(buf);
        buf = more;
        cap *= 2;
    }
    fclose(f);
    if (buf != NULL)
        buf[len] = '\0';
    return buf;
}

/* Blanks out comments (block and line) in place, keeping the length. */
static void strip_comments(char *s)
{
    for (char *p = s; *p; p++) {
        if (p[0] == '/' && p[1] == '*') {
            char *end = strstr(p + 2, "*/");
            char *stop = end != NULL ? end + 2 : p + strlen(p);
            for (; p < stop; p++)
                if (*p != '\n')
                    *p = ' ';
            p--;
        } else if (p[0] == '/' && p[1] == '/') {
            for (; *p && *p != '\n'; p++)
                *p = ' ';
            if (!*p)
                break;
        }
    }
}

static int ident_char(char c)
{
    return isalnum((unsigned char)c) || c == '_';
}

/* Whether `name(` occurs in s as a whole identifier. */
static int calls(const char *s, const char *name)
{
    const size_t len = strlen(name);
    for (const char *p = strstr(s, name); p != NULL; p = strstr(p + 1, name)) {
        if (p > s && ident_char(p[-1]))
            continue;
        const char *q = p + len;
        if (ident_char(*q))
            continue;
        while (*q == ' ' || *q == '\t' || *q == '\n')
            q++;
        if (*q == '(')
            return 1;
    }
    return 0;
}

/* The names declared as functions in the PS_CDEF block of the header. */
static int public_functions(char *header, char names[][64], int max)
{
    char *begin = strstr(header, "/* PS_CDEF_BEGIN */");
    char *end = strstr(header, "/* PS_CDEF_END */");
    if (begin == NULL || end == NULL || end < begin)
        return -1;
    *end = '\0';
    strip_comments(begin);
    int n = 0;
    for (char *p = begin; (p = strstr(p, "ps_")) != NULL; p++) {
        if (p > begin && ident_char(p[-1]))
            continue;
        size_t len = 0;
        while (ident_char(p[len]))
            len++;
        const char *q = p + len;
        while (*q == ' ' || *q == '\t' || *q == '\n')
            q++;
        if (*q != '(' || len >= 64 || n == max)
            continue;
        memcpy(names[n], p, len);
        names[n][len] = '\0';
        n++;
    }
    return n;
}

/* The files dir/prefix*.c (their paths) into paths, or -1. */
static int list_sources(const char *dir, const char *prefix, char paths[][512], int max)
{
#ifdef PS_HAVE_DIRENT
    DIR *d = opendir(dir);
    if (d == NULL)
        return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        const size_t len = strlen(e->d_name);
        if (strncmp(e->d_name, prefix, strlen(prefix)) != 0 || len < 3 ||
            strcmp(e->d_name + len - 2, ".c") != 0 || n == max)
            continue;
        snprintf(paths[n], sizeof paths[n], "%s/%s", dir, e->d_name);
        n++;
    }
    closedir(d);
    return n;
#else
    (void)dir; (void)prefix; (void)paths; (void)max;
    return -1;
#endif
}

int main(void)
{
    check_state st = {0, 0};
#ifndef PS_HAVE_DIRENT
    puts("fuzz coverage test: skipped (no dirent.h)");
    return 0;
#endif
    /* csrc/ from this file's path: "<csrc>/tests/test_fuzz_coverage.c" */
    char root[512];
    const char *me = __FILE__;
    const char *cut = strstr(me, "tests/test_fuzz_coverage.c");
    CHECK(&st, cut != NULL && (size_t)(cut - me) < sizeof root - 64);
    if (cut == NULL)
        return check_summary(&st, "fuzz coverage test");
    memcpy(root, me, (size_t)(cut - me));
    root[cut - me] = '\0';
    if (root[0] == '\0')
        strcpy(root, "./");

    /* a relative path is relative to where the compiler ran (csrc/ for the
     * Makefile); run from elsewhere (the project root, say) try csrc/ there */
    char path[600];
    snprintf(path, sizeof path, "%sinclude/pysmooth.h", root);
    char *header = slurp(path);
    if (header == NULL && me[0] != '/') {
        char alt[sizeof root + 8];
        snprintf(alt, sizeof alt, "csrc/%s", root[0] == '.' && root[1] == '/' ? root + 2 : root);
        if (strlen(alt) < sizeof root - 64) {
            snprintf(path, sizeof path, "%.500sinclude/pysmooth.h", alt);
            if ((header = slurp(path)) != NULL)
                strcpy(root, alt);
        }
    }
    if (header == NULL) { /* not a failure of the library: say so and pass */
        printf("fuzz coverage test: skipped (sources not found from here; %s)\n", me);
        return 0;
    }
    static char names[MAXFUNCS][64];
    const int nfun = public_functions(header, names, MAXFUNCS);
    CHECK(&st, nfun >= 40); /* 40 in 0.3: a parsing slip would find far fewer */

    static char fuzz_paths[MAXFILES][512], test_paths[MAXFILES][512];
    char dir[560];
    snprintf(dir, sizeof dir, "%sfuzz", root);
    const int nfuzz = list_sources(dir, "fuzz_", fuzz_paths, MAXFILES);
    snprintf(dir, sizeof dir, "%stests", root);
    const int ntest = list_sources(dir, "test_", test_paths, MAXFILES);
    CHECK(&st, nfuzz >= 5 && ntest >= 5);
    static char *fuzz_text[MAXFILES], *test_text[MAXFILES];
    for (int k = 0; k < nfuzz; k++) {
        fuzz_text[k] = slurp(fuzz_paths[k]);
        CHECK(&st, fuzz_text[k] != NULL);
        if (fuzz_text[k] != NULL)
            strip_comments(fuzz_text[k]);
    }
    for (int k = 0; k < ntest; k++) {
        test_text[k] = strstr(test_paths[k], "test_fuzz_coverage.c") ? NULL : slurp(test_paths[k]);
        if (test_text[k] != NULL)
            strip_comments(test_text[k]);
    }
    for (int f = 0; f < nfun; f++) {
        int fuzzed = 0, tested = 0;
        for (int k = 0; k < nfuzz && !fuzzed; k++)
            fuzzed = fuzz_text[k] != NULL && calls(fuzz_text[k], names[f]);
        for (int k = 0; k < ntest && !tested; k++)
            tested = test_text[k] != NULL && calls(test_text[k], names[f]);
        if (!fuzzed)
            fprintf(stderr, "%s is called by no fuzz target (csrc/fuzz/fuzz_*.c)\n", names[f]);
        if (!tested)
            fprintf(stderr, "%s is called by no C test (csrc/tests/test_*.c)\n", names[f]);
        CHECK(&st, fuzzed);
        CHECK(&st, tested);
    }

    /* every target is in fuzz.sh's TARGETS list, and every listed one exists */
    snprintf(path, sizeof path, "%stools/fuzz.sh", root);
    char *script = slurp(path);
    CHECK(&st, script != NULL);
    const char *list = script != NULL ? strstr(script, "\nTARGETS_ALL=(") : NULL;
    CHECK(&st, list != NULL);
    if (list != NULL) {
        const char *close = strchr(list, ')');
        CHECK(&st, close != NULL);
        for (int k = 0; k < nfuzz && close != NULL; k++) {
            const char *base = strrchr(fuzz_paths[k], '/') + 1;
            char name[256];
            snprintf(name, sizeof name, "%.*s", (int)(strlen(base) - 2), base);
            int found = 0;
            for (const char *p = strstr(list, name); p != NULL && p < close;
                 p = strstr(p + 1, name))
                if (!ident_char(p[-1]) && !ident_char(p[strlen(name)]))
                    found = 1;
            if (!found)
                fprintf(stderr, "%s is missing from TARGETS_ALL in csrc/tools/fuzz.sh\n", name);
            CHECK(&st, found);
        }
        int listed = 0;
        for (const char *p = strstr(list, "fuzz_"); p != NULL && close != NULL && p < close;
             p = strstr(p + 1, "fuzz_")) {
            listed++;
            size_t len = 0;
            while (ident_char(p[len]))
                len++;
            snprintf(path, sizeof path, "%sfuzz/%.*s.c", root, (int)len, p);
            FILE *f = fopen(path, "rb");
            if (f == NULL)
                fprintf(stderr, "fuzz.sh lists %.*s, but %s does not exist\n", (int)len, p, path);
            CHECK(&st, f != NULL);
            if (f != NULL)
                fclose(f);
        }
        CHECK(&st, listed == nfuzz);
    }
    printf("fuzz coverage: %d public functions, %d fuzz targets, %d C tests\n", nfun, nfuzz,
           ntest);
    free(script);
    free(header);
    for (int k = 0; k < nfuzz; k++)
        free(fuzz_text[k]);
    for (int k = 0; k < ntest; k++)
        free(test_text[k]);
    return check_summary(&st, "fuzz coverage test");
}
