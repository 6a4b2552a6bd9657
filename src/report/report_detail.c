/* The detail of one case, opened by a click in the report: written to the
 * case folder as detail.js, a call window.levReportDetail(k, {...}) that a
 * <script> tag loads (file:// pages may not fetch()).  Traces come from the
 * case's run.csv when present (decimated), else from the summary's trace;
 * events from its events.csv. */
#include "report/report_int.h"
#include "util/util_csvread.h"
#include "util/util_outfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DETAIL_MAX_POINTS 2000   /* trace points per series in detail.js */

/* True when the file at path holds exactly the n bytes of s. */
static bool same_bytes(const char *path, const char *s, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return false;
    bool same = true;
    char buf[8192];
    size_t off = 0, got;
    while (same && (got = fread(buf, 1, sizeof buf, f)) > 0) {
        same = off + got <= n && memcmp(buf, s + off, got) == 0;
        off += got;
    }
    same = same && !ferror(f) && off == n;
    fclose(f);
    return same;
}
#define DETAIL_MAX_EVENTS 1000   /* events listed (the count says how many in all) */

static void float_list(LevRepBuf *b, const float *v, int n)
{
    levrep_buf_puts(b, "[");
    for (int i = 0; i < n; i++) {
        if (i) levrep_buf_add(b, ",", 1);
        levrep_buf_json_num(b, v[i], 6);
    }
    levrep_buf_puts(b, "]");
}

static void tail(LevRepBuf *b, const LevRepCase *c)
{
    levrep_buf_printf(b, ",\"case\":%d,\"verdict\":\"%s\",\"exit\":%d,", c->id,
                      levrep_verdict_names[c->verdict], c->exit_code);
    levrep_buf_puts(b, c->extra_json ? c->extra_json : "\"expectations\":[],\"control\":null");
    levrep_buf_puts(b, ",\"sim_time\":");
    levrep_buf_json_num(b, c->sim_time, 6);
    levrep_buf_puts(b, ",\"wall_time\":");
    levrep_buf_json_num(b, c->wall_time, 4);
}

static void summary_traces(LevRepBuf *b, const LevRepCase *c)
{
    levrep_buf_puts(b, "\"src\":\"summary\",\"t\":");
    float_list(b, c->tr_t, c->n_trace);
    levrep_buf_puts(b, ",\"y\":");
    float_list(b, c->tr_y, c->n_trace);
    if (c->tr_v) {
        levrep_buf_puts(b, ",\"v\":");
        float_list(b, c->tr_v, c->n_trace);
    }
    if (c->tr_sp) {
        levrep_buf_puts(b, ",\"setpoint\":");
        float_list(b, c->tr_sp, c->n_trace);
    }
}

void levrep_detail_from_summary(LevRepBuf *b, const LevRepCase *c)
{
    levrep_buf_puts(b, "{");
    summary_traces(b, c);
    tail(b, c);
    levrep_buf_puts(b, "}");
}

/* The rows kept of n: all when few, else the min and max of y in each of
 * DETAIL_MAX_POINTS/2 buckets. Returns the count written into keep. */
static int decimate(const LevCsvTable *t, int cy, int *keep)
{
    int n = t->n_rows, m = 0;
    if (n <= DETAIL_MAX_POINTS || cy < 0) {
        int step = n <= DETAIL_MAX_POINTS ? 1 : (n + DETAIL_MAX_POINTS - 1) / DETAIL_MAX_POINTS;
        for (int i = 0; i < n; i += step)
            keep[m++] = i;
        return m;
    }
    int nb = DETAIL_MAX_POINTS / 2;
    for (int bk = 0; bk < nb; bk++) {
        int i0 = (int)((long)bk * n / nb), i1 = (int)((long)(bk + 1) * n / nb);
        int imin = i0, imax = i0;
        for (int i = i0; i < i1; i++) {
            double y = t->data[(size_t)i * t->n_cols + cy];
            if (y < t->data[(size_t)imin * t->n_cols + cy]) imin = i;
            if (y > t->data[(size_t)imax * t->n_cols + cy]) imax = i;
        }
        keep[m++] = imin < imax ? imin : imax;
        if (imin != imax)
            keep[m++] = imin < imax ? imax : imin;
    }
    return m;
}

