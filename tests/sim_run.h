/* Running the simulator in the physics tests of the presets: a model of a
 * preset, and a run from a fresh state that hands every sample (t = 0 and
 * after each of lev_run_steps(m) steps) to a callback.  The tests compute
 * their expected numbers themselves (their own equations, their own
 * reference integrator); this only drives the code under test and compares.
 * Include after <cmocka.h>. */
#ifndef LEV_TEST_SIM_RUN_H
#define LEV_TEST_SIM_RUN_H

#include "levitator/model.h"
#include "levitator/sim.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>

typedef void (*SampleFn)(const LevSample *s, void *ctx);

/* Run m; call fn(sample, ctx) at t = 0 and after each step.  A state that
 * cannot be made or a step that fails fails the test with its message. */
static inline void run(const LevModel *m, SampleFn fn, void *ctx)
{
    char err[512];
    LevState *st = lev_state_create(m, err, sizeof err);
    if (!st)
        fail_msg("%s", err);
    LevSample smp;
    lev_sample(m, st, &smp);
    fn(&smp, ctx);
    long n = lev_run_steps(m);
    for (long k = 0; k < n; k++) {
        if (lev_step(m, st, err, sizeof err) != 0)
            fail_msg("%s", err);
        lev_sample(m, st, &smp);
        fn(&smp, ctx);
    }
    lev_state_destroy(st);
}

/* The default model with a preset's parameters (params, e.g.
 * lev_params_floatshield) and its name. */
static inline void preset_model(LevModel *m, void (*params)(LevParams *), const char *name)
{
    lev_model_default(m);
    params(&m->p);
    snprintf(m->preset, sizeof m->preset, "%s", name);
}

/* A hover that should stay put: the largest |y - y0| (m) over the run and
 * every contact seen (fn of run, ctx a HoverCtx with y0 set). */
typedef struct { double y0, worst; unsigned contacts; } HoverCtx;
static inline void hover_fn(const LevSample *s, void *c)
{
    HoverCtx *h = c;
    h->worst = fmax(h->worst, fabs(s->y - h->y0));
    h->contacts |= s->contacts;
}

/* A reference solution followed along a run (the accuracy tests): the
 * test's own GSL odeiv2 driver d on its own 1-D equations, state x (the
 * caller's array, the height at x[iy], m), advanced to each sample's time.
 * It keeps the largest |y - x[iy]| (m), the range of the run's y (m) and
 * every contact the run had. */
typedef struct RefFollow {
    gsl_odeiv2_driver *d;
    double *x;
    int iy;
    double t;                     /* s, the reference's time */
    double worst, y_min, y_max;   /* m */
    unsigned contacts;
} RefFollow;

static inline void ref_follow_init(RefFollow *r, gsl_odeiv2_driver *d, double *x, int iy)
{
    *r = (RefFollow){.d = d, .x = x, .iy = iy, .y_min = 1e9, .y_max = -1e9};
}

/* fn of run for a sample: the reference starts at the sample of t = 0 */
static inline void ref_follow(RefFollow *r, const LevSample *s)
{
    if (s->t > 0) {
        int rc = gsl_odeiv2_driver_apply(r->d, &r->t, s->t, r->x);
        assert_int_equal(rc, GSL_SUCCESS);
    }
    r->worst = fmax(r->worst, fabs(s->y - r->x[r->iy]));
    r->contacts |= s->contacts;
    r->y_min = fmin(r->y_min, s->y);
    r->y_max = fmax(r->y_max, s->y);
}

#endif
