/* levitator — scene loading: a YAML file (libyaml) and `--set` overrides into
 * a LevModel.  Prefix: levs_
 *
 * Order (include/levitator/scene.h): lev_model_default(), the preset (from the
 * file or an override, wherever it is written), every key of the file, every
 * override in order, then the cross-checks, `hover`, and the CSV input.
 *
 * The key table ROWS[] below is the single source of truth: one row per
 * dotted key with its kind, destination (offsetof into LevModel), range and
 * flags.  Adding a key of an existing kind is one line there.
 *
 * Messages (one per failed load, first error wins):
 *     FILE:LINE: KEY: what is wrong (got VALUE)     a key of the file
 *     --set KEY: what is wrong (got VALUE)          an override
 *     FILE: KEY: what is wrong                      a default broke a cross-check
 *     FILE:LINE: YAML syntax error: problem          malformed YAML
 *     FILE: cannot read: strerror                    missing file
 *     CSV:LINE: input.file: what is wrong            the samples of input.type csv
 */
#include "levitator/scene.h"

#include "util/util_csvread.h"

#include <yaml.h>

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A scene is text of a few kB; anything larger is the wrong file (or a
 * device such as /dev/zero) and is refused rather than read into memory. */
#define LEVS_MAX_SCENE_BYTES (16 * 1024 * 1024)
/* The longest line of an input.type csv file (the rows are "t,v"). */
#define LEVS_MAX_CSV_LINE 4096

/* ---- the key table ------------------------------------------------------- */

typedef enum KeyKind {
    K_PRESET,   /* string naming a preset; applied before every other key */
    K_NUM,      /* double at off; range [lo, hi] (lo exclusive with F_GT_MIN) */
    K_INT,      /* int at off; range [lo, hi]; `choices` lists allowed values "0|1|2|4" */
    K_U64,      /* uint64_t at off, >= 0 */
    K_BOOL,     /* bool at off; YAML true/false */
    K_CHOICE,   /* one of `choices` "a|b|c"; set_choice() stores it */
    K_PATH,     /* malloc'd char * at off; relative to the scene's folder */
    K_PAIRS,    /* LevPair * at off, int count at off2; `choices` shows an element, "[t, V]" */
    K_NUMLIST   /* double[nmax] at off, int count at off2; nmin..nmax entries in [lo, hi] */
} KeyKind;

enum {
    F_GT_MIN        = 1u << 0, /* number must be > lo (not >=) */
    F_HOVER         = 1u << 1, /* K_NUM also takes the string `hover`; bool flag at off2 */
    F_BOOL_ALIAS    = 1u << 2, /* K_CHOICE also takes true (first choice) / false (last) */
    F_T_STRICT      = 1u << 3, /* K_PAIRS: first members >= 0 and strictly increasing */
    F_T_NONDECR     = 1u << 4, /* K_PAIRS: first members >= 0 and non-decreasing */
    F_T_POSITIVE    = 1u << 5  /* K_PAIRS: first members are durations, > 0 */
};

typedef struct KeyRow {
    const char *name;           /* dotted key, as in --set */
    KeyKind kind;
    size_t off;                 /* offsetof(LevModel, field) */
    size_t off2;                /* list count (int) or hover flag (bool) */
    double lo, hi;              /* range of a number, of a list's entries */
    unsigned flags;             /* F_* */
    const char *choices;        /* see KeyKind */
    void (*set_choice)(LevModel *m, int index, const char *text);
    int nmin, nmax;             /* K_NUMLIST: entries allowed */
} KeyRow;

static void set_input_type(LevModel *m, int i, const char *s)
{
    (void)s;
    m->input.type = (LevInputType)i;       /* choices listed in enum order */
}
static void set_anti_windup(LevModel *m, int i, const char *s)
{
    (void)s;
    m->input.anti_windup = (LevAntiWindup)i; /* clamp, back_calculation, off: enum order */
}
static void set_interp(LevModel *m, int i, const char *s)
{
    (void)s;
    m->input.linear = (i == 1);
}
static void set_camera(LevModel *m, int i, const char *s)
{
    (void)i;
    snprintf(m->render.camera, sizeof m->render.camera, "%s", s);
}

#define OFF(f) offsetof(LevModel, f)
#define GT0 0.0, INFINITY, F_GT_MIN
#define GE0 0.0, INFINITY, 0u
/* NUM(key, field, lo, hi, flags); GT0 / GE0 stand for the last three */
#define NUM(...) NUM_(__VA_ARGS__)
#define NUM_(k, f, lo_, hi_, fl_) { .name = k, .kind = K_NUM, .off = OFF(f), .lo = lo_, .hi = hi_, .flags = fl_ }
#define NUMA(k, f)            { .name = k, .kind = K_NUM, .off = OFF(f), .lo = -INFINITY, .hi = INFINITY }
#define HOVER(k, f, flag)     { .name = k, .kind = K_NUM, .off = OFF(f), .off2 = OFF(flag), \
                                .lo = -INFINITY, .hi = INFINITY, .flags = F_HOVER }
#define INT(k, f, lo_, hi_, ch) { .name = k, .kind = K_INT, .off = OFF(f), .lo = lo_, .hi = hi_, .choices = ch }
#define BOOL(k, f)            { .name = k, .kind = K_BOOL, .off = OFF(f) }
#define CHOICE(k, ch, fn, fl_) { .name = k, .kind = K_CHOICE, .choices = ch, .set_choice = fn, .flags = fl_ }
#define PAIRS(k, f, n, show, fl_) { .name = k, .kind = K_PAIRS, .off = OFF(f), .off2 = OFF(n), \
                                    .lo = -INFINITY, .hi = INFINITY, .choices = show, .flags = fl_ }

