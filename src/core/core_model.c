/* The presets (`paper`, `balltube_tud`) and the defaults of every scene key. */
#include "levitator/model.h"


#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* PyMoskito's TU Dresden ball in tube counts the fan's angle in revolutions:
 * one revolution = 2 pi rad. */
#define REV (2.0 * M_PI)
/* PyMoskito's T, d, k_s and k_V: the PT2 motor and the flow, used as the
 * defaults of the gap_flow / pt2 keys in every preset. */
#define TUD_T   0.24757155405            /* s */
#define TUD_D   0.733277219979           /* 1 */
#define TUD_KS  (10.0291812304 * REV)    /* (rev/s)/V x 2 pi rad/rev = 63.0152 (rad/s)/V */
#define TUD_KV  (6.28192637773e-05 / REV) /* m^3/rev / (2 pi rad/rev) = 9.99806e-6 m^3/rad */
#define TUD_KL  2.27269527471e-04        /* N s^2/m^2 (kg/m): F = k_L s^2, s in m/s */

double lev_area_ball(const LevParams *p) { return M_PI * p->radius * p->radius; }
double lev_area_gap(const LevParams *p)
{
    return M_PI * (p->tube_radius * p->tube_radius - p->radius * p->radius);
}

void lev_params_paper(LevParams *p)
{
    memset(p, 0, sizeof *p);
    /* Paper eq. 25:
     *   di/dt = 1000 v - 5800 i - 3.8 w      -> 1/L = 1000, R/L = 5800, k/L = 3.8
     *   dw/dt = 4810.12 i - 2.3 w            -> k/J = 4810.12, b/J = 2.3
     *   dv/dt = 4.12e-5 w^2 - 11.2295 |v| v - 9.81  -> C/m, B/m
     * The coefficients are reproduced exactly when the step divides by the
     * same numbers back (tests check this to double precision). */
    p->L = 1e-3;
    p->R = 5800.0 * p->L;          /* 5.8 ohm */
    p->k = 3.8 * p->L;             /* 0.0038 V s/rad */
    p->J = p->k / 4810.12;         /* about 7.9e-7 kg m^2 */
    p->b = 2.3 * p->J;             /* N m s */
    p->v_max = 9.0;
    p->i_max = 0.0;
    p->m = 0.002;
    p->C = 4.12e-5 * p->m;         /* 8.24e-8 N s^2 */
    p->B = 11.2295 * p->m;         /* 0.022459 kg/m */
    p->radius = 0.025;
    p->restitution = 0.3;
    p->friction = 0.2;
    p->tube_length = 1.0;
    p->tube_radius = 0.0285;
    p->g = 9.81;
    /* The other laws' keys, unused until fan.model / motor.model choose them:
     * PyMoskito's motor and flow coefficient, and the force coefficient that
     * gives the paper's thrust for a ball at rest, C w^2 = k_L (k_V w / A_gap)^2
     * for every w: k_L = C A_gap^2 / k_V^2 (about 2.85e-4 N s^2/m^2), so
     * `fan.model: gap_flow` alone keeps the paper's hover point. */
    p->T_m = TUD_T;
    p->d_m = TUD_D;
    p->k_s = TUD_KS;
    p->k_V = TUD_KV;
    double ag = lev_area_gap(p);
    p->k_L = p->C * ag * ag / (p->k_V * p->k_V);
}

void lev_params_balltube_tud(LevParams *p)
{
    lev_params_paper(p);
    p->fan_model = LEV_FAN_GAP_FLOW;
    p->motor_model = LEV_MOTOR_PT2;
    p->T_m = TUD_T;
    p->d_m = TUD_D;
    p->k_s = TUD_KS;
    p->k_V = TUD_KV;
    p->k_L = TUD_KL;
    p->v_max = 12.0;               /* V, the rig's supply */
    p->m = 0.0028;                 /* kg, 2.8 g */
    p->radius = 0.5 * 0.060;       /* m, ball diameter 60 mm */
    p->tube_radius = 0.5 * 0.0644; /* m, tube inner diameter 64.4 mm */
    p->tube_length = 1.5;          /* m */
    p->g = 9.81;
    p->B = 0.0;                    /* no drag term under gap_flow */
    /* the paper fan's coefficient with the same hover (for fan.model: paper) */
    double ag = lev_area_gap(p);
    p->C = p->k_L * p->k_V * p->k_V / (ag * ag);
}

