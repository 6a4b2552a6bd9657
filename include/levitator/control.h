/* levitator — closed-loop position control (issue 5).  Prefix: levc_
 *
 * A LevController is designed once from the model (levc_create) and then
 * called by the simulator at the start of every physics step.  It owns the
 * sensor model (sample period, Gaussian noise, quantization, delay, range
 * clipping, optional tachometer), the setpoint schedule, and one of
 *   - PID on the measured height with hover feed-forward
 *     (input.type: pid), or
 *   - state feedback: discrete LQR with integral action plus an observer
 *     (input.type: state_feedback).
 * Both run at input.sample_period with a zero-order hold between samples.
 *
 * DESIGN MODEL (state feedback).  The armature's electrical pole (about
 * -5800 1/s, time constant 0.17 ms) is 60 times faster than a 10 ms sample:
 * over one sample it has died out completely (e^-58).  The design therefore
 * uses the singularly perturbed (quasi-static current) reduction of the
 * correct linearization at hover (leva_linearize, LEVA_CORRECT):
 *     i   = (v - k w) / R                                   (L di/dt ~ 0)
 *     w'  = -a_m w + b_m v,  a_m = b/J + k^2/(J R), b_m = k/(J R)
 *     y'  = vy
 *     vy' = c_t w,           c_t = 2 C w_h / m
 * in deviations from hover (y is a free integrator, so absolute y is used).
 * It keeps the motor's DC gain exactly and its slow pole to 0.04 %
 * (5.4514 against 5.4493 1/s for the paper).  The current is reported as the
 * quasi-static estimate (v - k w_hat) / R.
 * The cost weight q[0] on the current is kept through this relation as a
 * cross term: q0 i^2 = q0 (u - k w)^2 / R^2.
 */
#ifndef LEVITATOR_CONTROL_H
#define LEVITATOR_CONTROL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "levitator/model.h"
#include "levitator/sim.h"

typedef struct LevController LevController;   /* opaque, mutable */

/* Design at load time from the model.  For input.type pid and
 * state_feedback; any other input type is a programmer error (assert).
 * Returns NULL and writes "SOURCE: KEY: what is wrong" to err on a bad
 * design (weights of the wrong sign or count, Riccati iteration that does not
 * converge, unobservable pair).  The model must outlive the controller. */
LevController *levc_create(const LevModel *m, char *err, size_t err_size);
void levc_destroy(LevController *c);

/* Called at the start of EVERY physics step at time t (s) with the true
 * state truth = [i_a (A), omega (rad/s), y (m), vy (m/s)] and the voltage
 * actually applied during the previous step (V, after saturation and current
 * limit; ignored at the first call).  Samples the sensor and runs the
 * controller when their sample times come (the first at t = 0) and returns
 * the held command (V, before saturation: the caller clamps it). */
double levc_command(LevController *c, const LevModel *m, double t, const double truth[4],
                    double v_applied_prev);

/* Fill out->setpoint, y_meas, u and xhat (NaN for PID, which has no
 * estimate) from the last call of levc_command. */
void levc_report(const LevController *c, LevSample *out);

/* Setpoint (m) of the schedule input.setpoints at time t (s): held, or linear
 * between points when input.setpoint_ramp; the first height before the first
 * time; m->init.y when the schedule is empty. */
double levc_setpoint(const LevModel *m, double t);

/* ---- the state-feedback design, for tests and `analyze` -------------------- */

#define LEVC_NX 3   /* design states [omega - w_h (rad/s), y (m), vy (m/s)] */
#define LEVC_NA 4   /* with the integrator z of (y - setpoint) (m s) */

typedef struct LevcDesign {
    double T;                   /* s, sample period used (a multiple of dt) */
    double v_hover, omega_hover, i_hover;   /* V, rad/s, A */
    double a_m;                 /* 1/s, slow motor pole of the reduced model */
    double b_m;                 /* rad/s^2 per V */
    double c_t;                 /* m/s^2 per rad/s */
    double Ac[LEVC_NX][LEVC_NX], Bc[LEVC_NX];   /* continuous reduced model */
    int n;                      /* design states: 3, or 4 with the integrator */
    bool integrator;            /* input.q had 5 entries */
    double Ad[LEVC_NA][LEVC_NA], Bd[LEVC_NA];   /* (n x n), (n): ZOH at T; row 3: z+ = z + T y */
    double Q[LEVC_NA][LEVC_NA]; /* stage cost x'Q x + R u^2 + 2 x'N u, per sample */
    double R;
    double N[LEVC_NA];
    double P[LEVC_NA][LEVC_NA]; /* stabilizing solution of the DARE */
    double K[LEVC_NA];          /* u = v_h - K [x - x_ref; z] */
    int riccati_iterations;
    double ctrl_re[LEVC_NA], ctrl_im[LEVC_NA];  /* eig(Ad - Bd K), n of them */
    /* observer on the 3 plant states, current-estimator form:
     *   xbar = Ad x + Bd u ; xhat = xbar + L (meas - Cm xbar)
     *   error dynamics e+ = (I - L Cm) Ad e */
    int ny;                     /* 1: height; 2: height and omega (sensor.tachometer) */
    bool kalman;                /* steady-state Kalman (tachometer) instead of pole placement */
    double Cm[2][LEVC_NX];
    double L[LEVC_NX][2];
    double obs_re[LEVC_NX], obs_im[LEVC_NX];    /* poles placed (pole placement only) */
} LevcDesign;

/* Design the state feedback and observer for m (any input type: uses
 * input.sample_period, q, r, observer_speed and sensor.*).  0, or -1 with err. */
int levc_design(const LevModel *m, LevcDesign *d, char *err, size_t err_size);

/* The design a controller uses (NULL for PID). */
const LevcDesign *levc_get_design(const LevController *c);

/* ---- step-response metrics (pure) --------------------------------------- */

typedef struct LevStepMetrics {
    double t0, y0, y1;      /* s, m, m: the step */
    double rise_time;       /* s, 10 % to 90 % of the step (NaN if 90 % never reached) */
    double overshoot;       /* %, of |y1 - y0| beyond y1 (0 if none) */
    double settling_time;   /* s after t0, last entry into the +-2 % band that holds to the end (NaN if outside at the end) */
    double sse;             /* m, mean of y1 - y over the last 10 % of the window */
    double rms;             /* m, RMS of y1 - y over the window */
    double sat_fraction;    /* 0..1, fraction of samples with sat set (0 if sat is NULL) */
} LevStepMetrics;

/* Metrics of the response y(t) (n samples, t increasing, the window the
 * caller chose, starting at or after t0) to a setpoint step from y0 to y1 at
 * t0.  Crossing times are interpolated linearly between samples; means are
 * over samples (uniform sampling assumed).  Returns 0, or -1 if n < 2 or
 * y1 == y0. */
int levc_step_metrics(const double *t, const double *y, const bool *sat, int n, double t0,
                      double y0, double y1, LevStepMetrics *out);

/* The end-of-run summary: one line per setpoint step of m's schedule
 * (including the step from initial.y to the first setpoint when they differ),
 * each over the window up to the next step or the end, written to f as
 *   "control: step K at T s: Y0 -> Y1 m: rise ... s, overshoot ... %, ..."
 * Returns the number of steps reported. */
int levc_summary_write(const LevModel *m, const double *t, const double *y, const bool *sat,
                       int n, FILE *f);

#endif
