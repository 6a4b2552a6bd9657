/* The controllers a run can be driven by, behind the simulator's one
 * interface (LevSimController, levitator/sim.h): the model's input type picks
 * the implementation.  The built-in PID and LQR (src/control/control.c) are
 * adapted here, and so are the laws a user brings (a C plugin, an external
 * process: src/control/control_law.h) on the shared sampler (sensor model,
 * setpoints, sample clock and hold: LevcSampler).  The simulator itself
 * never sees them. */
#include "run/run.h"

#include "control/control_law.h"
#include "core/core_input.h"
#include "levitator/control.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int builtin_command(void *ctx, const LevModel *m, double t, const double truth[4],
                           double v_prev, double *v_cmd, char *err, size_t err_size)
{
    (void)err;
    (void)err_size;
    *v_cmd = levc_command(ctx, m, t, truth, v_prev);
    return 0;
}

static void builtin_report(const void *ctx, LevSample *out) { levc_report(ctx, out); }

static void builtin_destroy(void *ctx) { levc_destroy(ctx); }

static size_t builtin_state_size(const void *ctx) { return levc_state_size(ctx); }
static void builtin_state_save(const void *ctx, void *buf) { levc_state_save(ctx, buf); }
static int builtin_state_load(void *ctx, const void *buf, size_t size)
{
    return levc_state_load(ctx, buf, size);
}

/* ---- a user's law on the sampler -------------------------------------------- */

typedef struct Sampled {
    LevcSampler *smp;
    LevcLaw law;
} Sampled;

static int sampled_command(void *ctx, const LevModel *m, double t, const double truth[4],
                           double v_prev, double *v_cmd, char *err, size_t err_size)
{
    Sampled *c = ctx;
    LevcTick k;
    if (levc_sampler_tick(c->smp, m, t, truth, v_prev, &k)) {
        const LevCtrlSample s = {k.t, k.y, k.setpoint, k.v_avg};
        double u;
        if (c->law.step(c->law.ctx, &s, &u, err, err_size) != 0)
            return -1;
        levc_sampler_hold(c->smp, u);
    }
    *v_cmd = levc_sampler_u(c->smp);
    return 0;
}

static void sampled_report(const void *ctx, LevSample *out)
{
    const Sampled *c = ctx;
    levc_sampler_report(c->smp, out);
    for (int i = 0; i < 4; i++)
        out->xhat[i] = NAN;   /* no estimate that we know of */
}

static void sampled_destroy(void *ctx)
{
    Sampled *c = ctx;
    if (!c)
        return;
    if (c->law.destroy)
        c->law.destroy(c->law.ctx);
    levc_sampler_destroy(c->smp);
    free(c);
}

static int sampled_create(const LevModel *m, LevSimController *out, char *err, size_t err_size)
{
    double T;
    if (levc_sample_period(m, &T, err, err_size) != 0)
        return -1;
    Sampled *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, err_size, "%s: out of memory", m->source);
        return -1;
    }
    /* held 0 V until the first sample at t = 0: v_prev = 0 there */
    c->smp = levc_sampler_create(m, T, 0.0, err, err_size);
    if (!c->smp) {
        free(c);
        return -1;
    }
    int rc = m->input.type == LEV_INPUT_PLUGIN ? levc_plugin_open(m, T, &c->law, err, err_size)
                                               : levc_external_open(m, T, &c->law, err, err_size);
    if (rc != 0) {
        c->law = (LevcLaw){0};
        sampled_destroy(c);
        return -1;
    }
    *out = (LevSimController){c, sampled_command, sampled_report, sampled_destroy};
    return 0;
}

int lev_controller_for(const LevModel *m, LevSimController *out, char *err, size_t err_size)
{
    *out = (LevSimController){0};
    if (!lev_input_is_closed_loop(&m->input))
        return 0;
    if (m->input.type == LEV_INPUT_PLUGIN || m->input.type == LEV_INPUT_EXTERNAL)
        return sampled_create(m, out, err, err_size);
    LevcController *c = levc_create(m, err, err_size);
    if (!c)
        return -1;
    *out = (LevSimController){c, builtin_command, builtin_report, builtin_destroy};
    return 0;
}

LevState *lev_state_create(const LevModel *m, char *err, size_t err_size)
{
    LevSimController c;
    if (lev_controller_for(m, &c, err, err_size) != 0)
        return NULL;
    bool builtin = c.command == builtin_command;
    LevState *s = lev_sim_create(m, c.command ? &c : NULL, err, err_size);
    if (s && builtin) {   /* its state can be saved (lev_state_save); a user's law's cannot */
        const LevSimControllerState ops = {builtin_state_size, builtin_state_save,
                                           builtin_state_load};
        lev_sim_set_controller_state(s, &ops);
    }
    return s;
}
