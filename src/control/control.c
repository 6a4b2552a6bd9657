/* The built-in laws at run time: PID, LQR + observer, on the sampler
 * (control_sensor.c: sensor model, setpoints, sample clock).
 * See include/levitator/control.h for the design model and the conventions. */
#include "control/control_internal.h"
#include "control/control_law.h"
#include "levitator/analysis.h"

#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


struct LevcController {
    LevInputType type;
    bool sf;                     /* state feedback (else PID) */
    LevcDesign d;
    LevcSampler *smp;            /* sensor, setpoints, sample clock, held command */
    double v_hover;              /* V */
    double v_max;                /* V */
    double R_ohm, k_v;           /* ohm, V s/rad: for the quasi-static current estimate */
    double T;                    /* s, controller period */
    bool started;                /* the law has run once */
    /* PID */
    double integ;                /* V, ki * integral of the error */
    double dfilt;                /* m/s, filtered -dy/dt */
    double y_prev;               /* m */
    /* state feedback */
    double xhat[LEVC_NX];        /* [omega - w_h, y, vy] */
    double chain[LEVC_MAX_DELAY];/* m, estimated heights 1 .. nd samples ago */
    double z;                    /* m s, integral of (y_meas - setpoint), shifted by the set-point weight */
    double sp_prev;              /* m, the setpoint at the last sample */
};

/* ---- the facts every controller receives (control_law.h) ------------------ */

void levc_facts(const LevModel *m, double T, LevCtrlFacts *f)
{
    const LevParams *d = lev_design_params(m);
    LevaLinear lin;
    leva_linearize(d, LEVA_CORRECT, &lin);
    memset(f, 0, sizeof *f);
    f->size = sizeof *f;
    f->dt = m->dt;
    f->sample_period = T;
    f->v_max = d->v_max;
    f->i_max = d->i_max;
    f->v_hover = lin.eq.v;
    f->omega_hover = lin.eq.omega;
    f->i_hover = lin.eq.i_a;
    f->setpoint = levc_setpoint(m, 0.0);
    memcpy(f->A, lin.A, sizeof f->A);
    memcpy(f->B, lin.B, sizeof f->B);
    memcpy(f->C, lin.C, sizeof f->C);
    memcpy(f->D, lin.D, sizeof f->D);
}

/* ---- the controller ------------------------------------------------------- */

LevcController *levc_create(const LevModel *m, char *err, size_t err_size)
{
    assert(m->input.type == LEV_INPUT_PID || m->input.type == LEV_INPUT_STATE_FEEDBACK);
    if (m->input.type == LEV_INPUT_PID && m->input.anti_windup == LEV_AW_BACK_CALC &&
        !(m->input.tracking_time > 0.0)) {
        levc_set_err(err, err_size, "%s: input.tracking_time: must be > 0 for back-calculation", m->source);
        return NULL;
    }
    if (m->input.d_filter < 0.0) {
        levc_set_err(err, err_size, "%s: input.d_filter: must be >= 0", m->source);
        return NULL;
    }
    double T;
    if (levc_sample_period(m, &T, err, err_size) != 0)
        return NULL;

    LevcController *c = calloc(1, sizeof *c);
    if (!c) {
        levc_set_err(err, err_size, "%s: out of memory", m->source);
        return NULL;
    }
    c->type = m->input.type;
    c->sf = c->type == LEV_INPUT_STATE_FEEDBACK;
    if (c->sf) {
        if (levc_design(m, &c->d, err, err_size) != 0) {
            free(c);
            return NULL;
        }
        c->T = c->d.T;
    } else {
        c->T = T;
    }
    /* the feed-forward and the law's limits come from the design model (the
     * nominal scene: model.h, lev_design_params), not from the plant a sweep
     * perturbed: a robustness sweep tests a controller that does not know
     * the true mass */
    const LevParams *dp = lev_design_params(m);
    c->v_hover = lev_equilibrium(dp).v;
    c->v_max = dp->v_max;
    c->R_ohm = dp->R;
    c->k_v = dp->k;
    c->smp = levc_sampler_create(m, c->T, c->v_hover, err, err_size);
    if (!c->smp) {
        free(c);
        return NULL;
    }
    return c;
}

void levc_destroy(LevcController *c)
{
    if (!c)
        return;
    levc_sampler_destroy(c->smp);
    free(c);
}

const LevcDesign *levc_get_design(const LevcController *c)
{
    return c->sf ? &c->d : NULL;
}

static double pid_sample(LevcController *c, const LevModel *m, double sp, double ym)
{
    const LevInputSpec *in = &m->input;
    double T = c->T;
    double e = sp - ym;
    /* derivative on the measurement (no kick at setpoint steps), filtered by
     * 1 / (Tf s + 1), backward Euler: Tf (d_k - d_k-1)/T + d_k = -(y_k - y_k-1)/T */
    if (!c->started)
        c->y_prev = ym;
    c->dfilt = (in->d_filter * c->dfilt - (ym - c->y_prev)) / (in->d_filter + T);
    c->y_prev = ym;
    double u = c->v_hover + in->kp * e + c->integ + in->kd * c->dfilt;
    double us = levc_clamp(u, 0.0, c->v_max);
    double di = in->ki * T * e;
    switch (in->anti_windup) {
    case LEV_AW_CLAMP:   /* conditional integration: not further into saturation */
        if (!((u > c->v_max && di > 0.0) || (u < 0.0 && di < 0.0)))
            c->integ += di;
        break;
    case LEV_AW_BACK_CALC: /* I' = ki e + (u_sat - u) / Tt */
        c->integ += di + T * (us - u) / in->tracking_time;
        break;
    case LEV_AW_OFF:
        c->integ += di;
        break;
    }
    return u;
}

