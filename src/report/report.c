/* The HTML report: the cases read from their summaries (docs/design.md, "Interface contract") into
 * LevRepCase (report_int.h); the page is written by report_write.c. */
#include "report/report_int.h"
#include "levitator/version.h"
#include "util/util_json.h"
#include "run/run_verdict.h"

#include <json-c/json.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const levrep_out_keys[LEVREP_N_OUT] = {"csv", "events", "snapshot", "video"};
const char *const levrep_verdict_names[4] = {LEV_VERDICT_NAMES, "missing"};
_Static_assert(LEVREP_PASS == (int)LEV_VERDICT_PASS && LEVREP_FAIL == (int)LEV_VERDICT_FAIL &&
               LEVREP_ERROR == (int)LEV_VERDICT_ERROR && LEVREP_MISSING == (int)LEV_N_VERDICTS,
               "the report's verdicts are run_verdict.h's, then missing");

/* The table's metric columns; sweep.json's report.metrics adds any other. */
static const struct { const char *path, *label, *unit; } BASE_COLS[] = {
    {"y.min", "y min", "m"},
    {"y.max", "y max", "m"},
    {"contact.grille.time", "grille contact", "s"},
    {"contact.wall.time", "wall contact", "s"},
    {"contact.cap.time", "cap contact", "s"},
    {"saturated.voltage.time", "V saturated", "s"},
    {"saturated.current.time", "I saturated", "s"},
    {"control.rise_time", "rise time", "s"},
    {"control.overshoot", "overshoot", "%"},
    {"control.settling_time", "settling", "s"},
    {"control.steady_state_error", "ss error", "m"},
    {"wall_time", "wall time", "s"},
};
static const char *const DEFAULT_METRICS[] = {"y.max", "y.min", "contact.wall.time",
                                              "saturated.voltage.time"};
#define N_BASE (int)(sizeof BASE_COLS / sizeof BASE_COLS[0])

static char **string_list(json_object *a, int *n)
{
    *n = 0;
    if (!a || !json_object_is_type(a, json_type_array))
        return NULL;
    int len = (int)json_object_array_length(a);
    char **v = calloc((size_t)len + 1, sizeof *v);
    if (!v)
        return NULL;
    for (int k = 0; k < len; k++) {
        json_object *e = json_object_array_get_idx(a, (size_t)k);
        if (e && json_object_is_type(e, json_type_string))
            v[(*n)++] = levrep_strdup(json_object_get_string(e));
    }
    return v;
}

static const char *get_str(json_object *o, const char *key)
{
    json_object *v;
    if (o && json_object_object_get_ex(o, key, &v) && json_object_is_type(v, json_type_string))
        return json_object_get_string(v);
    return NULL;
}

static double num(json_object *v)
{
    if (!v)
        return NAN;
    switch (json_object_get_type(v)) {
    case json_type_double: return json_object_get_double(v);
    case json_type_int: return (double)json_object_get_int64(v);
    case json_type_boolean: return json_object_get_boolean(v) ? 1.0 : 0.0;
    default: return NAN;
    }
}

static json_object *get(json_object *o, const char *key)
{
    json_object *v;
    return o && json_object_object_get_ex(o, key, &v) ? v : NULL;
}

/* The value at a dotted path: "contact.wall.time", "control.0.overshoot";
 * through an array without an index, the largest over its elements
 * ("control.overshoot": the worst segment). NAN when absent or null. */
static double lookup(json_object *o, const char *path)
{
    const char *dot = strchr(path, '.');
    size_t n = dot ? (size_t)(dot - path) : strlen(path);
    char key[128];
    if (n >= sizeof key)
        return NAN;
    memcpy(key, path, n);
    key[n] = '\0';
    if (json_object_is_type(o, json_type_array)) {
        char *end;
        long i = strtol(key, &end, 10);
        if (*key && !*end) {
            json_object *e = json_object_array_get_idx(o, (size_t)i);
            return !e ? NAN : dot ? lookup(e, dot + 1) : num(e);
        }
        double best = NAN;
        for (size_t k = 0; k < json_object_array_length(o); k++) {
            double x = lookup(json_object_array_get_idx(o, k), path);
            if (isfinite(x) && !(x <= best))
                best = x;
        }
        return best;
    }
    json_object *v = get(o, key);
    if (!v)
        return NAN;
    return dot ? lookup(v, dot + 1) : num(v);
}

/* The unit of a summary metric, from its last name (docs/design.md, the run
 * summary): every metric column carries one. */
