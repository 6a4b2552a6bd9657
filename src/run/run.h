/* The fixed-step run loop with observers (CSV, events, recorder, ...).
 * Observers see the sample at t = 0 and after every step; they are not part of
 * the physics. */
#ifndef LEV_RUN_H
#define LEV_RUN_H

#include "levitator/sim.h"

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
} LevRunResult;

/* Run the model for m->duration. `stop_flag`, if not NULL, is polled every step
 * (for signal handlers). Returns 0, or -1 with err filled (blow-up or an
 * observer failure); *res is filled in every case. */
int lev_run(const LevModel *m, const LevObserver *obs, int n_obs, volatile int *stop_flag,
            LevRunResult *res, char *err, size_t err_size);

/* The same loop for the linearized models (paper != 0: the paper's eq. 28 variant,
 * else the correct Jacobian at hover; see levitator/analysis.h for the mapping to
 * absolute values).  Open-loop inputs only; y is stopped at the grille and the cap
 * (inelastic), the sphere stays on the axis.  Same return convention as lev_run. */
int lev_run_linear(const LevModel *m, int paper, const LevObserver *obs, int n_obs,
                   volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size);

/* The same loop on a state the caller created (and still owns), from its
 * current step: a caller that must know the model runs before it opens any
 * output creates the state first. */
int lev_run_state(const LevModel *m, LevState *s, const LevObserver *obs, int n_obs,
                  volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size);

double lev_wall_seconds(void);

/* Steps of a run of m: the last sample is at the largest n dt <= duration. */
long lev_run_steps(const LevModel *m);

#endif
