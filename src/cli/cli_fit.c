/* levitator fit SCENE.yaml --log LOG.yaml [--log ...] --fit KEY[,KEY...]
 *               [--bounds KEY=LO:HI ...] [--validate LOG.yaml ...] [--starts N]
 *               [--jobs N] [--plant 1d|3d] [--json FILE|-] [--out CALIBRATED.yaml]
 *               [--plot FILE] [--set KEY=VALUE ...] [--seed N]
 *
 * Fits scene keys and log terms to measured logs (src/fit/fit.c), reports
 * fit %, RMSE, values with standard errors and their correlations, for the
 * fitted plant and re-simulated on the 3-D model, and validates on other
 * logs twice (frozen; with log.u_offset and the initial motor state
 * re-estimated).  Exit 0 converged, 1 not converged (outputs written, marked
 * "converged": false), 2 bad input (nothing written). */
#include "cli/cli.h"

#include "fit/fit.h"
#include "levitator/scene.h"
#include "plot/plot.h"
#include "util/util_ext.h"
#include "util/util_clock.h"
#include "util/util_json.h"
#include "util/util_outfile.h"
#include "util/util_pathid.h"

#include <yaml.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOGS 32
#define MAX_KEYS 32
#define MAX_SETS 64
#define RIDGE 0.99

static int usage(const char *fmt, const char *a)
{
    return lev_cli_usage_error("fit", fmt, a);
}

static int parse_int(const char *opt, const char *v, int lo, int hi, int *out)
{
    char *end;
    long x = strtol(v, &end, 10);
    if (!*v || *end || x < lo || x > hi) {
        fprintf(stderr, "levitator fit: %s: expected a whole number in [%d, %d], got '%s'\n", opt,
                lo, hi, v);
        return -1;
    }
    *out = (int)x;
    return 0;
}

static LevFitKind kind_of(const char *key)
{
    if (!strcmp(key, "log.u_offset")) return LEV_FIT_U_OFFSET;
    if (!strcmp(key, "log.u_gain"))   return LEV_FIT_U_GAIN;
    if (!strcmp(key, "log.y_offset")) return LEV_FIT_Y_OFFSET;
    if (!strcmp(key, "log.delay"))    return LEV_FIT_DELAY;
    return LEV_FIT_SCENE;
}

/* One log's numbers for a plant: fit %, RMSE, and its simulated heights. */
typedef struct LogFit {
    double fit, rmse;
    double *yhat;       /* log->n, m */
    double *ymeas;      /* log->n, m (with the log terms) */
    bool ok;
    char err[256];
} LogFit;

static void log_fit(const LevFitSpec *s, const double *p, int li, LevPlantKind plant, LogFit *o)
{
    const LevLog *log = s->logs[li];
    memset(o, 0, sizeof *o);
    o->yhat = calloc((size_t)log->n, sizeof(double));
    o->ymeas = calloc((size_t)log->n, sizeof(double));
    o->fit = o->rmse = NAN;
    if (!o->yhat || !o->ymeas)
        return;
    for (int k = 0; k < log->n; k++)
        o->ymeas[k] = lev_fit_measured(s, p, li, k);
    if (lev_fit_simulate(s, p, li, plant, o->yhat, o->err, sizeof o->err) != 0) {
        for (int k = 0; k < log->n; k++)
            o->yhat[k] = NAN;
        return;
    }
    o->ok = true;
    o->fit = lev_fit_percent(o->ymeas, o->yhat, log->n);
    o->rmse = lev_fit_rmse_mm(o->ymeas, o->yhat, log->n);
}

static void log_fit_free(LogFit *o)
{
    free(o->yhat);
    free(o->ymeas);
}

static const char *plant_name(LevPlantKind k) { return k == LEV_PLANT_1D ? "1d" : "3d"; }

/* ---- the calibrated scene: the input text with the fitted values written in --- */

typedef struct Edit {
    size_t at, end;       /* replace text[at, end) */
    char text[512];
} Edit;

static int cmp_edit(const void *a, const void *b)
{
    const Edit *x = a, *y = b;
    return x->at < y->at ? 1 : x->at > y->at ? -1 : 0;   /* from the end */
}

static yaml_node_t *map_get(yaml_document_t *d, yaml_node_t *map, const char *name)
{
    if (!map || map->type != YAML_MAPPING_NODE)
        return NULL;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key);
        if (k && k->type == YAML_SCALAR_NODE && !strcmp((const char *)k->data.scalar.value, name))
            return yaml_document_get_node(d, p->value);
    }
    return NULL;
}

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 8192, n = 0;
    char *t = malloc(cap);
    while (t) {
        if (n + 1 >= cap) {
            char *nt = realloc(t, cap * 2);
            if (!nt) {
                free(t);
                t = NULL;
                break;
            }
            t = nt;
            cap *= 2;
        }
        size_t got = fread(t + n, 1, cap - n - 1, f);
        n += got;
        if (!got)
            break;
    }
    fclose(f);
    if (t) {
        t[n] = '\0';
        *len = n;
    }
    return t;
}

/* The scene text with each fitted scene key's value replaced where the file
 * writes it, inserted as the first line of its section where the section is
 * written in block style, or appended in a new section; comments and order
 * kept.  The log terms (not scene keys) become comments at the top.  Returns
 * malloc'd text, or NULL with err. */
/* The edit for one fitted scene key q in the scene's document doc: its value
 * replaced where the key is written (ed[*ne]), or the key inserted as the
 * first line of its section (block or flow), or else a new section appended
 * to tail (*tl bytes of tail_size). */
