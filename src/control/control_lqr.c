/* The built-in state-feedback law at run time: LQR + observer, one sample
 * (the design, K and L, is control_design.c's levc_design; control.c creates
 * the controller and calls it on the sampler's clock). */
#include "control/control_builtin.h"
#include "control/control_internal.h"

#include <string.h>

double levc_sf_sample(LevcController *c, const LevModel *m, double sp, double ym, double wm,
                      double v_avg)
{
    const LevcDesign *d = &c->d;
    double meas[2] = {ym, wm - d->omega_hover};
    double *x = c->dyn.xhat, *ch = c->dyn.chain;
    const int nd = d->nd;
    if (!c->dyn.started) {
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
    if (!c->dyn.started)
        c->dyn.sp_prev = m->init.y;
    if (d->integrator)
        c->dyn.z += d->z_jump * (sp - c->dyn.sp_prev);
    c->dyn.sp_prev = sp;
    double dev[LEVC_NA] = {x[0], x[1] - sp, x[2], c->dyn.z};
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
                c->dyn.z += dz;
            break;
        case LEV_AW_BACK_CALC:
            c->dyn.z += dz;
            if (kz != 0.0)
                c->dyn.z += (d->T / m->input.tracking_time) * (u - us) / kz;
            break;
        case LEV_AW_OFF:
            c->dyn.z += dz;
            break;
        }
    }
    return u;
}
