/* levitator — closed-loop position control.  Prefix: levc_
 *
 * A LevcController is designed once from the model (levc_create) and then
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
 *     vy' = c_t w + d_v vy,  c_t = dvy'/dw at hover (2 C w_h / m for the paper's
 *                            law), d_v = dvy'/dvy (0 for the paper's law, the
 *                            gap law's damping for fan.model gap_flow)
 * in deviations from hover (motor.model dc only: a PT2 motor is refused) (y is a free integrator, so absolute y is used).
 * It keeps the motor's DC gain exactly and its slow pole to 0.04 %
 * (5.4514 against 5.4493 1/s for the paper).  The current is reported as the
 * quasi-static estimate (v - k w_hat) / R.
 * The cost weight q[0] on the current is kept through this relation as a
 * cross term: q0 i^2 = q0 (u - k w)^2 / R^2.
 *
 * SET-POINT WEIGHTING (state feedback with the integrator).  With the law
 *     u = v_h - K_w w - K_y (y - b r) - K_v vy - K_z z,   z+ = z + T (y - r)
 * the reference r reaches u through (b K_y (q - 1) + K_z T) / (q - 1): a
 * zero at q0 = 1 - K_z T / (b K_y).  With b = 1 (plain LQR servo) that zero
 * lies near 1, slower than the slowest closed-loop pole, and the step
 * response overshoots (14.6 % for 0.2 -> 0.5 m in lqr_setpoints.yaml).
 * The design takes b so that q0 cancels the slowest closed-loop pole p_s
 * when that pole is real:  b = K_z T / (K_y (1 - p_s)),  clamped to [0, 1]
 * (b = 1 when the slowest pole is complex).  Only the reference path
 * changes: the loop's poles, its disturbance rejection and the zero
 * steady-state error are those of the LQR.  It is implemented without an
 * absolute offset as a jump of the integrator at every setpoint change,
 *     z += (1 - b) (K_y / K_z) (r_k - r_k-1),
 * which is the same law with z shifted by (1 - b) (K_y / K_z) r (so z = 0 in
 * steady state at any height and the start is bumpless).
 */
#ifndef LEVITATOR_CONTROL_H
#define LEVITATOR_CONTROL_H

#include "levitator/export.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "levitator/model.h"
#include "levitator/sample.h"

typedef struct LevcController LevcController;   /* opaque, mutable */

/* Design at load time from the model.  For input.type pid and
 * state_feedback; any other input type is a programmer error (assert).
 * Returns NULL and writes "SOURCE: KEY: what is wrong" to err on a bad
 * design (weights of the wrong sign or count, Riccati iteration that does not
 * converge, unobservable pair) or a setpoint height outside the sphere's
 * travel [0, tube.length - 2 sphere.radius]:
 *   "SOURCE: input.setpoints: height 1.2 m is outside the tube's travel [0, 0.95] m".  The model must outlive the controller. */
LEV_API LevcController *levc_create(const LevModel *m, char *err, size_t err_size);
LEV_API void levc_destroy(LevcController *c);

/* Called at the start of EVERY physics step at time t (s) with the true
 * state truth = [i_a (A), omega (rad/s), y (m), vy (m/s)] and the voltage
 * actually applied during the previous step (V, after saturation and current
 * limit; ignored at the first call).  Samples the sensor and runs the
 * controller when their sample times come (the first at t = 0) and returns
 * the held command (V, before saturation: the caller clamps it). */
LEV_API double levc_command(LevcController *c, const LevModel *m, double t, const double truth[4],
                            double v_applied_prev);

/* Fill out->setpoint, y_meas, u and xhat (NaN for PID, which has no
 * estimate) from the last call of levc_command. */
LEV_API void levc_report(const LevcController *c, LevSample *out);

/* Setpoint (m) of the schedule input.setpoints at time t (s): held, or linear
 * between points when input.setpoint_ramp; the first height before the first
 * time; m->init.y when the schedule is empty. */
LEV_API double levc_setpoint(const LevModel *m, double t);

/* ---- the sampler: what every sampled controller shares ---------------------
 *
 * The sensor model (sensor.*: period, Gaussian noise, quantization, range
 * clipping, delay, optional tachometer), the setpoint schedule
 * (input.setpoints, held or ramped), the controller's sample clock (period T,
 * the first sample at t = 0) and the zero-order hold of the command between
 * samples.  The built-in PID and LQR, a C plugin (input.type plugin) and an
 * external process (input.type external) are the "law" on top of it: called
 * at every physics step,
 *     if (levc_sampler_tick(s, m, t, truth, v_prev, &k))      // a sample is due
 *         levc_sampler_hold(s, law(k.t, k.y, k.setpoint, k.v_avg));
 *     v_cmd = levc_sampler_u(s);                              // held command
 * and levc_sampler_report fills a sample's setpoint, y_meas and u. */
typedef struct LevcSampler LevcSampler;

/* The controller's sample period T (s): input.sample_period rounded to a
 * whole number (>= 1) of physics steps.  0, or -1 with err when it is not > 0. */