static const char *unit_of(const char *path)
{
    const char *last = strrchr(path, '.');
    last = last ? last + 1 : path;
    static const struct { const char *name, *unit; } U[] = {
        {"time", "s"}, {"rise_time", "s"}, {"settling_time", "s"}, {"wall_time", "s"},
        {"simulated_time", "s"}, {"t0", "s"}, {"overshoot", "%"}, {"count", "count"},
        {"peak_penetration", "m"}, {"steady_state_error", "m"}, {"error_max", "m"},
        {"setpoint", "m"}, {"steps", "count"},
    };
    for (size_t k = 0; k < sizeof U / sizeof U[0]; k++)
        if (!strcmp(last, U[k].name))
            return U[k].unit;
    if (!strncmp(path, "y.", 2))
        return "m";   /* y.min, y.max, y.final, y.mean */
    return "";
}

static int add_col(LevReport *r, const char *path, const char *label, const char *unit, bool plot)
{
    if (!unit || !*unit)
        unit = unit_of(path);
    for (int k = 0; k < r->n_cols; k++)
        if (!strcmp(r->cols[k].path, path)) {
            r->cols[k].plot |= plot;
            return 0;
        }
    LevRepCol *c = realloc(r->cols, (size_t)(r->n_cols + 1) * sizeof *c);
    if (!c)
        return -1;
    r->cols = c;
    c = &r->cols[r->n_cols++];
    c->path = levrep_strdup(path);
    c->label = levrep_strdup(label ? label : path);
    c->unit = unit ? unit : "";
    c->plot = plot;
    return c->path && c->label ? 0 : -1;
}

int levrep_param_index(LevReport *r, const char *name)
{
    for (int k = 0; k < r->n_params; k++)
        if (!strcmp(r->param_names[k], name))
            return k;
    char **v = realloc(r->param_names, (size_t)(r->n_params + 1) * sizeof *v);
    if (!v)
        return -1;
    r->param_names = v;
    if (!(v[r->n_params] = levrep_strdup(name)))
        return -1;
    return r->n_params++;
}

LevReport *levrep_create(const char *title, const char *meta_json, char *err, size_t err_size)
{
    LevReport *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, err_size, "report: out of memory");
        return NULL;
    }
    r->n_cases_meta = -1;
    r->title = levrep_strdup(title ? title : "levitator report");
    json_object *meta = NULL, *metrics = NULL;
    if (meta_json) {
        /* the one bounded reader (size, depth, count: util/util_json.h) */
        meta = lev_json_parse(meta_json, strlen(meta_json), "sweep.json", err, err_size);
        if (!meta) {
            levrep_destroy(r);
            return NULL;
        }
        r->meta_text = levrep_strdup(json_object_to_json_string_ext(meta, JSON_C_TO_STRING_PLAIN));
        r->sweep = levrep_strdup(get_str(meta, "sweep"));
        r->scene = levrep_strdup(get_str(meta, "scene"));
        r->version = levrep_strdup(get_str(meta, "version"));
        r->test = levrep_strdup(get_str(meta, "test"));
        r->grid = string_list(get(meta, "grid"), &r->n_grid);
        r->samples = string_list(get(meta, "samples"), &r->n_samples);
        r->seeds = json_object_get_boolean(get(meta, "seeds"));
        double n = num(get(meta, "cases"));
        if (isfinite(n) && n >= 0 && n < 1e8)
            r->n_cases_meta = (int)n;
        metrics = get(get(meta, "report"), "metrics");
        if (metrics && !json_object_is_type(metrics, json_type_array))
            metrics = NULL;
    }
    if (!r->version)   /* a test run: the version of the program writing the report */
        r->version = levrep_strdup(LEV_VERSION);
    bool ok = r->title != NULL && r->version != NULL;
    /* grid and sample parameters first, in the sweep's order */
    for (int k = 0; k < r->n_grid && ok; k++)
        ok = levrep_param_index(r, r->grid[k]) >= 0;
    for (int k = 0; k < r->n_samples && ok; k++)
        ok = levrep_param_index(r, r->samples[k]) >= 0;
    for (int k = 0; k < N_BASE && ok; k++)
        ok = add_col(r, BASE_COLS[k].path, BASE_COLS[k].label, BASE_COLS[k].unit, false) == 0;
    int n_metrics = metrics ? (int)json_object_array_length(metrics) : 0;
    for (int k = 0; k < n_metrics && ok; k++) {
        const char *m = json_object_get_string(json_object_array_get_idx(metrics, (size_t)k));
        if (m && *m)
            ok = add_col(r, m, NULL, NULL, true) == 0;
        /* one column per quantity: a sweep's control.K.overshoot (or
         * settling_time, ...) replaces the base column of the worst segment */
        for (int b = 0; ok && m && !strncmp(m, "control.", 8) && b < r->n_cols; b++) {
            const char *tail = strrchr(m, '.'), *btail = strrchr(r->cols[b].path, '.');
            if (strcmp(r->cols[b].path, m) && !strncmp(r->cols[b].path, "control.", 8) &&
                tail && btail && !strcmp(tail, btail) && strchr(r->cols[b].path + 8, '.') == NULL) {
                free(r->cols[b].path);
                free(r->cols[b].label);
                memmove(&r->cols[b], &r->cols[b + 1], (size_t)(r->n_cols - b - 1) * sizeof *r->cols);
                r->n_cols--;
                b--;
            }
        }
    }
    if (!metrics)
        for (int k = 0; k < (int)(sizeof DEFAULT_METRICS / sizeof *DEFAULT_METRICS) && ok; k++)
            ok = add_col(r, DEFAULT_METRICS[k], NULL, NULL, true) == 0;
    json_object_put(meta);
    if (!ok) {
        snprintf(err, err_size, "report: out of memory");
        levrep_destroy(r);
        return NULL;
    }
    return r;
}