static void plan_edit(yaml_document_t *doc, yaml_node_t *root, const LevFitParam *q, Edit *ed,
                      int *ne, char *tail, size_t tail_size, size_t *tl)
{
    if (q->kind != LEV_FIT_SCENE)
        return;
    char val[64];
    snprintf(val, sizeof val, "%.10g", q->value);
    /* walk the dotted key down the mapping */
    char key[96];
    snprintf(key, sizeof key, "%s", q->key);
    yaml_node_t *node = root, *parent = NULL;
    char *part = key, *dot;
    const char *missing = NULL;
    while (part) {
        dot = strchr(part, '.');
        if (dot)
            *dot = '\0';
        yaml_node_t *next = map_get(doc, node, part);
        if (!next) {
            missing = part;
            if (dot)
                *dot = '.';
            break;
        }
        parent = node;
        node = next;
        part = dot ? dot + 1 : NULL;
    }
    (void)parent;
    if (!missing && node->type == YAML_SCALAR_NODE) {
        ed[*ne].at = node->start_mark.index;
        ed[*ne].end = node->end_mark.index;
        snprintf(ed[*ne].text, sizeof ed[*ne].text, "%s", val);
        (*ne)++;
    } else if (missing && node && node->type == YAML_MAPPING_NODE &&
               node->data.mapping.style != YAML_FLOW_MAPPING_STYLE && node != root &&
               node->data.mapping.pairs.start < node->data.mapping.pairs.top) {
        /* insert as the section's first line, at its indentation */
        yaml_node_t *k0 = yaml_document_get_node(doc, node->data.mapping.pairs.start->key);
        size_t at = k0->start_mark.index - k0->start_mark.column;
        int col = (int)k0->start_mark.column;
        /* the rest of the key nests below (a.b.c with only a: written) */
        char rest[96];
        snprintf(rest, sizeof rest, "%s", missing);
        char line[512] = "";
        size_t ll = 0;
        int depth = 0;
        for (char *r = rest, *d2; r; r = d2 ? d2 + 1 : NULL, depth++) {
            d2 = strchr(r, '.');
            if (d2)
                *d2 = '\0';
            ll += (size_t)snprintf(line + ll, sizeof line - ll, "%*s%s:%s%s", col + 2 * depth, "",
                                   r, d2 ? "\n" : " ", d2 ? "" : val);
        }
        snprintf(line + ll, sizeof line - ll, "   # fitted\n");
        ed[*ne].at = ed[*ne].end = at;
        snprintf(ed[*ne].text, sizeof ed[*ne].text, "%s", line);
        (*ne)++;
    } else if (missing && !strchr(missing, '.') && node && node != root &&
               node->type == YAML_MAPPING_NODE &&
               node->data.mapping.style == YAML_FLOW_MAPPING_STYLE) {
        /* a flow section {a: 1}: the key first inside the brace */
        ed[*ne].at = ed[*ne].end = node->start_mark.index + 1;
        snprintf(ed[*ne].text, sizeof ed[*ne].text, "%s: %s%s", missing, val,
                 node->data.mapping.pairs.start < node->data.mapping.pairs.top ? ", " : "");
        (*ne)++;
    } else {
        /* a new section at the end of the file */
        int depth = 0;
        for (char *r = key, *d2; r && *tl < tail_size - 200; r = d2 ? d2 + 1 : NULL, depth++) {
            d2 = strchr(r, '.');
            if (d2)
                *d2 = '\0';
            *tl += (size_t)snprintf(tail + *tl, tail_size - *tl, "%*s%s:%s%s%s", 2 * depth, "", r,
                                   d2 ? "" : " ", d2 ? "" : val, d2 ? "\n" : "   # fitted\n");
        }
    }
}

/* The text with the edits ed[0 .. ne) applied, from the end (they are
 * sorted so), into a growing copy: malloc'ed, NULL out of memory. */
static char *apply_edits(const char *text, const Edit *ed, int ne)
{
    char *cur = strdup(text);
    for (int i = 0; cur && i < ne; i++) {
        size_t cl = strlen(cur), nl = strlen(ed[i].text);
        char *nt = malloc(cl - (ed[i].end - ed[i].at) + nl + 1);
        if (!nt) {
            free(cur);
            cur = NULL;
            break;
        }
        memcpy(nt, cur, ed[i].at);
        memcpy(nt + ed[i].at, ed[i].text, nl);
        strcpy(nt + ed[i].at + nl, cur + ed[i].end);
        free(cur);
        cur = nt;
    }
    return cur;
}

static char *calibrated_text(const LevFitSpec *s, const LevFitResult *res, char *err,
                             size_t err_size)
{
    size_t len;
    char *text = read_all(s->scene, &len);
    if (!text) {
        snprintf(err, err_size, "%s: cannot read: %s", s->scene, strerror(errno));
        return NULL;
    }
    yaml_parser_t ps;
    yaml_document_t doc;
    yaml_parser_initialize(&ps);
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    if (!yaml_parser_load(&ps, &doc)) {
        yaml_parser_delete(&ps);
        free(text);
        snprintf(err, err_size, "%s: YAML syntax error", s->scene);
        return NULL;
    }
    yaml_parser_delete(&ps);
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    Edit *ed = calloc((size_t)s->n_par + 1, sizeof *ed);
    int ne = 0;
    char tail[8192] = "";
    size_t tl = 0;
    for (int i = 0; ed && i < s->n_par; i++)
        plan_edit(&doc, root, &s->par[i], ed, &ne, tail, sizeof tail, &tl);
    yaml_document_delete(&doc);
    if (!ed) {
        free(text);
        snprintf(err, err_size, "fit: out of memory");
        return NULL;
    }
    qsort(ed, (size_t)ne, sizeof *ed, cmp_edit);
    char head[4096];
    size_t hl = (size_t)snprintf(head, sizeof head,
                                 "# Calibrated by `levitator fit` (%s, %s; fit on the %s model):\n",
                                 res->converged ? "converged" : "NOT CONVERGED",
                                 s->n_logs == 1 ? s->logs[0]->path : "several logs",
                                 plant_name(s->plant));
    for (int i = 0; i < s->n_par && hl < sizeof head - 200; i++) {
        const LevFitParam *q = &s->par[i];
        hl += (size_t)snprintf(head + hl, sizeof head - hl, "#   %s = %.10g +- %.3g%s\n", q->key,
                               q->value, q->stderr_,
                               q->kind == LEV_FIT_SCENE ? "" : "   (a log term: put it in the log's "
                                                               "descriptor to replay)");
    }
    size_t total = hl + len + tl + 2;
    for (int i = 0; i < ne; i++)
        total += strlen(ed[i].text);
    char *outt = malloc(total);
    if (!outt) {
        free(ed);
        free(text);
        snprintf(err, err_size, "fit: out of memory");
        return NULL;
    }
    char *cur = apply_edits(text, ed, ne);   /* from the end, into a growing copy */
    free(ed);
    free(text);
    if (!cur) {
        free(outt);
        snprintf(err, err_size, "fit: out of memory");
        return NULL;
    }
    size_t cl = strlen(cur);
    snprintf(outt, total, "%s%s%s%s", head, cur, cl && cur[cl - 1] != '\n' ? "\n" : "", tail);
    free(cur);
    return outt;
}

