/* The vertical air laws (fan.model), one pure function per law: the one
 * arithmetic the 3-D world (src/sim/sim.c) and a 1-D vertical plant share.
 *
 * Over one step [t, t + h) the law's force is taken at the mid-step velocity
 * u = (V + V') / 2 (implicit midpoint rule), with the actuator at mid-step
 * (the motor's exact state at t + h/2):
 *
 *   m (V' - V) / h = F(u) + f_ext - m g e_y   =>   u = W + (h / 2m) F(u),
 *   W = V + (h/2) (f_ext / m - g e_y)
 *
 * Every law below is monotone in u, so u has a closed form (no iteration);
 * second order, and stable for any h (the law's damping is implicit).
 *
 *   paper     (fan.model paper, paper eqs. 6 and 1):
 *             F = C w^2 e_y - B |u| u, the thrust the step's Simpson average
 *             C (w0^2 + 4 wm^2 + w1^2) / 6 (it is part of W); u parallel
 *             to W and |u| (1 + c |u|) = |W|, c = h B / (2 m):
 *             |u| = 2 |W| / (1 + sqrt(1 + 4 c |W|)).  Acts on all three
 *             axes (drag opposes the full velocity).
 *   gap_flow  (fan.model gap_flow): F_y = kappa z |z|, z = k_V wm - A_b u_y
 *             (m^3/s, z / A_gap the gap speed), kappa = k_L / A_gap^2;
 *             z + alpha z |z| = r, r = k_V wm - A_b W_y, alpha = A_b h kappa / (2m):
 *             |z| = 2 |r| / (1 + sqrt(1 + 4 alpha |r|)), sign of r.
 *   airspeed  (fan.model airspeed, FloatShield after Chaos et al. 2019):
 *             F_y = B z |z|, z = am - k_h y_m - u_y (m/s, the air's speed
 *             relative to the ball, am the air speed at mid-step), at the
 *             mid-step height y_m = y + (h/2) u_y; with beta = 1 + k_h h / 2,
 *             z = am - k_h y - beta u_y, so z + alpha z |z| = r,
 *             r = am - k_h y - beta W_y, alpha = beta h B / (2m):
 *             |z| = 2 |r| / (1 + sqrt(1 + 4 alpha |r|)), sign of r.
 *
 * Units: w rad/s (paper, gap_flow) or the air speed a m/s (airspeed); y m
 * (the height of the ball's lowest point, at t); V m/s; forces N; h s. */
#ifndef LEV_CORE_AIR_H
#define LEV_CORE_AIR_H

#include "levitator/model.h"

/* What a law sees of one step. */
typedef struct LevAirStep {
    double act[3];   /* actuator at t, t + h/2, t + h: w (rad/s) or a (m/s) */
    double y;        /* m, height at t (only fan.model airspeed uses it) */
    double v[3];     /* m/s, velocity at t (x, y up, z) */
    double f_ext[3]; /* N, the other forces but gravity (the lateral disturbance) */
} LevAirStep;

/* The result: the force to apply over the step (air law + f_ext, N; gravity
 * not included) and the mid-step velocity u (m/s) it implies, so that the
 * step ends at V' = 2 u - V and the trapezoidal height at y + h u. */
typedef struct LevAirForce {
    double F[3];
    double u[3];
} LevAirForce;

void lev_air_paper(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out);
void lev_air_gap_flow(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out);
void lev_air_airspeed(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out);

/* The law of p->fan_model. */
void lev_air_step(const LevParams *p, double h, const LevAirStep *in, LevAirForce *out);

/* N, the instantaneous vertical air force (no step, no drag of the paper's
 * law): C w^2; k_L s |s|, s = (k_V w - A_b vy) / A_gap; B z |z|,
 * z = a - k_h y - vy.  act is w (rad/s) or a (m/s). */
double lev_air_force_at(const LevParams *p, double act, double y, double vy);

#endif