/* c blank, with r's metric columns all NAN; 0, or -1 (out of memory).
 * Touches nothing of r (levrep_case_parse runs on several threads). */
static int init_case(const LevReport *r, LevRepCase *c)
{
    memset(c, 0, sizeof *c);
    c->id = -1;   /* set by the summary's "case", else by the order of addition */
    c->wall_time = c->sim_time = NAN;
    c->metric = malloc((size_t)(r->n_cols ? r->n_cols : 1) * sizeof *c->metric);
    if (!c->metric)
        return -1;
    for (int k = 0; k < r->n_cols; k++)
        c->metric[k] = NAN;
    return 0;
}

/* Room for one more case at r->cases[r->n_cases]; NULL when out of memory. */
static LevRepCase *case_slot(LevReport *r)
{
    if (r->n_cases == r->cap_cases) {
        int cap = r->cap_cases ? 2 * r->cap_cases : 64;
        LevRepCase *v = realloc(r->cases, (size_t)cap * sizeof *v);
        if (!v)
            return NULL;
        r->cases = v;
        r->cap_cases = cap;
    }
    return &r->cases[r->n_cases];
}

static LevRepCase *new_case(LevReport *r)
{
    LevRepCase *c = case_slot(r);
    if (!c || init_case(r, c) != 0)
        return NULL;
    c->id = r->n_cases;
    return c;
}

static void free_case(LevRepCase *c)
{
    free(c->dir);
    free(c->error);
    free(c->scene);
    for (int k = 0; k < c->n_params; k++) {
        free(c->params[k].text);
        free(c->params[k].name);
    }
    free(c->params);
    for (int k = 0; k < c->n_fail; k++)
        free(c->fail_text[k]);
    free(c->fail_text);
    free(c->fail_value);
    free(c->metric);
    for (int k = 0; k < LEVREP_N_OUT; k++)
        free(c->outputs[k]);
    free(c->tr_t);
    free(c->tr_y);
    free(c->tr_v);
    free(c->tr_sp);
    free(c->extra_json);
}

static float *float_array(json_object *a, int n)
{
    if (!a || !json_object_is_type(a, json_type_array) || (int)json_object_array_length(a) < n)
        return NULL;
    float *v = malloc((size_t)(n ? n : 1) * sizeof *v);
    if (!v)
        return NULL;
    for (int k = 0; k < n; k++)
        v[k] = (float)num(json_object_array_get_idx(a, (size_t)k));
    return v;
}

/* Fill c from the parsed summary; returns 0 or -1 (out of memory).  Reads
 * r's columns only: the parameters keep their names until levrep_case_adopt. */