/* ---- the figure ---------------------------------------------------------- */

typedef struct FigLog {
    const LevLog *log;
    const char *title;
    LogFit *fitted, *three;
} FigLog;

static int figure(const char *path, const LevFitSpec *s, const FigLog *fl, int n, char *err,
                  size_t err_size)
{
    int cols = n < 4 ? n : 4;
    n = cols;
    LevaPanel *pan = calloc((size_t)n * 3, sizeof *pan);
    LevaSeries *ser = calloc((size_t)n * 7, sizeof *ser);
    double **buf = calloc((size_t)n * 6, sizeof *buf);
    char (*titles)[160] = calloc((size_t)n * 3, sizeof *titles);
    int rc = -1;
    if (!pan || !ser || !buf || !titles) {
        snprintf(err, err_size, "fit: out of memory");
        goto out;
    }
    for (int j = 0; j < n; j++) {
        const LevLog *log = fl[j].log;
        int m = log->n;
        double **b = buf + 6 * j;
        for (int q = 0; q < 6; q++)
            if (!(b[q] = malloc(sizeof(double) * (size_t)m))) {
                snprintf(err, err_size, "fit: out of memory");
                goto out;
            }
        for (int k = 0; k < m; k++) {
            b[0][k] = log->t[k];
            b[1][k] = 1e3 * fl[j].fitted->ymeas[k];
            b[2][k] = 1e3 * fl[j].fitted->yhat[k];
            b[3][k] = fl[j].three ? 1e3 * fl[j].three->yhat[k] : NAN;
            b[4][k] = log->u[k];
            b[5][k] = 1e3 * (fl[j].fitted->yhat[k] - fl[j].fitted->ymeas[k]);
        }
        LevaSeries *sr = ser + 7 * j;
        static char lab_fit[MAX_LOGS][96], lab_3d[MAX_LOGS][96];
        snprintf(lab_fit[j], sizeof lab_fit[j], "%s model, fit %.1f %%",
                 s->plant == LEV_PLANT_1D ? "1-D" : "3-D", fl[j].fitted->fit);
        snprintf(lab_3d[j], sizeof lab_3d[j], "3-D model, fit %.1f %%",
                 fl[j].three ? fl[j].three->fit : NAN);
        /* the models first, the measured points over them */
        sr[0] = (LevaSeries){b[0], b[2], m, lab_fit[j], LEVA_BLUE, LEVA_LINE, NULL};
        int ns = 1;
        if (fl[j].three && s->plant != LEV_PLANT_NONLINEAR)
            sr[ns++] = (LevaSeries){b[0], b[3], m, lab_3d[j], LEVA_RED, LEVA_DASH, NULL};
        sr[ns++] = (LevaSeries){b[0], b[1], m, "measured", LEVA_BLACK, LEVA_POINTS, "·"};
        /* room above the data for the key */
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < m; k++)
            for (int q = 1; q <= 3; q++)
                if (isfinite(b[q][k])) {
                    lo = b[q][k] < lo ? b[q][k] : lo;
                    hi = b[q][k] > hi ? b[q][k] : hi;
                }
        if (!(hi > lo)) {
            lo -= 1.0;
            hi += 1.0;
        }
        sr[3] = (LevaSeries){b[0], b[4], m, NULL, LEVA_GREEN, LEVA_LINE, NULL};
        sr[4] = (LevaSeries){b[0], b[5], m, NULL, LEVA_PURPLE, LEVA_LINE, NULL};
        snprintf(titles[3 * j], sizeof titles[0], "%s: height", fl[j].title);
        snprintf(titles[3 * j + 1], sizeof titles[0], "input");
        snprintf(titles[3 * j + 2], sizeof titles[0], "residual, %s model - measured",
                 s->plant == LEV_PLANT_1D ? "1-D" : "3-D");
        static char ulab[MAX_LOGS][48];
        snprintf(ulab[j], sizeof ulab[j], "u (%s)", levs_log_unit_name(log->u_unit));
        /* rows: height, input, residual; one column per log */
        pan[j] = (LevaPanel){.title = titles[3 * j], .xlabel = "", .ylabel = "y (mm)",
                             .series = sr, .n_series = ns, .fixed = true, .xmin = log->t[0],
                             .xmax = log->t[m - 1], .ymin = lo - 0.05 * (hi - lo),
                             .ymax = hi + 0.8 * (hi - lo)};
        pan[n + j] = (LevaPanel){.title = titles[3 * j + 1], .xlabel = "", .ylabel = ulab[j],
                                 .series = sr + 3, .n_series = 1};
        pan[2 * n + j] = (LevaPanel){.title = titles[3 * j + 2], .xlabel = "t (s)",
                                     .ylabel = "residual (mm)", .series = sr + 4, .n_series = 1};
    }
    /* the cells of the grid, each a little narrower than the page's share
     * so that the last tick label of the right column stays on the page */
    const int W = 750 * cols > 1000 ? 750 * cols : 1000, H = 1150;
    const double top = 1.0 - 62.0 / H, cw = 0.99 / cols;
    const double share[4] = {0.0, 0.46, 0.72, 1.0};   /* rows: height, input, residual */
    for (int i = 0; i < 3 * n; i++) {
        int cx = i % cols, cy = i / cols;
        pan[i].cell[0] = cx * cw;
        pan[i].cell[1] = (cx + 1) * cw - 0.025;
        pan[i].cell[2] = top * (1.0 - share[cy + 1]);
        pan[i].cell[3] = top * (1.0 - share[cy]);
    }
    rc = leva_plot_panels(path, W, H, cols, 3,
                          "levitator fit: measured and simulated height", pan, 3 * n, err, err_size);
