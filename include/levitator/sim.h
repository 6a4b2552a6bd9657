/* levitator — the simulation: ODE world, motor, forces, contacts.  Prefix: lev_
 *
 * The simulator knows nothing of who drives it: an open-loop input comes from
 * the model (input.type constant, steps, pulse, ...), a closed loop from a
 * controller handed in through LevSimController (the built-in PID and LQR,
 * a C plugin, an external process: see src/run/run_control.c).
 *
 * Usage:
 *     LevState *s = lev_state_create(&model, err, sizeof err);   // + the model's controller
 *     LevSample smp;
 *     lev_sample(&model, s, &smp);                // t = 0
 *     for (long k = 0; k < lev_run_steps(&model); k++) {
 *         if (lev_step(&model, s, err, sizeof err) != 0) break;   // blow-up
 *         lev_sample(&model, s, &smp);
 *     }
 *     lev_state_destroy(s);
 */
#ifndef LEVITATOR_SIM_H
#define LEVITATOR_SIM_H

#include "levitator/export.h"

#include <stddef.h>

#include "levitator/export.h"
#include "levitator/model.h"
#include "levitator/sample.h"

typedef struct LevState LevState;   /* opaque, mutable, owns the ODE world */

/* A controller as the simulator sees it (function pointers + context, like
 * MuJoCo's mjcb_control).  The simulator calls `command` at the start of every
 * physics step, `report` when it describes a sample, and `destroy` (if not
 * NULL) from lev_state_destroy: the state owns ctx once it is created. */
typedef struct LevSimController {
    void *ctx;
    /* The command (V, before saturation: the simulator clamps it) for the step
     * that starts at t (s), from the true state truth = [i_a (A), omega (rad/s),
     * y (m), vy (m/s)] (the controller's sensor model adds the rest) and the
     * voltage applied over the step that just ended (V; 0 at t = 0).  Returns 0,
     * or -1 with err filled: the run stops as a runtime failure. */
    int (*command)(void *ctx, const LevModel *m, double t, const double truth[4],
                   double v_prev, double *v_cmd, char *err, size_t err_size);
    /* Fill the closed-loop fields of a sample (setpoint, y_meas, u, xhat). */
    void (*report)(const void *ctx, LevSample *out);
    void (*destroy)(void *ctx);
} LevSimController;

/* Create the world at t = 0 from the model's initial state, driven by ctrl
 * (NULL: the model's open-loop input).  The state takes ownership of ctrl's
 * context, also when creation fails.  Returns NULL and fills err on failure
 * (bad model for the simulator, or a controller that fails at t = 0).  The
 * model must outlive the state. */
LEV_API LevState *lev_sim_create(const LevModel *m, const LevSimController *ctrl, char *err,
                                 size_t err_size);

/* lev_sim_create with the controller the model's input names (none for the
 * open-loop inputs; the built-in PID/LQR, a plugin or an external process for
 * the closed-loop ones).  Defined in the run layer, which knows the
 * controllers (src/run/run_control.c). */
LEV_API LevState *lev_state_create(const LevModel *m, char *err, size_t err_size);
LEV_API void lev_state_destroy(LevState *s);

/* Advance one step of m->dt.  Returns 0, or -1 with err filled ("t = ...:
 * state ...") when the state is no longer finite or runs away, or
 * LEV_STEP_CONTROLLER_FAILED with the controller's message when it fails
 * (the state is then whole at the step's end: outputs may keep it). */
#define LEV_STEP_CONTROLLER_FAILED (-2)
LEV_API int lev_step(const LevModel *m, LevState *s, char *err, size_t err_size);

/* Advance one step of h (s), 0 < h <= m->dt: a full step (h = dt) is
 * lev_step's; a shortened one takes the same physics at h (the motor advanced
 * exactly over h, forces and contacts at h) and leaves the state ready for
 * full steps again (for an importer that shortens a communication step, the
 * FMU: src/fmu).  The voltage held over it is the one chosen when the last
 * step ended.  Returns as lev_step. */
