/* The report page: static counts and a plain table of every case (inside
 * <noscript>, so it costs nothing when JS runs), the cases as one JSON block
 * read by the embedded report.js, and each case folder's detail.js. */
#include "report/report_int.h"
#include "util/util_outfile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

/* 64 symbols that need no escape in JSON or HTML; '.' is a gap. */
static const char SPARK_ALPHABET[] =
    "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz-_";

static bool file_exists(const char *dir, const char *rel, const char *name)
{
    char p[4096];
    if (snprintf(p, sizeof p, "%s/%s/%s", dir, rel, name) >= (int)sizeof p)
        return false;
    struct stat st;
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* The common y range of every sparkline (the rows are comparable). */
static void spark_range(const LevReport *r, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < r->n_cases; k++) {
        const LevRepCase *c = &r->cases[k];
        for (int i = 0; i < c->n_trace; i++) {
            double v[2] = {c->tr_y[i], c->tr_sp ? c->tr_sp[i] : NAN};
            for (int j = 0; j < 2; j++)
                if (isfinite(v[j])) {
                    if (v[j] < *lo) *lo = v[j];
                    if (v[j] > *hi) *hi = v[j];
                }
        }
    }
    if (!(*lo < *hi)) {
        double m = isfinite(*lo) ? *lo : 0;
        *lo = m - 0.5;
        *hi = m + 0.5;
    }
}

/* LEVREP_SPARK symbols: the min and the max of each of LEVREP_SPARK/2
 * buckets, in time order (so a bounce or a spike survives decimation). */
static void spark(LevRepBuf *b, const float *v, int n, double lo, double hi)
{
    char s[LEVREP_SPARK + 1];
    int m = 0;
    if (n <= LEVREP_SPARK) {
        for (int i = 0; i < n; i++)
            s[m++] = isfinite(v[i]) ? SPARK_ALPHABET[(int)lrint((v[i] - lo) / (hi - lo) * 63)] : '.';
    } else {
        for (int bk = 0; bk < LEVREP_SPARK / 2; bk++) {
            int i0 = (int)((long)bk * n / (LEVREP_SPARK / 2));
            int i1 = (int)((long)(bk + 1) * n / (LEVREP_SPARK / 2));
            int imin = -1, imax = -1;
            for (int i = i0; i < i1; i++) {
                if (!isfinite(v[i])) continue;
                if (imin < 0 || v[i] < v[imin]) imin = i;
                if (imax < 0 || v[i] > v[imax]) imax = i;
            }
            int a = imin < imax ? imin : imax, z = imin < imax ? imax : imin;
            s[m++] = a >= 0 ? SPARK_ALPHABET[(int)lrint((v[a] - lo) / (hi - lo) * 63)] : '.';
            s[m++] = z >= 0 ? SPARK_ALPHABET[(int)lrint((v[z] - lo) / (hi - lo) * 63)] : '.';
        }
    }
    s[m] = '\0';
    levrep_buf_json_str(b, s);
}

static const LevRepParam *param_of(const LevRepCase *c, int idx)
{
    for (int k = 0; k < c->n_params; k++)
        if (c->params[k].idx == idx)
            return &c->params[k];
    return NULL;
}

