/* The controllers' facts and design model (what a controller is designed
 * on, apart from the plant it runs) and the external controller's answer
 * parser (one finite number a line, no NUL):
 *   - the scene's design: section and --set plant.KEY separate what the
 *     controller believes from the plant; without them both are the scene;
 *   - the built-in PID's first command at the set-point is the hover voltage
 *     of the design model (computed here from the paper's eq. 18 and 25,
 *     independently of levitator), not the plant's;
 *   - the LQR's design is the one of the nominal scene;
 *   - input.params words (hover, v_max, ...) are numbers of the design model;
 *   - levc_parse_answer refuses a NUL inside the line ("3.3\0junk"), two
 *     numbers, non-finite values, and accepts blanks around one number;
 *     every file of tests/fuzz/regress_answer/ parses without a crash. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/control_law.h"
#include "levitator/control.h"
#include "levitator/scene.h"

/* v* of the paper's DC motor and fan at sphere mass m (kg), from eq. 25:
 * C w*^2 = m g with C = 4.12e-5 * 0.002 (fan.thrust_coeff is fixed; only the
 * mass changes), i* = b w* / k, v* = R i* + k w*. */
static double hover_voltage(double mass)
{
    const double L = 1e-3, R = 5800 * L, k = 3.8 * L, J = k / 4810.12, b = 2.3 * J;
    const double C = 4.12e-5 * 0.002, g = 9.81;
    double w = sqrt(g * mass / C), i = b * w / k;
    return R * i + k * w;
}

static const char *PID_SCENE =
    "initial: {y: 0.3, omega: hover, i_a: hover}\n"
    "input: {type: pid, kp: 3, ki: 1, kd: 1, sample_period: 0.01, setpoints: [[0, 0.3]]}\n";

static void load(const char *text, const char *const *ov, int n, LevModel *m)
{
    char err[1024] = "";
    int rc = levs_scene_load_string("t.yaml", text, ov, n, m, err, sizeof err);
    if (rc != 0)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
}

/* The PID's command at t = 0 with the sphere exactly at the set-point: the feed-forward. */
static double first_command(const LevModel *m)
{
    char err[512];
    LevcController *c = levc_create(m, err, sizeof err);
    assert_non_null(c);
    LevEquilibrium e = lev_equilibrium(&m->p);
    const double truth[4] = {e.i_a, e.omega, 0.3, 0.0};
    double u = levc_command(c, m, 0.0, truth, 0.0);
    levc_destroy(c);
    return u;
}

static void test_no_design_section_is_the_scene(void **st)
{
    (void)st;
    LevModel m;
    load(PID_SCENE, NULL, 0, &m);
    assert_false(m.has_design);
    assert_ptr_equal(lev_design_params(&m), &m.p);
    assert_true(fabs(first_command(&m) - hover_voltage(0.002)) < 1e-12);
    lev_model_free(&m);
    /* --set sphere.mass changes both: the controller knows the new mass */
    const char *const ov[] = {"sphere.mass=0.0024"};
    load(PID_SCENE, ov, 1, &m);
    assert_false(m.has_design);
    assert_true(fabs(first_command(&m) - hover_voltage(0.0024)) < 1e-12);
    lev_model_free(&m);
}

static void test_design_section(void **st)
{
    (void)st;
    LevModel m;
    char text[1024];
    /* the plant is 2.4 g, the controller believes 2 g */
    snprintf(text, sizeof text, "%ssphere: {mass: 0.0024}\ndesign: {sphere: {mass: 0.002}}\n",
             PID_SCENE);
    load(text, NULL, 0, &m);
    assert_true(m.has_design);
    assert_true(m.p.m == 0.0024);
    assert_true(m.design.m == 0.002);
    assert_true(m.design.C == m.p.C);   /* every other parameter is the scene's */
    double u = first_command(&m);
    assert_true(fabs(u - hover_voltage(0.002)) < 1e-12);
    assert_true(fabs(u - hover_voltage(0.0024)) > 0.1);   /* the comparison can fail */
    /* the initial state's `hover` is the plant's (physics), not the belief */
    assert_true(fabs(m.init.omega - lev_equilibrium(&m.p).omega) < 1e-9);
    lev_model_free(&m);
    /* --set design.sphere.mass does the same */
    const char *const ov[] = {"sphere.mass=0.0024", "design.sphere.mass=0.002"};
    load(PID_SCENE, ov, 2, &m);
    assert_true(m.p.m == 0.0024 && m.design.m == 0.002);
    lev_model_free(&m);
}

