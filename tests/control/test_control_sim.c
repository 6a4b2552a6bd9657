/* Closed-loop scenes in the full 3D simulation: PID and state
 * feedback hold each setpoint within +-5 mm with sensor noise on and settle
 * within a stated time (the LQR, with its set-point weighting, overshoots
 * less than 8 %); anti-windup reduces the overshoot of pid_windup.yaml;
 * a small step of the state-feedback loop matches the linear closed loop
 * (the same controller on the exact-ZOH 4-state linearization).
 * Run from the repository root (make test does). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "levitator/analysis.h"
#include "levitator/control.h"
#include "levitator/scene.h"
#include "levitator/sim.h"

typedef struct Trace {
    int n;
    double *t, *y;
    bool *sat;
} Trace;

static void load(const char *path, const char *const *sets, int n_sets, LevModel *m)
{
    char err[1024];
    int rc = levs_scene_load(path, sets, n_sets, m, err, sizeof err);
    if (rc != 0)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
}

static void run(const LevModel *m, Trace *tr)
{
    char err[1024];
    LevState *s = lev_state_create(m, err, sizeof err);
    if (!s)
        print_error("%s\n", err);
    assert_non_null(s);
    long n = lround(m->duration / m->dt);
    tr->t = malloc(sizeof(double) * (size_t)(n + 1));
    tr->y = malloc(sizeof(double) * (size_t)(n + 1));
    tr->sat = malloc(sizeof(bool) * (size_t)(n + 1));
    LevSample smp;
    lev_sample(m, s, &smp);
    tr->n = 0;
    for (long k = 0;; k++) {
        tr->t[tr->n] = smp.t;
        tr->y[tr->n] = smp.y;
        tr->sat[tr->n] = smp.sat_voltage;
        tr->n++;
        if (k == n)
            break;
        assert_int_equal(lev_step(m, s, err, sizeof err), 0);
        lev_sample(m, s, &smp);
    }
    lev_state_destroy(s);
}

static void trace_free(Trace *tr)
{
    free(tr->t); free(tr->y); free(tr->sat);
}

/* For each setpoint step of the scene: |y - setpoint| <= tol on
 * [t_step + t_settle, next step), and the 2 % settling time <= t_settle. */
static void check_holds(const char *scene, const char *set, double t_settle, double tol,
                        double max_overshoot)
{
    LevModel m;
    const char *sets[1] = {set};
    load(scene, sets, set ? 1 : 0, &m);
    assert_true(m.sensor.noise_std > 0.0);
    Trace tr;
    run(&m, &tr);
    const LevInputSpec *in = &m.input;
    for (int k = 0; k < in->n_setpoints; k++) {
        double t0 = in->setpoints[k].t, sp = in->setpoints[k].value;
        double t1 = k + 1 < in->n_setpoints ? in->setpoints[k + 1].t : m.duration + 1.0;
        double y0 = k ? in->setpoints[k - 1].value : m.init.y;
        double worst = 0.0;
        int i0 = -1, i1 = 0;
        for (int i = 0; i < tr.n; i++) {
            if (tr.t[i] >= t0 && i0 < 0)
                i0 = i;
            if (tr.t[i] < t1)
                i1 = i + 1;
            if (tr.t[i] >= t0 + t_settle && tr.t[i] < t1)
                worst = fmax(worst, fabs(tr.y[i] - sp));
        }
        print_message("%s: setpoint %.3f m at %.1f s: worst error after %.1f s: %.2f mm\n", scene,
                      sp, t0, t_settle, worst * 1e3);
        assert_true(worst <= tol);
        if (fabs(sp - y0) > 1e-9) {
            LevcStepMetrics sm;
            assert_int_equal(levc_step_metrics(tr.t + i0, tr.y + i0, tr.sat + i0, i1 - i0, t0, y0,
                                               sp, &sm), 0);
            print_message("%s: step %.3f -> %.3f m: overshoot %.1f %%, settling %.3f s\n", scene,
                          y0, sp, sm.overshoot, sm.settling_time);
            assert_true(sm.settling_time <= t_settle);
            assert_true(sm.overshoot <= max_overshoot);
            assert_true(fabs(sm.sse) < 1e-3);
        }
    }
    trace_free(&tr);
    lev_model_free(&m);
}

static void test_pid_holds_setpoints(void **state)
{
    (void)state;
    check_holds("scenes/pid_setpoints.yaml", NULL, 7.0, 5e-3, 30.0);
}

static void test_lqr_holds_setpoints(void **state)
{
    (void)state;
    check_holds("scenes/lqr_setpoints.yaml", NULL, 2.5, 5e-3, 8.0);   /* set-point weighting: 14.6 % without */
    /* a 40 ms sensor delay: the delay-augmented observer keeps it close */
    check_holds("scenes/lqr_setpoints.yaml", "sensor.delay=0.04", 3.0, 5e-3, 8.0);
}

