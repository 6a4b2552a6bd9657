/* levitator — a simulation you step yourself, for bindings (Python's
 * levitator package, python/levitator/) and C programs.  Prefix: lev_session_
 *
 * The caller is the controller: the scene's input is ignored, and every
 * lev_session_step holds the voltage it is given over one step of dt (the
 * simulator clamps it to [0, motor.v_max] and applies the current limit, as
 * for any input).  The result equals a CLI run of the same scene with
 * input.type csv (interp: hold) of the same voltages, bit for bit.
 *
 *     char err[1024];
 *     const char *sets[] = {"duration=2", "initial.y=0.1"};
 *     LevSession *s = lev_session_open("scenes/hover.yaml", sets, 2, err, sizeof err);
 *     LevObs o;
 *     lev_session_reset(s, &o, err, sizeof err);          // t = 0
 *     while (lev_session_step(s, 3.2, &o, err, sizeof err) == 0) ...
 *     lev_session_close(s);
 */
#ifndef LEVITATOR_SESSION_H
#define LEVITATOR_SESSION_H

#include "levitator/export.h"

#include <stddef.h>
#include <stdint.h>

#include "levitator/export.h"

typedef struct LevSession LevSession;   /* opaque: the model and its state */

/* A plain observation (ctypes-friendly: doubles, then one unsigned). */
typedef struct LevObs {
    double t;           /* s */
    double y;           /* m, lowest point of the sphere above the grille */
    double vy;          /* m/s */
    double omega;       /* rad/s, fan */
    double i_a;         /* A, armature current */
    double v;           /* V, applied over the step that ended at t (after clamping and the
                         * current limit; 0 at t = 0) */
    unsigned contacts;  /* bits: 1 grille, 2 tube wall, 4 cap */
} LevObs;

/* Load the scene with overrides "key=value" (as `run --set`) and create the
 * state at t = 0.  NULL with the loader's "FILE:LINE: KEY: what is wrong" in
 * err on a bad scene. */
LEV_API LevSession *lev_session_open(const char *scene, const char *const *sets, int n_sets,
                                     char *err, size_t err_size);
/* Back to t = 0 (a fresh state of the same model, with the scene's own seed
 * and initial state).  0, or -1 with err. */
LEV_API int lev_session_reset(LevSession *s, LevObs *out, char *err, size_t err_size);
/* Hold volts (V) for one step of dt.  0 with *out at the new time; -1 with
 * err on a blow-up (the session must be reset) or when the run's duration
 * has been reached ("step after the end of the run"). */
LEV_API int lev_session_step(LevSession *s, double volts, LevObs *out, char *err,
                             size_t err_size);
/* The fast path for bindings (one call, two arguments): lev_session_step
 * into the session's own observation (lev_session_obs, valid as long as the
 * session), the message of a failure in lev_session_error. */
LEV_API int lev_session_step_fast(LevSession *s, double volts);
LEV_API const LevObs *lev_session_obs(const LevSession *s);
LEV_API const char *lev_session_error(const LevSession *s);
LEV_API double lev_session_dt(const LevSession *s);         /* s */
LEV_API double lev_session_duration(const LevSession *s);   /* s */
LEV_API long lev_session_steps_left(const LevSession *s);
/* The run summary so far (the JSON object of `run --summary`, docs/design.md,
 * "Run summary JSON": y statistics over every sample, contacts and
 * saturation, a trace; "control" null, since the caller is the controller),
 * as a malloc'd string for lev_session_free; NULL when out of memory.  After
 * a failure: verdict "error" with the message. */
LEV_API char *lev_session_summary_json(const LevSession *s);
LEV_API void lev_session_free(void *p);

/* Save the whole state (the simulator's: lev_state_save, levitator/sim.h;
 * the held voltage; the summary's statistics so far) into buf of
 * lev_session_state_size bytes, and load it back into a session of the
 * same scene: stepping on from it gives the same numbers, bit for bit.
 * Native layout (same build only).  0, or -1 with err (a failed session has
 * no state: 0 bytes, save refused; load into it works). */
LEV_API size_t lev_session_state_size(const LevSession *s);
LEV_API int lev_session_save(const LevSession *s, void *buf, size_t size, char *err,
                             size_t err_size);
LEV_API int lev_session_load(LevSession *s, const void *buf, size_t size, char *err,
                             size_t err_size);
/* ---- on par with the CLI (the Python package's Simulation) ----------------
 * Holding NaN as the voltage lets the scene's own input drive the step (its
 * open-loop input, or its built-in PID/LQR, which sees every step either
 * way and so can take over at any time; a plugin's or external process's
 * scene refuses NaN).  Every sample also carries what a controller would
 * see: the reading of the scene's sensor (noise, quantization, delay,
 * range, as the CLI's controllers get it) and the set-point of the scene's
 * schedule (input.setpoints; initial.y without one); the summary scores the
 * schedule's steps as `run --summary` does ("control"). */

/* Back to t = 0 with the scene's seed replaced (has_seed) and, where
 * initial is not NULL, its initial height (m), speed (m/s) and fan speed
 * (rad/s; the motor current then that speed's steady state b w / k), NaN
 * for the scene's own (lev_session_reset goes back to the scene's).  0, or -1 with err
 * (a height outside the tube's travel, a negative fan speed). */
LEV_API int lev_session_reset_with(LevSession *s, int has_seed, uint64_t seed,
                                   const double initial[3], LevObs *out, char *err,
                                   size_t err_size);