/* FloatShield (AutomationShield's Arduino air levitation shield; its model
 * after Chaos et al. 2019, ISA Transactions): the a-priori values of the
 * AutomationShield sources (docs/design.md, "The model", cites the files).
 * The ball's law m y'' = 1/2 c_d rho A (a - y') |a - y'| - m g is fan.model
 * airspeed with B = c_d rho A / 2 and k_h = 0; the fan is the lag actuator
 * a' = (k u - a) / tau, u in percent. */
#define FS_MASS    0.00384      /* kg, "Weight of the ball" */
#define FS_RADIUS  0.015        /* m, "Radius of the ball" */
#define FS_CD      0.47         /* 1, drag coefficient of a sphere */
#define FS_RHO     1.23         /* kg/m^3, air */
#define FS_TRAVEL  (0.271 - 0.017) /* m, the sensor's uncalibrated bottom and top distances */
#define FS_HOVER_U 45.0         /* %, hover input (measured on rigs: 38.5 .. 52 %) */

void lev_params_floatshield(LevParams *p)
{
    lev_params_paper(p);
    p->fan_model = LEV_FAN_AIRSPEED;
    p->motor_model = LEV_MOTOR_LAG;
    p->m = FS_MASS;
    p->radius = FS_RADIUS;
    /* the sources' exposed area: half the sphere's surface, A = 2 pi r^2 */
    p->B = 0.5 * FS_CD * FS_RHO * 2.0 * M_PI * FS_RADIUS * FS_RADIUS;   /* 4.086e-4 kg/m */
    p->k_h = 0.0;                  /* the published law */
    p->g = 9.81;
    const double a_eq = sqrt(p->m * p->g / p->B);   /* m/s, the hover air speed, 9.60 */
    p->T_m = a_eq / (2.0 * p->g);  /* s, the sources' a-priori fan time constant, 0.489 */
    p->u_0 = 0.0;                  /* %, no dead zone a priori */
    p->k_s = a_eq / FS_HOVER_U;    /* m/s per %, hover at FS_HOVER_U */
    p->v_max = 100.0;              /* %, the input's range */
    p->tube_length = FS_TRAVEL + 2.0 * FS_RADIUS;   /* m, 0.284 */
    p->tube_radius = 0.016;        /* m, not in the sources: 1 mm of play round the ball */
    p->restitution = 0.3;
    p->friction = 0.2;
}

void lev_sensor_preset(const char *name, LevSensorSpec *s)
{
    if (strcmp(name, "floatshield") != 0)
        return;
    /* VL53L0X time of flight in continuous mode, 20 ms timing budget, read
     * every 25 ms sample: whole millimetres, within the travel */
    s->period = 0.025;
    s->quantization = 0.001;
    s->noise_std = 0.0015;   /* m, assumed (not in the sources) */
    s->range_min = 0.0;
    s->range_max = FS_TRAVEL;
    s->active = true;
}

int lev_params_preset(const char *name, LevParams *p)
{
    if (!strcmp(name, "paper"))
        lev_params_paper(p);
    else if (!strcmp(name, "balltube_tud"))
        lev_params_balltube_tud(p);
    else if (!strcmp(name, "floatshield"))
        lev_params_floatshield(p);
    else
        return -1;
    return 0;
}

const char *lev_fan_model_name(LevFanModel f)
{
    return f == LEV_FAN_GAP_FLOW ? "gap_flow" : f == LEV_FAN_AIRSPEED ? "airspeed" : "paper";
}
const char *lev_motor_model_name(LevMotorModel mm)
{
    return mm == LEV_MOTOR_PT2 ? "pt2" : mm == LEV_MOTOR_LAG ? "lag" : "dc";
}

const char *lev_model_label(const LevParams *p)
{
    static const char *const labels[3][3] = {
        {"", "fan paper, motor pt2", "fan paper, motor lag"},
        {"fan gap_flow, motor dc", "fan gap_flow, motor pt2", "fan gap_flow, motor lag"},
        {"fan airspeed, motor dc", "fan airspeed, motor pt2", "fan airspeed, motor lag"}};
    unsigned f = (unsigned)p->fan_model, mm = (unsigned)p->motor_model;
    return labels[f < 3 ? f : 0][mm < 3 ? mm : 0];
}