static const char *const SERIES[] = {"t", "y", "v", "vy", "omega", "i_a", "setpoint", "v_cmd"};
#define N_SERIES (int)(sizeof SERIES / sizeof *SERIES)
#define MAX_COLS 64

/* The header of run.csv (its first line that is not blank or a comment),
 * split into at most MAX_COLS trimmed names in line; returns the count. */
static int csv_header(const char *path, char *line, size_t size, char **names)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 0;
    int n = 0;
    while (fgets(line, (int)size, fp)) {
        char *p = line + strspn(line, " \t");
        if (*p == '#' || *p == '\n' || *p == '\r' || !*p)
            continue;
        p[strcspn(p, "#\r\n")] = '\0';
        while (p && n < MAX_COLS) {
            char *comma = strchr(p, ',');
            if (comma) *comma = '\0';
            p += strspn(p, " \t");
            size_t len = strlen(p);
            while (len && (p[len - 1] == ' ' || p[len - 1] == '\t')) p[--len] = '\0';
            names[n++] = p;
            p = comma ? comma + 1 : NULL;
        }
        break;
    }
    fclose(fp);
    return n;
}

/* Traces from run.csv: t plus every series the page draws. The columns are
 * read up to the last one drawn: those past it (the observer's state) are nan
 * before the observer starts, which the numeric reader refuses. 0, or -1. */
static int csv_traces(LevRepBuf *b, const char *path, const char *name, char *err, size_t err_size)
{
    char header[LEV_CSV_MAX_LINE + 2], *names[MAX_COLS];
    int n_names = csv_header(path, header, sizeof header, names), last = -1;
    for (int k = 0; k < n_names; k++)
        for (int s = 0; s < N_SERIES; s++)
            if (!strcmp(names[k], SERIES[s]))
                last = k;
    if (last < 0) {
        snprintf(err, err_size, "%s: no header naming t, y, ...", name);
        return -1;
    }
    LevCsvOptions opt = {.names = (const char *const *)names, .n_names = last + 1, .ignore_extra = true};
    LevCsvTable t;
    LevCsvError ce;
    if (lev_csvread_opt(path, &opt, &t, &ce) != 0) {
        snprintf(err, err_size, "%.100s:%d: %.100s%s%.300s", name, ce.line, ce.where, ce.where[0] ? ": " : "", ce.what);
        return -1;
    }
    int ct = lev_csvread_col(&t, "t"), cy = lev_csvread_col(&t, "y");
    if (ct < 0 || cy < 0 || t.n_rows == 0) {
        snprintf(err, err_size, "%s: no rows with columns t and y", name);
        lev_csvread_free(&t);
        return -1;
    }
    int *keep = malloc((size_t)t.n_rows * sizeof *keep);
    if (!keep) {
        lev_csvread_free(&t);
        snprintf(err, err_size, "%s: out of memory", name);
        return -1;
    }
    int m = decimate(&t, cy, keep);
    levrep_buf_puts(b, "\"src\":");
    levrep_buf_json_str(b, name);
    levrep_buf_printf(b, ",\"rows\":%d", t.n_rows);
    for (int s = 0; s < N_SERIES; s++) {
        int col = lev_csvread_col(&t, SERIES[s]);
        if (col < 0)
            continue;
        levrep_buf_printf(b, ",\"%s\":[", SERIES[s]);
        for (int i = 0; i < m; i++) {
            if (i) levrep_buf_add(b, ",", 1);
            levrep_buf_json_num(b, t.data[(size_t)keep[i] * t.n_cols + col], 6);
        }
        levrep_buf_puts(b, "]");
    }
    free(keep);
    lev_csvread_free(&t);
    return 0;
}

/* events.csv: start,end,kind,impact_speed,peak_penetration (kind is text,
 * so not for the numeric reader). Writes "events":[[..]],"n_events":N. */