static void case_json(LevRepBuf *b, const LevReport *r, const LevRepCase *c, const char *html_dir,
                      double lo, double hi)
{
    levrep_buf_printf(b, "{\"k\":%d,\"v\":%d", c->id, c->verdict);
    if (c->n_unsettled)
        levrep_buf_printf(b, ",\"us\":%d", c->n_unsettled);
    if (c->dir) {
        levrep_buf_puts(b, ",\"d\":");
        levrep_buf_json_str(b, c->dir);
    }
    if (r->n_params) {
        levrep_buf_puts(b, ",\"p\":[");
        for (int k = 0; k < r->n_params; k++) {
            const LevRepParam *p = param_of(c, k);
            if (k) levrep_buf_puts(b, ",");
            if (p && isfinite(p->value)) levrep_buf_json_num(b, p->value, 8);
            else levrep_buf_json_raw(b, p ? p->text : NULL);
        }
        levrep_buf_puts(b, "]");
    }
    if (c->has_seed)
        levrep_buf_printf(b, ",\"s\":%lld", c->seed);
    if (c->n_fail) {
        levrep_buf_puts(b, ",\"f\":[");
        for (int k = 0; k < c->n_fail; k++) {
            levrep_buf_puts(b, k ? ",[" : "[");
            levrep_buf_json_str(b, c->fail_text[k]);
            levrep_buf_puts(b, ",");
            levrep_buf_json_num(b, c->fail_value[k], 6);
            levrep_buf_puts(b, "]");
        }
        levrep_buf_puts(b, "]");
    }
    if (c->verdict != LEVREP_MISSING) {
        levrep_buf_puts(b, ",\"m\":[");
        for (int k = 0; k < r->n_cols; k++) {
            if (k) levrep_buf_puts(b, ",");
            levrep_buf_json_num(b, c->metric[k], 5);
        }
        levrep_buf_puts(b, "]");
    }
    if (c->error) {
        levrep_buf_puts(b, ",\"e\":");
        levrep_buf_json_str(b, c->error);
    }
    if (c->scene && !(r->scene && !strcmp(r->scene, c->scene))) {
        levrep_buf_puts(b, ",\"sc\":");
        levrep_buf_json_str(b, c->scene);
    }
    if (c->dir) {
        int n = 0;
        for (int k = 0; k < LEVREP_N_OUT; k++)
            if (c->outputs[k] && file_exists(html_dir, c->dir, c->outputs[k])) {
                levrep_buf_puts(b, n++ ? "," : ",\"o\":{");
                levrep_buf_json_str(b, levrep_out_keys[k]);
                levrep_buf_puts(b, ":");
                levrep_buf_json_str(b, c->outputs[k]);
            }
        if (c->verdict != LEVREP_MISSING && file_exists(html_dir, c->dir, "summary.json"))
            levrep_buf_puts(b, n++ ? ",\"summary\":\"summary.json\"" : ",\"o\":{\"summary\":\"summary.json\"");
        if (n) levrep_buf_puts(b, "}");
    }
    if (c->n_trace) {
        levrep_buf_puts(b, ",\"y\":");
        spark(b, c->tr_y, c->n_trace, lo, hi);
        if (c->tr_sp) {
            levrep_buf_puts(b, ",\"sp\":");
            spark(b, c->tr_sp, c->n_trace, lo, hi);
        }
    }
    if (!c->dir && c->verdict != LEVREP_MISSING) {   /* no folder: the detail is inline */
        levrep_buf_puts(b, ",\"x\":");
        levrep_detail_from_summary(b, c);
    }
    levrep_buf_puts(b, "}");
}

static void fmt_num(char *s, size_t n, double x)
{
    if (isfinite(x)) snprintf(s, n, "%.4g", x);
    else snprintf(s, n, "–");
}

static void counts_html(LevRepBuf *b, const LevReport *r)
{
    int n, pass, fail, errs, miss;
    levrep_counts(r, &n, &pass, &fail, &errs, &miss);
    double wall = 0;
    int n_wall = 0;
    for (int k = 0; k < r->n_cases; k++)
        if (isfinite(r->cases[k].wall_time)) {
            wall += r->cases[k].wall_time;
            n_wall++;
        }
    levrep_buf_puts(b, "<section class=\"counts\" id=\"counts\">");
    const struct { const char *cls, *label; int v; } tiles[] = {
        {"all", "cases", n}, {"pass", "passed", pass}, {"fail", "failed", fail},
        {"error", "errors", errs}, {"missing", "missing", miss},
    };
    for (int k = 0; k < 5; k++) {
        if (k == 4 && !miss) continue;
        levrep_buf_printf(b, "<div class=\"tile %s\"><b id=\"count-%s\">%d</b><span>%s</span></div>",
                          tiles[k].cls, tiles[k].cls, tiles[k].v, tiles[k].label);
    }
    int unsettled = 0;
    for (int k = 0; k < r->n_cases; k++)
        unsettled += r->cases[k].n_unsettled > 0;
    if (unsettled)
        levrep_buf_printf(b, "<div class=\"tile unsettled\" title=\"cases with a setpoint step "
                          "that never settled in the 2 %% band: no settling time, marked "
                          "&#9888; in the table, counted under the plots\"><b id=\"count-unsettled\">%d"
                          "</b><span>never settled</span></div>", unsettled);
    levrep_buf_printf(b, "<div class=\"tile time\"><b id=\"wall-total\">%.3g s</b><span>wall time, total</span></div>",
                      wall);
    levrep_buf_printf(b, "<div class=\"tile time\"><b id=\"wall-mean\">%.3g s</b><span>per case (mean)</span></div>",
                      n_wall ? wall / n_wall : 0.0);
    levrep_buf_puts(b, "</section>\n");
}