static int read_case(const LevReport *r, LevRepCase *c, json_object *s)
{
    const char *verdict = get_str(s, "verdict");
    json_object *okv = get(s, "ok");
    if (verdict && lev_verdict_parse(verdict) >= 0) c->verdict = lev_verdict_parse(verdict);
    else if (!verdict && okv) c->verdict = json_object_get_boolean(okv) ? LEVREP_PASS : LEVREP_FAIL;
    else c->verdict = LEVREP_ERROR;
    double id = num(get(s, "case"));
    if (isfinite(id) && id >= 0 && id < 1e9)
        c->id = (int)id;
    double seed = num(get(s, "seed"));
    if (isfinite(seed)) {
        c->has_seed = true;
        c->seed = (long long)seed;
    }
    c->exit_code = (int)(isfinite(num(get(s, "exit"))) ? num(get(s, "exit")) : 0);
    const char *e = get_str(s, "error");
    if (e && !(c->error = levrep_strdup(e)))
        return -1;
    if (!e && verdict && c->verdict == LEVREP_ERROR && strcmp(verdict, "error"))
        c->error = levrep_strdup("unknown verdict in the summary");
    if (get_str(s, "scene") && !(c->scene = levrep_strdup(get_str(s, "scene"))))
        return -1;
    c->wall_time = num(get(s, "wall_time"));
    c->sim_time = num(get(s, "simulated_time"));
    for (int k = 0; k < r->n_cols; k++)
        c->metric[k] = lookup(s, r->cols[k].path);

    json_object *params = get(s, "params");
    if (params && json_object_is_type(params, json_type_object)) {
        int n = json_object_object_length(params);
        c->params = calloc((size_t)(n ? n : 1), sizeof *c->params);
        if (!c->params)
            return -1;
        json_object_object_foreach(params, key, val) {
            LevRepParam *p = &c->params[c->n_params];
            p->idx = -1;
            p->value = num(val);
            p->text = levrep_strdup(json_object_to_json_string_ext(val, JSON_C_TO_STRING_PLAIN));
            p->name = levrep_strdup(key);
            c->n_params++;
            if (!p->text || !p->name)
                return -1;
        }
    }
    json_object *exps = get(s, "expectations");
    int n_exp = exps && json_object_is_type(exps, json_type_array)
                    ? (int)json_object_array_length(exps) : 0;
    if (n_exp) {
        c->fail_text = calloc((size_t)n_exp, sizeof *c->fail_text);
        c->fail_value = calloc((size_t)n_exp, sizeof *c->fail_value);
        if (!c->fail_text || !c->fail_value)
            return -1;
    }
    for (int k = 0; k < n_exp; k++) {
        json_object *x = json_object_array_get_idx(exps, (size_t)k);
        json_object *ok = get(x, "ok");
        if (!ok || json_object_get_boolean(ok))
            continue;
        const char *t = get_str(x, "text");
        c->fail_value[c->n_fail] = num(get(x, "value"));
        if (!(c->fail_text[c->n_fail++] = levrep_strdup(t ? t : "?")))
            return -1;
    }
    json_object *outs = get(s, "outputs");
    for (int k = 0; k < LEVREP_N_OUT; k++) {
        const char *f = get_str(outs, levrep_out_keys[k]);
        /* a file name inside the case folder: nothing that climbs out of it */
        if (f && *f && f[0] != '/' && !strstr(f, "..") && !strchr(f, ':'))
            if (!(c->outputs[k] = levrep_strdup(f)))
                return -1;
    }
    json_object *tr = get(s, "trace");
    json_object *tt = get(tr, "t");
    if (tt && json_object_is_type(tt, json_type_array)) {
        int n = (int)json_object_array_length(tt);
        c->tr_t = float_array(tt, n);
        c->tr_y = float_array(get(tr, "y"), n);
        c->tr_v = float_array(get(tr, "v"), n);
        c->tr_sp = float_array(get(tr, "setpoint"), n);
        if (c->tr_t && c->tr_y)
            c->n_trace = n;
    }
    /* the rest of the detail: every expectation, every control segment */
    json_object *ctl = get(s, "control");
    /* control segments that never settled in the +-2 % band: counted and
     * marked in the page, not silently left out of plots.  A step that never
     * settled has its metrics (overshoot a number, 0 when none) but a null
     * settling_time; a segment without a step (zero size or no samples: the
     * hover at initial.y before the first step, a set-point at the run's
     * end) has every metric null and is no unsettled step. */
    if (ctl && json_object_is_type(ctl, json_type_array))
        for (size_t k = 0; k < json_object_array_length(ctl); k++) {
            json_object *seg = json_object_array_get_idx(ctl, k), *st, *ov;
            if (seg && json_object_object_get_ex(seg, "settling_time", &st) && st == NULL &&
                json_object_object_get_ex(seg, "overshoot", &ov) && ov != NULL)
                c->n_unsettled++;
        }
    LevRepBuf b = {0};
    levrep_buf_puts(&b, "\"expectations\":");
    /* json-c's text, made safe inside <script> and valid UTF-8 */
    levrep_buf_json_raw(&b, exps ? json_object_to_json_string_ext(exps, JSON_C_TO_STRING_PLAIN) : "[]");
    levrep_buf_puts(&b, ",\"control\":");
    levrep_buf_json_raw(&b, ctl ? json_object_to_json_string_ext(ctl, JSON_C_TO_STRING_PLAIN) : "null");
    if (b.oom)
        return -1;
    c->extra_json = b.s;
    return 0;
}