const LevParams *lev_design_params(const LevModel *m)
{
    return m->has_design ? &m->design : &m->p;
}

void lev_model_default(LevModel *m)
{
    memset(m, 0, sizeof *m);
    snprintf(m->source, sizeof m->source, "<default>");
    snprintf(m->preset, sizeof m->preset, "paper");
    lev_params_paper(&m->p);
    m->duration = 10.0;
    m->dt = 1e-3;
    m->seed = 1;
    m->input.type = LEV_INPUT_CONSTANT;
    m->input.sample_period = 0.01;
    m->input.anti_windup = LEV_AW_CLAMP;
    m->input.tracking_time = 0.1;
    m->input.d_filter = 0.02;
    m->input.r = 1.0;
    m->input.observer_speed = 3.0;
    m->input.timeout = 1.0;
    m->input.protocol = 1;
    m->sensor.range_min = 0.0;
    m->sensor.range_max = 2.0;
    m->dist_interval = 0.05;
    m->render.width = 640;
    m->render.height = 480;
    m->render.fps = 30.0;
    m->render.msaa = 4;
    snprintf(m->render.camera, sizeof m->render.camera, "split");
    m->render.crf = LEV_RENDER_CRF_DEFAULT;
    m->render.chart.window = 5.0;
}

void lev_model_free(LevModel *m)
{
    free(m->input.steps);
    free(m->input.train);
    free(m->input.file);
    free(m->input.samples);
    free(m->input.log);
    free(m->render_measured);
    free(m->measured_render);
    m->render_measured = NULL;
    m->measured_render = NULL;
    m->n_measured_render = 0;
    free(m->input.measured);
    m->input.log = NULL;
    m->input.measured = NULL;
    m->input.n_measured = 0;
    free(m->input.setpoints);
    free(m->input.library);
    free(m->input.params);
    for (int k = 0; k < m->input.n_command; k++)
        free(m->input.command[k]);
    free(m->input.command);
    m->input.library = m->input.params = NULL;
    m->input.command = NULL;
    m->input.n_command = 0;
    m->input.steps = m->input.train = m->input.samples = m->input.setpoints = NULL;
    m->input.file = NULL;
    m->input.n_steps = m->input.n_train = m->input.n_samples = m->input.n_setpoints = 0;
    lev_textlist_free(&m->expect);
}

void lev_textlist_free(LevTextList *l)
{
    for (int k = 0; k < l->n; k++)
        free(l->text[k]);
    free(l->text);
    free(l->line);
    l->text = NULL;
    l->line = NULL;
    l->n = 0;
}

LevEquilibrium lev_equilibrium(const LevParams *p) { return lev_equilibrium_at(p, 0.0); }

LevEquilibrium lev_equilibrium_at(const LevParams *p, double y)
{
    LevEquilibrium e;
    if (p->fan_model == LEV_FAN_GAP_FLOW)  /* k_L (k_V w / A_gap)^2 = m g */
        e.omega = lev_area_gap(p) * sqrt(p->m * p->g / p->k_L) / p->k_V;
    else if (p->fan_model == LEV_FAN_AIRSPEED)   /* B (a - k_h y)^2 = m g */
        e.omega = sqrt(p->m * p->g / p->B) + p->k_h * y;
    else
        e.omega = sqrt(p->g * p->m / p->C);   /* C w^2 = m g */
    if (p->motor_model == LEV_MOTOR_LAG) {
        e.i_a = 0.0;                      /* no current */
        e.v = p->u_0 + e.omega / p->k_s;  /* a = k_s (u - u_0) at rest */
    } else if (p->motor_model == LEV_MOTOR_PT2) {
        e.i_a = 0.0;                      /* w' = 0 */
        e.v = e.omega / p->k_s;           /* w = k_s v at rest */
    } else {
        e.i_a = p->b * e.omega / p->k;        /* k i = b w */
        e.v = p->R * e.i_a + p->k * e.omega;  /* v = R i + k w */
    }
    return e;
}

