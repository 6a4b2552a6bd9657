/* The second rig against physics: the hover points of both laws against
 * their closed forms (from PyMoskito's raw numbers, converted here on their
 * own), a pulse on balltube_tud (gap-flow law, PT2 motor) against GSL
 * odeiv2 on the 1-D equations, the PT2 motor's step response in the
 * simulator against its analytic under-damped solution, the two laws
 * sharing a hover point, and the paper's rig under the gap law (the mismatch
 * pair's model) against odeiv2. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/model.h"
#include "levitator/sim.h"
#include "sim_run.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* PyMoskito's TU Dresden values as published (omega in revolutions per second). */
#define PM_T   0.24757155405
#define PM_D   0.733277219979
#define PM_KS  10.0291812304       /* (rev/s) per V */
#define PM_KV  6.28192637773e-05   /* m^3 per rev */
#define PM_KL  2.27269527471e-04   /* kg/m */
#define PM_M   2.8e-3              /* kg */
#define PM_G   9.81
#define PM_R_TUBE (64.4e-3 / 2)    /* m */
#define PM_R_BALL (60e-3 / 2)      /* m */

static void tud_model(LevModel *m)
{
    preset_model(m, lev_params_balltube_tud, "balltube_tud");
}

/* ---- hover points -------------------------------------------------------- */

static void tud_parameters_in_si(void **st)
{
    (void)st;
    LevParams p;
    lev_params_balltube_tud(&p);
    assert_int_equal(p.fan_model, LEV_FAN_GAP_FLOW);
    assert_int_equal(p.motor_model, LEV_MOTOR_PT2);
    assert_true(fabs(p.k_s - 63.015204) < 1e-6);           /* 10.029 rev/s/V x 2 pi */
    assert_true(fabs(p.k_V - 9.997996e-6) < 1e-11);        /* 6.2819e-5 m^3/rev / 2 pi */
    assert_true(fabs(p.T_m - PM_T) < 1e-15 && fabs(p.d_m - PM_D) < 1e-15);
    assert_true(fabs(p.tube_radius - 0.0322) < 1e-15 && fabs(p.radius - 0.030) < 1e-15);
    assert_true(fabs(p.tube_length - 1.5) < 1e-15 && fabs(p.m - PM_M) < 1e-15);
    assert_true(p.v_max == 12.0);
}

static void hover_of_each_law_vs_closed_form(void **st)
{
    (void)st;
    /* gap flow, in PyMoskito's own units: k_L (k_V f / A_gap)^2 = m g with f
     * in rev/s, then f* 2 pi = omega*; v* = f* / k_s(rev/s per V) */
    double a_gap = M_PI * (PM_R_TUBE * PM_R_TUBE - PM_R_BALL * PM_R_BALL);
    double f_star = a_gap * sqrt(PM_M * PM_G / PM_KL) / PM_KV;     /* rev/s */
    LevParams p;
    lev_params_balltube_tud(&p);
    LevEquilibrium e = lev_equilibrium(&p);
    fprintf(stderr, "balltube_tud hover: omega* = %.6f rad/s (%.6f rev/s), v* = %.6f V\n",
            e.omega, e.omega / (2 * M_PI), e.v);
    assert_true(fabs(e.omega - 2 * M_PI * f_star) < 1e-9 * e.omega);
    assert_true(fabs(e.v - f_star / PM_KS) < 1e-12 * e.v);
    assert_true(e.i_a == 0.0);
    assert_true(fabs(e.omega - 472.708) < 1e-3 && fabs(e.v - 7.50149) < 1e-5);
    /* the force balances gravity there, and at rest only */
    assert_true(fabs(lev_fan_force(&p, e.omega, 0.0) - PM_M * PM_G) < 1e-12);
    assert_true(lev_fan_force(&p, e.omega, 0.01) < PM_M * PM_G);   /* rising ball: less */
    assert_true(lev_fan_force(&p, e.omega, -0.01) > PM_M * PM_G);

    /* the paper's law: C w^2 = m g, i* = b w* / k, v* = R i* + k w* (eq. 25 numbers) */
    LevParams q;
    lev_params_paper(&q);
    LevEquilibrium ep = lev_equilibrium(&q);
    double w = sqrt(9.81 / 4.12e-5);
    assert_true(fabs(ep.omega - w) < 1e-9 * w);
    assert_true(fabs(ep.v - 3.2075) < 5e-5);
    /* the paper preset's gap-flow keys share that hover point (the mismatch pair) */
    q.fan_model = LEV_FAN_GAP_FLOW;
    LevEquilibrium eg = lev_equilibrium(&q);
    assert_true(fabs(eg.omega - w) < 1e-9 * w);
    for (double x = 100.0; x < 1000.0; x += 150.0)   /* C w^2 = k_L (k_V w / A_gap)^2 at every w */
        assert_true(fabs(lev_fan_force(&q, x, 0.0) - 4.12e-5 * 0.002 * x * x) < 1e-12 * x * x);
    /* pt2 motor: v* = w* / k_s */
    q.motor_model = LEV_MOTOR_PT2;
    assert_true(fabs(lev_equilibrium(&q).v - w / q.k_s) < 1e-12);
}