static void test_plant_override(void **st)
{
    (void)st;
    LevModel m;
    /* plant.KEY (what a sweep's samples: write): the plant alone */
    const char *const ov[] = {"plant.sphere.mass=0.0016"};
    load(PID_SCENE, ov, 1, &m);
    assert_true(m.has_design);
    assert_true(m.p.m == 0.0016);
    assert_true(m.design.m == 0.002);
    assert_true(fabs(first_command(&m) - hover_voltage(0.002)) < 1e-12);
    lev_model_free(&m);
}

static void test_scoped_keys_refused(void **st)
{
    (void)st;
    LevModel m;
    char err[1024];
    const char *const bad[] = {"design.input.kp=3", "plant.sensor.noise_std=0.1",
                               "design.sphere.mass=-1", "plant.nothing=1"};
    const char *want[] = {"--set design.input.kp: unknown key (design: takes the numbers",
                          "--set plant.sensor.noise_std: unknown key",
                          "--set sphere.mass: must be in [1e-09, 1000]",
                          "--set plant.nothing: unknown key"};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(levs_scene_load_string("t.yaml", PID_SCENE, &bad[i], 1, &m, err,
                                                sizeof err), -1);
        if (!strstr(err, want[i]))
            print_error("%s\n", err);
        assert_non_null(strstr(err, want[i]));
    }
    char text[1024];
    snprintf(text, sizeof text, "%sdesign: {input: {kp: 3}}\n", PID_SCENE);
    assert_int_equal(levs_scene_load_string("t.yaml", text, NULL, 0, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "t.yaml:3: design.input.kp: unknown key"));
}

static void test_lqr_designed_on_nominal(void **st)
{
    (void)st;
    const char *lqr = "initial: {y: 0.3, omega: hover, i_a: hover}\n"
                      "input: {type: state_feedback, q: [0, 0, 1e4, 1e2, 1e5], r: 1, "
                      "setpoints: [[0, 0.3]]}\n";
    LevModel nominal, perturbed, aware;
    load(lqr, NULL, 0, &nominal);
    const char *const ov[] = {"plant.sphere.mass=0.0024"};
    load(lqr, ov, 1, &perturbed);
    const char *const ov2[] = {"sphere.mass=0.0024"};
    load(lqr, ov2, 1, &aware);
    LevcDesign d0, d1, d2;
    char err[512];
    assert_int_equal(levc_design(&nominal, &d0, err, sizeof err), 0);
    assert_int_equal(levc_design(&perturbed, &d1, err, sizeof err), 0);
    assert_int_equal(levc_design(&aware, &d2, err, sizeof err), 0);
    assert_memory_equal(d0.K, d1.K, sizeof d0.K);
    assert_true(d0.v_hover == d1.v_hover);
    assert_true(fabs(d0.v_hover - hover_voltage(0.002)) < 1e-12);
    assert_true(fabs(d2.v_hover - hover_voltage(0.0024)) < 1e-12);
    assert_true(d0.K[2] != d2.K[2]);
    lev_model_free(&nominal);
    lev_model_free(&perturbed);
    lev_model_free(&aware);
}