out:
    for (int q = 0; buf && q < n * 6; q++)
        free(buf[q]);
    free(buf);
    free(pan);
    free(ser);
    free(titles);
    return rc;
}

/* ---- the command --------------------------------------------------------- */

static void jlog(FILE *f, const char *path, const LogFit *o, LevPlantKind plant, const char *mode,
                 bool first)
{
    fprintf(f, "%s\n      {\"log\": ", first ? "" : ",");
    lev_json_str(f, path);
    fputs(", \"fit_percent\": ", f);
    lev_json_num(f, o->fit);
    fputs(", \"rmse_mm\": ", f);
    lev_json_num(f, o->rmse);
    fprintf(f, ", \"plant\": \"%s\"", plant_name(plant));
    if (mode)
        fprintf(f, ", \"mode\": \"%s\"", mode);
    fputs("}", f);
}

/* The command line of levitator fit (lev_cli_fit). */
typedef struct FitArgs {
    const char *scene, *json, *outp, *plot;
    const char *logs_p[MAX_LOGS], *val_p[MAX_LOGS], *sets[MAX_SETS];
    char *keys_arg;
    const char *bounds[MAX_KEYS];
    int n_logs, n_val, n_sets, n_bounds, starts, jobs, max_iter;
    unsigned long long seed;
    LevPlantKind plant;
} FitArgs;

/* Step 1: the options into *o.  -1: go on; else the exit status (--help: 0,
 * a bad option: 2 with the usage message). */
static int parse_args(int argc, char **argv, FitArgs *o)
{
    const char *scene = NULL, *json = NULL, *outp = NULL, *plot = NULL;
    const char **logs_p = o->logs_p, **val_p = o->val_p, **sets = o->sets;
    char *keys_arg = NULL;
    const char **bounds = o->bounds;
    int n_logs = 0, n_val = 0, n_sets = 0, n_bounds = 0, starts = 1, jobs = 1, max_iter = 100;
    unsigned long long seed = 1;
    LevPlantKind plant = LEV_PLANT_1D;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            lev_cli_usage(stdout, "fit");
            return LEV_EXIT_OK;
        } else if (a[0] == '-' && a[1] == '-' && !has) {
            return usage("%s: needs a value", a);
        } else if (!strcmp(a, "--log")) {
            if (n_logs == MAX_LOGS)
                return usage("--log: at most 32 logs%s", "");
            logs_p[n_logs++] = argv[++i];
        } else if (!strcmp(a, "--validate")) {
            if (n_val == MAX_LOGS)
                return usage("--validate: at most 32 logs%s", "");
            val_p[n_val++] = argv[++i];
        } else if (!strcmp(a, "--fit")) {
            keys_arg = argv[++i];
        } else if (!strcmp(a, "--bounds")) {
            if (n_bounds == MAX_KEYS)
                return usage("--bounds: at most 32%s", "");
            bounds[n_bounds++] = argv[++i];
        } else if (!strcmp(a, "--set")) {
            if (n_sets == MAX_SETS)
                return usage("--set: at most 64%s", "");
            sets[n_sets++] = argv[++i];
        } else if (!strcmp(a, "--starts")) {
            if (parse_int(a, argv[++i], 1, 1000, &starts))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(a, "--jobs")) {
            if (parse_int(a, argv[++i], 1, 256, &jobs))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(a, "--max-iter")) {
            if (parse_int(a, argv[++i], 1, 100000, &max_iter))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(a, "--seed")) {
            char *end;
            seed = strtoull(argv[++i], &end, 10);
            if (!*argv[i] || *end)
                return usage("--seed: expected a whole number, got '%s'", argv[i]);
        } else if (!strcmp(a, "--plant")) {
            const char *v = argv[++i];
            if (!strcmp(v, "1d"))
                plant = LEV_PLANT_1D;
            else if (!strcmp(v, "3d"))
                plant = LEV_PLANT_NONLINEAR;
            else
                return usage("--plant: expected 1d or 3d, got '%s'", v);
        } else if (!strcmp(a, "--json")) {
            json = argv[++i];
        } else if (!strcmp(a, "--out")) {
            outp = argv[++i];
        } else if (!strcmp(a, "--plot")) {
            plot = argv[++i];
        } else if (a[0] == '-' && a[1]) {
            return usage("unknown option '%s'", a);
        } else if (!scene) {
            scene = a;
        } else {
            return usage("one scene only (got '%s' too)", a);
        }
    }
    if (!scene)
        return usage("needs a SCENE%s", "");
    if (!n_logs)
        return usage("needs at least one --log LOG.yaml%s", "");
    if (!keys_arg || !*keys_arg)
        return usage("needs --fit KEY[,KEY...]%s", "");

    o->scene = scene; o->json = json; o->outp = outp; o->plot = plot;
    o->keys_arg = keys_arg;
    o->n_logs = n_logs; o->n_val = n_val; o->n_sets = n_sets; o->n_bounds = n_bounds;
    o->starts = starts; o->jobs = jobs; o->max_iter = max_iter;
    o->seed = seed; o->plant = plant;
    return -1;
}

