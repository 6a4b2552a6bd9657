/* levitator — measured logs (see scene_log.h).  The descriptor goes through
 * the scene loader's YAML machinery (levs_load_doc: size and nesting limits,
 * one document, messages FILE:LINE: KEY), the data file through the one
 * numeric CSV reader (util_csvread.c, with white-space columns). */
#include "scene/scene_log.h"
#include "scene/scene_internal.h"

#include "util/util_csvread.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { COL_SKIP = 0, COL_T, COL_Y, COL_U, COL_OMEGA, COL_CURRENT, N_COLKINDS };
static const char *const COL_NAMES[N_COLKINDS] = {"-", "t", "y", "u", "omega", "current"};
#define MAX_COLS 64
/* The most rows of a log (8 doubles each): a day at 1 kHz. */
#define MAX_LOG_ROWS 100000000

const char *levs_log_unit_name(LevLogUnitU u)
{
    static const char *const names[] = {"V", "percent", "duty", "pwm8"};
    return (unsigned)u < 4 ? names[u] : "?";
}

double levs_log_volts(LevLogUnitU unit, double v_max, double u, double u_offset, double u_gain)
{
    double s = unit == LEV_LOG_U_PERCENT ? v_max / 100.0
             : unit == LEV_LOG_U_DUTY    ? v_max
             : unit == LEV_LOG_U_PWM8    ? v_max / 255.0
                                         : 1.0;
    return u_gain * s * (u - u_offset);
}

void levs_log_free(LevLog *log)
{
    free(log->t);
    free(log->y);
    free(log->u);
    free(log->omega);
    free(log->current);
    free(log->line);
    memset(log, 0, sizeof *log);
}

LevPair *levs_log_samples(const LevLog *log, double v_max, double u_offset, double u_gain,
                          double delay, int *n)
{
    *n = 0;
    if (!log->u || log->n < 1)
        return NULL;
    int extra = delay > 0.0 ? 1 : 0;
    LevPair *s = malloc(sizeof *s * (size_t)(log->n + extra));
    if (!s)
        return NULL;
    if (extra)
        s[0] = (LevPair){0.0, levs_log_volts(log->u_unit, v_max, log->u[0], u_offset, u_gain)};
    for (int k = 0; k < log->n; k++)
        s[k + extra] = (LevPair){log->t[k] + (delay > 0.0 ? delay : 0.0),
                                 levs_log_volts(log->u_unit, v_max, log->u[k], u_offset, u_gain)};
    *n = log->n + extra;
    return s;
}

/* ---- the descriptor ------------------------------------------------------ */