static void tud_hover_stays_put(void **st)
{
    (void)st;
    LevModel m;
    tud_model(&m);
    LevEquilibrium e = lev_equilibrium(&m.p);
    m.init.y = 0.7;
    m.init.omega = e.omega;
    m.input.volts = e.v;
    m.duration = 10.0;
    HoverCtx h = {0.7, 0, 0};
    run(&m, hover_fn, &h);
    assert_true(h.worst < 1e-6);
    assert_int_equal(h.contacts, 0);
}

/* ---- accuracy against GSL odeiv2 ----------------------------------------- */

/* The 1-D equations written from the physics, x = [w', w, y, vy]:
 *   w'' = (k_s v - w) / T^2 - 2 d w' / T
 *   vy' = k_L s |s| / m - g,  s = (k_V w - A_ball vy) / A_gap */
typedef struct { double v; } RefParams;
static int ref_rhs(double t, const double x[4], double dx[4], void *params)
{
    (void)t;
    const RefParams *rp = params;
    const double T = PM_T, d = PM_D, ks = PM_KS * 2 * M_PI, kv = PM_KV / (2 * M_PI);
    const double a_gap = M_PI * (PM_R_TUBE * PM_R_TUBE - PM_R_BALL * PM_R_BALL);
    const double a_ball = M_PI * PM_R_BALL * PM_R_BALL;
    dx[0] = (ks * rp->v - x[1]) / (T * T) - 2 * d * x[0] / T;
    dx[1] = x[0];
    dx[2] = x[3];
    double s = (kv * x[1] - a_ball * x[3]) / a_gap;
    dx[3] = PM_KL * s * fabs(s) / PM_M - PM_G;
    return GSL_SUCCESS;
}

typedef struct {
    RefFollow ref;
    RefParams rp;
    double x[4];
    double worst_w;
} AccCtx;
static void acc_fn(const LevSample *s, void *c)
{
    AccCtx *a = c;
    ref_follow(&a->ref, s);
    a->worst_w = fmax(a->worst_w, fabs(s->omega - a->x[1]));
    a->rp.v = s->v; /* the voltage held over the next step */
}
/* From hover at 0.4 m: +1 V for 1 s (the ball climbs at up to about
 * 0.2 m/s), -1 V for 1 s (it comes down), hover voltage again. */
