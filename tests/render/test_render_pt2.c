/* The HUD of the PT2 motor (motor.model pt2, preset balltube_tud): the
 * model's states are the fan's acceleration and speed [w', w]; it has no
 * armature current and no current limit.  The draw data says so
 * (levr_frame_fill: input in V, the fan in rpm, no current), the HUD has no
 * current row and one limit badge (the voltage's), and a current chart
 * (render.chart.right: current) draws no trace.
 *
 * scenes/balltube_tud_pulse.yaml starts at rest (w = w' = 0) with 7 V and
 * steps to 8 V at 1 s; simulated to 1.5 s.  The fan speed is then the sum of
 * two step responses of w'' = (k_s v - w) / T^2 - 2 d w' / T (d < 1):
 *   w(t) = k_s 7 S(t) + k_s 1 S(t - 1),
 *   S(t) = 1 - exp(-d t / T) (cos(w_d t) + d / sqrt(1 - d^2) sin(w_d t)),
 *   w_d = sqrt(1 - d^2) / T,
 * computed here from the scene's T, d, k_s, not from the code under test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render/render_internal.h"
#include "levitator/scene.h"
#include "run/run.h"
#include "render_fixture.h"
#include "hud_no_current.h"
#include "record_fixture.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define T_SNAP 1.5   /* s: 0.5 s into the 8 V step, the fan still accelerating */

/* The recorder's capture (record_fixture.h) and the chart's history up to
 * the snapshot, as the recorder keeps it. */
typedef struct {
    Capture c;
    LevrHistory hist;
} ChartCapture;

static int observe(void *ctx, const LevSample *s, char *err, size_t n)
{
    ChartCapture *cc = ctx;
    if (!cc->c.have)
        levr_history_push_sample(&cc->hist, s);
    return capture_observe(&cc->c, s, err, n);
}

static LevModel m;
static ChartCapture chart;
static char png[96];

/* Simulate the pulse scene to T_SNAP; the recorder writes its snapshot (the
 * PNG a user gets from --snapshot) to png, kept when LEV_KEEP_PNG is set. */
