/* The built-in controllers at run time: create one for the scene's input.type,
 * run its law (control_pid.c: PID; control_lqr.c: LQR + observer) on the
 * sampler's clock (control_sensor.c: sensor model, setpoints, sample clock),
 * report and save its state.
 * See include/levitator/control.h for the design model and the conventions. */
#include "control/control_builtin.h"
#include "control/control_internal.h"
#include "control/control_law.h"
#include "levitator/analysis.h"

#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

double levc_command(LevcController *c, const LevModel *m, double t, const double truth[4],
                    double v_applied_prev)
{
    LevcTick k;
    if (levc_sampler_tick(c->smp, m, t, truth, v_applied_prev, &k)) {
        double u = c->sf ? levc_sf_sample(c, m, k.setpoint, k.y, k.w, k.v_avg)
                         : levc_pid_sample(c, m, k.setpoint, k.y);
        c->dyn.started = true;
        levc_sampler_hold(c->smp, u);
    }
    return levc_sampler_u(c->smp);
}

void levc_report(const LevcController *c, LevSample *out)
{
    levc_sampler_report(c->smp, out);
    if (c->sf && c->dyn.started) {
        const LevcDesign *d = &c->d;
        double w = c->dyn.xhat[0] + d->omega_hover;
        /* quasi-static current of the design model: i = (v - k w) / R */
        out->xhat[0] = (levc_sampler_u_sat(c->smp) - c->k_v * w) / c->R_ohm;
        out->xhat[1] = w;
        out->xhat[2] = c->dyn.xhat[1];
        out->xhat[3] = c->dyn.xhat[2];
    } else {
        for (int i = 0; i < 4; i++)
            out->xhat[i] = NAN;
    }
}

/* ---- saved state (lev_state_save) ------------------------------------------ */

/* The saved controller: its law's type (a blob of another law is refused),
 * its LevcDyn, the sampler's state. */
typedef struct SavedLaw {
    LevInputType type;
    LevcDyn dyn;
} SavedLaw;

size_t levc_state_size(const LevcController *c)
{
    return sizeof(SavedLaw) + levc_sampler_state_size(c->smp);
}

void levc_state_save(const LevcController *c, void *buf)
{
    SavedLaw b;
    memset(&b, 0, sizeof b);   /* padding too */
    b.type = c->type;
    memcpy(&b.dyn, &c->dyn, sizeof b.dyn);
    unsigned char *p = buf;
    memcpy(p, &b, sizeof b);
    levc_sampler_state_save(c->smp, p + sizeof b);
}

int levc_state_load(LevcController *c, const void *buf, size_t size)
{
    SavedLaw b;
    if (size < sizeof b)
        return -1;
    const unsigned char *p = buf;
    memcpy(&b, p, sizeof b);
    if (b.type != c->type || levc_sampler_state_load(c->smp, p + sizeof b, size - sizeof b) != 0)
        return -1;
    memcpy(&c->dyn, &b.dyn, sizeof c->dyn);
    return 0;
}