LEV_API int levc_sample_period(const LevModel *m, double *T, char *err, size_t err_size);

typedef struct LevcTick {
    double t;           /* s, sample time */
    double y;           /* m, the height reading (sensor model applied, delayed) */
    double w;           /* rad/s, the tachometer reading (true omega without one) */
    double setpoint;    /* m */
    double v_avg;       /* V, mean voltage applied since the last sample (the held one at t = 0) */
    bool first;         /* the first sample of the run */
} LevcTick;

/* A sampler of period T (s, from levc_sample_period) whose held command is
 * u0 (V) until the first sample.  NULL with "SOURCE: KEY: what is wrong" for
 * a bad sensor or an unreachable setpoint. */
LEV_API LevcSampler *levc_sampler_create(const LevModel *m, double T, double u0, char *err,
                                         size_t err_size);
LEV_API void levc_sampler_destroy(LevcSampler *s);
LEV_API double levc_sampler_period(const LevcSampler *s);
/* At the start of every physics step (t, truth and v_applied_prev as for
 * levc_command): true with *out filled when a controller sample is due. */
LEV_API bool levc_sampler_tick(LevcSampler *s, const LevModel *m, double t, const double truth[4],
                               double v_applied_prev, LevcTick *out);
/* The law's command u (V, before saturation) for the sample just taken. */
LEV_API void levc_sampler_hold(LevcSampler *s, double u);
LEV_API double levc_sampler_u(const LevcSampler *s);       /* V, the held command */
LEV_API double levc_sampler_u_sat(const LevcSampler *s);   /* V, clamped to [0, motor.v_max] */
/* out->setpoint, y_meas and u of the last call. */
LEV_API void levc_sampler_report(const LevcSampler *s, LevSample *out);
/* The mutable state of a sampler / a built-in controller as bytes (for
 * lev_state_save: levitator/sim.h): counters, held outputs, the sensor's
 * readings in flight and its random generator; the controller adds its
 * integrator, filter and estimate.  load returns -1 when the bytes are not
 * of this sampler (another size, ring-buffer indices out of range). */
LEV_API size_t levc_sampler_state_size(const LevcSampler *s);
LEV_API void levc_sampler_state_save(const LevcSampler *s, void *buf);
LEV_API int levc_sampler_state_load(LevcSampler *s, const void *buf, size_t size);
LEV_API size_t levc_state_size(const LevcController *c);
LEV_API void levc_state_save(const LevcController *c, void *buf);
LEV_API int levc_state_load(LevcController *c, const void *buf, size_t size);

/* ---- the state-feedback design, for tests and `analyze` -------------------- */

#define LEVC_NX 3   /* design states [omega - w_h (rad/s), y (m), vy (m/s)] */
#define LEVC_MAX_DELAY 10   /* sample periods of sensor delay the observer models */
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
    double sp_weight;           /* b: the proportional weight of the setpoint (1 without integrator) */
    double z_jump;              /* s: (1 - b) K_y / K_z, integrator jump per metre of setpoint change */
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
    /* sensor delay (height-only observer): nd = round(sensor.delay / T)
     * samples.  The observer then runs on the augmented state
     *   xi = [x (3); s_1 .. s_nd],  s_j = the height j samples ago,
     *   x+ = Ad x + Bd u,  s_1+ = y,  s_j+ = s_j-1,  measured: s_nd,
     * in the same current-estimator form xi = xibar + La (meas - s_nd_bar),
     * error dynamics (I - La Ca) Aa.  s_nd has a zero column in Aa (it
     * affects nothing later), so it is not observable through Ca Aa: its
     * gain is 1 (the estimate takes the reading itself) and its pole is 0;
     * the other 3 + nd - 1 poles are placed on the reduced pair (Ackermann):
     * the 3 poles obs_re/obs_im and nd - 1 deadbeat poles at 0 for the chain.
     * nd = 0: La is L[.][0] and the chain is empty. */
    int nd;
    double La[LEVC_NX + LEVC_MAX_DELAY];
} LevcDesign;

/* Design the state feedback and observer for m (any input type: uses
 * input.sample_period, q, r, observer_speed and sensor.*).  0, or -1 with err
 * (also when sensor.delay exceeds LEVC_MAX_DELAY sample periods).
 * With a delayed sensor (nd > 0) the integrator integrates the estimate of
 * the present height instead of the delayed reading.  The tachometer's
 * Kalman observer (ny = 2) does not model the delay (nd = 0). */
LEV_API int levc_design(const LevModel *m, LevcDesign *d, char *err, size_t err_size);

/* The design a controller uses (NULL for PID). */
LEV_API const LevcDesign *levc_get_design(const LevcController *c);

/* ---- step-response metrics (pure) --------------------------------------- */

