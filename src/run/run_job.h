/* levitator — one job: a loaded model run with a set of requested outputs
 * (CSV, events, summary, video/frames/snapshots through the recorder), the
 * same for `levitator run`, `levitator test` and the sweep workers.
 *
 * The job opens its outputs only after the plant was created (a model the
 * simulator refuses is a bad scene: exit 2, nothing written), commits them
 * all at the end (an interrupted run too: the outputs hold the run up to
 * there) and discards them all on a runtime failure.  The recorder (and so
 * the renderer) is touched only when a video, frames or a snapshot is asked. */
#ifndef LEV_RUN_JOB_H
#define LEV_RUN_JOB_H

#include "run/run.h"
#include "run/run_summary.h"
#include "run/run_verdict.h"   /* LEV_EXIT_* */

#include <signal.h>

typedef struct LevJobSpec {
    LevPlantKind plant;
    const char *csv_path;          /* NULL: none; "-": stdout */
    const char *events_path;       /* NULL: none */
    const char *video_path;        /* NULL: none */
    const char *frames_dir;        /* NULL: none */
    int n_snaps;
    const double *snap_t;          /* s */
    const char *const *snap_path;
    const char *gl;                /* --gl osmesa|egl|auto (NULL: auto) */
    bool quiet;                    /* no stderr summary, no recorder progress */
    volatile int *stop;            /* polled every step; NULL: lev_job_stop */
    const char *summary_path;      /* the run summary JSON; NULL: none; "-": stdout */
    char **summary_text;           /* not NULL: *summary_text = the JSON (malloc'd) */
    const LevSumCase *sweep_case;  /* sweep-case fields of the summary, or NULL */
    bool discard_on_stop;          /* interrupted: discard every output (a sweep case) */
    const char *who;               /* names the run in messages ("sweep: case 3"), or NULL */
    const char *set_origin;        /* where the --set expectations came from
                                    * ("SWEEP:7: set.expect"), NULL: "--set expect" */
} LevJobSpec;

typedef struct LevJobResult {
    int exit;                      /* LEV_EXIT_*, or 128 + signal */
    LevRunResult run;
    char error[1024];              /* the message when exit is 1 or 2 */
    int n_expect, n_failed;        /* expectations, and those that failed */
    char failed[2048];             /* the failing ones' texts, "; " between them */
} LevJobResult;

/* Set by the handler of lev_job_catch_signals. */
extern volatile int lev_job_stop;
extern volatile sig_atomic_t lev_job_signal;

/* SIGINT and SIGTERM set lev_job_stop and lev_job_signal: the running job
 * stops at the current step and exits 128 + signal. */
void lev_job_catch_signals(void);

/* Run m with the outputs of spec.  Messages go to stderr as
 * "levitator: ..." (also kept in res->error).  Returns res->exit. */
int lev_job_run(const LevModel *m, const LevJobSpec *spec, LevJobResult *res);

/* The summary of a case that did not run (a scene that did not load): the
 * head only, verdict "error".  To path and/or *text as in LevJobSpec. */
int lev_job_error_summary(const char *scene, const char *message, int exit,
                          const LevSumCase *sweep_case, const char *path, char **text);

#endif
