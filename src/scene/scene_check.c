/* Scene loading, after every key: cross-checks between keys, `hover`, and
 * the samples of input.type csv (see scene_internal.h). */
#include "scene/scene_internal.h"

#include "core/core_input.h"
#include "util/util_csvread.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- after every key: cross-checks, hover, CSV --------------------------- */

size_t levs_row(const char *name)
{
    int i = levs_find_row(name);
    return i < 0 ? 0 : (size_t)i;   /* every name here is in the table (tests load each) */
}

/* Which key a cross-check names: the last one set among `names` (NULL-ended),
 * or the first if none was set. */
static size_t pick(const Ctx *c, const char *const *names)
{
    size_t best = levs_row(names[0]);
    for (int i = 0; names[i]; i++) {
        size_t r = levs_row(names[i]);
        if (c->src[r].seq > c->src[best].seq)
            best = r;
    }
    return best;
}
#define PICK(...) pick(c, (const char *const[]){ __VA_ARGS__, NULL })

/* A cross-check message about element k of input.setpoints: the line of that
 * pair when it came from the file. */
static int setpoint_fail(Ctx *c, int k, const char *fmt, ...)
{
    char body[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    size_t ri = levs_row("input.setpoints");
    const RowSrc *s = &c->src[ri];
    if (s->src == SRC_FILE && s->elem_line)
        return levs_report(c, c->name, s->elem_line[k], levs_rows[ri].name, "%s", body);
    return levs_xfail(c, ri, "%s", body);
}

/* A key of the other motor or fan model, set in the file or by --set, would
 * be ignored silently: refuse it.  NULL-ended lists. */
static const char *const DC_KEYS[] = { "motor.resistance", "motor.inductance", "motor.k",
    "motor.inertia", "motor.viscous_friction", "motor.i_max", "initial.i_a", NULL };
static const char *const PT2_KEYS[] = { "motor.time_constant", "motor.damping", "motor.gain",
    "initial.omega_rate", NULL };
static const char *const LAG_KEYS[] = { "motor.time_constant", "motor.gain", "motor.u_offset",
    "initial.airspeed", NULL };
static const char *const PAPER_FAN_KEYS[] = { "fan.thrust_coeff", "sphere.drag_coeff", NULL };
static const char *const GAP_KEYS[] = { "fan.flow_coeff", "fan.force_coeff", NULL };
static const char *const AIRSPEED_KEYS[] = { "sphere.drag_coeff", "fan.height_decay", NULL };
/* what a fan-speed motor (dc, pt2) has that the lag actuator has not */
static const char *const OMEGA_KEYS[] = { "initial.omega", NULL };

static bool in_null_list(const char *const *list, const char *key)
{
    for (int i = 0; list && list[i]; i++)
        if (!strcmp(list[i], key))
            return true;
    return false;
}

/* keys[] not in own[] (the model's own keys, or NULL) must be defaults */
static int foreign_keys_but(Ctx *c, const char *const *keys, const char *const *own,
                            const char *model_key, const char *model)
{
    for (int i = 0; keys[i]; i++) {
        if (in_null_list(own, keys[i]))
            continue;
        size_t r = levs_row(keys[i]);
        if (c->src[r].src != SRC_DEFAULT)
            return levs_xfail(c, r, "is not used by %s %s (set %s to the model it belongs to, "
                              "or remove it)", model_key, model, model_key);
    }
    return 0;
}

static int model_checks(Ctx *c)
{
    const LevParams *p = &c->m->p;
    static const char *const *const MOTOR_KEYS[] = { DC_KEYS, PT2_KEYS, LAG_KEYS };
    static const char *const *const FAN_KEYS[] = { PAPER_FAN_KEYS, GAP_KEYS, AIRSPEED_KEYS };
    const unsigned mm = (unsigned)p->motor_model, fm = (unsigned)p->fan_model;
    const char *mn = lev_motor_model_name(p->motor_model), *fn = lev_fan_model_name(p->fan_model);
    /* the keys of the other motors and fans, but those this one shares */
    for (unsigned k = 0; k < 3; k++) {
        if (k != mm && foreign_keys_but(c, MOTOR_KEYS[k], MOTOR_KEYS[mm], "motor.model", mn) != 0)
            return -1;
        if (k != fm && foreign_keys_but(c, FAN_KEYS[k], FAN_KEYS[fm], "fan.model", fn) != 0)
            return -1;
    }
    if (mm == LEV_MOTOR_LAG && foreign_keys_but(c, OMEGA_KEYS, NULL, "motor.model", mn) != 0)
        return -1;
    /* the lag actuator drives the air speed, which only the airspeed law reads
     * (and that law needs an air speed, not a fan speed) */
    if ((mm == LEV_MOTOR_LAG) != (fm == LEV_FAN_AIRSPEED))
        return levs_xfail(c, PICK("fan.model", "motor.model", "preset"),
                          "fan.model %s with motor.model %s: the lag actuator's state is an air "
                          "speed (m/s), read only by fan.model airspeed, and that law needs it: "
                          "use fan.model airspeed with motor.model lag, or neither", fn, mn);
    if (fm == LEV_FAN_AIRSPEED && !(p->B > 0.0))
        return levs_xfail(c, PICK("sphere.drag_coeff", "fan.model", "preset"),
                          "fan.model airspeed needs sphere.drag_coeff > 0 (got %g kg/m): it is "
                          "the law's force coefficient", p->B);
    return 0;
}

/* ---- keys the input type does not use, the CSV period ------------------- */

/* The input.* keys each built-in input type reads ('|'-separated suffixes).
 * A key set in the file or by --set that its type does not read is an error:
 * a silent no-op would make a sweep over it do nothing.  Types past this
 * table (added elsewhere) are not checked here. */
static const char *const INPUT_USES[] = {
    [LEV_INPUT_CONSTANT] = "volts",
    [LEV_INPUT_STEPS] = "steps",
    [LEV_INPUT_PULSE] = "base|level|start|width",
    [LEV_INPUT_PULSE_TRAIN] = "train|start|base|repeat",
    [LEV_INPUT_RAMP] = "from|to|start|duration",
    [LEV_INPUT_SINE] = "offset|amplitude|frequency|phase",
    [LEV_INPUT_CSV] = "file|interp",
    [LEV_INPUT_PID] = "kp|ki|kd|d_filter|sample_period|anti_windup|tracking_time|setpoints|"
                      "setpoint_ramp",
    [LEV_INPUT_STATE_FEEDBACK] = "q|r|observer_speed|sample_period|anti_windup|tracking_time|"
                                 "setpoints|setpoint_ramp",
    /* the shared sampler (setpoints, sample clock) and the law's own keys */
    [LEV_INPUT_PLUGIN] = "library|params|sample_period|setpoints|setpoint_ramp",
    [LEV_INPUT_EXTERNAL] = "command|timeout|protocol|sample_period|setpoints|setpoint_ramp",
    [LEV_INPUT_LOG] = "log",
};

static bool in_list(const char *list, const char *word)
{
    size_t n = strlen(word);
    for (const char *p = list; p; p = strchr(p, '|'), p = p ? p + 1 : NULL)
        if (strncmp(p, word, n) == 0 && (p[n] == '|' || p[n] == '\0'))
            return true;
    return false;
}

static int unused_input_keys(Ctx *c)
{
    unsigned t = (unsigned)c->m->input.type;
    if (t >= sizeof INPUT_USES / sizeof INPUT_USES[0] || !INPUT_USES[t])
        return 0;
    /* --set input.type=... switches the type of a scene: the file's keys for
     * its own type are then left behind on purpose; --set keys still count */
    const bool type_overridden = c->src[levs_row("input.type")].src == SRC_SET;
    for (size_t i = 0; i < levs_n_rows; i++) {
        const char *name = levs_rows[i].name;
        if (strncmp(name, "input.", 6) != 0 || !strcmp(name, "input.type") ||
            (c->src[i].src != SRC_FILE && c->src[i].src != SRC_SET) ||
            (c->src[i].src == SRC_FILE && type_overridden))
            continue;
        if (!in_list(INPUT_USES[t], name + 6)) {
            char uses[256];
            size_t w = 0;
            uses[0] = '\0';
            for (const char *p = INPUT_USES[t]; *p && w + 8 < sizeof uses; p++) {
                if (p == INPUT_USES[t] || p[-1] == '|')
                    w += (size_t)snprintf(uses + w, sizeof uses - w, "%sinput.",
                                          p == INPUT_USES[t] ? "" : ", ");
                if (*p != '|' && w + 1 < sizeof uses) {
                    uses[w++] = *p;
                    uses[w] = '\0';
                }
            }
            return levs_xfail(c, i, "not used by input.type %s (it reads %s)",
                              lev_input_type_name((LevInputType)t), uses);
        }
    }
    return 0;
}

/* Rows are written at whole steps: a period between two multiples of dt would
 * give uneven rows (0.0015 s at dt = 1 ms: 1 ms and 2 ms apart). */
static int csv_period_whole_steps(Ctx *c)
{
    const double P = c->m->csv_period, dt = c->m->dt;
    if (!(P > 0.0) || P < dt)
        return 0;   /* 0, or under one step: a row every step */
    double k = P / dt, r = round(k);
    if (r >= 1.0 && fabs(k - r) <= 1e-9 * r)
        return 0;
    double lo = floor(k) * dt, hi = ceil(k) * dt;
    if (lo <= 0.0)
        return levs_xfail(c, levs_row("output.csv_period"),
                          "%g s is not a whole number of steps of dt = %g s (nearest valid: %g, "
                          "or 0 for every step)", P, dt, hi);
    return levs_xfail(c, levs_row("output.csv_period"),
                      "%g s is not a whole number of steps of dt = %g s (nearest valid: %g or %g)",
                      P, dt, lo, hi);
}

int levs_cross_checks(Ctx *c)
{
    const LevModel *m = c->m;
    const LevParams *p = &m->p;
    if (model_checks(c) != 0)
        return -1;
    if (!(p->radius < p->tube_radius))
        return levs_xfail(c, PICK("sphere.radius", "tube.inner_radius"),
                     "needs sphere.radius < tube.inner_radius (got %g >= %g)", p->radius, p->tube_radius);
    if (!(p->tube_length > 2 * p->radius))
        return levs_xfail(c, PICK("tube.length", "sphere.radius"),
                     "needs tube.length > 2 sphere.radius (got %g <= 2 x %g)", p->tube_length, p->radius);
    double top = lev_travel_top(p);   /* m, highest lowest-point: sphere at the cap */
    if (!(m->init.y >= 0 && m->init.y <= top))
        return levs_xfail(c, PICK("initial.y", "tube.length", "sphere.radius"),
                     "needs initial.y in [0, tube.length - 2 sphere.radius] = [0, %g] (got %g)", top,
                     m->init.y);
    double room = p->tube_radius - p->radius;      /* m, lateral play of the centre */
    double off = hypot(m->init.x, m->init.z);
    if (!(off <= room))
        return levs_xfail(c, PICK("initial.x", "initial.z", "tube.inner_radius", "sphere.radius"),
                     "needs hypot(initial.x, initial.z) <= tube.inner_radius - sphere.radius = %g (got %g)",
                     room, off);
    if (!(m->dt <= m->duration))
        return levs_xfail(c, PICK("dt", "duration"), "needs dt <= duration (got %g > %g)", m->dt, m->duration);
    if (!(m->input.sample_period >= m->dt))
        return levs_xfail(c, PICK("input.sample_period", "dt"), "needs input.sample_period >= dt (got %g < %g)",
                     m->input.sample_period, m->dt);
    if (!(m->sensor.range_min < m->sensor.range_max))
        return levs_xfail(c, PICK("sensor.range_min", "sensor.range_max"),
                     "needs sensor.range_min < sensor.range_max (got %g >= %g)", m->sensor.range_min,
                     m->sensor.range_max);
    const LevInputSpec *in = &m->input;
    const char *tn = lev_input_type_name(in->type);
    switch (in->type) {
    case LEV_INPUT_STEPS:
        if (in->n_steps < 1)
            return levs_xfail(c, PICK("input.type", "input.steps"),
                         "input.type %s needs a non-empty input.steps list of [t, V] pairs", tn);
        break;
    case LEV_INPUT_PULSE:
        if (!(in->width > 0))
            return levs_xfail(c, PICK("input.type", "input.width"), "input.type %s needs input.width > 0 (got %g)",
                         tn, in->width);
        break;
    case LEV_INPUT_PULSE_TRAIN:
        if (in->n_train < 1)
            return levs_xfail(c, PICK("input.type", "input.train"),
                         "input.type %s needs a non-empty input.train list of [duration, V] pairs", tn);
        break;
    case LEV_INPUT_CSV:
        if (!in->file)
            return levs_xfail(c, PICK("input.type", "input.file"), "input.type %s needs input.file", tn);
        break;
    case LEV_INPUT_LOG:
        if (!in->log)
            return levs_xfail(c, PICK("input.type", "input.log"),
                              "input.type %s needs input.log (a measured log's descriptor)", tn);
        break;
    case LEV_INPUT_PLUGIN:
    case LEV_INPUT_EXTERNAL:
        if (in->type == LEV_INPUT_PLUGIN && !in->library)
            return levs_xfail(c, PICK("input.type", "input.library"),
                              "input.type %s needs input.library (a shared object)", tn);
        if (in->type == LEV_INPUT_EXTERNAL && in->n_command < 1)
            return levs_xfail(c, PICK("input.type", "input.command"),
                              "input.type %s needs input.command (a list: program and arguments)", tn);
        /* setpoints as for the built-in controllers */
        /* fall through */
    case LEV_INPUT_PID:
    case LEV_INPUT_STATE_FEEDBACK: {
        if (in->n_setpoints < 1)
            return levs_xfail(c, PICK("input.type", "input.setpoints"),
                         "input.type %s needs a non-empty input.setpoints list of [t, height] pairs", tn);
        /* every height reachable (the controllers check it again, without a line) */
        int bad = lev_setpoint_unreachable(m);
        if (bad >= 0)
            return setpoint_fail(c, bad, "height %g m is outside the tube's travel [0, %g] m",
                                 in->setpoints[bad].value, top);
        /* the LQR design model is the DC motor's (the design refuses it again, without a line) */
        if (in->type == LEV_INPUT_STATE_FEEDBACK && p->motor_model != LEV_MOTOR_DC)
            return levs_xfail(c, PICK("input.type", "motor.model", "preset"),
                              "state_feedback is designed on the DC motor (motor.model dc); "
                              "motor.model %s is not supported: use input.type pid",
                              lev_motor_model_name(p->motor_model));
        break;
    }
    default:
        break;
    }
    if (unused_input_keys(c) != 0 || csv_period_whole_steps(c) != 0)
        return -1;
    /* a sensor.* key set: open-loop runs read the sensor too (y_measured) */
    for (size_t i = 0; i < levs_n_rows; i++)
        if (!strncmp(levs_rows[i].name, "sensor.", 7) && c->src[i].src != SRC_DEFAULT)
            c->m->sensor.active = true;
    return 0;
}

bool levs_param_word(const char *s)
{
    static const char *const words[] = {"hover", "hover_voltage", "hover_omega",
                                        "hover_current", "v_max", "i_max", "dt"};
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (!strcmp(s, words[i]))
            return true;
    return false;
}

/* input.params "kp=1 u0=@hover" -> "kp=1 u0=3.2075293808551159" on the design model. */
static int resolve_param_words(Ctx *c)
{
    LevModel *m = c->m;
    const char *in = m->input.params;
    if (!in || !strchr(in, '@'))
        return 0;
    const LevParams *d = lev_design_params(m);
    LevEquilibrium e = lev_equilibrium(d);
    size_t ri = levs_row("input.params");
    if (!(isfinite(e.omega) && isfinite(e.v) && isfinite(e.i_a)))
        return levs_xfail(c, ri, "hover: the equilibrium of the design model is not finite "
                          "(omega* = %g rad/s, v* = %g V)", e.omega, e.v);
    size_t cap = strlen(in) * 4 + 64, len = 0;
    char *out = malloc(cap);
    if (!out)
        return levs_xfail(c, ri, "out of memory");
    for (const char *p = in; *p;) {
        const char *at = strchr(p, '@');
        size_t lit = at ? (size_t)(at - p) : strlen(p);
        if (len + lit + 32 >= cap) {
            cap = 2 * (len + lit + 32);
            char *o2 = realloc(out, cap);
            if (!o2) {
                free(out);
                return levs_xfail(c, ri, "out of memory");
            }
            out = o2;
        }
        memcpy(out + len, p, lit);
        len += lit;
        if (!at)
            break;
        size_t wl = strcspn(at + 1, " ");
        char word[32];
        snprintf(word, sizeof word, "%.*s", (int)(wl < 31 ? wl : 31), at + 1);
        double x = !strcmp(word, "hover_omega")     ? e.omega
                   : !strcmp(word, "hover_current") ? e.i_a
                   : !strcmp(word, "v_max")         ? d->v_max
                   : !strcmp(word, "i_max")         ? d->i_max
                   : !strcmp(word, "dt")            ? m->dt
                                                    : e.v;   /* hover, hover_voltage */
        len += (size_t)snprintf(out + len, cap - len, "%.17g", x);
        p = at + 1 + wl;
    }
    out[len] = '\0';
    free(m->input.params);
    m->input.params = out;
    return 0;
}

int levs_resolve_hover(Ctx *c)
{
    if (resolve_param_words(c) != 0)
        return -1;
    LevModel *m = c->m;
    LevInputSpec *in = &m->input;
    struct { bool flag; double *dst; const char *key; int what; } hv[] = {
        {m->init.omega_hover, &m->init.omega, "initial.omega", 0},
        {m->init.i_a_hover, &m->init.i_a, "initial.i_a", 1},
        {m->init.airspeed_hover, &m->init.airspeed, "initial.airspeed", 0},
        {in->volts_hover, &in->volts, "input.volts", 2},
        {in->base_hover, &in->base, "input.base", 2},
        {in->level_hover, &in->level, "input.level", 2},
        {in->from_hover, &in->from, "input.from", 2},
        {in->to_hover, &in->to, "input.to", 2},
        {in->offset_hover, &in->offset, "input.offset", 2},
    };
    int n = (int)(sizeof hv / sizeof hv[0]);
    /* w* (a* for airspeed) per fan law, i* (0 for pt2, lag) and v* per motor
     * (model.h, lev_equilibrium_at): at the initial height, where the
     * airspeed law with fan.height_decay > 0 hovers for this input */
    LevEquilibrium e = lev_equilibrium_at(&m->p, m->init.y);
    for (int k = 0; k < n; k++) {
        if (!hv[k].flag)
            continue;
        if (m->p.fan_model == LEV_FAN_PAPER && !(m->p.C > 0))
            return levs_xfail(c, levs_row(hv[k].key), "hover needs fan.thrust_coeff > 0 (got %g)", m->p.C);
        if (m->p.fan_model == LEV_FAN_AIRSPEED && !(m->p.B > 0))
            return levs_xfail(c, levs_row(hv[k].key), "hover needs sphere.drag_coeff > 0 (got %g)", m->p.B);
        /* a thrust coefficient near 1e-320 passes > 0 but gives an infinite
         * speed, and the run would blow up at its first step */
        if (!(isfinite(e.omega) && isfinite(e.v) && isfinite(e.i_a)))
            return levs_xfail(c, levs_row(hv[k].key), "hover: the equilibrium is not finite "
                              "(omega* = %g rad/s, v* = %g V)", e.omega, e.v);
        *hv[k].dst = hv[k].what == 0 ? e.omega : hv[k].what == 1 ? e.i_a : e.v;
    }
    return 0;
}

/* The samples of input.type csv (lev_csvread_opt): optional header, rows
 * "t,v" (more columns are ignored), '#' comments and blank lines skipped,
 * lines of at most LEVS_MAX_CSV_LINE characters; here: times >= 0 and
 * non-decreasing, at least one row. */
int levs_load_csv(Ctx *c)
{
    LevInputSpec *in = &c->m->input;
    const char *path = in->file;
    const char *key = "input.file";
    static const char *const cols[2] = { "t", "v" };
    const LevCsvOptions opt = { .header_optional = true, .names = cols, .n_names = 2,
                                .ignore_extra = true, .max_line = LEVS_MAX_CSV_LINE,
                                .max_rows = LEVS_MAX_CSV_ROWS };
    LevCsvTable t;
    LevCsvError e;
    if (lev_csvread_opt(path, &opt, &t, &e) != 0) {
        if (e.sys_errno)
            return levs_xfail(c, levs_row(key), "cannot read '%s': %s", path, strerror(e.sys_errno));
        return levs_report(c, path, e.line, key, "%s", e.what);
    }
    if (t.n_rows == 0) {
        lev_csvread_free(&t);
        return levs_report(c, path, 0, key, "no samples (rows 't,v')");
    }
    LevPair *s = malloc((size_t)t.n_rows * sizeof *s);
    if (!s) {
        lev_csvread_free(&t);
        return levs_report(c, path, 0, key, "out of memory");
    }
    for (int i = 0; i < t.n_rows; i++) {
        const double tv = t.data[2 * i], vv = t.data[2 * i + 1];
        int rc = 0;
        if (!(tv >= 0))
            rc = levs_report(c, path, t.line[i], key, "time must be >= 0 (got %g)", tv);
        else if (i > 0 && tv < s[i - 1].t)
            rc = levs_report(c, path, t.line[i], key, "times must be non-decreasing (got %g after %g)", tv,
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