static int setup(void **state)
{
    (void)state;
    char err[1024];
    const char *sets[] = {"duration=1.5"};
    if (levs_scene_load("scenes/balltube_tud_pulse.yaml", sets, 1, &m, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    double t = T_SNAP;
    snprintf(png, sizeof png, "/tmp/test_render_pt2_%ld.png", (long)getpid());
    const char *paths[] = {png};
    LevrRecordOptions o = {.n_snapshots = 1, .snapshot_t = &t, .snapshot_path = paths, .quiet = true};
    chart.c = (Capture){.t_snap = t, .half_dt = 0.5 * m.dt};
    levr_history_init(&chart.hist, m.render.chart.window);
    if (record_run(&m, &o, &chart.c.rec, (LevObserver){&chart, observe}, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return chart.c.have ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    if (!getenv("LEV_KEEP_PNG"))
        unlink(png);
    else
        fprintf(stderr, "test_render_pt2: snapshot kept in %s\n", png);
    lev_model_free(&m);
    return 0;
}

/* unit step response of the PT2 law (d < 1), 0 before the step */
static double pt2_step(double t, double T, double d)
{
    if (t <= 0)
        return 0.0;
    double wd = sqrt(1 - d * d) / T;
    return 1 - exp(-d * t / T) * (cos(wd * t) + d / sqrt(1 - d * d) * sin(wd * t));
}

/* The draw data: volts, the fan in rpm, no current; the fan speed value. */
static void test_pt2_labels(void **state)
{
    (void)state;
    static LevrFrame f;
    assert_int_equal(m.p.motor_model, LEV_MOTOR_PT2);
    levr_frame_fill(&m, &chart.c.s, &f);
    assert_string_equal(f.u_unit, "V");
    assert_string_equal(f.u_symbol, "V");
    assert_string_equal(f.act_label, "fan");
    assert_string_equal(f.act_unit, "rpm");
    assert_true(f.no_current);
    assert_true(isnan(f.i_a));
    assert_true(f.i_max == 0 && !f.sat_current);
    assert_true(fabs(f.v - 8.0) < 1e-9);   /* V: the pulse's level */
    double T = m.p.T_m, d = m.p.d_m, ks = m.p.k_s;
    assert_true(d > 0 && d < 1);
    double w = ks * 7.0 * pt2_step(chart.c.s.t, T, d) + ks * 1.0 * pt2_step(chart.c.s.t - 1.0, T, d);
    print_message("t %.4f s: fan %.5f rad/s (step responses %.5f), %.1f rpm, v %.3f %s\n", chart.c.s.t,
                  f.omega, w, f.omega * 60 / (2 * M_PI), f.v, f.u_unit);
    /* rad/s; one step (1 ms) late would be about 0.05 rad/s off here */
    assert_true(fabs(f.omega - w) < 5e-3);

    /* the DC motor of the same sample keeps its current */
    LevModel dc;
    lev_model_default(&dc);
    LevSample s = chart.c.s;
    s.i_a = 0.05;
    levr_frame_fill(&dc, &s, &f);
    assert_false(f.no_current);
    assert_true(f.i_a == 0.05);
}

/* The picture: the pt2 HUD is one row (no current) shorter than the same
 * sample's with a current row; the snapshot the recorder wrote is that
 * frame; a current limit flag lights nothing, the voltage limit lights its
 * badge; a current chart has no trace. */
static void test_pt2_picture(void **state)
{
    (void)state;
    char err[512];
    LevrRenderer *r = levr_create(&m.render, err, sizeof err);
    assert_non_null(r);
    static LevrFrame f, dc;
    levr_frame_fill(&m, &chart.c.s, &f);
    dc = f;   /* the same values with a current row (a DC motor's frame) */
    dc.no_current = false;
    dc.i_a = 0.0;
    HudNoCurrent hud;
    hud_no_current_check(r, &f, &dc, png, "pt2", "V limit", &hud);
    const uint8_t *px;
    int w = hud.w, h = hud.h, x0 = hud.x0;
    Layout L = hud.L, Ld = hud.Ld;
    /* the same flag on the frame with a current row lights its I limit
     * badge: the count above can see one */
    dc.sat_voltage = false;
    dc.sat_current = true;
    assert_int_equal(levr_draw(r, &dc), 0);
    px = levr_pixels(r, NULL, NULL);
    int n_dc = count_rgb(px, w, x0, 0, w, (int)(Ld.hud[1] + Ld.hud[3]), C_WARN, 3, NULL, NULL);
    print_message("red HUD px with a current row and its limit: %d\n", n_dc);
    assert_true(n_dc >= hud.badge[0] + 150);

    /* render.chart.right current: no trace in the plot area (the chart's
     * current colour, render_chart.c); the frame with a current row draws
     * its i_a = 0 trace there */
    const Rgba c_i = {0.86f, 0.56f, 1.00f, 1};
    f.sat_voltage = f.sat_current = false;
    f.chart.right = LEV_CHART_CURRENT;
    /* -1 .. 1 A: a current of 0 in the middle, clear of the height trace (the
     * ball is near the grille, at the chart's bottom) */
    f.chart.right_range[0] = -1.0;
    f.chart.right_range[1] = 1.0;
    f.chart.n_right_range = 2;
    levr_history_fill(&chart.hist, &f);
    dc = f;
    dc.no_current = false;
    dc.i_a = 0.0;
    int tr[2];
    for (int k = 0; k < 2; k++) {
        const LevrFrame *g = k ? &dc : &f;
        levr_make_layout(r, g, &L);
        double a[4];
        levr_chart_area(r, &L, a);
        assert_true(a[2] > 0);
        assert_int_equal(levr_draw(r, g), 0);
        px = levr_pixels(r, NULL, NULL);
        if (getenv("LEV_KEEP_PNG")) {   /* the two charts, to look at */
            char path[96];
            snprintf(path, sizeof path, "/tmp/test_render_pt2_%ld_chart%d.png", (long)getpid(), k);
            if (levr_png_write(path, px, w, h, err, sizeof err) == 0)
                fprintf(stderr, "test_render_pt2: chart kept in %s\n", path);
        }
        tr[k] = count_rgb(px, w, (int)a[0], (int)a[1], (int)(a[0] + a[2]), (int)(a[1] + a[3]) + 2,
                          c_i, 40, NULL, NULL);
    }
    print_message("current-coloured px in the plot area: pt2 %d, with a current %d (%d samples)\n",
                  tr[0], tr[1], f.n_history);
    assert_int_equal(tr[0], 0);
    assert_true(tr[1] > 50);
    levr_destroy(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pt2_labels),
        cmocka_unit_test(test_pt2_picture),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
