/* Exact zero-order-hold discretization of the DC motor (see core_motor.h). */
#include "core/core_motor.h"
#include "core/core_zoh.h"

#include <math.h>


/* Phi, Gam of the motor over h (core_zoh.h).  DC: x = [i_a, w], paper eq. 18.
 * PT2: x = [w', w] (w in the second slot for both), from
 *   w'' = (k_s v - w) / T^2 - 2 d w' / T,
 * i.e. for [w, w']: A = [[0, 1], [-1/T^2, -2d/T]], B = [0, k_s/T^2], here
 * with the two states swapped. */
static int zoh(const LevParams *p, double h, double Phi[2][2], double Gam[2])
{
    if (p->motor_model == LEV_MOTOR_PT2) {
        const double T = p->T_m;
        const double A[4] = {-2.0 * p->d_m / T, -1.0 / (T * T), 1.0, 0.0};
        const double B[2] = {p->k_s / (T * T), 0.0};
        return lev_zoh(2, 1, A, B, h, &Phi[0][0], Gam);
    }
    const double A[4] = {-p->R / p->L, -p->k / p->L, p->k / p->J, -p->b / p->J};
    const double B[2] = {1.0 / p->L, 0.0};
    return lev_zoh(2, 1, A, B, h, &Phi[0][0], Gam);
}

/* The steady state the discrete motor holds, (I - Phi)^-1 Gam per volt, must be
 * the DC gain of the continuous one, -A^-1 b = [b, k] / (R b + k^2): a matrix
 * exponential that lost its precision (a badly scaled A: tiny L or J) fails. */
static bool holds_dc_gain(const LevParams *p, double Phi[2][2], const double Gam[2])
{
    double a = 1.0 - Phi[0][0], bb = -Phi[0][1], c = -Phi[1][0], d = 1.0 - Phi[1][1];
    double det = a * d - bb * c;
    if (!(fabs(det) > 0.0))
        return false;
    double i_ss = (d * Gam[0] - bb * Gam[1]) / det;
    double w_ss = (a * Gam[1] - c * Gam[0]) / det;
    if (p->motor_model == LEV_MOTOR_PT2)   /* at rest w' = 0, w = k_s v */
        return fabs(i_ss) <= 1e-6 * p->k_s && fabs(w_ss - p->k_s) <= 1e-6 * p->k_s;
    double den = p->R * p->b + p->k * p->k;
    /* the current's tolerance has a floor of 1e-9 of the stall gain 1/R (A/V):
     * with no friction (b = 0) the DC current is 0 and only rounding is left */
    return fabs(i_ss - p->b / den) <= 1e-6 * fabs(p->b / den) + 1e-9 / p->R &&
           fabs(w_ss - p->k / den) <= 1e-6 * fabs(p->k / den);
}

/* The lag actuator over h: exact first order (core_motor.h). */
static void lag_zoh(const LevParams *p, double h, double Phi[2][2], double Gam[2])
{
    double e = exp(-h / p->T_m);
    Phi[0][0] = 1.0;
    Phi[0][1] = Phi[1][0] = 0.0;
    Phi[1][1] = e;
    Gam[0] = 0.0;
    Gam[1] = -p->k_s * expm1(-h / p->T_m);   /* k_s (1 - e) */
}

int lev_motor_zoh(const LevParams *p, double h, LevMotorZoh *out)
{
    out->h = h;
    out->pt2 = p->motor_model == LEV_MOTOR_PT2;
    out->lag = p->motor_model == LEV_MOTOR_LAG;
    out->u_0 = out->lag ? p->u_0 : 0.0;
    if (out->lag) {
        lag_zoh(p, h, out->Phi, out->Gam);
        lag_zoh(p, 0.5 * h, out->Phi_half, out->Gam_half);
        return isfinite(out->Gam[1]) && isfinite(out->Phi[1][1]) ? 0 : -1;
    }
    if (zoh(p, h, out->Phi, out->Gam) != 0 || zoh(p, 0.5 * h, out->Phi_half, out->Gam_half) != 0)
        return -1;
    if (!holds_dc_gain(p, out->Phi, out->Gam) || !holds_dc_gain(p, out->Phi_half, out->Gam_half))
        return -1;
    return 0;
}

void lev_motor_advance(const LevMotorZoh *z, bool half, const double x[2], double v,
                       double x_next[2])
{
    const double(*Phi)[2] = half ? z->Phi_half : z->Phi;
    const double *Gam = half ? z->Gam_half : z->Gam;
    if (z->lag)
        v -= z->u_0;   /* a' = (k_s (v - u_0) - a) / T */
    double i = Phi[0][0] * x[0] + Phi[0][1] * x[1] + Gam[0] * v;
    double w = Phi[1][0] * x[0] + Phi[1][1] * x[1] + Gam[1] * v;
    x_next[0] = i;
    x_next[1] = w;
}

double lev_motor_current_limit(const LevMotorZoh *z, double i_max, const double x[2], double v,
                               bool *limited)
{
    *limited = false;
    if (i_max <= 0.0 || z->pt2 || z->lag)   /* PT2 and lag have no current (the scene refuses motor.i_max) */
        return v;
    /* i(t + h) = free_i + Gam_i v, linear in the held voltage */
    double free_i = z->Phi[0][0] * x[0] + z->Phi[0][1] * x[1]; /* current at v = 0 */
    double i_end = free_i + z->Gam[0] * v;
    if (i_end > i_max) {
        /* driving: lower the voltage, not below 0 */
        *limited = true;
        return fmax(0.0, fmin(v, (i_max - free_i) / z->Gam[0]));
    }
    if (i_end < -i_max) {
        /* braking (the back-EMF drives the current negative): raise the voltage */
        *limited = true;
        return fmax(v, (-i_max - free_i) / z->Gam[0]);
    }
    return v;
}

double lev_motor_drive(const LevMotorZoh *z, const LevParams *p, const double x[2], double v_cmd,
                       bool *sat_voltage, bool *sat_current)
{
    *sat_voltage = v_cmd < 0.0 || v_cmd > p->v_max;
    double v = v_cmd < 0.0 ? 0.0 : v_cmd > p->v_max ? p->v_max : v_cmd;
    return lev_motor_current_limit(z, p->i_max, x, v, sat_current);
}