static char *read_text(const char *path, size_t *len, char *err, size_t err_size)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, err_size, "%s: cannot read: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 4096, n = 0;
    char *text = malloc(cap);
    while (text) {
        if (n + 1 >= cap) {
            if (cap > LEVS_MAX_SCENE_BYTES) {
                snprintf(err, err_size, "%s: cannot read: larger than %d bytes, not a log descriptor",
                         path, LEVS_MAX_SCENE_BYTES);
                free(text);
                fclose(f);
                return NULL;
            }
            char *nt = realloc(text, cap * 2);
            if (!nt)
                break;
            text = nt;
            cap *= 2;
        }
        size_t got = fread(text + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    bool bad = !text || ferror(f);
    fclose(f);
    if (bad) {
        snprintf(err, err_size, "%s: cannot read: %s", path, text ? "read error" : "out of memory");
        free(text);
        return NULL;
    }
    text[n] = '\0';
    *len = n;
    return text;
}

static int num_of(Ctx *c, const yaml_node_t *v, const char *key, double *x)
{
    if (v->type != YAML_SCALAR_NODE || levs_is_null(v) ||
        v->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
        return levs_vfail(c, v, key, "expected a number");
    int k = lev_csvread_number(levs_stext(v), x);
    if (k)
        return levs_vfail(c, v, key, "%s (got %s)", k == 2 ? "not a finite number" : "expected a number",
                          levs_stext(v));
    return 0;
}

typedef struct Desc {
    char file[1024];
    int file_line;
    double period;
    int period_line;
    int cols[MAX_COLS], n_cols, cols_line;
    int y_unit_line;
} Desc;

static int parse_columns(Ctx *c, yaml_document_t *d, yaml_node_t *v, Desc *o)
{
    if (v->type != YAML_SEQUENCE_NODE)
        return levs_vfail(c, v, "columns", "expected a list of column names, e.g. [t, y, u]");
    int seen[N_COLKINDS] = {0};
    for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top; it++) {
        yaml_node_t *e = yaml_document_get_node(d, *it);
        if (!e || e->type != YAML_SCALAR_NODE)
            return levs_vfail(c, v, "columns", "expected names: t, y, u, omega, current or -");
        int kind = -1;
        for (int k = 0; k < N_COLKINDS; k++)
            if (!strcmp(levs_stext(e), COL_NAMES[k]))
                kind = k;
        if (kind < 0)
            return levs_vfail(c, e, "columns", "unknown column '%s' (t, y, u, omega, current or -)",
                              levs_stext(e));
        if (kind != COL_SKIP && seen[kind]++)
            return levs_vfail(c, e, "columns", "column '%s' named twice", levs_stext(e));
        if (o->n_cols == MAX_COLS)
            return levs_vfail(c, e, "columns", "more than %d columns", MAX_COLS);
        o->cols[o->n_cols++] = kind;
    }
    if (!seen[COL_Y] && !seen[COL_U])
        return levs_vfail(c, v, "columns", "names neither y nor u");
    o->cols_line = (int)v->start_mark.line + 1;
    return 0;
}

static int parse_units(Ctx *c, yaml_document_t *d, yaml_node_t *v, LevLog *log, Desc *o)
{
    if (v->type != YAML_MAPPING_NODE)
        return levs_vfail(c, v, "units", "expected a mapping, e.g. {y: mm, u: percent}");
    for (yaml_node_pair_t *p = v->data.mapping.pairs.start; p < v->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key), *x = yaml_document_get_node(d, p->value);
        if (!k || !x || k->type != YAML_SCALAR_NODE || x->type != YAML_SCALAR_NODE)
            return levs_vfail(c, v, "units", "expected y: UNIT, u: UNIT");
        const char *key = levs_stext(k), *val = levs_stext(x);
        if (!strcmp(key, "y")) {
            if (!strcmp(val, "m"))
                log->y_scale = 1.0;
            else if (!strcmp(val, "mm"))
                log->y_scale = 1e-3;
            else if (!strcmp(val, "cm"))
                log->y_scale = 1e-2;
            else
                return levs_vfail(c, x, "units.y", "expected m, mm or cm (got %s)", val);
            o->y_unit_line = (int)x->start_mark.line + 1;
        } else if (!strcmp(key, "u")) {
            int u = -1;
            for (int j = 0; j < 4; j++)
                if (!strcmp(val, levs_log_unit_name((LevLogUnitU)j)))
                    u = j;
            if (u < 0)
                return levs_vfail(c, x, "units.u", "expected V, percent, duty or pwm8 (got %s)", val);
            log->u_unit = (LevLogUnitU)u;
        } else {
            return levs_vfail(c, k, "units", "unknown unit key '%s' (y or u)", key);
        }
    }
    return 0;
}

static int parse_rows(Ctx *c, yaml_document_t *d, yaml_node_t *v, LevLog *log)
{
    double r[2];
    if (v->type != YAML_SEQUENCE_NODE ||
        v->data.sequence.items.top - v->data.sequence.items.start != 2)
        return levs_vfail(c, v, "rows", "expected [first, last]");
    for (int i = 0; i < 2; i++) {
        yaml_node_t *e = yaml_document_get_node(d, v->data.sequence.items.start[i]);
        if (!e || num_of(c, e, "rows", &r[i]) != 0)
            return -1;
        if (r[i] != floor(r[i]) || fabs(r[i]) > MAX_LOG_ROWS)
            return levs_vfail(c, e, "rows", "expected a whole row number (got %s)", levs_stext(e));
    }
    log->row_first = (int)r[0];
    log->row_last = (int)r[1];
    return 0;
}

