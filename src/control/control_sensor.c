/* The part every sampled controller shares (built-in PID and LQR, C plugins,
 * external processes): the sensor model, the setpoint schedule, the sample
 * clock with a zero-order hold of the command between samples, and the
 * closed-loop fields of a sample.  See include/levitator/control.h,
 * LevcSampler. */
#include "control/control_internal.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

/* What a sampler changes as it runs, beside its ring buffer and generator:
 * saved and restored as it is (levc_sampler_state_save/load). */
typedef struct SamplerDyn {
    long k_ctrl, k_sens;         /* next sample indices */
    /* applied voltage summed over the current sample interval */
    double v_acc;                /* V, the sum of n_acc steps' voltages */
    double u_sat_last;           /* V, the clamped command of the last sample */
    /* held outputs */
    double u;                    /* V, command before saturation */
    double setpoint;             /* m, at the last call */
    double y_meas;               /* m, reading used at the last sample */
    int n_acc;                   /* steps summed in v_acc */
    int head, count;             /* the ring buffer: next entry, entries held */
    bool started;                /* a controller sample has been taken */
} SamplerDyn;

struct LevcSampler {
    SamplerDyn dyn;              /* calloc'd, set field by field or by memcpy from a
                                  * saved one: its padding stays zero */
    gsl_rng *rng;
    double v_max;                /* V */
    double T;                    /* s, controller period */
    double Ts;                   /* s, sensor period */
    /* sensor readings, a ring buffer of cap entries (newest at dyn.head - 1) */
    int cap;
    double *rb_t, *rb_y, *rb_w;  /* s, m, rad/s */
};

LevcSampler *levc_sampler_create(const LevModel *m, double T, double u0, char *err,
                                 size_t err_size)
{
    const LevSensorSpec *sn = &m->sensor;
    if (sn->period < 0.0 || sn->noise_std < 0.0 || sn->quantization < 0.0 || sn->delay < 0.0 ||
        sn->tach_noise_std < 0.0) {
        levc_set_err(err, err_size, "%s: sensor: period, noise_std, quantization, delay and "
                "tach_noise_std must be >= 0", m->source);
        return NULL;
    }
    if (!(sn->range_max > sn->range_min)) {
        levc_set_err(err, err_size, "%s: sensor.range_max: must be > sensor.range_min", m->source);
        return NULL;
    }
    int bad = lev_setpoint_unreachable(m);
    if (bad >= 0) {
        levc_set_err(err, err_size, "%s: input.setpoints: height %g m is outside the tube's "
                "travel [0, %g] m", m->source, m->input.setpoints[bad].value,
                lev_travel_top(&m->p));
        return NULL;
    }
    LevcSampler *s = calloc(1, sizeof *s);
    if (!s) {
        levc_set_err(err, err_size, "%s: out of memory", m->source);
        return NULL;
    }
    s->T = T;
    s->v_max = m->p.v_max;
    s->Ts = sn->period > 0.0 ? sn->period : T;
    /* readings that can be in flight during the delay, plus the one in use */
    double cap = ceil(sn->delay / s->Ts) + 3.0;
    if (cap > 1e6) {
        levc_set_err(err, err_size, "%s: sensor.delay: too long for sensor.period", m->source);
        free(s);
        return NULL;
    }
    s->cap = (int)cap;
    s->rb_t = malloc(sizeof(double) * (size_t)s->cap * 3);
    s->rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!s->rb_t || !s->rng) {
        levc_set_err(err, err_size, "%s: out of memory", m->source);
        levc_sampler_destroy(s);
        return NULL;
    }
    s->rb_y = s->rb_t + s->cap;
    s->rb_w = s->rb_y + s->cap;
    gsl_rng_set(s->rng, lev_seed32(m->seed, 1));   /* stream 1: the sensor */
    s->dyn.setpoint = levc_setpoint(m, 0.0);
    s->dyn.u = u0;
    s->dyn.u_sat_last = levc_clamp(u0, 0.0, s->v_max);
    s->dyn.y_meas = NAN;
    return s;
}

void levc_sampler_destroy(LevcSampler *s)
{
    if (!s)
        return;
    gsl_rng_free(s->rng);
    free(s->rb_t);
    free(s);
}

double levc_sampler_period(const LevcSampler *s) { return s->T; }

/* True when time t has reached sample k of period P (tolerant to the
 * rounding of t = n dt). */
static bool due(double t, long k, double P)
{
    return t + 1e-9 * P >= (double)k * P;
}

/* One sensor reading at t: noise, quantization, clipping (in that order). */
static void sensor_read(LevcSampler *s, const LevModel *m, double t, const double truth[4])
{
    const LevSensorSpec *sn = &m->sensor;
    double y = truth[2];
    if (sn->noise_std > 0.0)
        y += gsl_ran_gaussian_ziggurat(s->rng, sn->noise_std);
    if (sn->quantization > 0.0)
        y = sn->quantization * round(y / sn->quantization);
    y = levc_clamp(y, sn->range_min, sn->range_max);
    double w = truth[1];
    if (sn->tachometer && sn->tach_noise_std > 0.0)
        w += gsl_ran_gaussian_ziggurat(s->rng, sn->tach_noise_std);
    s->rb_t[s->dyn.head] = t;
    s->rb_y[s->dyn.head] = y;
    s->rb_w[s->dyn.head] = w;
    s->dyn.head = (s->dyn.head + 1) % s->cap;
    if (s->dyn.count < s->cap)
        s->dyn.count++;
}

