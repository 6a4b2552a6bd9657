/* The 1-D nonlinear plant (`--plant 1d` of `levitator fit`; docs/design.md,
 * "Fitting a scene to a measured log"): the ball on the tube's axis, with
 * the 3-D world's laws and none of its ODE machinery:
 *   - the motor advanced exactly with the voltage held (lev_motor_zoh, the
 *     same discretisation as the simulator), saturation to [0, v_max] and the
 *     driver's current limit;
 *   - the air law of fan.model through lev_air_step (src/core/core_air.c, the
 *     one implementation the simulator also calls), implicit midpoint in vy;
 *     the height by the trapezoidal rule y' = y + h u (the 3-D model's
 *     reported position X - h/2 V obeys the same);
 *   - contacts at the grille (y = 0) and the cap (y = tube.length - 2 r): an
 *     arrival rebounds with restitution e times its speed, an arrival slower
 *     than bounce_min = max(0.02 m/s, 2 h |a_in|) stays (the 3-D world's
 *     "slow bounces are inelastic"), a ball pressed against a wall rests.
 * No lateral motion: the disturbance is ignored (a fit has none). */
#include "run/run.h"
#include "core/core_air.h"
#include "core/core_input.h"
#include "core/core_motor.h"
#include "run/run_plant_state.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BOUNCE_MIN_SPEED 0.02   /* m/s, as the 3-D world (src/sim/sim.c) */

typedef struct Plant1d {
    LevPlantDrive d;
    double x[2];            /* motor state: [i_a, w] (dc), [w', w] (pt2), [0, a] (lag) */
    double y, vy;           /* m, m/s */
} Plant1d;

static void choose_voltage(const LevModel *m, Plant1d *r)
{
    lev_plant_drive_choose(m, &r->d, r->x);
}

/* The wall at height `wall` reached within this step (dir -1 the grille, +1
 * the cap): the arrival speed of free flight over the gap, w^2 = v0^2 + 2 a d,
 * rebounds with restitution or stops when slower than bounce_min. */
static void hit(const LevModel *m, Plant1d *r, double wall, int dir, double vy0, double y0, double a)
{
    double gap = fabs(wall - y0);                         /* m */
    double v_in = dir * vy0, a_in = dir * a;              /* toward the wall */
    double w2 = v_in * v_in + 2.0 * a_in * gap;
    double w = w2 > 0.0 ? sqrt(w2) : 0.0;
    double bounce_min = fmax(BOUNCE_MIN_SPEED, 2.0 * m->dt * fabs(a_in));
    double back = m->p.restitution * w;
    r->y = wall;
    r->vy = back > bounce_min ? -dir * back : 0.0;
}

static int step1d(const LevModel *m, void *ctx, char *err, size_t err_size)
{
    Plant1d *r = ctx;
    const LevParams *p = &m->p;
    const double h = m->dt;
    double xm[2], x1[2];
    lev_motor_advance(&r->d.zoh, true, r->x, r->d.v, xm);
    lev_motor_advance(&r->d.zoh, false, r->x, r->d.v, x1);
    LevAirStep in = {.act = {r->x[1], xm[1], x1[1]}, .y = r->y, .v = {0.0, r->vy, 0.0}};
    LevAirForce f;
    lev_air_step(p, h, &in, &f);
    const double y0 = r->y, vy0 = r->vy;
    const double a = f.F[1] / p->m - p->g;                /* m/s^2, free vertical acceleration */
    double y1 = y0 + h * f.u[1];
    double vy1 = 2.0 * f.u[1] - vy0;
    const double top = lev_travel_top(p);
    r->d.contacts = 0;
    r->y = y1;
    r->vy = vy1;
    if (y1 <= 0.0 && (vy1 < 0.0 || y1 < 0.0)) {
        hit(m, r, 0.0, -1, vy0, y0, a);
        r->d.contacts = LEV_CONTACT_GRILLE;
    } else if (y1 >= top && (vy1 > 0.0 || y1 > top)) {
        hit(m, r, top, +1, vy0, y0, a);
        r->d.contacts = LEV_CONTACT_CAP;
    }
    r->x[0] = x1[0];
    r->x[1] = x1[1];
    r->d.fan_angle = fmod(r->d.fan_angle + h * (in.act[0] + 4.0 * in.act[1] + in.act[2]) / 6.0,
                        2.0 * M_PI);
    if (r->d.fan_angle < 0.0)
        r->d.fan_angle += 2.0 * M_PI;
    r->d.n++;
    if (!isfinite(r->y) || !isfinite(r->vy) || !isfinite(r->x[0]) || !isfinite(r->x[1]) ||
        fabs(r->vy) > 1e6 || fabs(r->x[1]) > 1e9) {
        snprintf(err, err_size,
                 "sim: 1-D model blew up at t = %.6f s: motor [%g, %g], y = %g m, vy = %g m/s",
                 (double)r->d.n * h, r->x[0], r->x[1], r->y, r->vy);
        return -1;
    }
    choose_voltage(m, r);
    return 0;
}

static void sample1d(const LevModel *m, const void *ctx, LevSample *out)
{
    const Plant1d *r = ctx;
    memset(out, 0, sizeof *out);
    out->t = (double)r->d.n * m->dt;
    out->v = r->d.v;
    out->v_cmd = r->d.v_cmd;
    out->i_a = m->p.motor_model == LEV_MOTOR_DC ? r->x[0] : 0.0;
    out->omega = r->x[1];
    out->y = r->y;
    out->vy = r->vy;
    out->pos[1] = r->y + m->p.radius;
    out->vel[1] = r->vy;
    out->quat[0] = 1.0;
    out->fan_angle = r->d.fan_angle;
    out->contacts = r->d.contacts;
    out->sat_voltage = r->d.sat_voltage;
    out->sat_current = r->d.sat_current;
    out->setpoint = out->y_meas = out->u = NAN;
    for (int k = 0; k < 4; k++)
        out->xhat[k] = NAN;
}

static long steps1d(const void *ctx) { return ((const Plant1d *)ctx)->d.n; }

int lev_plant_1d(const LevModel *m, LevPlant *out, char *err, size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (lev_input_is_closed_loop(&m->input)) {
        snprintf(err, err_size, "%s: input.type: the 1-D model runs open-loop inputs only",
                 m->source);
        return -1;
    }
    Plant1d *r = lev_plant_state_new(m, sizeof *r, offsetof(Plant1d, d.zoh), err, err_size);
    if (!r)
        return -1;
    lev_initial_motor(m, r->x);   /* dc [i_a, w], pt2 [w', w], lag [0, a], as the simulator */
    r->y = m->init.y;
    r->vy = m->init.vy;
    const double top = lev_travel_top(&m->p);
    r->d.contacts = (r->y <= 1e-9 ? LEV_CONTACT_GRILLE : 0u) | (r->y >= top - 1e-9 ? LEV_CONTACT_CAP : 0u);
    choose_voltage(m, r);
    *out = (LevPlant){r, step1d, sample1d, steps1d, free};
    return 0;
}
