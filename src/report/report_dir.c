/* levrep_from_dir: the report of a sweep folder (docs/design.md, "Interface contract"): DIR/sweep.json
 * and DIR/cases/<k>/summary.json, in case order; a k without a summary (not
 * run yet, or unreadable) is listed as missing. */
#include "report/report_int.h"
#include "util/util_json.h"
#include "util/util_outfile.h"

#include <json-c/json.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_JSON (64L << 20)   /* a summary or sweep.json larger than this is refused */

/* One read buffer for every summary (10 000 cases: one allocation, not one
 * 64 KB buffer grown to 128 KB per file). */
typedef struct {
    char *s;
    size_t cap;
} ReadBuf;

/* The whole of a regular file into rb, NUL-terminated; *len its length.  0,
 * or -1 with errno set: ENOENT no such file, EINVAL not a regular file (a
 * FIFO is opened without blocking and refused, never read), EFBIG larger
 * than MAX_JSON, EIO a read error, ENOMEM. */
static int read_file(const char *path, ReadBuf *rb, size_t *len)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return -1;
    struct stat st;
    int e = 0;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
        e = EINVAL;
    else if (st.st_size > MAX_JSON)
        e = EFBIG;
    size_t n = 0;
    /* sized by fstat; a file that grows meanwhile is read on up to MAX_JSON */
    for (size_t want = e ? 0 : (size_t)st.st_size + 1; !e;) {
        if (want + 1 > rb->cap) {
            size_t cap = rb->cap ? rb->cap : 65536;
            while (cap < want + 1)
                cap *= 2;
            char *t = cap > (size_t)MAX_JSON + 2 ? NULL : realloc(rb->s, cap);
            if (!t) {
                e = cap > (size_t)MAX_JSON + 2 ? EFBIG : ENOMEM;
                break;
            }
            rb->s = t;
            rb->cap = cap;
        }
        ssize_t got = read(fd, rb->s + n, rb->cap - 1 - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            e = EIO;
        if (got <= 0)
            break;
        n += (size_t)got;
        if (n == rb->cap - 1)
            want = rb->cap;   /* full: it grew since fstat */
    }
    close(fd);
    if (e) {
        errno = e;
        return -1;
    }
    rb->s[n] = '\0';
    *len = n;
    return 0;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

static int cmp_case(const void *a, const void *b)
{
    int x = ((const LevRepCase *)a)->id, y = ((const LevRepCase *)b)->id;
    return (x > y) - (x < y);
}

/* The case numbers that have a folder in DIR/cases (decimal names), sorted,
 * one each ("007" and "7" name the same case).  The cases 0..N-1 of
 * sweep.json without a folder are not listed here: the caller walks that
 * range (a forged "cases": 99999999 costs no memory). */
static int *case_numbers(const char *dir, int *n_out)
{
    int n = 0, cap = 64;
    int *v = malloc((size_t)cap * sizeof *v);
    if (!v)
        return NULL;
    char p[4096];
    snprintf(p, sizeof p, "%s/cases", dir);
    DIR *d = opendir(p);
    struct dirent *e;
    while (d && (e = readdir(d))) {
        char *end;
        long k = strtol(e->d_name, &end, 10);
        if (!e->d_name[0] || *end || e->d_name[0] == '-' || e->d_name[0] == '+' || k > INT_MAX)
            continue;
        if (n == cap) {
            int *t = realloc(v, (size_t)(cap *= 2) * sizeof *v);
            if (!t) {
                free(v);
                closedir(d);
                return NULL;
            }
            v = t;
        }
        v[n++] = (int)k;
    }
    if (d)
        closedir(d);
    qsort(v, (size_t)n, sizeof *v, cmp_int);
    int m = 0;
    for (int k = 0; k < n; k++)
        if (!m || v[m - 1] != v[k])
            v[m++] = v[k];
    *n_out = m;
    return v;
}

/* The path of `to` relative to the folder `from` (both absolute, normalized). */
static void relative(char *out, size_t size, const char *from, const char *to)
{
    size_t common = 0, k = 0;
    for (; from[k] && from[k] == to[k]; k++)
        if (from[k] == '/')
            common = k;
    if (!from[k] && (to[k] == '/' || !to[k]))
        common = k;
    else if (!strcmp(from, "/"))
        common = 0;
    out[0] = '\0';
    size_t n = 0;
    for (const char *p = from + common; *p; p++)
        if (*p == '/' && p[1])
            n += (size_t)snprintf(out + n, n < size ? size - n : 0, "../");
    const char *rest = to + common;
    while (*rest == '/')
        rest++;
    snprintf(out + (n < size ? n : size - 1), n < size ? size - n : 1, "%s", *rest ? rest : ".");
}

/* cases/K, seen from the HTML file's folder (rel: the sweep folder from
 * there); 0, or -1 when it does not fit. */
static int case_rel_of(char *out, size_t size, const char *rel, int k)
{
    if (!strcmp(rel, "."))
        return snprintf(out, size, "cases/%d", k) < (int)size ? 0 : -1;
    return snprintf(out, size, "%s/cases/%d", rel, k) < (int)size ? 0 : -1;
}

/* The folders' summaries, read and parsed on several threads (report_par.c),
 * then added in case order as one thread would. */
enum { PARSED, NO_SUMMARY, NOT_READ, TOO_LONG };
typedef struct {
    const LevReport *r;
    const char *dir, *rel;
    const int *ks;
    ReadBuf *bufs;      /* one per thread */
    struct json_tokener **toks;   /* one per thread, made on first use */
    LevRepCase *cases;  /* [i]: the parsed case when state[i] is PARSED */
    int *state;
    char **why;         /* [i]: why case i is listed as missing, or NULL */
} FolderJob;

static void parse_folder(void *ctx, int thread, int i)
{
    FolderJob *j = ctx;
    char p[4200], case_rel[4096], why[600];
    int k = j->ks[i];
    if (case_rel_of(case_rel, sizeof case_rel, j->rel, k) != 0) {
        j->state[i] = TOO_LONG;
        return;
    }
    snprintf(p, sizeof p, "%s/cases/%d/summary.json", j->dir, k);
    size_t len;
    if (read_file(p, &j->bufs[thread], &len) != 0) {
        j->state[i] = errno == ENOENT ? NO_SUMMARY : NOT_READ;
        if (errno != ENOENT) {
            snprintf(why, sizeof why, "summary.json: %s",
                     errno == EINVAL ? "not a regular file" : strerror(errno));
            j->why[i] = levrep_strdup(why);
        }
        return;
    }
    if (!j->toks[thread])
        j->toks[thread] = lev_json_tokener_new();   /* NULL: one per file (slower, same checks) */
    /* strlen: the text ends at a NUL byte, as a C string does */
    if (levrep_case_parse(j->r, &j->cases[i], j->bufs[thread].s, strlen(j->bufs[thread].s),
                          case_rel, j->toks[thread], why, sizeof why) != 0) {
        j->state[i] = NOT_READ;
        j->why[i] = levrep_strdup(why);
        return;
    }
    j->cases[i].id = k;   /* the folder names the case */
    j->state[i] = PARSED;
}

static int add_folders(LevReport *r, const char *dir, const char *rel, const int *ks, int n,
                       ReadBuf *rb, char *err, size_t err_size)
{
    int nt = levrep_threads();
    FolderJob j = {.r = r, .dir = dir, .rel = rel, .ks = ks};
    j.bufs = calloc((size_t)nt, sizeof *j.bufs);
    j.toks = calloc((size_t)nt, sizeof *j.toks);
    j.cases = calloc((size_t)(n ? n : 1), sizeof *j.cases);
    j.state = calloc((size_t)(n ? n : 1), sizeof *j.state);
    j.why = calloc((size_t)(n ? n : 1), sizeof *j.why);
    int rc = j.bufs && j.toks && j.cases && j.state && j.why ? 0 : -1;
    if (rc != 0)
        snprintf(err, err_size, "report: out of memory");
    else {
        j.bufs[0] = *rb;   /* the caller's buffer is thread 0's */
        levrep_parallel(n, parse_folder, &j);
        *rb = j.bufs[0];
    }
    for (int i = 0; i < n && rc == 0; i++) {
        char case_rel[4096];
        if (j.state[i] == TOO_LONG || case_rel_of(case_rel, sizeof case_rel, rel, ks[i]) != 0) {
            snprintf(err, err_size, "report: %s: path too long", rel);
            rc = -1;
        } else if (j.state[i] != PARSED) {
            rc = levrep_add_missing(r, ks[i], case_rel, j.why[i], err, err_size);
        } else if (levrep_case_adopt(r, &j.cases[i]) != 0) {
            rc = levrep_add_missing(r, ks[i], case_rel, "report: out of memory", err, err_size);
        }
    }
    for (int i = 0; i < n && j.cases && j.why; i++) {
        levrep_case_free(&j.cases[i]);   /* those not adopted */
        free(j.why[i]);
    }
    for (int t = 1; t < nt && j.bufs; t++)
        free(j.bufs[t].s);
    for (int t = 0; t < nt && j.toks; t++)
        if (j.toks[t])
            json_tokener_free(j.toks[t]);
    free(j.bufs);
    free(j.toks);
    free(j.cases);
    free(j.state);
    free(j.why);
    return rc;
}

int levrep_from_dir(const char *dir, const char *html_path, char *err, size_t err_size)
{
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        snprintf(err, err_size, "%s: not a folder", dir);
        return -1;
    }
    /* the folder is the program's: no link inside it is written through
     * (detail.js of each case; util/util_outfile.h) */
    if (lev_outdir_own(dir, err, err_size) != 0)
        return -1;
    char def[4096], p[4096];
    if (!html_path) {
        snprintf(def, sizeof def, "%s/report.html", dir);
        html_path = def;
    }
    /* where the cases are, seen from the HTML file's folder */
    char dir_abs[PATH_MAX], html_dir_abs[PATH_MAX], html_dir[4096], rel[4096];
    const char *slash = strrchr(html_path, '/');
    snprintf(html_dir, sizeof html_dir, "%.*s", slash ? (int)(slash - html_path) : 1,
             slash ? html_path : ".");
    if (slash == html_path)
        snprintf(html_dir, sizeof html_dir, "/");
    if (!realpath(dir, dir_abs)) {
        snprintf(err, err_size, "%s: %s", dir, strerror(errno));
        return -1;
    }
    if (!realpath(html_dir, html_dir_abs)) {
        snprintf(err, err_size, "%s: %s", html_path, strerror(errno));
        return -1;
    }
    relative(rel, sizeof rel, html_dir_abs, dir_abs);

    snprintf(p, sizeof p, "%s/sweep.json", dir);
    ReadBuf rb = {0};
    size_t len;
    const char *meta = read_file(p, &rb, &len) == 0 ? rb.s : NULL;
    if (!meta && errno != ENOENT) {
        snprintf(err, err_size, "%s: %s", p, errno == EINVAL ? "not a regular file" : strerror(errno));
        free(rb.s);
        return -1;
    }
    char title[512];
    const char *base = strrchr(dir_abs, '/');
    snprintf(title, sizeof title, "levitator sweep: %.480s", base && base[1] ? base + 1 : dir_abs);
    LevReport *r = levrep_create(title, meta, err, err_size);
    if (!r) {
        free(rb.s);
        return -1;
    }
    int n = 0, *ks = case_numbers(dir, &n);
    if (!ks) {
        free(rb.s);
        snprintf(err, err_size, "report: out of memory");
        levrep_destroy(r);
        return -1;
    }
    int rc = 0;
    /* in case order: the cases of sweep.json (a folder or missing), then the
     * folders past them */
    long n_meta = r->n_cases_meta > 0 ? r->n_cases_meta : 0;
    int fi = 0;
    for (long k = 0; k < n_meta && rc == 0; k++) {
        if (fi < n && ks[fi] == k) {
            fi++;
            continue;   /* read below, with the other folders */
        }
        if (r->n_missing_listed >= LEVREP_MAX_MISSING_ROWS) {
            /* the rest of the range counted at once: no row for them anyway */
            long folders = 0;
            for (int j = fi; j < n && ks[j] < n_meta; j++)
                folders++;
            r->n_missing_unlisted += (n_meta - k) - folders;
            break;
        }
        char case_rel[4096];
        if (!strcmp(rel, ".")) snprintf(case_rel, sizeof case_rel, "cases/%ld", k);
        else snprintf(case_rel, sizeof case_rel, "%.3000s/cases/%ld", rel, k);
        rc = levrep_add_missing(r, (int)k, case_rel, NULL, err, err_size);
    }
    if (rc == 0)
        rc = add_folders(r, dir, rel, ks, n, &rb, err, err_size);
    free(rb.s);
    free(ks);
    if (rc == 0) {
        qsort(r->cases, (size_t)r->n_cases, sizeof *r->cases, cmp_case);   /* case order */
        rc = levrep_write(r, html_path, err, err_size);
    }
    levrep_destroy(r);
    return rc;
}
