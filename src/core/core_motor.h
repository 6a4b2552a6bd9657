/* The motor advanced exactly over a step with the voltage held (zero-order hold).
 * motor.model dc (below); motor.model pt2: x = [w' (rad/s^2), w (rad/s)],
 *   w'' = (k_s v - w) / T^2 - 2 d w' / T, the same Phi, Gam construction.
 *
 *   x = [i_a (A), omega (rad/s)],  x' = A x + b v,
 *   A = [[-R/L, -k/L], [k/J, -b/J]],  b = [1/L, 0]          (paper eq. 18)
 *   x(t + h) = Phi x(t) + Gam v,  Phi = e^{A h},  Gam = (integral_0^h e^{A s} ds) b
 *
 * Exact for any h, so stable with the electrical pole near -5800 1/s at any dt.
 *
 * motor.model lag: x = [0, a (m/s)], a' = (k_s (v - u_0) - a) / T, in closed
 * form: Phi = [[1, 0], [0, e]], e = exp(-h/T), Gam = [0, k_s (1 - e)]
 * (1 - e as -expm1(-h/T)), applied to v - u_0. */
#ifndef LEV_CORE_MOTOR_H
#define LEV_CORE_MOTOR_H

#include "levitator/model.h"

typedef struct LevMotorZoh {
    double h;              /* s, the step */
    bool pt2;              /* motor.model pt2: x = [w', w], no current limit */
    bool lag;              /* motor.model lag: x = [0, a], no current limit */
    double u_0;            /* lag: input offset, subtracted from v (input unit) */
    double Phi[2][2];      /* e^{A h} */
    double Gam[2];         /* V -> state over one step */
    double Phi_half[2][2]; /* the same over h / 2 (mid-step speed for the thrust average) */
    double Gam_half[2];
} LevMotorZoh;

/* Discretize the motor of p at step h (s). Returns 0, or -1 if GSL fails or
 * the result does not hold the motor's DC gain to 1e-6 (lost precision):
 * dc [b, k] / (R b + k^2), pt2 [0, k_s] per volt. */
int lev_motor_zoh(const LevParams *p, double h, LevMotorZoh *out);

/* x_next = Phi x + Gam v (lag: Gam (v - u_0)) over the full step, or over half of it when `half`
 * (x and x_next may alias). */
void lev_motor_advance(const LevMotorZoh *z, bool half, const double x[2], double v,
                       double x_next[2]);

/* Voltage a current-limited driver applies when v (already within [0, v_max])
 * is commanded: v itself if the current at the end of the step stays within
 * [-i_max, i_max] (or i_max == 0), else the voltage that brings it exactly to
 * the limit: lowered (not below 0) when driving, raised when the back-EMF
 * brakes the motor (the raised voltage may exceed v_max by what the limit
 * needs; a driver that can source the limit current can also apply it). The
 * limit holds at the ends of the steps; within a step of h >> L/R the current
 * follows the electrical time constant L/R (0.17 ms) and can overshoot the
 * limit by a few per cent at dt = 10 ms. *limited tells whether it acted. */
double lev_motor_current_limit(const LevMotorZoh *z, double i_max, const double x[2], double v,
                               bool *limited);

/* The driver: the voltage applied over the step that starts now when v_cmd
 * is commanded (V): clamped to [0, p->v_max] (*sat_voltage: it had to be),
 * then the current limit above (*sat_current). One rule for the 3-D world,
 * the linear plants and the 1-D plant of `fit`. */
double lev_motor_drive(const LevMotorZoh *z, const LevParams *p, const double x[2], double v_cmd,
                       bool *sat_voltage, bool *sat_current);

#endif