static void noscript_table(LevRepBuf *b, const LevReport *r, const bool *show, const char *html_dir)
{
    levrep_buf_puts(b, "<noscript><p class=\"note\">Without JavaScript: the plain table "
                       "(no sorting, plots or case details).</p><div class=\"table-scroll\"><table class=\"cases plain\">"
                       "<thead><tr><th>case</th>");
    for (int k = 0; k < r->n_params; k++) {
        levrep_buf_puts(b, "<th>");
        levrep_buf_html(b, r->param_names[k]);
        levrep_buf_puts(b, "</th>");
    }
    levrep_buf_puts(b, "<th>seed</th><th>verdict</th><th>failing expectations</th>");
    for (int k = 0; k < r->n_cols; k++)
        if (show[k]) {
            levrep_buf_puts(b, "<th>");
            levrep_buf_html(b, r->cols[k].label);
            if (r->cols[k].unit[0]) {
                levrep_buf_puts(b, " [");
                levrep_buf_html(b, r->cols[k].unit);
                levrep_buf_puts(b, "]");
            }
            levrep_buf_puts(b, "</th>");
        }
    levrep_buf_puts(b, "<th>files</th></tr></thead><tbody>\n");
    char s[64];
    /* the plain table is paged: its first LEVREP_TABLE_ROWS rows (the
     * scripted table pages all of them) */
    int rows = r->n_cases < LEVREP_TABLE_ROWS ? r->n_cases : LEVREP_TABLE_ROWS;
    for (int i = 0; i < rows; i++) {
        const LevRepCase *c = &r->cases[i];
        levrep_buf_printf(b, "<tr><td>%d</td>", c->id);
        for (int k = 0; k < r->n_params; k++) {
            const LevRepParam *p = param_of(c, k);
            levrep_buf_puts(b, "<td>");
            if (p && isfinite(p->value)) { fmt_num(s, sizeof s, p->value); levrep_buf_puts(b, s); }
            else if (p) levrep_buf_html(b, p->text);
            levrep_buf_puts(b, "</td>");
        }
        if (c->has_seed) levrep_buf_printf(b, "<td>%lld</td>", c->seed);
        else levrep_buf_puts(b, "<td></td>");
        levrep_buf_printf(b, "<td class=\"v-%s\">%s</td><td>", levrep_verdict_names[c->verdict],
                          levrep_verdict_names[c->verdict]);
        for (int k = 0; k < c->n_fail; k++) {
            if (k) levrep_buf_puts(b, "; ");
            levrep_buf_html(b, c->fail_text[k]);
            fmt_num(s, sizeof s, c->fail_value[k]);
            levrep_buf_printf(b, " (%s)", s);
        }
        if (c->error) {
            if (c->n_fail) levrep_buf_puts(b, "; ");
            levrep_buf_html(b, c->error);
        }
        levrep_buf_puts(b, "</td>");
        for (int k = 0; k < r->n_cols; k++)
            if (show[k]) {
                fmt_num(s, sizeof s, c->metric[k]);
                if (!isfinite(c->metric[k]) && c->n_unsettled &&
                    strstr(r->cols[k].path, "settling_time"))
                    snprintf(s, sizeof s, "&#9888; not settled");
                levrep_buf_printf(b, "<td>%s</td>", s);
            }
        levrep_buf_puts(b, "<td>");
        if (c->dir) {
            const char *names[LEVREP_N_OUT + 1];
            const char *labels[LEVREP_N_OUT + 1] = {"csv", "events", "snapshot", "video", "summary"};
            for (int k = 0; k < LEVREP_N_OUT; k++) names[k] = c->outputs[k];
            names[LEVREP_N_OUT] = c->verdict != LEVREP_MISSING ? "summary.json" : NULL;
            for (int k = 0; k <= LEVREP_N_OUT; k++)
                if (names[k] && file_exists(html_dir, c->dir, names[k])) {
                    levrep_buf_puts(b, "<a href=\"");
                    levrep_buf_html(b, c->dir);
                    levrep_buf_puts(b, "/");
                    levrep_buf_html(b, names[k]);
                    levrep_buf_printf(b, "\">%s</a> ", labels[k]);
                }
        }
        levrep_buf_puts(b, "</td></tr>\n");
    }
    levrep_buf_puts(b, "</tbody></table></div>");
    if (rows < r->n_cases)
        levrep_buf_printf(b, "<p class=\"note\">The first %d of %d cases; DIR/summary.csv has "
                          "every one.</p>", rows, r->n_cases);
    levrep_buf_puts(b, "</noscript>\n");
    if (r->n_missing_unlisted > 0)
        levrep_buf_printf(b, "<p class=\"note\" id=\"missing-unlisted\">%ld more missing cases "
                          "(not run or not finished) are counted but not listed: only the first "
                          "%d missing cases get a row.</p>\n", r->n_missing_unlisted,
                          LEVREP_MAX_MISSING_ROWS);
}