static int parse_desc(Ctx *c, yaml_document_t *d, LevLog *log, Desc *o)
{
    yaml_node_t *root = yaml_document_get_root_node(d);
    if (!root || root->type != YAML_MAPPING_NODE)
        return levs_report(c, c->name, root ? (int)root->start_mark.line + 1 : 0, NULL,
                           "a log descriptor is a mapping (file, period, columns, units, ...)");
    bool have_cols = false;
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key), *v = yaml_document_get_node(d, p->value);
        if (!k || !v || k->type != YAML_SCALAR_NODE)
            return levs_report(c, c->name, 0, NULL, "expected KEY: VALUE");
        const char *key = levs_stext(k);
        int rc = 0;
        if (!strcmp(key, "file")) {
            if (v->type != YAML_SCALAR_NODE || levs_is_null(v) || !*levs_stext(v))
                return levs_vfail(c, v, key, "expected the data file's path");
            const char *f = levs_stext(v);
            if (f[0] == '/' || !c->dir[0])
                snprintf(o->file, sizeof o->file, "%s", f);
            else
                snprintf(o->file, sizeof o->file, "%s/%s", c->dir, f);
            o->file_line = (int)v->start_mark.line + 1;
        } else if (!strcmp(key, "period")) {
            rc = num_of(c, v, key, &o->period);
            if (rc == 0 && !(o->period > 0.0))
                return levs_vfail(c, v, key, "must be > 0 s (got %s)", levs_stext(v));
            o->period_line = (int)v->start_mark.line + 1;
        } else if (!strcmp(key, "columns")) {
            rc = parse_columns(c, d, v, o);
            have_cols = true;
        } else if (!strcmp(key, "units")) {
            rc = parse_units(c, d, v, log, o);
        } else if (!strcmp(key, "y_offset")) {
            rc = num_of(c, v, key, &log->y_offset);
        } else if (!strcmp(key, "y_sign")) {
            rc = num_of(c, v, key, &log->y_sign);
            if (rc == 0 && log->y_sign != 1.0 && log->y_sign != -1.0)
                return levs_vfail(c, v, key, "must be 1 or -1 (got %s)", levs_stext(v));
        } else if (!strcmp(key, "rows")) {
            rc = parse_rows(c, d, v, log);
        } else if (!strcmp(key, "u_offset")) {
            rc = num_of(c, v, key, &log->u_offset);
        } else if (!strcmp(key, "u_gain")) {
            rc = num_of(c, v, key, &log->u_gain);
        } else if (!strcmp(key, "delay")) {
            rc = num_of(c, v, key, &log->delay);
            if (rc == 0 && !(log->delay >= 0.0 && log->delay <= 10.0))
                return levs_vfail(c, v, key, "must be in [0, 10] s (got %s)", levs_stext(v));
        } else {
            return levs_vfail(c, k, key, "unknown key (file, period, columns, units, y_offset, "
                              "y_sign, rows, u_offset, u_gain, delay)");
        }
        if (rc)
            return rc;
    }
    if (!o->file[0])
        return levs_report(c, c->name, 0, "file", "missing: the data file's path");
    if (!have_cols)
        return levs_report(c, c->name, 0, "columns", "missing: e.g. columns: [y, u]");
    bool t_col = false;
    for (int i = 0; i < o->n_cols; i++)
        t_col |= o->cols[i] == COL_T;
    if (!t_col && o->period <= 0.0)
        return levs_report(c, c->name, o->cols_line, "period",
                           "missing: needed when no column is t");
    log->period = t_col ? 0.0 : o->period;
    return 0;
}

/* ---- the data ------------------------------------------------------------ */

