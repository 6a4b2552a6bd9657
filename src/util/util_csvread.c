/* Numeric CSV reader (see util_csvread.h). */
#include "util/util_csvread.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

void lev_csvread_free(LevCsvTable *t)
{
    for (int i = 0; i < t->n_cols; i++)
        free(t->names[i]);
    free(t->names);
    free(t->data);
    free(t->line);
    memset(t, 0, sizeof *t);
}

int lev_csvread_col(const LevCsvTable *t, const char *name)
{
    for (int i = 0; i < t->n_cols; i++)
        if (!strcmp(t->names[i], name))
            return i;
    return -1;
}

/* Fill *e (if any) and return -1. */
static int fail(LevCsvError *e, int line, const char *where, const char *fmt, ...)
{
    if (!e)
        return -1;
    e->line = line;
    snprintf(e->where, sizeof e->where, "%s", where ? where : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->what, sizeof e->what, fmt, ap);
    va_end(ap);
    return -1;
}

/* One line of f into buf (max + 1 bytes), without its newline.
 * 1: a line; 0: end of file; -1: longer than max characters; -2: a read
 * error (errno); -3: a NUL byte (not a text file). */
static int read_line(FILE *f, char *buf, int max)
{
    int n = 0, ch;
    bool nul = false;
    while ((ch = getc(f)) != EOF && ch != '\n') {
        if (n == max)
            return -1;
        nul |= ch == '\0';
        buf[n++] = (char)ch;
    }
    buf[n] = '\0';
    if (ch == EOF && ferror(f))
        return -2;
    if (ch == EOF && n == 0)
        return 0;
    return nul ? -3 : 1;
}

/* Split s at ',' in place into at most cap trimmed fields; returns how many. */
static int split(char *s, char **fld, int cap)
{
    int n = 0;
    for (;;) {
        char *comma = strchr(s, ',');
        if (comma)
            *comma = '\0';
        if (n < cap)
            fld[n] = trim(s);
        n++;
        if (!comma)
            return n < cap ? n : cap;
        s = comma + 1;
    }
}

int lev_csvread_number(const char *s, double *x)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return 1;
    if (!isfinite(v))
        return 2;
    *x = v;
    return 0;
}

/* Split s in place at runs of blanks and tabs into at most cap fields. */
static int split_ws(char *s, char **fld, int cap)
{
    int n = 0;
    while (*s) {
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s)
            break;
        if (n < cap)
            fld[n] = s;
        n++;
        while (*s && *s != ' ' && *s != '\t')
            s++;
        if (*s)
            *s++ = '\0';
    }
    return n < cap ? n : cap;
}

/* The columns of *t: from opt->names, from the header fields, or "1".."n". */
static int set_names(LevCsvTable *t, const LevCsvOptions *o, char **fld, int n_f, bool header)
{
    int n = o->names ? o->n_names : n_f;
    t->names = calloc((size_t)n, sizeof *t->names);
    if (!t->names)
        return -1;
    for (int c = 0; c < n; c++) {
        char num[16];
        snprintf(num, sizeof num, "%d", c + 1);
        const char *name = o->names ? o->names[c] : header ? fld[c] : num;
        if (!(t->names[c] = strdup(name)))
            return -1;
        t->n_cols = c + 1;
    }
    return 0;
}

/* "a,b,c" from the caller's names, into buf. */
static void join_names(const LevCsvOptions *o, char *buf, size_t size)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int c = 0; c < o->n_names && len + 1 < size; c++) {
        int w = snprintf(buf + len, size - len, "%s%s", c ? "," : "", o->names[c]);
        if (w < 0)
            break;
        len += (size_t)w;
    }
}

/* The first line that holds fields: the header (names from it, or from
 * o->names when given), or with o->header_optional a first row of numbers
 * (*header false; the columns named by set_names).  0, or fail()'s -1 with
 * e filled. */
static int first_line(LevCsvTable *t, const LevCsvOptions *o, char **fld, int n_f, int lineno,
                      const char *expected, const char *raw, bool *header_out, LevCsvError *e)
{
    double x;
    bool header = !o->header_optional || lev_csvread_number(fld[0], &x) == 1;
    *header_out = header;
    if (header && !o->names)
        for (int c = 0; c < n_f; c++)
            if (fld[c][0] == '\0')
                return fail(e, lineno, "header", "empty column name");
    if (set_names(t, o, fld, n_f, header) != 0)
        return fail(e, lineno, NULL, "out of memory");
    if (header) {
        t->header_line = lineno;
        if (n_f < t->n_cols)
            return fail(e, lineno, NULL, "expected '%s' (got '%s')", expected, raw);
    }
    return 0;
}

/* Room for more rows: the capacity *cap_rows doubled (256 at first), data
 * and line grown to it.  0, or fail()'s -1 ("too many rows", out of memory). */
static int grow_rows(LevCsvTable *t, int *cap_rows, int lineno, LevCsvError *e)
{
    if (*cap_rows >= INT_MAX / 4)
        return fail(e, lineno, "row", "too many rows");
    int nc = *cap_rows ? 2 * *cap_rows : 256;
    if ((size_t)nc > SIZE_MAX / sizeof(double) / (size_t)t->n_cols)
        return fail(e, lineno, "row", "too many rows");
    double *d = realloc(t->data, sizeof *d * (size_t)nc * (size_t)t->n_cols);
    if (d)
        t->data = d;
    int *l = d ? realloc(t->line, sizeof *l * (size_t)nc) : NULL;
    if (l)
        t->line = l;
    if (!d || !l)
        return fail(e, lineno, NULL, "out of memory");
    *cap_rows = nc;
    return 0;
}

