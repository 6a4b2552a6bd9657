/* levitator — fitting a scene to measured logs (`levitator fit`;
 * docs/design.md, "Fitting a scene to a measured log").  Prefix: lev_fit_
 *
 * Output error over the whole record: each log's input is replayed (held over
 * each sample, shifted by the delay and averaged over each simulation step, so
 * the residuals are continuous in the delay), the simulated height is
 * compared with the measured one at the sample instants, and the sum of the
 * squared differences (m^2) over every row of every log is minimised by GSL's
 * gsl_multifit_nlinear (trust region, Levenberg-Marquardt steps) with a
 * Jacobian by forward differences of whole simulations.  Bounds by a smooth
 * transform: p = lo + (hi - lo) (1 + sin theta) / 2 (MINUIT's); unbounded keys
 * p = p_ref + scale theta.  Layer: cli -> fit -> batch -> run. */
#ifndef LEV_FIT_FIT_H
#define LEV_FIT_FIT_H

#include "run/run.h"
#include "scene/scene_log.h"

#include <stdbool.h>
#include <stdint.h>

typedef enum LevFitKind {
    LEV_FIT_SCENE = 0,   /* any numeric scene key, set with an override */
    LEV_FIT_U_OFFSET,    /* log.u_offset: input offset, the log's unit (added to the descriptor's) */
    LEV_FIT_U_GAIN,      /* log.u_gain: input gain (times the descriptor's) */
    LEV_FIT_Y_OFFSET,    /* log.y_offset: m, added to the measured height */
    LEV_FIT_DELAY        /* log.delay: s, transport delay of the input (added to the descriptor's) */
} LevFitKind;

typedef struct LevFitParam {
    char key[96];
    LevFitKind kind;
    bool bounded;
    double lo, hi;       /* bounds (bounded) */
    double start;        /* the first start (the scene's value, or the log term's neutral value) */
    double scale;        /* unbounded: p = start + scale theta */
    /* results */
    double value, stderr_, start_used;
} LevFitParam;

/* The log terms applied to every log (beyond what its descriptor says). */
typedef struct LevFitTerms {
    double u_offset, u_gain, y_offset, delay;
} LevFitTerms;

typedef struct LevFitSpec {
    const char *scene;              /* the scene file */
    const char *const *fixed;       /* overrides applied before the fitted keys ("a.b=1.5") */
    int n_fixed;
    LevFitParam *par;
    int n_par;
    const LevLog *const *logs;
    int n_logs;
    LevFitTerms terms;              /* the log terms not fitted */
    LevPlantKind plant;             /* LEV_PLANT_1D or LEV_PLANT_NONLINEAR */
    int starts;                     /* >= 1 */
    int jobs;                       /* >= 1 */
    uint64_t seed;
    int max_iter;                   /* 0: 100 */
} LevFitSpec;

typedef struct LevFitResult {
    bool converged;
    int iterations;                 /* of the best start */
    long evaluations;               /* simulations of every start (each log counts one) */
    int best_start;
    double cost;                    /* m^2, sum of squared residuals at the optimum */
    int n_res;                      /* residuals (rows of every log) */
    double *corr;                   /* n_par x n_par correlation matrix (malloc'd) */
    double wall_s;
} LevFitResult;

/* Check the keys (each loads once with the scene), then fit.  Fills every
 * par[i].value and .stderr_ (NaN when the Jacobian is singular) and *res.
 * Returns 0, or -1 with err (bad input: a key the scene refuses, a log
 * without y).  lev_fit_result_free releases res. */
int lev_fit_run(LevFitSpec *s, LevFitResult *res, char *err, size_t err_size);
void lev_fit_result_free(LevFitResult *res);

/* Fill par[i].start with the scene's value of each key (the neutral value of
 * the log terms), or -1 with err for a key that is not a numeric scene key. */
int lev_fit_prepare(LevFitSpec *s, char *err, size_t err_size);

/* Simulate log li with the values p[n_par] on plant: yhat[log->n] (m).
 * Returns 0, or -1 with err (a scene the values make invalid, a blow-up). */
int lev_fit_simulate(const LevFitSpec *s, const double *p, int li, LevPlantKind plant,
                     double *yhat, char *err, size_t err_size);

/* MATLAB compare's NRMSE fit, %: 100 (1 - ||y - yhat|| / ||y - mean(y)||). */
double lev_fit_percent(const double *y, const double *yhat, int n);
/* mm, the root mean square of y - yhat (m). */
double lev_fit_rmse_mm(const double *y, const double *yhat, int n);

/* The measured height of log li with the log terms of p (m, y + y_offset). */
double lev_fit_measured(const LevFitSpec *s, const double *p, int li, int k);

#endif
