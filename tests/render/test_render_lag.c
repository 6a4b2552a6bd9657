/* The HUD of the lag actuator (motor.model lag, preset floatshield): the
 * draw data names the input u in percent and the actuator state the air
 * speed in m/s, with no current (levr_frame_fill); the picture has one HUD
 * row less than the DC motor's and no I-limit badge that could light.
 *
 * scenes/floatshield_pulse.yaml is simulated to 1.2 s: the input steps from
 * 40 % to 48 % at 0.5 s, so the air speed there is the first-order step
 * response of da/dt = (k_s (u - u_0) - a) / T (exact ZOH in the simulator):
 *   a(t) = a_inf + (a_0 - a_inf) exp(-(t - 0.5) / T),  a_inf = k_s (48 - u_0),
 * computed here from the scene's values, not from the code under test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render/render_internal.h"
#include "levitator/scene.h"
#include "run/run.h"
#include "hud_no_current.h"
#include "record_fixture.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static LevModel m;
static Capture cap;
static char png[96];

/* Simulate the pulse scene to 1.2 s; the recorder writes its snapshot
 * (the PNG a user gets from --snapshot) to png, kept when LEV_KEEP_PNG is set. */
static int setup(void **state)
{
    (void)state;
    char err[1024];
    const char *sets[] = {"duration=1.2"};
    if (levs_scene_load("scenes/floatshield_pulse.yaml", sets, 1, &m, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    double t = 1.2;
    snprintf(png, sizeof png, "/tmp/test_render_lag_%ld.png", (long)getpid());
    if (record_snapshot(&m, t, png, &cap, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return cap.have ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    if (!getenv("LEV_KEEP_PNG"))
        unlink(png);
    else
        fprintf(stderr, "test_render_lag: snapshot kept in %s\n", png);
    lev_model_free(&m);
    return 0;
}

/* The draw data: units and names per motor model, the air speed value. */
static void test_lag_labels(void **state)
{
    (void)state;
    static LevrFrame f;
    levr_frame_fill(&m, &cap.s, &f);
    assert_string_equal(f.u_unit, "%");
    assert_string_equal(f.u_symbol, "u");
    assert_string_equal(f.act_label, "airspeed");
    assert_string_equal(f.act_unit, "m/s");
    assert_true(f.no_current);
    assert_true(isnan(f.i_a));
    assert_true(f.i_max == 0 && !f.sat_current);
    assert_true(fabs(f.v - 48.0) < 1e-9);   /* % : the pulse's level */
    double a0 = 8.535, T = m.p.T_m, a_inf = m.p.k_s * (48.0 - m.p.u_0);
    double a = a_inf + (a0 - a_inf) * exp(-(cap.s.t - 0.5) / T);
    print_message("t %.4f s: air speed %.5f m/s (step response %.5f), u %.3f %s\n", cap.s.t, f.omega,
                  a, f.v, f.u_unit);
    assert_true(fabs(f.omega - a) < 5e-4);   /* m/s; one step (1 ms) late would be 8e-4 */

    /* the DC motor (the paper's rig): volts, the fan in rpm, the current */
    LevModel d;
    lev_model_default(&d);
    LevSample s = cap.s;
    s.i_a = 0.05;
    levr_frame_fill(&d, &s, &f);
    assert_string_equal(f.u_unit, "V");
    assert_string_equal(f.u_symbol, "V");
    assert_string_equal(f.act_label, "fan");
    assert_string_equal(f.act_unit, "rpm");
    assert_false(f.no_current);
    assert_true(f.i_a == 0.05);
    /* a lag actuator with an input range other than 100: the input's own unit */
    d.p.motor_model = LEV_MOTOR_LAG;
    d.p.v_max = 5.0;
    levr_frame_fill(&d, &s, &f);
    assert_string_equal(f.u_unit, "");
    assert_string_equal(f.u_symbol, "u");
}

/* The picture: the lag HUD is one row (no current) shorter than the same
 * sample's with the DC motor's labels; the snapshot the recorder wrote is
 * that frame (the recorder fills it the same way); a current limit flag
 * lights nothing, the input's range limit lights its badge. */
static void test_lag_picture(void **state)
{
    (void)state;
    char err[512];
    LevrRenderer *r = levr_create(&m.render, err, sizeof err);
    assert_non_null(r);
    static LevrFrame f, dc;
    levr_frame_fill(&m, &cap.s, &f);
    dc = f;   /* the same values with the DC motor's labels and a current row */
    dc.u_unit[0] = dc.u_symbol[0] = dc.act_label[0] = dc.act_unit[0] = '\0';
    dc.no_current = false;
    dc.i_a = 0.0;
    HudNoCurrent hud;
    hud_no_current_check(r, &f, &dc, png, "lag", "u limit", &hud);
    levr_destroy(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lag_labels),
        cmocka_unit_test(test_lag_picture),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