/* The newest reading taken at or before t - delay (the oldest one held
 * before the first reading has come through the delay). */
static void sensor_latest(const LevcSampler *s, const LevModel *m, double t, double *y, double *w)
{
    double tlim = t - m->sensor.delay + 1e-9 * s->Ts;
    int best = -1;
    for (int k = 1; k <= s->dyn.count; k++) {
        int i = (s->dyn.head - k + s->cap) % s->cap;
        best = i;
        if (s->rb_t[i] <= tlim)
            break;
    }
    assert(best >= 0);
    *y = s->rb_y[best];
    *w = s->rb_w[best];
}

bool levc_sampler_tick(LevcSampler *s, const LevModel *m, double t, const double truth[4],
                       double v_applied_prev, LevcTick *out)
{
    if (s->dyn.started || s->dyn.n_acc > 0) {
        s->dyn.v_acc += v_applied_prev;
        s->dyn.n_acc++;
    }
    if (due(t, s->dyn.k_sens, s->Ts)) {
        sensor_read(s, m, t, truth);
        s->dyn.k_sens = (long)floor(t / s->Ts + 1e-9) + 1;
    }
    s->dyn.setpoint = levc_setpoint(m, t);
    if (!due(t, s->dyn.k_ctrl, s->T))
        return false;
    if (s->dyn.count == 0)            /* sensor slower than the controller: read now */
        sensor_read(s, m, t, truth);
    sensor_latest(s, m, t, &out->y, &out->w);
    s->dyn.y_meas = out->y;
    out->t = t;
    out->setpoint = s->dyn.setpoint;
    out->first = !s->dyn.started;
    /* mean voltage actually applied since the last sample (ZOH input) */
    out->v_avg = s->dyn.n_acc > 0 ? s->dyn.v_acc / s->dyn.n_acc : s->dyn.u_sat_last;
    s->dyn.v_acc = 0.0;
    s->dyn.n_acc = 0;
    s->dyn.k_ctrl = (long)floor(t / s->T + 1e-9) + 1;
    return true;
}

void levc_sampler_hold(LevcSampler *s, double u)
{
    s->dyn.u = u;
    s->dyn.u_sat_last = levc_clamp(u, 0.0, s->v_max);
    s->dyn.started = true;
}

double levc_sampler_u(const LevcSampler *s) { return s->dyn.u; }
double levc_sampler_u_sat(const LevcSampler *s) { return s->dyn.u_sat_last; }

void levc_sampler_report(const LevcSampler *s, LevSample *out)
{
    out->setpoint = s->dyn.setpoint;
    out->y_meas = s->dyn.y_meas;
    out->u = s->dyn.u;
}

/* The saved sampler: its SamplerDyn, the ring buffer, the generator (the
 * pointers and constants stay the live one's).  A blob of another ring
 * buffer (sensor.delay, sensor.period) has another size. */
size_t levc_sampler_state_size(const LevcSampler *s)
{
    return sizeof s->dyn + sizeof(double) * 3 * (size_t)s->cap + gsl_rng_size(s->rng);
}

void levc_sampler_state_save(const LevcSampler *s, void *buf)
{
    unsigned char *p = buf;
    memcpy(p, &s->dyn, sizeof s->dyn);
    p += sizeof s->dyn;
    memcpy(p, s->rb_t, sizeof(double) * 3 * (size_t)s->cap);
    p += sizeof(double) * 3 * (size_t)s->cap;
    memcpy(p, gsl_rng_state(s->rng), gsl_rng_size(s->rng));
}

int levc_sampler_state_load(LevcSampler *s, const void *buf, size_t size)
{
    if (size != levc_sampler_state_size(s))
        return -1;
    const unsigned char *p = buf;
    SamplerDyn saved;
    memcpy(&saved, p, sizeof saved);
    if (saved.head < 0 || saved.head >= s->cap || saved.count < 0 || saved.count > s->cap)
        return -1;   /* indices outside this ring buffer: not a saved sampler */
    memcpy(&s->dyn, &saved, sizeof s->dyn);
    p += sizeof saved;
    memcpy(s->rb_t, p, sizeof(double) * 3 * (size_t)s->cap);
    p += sizeof(double) * 3 * (size_t)s->cap;
    memcpy(gsl_rng_state(s->rng), p, gsl_rng_size(s->rng));
    return 0;
}

/* ---- setpoints ----------------------------------------------------------- */

double levc_setpoint(const LevModel *m, double t)
{
    const LevInputSpec *in = &m->input;
    if (in->n_setpoints <= 0)
        return m->init.y;
    const LevPair *s = in->setpoints;
    if (t < s[0].t)
        return s[0].value;
    int i = 0;
    while (i + 1 < in->n_setpoints && t >= s[i + 1].t)
        i++;
    if (!in->setpoint_ramp || i + 1 >= in->n_setpoints)
        return s[i].value;
    double f = (t - s[i].t) / (s[i + 1].t - s[i].t);
    return s[i].value + f * (s[i + 1].value - s[i].value);
}