static int load_data(const Desc *o, LevLog *log, char *err, size_t err_size)
{
    const char *names[MAX_COLS];
    for (int i = 0; i < o->n_cols; i++)
        names[i] = COL_NAMES[o->cols[i]];
    LevCsvOptions opt = {.header_optional = true, .names = names, .n_names = o->n_cols,
                         .ignore_extra = true, .whitespace = true, .max_rows = MAX_LOG_ROWS};
    LevCsvTable t;
    LevCsvError e;
    if (lev_csvread_opt(o->file, &opt, &t, &e) != 0) {
        if (e.line > 0 && strstr(e.what, "expected '"))
            snprintf(err, err_size, "%s:%d: columns: a missing column: %s", o->file, e.line, e.what);
        else if (e.line > 0 && e.where[0])
            snprintf(err, err_size, "%s:%d: %s: %s", o->file, e.line, e.where, e.what);
        else if (e.line > 0)
            snprintf(err, err_size, "%s:%d: %s", o->file, e.line, e.what);
        else
            snprintf(err, err_size, "%s: %s", o->file, e.what);
        return -1;
    }
    int first = log->row_first < 0 ? t.n_rows + log->row_first : log->row_first;
    int last = log->row_last < 0 ? t.n_rows + log->row_last : log->row_last;
    if (t.n_rows == 0 || first < 0 || last >= t.n_rows || first > last) {
        snprintf(err, err_size, "%s: rows: empty range [%d, %d] of the %d data rows of %s",
                 log->path, log->row_first, log->row_last, t.n_rows, o->file);
        lev_csvread_free(&t);
        return -1;
    }
    int n = last - first + 1;
    log->n = n;
    log->t = malloc(sizeof(double) * (size_t)n);
    log->line = malloc(sizeof(int) * (size_t)n);
    int col[N_COLKINDS];
    for (int k = 0; k < N_COLKINDS; k++)
        col[k] = -1;
    for (int i = 0; i < o->n_cols; i++)
        if (o->cols[i] != COL_SKIP)
            col[o->cols[i]] = i;
    if (col[COL_Y] >= 0)
        log->y = malloc(sizeof(double) * (size_t)n);
    if (col[COL_U] >= 0)
        log->u = malloc(sizeof(double) * (size_t)n);
    if (col[COL_OMEGA] >= 0)
        log->omega = malloc(sizeof(double) * (size_t)n);
    if (col[COL_CURRENT] >= 0)
        log->current = malloc(sizeof(double) * (size_t)n);
    if (!log->t || !log->line || (col[COL_Y] >= 0 && !log->y) || (col[COL_U] >= 0 && !log->u) ||
        (col[COL_OMEGA] >= 0 && !log->omega) || (col[COL_CURRENT] >= 0 && !log->current)) {
        snprintf(err, err_size, "%s: out of memory", o->file);
        lev_csvread_free(&t);
        return -1;
    }
    for (int k = 0; k < n; k++) {
        const double *row = t.data + (size_t)(first + k) * (size_t)t.n_cols;
        log->line[k] = t.line[first + k];
        if (col[COL_T] >= 0) {
            log->t[k] = row[col[COL_T]] - t.data[(size_t)first * (size_t)t.n_cols + (size_t)col[COL_T]];
            if (k > 0 && !(log->t[k] > log->t[k - 1])) {
                snprintf(err, err_size, "%s:%d: t: not increasing (%.9g s after %.9g s)", o->file,
                         log->line[k], row[col[COL_T]],
                         t.data[(size_t)(first + k - 1) * (size_t)t.n_cols + (size_t)col[COL_T]]);
                lev_csvread_free(&t);
                return -1;
            }
        } else {
            log->t[k] = (double)k * log->period;
        }
        if (log->y)
            log->y[k] = log->y_offset + log->y_sign * log->y_scale * row[col[COL_Y]];
        if (log->u)
            log->u[k] = row[col[COL_U]];
        if (log->omega)
            log->omega[k] = row[col[COL_OMEGA]];
        if (log->current)
            log->current[k] = row[col[COL_CURRENT]];
    }
    lev_csvread_free(&t);
    return 0;
}

