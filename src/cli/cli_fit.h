/* levitator fit, what its three files share (private to src/cli):
 *   cli_fit.c         the options, the logs, the fit, the re-simulation and
 *                     the re-estimation, the outputs committed (lev_cli_fit);
 *   cli_fit_scene.c   the calibrated scene (--out);
 *   cli_fit_report.c  the text report, the JSON (--json), the figure (--plot).
 * cli_fit.c calls the other two; they call neither it nor each other. */
#ifndef LEV_CLI_FIT_H
#define LEV_CLI_FIT_H

#include "fit/fit.h"
#include "util/util_outfile.h"

#include <stdbool.h>
#include <stdio.h>

#define FIT_MAX_LOGS 32   /* --log, and --validate, each */
#define FIT_MAX_KEYS 32   /* --fit, --bounds */
#define FIT_MAX_SETS 64   /* --set */
#define FIT_RIDGE 0.99    /* |correlation| above which two values are a ridge */

/* One log's numbers for a plant: fit %, RMSE, and its simulated heights. */
typedef struct LogFit {
    double fit, rmse;
    double *yhat;       /* log->n, m */
    double *ymeas;      /* log->n, m (with the log terms) */
    bool ok;
    char err[256];
} LogFit;

/* The command line of levitator fit (lev_cli_fit). */
typedef struct FitArgs {
    const char *scene, *json, *outp, *plot;
    const char *logs_p[FIT_MAX_LOGS], *val_p[FIT_MAX_LOGS], *sets[FIT_MAX_SETS];
    char *keys_arg;
    const char *bounds[FIT_MAX_KEYS];
    int n_logs, n_val, n_sets, n_bounds, starts, jobs, max_iter;
    unsigned long long seed;
    LevPlantKind plant;
} FitArgs;

/* The plant's name in the reports: "1d" or "3d". */
static inline const char *fit_plant_name(LevPlantKind k)
{
    return k == LEV_PLANT_1D ? "1d" : "3d";
}

/* The logs: lp[0 .. n_logs) fitted, lp[n_logs .. n_logs + n_val) validated.
 * lf[3 i] is log i on the fitted plant, lf[3 i + 1] on the 3-D model (1-D
 * fits only), lf[3 i + 2] a validation log re-estimated; reest[v] that
 * log's u_offset and initial motor state. */

/* cli_fit_report.c: the ridge warnings (stderr) and the text report (stdout,
 * or stderr when the JSON goes to stdout); wall_3d in s. */
void lev_cli_fit_text_report(const FitArgs *o, const LevFitParam *par, int n_par,
                             const LevFitResult *res, const LevLog *const *lp, const LogFit *lf,
                             double reest[][2], double wall_3d);
/* cli_fit_report.c: the JSON report into f. */
void lev_cli_fit_json_report(FILE *f, const FitArgs *o, const LevFitParam *par, int n_par,
                             const LevFitResult *res, const LevLog *const *lp, const LogFit *lf,
                             double wall_3d);
/* cli_fit_report.c: the figure (--plot FILE) of at most four logs.  0, or -1
 * with the message printed. */
int lev_cli_fit_write_plot(const char *plot, const LevFitSpec *spec, const FitArgs *o,
                           const LevLog *const *lp, LogFit *lf);
/* cli_fit_scene.c: the calibrated scene into the open output *of, closed and
 * loaded back.  0, or -1 with the message printed (*of_open false once
 * closed). */
int lev_cli_fit_write_calibrated(const LevFitSpec *spec, const LevFitResult *res,
                                 const FitArgs *o, LevOutFile *of, bool *of_open);

#endif
