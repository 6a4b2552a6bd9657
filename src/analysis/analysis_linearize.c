/* Linearization of the levitator at hover (the Jacobian of the scene's laws,
 * and the paper's variant). */
#include "levitator/analysis.h"
#include "core/core_gsl.h"

#include <stdio.h>
#include <string.h>

/* The paper's eq. 28 coefficients, as printed. */
#define PAPER_SLOPE    0.0346   /* m s^-2 per rad/s */
#define PAPER_DAMPING  11.2295  /* 1/s */
#define PAPER_CONSTANT (-24.34) /* m/s^2 */

bool leva_paper_applies(const LevParams *p)
{
    return p->fan_model == LEV_FAN_PAPER && p->motor_model == LEV_MOTOR_DC;
}

int leva_hover_check(const LevParams *p, char *err, size_t err_size)
{
    /* no hover: omega* = sqrt(g m / C) needs C > 0 (the loader allows C = 0 for a
     * fan that does not lift, e.g. free fall) */
    if (p->fan_model == LEV_FAN_PAPER && !(p->C > 0.0)) {
        snprintf(err, err_size, "fan.thrust_coeff: must be > 0 to linearize at hover (got %g)",
                 p->C);
        return -1;
    }
    if (!(p->g >= 0.0)) {
        snprintf(err, err_size, "gravity: must be >= 0 to linearize at hover (got %g)", p->g);
        return -1;
    }
    return 0;
}

void leva_linearize(const LevParams *p, LevaVariant variant, LevaLinear *out)
{
    leva_linearize_at(p, variant, 0.0, out);
}

void leva_linearize_at(const LevParams *p, LevaVariant variant, double y, LevaLinear *out)
{
    lev_gsl_quiet();   /* the analysis that follows reports GSL's statuses */
    memset(out, 0, sizeof *out);
    out->variant = variant;
    const bool decay = p->fan_model == LEV_FAN_AIRSPEED && p->k_h != 0.0;
    out->y_op = decay ? y : 0.0;
    out->eq = lev_equilibrium_at(p, out->y_op);
    out->g = p->g;
    out->order = 4;

    if (p->motor_model == LEV_MOTOR_LAG) {
        /* the lag actuator, exact (linear), state [-, a]:
         *   a' = (k_s (u - u_0) - a) / T; the first state unused (decoupled) */
        out->A[1][1] = -1.0 / p->T_m;
        out->B[1][0] = p->k_s / p->T_m;
        out->order = 3;
    } else if (p->motor_model == LEV_MOTOR_PT2) {
        /* Motor rows, exact (the motor is linear), state [w', w]:
         *   w'' = -2d/T w' - 1/T^2 w + k_s/T^2 v,  w' = w' */
        const double T = p->T_m;
        out->A[0][0] = -2.0 * p->d_m / T;
        out->A[0][1] = -1.0 / (T * T);
        out->A[1][0] = 1.0;
        out->B[0][0] = p->k_s / (T * T);
    } else {
        /* Motor rows, exact (the motor is linear), paper eq. 18. */
        out->A[0][0] = -p->R / p->L;
        out->A[0][1] = -p->k / p->L;
        out->A[1][0] = p->k / p->J;
        out->A[1][1] = -p->b / p->J;
        out->B[0][0] = 1.0 / p->L;
    }
    out->A[2][3] = 1.0;             /* y' = vy */
    out->C[2] = 1.0;

    if (variant == LEVA_CORRECT && p->fan_model == LEV_FAN_AIRSPEED) {
        /* f(a, y, vy, g) = B z |z| / m - g,  z = a - k_h y - vy; at hover
         * z* = a* - k_h y* = sqrt(m g / B) > 0, d(z|z|)/dz = 2 |z*|:
         *   df/da = 2 B z* / m ; df/dy = -k_h df/da ; df/dvy = -df/da ; df/dg = -1 */
        const double z = out->eq.omega - p->k_h * out->y_op;
        const double dfa = 2.0 * p->B * z / p->m;
        out->A[3][1] = dfa;
        out->A[3][2] = p->k_h == 0.0 ? 0.0 : -p->k_h * dfa;   /* (no -0 printed) */
        out->A[3][3] = -dfa;
        out->B[3][1] = -1.0;
    } else if (variant == LEVA_CORRECT && p->fan_model == LEV_FAN_GAP_FLOW) {
        /* f(w, vy, g) = kappa z |z| / m - g,  z = k_V w - A_b vy,  kappa = k_L / A_gap^2;
         * at hover z* = k_V w* > 0, d(z|z|)/dz = 2 |z*|:
         *   df/dw = 2 kappa k_V^2 w* / m ; df/dvy = -2 kappa k_V w* A_b / m ; df/dg = -1 */
        const double ag = lev_area_gap(p), ab = lev_area_ball(p);
        const double kappa = p->k_L / (ag * ag);
        const double z = p->k_V * out->eq.omega;
        out->A[3][1] = 2.0 * kappa * z * p->k_V / p->m;
        out->A[3][3] = -2.0 * kappa * z * ab / p->m;
        out->B[3][1] = -1.0;
    } else if (variant == LEVA_CORRECT) {
        /* f(w, vy, g) = C w^2 / m - B |vy| vy / m - g
         * df/dw = 2 C w* / m ; df/dvy = -2 B |vy*| / m = 0 at rest ; df/dg = -1 */
        out->A[3][1] = 2.0 * p->C * out->eq.omega / p->m;
        out->A[3][3] = 0.0;
        out->B[3][1] = -1.0;
    } else {
        /* Paper eq. 28: vy' = 0.0346 w - 11.2295 vy - 24.34, with the constant
         * carried by the second input: B_g * g = -24.34 at g = gravity. */
        out->A[3][1] = PAPER_SLOPE;
        out->A[3][3] = -PAPER_DAMPING;
        out->B[3][1] = PAPER_CONSTANT / p->g;
    }
}