static double windup_overshoot(const char *aw)
{
    char set[64];
    snprintf(set, sizeof set, "input.anti_windup=%s", aw);
    const char *sets[1] = {set};
    LevModel m;
    load("scenes/pid_windup.yaml", sets, 1, &m);
    Trace tr;
    run(&m, &tr);
    LevcStepMetrics sm;
    assert_int_equal(levc_step_metrics(tr.t, tr.y, tr.sat, tr.n, 0.0, m.init.y,
                                       m.input.setpoints[0].value, &sm), 0);
    assert_true(sm.sat_fraction > 0.005);      /* the gains do saturate */
    assert_true(fabs(tr.y[tr.n - 1] - m.input.setpoints[0].value) < 5e-3);
    trace_free(&tr);
    lev_model_free(&m);
    return sm.overshoot;
}

static void test_anti_windup_reduces_overshoot(void **state)
{
    (void)state;
    double on = windup_overshoot("clamp"), off = windup_overshoot("off");
    print_message("pid_windup: overshoot %.1f %% with clamp, %.1f %% off\n", on, off);
    assert_true(on < off - 5.0);
}

/* The same controller on the 4-state linearization, advanced with its exact
 * ZOH over dt (the plant here knows nothing of ODE): the linear closed loop
 * with the same set-point weighting (the integrator jump of levc_command). */
static void linear_prediction(const LevModel *m, double *y_out, int n)
{
    LevaLinear lin;
    leva_linearize(&m->p, LEVA_CORRECT, &lin);
    double M[25] = {0}, E[25];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++)
            M[i * 5 + j] = lin.A[i][j] * m->dt;
        M[i * 5 + 4] = lin.B[i][0] * m->dt;
    }
    gsl_matrix_view mv = gsl_matrix_view_array(M, 5, 5), ev = gsl_matrix_view_array(E, 5, 5);
    assert_int_equal(gsl_linalg_exponential_ss(&mv.matrix, &ev.matrix, GSL_PREC_DOUBLE), 0);
    char err[256];
    LevcController *c = levc_create(m, err, sizeof err);
    assert_non_null(c);
    double x[4] = {m->init.i_a - lin.eq.i_a, m->init.omega - lin.eq.omega, m->init.y, m->init.vy};
    double v = 0.0;
    for (int k = 0; k < n; k++) {
        y_out[k] = x[2];
        double truth[4] = {x[0] + lin.eq.i_a, x[1] + lin.eq.omega, x[2], x[3]};
        double u = levc_command(c, m, k * m->dt, truth, v);
        v = u < 0.0 ? 0.0 : (u > m->p.v_max ? m->p.v_max : u);
        double xn[4];
        for (int i = 0; i < 4; i++) {
            xn[i] = E[i * 5 + 4] * (v - lin.eq.v);
            for (int j = 0; j < 4; j++)
                xn[i] += E[i * 5 + j] * x[j];
        }
        memcpy(x, xn, sizeof xn);
    }
    levc_destroy(c);
}

static void test_lqr_small_step_matches_linear(void **state)
{
    (void)state;
    const char *sets[] = {"sensor.noise_std=0", "sensor.quantization=0", "duration=4",
                          "input.setpoints=[[0, 0.3], [0.5, 0.31]]", "initial.y=0.3"};
    LevModel m;
    load("scenes/lqr_setpoints.yaml", sets, 5, &m);
    Trace tr;
    run(&m, &tr);
    double *yl = malloc(sizeof(double) * (size_t)tr.n);
    linear_prediction(&m, yl, tr.n);
    double worst = 0.0, peak = 0.0, peak_l = 0.0;
    for (int i = 0; i < tr.n; i++) {
        worst = fmax(worst, fabs(tr.y[i] - yl[i]));
        peak = fmax(peak, tr.y[i] - 0.3);
        peak_l = fmax(peak_l, yl[i] - 0.3);
    }
    const LevcDesign *d = NULL;
    char err[256];
    LevcController *c = levc_create(&m, err, sizeof err);
    assert_non_null(c);
    d = levc_get_design(c);
    print_message("lqr 1 cm step (set-point weight %.3f): worst |y_sim - y_linear| = %.3f mm, "
                  "overshoot %.2f %% (linear %.2f %%)\n", d->sp_weight, worst * 1e3,
                  100.0 * (peak / 0.01 - 1.0), 100.0 * (peak_l / 0.01 - 1.0));
    assert_true(d->sp_weight < 1.0);       /* the weighting is on in this scene */
    levc_destroy(c);
    assert_true(peak > 9e-3);              /* the step happened */
    assert_true(peak_l < 1.05 * 0.01);     /* the linear loop overshoots less than 5 % */
    assert_true(worst < 0.05 * 0.01);      /* within 5 % of the step */
    assert_true(fabs(tr.y[tr.n - 1] - 0.31) < 2e-4);
    free(yl);
    trace_free(&tr);
    lev_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pid_holds_setpoints),
        cmocka_unit_test(test_lqr_holds_setpoints),
        cmocka_unit_test(test_anti_windup_reduces_overshoot),
        cmocka_unit_test(test_lqr_small_step_matches_linear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
