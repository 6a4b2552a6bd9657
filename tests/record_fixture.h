/* Scenes simulated through the recorder in the render tests, as `levitator
 * run SCENE --snapshot T=FILE.png` (or --frames DIR) does: the recorder as
 * the run's observer, made before the run and finished after it, and the
 * sample a snapshot at T is taken of (the recorder's rule: the first sample
 * with t >= T - dt / 2).  The tests check the pictures against their own
 * numbers; this only drives the code under test. */
#ifndef LEV_TEST_RECORD_FIXTURE_H
#define LEV_TEST_RECORD_FIXTURE_H

#include "levitator/render.h"
#include "run/run.h"

#include <stdbool.h>

typedef struct Capture {
    LevrRecorder *rec;        /* NULL: the samples only */
    double t_snap, half_dt;   /* s */
    int have;
    LevSample s;              /* the sample the snapshot was taken of */
} Capture;

static inline int capture_observe(void *ctx, const LevSample *s, char *err, size_t n)
{
    Capture *c = ctx;
    /* the recorder's rule: the first sample with t >= T - dt / 2 */
    if (!c->have && s->t >= c->t_snap - c->half_dt) {
        c->s = *s;
        c->have = 1;
    }
    return c->rec ? levr_recorder_observe(c->rec, s, err, n) : 0;
}

/* Run m with the one observer obs, which feeds *rec: the recorder made from
 * o before the run, finished and destroyed after it (*rec is NULL again on
 * return).  0, or -1 with err filled. */
static inline int record_run(const LevModel *m, const LevrRecordOptions *o, LevrRecorder **rec,
                             LevObserver obs, char *err, size_t n)
{
    bool usage = false;
    *rec = levr_recorder_create(m, o, &usage, err, n);
    if (!*rec)
        return -1;
    LevRunResult res;
    int rc = 0;
    if (lev_run(m, &obs, 1, NULL, &res, err, n) != 0 || levr_recorder_finish(*rec, err, n) != 0)
        rc = -1;
    levr_recorder_destroy(*rec);
    *rec = NULL;
    return rc;
}

/* Run m (its duration past t) with one snapshot at t (s) written to png;
 * c receives the sample the snapshot was taken of (c->have).  0, or -1 with
 * err filled. */
static inline int record_snapshot(const LevModel *m, double t, const char *png, Capture *c,
                                  char *err, size_t n)
{
    const char *paths[] = {png};
    LevrRecordOptions o = {.n_snapshots = 1, .snapshot_t = &t, .snapshot_path = paths,
                           .quiet = true};
    *c = (Capture){.t_snap = t, .half_dt = 0.5 * m->dt};
    return record_run(m, &o, &c->rec, (LevObserver){c, capture_observe}, err, n);
}

#endif