static double max_error(double dt, double *y_min, double *y_max, double *w_err)
{
    LevModel m;
    tud_model(&m);
    LevEquilibrium e = lev_equilibrium(&m.p);
    m.dt = dt;
    m.duration = 5.0;
    m.init.y = 0.4;
    m.init.omega = e.omega;
    m.input.type = LEV_INPUT_STEPS;
    LevPair steps[4] = {{0.0, e.v}, {0.5, e.v + 1.0}, {1.5, e.v - 1.0}, {2.5, e.v}};
    m.input.steps = steps;
    m.input.n_steps = 4;
    AccCtx a;
    memset(&a, 0, sizeof a);
    gsl_odeiv2_system sys = {ref_rhs, NULL, 4, &a.rp};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-7, 1e-12, 1e-10);
    a.x[0] = 0.0;
    a.x[1] = m.init.omega;
    a.x[2] = m.init.y;
    a.x[3] = 0.0;
    ref_follow_init(&a.ref, d, a.x, 2);
    run(&m, acc_fn, &a);
    gsl_odeiv2_driver_free(d);
    assert_int_equal(a.ref.contacts, 0); /* a pure 1-D run: no wall touched */
    if (y_min) *y_min = a.ref.y_min;
    if (y_max) *y_max = a.ref.y_max;
    if (w_err) *w_err = a.worst_w;
    return a.ref.worst;
}
static void tud_pulse_accuracy_against_odeiv2(void **st)
{
    (void)st;
    double lo, hi, we1, we2;
    double e1 = max_error(1e-3, &lo, &hi, &we1);
    double e2 = max_error(5e-4, NULL, NULL, &we2);
    double e3 = max_error(2.5e-4, NULL, NULL, NULL);
    fprintf(stderr, "balltube_tud accuracy: y in [%.4f, %.4f] m; max |dy| = %.3g m at dt = 1 ms, "
                    "%.3g m at 0.5 ms (ratio %.2f), %.3g m at 0.25 ms; max |domega| %.2g, %.2g rad/s\n",
            lo, hi, e1, e2, e1 / e2, e3, we1, we2);
    assert_true(hi - lo > 0.1);   /* the pulse moves the ball by more than 10 cm */
    assert_true(e1 <= 2e-4);
    assert_true(e1 / e2 >= 1.8);  /* second order: about 4 */
    assert_true(e2 / e3 >= 1.8);
    assert_true(we1 < 1e-6 * 500.0);  /* the motor is exact (ZOH): rounding only */
}

static void tud_stable_and_convergent_at_every_dt(void **st)
{
    (void)st;
    const double dts[] = {1e-2, 3e-3, 1e-3, 1e-4};
    double prev = INFINITY;
    for (int k = 0; k < 4; k++) {
        double e = max_error(dts[k], NULL, NULL, NULL);
        fprintf(stderr, "balltube_tud dt = %g s: max |dy| = %.3g m\n", dts[k], e);
        assert_true(e < 1e-3);     /* 1 mm even at 10 ms */
        assert_true(e < prev);
        prev = e;
    }
    assert_true(prev < 1e-8);
}

/* The mismatch model: the paper's rig and DC motor (eq. 18) under the gap
 * law with the paper preset's gap coefficients, x = [i_a, w, y, vy]. */
