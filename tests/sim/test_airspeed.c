/* The third rig (preset floatshield: fan.model airspeed, motor.model lag)
 * against physics: its parameters from the AutomationShield numbers (worked
 * out here on their own), the lag actuator's step response in the simulator
 * against the exact exponential, the terminal rise speed a - sqrt(m g / B),
 * the hover height y* = (k (u - u_0) - sqrt(m g / B)) / k_h that the
 * height-decay term gives, and a pulse against GSL odeiv2 (rk8pd) on the
 * 1-D equations, with second-order convergence in dt. */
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

/* AutomationShield's a-priori FloatShield values (matlab/examples/FloatShield):
 * m (kg), r (m), drag coefficient, air density (kg/m^3), exposed area
 * 2 pi r^2 (half the sphere's surface), g. */
#define AS_M   0.00384
#define AS_R   0.015
#define AS_CD  0.47
#define AS_RO  1.23
#define AS_G   9.81
static double as_area(void) { return 2.0 * M_PI * AS_R * AS_R; }
/* kg/m: F = 1/2 c_d rho A z |z| */
static double as_b(void) { return 0.5 * AS_CD * AS_RO * as_area(); }

static void fs_model(LevModel *m)
{
    preset_model(m, lev_params_floatshield, "floatshield");
}

static void floatshield_values(void **st)
{
    (void)st;
    LevParams p;
    lev_params_floatshield(&p);
    assert_int_equal(p.fan_model, LEV_FAN_AIRSPEED);
    assert_int_equal(p.motor_model, LEV_MOTOR_LAG);
    assert_true(fabs(p.m - AS_M) < 1e-15 && fabs(p.radius - AS_R) < 1e-15);
    assert_true(fabs(p.B - 4.0857e-4) < 1e-7);                 /* 0.5 x 0.47 x 1.23 x 1.4137e-3 */
    assert_true(fabs(p.B - as_b()) < 1e-15);
    double a_eq = sqrt(AS_M * AS_G / as_b());                  /* 9.602 m/s */
    assert_true(fabs(a_eq - 9.602) < 1e-3);
    assert_true(fabs(p.T_m - a_eq / (2 * AS_G)) < 1e-12);     /* the sources' tau = vEq / 2g */
    assert_true(p.v_max == 100.0 && p.k_h == 0.0);
    assert_true(fabs(p.tube_length - 2 * AS_R - 0.254) < 1e-12);
    /* hover: u* = 45 %, a* = a_eq at any height (k_h = 0) */
    LevEquilibrium e = lev_equilibrium_at(&p, 0.2);
    assert_true(fabs(e.omega - a_eq) < 1e-12 && fabs(e.v - 45.0) < 1e-9 && e.i_a == 0.0);
    assert_true(fabs(lev_fan_force_at(&p, e.omega, 0.2, 0.0) - AS_M * AS_G) < 1e-15);
    /* with a height decay the hover air speed grows with the height */
    p.k_h = 10.0;
    e = lev_equilibrium_at(&p, 0.1);
    assert_true(fabs(e.omega - (a_eq + 1.0)) < 1e-12);
    assert_true(fabs(lev_fan_force_at(&p, e.omega, 0.1, 0.0) - AS_M * AS_G) < 1e-15);
    assert_true(lev_fan_force_at(&p, e.omega, 0.1, 0.01) < AS_M * AS_G);   /* rising: less */
    assert_true(lev_fan_force_at(&p, e.omega, 0.11, 0.0) < AS_M * AS_G);   /* higher: less */
    assert_string_equal(lev_model_label(&p), "fan airspeed, motor lag");
}

/* ---- the lag actuator: a(t) = a_inf + (a0 - a_inf) e^{-t/T} ------------- */
typedef struct { double a0, a_inf, T, worst; } LagCtx;
static void lag_fn(const LevSample *s, void *c)
{
    LagCtx *l = c;
    double want = l->a_inf + (l->a0 - l->a_inf) * exp(-s->t / l->T);
    l->worst = fmax(l->worst, fabs(s->omega - want));
    assert_true(s->i_a == 0.0);
}
static void lag_step_response_exact(void **st)
{
    (void)st;
    LevModel m;
    fs_model(&m);
    m.p.u_0 = 7.5;                     /* an offset, to see it subtracted */
    m.init.airspeed = 3.0;
    m.input.volts = 60.0;              /* % */
    m.duration = 3.0;
    m.dt = 2e-3;
    LagCtx l = {3.0, m.p.k_s * (60.0 - 7.5), m.p.T_m, 0.0};
    run(&m, lag_fn, &l);
    fprintf(stderr, "lag step: max |a - exact| = %.3g m/s (a_inf %.4f m/s)\n", l.worst, l.a_inf);
    assert_true(l.worst < 1e-12 * l.a_inf);
}

/* ---- terminal rise speed: B (a - vy)^2 = m g -> vy = a - sqrt(m g / B) ---- */
typedef struct { double vy_end, t_end; unsigned contacts; } EndCtx;
static void end_fn(const LevSample *s, void *c)
{
    EndCtx *e = c;
    e->vy_end = s->vy;
    e->t_end = s->t;
    e->contacts |= s->contacts & ~LEV_CONTACT_GRILLE;
}
static void terminal_rise_speed(void **st)
{
    (void)st;
    LevModel m;
    fs_model(&m);
    m.p.tube_length = 10.0;            /* room to climb for 6 s */
    m.init.airspeed = m.p.k_s * 50.0;  /* the fan at rest at 50 % */
    m.input.volts = 50.0;
    m.duration = 6.0;
    EndCtx e = {0};
    run(&m, end_fn, &e);
    double want = m.p.k_s * 50.0 - sqrt(AS_M * AS_G / as_b());   /* 1.067 m/s */
    fprintf(stderr, "terminal rise speed: %.9f m/s, analytic %.9f m/s\n", e.vy_end, want);
    assert_true(fabs(e.vy_end - want) < 1e-5);
    assert_int_equal(e.contacts, 0);
}