int levs_log_load(const char *path, LevLog *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (err && err_size)
        err[0] = '\0';
    char dummy[8];
    if (!err || !err_size) {
        err = dummy;
        err_size = sizeof dummy;
    }
    snprintf(out->path, sizeof out->path, "%s", path);
    out->y_scale = 1.0;
    out->y_sign = 1.0;
    out->u_gain = 1.0;
    out->row_first = 0;
    out->row_last = -1;
    size_t len;
    char *text = read_text(path, &len, err, err_size);
    if (!text)
        return -1;
    char dir[1024];
    const char *slash = strrchr(path, '/');
    size_t dl = slash ? (slash == path ? 1 : (size_t)(slash - path)) : 0;
    if (dl >= sizeof dir)
        dl = 0;
    memcpy(dir, path, dl);
    dir[dl] = '\0';
    Ctx *c = calloc(1, sizeof *c);
    Desc *o = calloc(1, sizeof *o);
    LevModel *scratch = calloc(1, sizeof *scratch);
    int rc = -1;
    if (c && o && scratch) {
        c->m = scratch;
        c->name = path;
        c->dir = dir;
        c->err = err;
        c->err_size = err_size;
        yaml_document_t doc;
        if (levs_load_doc(c, text, len, NULL, &doc) == 0) {
            rc = parse_desc(c, &doc, out, o);
            yaml_document_delete(&doc);
        }
        if (rc == 0) {
            snprintf(out->data, sizeof out->data, "%s", o->file);
            rc = load_data(o, out, err, err_size);
        }
    } else {
        snprintf(err, err_size, "%s: out of memory", path);
    }
    free(c);
    free(o);
    free(scratch);
    free(text);
    if (rc != 0) {
        char keep[sizeof out->path];
        memcpy(keep, out->path, sizeof keep);
        levs_log_free(out);
        memcpy(out->path, keep, sizeof keep);
    }
    return rc;
}

/* input.type log: the descriptor at input.log (already resolved against the
 * scene's folder), its input as held samples with the descriptor's offsets,
 * gain and delay, its heights for the summary's comparison.  A bad log is a
 * bad scene: its own "FILE:LINE: ..." message, after the scene's key. */
int levs_load_log_input(Ctx *c)
{
    LevInputSpec *in = &c->m->input;
    LevLog log;
    char msg[1024];
    if (levs_log_load(in->log, &log, msg, sizeof msg) != 0)
        return levs_xfail(c, levs_row("input.log"), "%s", msg);
    if (!log.u) {
        levs_log_free(&log);
        return levs_xfail(c, levs_row("input.log"), "%s: columns: the log has no u column to replay",
                          in->log);
    }
    int n;
    LevPair *s = levs_log_samples(&log, c->m->p.v_max, log.u_offset, log.u_gain, log.delay, &n);
    LevPair *y = log.y ? malloc(sizeof *y * (size_t)log.n) : NULL;
    if (!s || (log.y && !y)) {
        free(s);
        free(y);
        levs_log_free(&log);
        return levs_xfail(c, levs_row("input.log"), "out of memory");
    }
    for (int k = 0; y && k < log.n; k++)
        y[k] = (LevPair){log.t[k], log.y[k]};
    free(in->samples);
    in->samples = s;
    in->n_samples = n;
    in->linear = false;
    free(in->measured);
    in->measured = y;
    in->n_measured = y ? log.n : 0;
    levs_log_free(&log);
    return 0;
}

/* render.measured: the heights of a log (resolved against the scene's
 * folder), for the ghost ball and the chart's second trace. */
int levs_load_render_measured(Ctx *c)
{
    LevModel *m = c->m;
    LevLog log;
    char msg[1024];
    if (levs_log_load(m->render_measured, &log, msg, sizeof msg) != 0)
        return levs_xfail(c, levs_row("render.measured"), "%s", msg);
    if (!log.y) {
        levs_log_free(&log);
        return levs_xfail(c, levs_row("render.measured"), "%s: columns: the log has no y column to show",
                          m->render_measured);
    }
    LevPair *y = malloc(sizeof *y * (size_t)log.n);
    if (!y) {
        levs_log_free(&log);
        return levs_xfail(c, levs_row("render.measured"), "out of memory");
    }
    for (int k = 0; k < log.n; k++)
        y[k] = (LevPair){log.t[k], log.y[k]};
    free(m->measured_render);
    m->measured_render = y;
    m->n_measured_render = log.n;
    levs_log_free(&log);
    return 0;
}