void lev_initial_motor(const LevModel *m, double x[2])
{
    switch (m->p.motor_model) {
    case LEV_MOTOR_PT2:
        x[0] = m->init.omega_rate;
        x[1] = m->init.omega;
        break;
    case LEV_MOTOR_LAG:
        x[0] = 0.0;
        x[1] = m->init.airspeed;
        break;
    default:
        x[0] = m->init.i_a;
        x[1] = m->init.omega;
        break;
    }
}

long lev_run_steps(const LevModel *m)
{
    /* the last sample is at the largest n dt <= duration (1e-9 relative slack
     * for rounding: 10 s at 1 ms is 10000 steps, 0.5 s at 3 ms is 166) */
    return (long)floor(m->duration / m->dt * (1.0 + 1e-9));
}

int lev_render_spec_check(const LevRenderSpec *rs, bool moving, bool video, char *err,
                          size_t err_size)
{
    if (rs->width < LEV_RENDER_MIN_PX || rs->height < LEV_RENDER_MIN_PX ||
        rs->width > LEV_RENDER_MAX_PX || rs->height > LEV_RENDER_MAX_PX) {
        snprintf(err, err_size, "render.width/height: %dx%d is outside %d..%d px", rs->width,
                 rs->height, LEV_RENDER_MIN_PX, LEV_RENDER_MAX_PX);
        return -1;
    }
    if (rs->msaa != 0 && rs->msaa != 1 && rs->msaa != 2 && rs->msaa != 4) {
        snprintf(err, err_size, "render.msaa: %d is not 0, 1, 2 or 4", rs->msaa);
        return -1;
    }
    const char *c = rs->camera;
    if (c[0] && strcmp(c, "split") && strcmp(c, "track") && strcmp(c, "wide")) {
        snprintf(err, err_size, "render.camera: '%s' is not split, track or wide", c);
        return -1;
    }
    long samples = (long)rs->width * rs->height * (rs->msaa > 1 ? rs->msaa : 1);
    if (samples > LEV_RENDER_MAX_SAMPLES) {
        snprintf(err, err_size, "render.width/height: %dx%d with render.msaa %d is %ld samples, "
                 "more than %ld (width x height x msaa; about 20 bytes each)", rs->width,
                 rs->height, rs->msaa, samples, LEV_RENDER_MAX_SAMPLES);
        return -1;
    }
    if (moving && !(rs->fps >= LEV_RENDER_MIN_FPS && rs->fps <= LEV_RENDER_MAX_FPS)) {
        snprintf(err, err_size, "render.fps: %g must be in [%g, %g]", rs->fps, LEV_RENDER_MIN_FPS,
                 LEV_RENDER_MAX_FPS);
        return -1;
    }
    const LevChartSpec *ch = &rs->chart;
    if (ch->n_left_range == 2 && !(ch->left_range[0] < ch->left_range[1])) {
        snprintf(err, err_size, "render.chart.left_range: [%g, %g] needs min < max",
                 ch->left_range[0], ch->left_range[1]);
        return -1;
    }
    if (ch->n_right_range == 2 && !(ch->right_range[0] < ch->right_range[1])) {
        snprintf(err, err_size, "render.chart.right_range: [%g, %g] needs min < max",
                 ch->right_range[0], ch->right_range[1]);
        return -1;
    }
    if (ch->window < 0 || ch->window > 3600 || rs->crf < 0 || rs->crf > 51) {
        snprintf(err, err_size, "render.chart.window/render.crf: %g s, %d outside 0..3600 s, 0..51",
                 ch->window, rs->crf);
        return -1;
    }
    if (video && (rs->width % 2 || rs->height % 2)) {
        snprintf(err, err_size,
                 "render.width/height: H.264 video needs an even render.width and "
                 "render.height, not %dx%d", rs->width, rs->height);
        return -1;
    }
    return 0;
}

bool lev_gl_backend_valid(const char *name)
{
    return name && (!strcmp(name, "osmesa") || !strcmp(name, "egl") || !strcmp(name, "auto"));
}

double lev_travel_top(const LevParams *p) { return p->tube_length - 2.0 * p->radius; }

int lev_setpoint_unreachable(const LevModel *m)
{
    const double top = lev_travel_top(&m->p);
    for (int k = 0; k < m->input.n_setpoints; k++) {
        double h = m->input.setpoints[k].value;
        if (!(h >= 0.0 && h <= top + 1e-12))   /* (NaN fails too) */
            return k;
    }
    return -1;
}