typedef struct LevcStepMetrics {
    double t0, y0, y1;      /* s, m, m: the step */
    double rise_time;       /* s, 10 % to 90 % of the step (NaN if 90 % never reached) */
    double overshoot;       /* %, of |y1 - y0| beyond y1 (0 if none) */
    double settling_time;   /* s after t0, last entry into the +-2 % band that holds to the end (NaN if outside at the end) */
    double sse;             /* m, mean of y1 - y over the last 10 % of the window */
    double rms;             /* m, RMS of y1 - y over the window */
    double sat_fraction;    /* 0..1, fraction of samples with sat set (0 if sat is NULL) */
    double error_max;       /* m, max |y - y1| from the settling time on (NaN when not settled) */
} LevcStepMetrics;

/* Metrics of the response y(t) (n samples, t increasing, the window the
 * caller chose, starting at or after t0) to a setpoint step from y0 to y1 at
 * t0.  Crossing times are interpolated linearly between samples; means are
 * over samples (uniform sampling assumed).  Returns 0, or -1 if n < 2 or
 * y1 == y0. */
LEV_API int levc_step_metrics(const double *t, const double *y, const bool *sat, int n, double t0,
                              double y0, double y1, LevcStepMetrics *out);

/* ---- streaming step metrics (O(1) memory per step) ------------------------ */

/* The same metrics as levc_step_metrics, computed sample by sample with
 * constant memory, for a window whose first and last sample times are known
 * in advance (so "the last 10 % of the window" is known before it comes):
 *   rise      first crossings of 10 % and 90 %, interpolated with the previous sample;
 *   overshoot the running peak of the normalized progress;
 *   settling  the band entry after the last sample outside +-2 % (updated at each entry);
 *   sse       sum and count of y1 - y for t >= t_last - 0.1 (t_last - t_first);
 *   rms       sum of (y1 - y)^2 and the count;
 *   saturated count of samples with sat set.
 * Fed the samples t[0..n-1] with t_first = t[0], t_last = t[n-1] it gives
 * the numbers of levc_step_metrics (same operations, same order). */
typedef struct LevcStepStream {
    double t0, y0, y1;          /* s, m, m: the step */
    double t_tail;              /* s, samples at or after it make the steady-state mean */
    long n, n_sat, n_tail;      /* samples seen, saturated, in the tail */
    double t_start;             /* s, the first sample's time */
    double t_prev, s_prev, e_prev;   /* s, progress, |y - y1| (m) of the previous sample */
    double t10, t90;            /* s, NaN until crossed */
    double peak;                /* max progress */
    double sum2, sum_tail;      /* m^2, m */
    bool was_out;               /* the previous sample was outside the band */
    bool ever_out;
    double t_entry;             /* s, the last entry into the band after leaving it */
    double emax_in;             /* m, max |y - y1| since the last entry into the band */
} LevcStepStream;

LEV_API void levc_stream_init(LevcStepStream *s, double t0, double y0, double y1, double t_first,
                              double t_last);
LEV_API void levc_stream_add(LevcStepStream *s, double t, double y, bool sat);
/* 0, or -1 when fewer than 2 samples came or y1 == y0.  A window cut short
 * (interrupted run) has sse NaN if none of its last 10 % came. */
LEV_API int levc_stream_result(const LevcStepStream *s, LevcStepMetrics *out);

/* The end-of-run summary of a closed-loop run, streaming: one LevcStepStream
 * per setpoint step of m's schedule (including the step from initial.y to the
 * first setpoint when they differ; zero-size steps are skipped), each over the
 * window from its time to the next setpoint time or the end of the run.  The
 * windows' sample times come from the grid t = j dt, j = 0 .. round(duration
 * / dt), so memory is fixed at create whatever the duration. */
typedef struct LevcMetrics LevcMetrics;

/* NULL (with err) when out of memory. m must outlive it. */
LEV_API LevcMetrics *levc_metrics_create(const LevModel *m, char *err, size_t err_size);
LEV_API void levc_metrics_destroy(LevcMetrics *mm);
/* One sample (t increasing) of the height y (m); sat: voltage or current saturated. */
LEV_API void levc_metrics_add(LevcMetrics *mm, double t, double y, bool sat);
/* Number of steps in the schedule, and the metrics of step k (0 or -1 as
 * levc_stream_result). */
LEV_API int levc_metrics_steps(const LevcMetrics *mm);
/* Its state as bytes (levitator/session.h's save): load returns -1 for bytes
 * of another schedule. */
LEV_API size_t levc_metrics_state_size(const LevcMetrics *mm);
LEV_API void levc_metrics_state_save(const LevcMetrics *mm, void *buf);
LEV_API int levc_metrics_state_load(LevcMetrics *mm, const void *buf, size_t size);
LEV_API int levc_metrics_get(const LevcMetrics *mm, int k, LevcStepMetrics *out);
/* Write one line per step with metrics to f:
 *   "control: step K at T s: Y0 -> Y1 m: rise ... s, overshoot ... %, ..."
 * Returns the number of steps written. */
LEV_API int levc_metrics_write(const LevcMetrics *mm, FILE *f);

/* Names before the prefixes were made one per module (kept for one release). */
typedef LevcController LevController;
typedef LevcStepMetrics LevStepMetrics;

#endif