LEV_API int lev_step_h(const LevModel *m, LevState *s, double h, char *err, size_t err_size);

/* Hold an external vertical force f_y (N, + up) on the sphere from the next
 * step on, until set again (0 at creation). */
LEV_API void lev_sim_set_force(LevState *s, double f_y);

/* Ask the controller again for the voltage of the step that starts now
 * (normally chosen when the last step ended): for a caller whose controller
 * has changed its mind since, e.g. a binding that holds the voltage it was
 * given (levitator/session.h).  0, or LEV_STEP_CONTROLLER_FAILED with err. */
LEV_API int lev_sim_recommand(const LevModel *m, LevState *s, char *err, size_t err_size);

/* Describe the current state (after the last step, or t = 0). */
LEV_API void lev_sample(const LevModel *m, const LevState *s, LevSample *out);

/* Saving and restoring a state (rollback, copies; an FMU's
 * fmi2GetFMUstate, Python's copy.deepcopy and pickle):
 *     size_t n = lev_state_size(s);
 *     void *buf = malloc(n);
 *     lev_state_save(s, buf, n, err, sizeof err);     // now
 *     ... steps ...
 *     lev_state_load(s, buf, n, err, sizeof err);     // back to then
 * The blob holds everything that changes while a run goes on: time, the
 * motor [i_a, omega] and the held voltage, the saturation flags, ODE's body
 * (position, velocity, quaternion, angular velocity), the contacts carried
 * into the next step (pending bounces, speculative arrivals), the
 * disturbance and its random generator, and the controller's state.  Native
 * layout, for the same build of the library; it must be loaded into a state
 * of the same model (dt and controller are checked).  Stepping on from a
 * loaded state gives the same numbers as stepping on from the saved one,
 * bit for bit (tests/sim/test_state_save.c).  The controller's state is
 * saved when it says how (LevSimControllerState; the built-in PID and LQR do,
 * lev_state_create sets it); a state driven by a controller that does not
 * (a plugin, an external process) refuses to save. */
typedef struct LevSimControllerState {
    size_t (*size)(const void *ctx);                        /* bytes; 0: stateless */
    void (*save)(const void *ctx, void *buf);               /* size() bytes into buf */
    int (*load)(void *ctx, const void *buf, size_t size);   /* 0, or -1: not its state */
} LevSimControllerState;
/* How to save the context of the state's controller (ops copied; NULL: none). */
LEV_API void lev_sim_set_controller_state(LevState *s, const LevSimControllerState *ops);
/* Bytes of a saved state. */
LEV_API size_t lev_state_size(const LevState *s);
/* Write the state into buf (size >= lev_state_size).  0, or -1 with err. */
LEV_API int lev_state_save(const LevState *s, void *buf, size_t size, char *err,
                           size_t err_size);
/* Restore a state saved from a state of the same model.  0, or -1 with err
 * (not a saved state, another scene or controller); the state is unchanged
 * on failure. */
LEV_API int lev_state_load(LevState *s, const void *buf, size_t size, char *err,
                           size_t err_size);

LEV_API double lev_time(const LevState *s);   /* s: full steps times dt, plus the shortened steps */
LEV_API long   lev_step_count(const LevState *s);   /* full steps */
/* V, the voltage held over the step that starts now (lev_sample's v, cheaper). */
LEV_API double lev_held_voltage(const LevState *s);
/* Step s in the working memory of `from` (ODE's dWorldUseSharedWorkingMemory):
 * for many states stepped one after another in one thread (levitator/session.h's
 * LevVec), so that they share one cache-warm arena.  Before s's first step; never
 * for states stepped concurrently.  0, or -1 (out of memory). */
LEV_API int lev_sim_share_memory(LevState *s, const LevState *from);

#endif