/* Step 2: --fit KEY[,KEY...] into par[0 .. *n_out) and --bounds KEY=LO:HI
 * onto them.  0, or -1 with the message printed (exit 2). */
static int parse_keys(char *keys_arg, const char *const *bounds, int n_bounds, LevFitParam *par,
                      int *n_out)
{
    int n_par = 0;
    /* the keys */
    for (char *k = strtok(keys_arg, ","); k; k = strtok(NULL, ",")) {
        if (n_par == MAX_KEYS) {
            fprintf(stderr, "levitator fit: --fit: at most %d keys\n", MAX_KEYS);
            return -1;
        }
        for (int j = 0; j < n_par; j++)
            if (!strcmp(par[j].key, k)) {
                fprintf(stderr, "levitator fit: --fit: %s named twice\n", k);
                return -1;
            }
        snprintf(par[n_par].key, sizeof par[n_par].key, "%s", k);
        par[n_par].kind = kind_of(k);
        if (!strncmp(k, "log.", 4) && par[n_par].kind == LEV_FIT_SCENE) {
            fprintf(stderr, "levitator fit: --fit %s: the log terms are log.u_offset, log.u_gain, "
                    "log.y_offset and log.delay\n", k);
            return -1;
        }
        n_par++;
    }
    for (int b = 0; b < n_bounds; b++) {
        const char *eq = strchr(bounds[b], '='), *colon = eq ? strchr(eq, ':') : NULL;
        char key[96];
        char *e1 = NULL, *e2 = NULL;
        double lo = 0, hi = 0;
        if (eq && colon && (size_t)(eq - bounds[b]) < sizeof key) {
            snprintf(key, sizeof key, "%.*s", (int)(eq - bounds[b]), bounds[b]);
            lo = strtod(eq + 1, &e1);
            hi = strtod(colon + 1, &e2);
        }
        if (!eq || !colon || e1 != colon || *e2 || e2 == colon + 1 || !isfinite(lo) ||
            !isfinite(hi) || !(lo < hi)) {
            fprintf(stderr, "levitator fit: --bounds %s: expected KEY=LO:HI with LO < HI\n",
                    bounds[b]);
            return -1;
        }
        int j = 0;
        while (j < n_par && strcmp(par[j].key, key))
            j++;
        if (j == n_par) {
            fprintf(stderr, "levitator fit: --bounds %s: %s is not in --fit\n", bounds[b], key);
            return -1;
        }
        par[j].bounded = true;
        par[j].lo = lo;
        par[j].hi = hi;
    }
    *n_out = n_par;
    return 0;
}

/* Step 3: the outputs name no input and not each other; --plot is a figure
 * format.  0, or -1 with the message printed (exit 2). */