static void meta_line(LevRepBuf *b, const char *label, const char *value)
{
    if (!value)
        return;
    levrep_buf_printf(b, "<span><i>%s</i> ", label);
    levrep_buf_html(b, value);
    levrep_buf_puts(b, "</span>");
}

static void page(LevRepBuf *b, const LevReport *r, const char *html_dir)
{
    bool *show = calloc((size_t)(r->n_cols ? r->n_cols : 1), sizeof *show);
    if (!show) {
        b->oom = true;
        return;
    }
    for (int k = 0; k < r->n_cols; k++) {
        show[k] = r->cols[k].plot || !strncmp(r->cols[k].path, "y.", 2) ||
                  !strcmp(r->cols[k].path, "wall_time");
        for (int i = 0; i < r->n_cases && !show[k]; i++)
            show[k] = isfinite(r->cases[i].metric[k]);
    }
    levrep_buf_puts(b, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                       "<meta name=\"generator\" content=\"levitator report\"><title>");
    levrep_buf_html(b, r->title);
    levrep_buf_puts(b, "</title>\n<style>\n");
    levrep_buf_puts(b, levrep_report_css);
    levrep_buf_puts(b, "</style></head>\n<body>\n<header><h1>");
    levrep_buf_html(b, r->title);
    levrep_buf_puts(b, "</h1><div class=\"meta\">");
    meta_line(b, "sweep", r->sweep);
    meta_line(b, "test", r->test);
    meta_line(b, "scene", r->scene);
    meta_line(b, "version", r->version);
    char when[64];
    time_t now = time(NULL);
    struct tm tm;
    strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", gmtime_r(&now, &tm));
    meta_line(b, "generated", when);
    levrep_buf_puts(b, "</div></header>\n<main>\n");
    counts_html(b, r);
    levrep_buf_puts(b, "<section id=\"plots\" class=\"plots\"></section>\n"
                       "<section id=\"cases\" class=\"cases-wrap\"></section>\n");
    noscript_table(b, r, show, html_dir);
    levrep_buf_puts(b, "</main>\n<div id=\"detail\" class=\"detail\" hidden></div>\n"
                       "<script id=\"levrep-data\" type=\"application/json\">{\"title\":");
    levrep_buf_json_str(b, r->title);
    levrep_buf_puts(b, ",\"meta\":");
    levrep_buf_json_raw(b, r->meta_text);
    levrep_buf_puts(b, ",\"params\":[");
    for (int k = 0; k < r->n_params; k++) {
        if (k) levrep_buf_puts(b, ",");
        levrep_buf_json_str(b, r->param_names[k]);
    }
    levrep_buf_printf(b, "],\"n_grid\":%d,\"n_samples\":%d,\"seeds\":%s,\"cols\":[", r->n_grid,
                      r->n_samples, r->seeds ? "true" : "false");
    for (int k = 0; k < r->n_cols; k++) {
        levrep_buf_puts(b, k ? ",{\"path\":" : "{\"path\":");
        levrep_buf_json_str(b, r->cols[k].path);
        levrep_buf_puts(b, ",\"label\":");
        levrep_buf_json_str(b, r->cols[k].label);
        levrep_buf_puts(b, ",\"unit\":");
        levrep_buf_json_str(b, r->cols[k].unit);
        levrep_buf_printf(b, ",\"plot\":%s,\"show\":%s}", r->cols[k].plot ? "true" : "false",
                          show[k] ? "true" : "false");
    }
    double lo, hi;
    spark_range(r, &lo, &hi);
    levrep_buf_puts(b, "],\"yr\":[");
    levrep_buf_json_num(b, lo, 6);
    levrep_buf_puts(b, ",");
    levrep_buf_json_num(b, hi, 6);
    levrep_buf_puts(b, "],\"cases\":[\n");
    for (int k = 0; k < r->n_cases; k++) {
        if (k) levrep_buf_puts(b, ",\n");
        case_json(b, r, &r->cases[k], html_dir, lo, hi);
    }
    levrep_buf_puts(b, "]}</script>\n<script>\n");
    levrep_buf_puts(b, levrep_report_js);
    levrep_buf_puts(b, "</script>\n</body></html>\n");
    free(show);
}