static const KeyRow ROWS[] = {
    { .name = "preset", .kind = K_PRESET, .choices = "paper" },
    NUM("duration", duration, 0.0, 1e6, F_GT_MIN),
    NUM("dt", dt, 1e-5, 1e-2, 0u),
    { .name = "seed", .kind = K_U64, .off = OFF(seed) },

    NUM("motor.resistance", p.R, GT0),
    NUM("motor.inductance", p.L, GT0),
    NUM("motor.k", p.k, GT0),
    NUM("motor.inertia", p.J, GT0),
    NUM("motor.viscous_friction", p.b, GE0),
    NUM("motor.v_max", p.v_max, 0.0, 1000.0, F_GT_MIN),
    NUM("motor.i_max", p.i_max, GE0),                     /* 0 = no limit */
    NUM("fan.thrust_coeff", p.C, GE0),
    /* Bounds far outside any levitator: ODE's mass and inertia (2/5 m r^2) and
     * the forces m g stay normal numbers, and ODE never sees an overflow. */
    NUM("sphere.mass", p.m, 1e-9, 1e3, 0u),                /* kg */
    NUM("sphere.radius", p.radius, 1e-6, 10.0, 0u),        /* m */
    NUM("sphere.drag_coeff", p.B, GE0),
    NUM("sphere.restitution", p.restitution, 0.0, 1.0, 0u),
    NUM("sphere.friction", p.friction, GE0),
    NUM("tube.length", p.tube_length, 0.0, 1e4, F_GT_MIN), /* m */
    NUM("tube.inner_radius", p.tube_radius, 0.0, 100.0, F_GT_MIN), /* m */
    NUM("gravity", p.g, 0.0, 1000.0, 0u),

    NUMA("initial.y", init.y),
    NUMA("initial.vy", init.vy),
    NUMA("initial.x", init.x),
    NUMA("initial.z", init.z),
    NUMA("initial.vx", init.vx),                           /* m/s, horizontal velocity */
    NUMA("initial.vz", init.vz),
    HOVER("initial.omega", init.omega, init.omega_hover),
    HOVER("initial.i_a", init.i_a, init.i_a_hover),

    CHOICE("input.type", "constant|steps|pulse|pulse_train|ramp|sine|csv|pid|state_feedback",
           set_input_type, 0u),
    HOVER("input.volts", input.volts, input.volts_hover),
    PAIRS("input.steps", input.steps, input.n_steps, "[t, V]", F_T_STRICT),
    HOVER("input.base", input.base, input.base_hover),
    HOVER("input.level", input.level, input.level_hover),
    NUM("input.start", input.start, GE0),
    NUM("input.width", input.width, GE0),
    PAIRS("input.train", input.train, input.n_train, "[duration, V]", F_T_POSITIVE),
    BOOL("input.repeat", input.repeat),
    HOVER("input.from", input.from, input.from_hover),
    HOVER("input.to", input.to, input.to_hover),
    NUM("input.duration", input.duration, GE0),
    HOVER("input.offset", input.offset, input.offset_hover),
    NUMA("input.amplitude", input.amplitude),
    NUM("input.frequency", input.frequency, GE0),          /* Hz */
    NUMA("input.phase", input.phase),                      /* rad */
    { .name = "input.file", .kind = K_PATH, .off = OFF(input.file) },
    CHOICE("input.interp", "hold|linear", set_interp, 0u),

    NUMA("input.kp", input.kp),
    NUMA("input.ki", input.ki),
    NUMA("input.kd", input.kd),
    NUM("input.d_filter", input.d_filter, GE0),
    NUM("input.sample_period", input.sample_period, GT0),
    CHOICE("input.anti_windup", "clamp|back_calculation|off", set_anti_windup, F_BOOL_ALIAS),
    NUM("input.tracking_time", input.tracking_time, GT0),
    PAIRS("input.setpoints", input.setpoints, input.n_setpoints, "[t, height]", F_T_NONDECR),
    BOOL("input.setpoint_ramp", input.setpoint_ramp),
    { .name = "input.q", .kind = K_NUMLIST, .off = OFF(input.q), .off2 = OFF(input.n_q),
      .lo = 0.0, .hi = INFINITY, .nmin = 4, .nmax = 5 },
    NUM("input.r", input.r, GT0),
    NUM("input.observer_speed", input.observer_speed, GT0),

    NUM("sensor.period", sensor.period, GE0),
    NUM("sensor.noise_std", sensor.noise_std, GE0),
    NUM("sensor.quantization", sensor.quantization, GE0),
    NUM("sensor.delay", sensor.delay, GE0),
    NUMA("sensor.range_min", sensor.range_min),
    NUMA("sensor.range_max", sensor.range_max),
    BOOL("sensor.tachometer", sensor.tachometer),
    NUM("sensor.tach_noise_std", sensor.tach_noise_std, GE0),

    NUM("disturbance.force_std", dist_force_std, GE0),
    NUM("disturbance.interval", dist_interval, GT0),
    NUM("output.csv_period", csv_period, GE0),

    INT("render.width", render.width, 16.0, 8192.0, NULL),
    INT("render.height", render.height, 16.0, 8192.0, NULL),
    NUM("render.fps", render.fps, 0.0, 1000.0, F_GT_MIN),
    INT("render.msaa", render.msaa, 0.0, 4.0, "0|1|2|4"),
    CHOICE("render.camera", "split|track|wide", set_camera, 0u),
};
#define N_ROWS (sizeof ROWS / sizeof ROWS[0])

/* ---- loading context ---------------------------------------------------- */

enum { SRC_DEFAULT = 0, SRC_FILE, SRC_SET };

typedef struct RowSrc {
    int src;                    /* SRC_* */
    int line;                   /* 1-based line in the file (SRC_FILE) */
    int seq;                    /* order in which keys were set, 1.. (0 = default) */
    int *elem_line;             /* K_PAIRS from the file: line of each pair (malloc'd), else NULL */
} RowSrc;

typedef struct Ctx {
    LevModel *m;
    const char *name;           /* scene file name in messages */
    const char *dir;            /* folder of the scene file ("" = current directory) */
    char *err;
    size_t err_size;
    bool in_set;                /* applying an override */
    int seq;
    RowSrc src[N_ROWS];
} Ctx;

/* Write the one message: "FILE:LINE: KEY: text", "FILE: KEY: text" (line 0),
 * "--set KEY: text" (file NULL), "FILE:LINE: text" (key NULL).  Returns -1. */
static int report(Ctx *c, const char *file, int line, const char *key, const char *fmt, ...)
{
    if (c->err == NULL || c->err_size == 0 || c->err[0] != '\0')
        return -1;
    char head[700];
    if (file == NULL)
        snprintf(head, sizeof head, "--set %s: ", key ? key : "");
    else if (line > 0 && key)
        snprintf(head, sizeof head, "%s:%d: %s: ", file, line, key);
    else if (line > 0)
        snprintf(head, sizeof head, "%s:%d: ", file, line);
    else if (key)
        snprintf(head, sizeof head, "%s: %s: ", file, key);
    else
        snprintf(head, sizeof head, "%s: ", file);
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    snprintf(c->err, c->err_size, "%s%s", head, body);
    return -1;
}

/* A message about the value node of key `key` (while walking the file or an override). */
static int vfail(Ctx *c, const yaml_node_t *n, const char *key, const char *fmt, ...)
{
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    if (c->in_set)
        return report(c, NULL, 0, key, "%s", body);
    return report(c, c->name, (int)n->start_mark.line + 1, key, "%s", body);
}

