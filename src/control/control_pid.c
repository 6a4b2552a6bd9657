/* The built-in PID law at run time: one sample (control.c creates the
 * controller and calls it on the sampler's clock). */
#include "control/control_builtin.h"
#include "control/control_internal.h"

double levc_pid_sample(LevcController *c, const LevModel *m, double sp, double ym)
{
    const LevInputSpec *in = &m->input;
    double T = c->T;
    double e = sp - ym;
    /* derivative on the measurement (no kick at setpoint steps), filtered by
     * 1 / (Tf s + 1), backward Euler: Tf (d_k - d_k-1)/T + d_k = -(y_k - y_k-1)/T */
    if (!c->dyn.started)
        c->dyn.y_prev = ym;
    c->dyn.dfilt = (in->d_filter * c->dyn.dfilt - (ym - c->dyn.y_prev)) / (in->d_filter + T);
    c->dyn.y_prev = ym;
    double u = c->v_hover + in->kp * e + c->dyn.integ + in->kd * c->dyn.dfilt;
    double us = levc_clamp(u, 0.0, c->v_max);
    double di = in->ki * T * e;
    switch (in->anti_windup) {
    case LEV_AW_CLAMP:   /* conditional integration: not further into saturation */
        if (!((u > c->v_max && di > 0.0) || (u < 0.0 && di < 0.0)))
            c->dyn.integ += di;
        break;
    case LEV_AW_BACK_CALC: /* I' = ki e + (u_sat - u) / Tt */
        c->dyn.integ += di + T * (us - u) / in->tracking_time;
        break;
    case LEV_AW_OFF:
        c->dyn.integ += di;
        break;
    }
    return u;
}
