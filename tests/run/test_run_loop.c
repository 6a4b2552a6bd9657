/* The one run loop: every plant (3-D, linear, paper-linear) runs the same
 * number of steps, the last sample at the largest n dt <= duration, and a
 * controller behind the simulator's interface drives the 3-D plant. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/scene.h"
#include "run/run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct Count {
    long n;
    double t_last;
    double v_first;
} Count;

static int count_obs(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err;
    (void)n;
    Count *c = ctx;
    if (c->n == 0)
        c->v_first = s->v_cmd;
    c->n++;
    c->t_last = s->t;
    return 0;
}

static void load(LevModel *m, const char *duration, const char *dt)
{
    char d[64], h[64], err[512];
    snprintf(d, sizeof d, "duration=%s", duration);
    snprintf(h, sizeof h, "dt=%s", dt);
    const char *sets[] = {d, h};
    if (levs_scene_load("scenes/hover.yaml", sets, 2, m, err, sizeof err) != 0)
        fail_msg("%s", err);
}

/* duration / dt not a whole number: 0.5 s at 3 ms is floor(166.67) = 166
 * steps, the last sample at 0.498 s (not 0.501, past the duration). */
static void test_step_count_every_plant(void **st)
{
    (void)st;
    static const struct { const char *dur, *dt; long steps; } cases[] = {
        {"0.5", "0.003", 166}, {"0.5", "0.001", 500}, {"1", "0.007", 142}, {"0.1", "0.0003", 333},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        LevModel m;
        load(&m, cases[c].dur, cases[c].dt);
        for (int kind = LEV_PLANT_NONLINEAR; kind <= LEV_PLANT_PAPER_LINEAR; kind++) {
            char err[512];
            Count cnt = {0};
            LevObserver obs = {&cnt, count_obs};
            LevPlant p;
            assert_int_equal(lev_plant_create(&m, (LevPlantKind)kind, &p, err, sizeof err), 0);
            LevRunResult res;
            assert_int_equal(lev_run_plant(&m, &p, &obs, 1, NULL, &res, err, sizeof err), 0);
            lev_plant_destroy(&p);
            assert_int_equal(res.steps, cases[c].steps);
            assert_int_equal(cnt.n, cases[c].steps + 1);   /* t = 0 and after every step */
            assert_true(cnt.t_last <= m.duration + 1e-12);
            assert_true(cnt.t_last > m.duration - m.dt);
        }
        lev_model_free(&m);
    }
}

/* A controller handed to the simulator through LevSimController: it is
 * called at every step start with the time, its command is applied
 * (saturated), and the state destroys its context. */
typedef struct Probe {
    long calls;
    double t_prev;
    bool monotone;
    int destroyed;
} Probe;

static int probe_command(void *ctx, const LevModel *m, double t, const double truth[4],
                         double v_prev, double *v_cmd, char *err, size_t n)
{
    (void)m;
    (void)truth;
    (void)v_prev;
    (void)err;
    (void)n;
    Probe *p = ctx;
    if (p->calls > 0 && !(t > p->t_prev))
        p->monotone = false;
    p->t_prev = t;
    p->calls++;
    *v_cmd = 12.0;   /* beyond v_max = 9 V */
    return 0;
}

static void probe_destroy(void *ctx) { ((Probe *)ctx)->destroyed++; }

static void test_controller_interface(void **st)
{
    (void)st;
    LevModel m;
    load(&m, "0.2", "0.001");
    Probe pr = {0, 0.0, true, 0};
    LevSimController c = {&pr, probe_command, NULL, probe_destroy};
    char err[512];
    LevState *s = lev_sim_create(&m, &c, err, sizeof err);
    assert_non_null(s);
    LevPlant p;
    lev_plant_from_state(s, &p);
    Count cnt = {0};
    LevObserver obs = {&cnt, count_obs};
    LevRunResult res;
    assert_int_equal(lev_run_plant(&m, &p, &obs, 1, NULL, &res, err, sizeof err), 0);
    LevSample smp;
    lev_sample(&m, s, &smp);
    assert_true(smp.sat_voltage);
    assert_true(fabs(smp.v - m.p.v_max) < 1e-12);
    assert_int_equal(pr.calls, 201);   /* t = 0 and the start of each later step */
    assert_true(pr.monotone);
    lev_plant_destroy(&p);
    assert_int_equal(pr.destroyed, 1);
    lev_model_free(&m);
}

/* A controller that fails stops the run as a runtime failure with its message. */
static int failing_command(void *ctx, const LevModel *m, double t, const double truth[4],
                           double v_prev, double *v_cmd, char *err, size_t n)
{
    (void)ctx;
    (void)m;
    (void)truth;
    (void)v_prev;
    *v_cmd = 0.0;
    if (t >= 0.05) {
        snprintf(err, n, "probe: gave up at t = %.3f s", t);
        return -1;
    }
    return 0;
}

static void test_controller_failure(void **st)
{
    (void)st;
    LevModel m;
    load(&m, "0.2", "0.001");
    LevSimController c = {NULL, failing_command, NULL, NULL};
    char err[512] = "";
    LevState *s = lev_sim_create(&m, &c, err, sizeof err);
    assert_non_null(s);
    LevRunResult res;
    assert_int_equal(lev_run_state(&m, s, NULL, 0, NULL, &res, err, sizeof err), -1);
    assert_non_null(strstr(err, "gave up at t = 0.050"));
    assert_int_equal(res.steps, 50);
    lev_state_destroy(s);
    lev_model_free(&m);
}

/* A motor whose zero-order hold at dt loses its DC gain (motor.inertia 1e3
 * kg m^2: J/b = 5.5e8 s against dt = 1 ms, the discrete motor cannot tell its
 * steady state from rounding) is a bad scene for every plant that is not the
 * 3-D world, with the same message and no plant made. */
static void test_motor_not_discretized(void **st)
{
    (void)st;
    LevModel m;
    char err[512];
    const char *sets[] = {"motor.inertia=1e3", "dt=0.001"};
    if (levs_scene_load("scenes/hover.yaml", sets, 2, &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    static const LevPlantKind kinds[] = {LEV_PLANT_LINEAR, LEV_PLANT_PAPER_LINEAR,
                                         LEV_PLANT_PAPER_DEVIATION, LEV_PLANT_1D};
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        LevPlant p;
        memset(err, 0, sizeof err);
        assert_int_equal(lev_plant_create(&m, kinds[k], &p, err, sizeof err), -1);
        assert_string_equal(err, "scenes/hover.yaml: motor: cannot discretize the motor at "
                                 "dt = 0.001 s");
        assert_null(p.ctx);
    }
    lev_model_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_count_every_plant),
        cmocka_unit_test(test_controller_interface),
        cmocka_unit_test(test_controller_failure),
        cmocka_unit_test(test_motor_not_discretized),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
