/* The vertical air laws over one step (see core_air.h for the equations). */
#include "core/core_air.h"

#include <math.h>

/* u = W + (h / 2m) F over all three axes (the result's mid-step velocity). */
static void mid_velocity(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out)
{
    const double gv[3] = {0.0, -p->g, 0.0};
    for (int k = 0; k < 3; k++)
        out->u[k] = in->v[k] + 0.5 * h * (out->F[k] / p->m + gv[k]);
}

/* |z| of z + alpha z |z| = r (alpha >= 0), with the sign of r. */
static double signed_root(double r, double alpha)
{
    double za = 2.0 * fabs(r) / (1.0 + sqrt(1.0 + 4.0 * alpha * fabs(r)));
    return r < 0.0 ? -za : za;
}

void lev_air_paper(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out)
{
    const double w0 = in->act[0], wm = in->act[1], w1 = in->act[2];
    const double *V = in->v;
    double thrust = p->C * (w0 * w0 + 4.0 * wm * wm + w1 * w1) / 6.0;   /* N, Simpson */
    double f[3] = {in->f_ext[0], thrust + in->f_ext[1], in->f_ext[2]};  /* N, without drag */
    double W[3] = {V[0] + 0.5 * h * f[0] / p->m, V[1] + 0.5 * h * (f[1] / p->m - p->g),
                   V[2] + 0.5 * h * f[2] / p->m};
    double wn = sqrt(W[0] * W[0] + W[1] * W[1] + W[2] * W[2]);
    double cdr = h * p->B / (2.0 * p->m);
    double un = wn > 0.0 ? 2.0 * wn / (1.0 + sqrt(1.0 + 4.0 * cdr * wn)) : 0.0;
    double scale = wn > 0.0 ? un / wn : 0.0;                   /* u = scale W */
    for (int k = 0; k < 3; k++) {
        out->F[k] = f[k] - p->B * un * scale * W[k];
        out->u[k] = scale * W[k];
    }
}

void lev_air_gap_flow(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out)
{
    const double ab = lev_area_ball(p), ag = lev_area_gap(p);
    const double kappa = p->k_L / (ag * ag);                   /* N s^2 / m^6 */
    const double q = p->k_V * in->act[1];                      /* m^3/s at mid-step */
    const double W = in->v[1] + 0.5 * h * (in->f_ext[1] / p->m - p->g);   /* m/s */
    const double r = q - ab * W;                               /* m^3/s */
    const double alpha = ab * h * kappa / (2.0 * p->m);        /* s/m^3 */
    double z = signed_root(r, alpha);
    out->F[0] = in->f_ext[0];
    out->F[1] = kappa * z * fabs(z) + in->f_ext[1];
    out->F[2] = in->f_ext[2];
    mid_velocity(p, h, in, out);
}

void lev_air_airspeed(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out)
{
    const double W = in->v[1] + 0.5 * h * (in->f_ext[1] / p->m - p->g);   /* m/s */
    const double beta = 1.0 + 0.5 * h * p->k_h;                /* 1 */
    const double r = in->act[1] - p->k_h * in->y - beta * W;   /* m/s */
    const double alpha = beta * h * p->B / (2.0 * p->m);       /* s/m */
    double z = signed_root(r, alpha);
    out->F[0] = in->f_ext[0];
    out->F[1] = p->B * z * fabs(z) + in->f_ext[1];
    out->F[2] = in->f_ext[2];
    mid_velocity(p, h, in, out);
}

void lev_air_step(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out)
{
    if (p->fan_model == LEV_FAN_GAP_FLOW)
        lev_air_gap_flow(p, h, in, out);
    else if (p->fan_model == LEV_FAN_AIRSPEED)
        lev_air_airspeed(p, h, in, out);
    else
        lev_air_paper(p, h, in, out);
}

double lev_air_force_at(const LevParams *p, double act, double y, double vy)
{
    if (p->fan_model == LEV_FAN_GAP_FLOW) {
        double s = (p->k_V * act - lev_area_ball(p) * vy) / lev_area_gap(p);  /* m/s in the gap */
        return p->k_L * s * fabs(s);
    }
    if (p->fan_model == LEV_FAN_AIRSPEED) {
        double z = act - p->k_h * y - vy;   /* m/s, air relative to the ball */
        return p->B * z * fabs(z);
    }
    return p->C * act * act;
}

/* levitator/model.h's names for the instantaneous force (kept in this file:
 * core_model.c computes areas the laws use, so it must not call back here). */
double lev_fan_force(const LevParams *p, double w, double vy)
{
    return lev_air_force_at(p, w, 0.0, vy);
}

double lev_fan_force_at(const LevParams *p, double w, double y, double vy)
{
    return lev_air_force_at(p, w, y, vy);
}