/* A cross-check message naming row ri wherever its value came from. */
static int xfail(Ctx *c, size_t ri, const char *fmt, ...)
{
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    const RowSrc *s = &c->src[ri];
    if (s->src == SRC_SET)
        return report(c, NULL, 0, ROWS[ri].name, "%s", body);
    return report(c, c->name, s->src == SRC_FILE ? s->line : 0, ROWS[ri].name, "%s", body);
}

static int find_row(const char *name)
{
    for (size_t i = 0; i < N_ROWS; i++)
        if (strcmp(ROWS[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* True when `name` is a section: some key starts with "name.". */
static bool is_section(const char *name)
{
    size_t n = strlen(name);
    for (size_t i = 0; i < N_ROWS; i++)
        if (strncmp(ROWS[i].name, name, n) == 0 && ROWS[i].name[n] == '.')
            return true;
    return false;
}

/* ---- scalars ------------------------------------------------------------ */

static const char *stext(const yaml_node_t *n)
{
    return (const char *)n->data.scalar.value;
}

static bool is_plain(const yaml_node_t *n)
{
    return n->type == YAML_SCALAR_NODE && n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
}

static bool is_null(const yaml_node_t *n)
{
    if (!is_plain(n))
        return false;
    const char *s = stext(n);
    return !*s || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") || !strcmp(s, "NULL");
}

/* How a value reads in "(got ...)": plain scalars as written, quoted ones in
 * quotes (a quoted "3" is a string), collections by their kind. */
static const char *got(const yaml_node_t *n, char *buf, size_t size)
{
    if (n->type == YAML_MAPPING_NODE)
        return "a mapping";
    if (n->type == YAML_SEQUENCE_NODE)
        return "a sequence";
    if (is_null(n))
        return "null";
    const char *s = stext(n);
    const char *q = is_plain(n) ? "" : "\"";
    if (strlen(s) > 60)
        snprintf(buf, size, "%s%.57s...%s", q, s, q);
    else
        snprintf(buf, size, "%s%s%s", q, s, q);
    return buf;
}

/* Plain-scalar number.  0 ok, 1 not a number, 2 not finite. */
static int parse_num(const yaml_node_t *n, double *x)
{
    if (!is_plain(n) || is_null(n))
        return 1;
    const char *s = stext(n);
    const char *t = (*s == '+' || *s == '-') ? s + 1 : s;
    if (!strcmp(t, ".inf") || !strcmp(t, ".Inf") || !strcmp(t, ".INF") ||
        !strcmp(t, ".nan") || !strcmp(t, ".NaN") || !strcmp(t, ".NAN"))
        return 2;
    return lev_csvread_number(s, x);
}

static int parse_bool(const yaml_node_t *n, bool *b)
{
    if (!is_plain(n))
        return 1;
    const char *s = stext(n);
    if (!strcmp(s, "true") || !strcmp(s, "True") || !strcmp(s, "TRUE")) {
        *b = true;
        return 0;
    }
    if (!strcmp(s, "false") || !strcmp(s, "False") || !strcmp(s, "FALSE")) {
        *b = false;
        return 0;
    }
    return 1;
}

static const char *kind_name(const yaml_node_t *n)
{
    return n->type == YAML_MAPPING_NODE ? "a mapping" : "a sequence";
}

/* A number for row r from node n, with the messages for every wrong kind. */
static int get_num(Ctx *c, const KeyRow *r, const yaml_node_t *n, const char *what, double *x)
{
    char b[80];
    if (n->type != YAML_SCALAR_NODE)
        return vfail(c, n, r->name, "must be %s, not %s", what, kind_name(n));
    int e = parse_num(n, x);
    if (e == 2)
        return vfail(c, n, r->name, "must be a finite number (got %s)", got(n, b, sizeof b));
    if (e == 1 && !is_plain(n))
        return vfail(c, n, r->name, "must be %s, not a string (got %s)", what, got(n, b, sizeof b));
    if (e == 1)
        return vfail(c, n, r->name, "must be %s (got %s)", what, got(n, b, sizeof b));
    return 0;
}

/* "must be > 0", "must be in [0, 1]", ... for x outside row r's range; NULL if inside. */
static const char *range_text(const KeyRow *r, double x, char *buf, size_t size)
{
    bool lo_ok = (r->flags & F_GT_MIN) ? x > r->lo : x >= r->lo;
    bool hi_ok = x <= r->hi;
    if (lo_ok && hi_ok)
        return NULL;
    const char *op = (r->flags & F_GT_MIN) ? ">" : ">=";
    if (isinf(r->hi))
        snprintf(buf, size, "must be %s %g", op, r->lo);
    else if (isinf(r->lo))
        snprintf(buf, size, "must be <= %g", r->hi);
    else if (r->flags & F_GT_MIN)
        snprintf(buf, size, "must be > %g and <= %g", r->lo, r->hi);
    else
        snprintf(buf, size, "must be in [%g, %g]", r->lo, r->hi);
    return buf;
}

/* ---- setting one key ---------------------------------------------------- */

static int set_pairs(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (n->type != YAML_SEQUENCE_NODE)
        return vfail(c, n, r->name, "must be a list of %s pairs (got %s)", r->choices, got(n, b, sizeof b));
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    LevPair *list = count ? calloc((size_t)count, sizeof *list) : NULL;
    /* the line of each pair, for the cross-checks (the file only) */
    int *lines = count && !c->in_set ? calloc((size_t)count, sizeof *lines) : NULL;
    if (count && (!list || (!c->in_set && !lines))) {
        free(list);
        free(lines);
        return vfail(c, n, r->name, "out of memory");
    }
    const char *first = (r->flags & F_T_POSITIVE) ? "duration" : "time";
    for (int i = 0; i < count; i++) {
        yaml_node_t *e = yaml_document_get_node(d, n->data.sequence.items.start[i]);
        double v[2];
        bool ok = e && e->type == YAML_SEQUENCE_NODE &&
                  e->data.sequence.items.top - e->data.sequence.items.start == 2;
        for (int j = 0; ok && j < 2; j++) {
            yaml_node_t *s = yaml_document_get_node(d, e->data.sequence.items.start[j]);
            int pe = s ? parse_num(s, &v[j]) : 1;
            if (pe == 2) {
                free(list);
                free(lines);
                return vfail(c, s, r->name, "element %d: must be finite numbers (got %s)", i + 1,
                             got(s, b, sizeof b));
            }
            ok = (pe == 0);
        }
        if (!ok) {
            free(list);
            free(lines);
            return vfail(c, e ? e : n, r->name, "element %d must be a %s pair of numbers (got %s)",
                         i + 1, r->choices, e ? got(e, b, sizeof b) : "nothing");
        }
        const char *bad = NULL;
        if ((r->flags & F_T_POSITIVE) && !(v[0] > 0))
            bad = "must be > 0";
        else if ((r->flags & (F_T_STRICT | F_T_NONDECR)) && !(v[0] >= 0))
            bad = "must be >= 0";
        if (bad) {
            free(list);
            free(lines);
            return vfail(c, e, r->name, "element %d: %s %s (got %g)", i + 1, first, bad, v[0]);
        }
        if (i > 0 && (((r->flags & F_T_STRICT) && !(v[0] > list[i - 1].t)) ||
                      ((r->flags & F_T_NONDECR) && !(v[0] >= list[i - 1].t)))) {
            double prev = list[i - 1].t;
            free(list);
            free(lines);
            return vfail(c, e, r->name, "element %d: times must be %s (got %g after %g)", i + 1,
                         (r->flags & F_T_STRICT) ? "strictly increasing" : "non-decreasing", v[0], prev);
        }
        list[i].t = v[0];
        list[i].value = v[1];
        if (lines)
            lines[i] = (int)e->start_mark.line + 1;
    }
    char *base = (char *)c->m;
    LevPair **dst = (LevPair **)(base + r->off);
    free(*dst);
    *dst = list;
    RowSrc *src = &c->src[r - ROWS];
    free(src->elem_line);
    src->elem_line = lines;
    *(int *)(base + r->off2) = count;
    return 0;
}

static int set_numlist(Ctx *c, const KeyRow *r, yaml_document_t *d, yaml_node_t *n)
{
    char b[80];
    if (n->type != YAML_SEQUENCE_NODE)
        return vfail(c, n, r->name, "must be a list of %d %s %d numbers (got %s)", r->nmin,
                     r->nmax == r->nmin + 1 ? "or" : "to", r->nmax, got(n, b, sizeof b));
    int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
    if (count < r->nmin || count > r->nmax)
        return vfail(c, n, r->name, "must have %d %s %d entries (got %d)", r->nmin,
                     r->nmax == r->nmin + 1 ? "or" : "to", r->nmax, count);
    double v[16];   /* nmax <= 16 for every K_NUMLIST row */
    if (count > 16)
        return vfail(c, n, r->name, "too many entries (got %d)", count);
    for (int i = 0; i < count; i++) {
        yaml_node_t *e = yaml_document_get_node(d, n->data.sequence.items.start[i]);
        if (get_num(c, r, e, "a number", &v[i]) < 0)
            return -1;
        char rb[80];
        const char *bad = range_text(r, v[i], rb, sizeof rb);
        if (bad)
            return vfail(c, e, r->name, "element %d %s (got %s)", i + 1, bad, got(e, b, sizeof b));
    }
    char *base = (char *)c->m;
    memcpy(base + r->off, v, (size_t)count * sizeof v[0]);
    *(int *)(base + r->off2) = count;
    return 0;
}

/* Index of `s` in "a|b|c", or -1. */
static int choice_index(const char *choices, const char *s)
{
    size_t n = strlen(s);
    int i = 0;
    for (const char *p = choices; *p; i++) {
        const char *bar = strchr(p, '|');
        size_t len = bar ? (size_t)(bar - p) : strlen(p);
        if (len == n && strncmp(p, s, n) == 0)
            return i;
        if (!bar)
            break;
        p = bar + 1;
    }
    return -1;
}

static int choice_count(const char *choices)
{
    int k = 1;
    for (const char *p = choices; *p; p++)
        k += (*p == '|');
    return k;
}

/* "a, b or c" from "a|b|c". */
static const char *choice_list(const char *choices, char *buf, size_t size)
{
    size_t j = 0;
    int last = choice_count(choices) - 1, i = 0;
    for (const char *p = choices; *p && j + 8 < size; p++) {
        if (*p == '|') {
            const char *sep = (++i == last) ? " or " : ", ";
            j += (size_t)snprintf(buf + j, size - j, "%s", sep);
        } else {
            buf[j++] = *p;
        }
    }
    buf[j < size ? j : size - 1] = '\0';
    return buf;
}

static int apply_preset(Ctx *c, const KeyRow *r, const yaml_node_t *n)
{
    char b[80], cl[200];
    if (n->type != YAML_SCALAR_NODE || is_null(n) || choice_index(r->choices, stext(n)) < 0)
        return vfail(c, n, r->name, "unknown preset; known: %s (got %s)",
                     choice_list(r->choices, cl, sizeof cl), got(n, b, sizeof b));
    lev_params_paper(&c->m->p);      /* the only preset */
    snprintf(c->m->preset, sizeof c->m->preset, "%s", stext(n));
    return 0;
}

static int set_row(Ctx *c, size_t ri, yaml_document_t *d, yaml_node_t *n)
{
    const KeyRow *r = &ROWS[ri];
    char *base = (char *)c->m;
    char b[80], rb[120];
    switch (r->kind) {
    case K_PRESET:
        break;   /* applied before every other key (preset_pass) */
    case K_NUM: {
        bool *hover = (r->flags & F_HOVER) ? (bool *)(base + r->off2) : NULL;
        if (hover && n->type == YAML_SCALAR_NODE && !strcmp(stext(n), "hover")) {
            *hover = true;
            break;
        }
        double x;
        if (get_num(c, r, n, hover ? "a number or hover" : "a number", &x) < 0)
            return -1;
        const char *bad = range_text(r, x, rb, sizeof rb);
        if (bad)
            return vfail(c, n, r->name, "%s (got %s)", bad, got(n, b, sizeof b));
        *(double *)(base + r->off) = x;
        if (hover)
            *hover = false;
        break;
    }
    case K_INT: {
        double x;
        if (get_num(c, r, n, "an integer", &x) < 0)
            return -1;
        /* out of range first: 1e9 is an integer, but not a width */
        const char *bad = r->choices ? NULL : range_text(r, x, rb, sizeof rb);
        if (bad)
            return vfail(c, n, r->name, "%s (got %s)", bad, got(n, b, sizeof b));
        char *end;
        errno = 0;
        long v = strtol(stext(n), &end, 10);
        if (*end != '\0' || errno == ERANGE)
            return vfail(c, n, r->name, "must be an integer (got %s)", got(n, b, sizeof b));
        if (r->choices && choice_index(r->choices, stext(n)) < 0)
            return vfail(c, n, r->name, "must be %s (got %s)", choice_list(r->choices, rb, sizeof rb),
                         got(n, b, sizeof b));
        bad = range_text(r, (double)v, rb, sizeof rb);
        if (bad)
            return vfail(c, n, r->name, "%s (got %s)", bad, got(n, b, sizeof b));
        *(int *)(base + r->off) = (int)v;
        break;
    }
    case K_U64: {
        double x;
        if (get_num(c, r, n, "an integer", &x) < 0)
            return -1;
        const char *s = stext(n);
        if (x < 0)
            return vfail(c, n, r->name, "must be >= 0 (got %s)", got(n, b, sizeof b));
        char *end;
        errno = 0;
        unsigned long long v = strtoull(s, &end, 10);
        if (*end != '\0' || *s == '-')
            return vfail(c, n, r->name, "must be an integer (got %s)", got(n, b, sizeof b));
        if (errno == ERANGE)
            return vfail(c, n, r->name, "must be < 2^64 (got %s)", got(n, b, sizeof b));
        *(uint64_t *)(base + r->off) = (uint64_t)v;
        break;
    }
    case K_BOOL: {
        bool v;
        if (n->type != YAML_SCALAR_NODE)
            return vfail(c, n, r->name, "must be true or false, not %s", kind_name(n));
        if (parse_bool(n, &v))
            return vfail(c, n, r->name, "must be true or false (got %s)", got(n, b, sizeof b));
        *(bool *)(base + r->off) = v;
        break;
    }
    case K_CHOICE: {
        bool v;
        if (n->type != YAML_SCALAR_NODE)
            return vfail(c, n, r->name, "must be %s, not %s", choice_list(r->choices, rb, sizeof rb),
                         kind_name(n));
        int i = choice_index(r->choices, stext(n));
        if (i < 0 && (r->flags & F_BOOL_ALIAS) && parse_bool(n, &v) == 0)
            i = v ? 0 : choice_count(r->choices) - 1;
        if (i < 0 || is_null(n))
            return vfail(c, n, r->name, "must be %s (got %s)", choice_list(r->choices, rb, sizeof rb),
                         got(n, b, sizeof b));
        /* the text of the choice itself (a bool alias names no choice) */
        char name[64];
        const char *p = r->choices;
        for (int k = 0; k < i; k++)
            p = strchr(p, '|') + 1;
        size_t len = strcspn(p, "|");
        snprintf(name, sizeof name, "%.*s", (int)len, p);
        r->set_choice(c->m, i, name);
        break;
    }
    case K_PATH: {
        if (n->type != YAML_SCALAR_NODE)
            return vfail(c, n, r->name, "must be a file name, not %s", kind_name(n));
        const char *s = stext(n);
        if (is_null(n) || !*s)
            return vfail(c, n, r->name, "must be a file name (got %s)", got(n, b, sizeof b));
        /* relative to the scene's folder when written in the file */
        const char *dir = (c->in_set || s[0] == '/') ? "" : c->dir;
        size_t len = strlen(dir) + 1 + strlen(s) + 1;
        char *path = malloc(len);
        if (!path)
            return vfail(c, n, r->name, "out of memory");
        bool sep = *dir && dir[strlen(dir) - 1] != '/';
        snprintf(path, len, "%s%s%s", dir, sep ? "/" : "", s);
        char **dst = (char **)(base + r->off);
        free(*dst);
        *dst = path;
        break;
    }
    case K_PAIRS:
        if (set_pairs(c, r, d, n) < 0)
            return -1;
        break;
    case K_NUMLIST:
        if (set_numlist(c, r, d, n) < 0)
            return -1;
        break;
    }
    c->src[ri].src = c->in_set ? SRC_SET : SRC_FILE;
    c->src[ri].line = c->in_set ? 0 : (int)n->start_mark.line + 1;
    c->src[ri].seq = ++c->seq;
    return 0;
}

/* ---- walking the tree ---------------------------------------------------- */

static int walk_mapping(Ctx *c, yaml_document_t *d, yaml_node_t *map, const char *prefix);

/* Apply value node v to the dotted key `key` (a key of the table or a section). */
static int apply(Ctx *c, yaml_document_t *d, const char *key, yaml_node_t *key_node, yaml_node_t *v)
{
    int ri = find_row(key);
    if (ri >= 0)
        return set_row(c, (size_t)ri, d, v);
    if (is_section(key)) {
        if (is_null(v))
            return 0;   /* "motor:" with every key commented out */
        if (v->type != YAML_MAPPING_NODE) {
            char b[80];
            return vfail(c, v, key, "must be a mapping of %s.* keys (got %s)", key, got(v, b, sizeof b));
        }
        return walk_mapping(c, d, v, key);
    }
    return vfail(c, key_node ? key_node : v, key, "unknown key");
}

static int walk_mapping(Ctx *c, yaml_document_t *d, yaml_node_t *map, const char *prefix)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(d, p->key);
        yaml_node_t *v = yaml_document_get_node(d, p->value);
        if (!k || !v || k->type != YAML_SCALAR_NODE || is_null(k))
            return vfail(c, k ? k : map, prefix ? prefix : "scene", "keys must be names");
        const char *ks = stext(k);
        char key[256];
        if ((size_t)snprintf(key, sizeof key, "%s%s%s", prefix ? prefix : "", prefix ? "." : "", ks)
            >= sizeof key)
            return vfail(c, k, prefix ? prefix : "scene", "key too long");
        for (yaml_node_pair_t *q = map->data.mapping.pairs.start; q < p; q++) {
            yaml_node_t *k2 = yaml_document_get_node(d, q->key);
            if (k2 && k2->type == YAML_SCALAR_NODE && !strcmp(stext(k2), ks))
                return vfail(c, k, key, "duplicate key (first at line %d)", (int)k2->start_mark.line + 1);
        }
        if (strchr(ks, '.') && !c->in_set) {
            /* dotted names are for --set; files nest */
            if (find_row(key) >= 0 || is_section(key)) {
                char sect[256];
                snprintf(sect, sizeof sect, "%.*s", (int)strcspn(ks, "."), ks);
                return vfail(c, k, key, "unknown key (in a file, nest it: %s: {%s: ...})", sect,
                             ks + strlen(sect) + 1);
            }
            return vfail(c, k, key, "unknown key");
        }
        if (apply(c, d, key, k, v) < 0)
            return -1;
    }
    return 0;
}

/* Load one YAML document from text.  Returns 0 with *doc loaded (root may be
 * NULL: an empty text), or -1 after a message.  For a file (c->in_set false)
 * the message names the file and line; for an override, `--set KEY:`. */
static int load_doc(Ctx *c, const char *text, size_t len, const char *set_key, yaml_document_t *doc)
{
    yaml_parser_t ps;
    if (!yaml_parser_initialize(&ps))
        return report(c, c->name, 0, NULL, "out of memory");
    yaml_parser_set_input_string(&ps, (const unsigned char *)text, len);
    if (!yaml_parser_load(&ps, doc)) {
        if (set_key)
            report(c, NULL, 0, set_key, "YAML syntax error: %s", ps.problem ? ps.problem : "?");
        else
            report(c, c->name, (int)ps.problem_mark.line + 1, NULL, "YAML syntax error: %s",
                   ps.problem ? ps.problem : "?");
        yaml_parser_delete(&ps);
        return -1;
    }
    /* one document only */
    yaml_document_t more;
    if (!yaml_parser_load(&ps, &more)) {
        if (set_key)
            report(c, NULL, 0, set_key, "YAML syntax error: %s", ps.problem ? ps.problem : "?");
        else
            report(c, c->name, (int)ps.problem_mark.line + 1, NULL, "YAML syntax error: %s",
                   ps.problem ? ps.problem : "?");
        yaml_document_delete(doc);
        yaml_parser_delete(&ps);
        return -1;
    }
    yaml_node_t *extra = yaml_document_get_root_node(&more);
    int line = extra ? (int)extra->start_mark.line + 1 : 0;
    yaml_document_delete(&more);
    yaml_parser_delete(&ps);
    if (extra) {
        yaml_document_delete(doc);
        if (set_key)
            return report(c, NULL, 0, set_key, "more than one YAML document");
        return report(c, c->name, line, NULL, "more than one YAML document; a scene is one mapping");
    }
    return 0;
}

/* Split "a.b=value": key trimmed into key[], value pointer into *value. */
static int split_override(Ctx *c, const char *ov, char *key, size_t size, const char **value)
{
    const char *eq = strchr(ov, '=');
    if (!eq)
        return report(c, NULL, 0, ov, "expected KEY=VALUE");
    const char *a = ov, *z = eq;
    while (a < z && (*a == ' ' || *a == '\t'))
        a++;
    while (z > a && (z[-1] == ' ' || z[-1] == '\t'))
        z--;
    if (a == z)
        return report(c, NULL, 0, ov, "empty key before '='");
    if ((size_t)(z - a) >= size)
        return report(c, NULL, 0, ov, "key too long");
    memcpy(key, a, (size_t)(z - a));
    key[z - a] = '\0';
    *value = eq + 1;
    return 0;
}

/* Apply one override "a.b=value"; value parsed as YAML.  If only_preset,
 * apply it only when its key is `preset` (the first pass). */
static int apply_override(Ctx *c, const char *ov, bool only_preset)
{
    char key[256];
    const char *value = NULL;
    if (only_preset) {
        /* malformed overrides are reported in their turn, after the file's keys */
        const char *a = ov + strspn(ov, " \t");
        if (strncmp(a, "preset", 6) != 0 || a[6 + strspn(a + 6, " \t")] != '=')
            return 0;
    }
    if (split_override(c, ov, key, sizeof key, &value) < 0)
        return -1;
    bool preset = !strcmp(key, "preset");
    if (only_preset != preset)
        return 0;
    yaml_document_t doc;
    if (load_doc(c, value, strlen(value), key, &doc) < 0)
        return -1;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    int rc;
    if (!root) {
        rc = report(c, NULL, 0, key, "missing value after '='");
    } else if (preset) {
        rc = apply_preset(c, &ROWS[find_row("preset")], root);
        if (rc == 0) {
            size_t ri = (size_t)find_row("preset");
            c->src[ri].src = SRC_SET;
            c->src[ri].seq = ++c->seq;
        }
    } else {
        rc = apply(c, &doc, key, NULL, root);
    }
    yaml_document_delete(&doc);
    return rc;
}

/* ---- after every key: cross-checks, hover, CSV --------------------------- */

static size_t row(const char *name)
{
    int i = find_row(name);
    return i < 0 ? 0 : (size_t)i;   /* every name here is in the table (tests load each) */
}

/* Which key a cross-check names: the last one set among `names` (NULL-ended),
 * or the first if none was set. */
static size_t pick(const Ctx *c, const char *const *names)
{
    size_t best = row(names[0]);
    for (int i = 0; names[i]; i++) {
        size_t r = row(names[i]);
        if (c->src[r].seq > c->src[best].seq)
            best = r;
    }
    return best;
}
#define PICK(...) pick(c, (const char *const[]){ __VA_ARGS__, NULL })

static const char *type_name(LevInputType t)
{
    static const char *const names[] = { "constant", "steps", "pulse", "pulse_train", "ramp",
                                         "sine", "csv", "pid", "state_feedback" };
    return (unsigned)t < sizeof names / sizeof names[0] ? names[t] : "?";
}

/* A cross-check message about element k of input.setpoints: the line of that
 * pair when it came from the file. */
static int setpoint_fail(Ctx *c, int k, const char *fmt, ...)
{
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    size_t ri = row("input.setpoints");
    const RowSrc *s = &c->src[ri];
    if (s->src == SRC_FILE && s->elem_line)
        return report(c, c->name, s->elem_line[k], ROWS[ri].name, "%s", body);
    return xfail(c, ri, "%s", body);
}

static int cross_checks(Ctx *c)
{
    const LevModel *m = c->m;
    const LevParams *p = &m->p;
    if (!(p->radius < p->tube_radius))
        return xfail(c, PICK("sphere.radius", "tube.inner_radius"),
                     "needs sphere.radius < tube.inner_radius (got %g >= %g)", p->radius, p->tube_radius);
    if (!(p->tube_length > 2 * p->radius))
        return xfail(c, PICK("tube.length", "sphere.radius"),
                     "needs tube.length > 2 sphere.radius (got %g <= 2 x %g)", p->tube_length, p->radius);
    double top = p->tube_length - 2 * p->radius;   /* m, highest lowest-point: sphere at the cap */
    if (!(m->init.y >= 0 && m->init.y <= top))
        return xfail(c, PICK("initial.y", "tube.length", "sphere.radius"),
                     "needs initial.y in [0, tube.length - 2 sphere.radius] = [0, %g] (got %g)", top,
                     m->init.y);
    double room = p->tube_radius - p->radius;      /* m, lateral play of the centre */
    double off = hypot(m->init.x, m->init.z);
    if (!(off <= room))
        return xfail(c, PICK("initial.x", "initial.z", "tube.inner_radius", "sphere.radius"),
                     "needs hypot(initial.x, initial.z) <= tube.inner_radius - sphere.radius = %g (got %g)",
                     room, off);
    if (!(m->dt <= m->duration))
        return xfail(c, PICK("dt", "duration"), "needs dt <= duration (got %g > %g)", m->dt, m->duration);
    if (!(m->input.sample_period >= m->dt))
        return xfail(c, PICK("input.sample_period", "dt"), "needs input.sample_period >= dt (got %g < %g)",
                     m->input.sample_period, m->dt);
    if (!(m->sensor.range_min < m->sensor.range_max))
        return xfail(c, PICK("sensor.range_min", "sensor.range_max"),
                     "needs sensor.range_min < sensor.range_max (got %g >= %g)", m->sensor.range_min,
                     m->sensor.range_max);
    const LevInputSpec *in = &m->input;
    const char *tn = type_name(in->type);
    switch (in->type) {
    case LEV_INPUT_STEPS:
        if (in->n_steps < 1)
            return xfail(c, PICK("input.type", "input.steps"),
                         "input.type %s needs a non-empty input.steps list of [t, V] pairs", tn);
        break;
    case LEV_INPUT_PULSE:
        if (!(in->width > 0))
            return xfail(c, PICK("input.type", "input.width"), "input.type %s needs input.width > 0 (got %g)",
                         tn, in->width);
        break;
    case LEV_INPUT_PULSE_TRAIN:
        if (in->n_train < 1)
            return xfail(c, PICK("input.type", "input.train"),
                         "input.type %s needs a non-empty input.train list of [duration, V] pairs", tn);
        break;
    case LEV_INPUT_CSV:
        if (!in->file)
            return xfail(c, PICK("input.type", "input.file"), "input.type %s needs input.file", tn);
        break;
    case LEV_INPUT_PID:
    case LEV_INPUT_STATE_FEEDBACK:
        if (in->n_setpoints < 1)
            return xfail(c, PICK("input.type", "input.setpoints"),
                         "input.type %s needs a non-empty input.setpoints list of [t, height] pairs", tn);
        /* every height reachable: the sphere's lowest point travels from the grille
         * (0) to the cap (tube.length - 2 sphere.radius); levc_create checks it
         * again, without a line */
        for (int k = 0; k < in->n_setpoints; k++) {
            double h = in->setpoints[k].value;
            if (!(h >= 0.0 && h <= top + 1e-12))   /* the tolerance of levc_create */
                return setpoint_fail(c, k, "height %g m is outside the tube's travel [0, %g] m", h, top);
        }
        break;
    default:
        break;
    }
    return 0;
}

static int resolve_hover(Ctx *c)
{
    LevModel *m = c->m;
    LevInputSpec *in = &m->input;
    struct { bool flag; double *dst; const char *key; int what; } hv[] = {
        {m->init.omega_hover, &m->init.omega, "initial.omega", 0},
        {m->init.i_a_hover, &m->init.i_a, "initial.i_a", 1},
        {in->volts_hover, &in->volts, "input.volts", 2},
        {in->base_hover, &in->base, "input.base", 2},
        {in->level_hover, &in->level, "input.level", 2},
        {in->from_hover, &in->from, "input.from", 2},
        {in->to_hover, &in->to, "input.to", 2},
        {in->offset_hover, &in->offset, "input.offset", 2},
    };
    int n = (int)(sizeof hv / sizeof hv[0]);
    LevEquilibrium e = lev_equilibrium(&m->p);  /* w* = sqrt(g m / C), i* = b w* / k, v* */
    for (int k = 0; k < n; k++) {
        if (!hv[k].flag)
            continue;
        if (!(m->p.C > 0))
            return xfail(c, row(hv[k].key), "hover needs fan.thrust_coeff > 0 (got %g)", m->p.C);
        *hv[k].dst = hv[k].what == 0 ? e.omega : hv[k].what == 1 ? e.i_a : e.v;
    }
    return 0;
}

/* The samples of input.type csv (lev_csvread_opt): optional header, rows
 * "t,v" (more columns are ignored), '#' comments and blank lines skipped,
 * lines of at most LEVS_MAX_CSV_LINE characters; here: times >= 0 and
 * non-decreasing, at least one row. */
static int load_csv(Ctx *c)
{
    LevInputSpec *in = &c->m->input;
    const char *path = in->file;
    const char *key = "input.file";
    static const char *const cols[2] = { "t", "v" };
    const LevCsvOptions opt = { .header_optional = true, .names = cols, .n_names = 2,
                                .ignore_extra = true, .max_line = LEVS_MAX_CSV_LINE };
    LevCsvTable t;
    LevCsvError e;
    if (lev_csvread_opt(path, &opt, &t, &e) != 0) {
        if (e.sys_errno)
            return xfail(c, row(key), "cannot read '%s': %s", path, strerror(e.sys_errno));
        return report(c, path, e.line, key, "%s", e.what);
    }
    if (t.n_rows == 0) {
        lev_csvread_free(&t);
        return report(c, path, 0, key, "no samples (rows 't,v')");
    }
    LevPair *s = malloc((size_t)t.n_rows * sizeof *s);
    if (!s) {
        lev_csvread_free(&t);
        return report(c, path, 0, key, "out of memory");
    }
    for (int i = 0; i < t.n_rows; i++) {
        const double tv = t.data[2 * i], vv = t.data[2 * i + 1];
        int rc = 0;
        if (!(tv >= 0))
            rc = report(c, path, t.line[i], key, "time must be >= 0 (got %g)", tv);
        else if (i > 0 && tv < s[i - 1].t)
            rc = report(c, path, t.line[i], key, "times must be non-decreasing (got %g after %g)", tv,
                        s[i - 1].t);
        if (rc < 0) {
            free(s);
            lev_csvread_free(&t);
            return -1;
        }
        s[i].t = tv;
        s[i].value = vv;
    }
    free(in->samples);
    in->samples = s;
    in->n_samples = t.n_rows;
    lev_csvread_free(&t);
    return 0;
}

/* ---- entry points ------------------------------------------------------- */

static int load_text(Ctx *c, const char *text, size_t len, const char *const *ov, int n_ov)
{
    yaml_document_t doc;
    if (load_doc(c, text, len, NULL, &doc) < 0)
        return -1;
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    int rc = 0;
    if (root && !(root->type == YAML_MAPPING_NODE ||
                  (root->type == YAML_SCALAR_NODE && is_null(root)))) {
        rc = report(c, c->name, (int)root->start_mark.line + 1, NULL,
                    "a scene must be a mapping of keys (got %s)",
                    root->type == YAML_SEQUENCE_NODE ? "a sequence" : "a scalar");
    }
    bool map = rc == 0 && root && root->type == YAML_MAPPING_NODE;
    /* 1. the preset, wherever it is written */
    if (map) {
        for (yaml_node_pair_t *p = root->data.mapping.pairs.start; rc == 0 && p < root->data.mapping.pairs.top; p++) {
            yaml_node_t *k = yaml_document_get_node(&doc, p->key);
            if (k && k->type == YAML_SCALAR_NODE && !strcmp(stext(k), "preset"))
                rc = apply_preset(c, &ROWS[row("preset")], yaml_document_get_node(&doc, p->value));
        }
    }
    c->in_set = true;
    for (int i = 0; rc == 0 && i < n_ov; i++)
        rc = apply_override(c, ov[i], true);
    c->in_set = false;
    /* 2. every key of the file */
    if (rc == 0 && map)
        rc = walk_mapping(c, &doc, root, NULL);
    yaml_document_delete(&doc);
    /* 3. the overrides */
    c->in_set = true;
    for (int i = 0; rc == 0 && i < n_ov; i++)
        rc = apply_override(c, ov[i], false);
    c->in_set = false;
    if (rc == 0)
        rc = cross_checks(c);
    if (rc == 0)
        rc = resolve_hover(c);
    if (rc == 0 && c->m->input.type == LEV_INPUT_CSV)
        rc = load_csv(c);
    return rc;
}

static int load_common(const char *name, const char *dir, const char *text, size_t len,
                       const char *const *ov, int n_ov, LevModel *out, char *err, size_t err_size)
{
    Ctx *c = calloc(1, sizeof *c);
    if (err && err_size)
        err[0] = '\0';
    lev_model_default(out);
    snprintf(out->source, sizeof out->source, "%s", name);
    if (!c) {
        if (err && err_size)
            snprintf(err, err_size, "%s: out of memory", name);
        return -1;
    }
    c->m = out;
    c->name = name;
    c->dir = dir;
    c->err = err;
    c->err_size = err_size;
    int rc = load_text(c, text, len, ov, n_ov);
    for (size_t i = 0; i < N_ROWS; i++)
        free(c->src[i].elem_line);
    free(c);
    if (rc < 0) {
        lev_model_free(out);
        return -1;
    }
    return 0;
}

int levs_scene_load_string(const char *name, const char *yaml_text, const char *const *overrides,
                           int n_overrides, LevModel *out, char *err, size_t err_size)
{
    return load_common(name, "", yaml_text, strlen(yaml_text), overrides, n_overrides, out, err,
                       err_size);
}

int levs_scene_load(const char *path, const char *const *overrides, int n_overrides, LevModel *out,
                    char *err, size_t err_size)
{
    FILE *f = fopen(path, "rb");
    char *text = NULL;
    size_t len = 0, cap = 0;
    int e = 0;
    if (f) {
        for (;;) {
            if (len > LEVS_MAX_SCENE_BYTES) {   /* /dev/zero, a wrong file */
                e = EFBIG;
                break;
            }
            if (len + 4096 + 1 > cap) {
                size_t nc = cap ? 2 * cap : 16384;
                char *nt = realloc(text, nc);
                if (!nt) {
                    e = ENOMEM;
                    break;
                }
                text = nt;
                cap = nc;
            }
            size_t got_n = fread(text + len, 1, cap - len - 1, f);
            len += got_n;
            if (got_n == 0) {
                if (ferror(f))
                    e = errno ? errno : EIO;
                break;
            }
        }
        fclose(f);
    } else {
        e = errno;
    }
    if (e) {
        free(text);
        lev_model_default(out);
        if (err && err_size)
        {
            if (e == EFBIG)
                snprintf(err, err_size, "%s: cannot read: larger than %d bytes, not a scene", path,
                         LEVS_MAX_SCENE_BYTES);
            else
                snprintf(err, err_size, "%s: cannot read: %s", path, strerror(e));
        }
        return -1;
    }
    text[len] = '\0';
    /* folder of the scene, for input.file: "" (current directory), "/", "a/b" */
    const char *slash = strrchr(path, '/');
    size_t dl = slash ? (slash == path ? 1 : (size_t)(slash - path)) : 0;
    char *dir = malloc(dl + 1);
    if (!dir) {
        free(text);
        lev_model_default(out);
        if (err && err_size)
            snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }
    memcpy(dir, path, dl);
    dir[dl] = '\0';
    int rc = load_common(path, dir, text, len, overrides, n_overrides, out, err, err_size);
    free(dir);
    free(text);
    return rc;
}

void levs_keys_print(FILE *f)
{
    for (size_t i = 0; i < N_ROWS; i++) {
        const KeyRow *r = &ROWS[i];
        char what[200], cl[200];
        switch (r->kind) {
        case K_PRESET:
            snprintf(what, sizeof what, "%s (applied first)", choice_list(r->choices, cl, sizeof cl));
            break;
        case K_NUM:
        case K_INT: {
            char rb[120];
            const char *range = range_text(r, -INFINITY, rb, sizeof rb);  /* -inf is outside every range but ANY */
            const char *type = r->kind == K_INT ? "integer" : "number";
            if (r->kind == K_INT && r->choices)
                snprintf(what, sizeof what, "integer: %s", choice_list(r->choices, cl, sizeof cl));
            else
                snprintf(what, sizeof what, "%s%s%s%s", type, (r->flags & F_HOVER) ? " or hover" : "",
                         range ? ", " : "", range ? range + strlen("must be ") : "");
            break;
        }
        case K_U64:
            snprintf(what, sizeof what, "integer >= 0");
            break;
        case K_BOOL:
            snprintf(what, sizeof what, "true or false");
            break;
        case K_CHOICE:
            snprintf(what, sizeof what, "%s%s", choice_list(r->choices, cl, sizeof cl),
                     (r->flags & F_BOOL_ALIAS) ? " (true, false alias the first, last)" : "");
            break;
        case K_PATH:
            snprintf(what, sizeof what, "file name, relative to the scene's folder");
            break;
        case K_PAIRS:
            snprintf(what, sizeof what, "list of %s pairs", r->choices);
            break;
        case K_NUMLIST:
            snprintf(what, sizeof what, "list of %d %s %d numbers >= %g", r->nmin,
                     r->nmax == r->nmin + 1 ? "or" : "to", r->nmax, r->lo);
            break;
        }
        fprintf(f, "%-24s %s\n", r->name, what);
    }
}