static int check_outputs(const FitArgs *o, const LevLog *logs)
{
    const char *scene = o->scene, *json = o->json, *outp = o->outp, *plot = o->plot;
    int n_logs = o->n_logs, n_val = o->n_val;
    char err[2048];
    {
        /* outputs must not name an input or each other */
        LevPathRole outs[3] = {{outp, "--out"}, {plot, "--plot"},
                               {json && strcmp(json, "-") ? json : NULL, "--json"}};
        LevPathRole ins[2 * MAX_LOGS + 1];
        int ni = 0;
        ins[ni++] = (LevPathRole){scene, "the scene"};
        for (int i = 0; i < n_logs + n_val; i++) {
            ins[ni++] = (LevPathRole){logs[i].path, "a log"};
            ins[ni++] = (LevPathRole){logs[i].data, "a log's data"};
        }
        if (lev_paths_check(outs, 3, ins, ni, err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
    }
    if (plot && lev_figure_check("--plot", plot, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: %s\n", err);
        return -1;
    }
    return 0;
}

/* Step 5: per validation log, log.u_offset and the initial motor state
 * re-estimated with the fitted values fixed (reest[v]: the two values, NAN
 * when it failed), simulated into lf[3 i + 2]. */
static void reestimate(const FitArgs *o, const LevFitParam *par, int n_par,
                       const LevLog *const *lp, LogFit *lf, double reest[][2])
{
    const char *scene = o->scene;
    const char *const *sets = o->sets;
    int n_logs = o->n_logs, n_val = o->n_val, n_sets = o->n_sets, jobs = o->jobs;
    unsigned long long seed = o->seed;
    LevPlantKind plant = o->plant;
    char err[2048];
    /* re-estimation per validation log: log.u_offset and the initial motor state */
    for (int v = 0; v < n_val; v++) {
        int i = n_logs + v;
        char fixed_buf[MAX_KEYS][160];
        const char *fixed[MAX_SETS + MAX_KEYS];
        int nf = 0;
        for (int k = 0; k < n_sets; k++)
            fixed[nf++] = sets[k];
        LevFitTerms tm = {0.0, 1.0, 0.0, 0.0};
        for (int j = 0; j < n_par; j++) {
            if (par[j].kind == LEV_FIT_SCENE) {
                snprintf(fixed_buf[j], sizeof fixed_buf[j], "%s=%.17g", par[j].key, par[j].value);
                fixed[nf++] = fixed_buf[j];
            } else if (par[j].kind == LEV_FIT_U_GAIN) {
                tm.u_gain = par[j].value;
            } else if (par[j].kind == LEV_FIT_Y_OFFSET) {
                tm.y_offset = par[j].value;
            } else if (par[j].kind == LEV_FIT_DELAY) {
                tm.delay = par[j].value;
            } else {
                tm.u_offset = par[j].value;
            }
        }
        LevFitParam rp[2] = {{.key = "log.u_offset", .kind = LEV_FIT_U_OFFSET},
                             {.key = "initial.omega", .kind = LEV_FIT_SCENE}};
        LevModel mm;
        if (levs_scene_load(scene, fixed, nf, &mm, err, sizeof err) == 0) {
            if (mm.p.motor_model != LEV_MOTOR_DC && mm.p.motor_model != LEV_MOTOR_PT2)
                snprintf(rp[1].key, sizeof rp[1].key, "initial.airspeed");
            lev_model_free(&mm);
        }
        const LevLog *one[1] = {lp[i]};
        LevFitSpec rs = {.scene = scene, .fixed = fixed, .n_fixed = nf, .par = rp, .n_par = 2,
                         .logs = one, .n_logs = 1, .terms = tm, .plant = plant, .starts = 1,
                         .jobs = jobs, .seed = seed};
        LevFitResult rr;
        reest[v][0] = reest[v][1] = NAN;
        if (lev_fit_prepare(&rs, err, sizeof err) == 0 && lev_fit_run(&rs, &rr, err, sizeof err) == 0) {
            reest[v][0] = rp[0].value;
            reest[v][1] = rp[1].value;
            double pr[2] = {rp[0].value, rp[1].value};
            LevFitSpec r1 = rs;
            log_fit(&r1, pr, 0, plant, &lf[3 * i + 2]);
            lev_fit_result_free(&rr);
        } else {
            fprintf(stderr, "levitator fit: %s: re-estimation failed: %s\n", lp[i]->path, err);
            lf[3 * i + 2].fit = lf[3 * i + 2].rmse = NAN;
        }
    }

}

/* Step 6: the ridges (warnings on stderr) and the text report (stdout, or
 * stderr when the JSON goes to stdout). */
static void text_report(const FitArgs *o, const LevFitParam *par, int n_par, const LevFitResult *res,
                        const LevLog *const *lp, const LogFit *lf, double reest[][2],
                        double wall_3d)
{
    const char *json = o->json;
    int n_logs = o->n_logs, n_all = o->n_logs + o->n_val, starts = o->starts;
    LevPlantKind plant = o->plant;
    /* ridges */
    for (int a = 0; a < n_par; a++)
        for (int b = a + 1; b < n_par; b++) {
            double r = res->corr[a * n_par + b];
            if (fabs(r) > RIDGE)
                fprintf(stderr, "levitator fit: warning: %s and %s are correlated (r = %.4f): a "
                        "ridge, the data cannot tell them apart; fix one of them\n",
                        par[a].key, par[b].key, r);
        }

    /* the text report (stdout, unless the JSON goes there) */
    FILE *tf = json && !strcmp(json, "-") ? stderr : stdout;
    fprintf(tf, "fit: %s after %d iterations, %ld simulations, %.2f s (best of %d start%s: #%d)\n",
            res->converged ? "converged" : "NOT converged", res->iterations, res->evaluations,
            res->wall_s, starts, starts > 1 ? "s" : "", res->best_start);
    if (plant != LEV_PLANT_NONLINEAR)
        fprintf(tf, "  3-D re-simulation of %d log%s: %.2f s\n", n_all, n_all > 1 ? "s" : "", wall_3d);
    fprintf(tf, "  %-24s %14s %12s %14s\n", "key", "value", "stderr", "start");
    for (int j = 0; j < n_par; j++)
        fprintf(tf, "  %-24s %14.7g %12.3g %14.7g\n", par[j].key, par[j].value, par[j].stderr_,
                par[j].start_used);
    if (n_par > 1) {
        fprintf(tf, "  correlation:\n");
        for (int a = 0; a < n_par; a++) {
            fprintf(tf, "    %-22s", par[a].key);
            for (int b = 0; b < n_par; b++)
                fprintf(tf, " %+7.3f", res->corr[a * n_par + b]);
            fputc('\n', tf);
        }
    }
    for (int i = 0; i < n_all; i++) {
        bool val = i >= n_logs;
        fprintf(tf, "  %s %s: fit %.2f %%, RMSE %.3f mm (%s model)", val ? "validation" : "identification",
                lp[i]->path, lf[3 * i].fit, lf[3 * i].rmse, plant_name(plant));
        if (plant != LEV_PLANT_NONLINEAR)
            fprintf(tf, "; 3-D: fit %.2f %%, RMSE %.3f mm", lf[3 * i + 1].fit, lf[3 * i + 1].rmse);
        if (val)
            fprintf(tf, "; re-estimated (u_offset %.4g, initial motor state %.4g): fit %.2f %%, "
                    "RMSE %.3f mm", reest[i - n_logs][0], reest[i - n_logs][1], lf[3 * i + 2].fit,
                    lf[3 * i + 2].rmse);
        fputc('\n', tf);
        if (!lf[3 * i].ok && lf[3 * i].err[0])
            fprintf(tf, "    (%s)\n", lf[3 * i].err);
    }

}

/* Step 7: the JSON report into f. */
static void json_report(FILE *f, const FitArgs *o, const LevFitParam *par, int n_par,
                        const LevFitResult *res, const LevLog *const *lp, const LogFit *lf,
                        double wall_3d)
{
    int n_logs = o->n_logs, n_all = o->n_logs + o->n_val;
    LevPlantKind plant = o->plant;
    fputs("{\n  \"params\": {", f);
    for (int j = 0; j < n_par; j++) {
        fprintf(f, "%s\n    ", j ? "," : "");
        lev_json_str(f, par[j].key);
        fputs(": {\"value\": ", f);
        lev_json_num(f, par[j].value);
        fputs(", \"stderr\": ", f);
        lev_json_num(f, par[j].stderr_);
        fputs(", \"start\": ", f);
        lev_json_num(f, par[j].start_used);
        fputs(", \"bounds\": ", f);
        if (par[j].bounded) {
            double bb[2] = {par[j].lo, par[j].hi};
            lev_json_num_list(f, bb, 2);
        } else {
            fputs("null", f);
        }
        fputs("}", f);
    }
    fputs("\n  },\n  \"fit\": {\n    \"identification\": [", f);
    bool first = true;
    for (int i = 0; i < n_logs; i++) {
        jlog(f, lp[i]->path, &lf[3 * i], plant, NULL, first);
        first = false;
        if (plant != LEV_PLANT_NONLINEAR)
            jlog(f, lp[i]->path, &lf[3 * i + 1], LEV_PLANT_NONLINEAR, NULL, false);
    }
    fputs("\n    ],\n    \"validation\": [", f);
    first = true;
    for (int i = n_logs; i < n_all; i++) {
        jlog(f, lp[i]->path, &lf[3 * i], plant, "frozen", first);
        first = false;
        if (plant != LEV_PLANT_NONLINEAR)
            jlog(f, lp[i]->path, &lf[3 * i + 1], LEV_PLANT_NONLINEAR, "frozen", false);
        jlog(f, lp[i]->path, &lf[3 * i + 2], plant, "reestimated", false);
    }
    fputs("\n    ]\n  },\n  \"correlation\": [", f);
    for (int a = 0; a < n_par; a++) {
        fputs(a ? ",\n    " : "\n    ", f);
        lev_json_num_list(f, res->corr + a * n_par, n_par);
    }
    fputs("\n  ],\n  \"ridges\": [", f);
    first = true;
    for (int a = 0; a < n_par; a++)
        for (int b = a + 1; b < n_par; b++)
            if (fabs(res->corr[a * n_par + b]) > RIDGE) {
                fputs(first ? "" : ", ", f);
                fputs("[", f);
                lev_json_str(f, par[a].key);
                fputs(", ", f);
                lev_json_str(f, par[b].key);
                fputs(", ", f);
                lev_json_num(f, res->corr[a * n_par + b]);
                fputs("]", f);
                first = false;
            }
    fprintf(f, "],\n  \"converged\": %s,\n  \"iterations\": %d,\n  \"evaluations\": %ld,\n"
            "  \"wall_time\": ", res->converged ? "true" : "false", res->iterations,
            res->evaluations);
    lev_json_num(f, res->wall_s);
    fputs(",\n  \"wall_time_3d\": ", f);
    lev_json_num(f, wall_3d);
    fputs("\n}\n", f);
}

/* Step 4 (after the options): the --log then the --validate logs into
 * logs[], lp[i] = &logs[i]; each needs y and u.  0, or -1 with the message
 * printed (exit 2). */
static int load_logs(const FitArgs *o, LevLog *logs, const LevLog **lp)
{
    const char *const *logs_p = o->logs_p, *const *val_p = o->val_p;
    int n_logs = o->n_logs, n_val = o->n_val;
    char err[2048];
    for (int i = 0; i < n_logs + n_val; i++) {
        const char *p = i < n_logs ? logs_p[i] : val_p[i - n_logs];
        if (levs_log_load(p, &logs[i], err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
        if (!logs[i].y || !logs[i].u) {
            fprintf(stderr, "levitator fit: %s: columns: a log to fit needs both y and u\n", p);
            return -1;
        }
        lp[i] = &logs[i];
    }
    return 0;
}

/* Every log simulated with the fitted values p on the fitted plant
 * (lf[3 i]) and, for the 1-D plant, on the 3-D model (lf[3 i + 1]).  The wall
 * time of the 3-D runs, s. */
static double resimulate(const LevFitSpec *spec, const double *p, int n_all, LevPlantKind plant,
                         LogFit *lf)
{
    LevFitSpec all = *spec;
    all.n_logs = n_all;
    double wall_3d = 0.0;    /* s, the 3-D re-simulation of every log */
    for (int i = 0; i < n_all; i++) {
        log_fit(&all, p, i, plant, &lf[3 * i]);
        if (plant != LEV_PLANT_NONLINEAR) {
            double t0 = lev_wall_seconds();
            log_fit(&all, p, i, LEV_PLANT_NONLINEAR, &lf[3 * i + 1]);
            wall_3d += lev_wall_seconds() - t0;
        }
    }
    return wall_3d;
}

/* Step 8: the calibrated scene into the open output of (its temporary file),
 * closed and loaded back.  0, or -1 with the message printed (exit 1; *of_open
 * false once closed). */
static int write_calibrated(const LevFitSpec *spec, const LevFitResult *res, const FitArgs *o,
                            LevOutFile *of, bool *of_open)
{
    const char *const *sets = o->sets;
    int n_sets = o->n_sets;
    char err[2048];
    char *calib = calibrated_text(spec, res, err, sizeof err);
    if (!calib) {
        fprintf(stderr, "levitator fit: --out: %s\n", err);
        free(calib);
        return -1;
    }
    /* written to the temporary file beside the target (relative paths
     * resolve the same), loaded back, and only then renamed */
    fputs(calib, of->fp);
    if (lev_outfile_close(of, err, sizeof err) != 0) {
        *of_open = false;
        fprintf(stderr, "levitator fit: %s\n", err);
        free(calib);
        return -1;
    }
    LevModel cm;
    if (levs_scene_load(lev_outpath_file(&of->where), sets, n_sets, &cm, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --out: the calibrated scene does not load: %s\n", err);
        free(calib);
        return -1;
    }
    lev_model_free(&cm);
    free(calib);
    return 0;
}

/* Step 9: the figure (--plot) of at most four logs: measured, fitted, 3-D.
 * 0, or -1 with the message printed (exit 1). */
static int write_plot(const char *plot, const LevFitSpec *spec, const FitArgs *o,
                      const LevLog *const *lp, LogFit *lf)
{
    int n_logs = o->n_logs, n_all = o->n_logs + o->n_val;
    LevPlantKind plant = o->plant;
    char err[2048];
    FigLog fl[MAX_LOGS];
    static char ttl[MAX_LOGS][128];
    int nfl = 0;
    for (int i = 0; i < n_all && nfl < 4; i++) {
        const char *b = strrchr(lp[i]->path, '/');
        snprintf(ttl[nfl], sizeof ttl[nfl], "%s %.100s", i < n_logs ? "fit" : "validation",
                 b ? b + 1 : lp[i]->path);
        fl[nfl] = (FigLog){lp[i], ttl[nfl], &lf[3 * i],
                           plant != LEV_PLANT_NONLINEAR ? &lf[3 * i + 1] : NULL};
        nfl++;
    }
    if (figure(plot, spec, fl, nfl, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --plot: %s\n", err);
        return -1;
    }
    return 0;
}

/* Step 10: the JSON committed, then the calibrated scene renamed into place
 * (each open flag false once it is done).  0, or -1 with the message printed
 * (exit 1). */
static int commit_outputs(LevOutFile *jf, bool *jf_open, LevOutFile *of, bool *of_open)
{
    char err[2048];
    if (*jf_open) {
        *jf_open = false;
        if (lev_outfile_commit(jf, err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
    }
    if (*of_open) {
        *of_open = false;
        if (lev_outfile_rename(of, err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
    }
    return 0;
}

int lev_cli_fit(int argc, char **argv)
{
    FitArgs o;
    int st = parse_args(argc, argv, &o);
    if (st >= 0)
        return st;
    const char *scene = o.scene, *json = o.json, *outp = o.outp, *plot = o.plot;
    const char **sets = o.sets;
    char *keys_arg = o.keys_arg;
    const char **bounds = o.bounds;
    int n_logs = o.n_logs, n_val = o.n_val, n_sets = o.n_sets, n_bounds = o.n_bounds;
    LevPlantKind plant = o.plant;

    char err[2048];
    /* the logs (exit 2 with file:line) */
    LevLog *logs = calloc((size_t)(n_logs + n_val), sizeof *logs);
    const LevLog **lp = calloc((size_t)(n_logs + n_val), sizeof *lp);
    LevFitParam *par = calloc(MAX_KEYS, sizeof *par);
    int rc = LEV_EXIT_USAGE, n_par = 0;
    LevOutFile jf = {0}, of = {0};
    bool jf_open = false, of_open = false;
    LogFit *lf = NULL;
    LevFitResult res = {0};
    if (!logs || !lp || !par) {
        fprintf(stderr, "levitator fit: out of memory\n");
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (load_logs(&o, logs, lp) != 0)
        goto done;
    if (check_outputs(&o, logs) != 0)
        goto done;
    if (parse_keys(keys_arg, bounds, n_bounds, par, &n_par) != 0)
        goto done;
    LevFitSpec spec = {.scene = scene, .fixed = sets, .n_fixed = n_sets, .par = par,
                       .n_par = n_par, .logs = lp, .n_logs = n_logs,
                       .terms = {0.0, 1.0, 0.0, 0.0}, .plant = plant, .starts = o.starts,
                       .jobs = o.jobs, .seed = o.seed, .max_iter = o.max_iter};
    if (lev_fit_prepare(&spec, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: %s\n", err);
        goto done;
    }
    for (int j = 0; j < n_par; j++)
        if (par[j].bounded && !(par[j].start >= par[j].lo && par[j].start <= par[j].hi)) {
            fprintf(stderr, "levitator fit: --bounds %s: the start %.6g is outside [%.6g, %.6g]\n",
                    par[j].key, par[j].start, par[j].lo, par[j].hi);
            goto done;
        }
    /* open the outputs before the work: a bad folder is exit 2, nothing written */
    if (json && lev_outfile_open(&jf, json, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --json %s\n", err);
        goto done;
    }
    jf_open = json != NULL;
    if (outp && lev_outfile_open(&of, outp, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --out %s\n", err);
        goto done;
    }
    of_open = outp != NULL;

    if (lev_fit_run(&spec, &res, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: %s\n", err);
        goto done;
    }
    double p[MAX_KEYS];
    for (int j = 0; j < n_par; j++)
        p[j] = par[j].value;

    /* identification logs on the fitted plant and the 3-D model; validation
     * logs frozen (both plants) and re-estimated (u_offset, initial motor state) */
    int n_all = n_logs + n_val;
    lf = calloc((size_t)n_all * 3, sizeof *lf);
    if (!lf) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    double wall_3d = resimulate(&spec, p, n_all, plant, lf); /* s */
    /* re-estimation per validation log: log.u_offset and the initial motor state */
    double reest[MAX_LOGS][2];
    reestimate(&o, par, n_par, lp, lf, reest);

    text_report(&o, par, n_par, &res, lp, lf, reest, wall_3d);

    /* JSON */
    if (jf_open)
        json_report(jf.fp, &o, par, n_par, &res, lp, lf, wall_3d);

    /* the calibrated scene: written, then loaded back */
    if (of_open && write_calibrated(&spec, &res, &o, &of, &of_open) != 0) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (plot && write_plot(plot, &spec, &o, lp, lf) != 0) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (commit_outputs(&jf, &jf_open, &of, &of_open) != 0) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    rc = res.converged ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
done:
    if (jf_open)
        lev_outfile_abort(&jf);
    if (of_open)
        lev_outfile_abort(&of);
    if (lf) {
        for (int i = 0; i < (n_logs + n_val) * 3; i++)
            log_fit_free(&lf[i]);
        free(lf);
    }
    lev_fit_result_free(&res);
    if (logs)
        for (int i = 0; i < n_logs + n_val; i++)
            levs_log_free(&logs[i]);
    free(logs);
    free(lp);
    free(par);
    return rc;
}