static int set_dir(LevRepCase *c, const char *dir)
{
    if (!dir)
        return 0;
    size_t n = strlen(dir);
    while (n > 1 && dir[n - 1] == '/')
        n--;
    if (!(c->dir = malloc(n + 1)))
        return -1;
    memcpy(c->dir, dir, n);
    c->dir[n] = '\0';
    return 0;
}

int levrep_case_parse(const LevReport *r, LevRepCase *c, const char *text, size_t len,
                      const char *case_dir_rel, struct json_tokener *tok, char *err,
                      size_t err_size)
{
    memset(c, 0, sizeof *c);
    json_object *s = lev_json_parse_with(tok, text, len, "summary", err, err_size);
    if (!s)
        return -1;
    int rc = init_case(r, c) == 0 && read_case(r, c, s) == 0 && set_dir(c, case_dir_rel) == 0 ? 0 : -1;
    json_object_put(s);
    if (rc != 0) {
        levrep_case_free(c);
        snprintf(err, err_size, "report: out of memory");
        return -2;
    }
    return 0;
}

void levrep_case_free(LevRepCase *c)
{
    free_case(c);
    memset(c, 0, sizeof *c);
}

int levrep_case_adopt(LevReport *r, LevRepCase *c)
{
    /* the parameter columns in the order the cases name them */
    for (int k = 0; k < c->n_params; k++) {
        LevRepParam *p = &c->params[k];
        if (p->name) {
            if ((p->idx = levrep_param_index(r, p->name)) < 0)
                return -1;
            free(p->name);
            p->name = NULL;
        }
    }
    LevRepCase *slot = case_slot(r);
    if (!slot)
        return -1;
    if (c->id < 0)
        c->id = r->n_cases;
    *slot = *c;
    memset(c, 0, sizeof *c);
    r->n_cases++;
    return 0;
}

int levrep_add_case(LevReport *r, const char *summary_json_text, const char *case_dir_rel,
                    char *err, size_t err_size)
{
    LevRepCase c;
    if (levrep_case_parse(r, &c, summary_json_text, strlen(summary_json_text), case_dir_rel, NULL,
                          err, err_size) != 0)
        return -1;
    if (levrep_case_adopt(r, &c) != 0) {
        levrep_case_free(&c);
        snprintf(err, err_size, "report: out of memory");
        return -1;
    }
    return 0;
}

int levrep_add_missing(LevReport *r, int case_id, const char *case_dir_rel, const char *why,
                       char *err, size_t err_size)
{
    if (r->n_missing_listed >= LEVREP_MAX_MISSING_ROWS) {
        r->n_missing_unlisted++;
        return 0;
    }
    r->n_missing_listed++;
    LevRepCase *c = new_case(r);
    if (!c || set_dir(c, case_dir_rel) != 0 ||
        !(c->error = levrep_strdup(why ? why : "no summary.json (not run, or not finished)"))) {
        if (c)
            free_case(c);
        snprintf(err, err_size, "report: out of memory");
        return -1;
    }
    c->id = case_id;
    c->verdict = LEVREP_MISSING;
    r->n_cases++;
    return 0;
}

void levrep_counts(const LevReport *r, int *cases, int *passed, int *failed, int *errors,
                   int *missing)
{
    int n[4] = {0, 0, 0, 0};
    for (int k = 0; k < r->n_cases; k++)
        n[r->cases[k].verdict]++;
    if (cases) *cases = r->n_cases;
    if (passed) *passed = n[LEVREP_PASS];
    if (failed) *failed = n[LEVREP_FAIL];
    if (errors) *errors = n[LEVREP_ERROR];
    if (missing) *missing = n[LEVREP_MISSING] + (int)r->n_missing_unlisted;
}

static void free_list(char **v, int n)
{
    for (int k = 0; k < n; k++)
        free(v[k]);
    free(v);
}

void levrep_destroy(LevReport *r)
{
    if (!r)
        return;
    for (int k = 0; k < r->n_cases; k++)
        free_case(&r->cases[k]);
    free(r->cases);
    for (int k = 0; k < r->n_cols; k++) {
        free(r->cols[k].path);
        free(r->cols[k].label);
    }
    free(r->cols);
    free_list(r->param_names, r->n_params);
    free_list(r->grid, r->n_grid);
    free_list(r->samples, r->n_samples);
    free(r->title);
    free(r->meta_text);
    free(r->sweep);
    free(r->scene);
    free(r->version);
    free(r->test);
    free(r);
}