/* ---- the hover height of the height-decay term --------------------------- */
typedef struct { double y_end; double y_max; } YCtx;
static void y_fn(const LevSample *s, void *c)
{
    YCtx *y = c;
    y->y_end = s->y;
    y->y_max = fmax(y->y_max, s->y);
}
static void height_decay_hover_height(void **st)
{
    (void)st;
    LevModel m;
    fs_model(&m);
    m.p.k_h = 20.0;                    /* 1/s */
    m.init.y = 0.02;
    m.init.airspeed = m.p.k_s * 50.0;
    m.input.volts = 50.0;
    m.duration = 20.0;
    YCtx y = {0, 0};
    run(&m, y_fn, &y);
    double want = (m.p.k_s * 50.0 - sqrt(AS_M * AS_G / as_b())) / 20.0;   /* 53.4 mm */
    fprintf(stderr, "height-decay hover: y = %.9f m, analytic %.9f m (peak %.4f m)\n", y.y_end,
            want, y.y_max);
    assert_true(y.y_max > want + 0.005);   /* it overshoots, then settles */
    assert_true(fabs(y.y_end - want) < 1e-6);
    /* and the scene's hover at that height holds it still */
    LevEquilibrium e = lev_equilibrium_at(&m.p, want);
    assert_true(fabs(e.v - 50.0) < 1e-9);
}

/* ---- a pulse against GSL odeiv2 on the 1-D equations --------------------- */
/* x = [a, y, vy]:  a' = (k (u - u_0) - a) / tau,
 *                  vy' = B z |z| / m - g,  z = a - k_h y - vy,  B = c_d rho A / 2 */
typedef struct { double u, k, u0, tau, kh; } RefParams;
static int ref_rhs(double t, const double x[3], double dx[3], void *params)
{
    (void)t;
    const RefParams *rp = params;
    dx[0] = (rp->k * (rp->u - rp->u0) - x[0]) / rp->tau;
    dx[1] = x[2];
    double z = x[0] - rp->kh * x[1] - x[2];
    dx[2] = 0.5 * AS_CD * AS_RO * as_area() * z * fabs(z) / AS_M - AS_G;
    return GSL_SUCCESS;
}
typedef struct {
    RefFollow ref;
    RefParams rp;
    double x[3], worst_a;
} AccCtx;
static void acc_fn(const LevSample *s, void *c)
{
    AccCtx *a = c;
    ref_follow(&a->ref, s);
    a->worst_a = fmax(a->worst_a, fabs(s->omega - a->x[0]));
    a->rp.u = s->v;   /* the input held over the next step */
}
/* From hover at 0.1 m with k_h = 5 1/s: +3 % for 0.5 s, -3 % for 0.5 s, hover. */
static double max_error(double dt, double *y_min, double *y_max, double *a_err)
{
    LevModel m;
    fs_model(&m);
    m.p.k_h = 5.0;
    m.p.u_0 = 4.0;
    LevEquilibrium e = lev_equilibrium_at(&m.p, 0.1);
    m.dt = dt;
    m.duration = 4.0;
    m.init.y = 0.1;
    m.init.airspeed = e.omega;
    m.input.type = LEV_INPUT_STEPS;
    LevPair steps[4] = {{0.0, e.v}, {0.5, e.v + 3.0}, {1.0, e.v - 3.0}, {1.5, e.v}};
    m.input.steps = steps;
    m.input.n_steps = 4;
    AccCtx a;
    memset(&a, 0, sizeof a);
    a.rp = (RefParams){e.v, m.p.k_s, 4.0, m.p.T_m, 5.0};
    gsl_odeiv2_system sys = {ref_rhs, NULL, 3, &a.rp};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-7, 1e-12, 1e-10);
    a.x[0] = e.omega;
    a.x[1] = 0.1;
    a.x[2] = 0.0;
    ref_follow_init(&a.ref, d, a.x, 1);
    run(&m, acc_fn, &a);
    gsl_odeiv2_driver_free(d);
    assert_int_equal(a.ref.contacts, 0);
    if (y_min) *y_min = a.ref.y_min;
    if (y_max) *y_max = a.ref.y_max;
    if (a_err) *a_err = a.worst_a;
    return a.ref.worst;
}
static void pulse_accuracy_against_odeiv2(void **st)
{
    (void)st;
    double lo, hi, ae;
    double e1 = max_error(1e-3, &lo, &hi, &ae);
    double e2 = max_error(5e-4, NULL, NULL, NULL);
    double e3 = max_error(2.5e-4, NULL, NULL, NULL);
    fprintf(stderr, "floatshield accuracy: y in [%.4f, %.4f] m; max |dy| = %.3g m at dt = 1 ms, "
                    "%.3g m at 0.5 ms (ratio %.2f), %.3g m at 0.25 ms; max |da| %.2g m/s\n",
            lo, hi, e1, e2, e1 / e2, e3, ae);
    assert_true(hi - lo > 0.02);     /* the pulse moves the ball by centimetres */
    assert_true(e1 <= 1e-4);
    assert_true(e1 / e2 >= 1.8);     /* second order: about 4 */
    assert_true(e2 / e3 >= 1.8);
    assert_true(ae < 1e-7);          /* the lag is exact: the reference's tolerance only */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(floatshield_values),
        cmocka_unit_test(lag_step_response_exact),
        cmocka_unit_test(terminal_rise_speed),
        cmocka_unit_test(height_decay_hover_height),
        cmocka_unit_test(pulse_accuracy_against_odeiv2),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