static int csv_events(LevRepBuf *b, const char *path, const char *name, char *err, size_t err_size)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        snprintf(err, err_size, "%s: cannot open", name);
        return -1;
    }
    char line[512];
    int n = 0, lineno = 0;
    levrep_buf_puts(b, "\"events\":[");
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (!line[0] || line[0] == '#' || (lineno == 1 && !strncmp(line, "start", 5)))
            continue;
        char *f[5] = {0};
        int nf = 0;
        for (char *p = line; nf < 5;) {
            f[nf++] = p;
            char *comma = strchr(p, ',');
            if (!comma)
                break;
            *comma = '\0';
            p = comma + 1;
        }
        if (nf < 3)
            continue;
        if (n < DETAIL_MAX_EVENTS) {
            levrep_buf_puts(b, n ? ",[" : "[");
            for (int k = 0; k < 5; k++) {
                if (k) levrep_buf_puts(b, ",");
                double x;
                if (k == 2) levrep_buf_json_str(b, f[2]);
                else if (k < nf && f[k] && lev_csvread_number(f[k], &x) == 0) levrep_buf_json_num(b, x, 7);
                else levrep_buf_puts(b, "null");
            }
            levrep_buf_puts(b, "]");
        }
        n++;
    }
    fclose(fp);
    levrep_buf_printf(b, "],\"n_events\":%d", n);
    return 0;
}

static bool exists(const char *p)
{
    FILE *fp = fopen(p, "r");
    if (fp) fclose(fp);
    return fp != NULL;
}

void levrep_detail_text(LevRepBuf *b, const LevRepCase *c, const char *dir_abs)
{
    char path[4096], why[640];
    levrep_buf_printf(b, "window.levReportDetail(%d, {", c->id);
    bool traced = false;
    const char *csv = c->outputs[LEVREP_OUT_CSV], *ev = c->outputs[LEVREP_OUT_EVENTS];
    if (csv && snprintf(path, sizeof path, "%s/%s", dir_abs, csv) < (int)sizeof path && exists(path)) {
        size_t mark = b->n;
        if (csv_traces(b, path, csv, why, sizeof why) == 0) {
            traced = true;
        } else if (!b->oom) {   /* an unreadable CSV: the summary's trace, and why */
            b->n = mark;
            b->s[b->n] = '\0';
            levrep_buf_puts(b, "\"csv_error\":");
            levrep_buf_json_str(b, why);
            levrep_buf_puts(b, ",");
        }
    }
    if (!traced)
        summary_traces(b, c);
    if (ev && snprintf(path, sizeof path, "%s/%s", dir_abs, ev) < (int)sizeof path && exists(path)) {
        levrep_buf_puts(b, ",");
        if (csv_events(b, path, ev, why, sizeof why) != 0) {
            levrep_buf_puts(b, "\"events_error\":");
            levrep_buf_json_str(b, why);
        }
    }
    tail(b, c);
    levrep_buf_puts(b, "});\n");
}

int levrep_detail_commit(LevRepBuf *b, const char *dir_abs, char *err, size_t err_size)
{
    char path[4096];
    if (b->oom || snprintf(path, sizeof path, "%s/detail.js", dir_abs) >= (int)sizeof path) {
        levrep_buf_free(b);
        snprintf(err, err_size, "%s/detail.js: out of memory or path too long", dir_abs);
        return -1;
    }
    /* a finished case's folder stays untouched when its detail did not change
     * (a resumed sweep rebuilds the report without rewriting the cases) */
    if (same_bytes(path, b->s, b->n)) {
        levrep_buf_free(b);
        return 0;
    }
    LevOutFile f;
    if (lev_outfile_open(&f, path, err, err_size) != 0) {
        levrep_buf_free(b);
        return -1;
    }
    size_t n = b->n, w = fwrite(b->s, 1, n, f.fp);
    levrep_buf_free(b);
    if (w != n) {
        snprintf(err, err_size, "%s: write failed", path);
        lev_outfile_abort(&f);
        return -1;
    }
    return lev_outfile_commit(&f, err, err_size);
}

int levrep_write_detail(const LevRepCase *c, const char *dir_abs, char *err, size_t err_size)
{
    LevRepBuf b = {0};
    levrep_detail_text(&b, c, dir_abs);
    return levrep_detail_commit(&b, dir_abs, err, err_size);
}