/* One data row: its fields as numbers into the next row of t->data (with
 * o->nan_missing, "nan" is NAN), its line number into t->line.  0, or
 * fail()'s -1 naming the column ("not a number", "not a finite number"). */
static int read_row(LevCsvTable *t, const LevCsvOptions *o, char **fld, int lineno,
                    LevCsvError *e)
{
    double *row = t->data + (size_t)t->n_rows * (size_t)t->n_cols;
    for (int c = 0; c < t->n_cols; c++) {
        int k = lev_csvread_number(fld[c], &row[c]);
        if (k == 2 && o->nan_missing &&
            (!strcmp(fld[c], "nan") || !strcmp(fld[c], "-nan"))) {
            row[c] = NAN;
            k = 0;
        }
        if (k)
            return fail(e, lineno, t->names[c], "%s: '%s'",
                        k == 2 ? "not a finite number" : "not a number", fld[c]);
    }
    t->line[t->n_rows++] = lineno;
    return 0;
}

int lev_csvread_opt(const char *path, const LevCsvOptions *opt, LevCsvTable *t, LevCsvError *e)
{
    static const LevCsvOptions defaults = { 0 };
    const LevCsvOptions *o = opt ? opt : &defaults;
    const int max = o->max_line > 0 ? o->max_line : LEV_CSV_MAX_LINE;
    memset(t, 0, sizeof *t);
    if (e)
        memset(e, 0, sizeof *e);
    if (o->names && (o->n_names < 1 || o->n_names > max))
        return fail(e, 0, NULL, "bad options: n_names %d", o->n_names);
    FILE *f = fopen(path, "re");
    if (!f) {
        if (e)
            e->sys_errno = errno;
        return fail(e, 0, NULL, "cannot open: %s", strerror(errno));
    }
    /* a line of max characters has at most max + 1 fields */
    char *buf = malloc((size_t)max + 1), *raw = malloc((size_t)max + 1);
    char **fld = malloc(sizeof *fld * ((size_t)max + 1));
    char expected[256] = "";
    if (o->names)
        join_names(o, expected, sizeof expected);
    int lineno = 0, cap_rows = 0, rc = 0;
    bool have_cols = false;
    if (!buf || !raw || !fld) {
        rc = fail(e, 0, NULL, "out of memory");
        goto done;
    }
    for (;;) {
        if (lineno == INT_MAX) {
            rc = fail(e, lineno, "row", "too many lines");
            break;
        }
        int got = read_line(f, buf, max);
        if (got == 0)
            break;
        lineno++;
        if (got == -1) {
            rc = fail(e, lineno, NULL, "line longer than %d characters", max);
            break;
        }
        if (got == -2) {
            if (e)
                e->sys_errno = errno;
            rc = fail(e, 0, NULL, "cannot read: %s", strerror(errno));
            break;
        }
        if (got == -3) {
            rc = fail(e, lineno, NULL, "a NUL byte (not a text file)");
            break;
        }
        char *hash = strchr(buf, '#');
        if (hash)
            *hash = '\0';
        char *s = trim(buf);
        if (*s == '\0')
            continue;
        strcpy(raw, s);
        int n_f = o->whitespace && !strchr(s, ',') ? split_ws(s, fld, max + 1)
                                                   : split(s, fld, max + 1);

        if (!have_cols) {
            bool header;
            rc = first_line(t, o, fld, n_f, lineno, expected, raw, &header, e);
            if (rc != 0)
                break;
            have_cols = true;
            if (header)
                continue;
        }

        if (n_f < t->n_cols) {
            if (o->names)
                rc = fail(e, lineno, NULL, "expected '%s' (got '%s')", expected, raw);
            else
                rc = fail(e, lineno, t->names[n_f], "missing (the row has %d of %d columns)", n_f,
                          t->n_cols);
            break;
        }
        if (n_f > t->n_cols && !o->ignore_extra) {
            rc = fail(e, lineno, "row", "more than the %s's %d columns",
                      t->header_line ? "header" : "first row", t->n_cols);
            break;
        }
        if (o->max_rows > 0 && t->n_rows >= o->max_rows) {
            rc = fail(e, lineno, "row", "more than %d rows", o->max_rows);
            break;
        }
        if (t->n_rows == cap_rows && (rc = grow_rows(t, &cap_rows, lineno, e)) != 0)
            break;
        if ((rc = read_row(t, o, fld, lineno, e)) != 0)
            break;
    }
    if (rc == 0 && !have_cols && !o->header_optional)
        rc = fail(e, 0, NULL, "no header line");
done:
    free(buf);
    free(raw);
    free(fld);
    fclose(f);
    if (rc != 0)
        lev_csvread_free(t);
    return rc;
}

int lev_csvread(const char *path, LevCsvTable *t, char *err, size_t err_size)
{
    LevCsvError e;
    int rc = lev_csvread_opt(path, NULL, t, &e);
    if (rc != 0 && err && err_size) {
        if (e.line > 0 && e.where[0])
            snprintf(err, err_size, "%s:%d: %s: %s", path, e.line, e.where, e.what);
        else if (e.line > 0)
            snprintf(err, err_size, "%s:%d: %s", path, e.line, e.what);
        else if (e.where[0])
            snprintf(err, err_size, "%s: %s: %s", path, e.where, e.what);
        else
            snprintf(err, err_size, "%s: %s", path, e.what);
    }
    return rc;
}
