/* The key table: the single source of truth for every scene key (its kind,
 * destination in LevModel, range, flags), and levs_keys_print. */
#include "scene/scene_internal.h"

#include "core/core_input.h"
#include "util/util_csvread.h"

#include <assert.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void set_input_type(LevModel *m, int i, const char *s)
{
    (void)i;
    int t = lev_input_type_parse(s);       /* by name: core's one table (core_input.c) */
    assert(t >= 0 && "an input.type choice without a name in core_input.c");
    m->input.type = (LevInputType)t;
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
static void set_fan_model(LevModel *m, int i, const char *s)
{
    (void)s;
    m->p.fan_model = (LevFanModel)i;       /* paper, gap_flow, airspeed: enum order */
}
static void set_motor_model(LevModel *m, int i, const char *s)
{
    (void)s;
    m->p.motor_model = (LevMotorModel)i;   /* dc, pt2, lag: enum order */
}
static void set_camera(LevModel *m, int i, const char *s)
{
    (void)i;
    snprintf(m->render.camera, sizeof m->render.camera, "%s", s);
}
static void set_chart_left(LevModel *m, int i, const char *s)
{
    (void)s;
    m->render.chart.left = i;              /* height|radial: LEV_CHART_* order */
}
static void set_chart_right(LevModel *m, int i, const char *s)
{
    (void)s;
    m->render.chart.right = i;             /* voltage|current|none: LEV_CHART_* order */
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

const KeyRow levs_rows[] = {
    { .name = "preset", .kind = K_PRESET, .choices = "paper|balltube_tud|floatshield" },
    NUM("duration", duration, 0.0, 1e6, F_GT_MIN),
    NUM("dt", dt, 1e-5, 1e-2, 0u),
    { .name = "seed", .kind = K_U64, .off = OFF(seed) },

    CHOICE("motor.model", "dc|pt2|lag", set_motor_model, 0u),
    NUM("motor.resistance", p.R, GT0),
    NUM("motor.inductance", p.L, GT0),
    NUM("motor.k", p.k, GT0),
    NUM("motor.inertia", p.J, GT0),
    NUM("motor.viscous_friction", p.b, GE0),
    NUM("motor.v_max", p.v_max, 0.0, 1000.0, F_GT_MIN),
    NUM("motor.i_max", p.i_max, GE0),                     /* 0 = no limit */
    NUM("motor.time_constant", p.T_m, GT0),               /* s, pt2 and lag */
    NUM("motor.damping", p.d_m, GT0),                     /* 1, pt2 */
    NUM("motor.gain", p.k_s, GT0),                        /* rad/s per V (pt2), m/s per input unit (lag) */
    NUMA("motor.u_offset", p.u_0),                        /* input unit, lag */
    CHOICE("fan.model", "paper|gap_flow|airspeed", set_fan_model, 0u),
    NUM("fan.thrust_coeff", p.C, GE0),
    NUM("fan.flow_coeff", p.k_V, GT0),                    /* m^3 per rad, gap_flow */
    NUM("fan.force_coeff", p.k_L, GT0),                   /* N s^2/m^2, gap_flow */
    NUM("fan.height_decay", p.k_h, 0.0, 1e3, 0u),         /* 1/s, airspeed */
    /* Bounds far outside any levitator: ODE's mass and inertia (2/5 m r^2) and
     * the forces m g stay normal numbers, and ODE never sees an overflow. */
    NUM("sphere.mass", p.m, 1e-9, 1e3, 0u),                /* kg */
    NUM("sphere.radius", p.radius, 1e-6, 10.0, 0u),        /* m */
    NUM("sphere.drag_coeff", p.B, GE0),
    NUM("sphere.restitution", p.restitution, 0.0, 1.0, 0u),
    NUM("sphere.friction", p.friction, GE0),
    /* 100 m: far above any levitator; above ~1000 m the sphere's fall speed
     * makes ODE's contact steps blow up */
    NUM("tube.length", p.tube_length, 0.0, 100.0, F_GT_MIN), /* m */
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
    NUMA("initial.omega_rate", init.omega_rate),           /* rad/s^2, pt2 */
    HOVER("initial.airspeed", init.airspeed, init.airspeed_hover), /* m/s, lag */

    CHOICE("input.type", "constant|steps|pulse|pulse_train|ramp|sine|csv|pid|state_feedback|plugin|external|log",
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
    { .name = "input.log", .kind = K_PATH, .off = OFF(input.log) },   /* input.type log */

    NUMA("input.kp", input.kp),
    NUMA("input.ki", input.ki),
    NUMA("input.kd", input.kd),
    NUM("input.d_filter", input.d_filter, GE0),
    /* at most 1 s: the sphere's unstable pole (about 10 1/s at hover) grows
     * e^10 per sample beyond it, no design is well conditioned, and the
     * Riccati iteration only runs out its iterations (found by the fuzzer) */
    NUM("input.sample_period", input.sample_period, 0.0, 1.0, F_GT_MIN),
    CHOICE("input.anti_windup", "clamp|back_calculation|off", set_anti_windup, F_BOOL_ALIAS),
    NUM("input.tracking_time", input.tracking_time, GT0),
    PAIRS("input.setpoints", input.setpoints, input.n_setpoints, "[t, height]", F_T_NONDECR),
    BOOL("input.setpoint_ramp", input.setpoint_ramp),
    { .name = "input.q", .kind = K_NUMLIST, .off = OFF(input.q), .off2 = OFF(input.n_q),
      .lo = 0.0, .hi = 1e12, .nmin = 4, .nmax = 5 },
    /* q <= 1e12 and r in [1e-12, 1e12]: beyond (q on omega 5.6e15, found by
     * the fuzzer) the Riccati iteration loses its precision and only runs out
     * its 200000 iterations; within, every design converges or fails fast */
    NUM("input.r", input.r, 1e-12, 1e12, 0u),
    NUM("input.observer_speed", input.observer_speed, GT0),
    { .name = "input.library", .kind = K_PATH, .off = OFF(input.library) },
    { .name = "input.params", .kind = K_PARAMS, .off = OFF(input.params) },
    { .name = "input.command", .kind = K_STRLIST, .off = OFF(input.command), .off2 = OFF(input.n_command) },
    NUM("input.timeout", input.timeout, 0.0, 1e6, F_GT_MIN),  /* s */
    INT("input.protocol", input.protocol, 1.0, 2.0, NULL),    /* external: header version */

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
    BOOL("output.extra_columns", csv_extra),

    INT("render.width", render.width, LEV_RENDER_MIN_PX, LEV_RENDER_MAX_PX, NULL),
    INT("render.height", render.height, LEV_RENDER_MIN_PX, LEV_RENDER_MAX_PX, NULL),
    NUM("render.fps", render.fps, LEV_RENDER_MIN_FPS, LEV_RENDER_MAX_FPS, 0u),
    INT("render.msaa", render.msaa, 0.0, 4.0, "0|1|2|4"),
    CHOICE("render.camera", "split|track|wide", set_camera, 0u),
    { .name = "render.measured", .kind = K_PATH, .off = OFF(render_measured) },   /* a log: the ghost */
    /* the renderer's keys (render.crf, render.chart.*): one block */
    INT("render.crf", render.crf, 0.0, 51.0, NULL),
    CHOICE("render.chart.left", "height|radial", set_chart_left, 0u),
    CHOICE("render.chart.right", "voltage|current|none", set_chart_right, 0u),
    { .name = "render.chart.left_range", .kind = K_NUMLIST, .off = OFF(render.chart.left_range),
      .off2 = OFF(render.chart.n_left_range), .lo = 0.0, .hi = 1e4, .nmin = 2, .nmax = 2 },     /* m */
    { .name = "render.chart.right_range", .kind = K_NUMLIST, .off = OFF(render.chart.right_range),
      .off2 = OFF(render.chart.n_right_range), .lo = -1e3, .hi = 1e3, .nmin = 2, .nmax = 2 },   /* V or A */
    NUM("render.chart.window", render.chart.window, 0.0, 3600.0, F_GT_MIN),                     /* s */

    /* checked by the run layer (run/run_expect.h) before anything runs */
    { .name = "expect", .kind = K_TEXTLIST, .off = OFF(expect) },
};
const size_t levs_n_rows = sizeof levs_rows / sizeof levs_rows[0];
_Static_assert(sizeof levs_rows / sizeof levs_rows[0] <= LEVS_MAX_ROWS, "LEVS_MAX_ROWS too small");


/* ---- units and defaults for `levitator keys` ------------------------------ */

/* The unit of each key's value (SI; "1" for a pure number, "-" for words,
 * flags, files and lists of strings); keys not listed here print "-".
 * Every number has a unit (tests/cli/test_keys.sh); "1" only for the truly
 * dimensionless ones: seed, motor.damping (d of the PT2 law), sphere.restitution,
 * sphere.friction (Coulomb coefficient), input.observer_speed (a multiple of
 * the closed-loop poles), render.crf (x264's quality scale). */
static const struct { const char *name, *unit; } UNITS[] = {
    {"duration", "s"}, {"dt", "s"}, {"seed", "1"},
    /* the PT2 motor: omega'' = (k_s v - omega) / T^2 - 2 d omega' / T;
     * the gap-flow fan: s = (k_V omega - A_ball vy) / A_gap, F = k_L s |s|
     * (docs/design.md, "Model") */
    {"motor.time_constant", "s"}, {"motor.damping", "1"},
    {"motor.gain", "rad/(V s) (pt2), m/s per input unit (lag)"}, {"motor.u_offset", "input unit"},
    {"fan.flow_coeff", "m^3/rad"}, {"fan.force_coeff", "N s^2/m^2"}, {"fan.height_decay", "1/s"},
    {"motor.resistance", "ohm"}, {"motor.inductance", "H"}, {"motor.k", "V s/rad"},
    {"motor.inertia", "kg m^2"}, {"motor.viscous_friction", "N m s/rad"}, {"motor.v_max", "V"},
    {"motor.i_max", "A"}, {"fan.thrust_coeff", "N s^2/rad^2"},
    {"initial.omega_rate", "rad/s^2"}, {"initial.airspeed", "m/s"},
    {"sphere.mass", "kg"}, {"sphere.radius", "m"}, {"sphere.drag_coeff", "kg/m"},
    {"sphere.restitution", "1"}, {"sphere.friction", "1"},
    {"tube.length", "m"}, {"tube.inner_radius", "m"}, {"gravity", "m/s^2"},
    {"initial.y", "m"}, {"initial.vy", "m/s"}, {"initial.x", "m"}, {"initial.z", "m"},
    {"initial.vx", "m/s"}, {"initial.vz", "m/s"}, {"initial.omega", "rad/s"}, {"initial.i_a", "A"},
    {"input.volts", "V"}, {"input.steps", "s, V"}, {"input.base", "V"}, {"input.level", "V"},
    {"input.start", "s"}, {"input.width", "s"}, {"input.train", "s, V"}, {"input.from", "V"},
    {"input.to", "V"}, {"input.duration", "s"}, {"input.offset", "V"}, {"input.amplitude", "V"},
    {"input.frequency", "Hz"}, {"input.phase", "rad"},
    {"input.kp", "V/m"}, {"input.ki", "V/(m s)"}, {"input.kd", "V s/m"}, {"input.d_filter", "s"},
    {"input.sample_period", "s"}, {"input.tracking_time", "s"}, {"input.setpoints", "s, m"},
    {"input.q", "1/state^2"}, {"input.r", "1/V^2"}, {"input.observer_speed", "1"},
    {"sensor.period", "s"}, {"sensor.noise_std", "m"}, {"sensor.quantization", "m"},
    {"sensor.delay", "s"}, {"sensor.range_min", "m"}, {"sensor.range_max", "m"},
    {"sensor.tach_noise_std", "rad/s"},
    {"disturbance.force_std", "N"}, {"disturbance.interval", "s"}, {"output.csv_period", "s"},
    {"render.width", "px"}, {"render.height", "px"}, {"render.fps", "1/s"},
    {"render.msaa", "samples"},
    {"input.timeout", "s"}, {"input.protocol", "version"}, {"render.crf", "1"}, {"render.chart.left_range", "m"},
    {"render.chart.right_range", "V or A"}, {"render.chart.window", "s"},
    {"input.params", "plugin's"}, {"expect", "-"},
};

static const char *key_unit(const char *name)
{
    for (size_t i = 0; i < sizeof UNITS / sizeof UNITS[0]; i++)
        if (!strcmp(UNITS[i].name, name))
            return UNITS[i].unit;
    return "-";
}

const char *levs_key_unit(const char *name) { return key_unit(name); }

/* The n-th '|'-separated word of list into buf. */
static const char *nth_choice(const char *list, int n, char *buf, size_t size)
{
    const char *p = list;
    for (int k = 0; k < n && p; k++) {
        p = strchr(p, '|');
        p = p ? p + 1 : NULL;
    }
    if (!p)
        return "?";
    size_t len = strcspn(p, "|");
    snprintf(buf, size, "%.*s", (int)(len < size ? len : size - 1), p);
    return buf;
}

/* The value of row r in the default model d (lev_model_default), as text. */
static const char *key_default(const KeyRow *r, const LevModel *d, char *buf, size_t size)
{
    const char *base = (const char *)d;
    switch (r->kind) {
    case K_PRESET:
        return "none";
    case K_NUM:
        if ((r->flags & F_HOVER) && *(const bool *)(base + r->off2))
            return "hover";
        snprintf(buf, size, "%g", *(const double *)(base + r->off));
        return buf;
    case K_INT:
        snprintf(buf, size, "%d", *(const int *)(base + r->off));
        return buf;
    case K_U64:
        snprintf(buf, size, "%" PRIu64, *(const uint64_t *)(base + r->off));
        return buf;
    case K_BOOL:
        return *(const bool *)(base + r->off) ? "true" : "false";
    case K_CHOICE:
        /* the stored value of each choice key (set_choice has no getter) */
        if (!strcmp(r->name, "input.type"))
            return lev_input_type_name(d->input.type);
        if (!strcmp(r->name, "input.anti_windup"))
            return nth_choice(r->choices, (int)d->input.anti_windup, buf, size);
        if (!strcmp(r->name, "input.interp"))
            return d->input.linear ? "linear" : "hold";
        if (!strcmp(r->name, "render.camera"))
            return d->render.camera;
        if (!strcmp(r->name, "render.chart.left"))
            return nth_choice(r->choices, (int)d->render.chart.left, buf, size);
        if (!strcmp(r->name, "render.chart.right"))
            return nth_choice(r->choices, (int)d->render.chart.right, buf, size);
        if (!strcmp(r->name, "motor.model"))
            return nth_choice(r->choices, (int)d->p.motor_model, buf, size);
        if (!strcmp(r->name, "fan.model"))
            return nth_choice(r->choices, (int)d->p.fan_model, buf, size);
        return "-";
    case K_PATH:
        return *(char *const *)(base + r->off) ? *(char *const *)(base + r->off) : "none";
    case K_PAIRS:
        return *(const int *)(base + r->off2) ? "(set)" : "[]";
    case K_TEXTLIST:
    case K_STRLIST:
        return "[]";
    case K_PARAMS:
        return "{}";
    case K_NUMLIST: {
        int n = *(const int *)(base + r->off2);
        const double *v = (const double *)(base + r->off);
        size_t w = (size_t)snprintf(buf, size, "[");
        for (int i = 0; i < n && w < size; i++)
            w += (size_t)snprintf(buf + w, size - w, "%s%g", i ? ", " : "", v[i]);
        if (w < size)
            snprintf(buf + w, size - w, "]");
        return buf;
    }
    }
    return "-";
}

void levs_keys_print(FILE *f)
{
    LevModel d;
    lev_model_default(&d);
    fprintf(f, "%-24s %-12s %-18s %s\n", "KEY", "UNIT", "DEFAULT", "VALUES");
    for (size_t i = 0; i < levs_n_rows; i++) {
        const KeyRow *r = &levs_rows[i];
        char what[200], cl[200];
        switch (r->kind) {
        case K_PRESET:
            snprintf(what, sizeof what, "%s (applied first)", levs_choice_list(r->choices, cl, sizeof cl));
            break;
        case K_NUM:
        case K_INT: {
            char rb[120];
            const char *range = levs_range_text(r, -INFINITY, rb, sizeof rb);  /* -inf is outside every range but ANY */
            const char *type = r->kind == K_INT ? "integer" : "number";
            if (r->kind == K_INT && r->choices)
                snprintf(what, sizeof what, "integer: %s", levs_choice_list(r->choices, cl, sizeof cl));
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
            snprintf(what, sizeof what, "%s%s", levs_choice_list(r->choices, cl, sizeof cl),
                     (r->flags & F_BOOL_ALIAS) ? " (true, false alias the first, last)" : "");
            break;
        case K_PATH:
            snprintf(what, sizeof what, "file name, relative to the scene's folder");
            break;
        case K_PAIRS:
            snprintf(what, sizeof what, "list of %s pairs", r->choices);   /* "list of [t, V] pairs" */
            break;
        case K_NUMLIST: {
            /* "two numbers [lo, hi]", "4 or 5 numbers", "2 to 6 numbers" */
            static const char *const WORDS[] = {"no", "one", "two", "three", "four", "five"};
            char count[64];
            if (r->nmin == r->nmax)
                snprintf(count, sizeof count, "%s numbers%s",
                         r->nmin >= 0 && r->nmin <= 5 ? WORDS[r->nmin] : "?",
                         r->nmin == 2 ? " [low, high]" : "");
            else
                snprintf(count, sizeof count, "%d %s %d numbers", r->nmin,
                         r->nmax == r->nmin + 1 ? "or" : "to", r->nmax);
            if (isinf(r->hi))
                snprintf(what, sizeof what, "%s, each >= %g", count, r->lo);
            else
                snprintf(what, sizeof what, "%s, each in [%g, %g]", count, r->lo, r->hi);
            break;
        }
        case K_PARAMS:
            snprintf(what, sizeof what, "mapping of names to numbers");
            break;
        case K_STRLIST:
            snprintf(what, sizeof what, "list of strings (program and arguments)");
            break;
        case K_TEXTLIST:
            snprintf(what, sizeof what, "list of strings: METRIC OP NUMBER, METRIC over [T0, T1] "
                                        "OP NUMBER, snapshot T matches FILE.png psnr >= DB");
            break;
        }
        char db[160];
        fprintf(f, "%-24s %-12s %-18s %s\n", r->name, key_unit(r->name),
                key_default(r, &d, db, sizeof db), what);
    }
    lev_model_free(&d);
}
