/* The linear plants (`levitator run --model linear|paper-linear|paper-deviation`): the same
 * input, saturation and sample as the 3-D plant, with the state advanced
 * exactly by the zero-order-hold discretisation (leva_linsim_*), run by the
 * one loop of run.c. */
#include "run/run.h"
#include "core/core_input.h"
#include "core/core_motor.h"
#include "levitator/analysis.h"
#include "run/run_plant_state.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct LinRun {
    LevaLinSim ls;
    LevPlantDrive d;        /* its hold only for the driver's current limit, as in the simulator */
} LinRun;

static void choose_voltage(const LevModel *m, LinRun *r)
{
    double x[4];
    leva_linsim_state(&r->ls, x);
    lev_plant_drive_choose(m, &r->d, x);
}

static void sample(const LevModel *m, const LinRun *r, LevSample *out)
{
    double x[4];
    leva_linsim_state(&r->ls, x);
    memset(out, 0, sizeof *out);
    out->t = (double)r->d.n * m->dt;
    out->v = r->d.v;
    out->v_cmd = r->d.v_cmd;
    out->i_a = m->p.motor_model == LEV_MOTOR_DC ? x[0] : 0.0;   /* pt2: x[0] is omega', lag: unused */
    out->omega = x[1];
    out->y = x[2];
    out->vy = x[3];
    out->pos[0] = m->init.x;
    out->pos[1] = x[2] + m->p.radius;
    out->pos[2] = m->init.z;
    out->vel[1] = x[3];
    out->quat[0] = 1.0;
    out->fan_angle = r->d.fan_angle;
    out->radial = hypot(m->init.x, m->init.z);
    out->contacts = r->d.contacts;
    out->sat_voltage = r->d.sat_voltage;
    out->sat_current = r->d.sat_current;
    out->setpoint = out->y_meas = out->u = NAN;
    for (int k = 0; k < 4; k++)
        out->xhat[k] = NAN;
}

static int linear_step(const LevModel *m, void *ctx, char *err, size_t err_size)
{
    LinRun *r = ctx;
    double w0 = r->ls.x_op[1] + r->ls.x[1];
    leva_linsim_step(&r->ls, r->d.v, m->p.g);
    r->d.n++;
    double x[4];
    leva_linsim_state(&r->ls, x);
    for (int i = 0; i < 4; i++)
        if (!isfinite(x[i]) || fabs(x[i]) > 1e9) {
            snprintf(err, err_size,
                     "sim: linear model blew up at t = %.6f s: i_a = %g A, omega = %g rad/s, "
                     "y = %g m, vy = %g m/s", (double)r->d.n * m->dt, x[0], x[1], x[2], x[3]);
            return -1;
        }
    r->d.contacts = (x[2] <= r->ls.y_min ? LEV_CONTACT_GRILLE : 0u) |
                  (x[2] >= r->ls.y_max ? LEV_CONTACT_CAP : 0u);
    r->d.fan_angle = fmod(r->d.fan_angle + 0.5 * (w0 + x[1]) * m->dt, 2.0 * M_PI);
    if (r->d.fan_angle < 0.0)
        r->d.fan_angle += 2.0 * M_PI;
    choose_voltage(m, r);
    return 0;
}

static void linear_sample(const LevModel *m, const void *ctx, LevSample *out)
{
    sample(m, ctx, out);
}

static long linear_steps(const void *ctx) { return ((const LinRun *)ctx)->d.n; }

int lev_plant_linear(const LevModel *m, int paper, LevPlant *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (lev_input_is_closed_loop(&m->input)) {
        snprintf(err, err_size, "%s: input.type: the linear models run open-loop inputs only",
                 m->source);
        return -1;
    }
    if (paper && !leva_paper_applies(&m->p)) {
        snprintf(err, err_size, "%s: --model %s: the paper's eq. 28 describes fan.model "
                 "paper with motor.model dc only (this scene: %s, %s); use --model linear",
                 m->source, paper == 2 ? "paper-deviation" : "paper-linear",
                 lev_fan_model_name(m->p.fan_model),
                 lev_motor_model_name(m->p.motor_model));
        return -1;
    }
    LinRun *r = lev_plant_state_new(m, sizeof *r, offsetof(LinRun, d.zoh), err, err_size);
    if (!r)
        return -1;
    /* the motor: [i_a, w] (dc), [w', w] (pt2), [0, a] (lag) */
    double xm[2];
    lev_initial_motor(m, xm);
    const double x0[4] = {xm[0], xm[1], m->init.y, m->init.vy};
    if (leva_linsim_init(&r->ls, &m->p, paper ? LEVA_PAPER : LEVA_CORRECT, m->dt, x0, true) != 0) {
        snprintf(err, err_size, "%s: cannot discretize the %s linear model at dt = %g s",
                 m->source, paper ? "paper's" : "correct", m->dt);
        free(r);
        return -1;
    }
    if (paper == 2) {
        /* The paper's A and B in deviations from the correct hover point: x_abs =
         * x_op + x, v = v* + u, and the g input at its operating value, so the
         * constant -24.34 m/s^2 drops out (it stands for gravity at hover). y
         * and vy stay absolute as in the correct model. */
        LevaLinear c;
        leva_linearize(&m->p, LEVA_CORRECT, &c);
        leva_operating_point(&c, r->ls.x_op, r->ls.u_op);
        for (int i = 0; i < 4; i++)
            r->ls.x[i] = x0[i] - r->ls.x_op[i];
    }
    /* the flags describe the state from t = 0 on, as the 3-D model's do */
    r->d.contacts = (x0[2] <= r->ls.y_min ? LEV_CONTACT_GRILLE : 0u) |
                  (x0[2] >= r->ls.y_max ? LEV_CONTACT_CAP : 0u);
    choose_voltage(m, r);
    *out = (LevPlant){r, linear_step, linear_sample, linear_steps, free};
    return 0;
}
