/* Expectations: a scene is a test (docs/design.md, Interface contract).
 *
 * The scene's `expect:` is a list of strings, each one of
 *   METRIC OP NUMBER                   METRIC a numeric key path of the run
 *                                      summary (run/run_summary.h)
 *   METRIC over [T0, T1] OP NUMBER     METRIC one of y.min, y.max, y.mean,
 *                                      error.max (max |y - setpoint|),
 *                                      contact.K.time|count|peak_penetration,
 *                                      saturated.K.time|count, over the
 *                                      samples with T0 <= t <= T1 (s)
 *   snapshot T matches FILE.png psnr >= DB
 *                                      the frame at T against a golden image,
 *                                      FILE relative to the scene's folder
 * OP one of <, <=, >, >=, ==, !=.  All are parsed and checked when the scene
 * is loaded (a malformed or unknown one is a scene error: exit 2, FILE:LINE,
 * nothing written); the windows are gathered by one observer with fixed
 * memory per window.  An undefined value (NaN, null in the summary) fails. */
#ifndef LEV_RUN_EXPECT_H
#define LEV_RUN_EXPECT_H

#include "run/run_summary.h"

typedef enum LevExpectKind { LEV_EX_METRIC, LEV_EX_WINDOW, LEV_EX_SNAPSHOT } LevExpectKind;

typedef struct LevExpect {
    const char *text;              /* the string as written (owned by the model) */
    int line;                      /* in the scene, 0 from --set */
    LevExpectKind kind;
    int op;                        /* index into "<", "<=", ">", ">=", "==", "!=" */
    double rhs;
    char metric[96];
    /* window */
    double t0, t1;                 /* s */
    int wmetric, wkind;
    long n;
    double sum, min, max, emax, time, peak;
    long count;
    bool prev_on, first;
    /* snapshot */
    double snap_t;                 /* s */
    char golden[4096];
    char shot[4096];               /* the rendered frame, a temporary file */
    /* a failed snapshot: the frame and the difference (x8) kept beside the
     * golden, GOLDEN_DIR/__diff_output__/NAME-actual.png, -diff.png ("" none) */
    char kept_frame[5300], kept_diff[5300];
    /* outcome */
    bool ok;
    double value;
} LevExpect;

typedef struct LevExpectSet {
    LevExpect *e;
    int n;
    int n_windows, n_snapshots;
    double dt;                     /* s */
} LevExpectSet;

/* Parse m->expect.  0, or -1 with err "FILE:LINE: expect: 'TEXT': what" (or
 * "--set expect: ..." for items given by --set). */
int  lev_expect_parse(const LevModel *m, LevExpectSet *set, char *err, size_t err_size);
void lev_expect_free(LevExpectSet *set);
/* The window observer (only needed when set->n_windows > 0). */
int  lev_expect_observe(void *ctx, const LevSample *s, char *err, size_t err_size);
/* Make temporary files for the snapshot expectations' frames; 0 or -1 with err. */
int  lev_expect_snapshot_files(LevExpectSet *set, char *err, size_t err_size);
/* Evaluate every expectation against the finished run; returns the number
 * that failed.  Removes the snapshot temporaries. */
int  lev_expect_evaluate(LevExpectSet *set, const LevSummary *s);
/* Remove the snapshot temporaries (after a failed run). */
void lev_expect_cleanup(LevExpectSet *set);

#endif
