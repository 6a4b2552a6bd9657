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
                                     char *err,
                                     size_t err_size);
/* Back to t = 0 (a fresh state of the same model).  0, or -1 with err. */
LEV_API int lev_session_reset(LevSession *s, LevObs *out, char *err, size_t err_size);
/* Hold volts (V) for one step of dt.  0 with *out at the new time; -1 with
 * err on a blow-up (the session must be reset) or when the run's duration
 * has been reached ("step after the end of the run"). */
LEV_API int lev_session_step(LevSession *s, double volts, LevObs *out, char *err, size_t err_size);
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
LEV_API void lev_session_close(LevSession *s);

#endif