static int by_id(const void *a, const void *b)
{
    const LevRepCase *x = a, *y = b;
    return (x->id > y->id) - (x->id < y->id);
}

/* The detail.js of every case with a folder: the texts of DETAIL_BATCH cases
 * at a time made on several threads (report_par.c), then written in case
 * order by this one (the first failure stops, as one thread would). */
#define DETAIL_BATCH 256
typedef struct {
    const LevReport *r;
    const char *html_dir;
    int first;
    LevRepBuf *text;   /* [i - first] */
} DetailJob;

static bool has_detail(const LevRepCase *c)
{
    return c->dir && c->verdict != LEVREP_MISSING;
}

static void detail_dir(char *out, size_t size, const char *html_dir, const LevRepCase *c)
{
    if (c->dir[0] == '/') snprintf(out, size, "%.4096s", c->dir);
    else snprintf(out, size, "%s/%.4096s", html_dir, c->dir);
}

static void detail_text(void *ctx, int thread, int i)
{
    (void)thread;
    DetailJob *j = ctx;
    const LevRepCase *c = &j->r->cases[j->first + i];
    if (!has_detail(c))
        return;
    char dir_abs[8200];
    detail_dir(dir_abs, sizeof dir_abs, j->html_dir, c);
    levrep_detail_text(&j->text[i], c, dir_abs);
}

static int write_details(const LevReport *r, const char *html_dir, char *err, size_t err_size)
{
    LevRepBuf text[DETAIL_BATCH];
    int rc = 0;
    for (int first = 0; first < r->n_cases && rc == 0; first += DETAIL_BATCH) {
        int m = r->n_cases - first < DETAIL_BATCH ? r->n_cases - first : DETAIL_BATCH;
        memset(text, 0, sizeof text);
        DetailJob j = {.r = r, .html_dir = html_dir, .first = first, .text = text};
        levrep_parallel(m, detail_text, &j);
        for (int i = 0; i < m; i++) {
            const LevRepCase *c = &r->cases[first + i];
            if (rc == 0 && has_detail(c)) {
                char dir_abs[8200];
                detail_dir(dir_abs, sizeof dir_abs, html_dir, c);
                rc = levrep_detail_commit(&text[i], dir_abs, err, err_size);
            }
            levrep_buf_free(&text[i]);
        }
    }
    return rc;
}

int levrep_write(LevReport *r, const char *html_path, char *err, size_t err_size)
{
    char html_dir[4096];
    const char *slash = strrchr(html_path, '/');
    if (!slash) snprintf(html_dir, sizeof html_dir, ".");
    else if (slash == html_path) snprintf(html_dir, sizeof html_dir, "/");
    else snprintf(html_dir, sizeof html_dir, "%.*s", (int)(slash - html_path), html_path);

    qsort(r->cases, (size_t)r->n_cases, sizeof *r->cases, by_id);
    if (write_details(r, html_dir, err, err_size) != 0)
        return -1;
    LevRepBuf b = {0};
    page(&b, r, html_dir);
    if (b.oom) {
        levrep_buf_free(&b);
        snprintf(err, err_size, "%s: out of memory", html_path);
        return -1;
    }
    LevOutFile f;
    if (lev_outfile_open(&f, html_path, err, err_size) != 0) {
        levrep_buf_free(&b);
        return -1;
    }
    size_t n = b.n, w = fwrite(b.s, 1, n, f.fp);
    levrep_buf_free(&b);
    if (w != n) {
        snprintf(err, err_size, "%s: write failed", html_path);
        lev_outfile_abort(&f);
        return -1;
    }
    return lev_outfile_commit(&f, err, err_size);
}