typedef struct { const LevParams *p; double v; } RefDc;
static int ref_rhs_dc_gap(double t, const double x[4], double dx[4], void *params)
{
    (void)t;
    const RefDc *rp = params;
    const LevParams *p = rp->p;
    dx[0] = (rp->v - p->R * x[0] - p->k * x[1]) / p->L;
    dx[1] = (p->k * x[0] - p->b * x[1]) / p->J;
    dx[2] = x[3];
    double ag = M_PI * (p->tube_radius * p->tube_radius - p->radius * p->radius);
    double s = (p->k_V * x[1] - M_PI * p->radius * p->radius * x[3]) / ag;
    dx[3] = p->k_L * s * fabs(s) / p->m - p->g;
    return GSL_SUCCESS;
}
typedef struct { RefFollow ref; RefDc rp; double x[4]; } DcCtx;
static void dc_fn(const LevSample *s, void *c)
{
    DcCtx *a = c;
    ref_follow(&a->ref, s);
    a->rp.v = s->v;
}
static double dc_gap_error(double dt, double *range)
{
    LevModel m;
    lev_model_default(&m);
    m.p.fan_model = LEV_FAN_GAP_FLOW;
    LevEquilibrium e = lev_equilibrium(&m.p);
    m.dt = dt;
    m.duration = 4.0;
    m.init.y = 0.3;
    m.init.omega = e.omega;
    m.init.i_a = e.i_a;
    m.input.type = LEV_INPUT_PULSE;
    m.input.base = e.v;
    m.input.level = e.v + 0.3;
    m.input.start = 0.5;
    m.input.width = 1.0;
    DcCtx a;
    memset(&a, 0, sizeof a);
    a.rp.p = &m.p;
    gsl_odeiv2_system sys = {ref_rhs_dc_gap, NULL, 4, &a.rp};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-7, 1e-12, 1e-10);
    a.x[0] = e.i_a;
    a.x[1] = e.omega;
    a.x[2] = 0.3;
    ref_follow_init(&a.ref, d, a.x, 2);
    run(&m, dc_fn, &a);
    gsl_odeiv2_driver_free(d);
    if (range)
        *range = a.ref.y_max - a.ref.y_min;
    return a.ref.worst;
}
static void paper_rig_gap_law_against_odeiv2(void **st)
{
    (void)st;
    double range;
    double e1 = dc_gap_error(1e-3, &range), e2 = dc_gap_error(5e-4, NULL);
    fprintf(stderr, "paper rig, gap law: moves %.3f m; max |dy| = %.3g m at 1 ms, %.3g m at 0.5 ms "
                    "(ratio %.2f)\n", range, e1, e2, e1 / e2);
    assert_true(range > 0.1);
    assert_true(e1 <= 2e-4);
    assert_true(e1 / e2 >= 1.8);
}

/* ---- PT2 step response in the simulator ---------------------------------- */

typedef struct { double worst_w, k_v; } StepCtx;
static void step_fn(const LevSample *s, void *c)
{
    StepCtx *k = c;
    /* from rest, v = V0 from t = 0: with wn = 1/T, wd = wn sqrt(1 - d^2),
     *   w(t) = k_s V0 [1 - e^{-d wn t} (cos wd t + d / sqrt(1 - d^2) sin wd t)] */
    const double wn = 1.0 / PM_T, d = PM_D, r = sqrt(1.0 - d * d), wd = wn * r;
    double t = s->t;
    double w = k->k_v * (1.0 - exp(-d * wn * t) * (cos(wd * t) + d / r * sin(wd * t)));
    k->worst_w = fmax(k->worst_w, fabs(s->omega - w));
    assert_true(s->i_a == 0.0);   /* the CSV's i_a of a PT2 motor */
}
static void pt2_step_response_analytic(void **st)
{
    (void)st;
    LevModel m;
    tud_model(&m);
    m.duration = 3.0;
    m.init.y = 0.0;
    m.input.volts = 5.0;     /* 315 rad/s: below hover, the ball stays on the grille */
    StepCtx k = {0, 5.0 * PM_KS * 2 * M_PI};
    run(&m, step_fn, &k);
    fprintf(stderr, "pt2 step: max |omega - analytic| = %.3g rad/s (final %.4g rad/s)\n", k.worst_w,
            k.k_v);
    assert_true(k.worst_w < 1e-9 * k.k_v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tud_parameters_in_si),
        cmocka_unit_test(hover_of_each_law_vs_closed_form),
        cmocka_unit_test(tud_hover_stays_put),
        cmocka_unit_test(tud_pulse_accuracy_against_odeiv2),
        cmocka_unit_test(tud_stable_and_convergent_at_every_dt),
        cmocka_unit_test(paper_rig_gap_law_against_odeiv2),
        cmocka_unit_test(pt2_step_response_analytic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