static double sf_sample(LevcController *c, const LevModel *m, double sp, double ym, double wm,
                        double v_avg)
{
    const LevcDesign *d = &c->d;
    double meas[2] = {ym, wm - d->omega_hover};
    double *x = c->xhat, *ch = c->chain;
    const int nd = d->nd;
    if (!c->started) {
        x[0] = m->init.omega - d->omega_hover;
        x[1] = m->init.y;
        x[2] = m->init.vy;
        for (int j = 0; j < nd; j++)
            ch[j] = m->init.y;
    } else {                              /* predict over the last interval */
        double xb[LEVC_NX], du = v_avg - d->v_hover;
        for (int i = 0; i < LEVC_NX; i++) {
            xb[i] = d->Bd[i] * du;
            for (int j = 0; j < LEVC_NX; j++)
                xb[i] += d->Ad[i][j] * x[j];
        }
        for (int j = nd - 1; j >= 1; j--) /* the delay chain shifts: s_j+ = s_j-1, s_1+ = y */
            ch[j] = ch[j - 1];
        if (nd > 0)
            ch[0] = x[1];
        memcpy(x, xb, sizeof xb);
    }
    if (nd > 0) {                         /* the reading is the height nd samples ago */
        double innov = meas[0] - ch[nd - 1];
        for (int i = 0; i < LEVC_NX; i++)
            x[i] += d->La[i] * innov;
        for (int j = 0; j < nd; j++)
            ch[j] += d->La[LEVC_NX + j] * innov;
    } else {
        double innov[2];                  /* correct with this sample's readings */
        for (int o = 0; o < d->ny; o++) {
            innov[o] = meas[o];
            for (int j = 0; j < LEVC_NX; j++)
                innov[o] -= d->Cm[o][j] * x[j];
        }
        for (int i = 0; i < LEVC_NX; i++)
            for (int o = 0; o < d->ny; o++)
                x[i] += d->L[i][o] * innov[o];
    }

    /* set-point weighting: the integrator jumps with the setpoint (control.h);
     * a first setpoint away from initial.y is a step from initial.y */
    if (!c->started)
        c->sp_prev = m->init.y;
    if (d->integrator)
        c->z += d->z_jump * (sp - c->sp_prev);
    c->sp_prev = sp;
    double dev[LEVC_NA] = {x[0], x[1] - sp, x[2], c->z};
    double u = d->v_hover;
    for (int i = 0; i < d->n; i++)
        u -= d->K[i] * dev[i];
    if (d->integrator) {
        double us = levc_clamp(u, 0.0, c->v_max);
        /* the integral of the height error; with a delayed sensor, of the
         * estimate of the present height (the reading lags nd samples, which
         * would put that lag inside the integral loop: overshoot) */
        double e = (nd > 0 ? x[1] : ym) - sp, dz = d->T * e, kz = d->K[3];
        switch (m->input.anti_windup) {
        case LEV_AW_CLAMP:
            if (!((u > c->v_max && -kz * dz > 0.0) || (u < 0.0 && -kz * dz < 0.0)))
                c->z += dz;
            break;
        case LEV_AW_BACK_CALC:
            c->z += dz;
            if (kz != 0.0)
                c->z += (d->T / m->input.tracking_time) * (u - us) / kz;
            break;
        case LEV_AW_OFF:
            c->z += dz;
            break;
        }
    }
    return u;
}

double levc_command(LevcController *c, const LevModel *m, double t, const double truth[4],
                    double v_applied_prev)
{
    LevcTick k;
    if (levc_sampler_tick(c->smp, m, t, truth, v_applied_prev, &k)) {
        double u = c->sf ? sf_sample(c, m, k.setpoint, k.y, k.w, k.v_avg)
                         : pid_sample(c, m, k.setpoint, k.y);
        c->started = true;
        levc_sampler_hold(c->smp, u);
    }
    return levc_sampler_u(c->smp);
}

void levc_report(const LevcController *c, LevSample *out)
{
    levc_sampler_report(c->smp, out);
    if (c->sf && c->started) {
        const LevcDesign *d = &c->d;
        double w = c->xhat[0] + d->omega_hover;
        /* quasi-static current of the design model: i = (v - k w) / R */
        out->xhat[0] = (levc_sampler_u_sat(c->smp) - c->k_v * w) / c->R_ohm;
        out->xhat[1] = w;
        out->xhat[2] = c->xhat[1];
        out->xhat[3] = c->xhat[2];
    } else {
        for (int i = 0; i < 4; i++)
            out->xhat[i] = NAN;
    }
}

/* ---- saved state (lev_state_save) ------------------------------------------ */

size_t levc_state_size(const LevcController *c)
{
    return sizeof *c + levc_sampler_state_size(c->smp);
}

void levc_state_save(const LevcController *c, void *buf)
{
    unsigned char *p = buf;
    memcpy(p, c, sizeof *c);
    levc_sampler_state_save(c->smp, p + sizeof *c);
}

int levc_state_load(LevcController *c, const void *buf, size_t size)
{
    if (size < sizeof *c)
        return -1;
    const unsigned char *p = buf;
    LevcController saved;
    memcpy(&saved, p, sizeof saved);
    if (saved.type != c->type ||
        levc_sampler_state_load(c->smp, p + sizeof saved, size - sizeof saved) != 0)
        return -1;
    c->started = saved.started;
    c->integ = saved.integ;
    c->dfilt = saved.dfilt;
    c->y_prev = saved.y_prev;
    memcpy(c->xhat, saved.xhat, sizeof c->xhat);
    memcpy(c->chain, saved.chain, sizeof c->chain);
    c->z = saved.z;
    c->sp_prev = saved.sp_prev;
    return 0;
}