/* Hold volts (NaN: the scene's input) for up to n steps, stopping early at
 * the end of the run or a blow-up; the observation (lev_session_obs) is
 * that of the last step.  Returns the steps taken (lev_session_status and
 * lev_session_error say why fewer). */
LEV_API long lev_session_step_n(LevSession *s, double volts, long n);
enum { LEV_SESSION_RUNNING = 0, LEV_SESSION_ENDED = 1, LEV_SESSION_FAILED = 2 };
/* RUNNING, ENDED (the scene's duration reached) or FAILED (a blow-up: the
 * message in lev_session_error; reset before stepping again). */
LEV_API int lev_session_status(const LevSession *s);

/* The full state as doubles, in this order (NaN everywhere after a failure): */
enum {
    LEV_ST_T = 0,       /* s */
    LEV_ST_X, LEV_ST_Y, LEV_ST_Z,      /* m: centre's x, lowest point's height, centre's z */
    LEV_ST_VX, LEV_ST_VY, LEV_ST_VZ,   /* m/s */
    LEV_ST_WX, LEV_ST_WY, LEV_ST_WZ,   /* rad/s, the sphere's spin (world frame) */
    LEV_ST_OMEGA,       /* rad/s, fan */
    LEV_ST_I_A,         /* A */
    LEV_ST_V,           /* V, applied over the last step (0 at t = 0) */
    LEV_ST_Y_MEAS,      /* m, the sensor's reading (NaN before its first reading gets through) */
    LEV_ST_SETPOINT,    /* m */
    LEV_ST_CONTACTS,    /* bits: 1 grille, 2 wall, 4 cap (as a double) */
    LEV_ST_SAT_VOLTAGE, /* 1: the command was outside [0, v_max] */
    LEV_ST_SAT_CURRENT, /* 1: the current limit changed the voltage */
    LEV_SESSION_STATE_DIM
};
LEV_API void lev_session_state(const LevSession *s, double out[LEV_SESSION_STATE_DIM]);

/* The scene's facts (read-only) and its linear model at hover (the
 * Jacobian analyze prints: x = [i_a, omega, y, vy] about hover, inputs
 * [voltage, gravity], output y). */
typedef struct LevSessionFacts {
    double dt, duration;                         /* s */
    double v_max, i_max;                         /* V, A (0: no limit) */
    double hover_voltage, hover_omega, hover_current;   /* V, rad/s, A */
    double tube_length, tube_radius;             /* m */
    double sphere_radius, sphere_mass;           /* m, kg */
    double travel;                               /* m, highest reachable height */
    long steps;                                  /* of the whole run */
    double A[4][4], B[4][2], C[4], D[2];
} LevSessionFacts;
LEV_API int lev_session_facts(const LevSession *s, LevSessionFacts *out);

/* Draw the current state with the scene's render block (levitator-render.so,
 * loaded on first use as the CLI does): RGBA8, top row first, *w x *h,
 * valid until the next render or close.  0, or -1 with the message in
 * lev_session_error. */
LEV_API int lev_session_render(LevSession *s, const uint8_t **rgba, int *w, int *h);

/* ---- many independent sessions stepped in one call (Python's VecSimulation)
 * n sessions of one scene; session i is seeded lev_vec_seed(seed, i, episode)
 * at each of its resets (episode 0, 1, ...), so that one seed gives
 * reproducible, different runs.  Observations are LEV_SESSION_STATE_DIM
 * doubles per session, row-major (n x DIM), written into the caller's array.
 * Not thread-safe per instance (the binding serialises). */
typedef struct LevVec LevVec;
LEV_API uint64_t lev_vec_seed(uint64_t seed, uint64_t index, uint64_t episode);
LEV_API LevVec *lev_vec_open(const char *scene, const char *const *sets, int n_sets, int n,
                             uint64_t seed, char *err, size_t err_size);
LEV_API int lev_vec_size(const LevVec *v);
LEV_API LevSession *lev_vec_session(LevVec *v, int i);
/* Reset session i (all when i < 0) with the seed of its next episode and
 * initial as in lev_session_reset_with, 3 per session reset (NULL: the
 * scene's); obs (NULL: none) receives the reset sessions' states, DIM each.
 * 0, or -1 with err. */
LEV_API int lev_vec_reset(LevVec *v, int i, const double *initial, double *obs, char *err,
                          size_t err_size);
/* Reseed every session from one new seed (episodes restart at 0). */
LEV_API void lev_vec_reseed(LevVec *v, uint64_t seed);
/* Step every session n_steps times holding volts[i] (NaN: the scene's
 * input), except those reset instead: reset[i] != 0 (reset may be NULL),
 * and with autoreset those ENDED or FAILED when the call began (Gymnasium
 * 1.x's "next step" autoreset), from initial[3 i .. 3 i + 2] as in
 * lev_session_reset_with (initial NULL: the scene's).  status[i]: LEV_SESSION_RUNNING, _ENDED,
 * _FAILED after the call, or LEV_VEC_RESET for a session reset by it.
 * obs: n x DIM.  Returns the number of sessions not RUNNING. */
enum { LEV_VEC_RESET = 3 };
LEV_API int lev_vec_step(LevVec *v, const double *volts, long n_steps, const uint8_t *reset,
                         const double *initial, int autoreset, double *obs, uint8_t *status);
LEV_API const char *lev_vec_error(const LevVec *v, int i);
LEV_API void lev_vec_close(LevVec *v);
LEV_API void lev_session_close(LevSession *s);

#endif
