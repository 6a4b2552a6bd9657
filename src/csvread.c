/* Numeric CSV reader (see csvread.h). */
#include "csvread.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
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

int lev_csvread(const char *path, LevCsvTable *t, char *err, size_t err_size)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, err_size, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    char *buf = NULL;
    size_t cap = 0;
    ssize_t len;
    int lineno = 0, cap_rows = 0;
    while ((len = getline(&buf, &cap, f)) >= 0) {
        lineno++;
        char *s = trim(buf);
        if (*s == '\0' || *s == '#')
            continue;
        if (t->n_cols == 0) {   /* header */
            int n = 1;
            for (char *c = s; *c; c++)
                n += *c == ',';
            t->names = calloc((size_t)n, sizeof *t->names);
            if (!t->names)
                goto oom;
            char *save = NULL, *tok = strtok_r(s, ",", &save);
            while (tok) {
                t->names[t->n_cols] = strdup(trim(tok));
                if (!t->names[t->n_cols])
                    goto oom;
                t->n_cols++;
                tok = strtok_r(NULL, ",", &save);
            }
            if (t->n_cols != n) {
                snprintf(err, err_size, "%s:%d: header: empty column name", path, lineno);
                goto fail;
            }
            continue;
        }
        if (t->n_rows == cap_rows) {
            cap_rows = cap_rows ? 2 * cap_rows : 256;
            double *d = realloc(t->data, sizeof *d * (size_t)cap_rows * (size_t)t->n_cols);
            if (!d)
                goto oom;
            t->data = d;
            int *l = realloc(t->line, sizeof *l * (size_t)cap_rows);
            if (!l)
                goto oom;
            t->line = l;
        }
        double *row = t->data + (size_t)t->n_rows * (size_t)t->n_cols;
        char *p = s;
        for (int c = 0; c < t->n_cols; c++) {
            char *end = strchr(p, ',');
            if (end)
                *end = '\0';
            else if (c < t->n_cols - 1) {
                snprintf(err, err_size, "%s:%d: %s: missing (the row has %d of %d columns)",
                         path, lineno, t->names[c + 1], c + 1, t->n_cols);
                goto fail;
            }
            char *field = trim(p), *stop;
            errno = 0;
            double x = strtod(field, &stop);
            if (*field == '\0' || *stop != '\0' || errno == ERANGE || !isfinite(x)) {
                snprintf(err, err_size, "%s:%d: %s: not a finite number: '%s'", path, lineno,
                         t->names[c], field);
                goto fail;
            }
            row[c] = x;
            p = end ? end + 1 : p + strlen(p);
            if (c == t->n_cols - 1 && end) {
                snprintf(err, err_size, "%s:%d: row: more than the header's %d columns", path,
                         lineno, t->n_cols);
                goto fail;
            }
        }
        t->line[t->n_rows++] = lineno;
    }
    if (t->n_cols == 0) {
        snprintf(err, err_size, "%s: no header line", path);
        goto fail;
    }
    free(buf);
    fclose(f);
    return 0;
oom:
    snprintf(err, err_size, "%s: out of memory", path);
fail:
    free(buf);
    fclose(f);
    lev_csvread_free(t);
    return -1;
}
