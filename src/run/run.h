/* levitator — the run layer: one fixed-step loop over a plant, with observers
 * (CSV, events, metrics, recorder, summary).  Observers see the sample at
 * t = 0 and after every step; they are not part of the physics.
 *
 * A plant is whatever advances the levitator by one dt and describes its
 * state as a LevSample: the 3-D ODE model (levitator/sim.h), the correct
 * linearization at hover, or the paper's linear model (levitator/analysis.h).
 * Every plant runs the same number of steps, lev_run_steps(m). */
#ifndef LEV_RUN_H
#define LEV_RUN_H

#include "levitator/sim.h"
#include "util/util_clock.h"

typedef struct LevObserver {
    void *ctx;
    /* Returns 0, or -1 with err filled to stop the run (runtime failure). */
    int (*observe)(void *ctx, const LevSample *s, char *err, size_t err_size);
} LevObserver;

typedef struct LevRunResult {
    double t_end;          /* s, simulated time reached */
    long   steps;
    double wall_s;         /* s, wall-clock time of the loop */
    bool   interrupted;    /* stopped by *stop_flag */
    bool   controller_failed; /* stopped by the controller (LEV_STEP_CONTROLLER_FAILED) */
} LevRunResult;

typedef enum LevPlantKind {
    LEV_PLANT_NONLINEAR = 0,   /* the 3-D ODE model */
    LEV_PLANT_LINEAR,          /* the correct Jacobian at hover */
    LEV_PLANT_PAPER_LINEAR,    /* the paper's model (eq. 28) as printed: affine, absolute states */
    LEV_PLANT_PAPER_DEVIATION, /* the paper's model (eq. 28) in deviations from the correct hover
                                * point (i*, omega*, v*), its constant dropped: as the paper's
                                * Figs. 9-10 were evidently simulated */
    LEV_PLANT_1D,              /* the nonlinear vertical model without ODE (run_plant1d.c) */
} LevPlantKind;

typedef struct LevPlant {
    void *ctx;
    /* Advance one step of m->dt: 0, or -1 with err (blow-up, controller failure). */
    int  (*step)(const LevModel *m, void *ctx, char *err, size_t err_size);
    void (*sample)(const LevModel *m, const void *ctx, LevSample *out);
    long (*steps_done)(const void *ctx);
    void (*destroy)(void *ctx);
} LevPlant;

/* The plant of kind for m (with the model's controller for the nonlinear
 * one).  Returns 0, or -1 with err: what the plant refuses (a controller that
 * cannot be designed, a motor that cannot be discretized, a closed loop on a
 * linear model) is a bad scene.  lev_plant_destroy frees it. */
int  lev_plant_create(const LevModel *m, LevPlantKind kind, LevPlant *out, char *err,
                      size_t err_size);
/* A nonlinear plant around a state the caller created; the plant owns it. */
void lev_plant_from_state(LevState *s, LevPlant *out);
void lev_plant_destroy(LevPlant *p);

/* Run the plant from its current step to lev_run_steps(m).  `stop_flag`, if
 * not NULL, is polled every step (for signal handlers).  Returns 0, or -1
 * with err filled (blow-up or an observer failure); *res is filled in every
 * case. */
int lev_run_plant(const LevModel *m, LevPlant *p, const LevObserver *obs, int n_obs,
                  volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size);

/* Shorthands: a run of the 3-D model from a fresh state (lev_run), from a
 * state the caller owns (lev_run_state), and of a linear model (paper != 0:
 * the paper's eq. 28 variant, else the correct Jacobian; open-loop inputs
 * only, y stopped inelastically at the grille and the cap). */
int lev_run(const LevModel *m, const LevObserver *obs, int n_obs, volatile int *stop_flag,
            LevRunResult *res, char *err, size_t err_size);
int lev_run_state(const LevModel *m, LevState *s, const LevObserver *obs, int n_obs,
                  volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size);
int lev_run_linear(const LevModel *m, int paper, const LevObserver *obs, int n_obs,
                   volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size);

/* The controller the model's input names, behind the simulator's interface:
 * out->command == NULL for the open-loop inputs.  0, or -1 with err (a
 * design that fails).  The caller hands *out to lev_sim_create, which takes
 * ownership. */
int lev_controller_for(const LevModel *m, LevSimController *out, char *err, size_t err_size);

/* The linear plants (src/run/run_linear.c); paper: 0 the correct Jacobian, 1 the
 * paper's model as printed, 2 the paper's model in deviations from hover. */
int lev_plant_linear(const LevModel *m, int paper, LevPlant *out, char *err, size_t err_size);

/* The 1-D nonlinear plant (src/run/run_plant1d.c): the ball on the axis with
 * the scene's motor, air law, saturation and contacts at the grille and the
 * cap, no ODE; open-loop inputs only.  0, or -1 with err. */
int lev_plant_1d(const LevModel *m, LevPlant *out, char *err, size_t err_size);

/* For the vector of sessions (src/run/run_vec.c; levitator/session.h):
 * lev_session_step_n without refreshing the session's observation, and a
 * session that keeps no summary statistics (faster per step). */
typedef struct LevSession LevSession;
long lev_session_advance(LevSession *s, double volts, long n);
void lev_session_set_quiet(LevSession *s, bool quiet);
/* lev_sim_share_memory of their states (after a reset, before a step). */
int lev_session_share_memory(LevSession *s, const LevSession *from);

#endif