static void test_param_words_and_facts(void **st)
{
    (void)st;
    const char *text = "initial: {y: 0.25, omega: hover, i_a: hover}\n"
                       "motor: {i_max: 0.5}\n"
                       "design: {sphere: {mass: 0.0024}}\n"
                       "input: {type: plugin, library: x.so, setpoints: [[0, 0.25]], "
                       "params: {kp: 3, u0: hover, vm: v_max, im: i_max, w: hover_omega, "
                       "i: hover_current, h: dt}}\n";
    LevModel m;
    load(text, NULL, 0, &m);
    LevEquilibrium e = lev_equilibrium(&m.design);
    char want[512];
    snprintf(want, sizeof want, "kp=3 u0=%.17g vm=9 im=0.5 w=%.17g i=%.17g h=0.001", e.v, e.omega,
             e.i_a);
    assert_string_equal(m.input.params, want);
    assert_true(fabs(e.v - hover_voltage(0.0024)) < 1e-12);
    LevCtrlFacts f;
    levc_facts(&m, 0.01, &f);
    assert_int_equal(f.size, sizeof f);
    assert_true(f.dt == 1e-3 && f.sample_period == 0.01 && f.v_max == 9.0 && f.i_max == 0.5);
    assert_true(f.v_hover == e.v && f.omega_hover == e.omega && f.i_hover == e.i_a);
    assert_true(f.setpoint == 0.25);
    /* the model of the design mass: vy' = (2 C w* / m) dw (paper eq. 18 linearized) */
    double c_t = 2.0 * m.p.C * e.omega / 0.0024;
    assert_true(fabs(f.A[3][1] - c_t) < 1e-12 * c_t);
    assert_true(f.C[2] == 1.0 && f.B[0][0] == 1.0 / m.p.L);
    lev_model_free(&m);
}

static void test_parse_answer(void **st)
{
    (void)st;
    double v = 0;
    assert_int_equal(levc_parse_answer("3.3", 3, &v), 0);
    assert_true(v == 3.3);
    assert_int_equal(levc_parse_answer(" \t-0.5e1 \t\r", 11, &v), 0);
    assert_true(v == -5.0);
    const char nul[] = "3.3\0junk";
    assert_int_equal(levc_parse_answer(nul, sizeof nul - 1, &v), -1);
    assert_int_equal(levc_parse_answer("3.3\0", 4, &v), -1);
    const char *bad[] = {"", " ", "1 2", "nan", "inf", "-inf", "1e999", "3.3x", "x3.3", "3,3"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_int_equal(levc_parse_answer(bad[i], strlen(bad[i]), &v), -1);
    static char longl[5000];
    memset(longl, ' ', sizeof longl);
    longl[0] = '1';
    assert_int_equal(levc_parse_answer(longl, sizeof longl, &v), -1);
}

static void test_parse_answer_regressions(void **st)
{
    (void)st;
    DIR *d = opendir("tests/fuzz/regress_answer");
    assert_non_null(d);
    int files = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.' || strstr(e->d_name, ".md"))
            continue;
        char path[512];
        snprintf(path, sizeof path, "tests/fuzz/regress_answer/%s", e->d_name);
        FILE *f = fopen(path, "rb");
        assert_non_null(f);
        static char buf[65536];
        size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        for (size_t a = 0; a < n;) {
            char *nl = memchr(buf + a, '\n', n - a);
            size_t len = nl ? (size_t)(nl - (buf + a)) : n - a;
            double v;
            if (levc_parse_answer(buf + a, len, &v) == 0)
                assert_true(isfinite(v) && !memchr(buf + a, '\0', len));
            a += len + 1;
        }
        files++;
    }
    closedir(d);
    assert_true(files >= 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_design_section_is_the_scene),
        cmocka_unit_test(test_design_section),
        cmocka_unit_test(test_plant_override),
        cmocka_unit_test(test_scoped_keys_refused),
        cmocka_unit_test(test_lqr_designed_on_nominal),
        cmocka_unit_test(test_param_words_and_facts),
        cmocka_unit_test(test_parse_answer),
        cmocka_unit_test(test_parse_answer_regressions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
