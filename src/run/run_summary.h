/* The run summary (docs/design.md, Interface contract): the numbers of one
 * run gathered from the observers that also write the CSV and the events,
 * and the JSON object written by `run --summary`, `test --summary` and each
 * sweep case.
 *
 * y statistics are over every step sample (t = 0 and after each step, not
 * the CSV's decimated rows); contact and saturation times and counts are the
 * events' (run/run_events.h); the control segments are the streaming step
 * metrics of levitator/control.h, one per setpoint of the schedule. */
#ifndef LEV_RUN_SUMMARY_H
#define LEV_RUN_SUMMARY_H

#include "levitator/control.h"
#include "run/run_events.h"

#include <stdio.h>

#define LEV_TRACE_POINTS 200

/* y statistics and the trace, an observer over every sample. */
typedef struct LevSumStats {
    long n;
    double y_min, y_max, y_sum, y_final;   /* m */
    long total;                            /* samples expected: lev_run_steps + 1 */
    int n_trace;
    long next;                             /* sample index of the next trace point */
    long seen;
    double t[LEV_TRACE_POINTS], y[LEV_TRACE_POINTS], v[LEV_TRACE_POINTS],
           sp[LEV_TRACE_POINTS];
    bool closed_loop;
    /* input.type log with y: the simulated height at the log's instants
     * (linear between step samples) against the measured one */
    const LevPair *meas;  int n_meas, k_meas;
    double prev_t, prev_y;                 /* s, m: the sample before */
    double e2, ym, ym2;                    /* sums: (y - yhat)^2, y, y^2 (m^2, m, m^2) */
    long n_cmp;
} LevSumStats;

void lev_sumstats_init(LevSumStats *s, const LevModel *m);
int  lev_sumstats_observe(void *ctx, const LevSample *s, char *err, size_t err_size);

/* One expectation's outcome, as the summary lists it. */
typedef struct LevSumExpect {
    const char *text;
    bool ok;
    double value;          /* NaN: undefined (the expectation then fails) */
} LevSumExpect;

/* Sweep-case fields (written only when is_case). */
typedef struct LevSumCase {
    bool is_case;
    long index;
    int n_params;
    const char *const *param_key;
    const char *const *param_text; /* YAML scalars as written: a number or a string */
    bool has_seed;
    unsigned long long seed;
    const char *csv, *events, *snapshot, *video;   /* file names in the case folder, or NULL */
} LevSumCase;

/* Everything one summary holds. */
typedef struct LevSummary {
    const char *scene;
    const char *verdict;       /* "pass", "fail", "error" */
    const char *error;         /* NULL unless verdict is "error" */
    int exit;
    bool ran;                  /* false: the scene did not load; only the head is written */
    long steps;
    double simulated_time, wall_time;   /* s */
    const LevSumStats *stats;
    const LevEventLog *ev;
    const LevcMetrics *metrics;         /* NULL in open loop */
    const LevModel *m;
    const LevSumExpect *expect;
    int n_expect;
    LevSumCase c;
} LevSummary;

/* The value at a numeric key path of the summary ("y.max", "contact.cap.count",
 * "control.0.overshoot"), NaN when undefined.  *known false when the path
 * names no number of the summary. */
double lev_summary_metric(const LevSummary *s, const char *path, bool *known);
/* Whether path names a number of m's summary; else err says why. */
bool lev_summary_metric_valid(const LevModel *m, const char *path, char *err, size_t err_size);

/* The JSON object, keys in the contract's order. */
void lev_summary_json(FILE *f, const LevSummary *s);
/* Written atomically to path ("-": stdout).  0, or -1 with err. */
int  lev_summary_write(const char *path, const LevSummary *s, char *err, size_t err_size);

#endif
