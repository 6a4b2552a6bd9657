/* What the HUD, chart and markers show, checked on pixels: the strip chart
 * spans its whole window at dt = 1 ms and 5 ms; the setpoint marker sits on
 * the ruler at the setpoint; the voltage and current limit badges light up
 * when saturated (hand-built frames and scenes/saturation.yaml simulated);
 * the wall glow and the top view show the side touched; no "-0.0" in the
 * HUD; the model label appears when set.  Positions come from the layout
 * (render_internal.h) and levr_project, colours from the overlay's palette. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render/render_internal.h"
#include "levitator/scene.h"
#include "run/run.h"
#include "overlay_pixels.h"
#include "record_fixture.h"
#include "render_fixture.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- the chart's window ---------------------------------------------------- */

/* 10 s at dt of a sphere held at 500 mm, open loop (range 0 .. 1 m, so the
 * trace runs at mid height): the cyan trace must reach both ends of the plot
 * area.  Before the fix, dt = 1 ms left the first 18 % of the plot empty. */
static void check_chart_window(LevrRenderer *r, double dt)
{
    LevModel m;
    lev_model_default(&m);
    m.render.chart.right = LEV_CHART_NONE;
    static LevrFrame f;
    static LevrHistory h;
    levr_history_init(&h, 5.0);
    LevSample s;
    memset(&s, 0, sizeof s);
    s.quat[0] = 1;
    s.setpoint = NAN;
    long n = lround(10.0 / dt);
    for (long k = 0; k <= n; k++) {
        s.t = k * dt;
        s.y = 0.5;
        s.pos[1] = 0.5 + m.p.radius;
        s.v = s.v_cmd = 3;
        s.i_a = 0.05;
        levr_history_push_sample(&h, &s);
    }
    levr_frame_fill(&m, &s, &f);
    levr_history_fill(&h, &f);
    assert_int_equal(levr_draw(r, &f), 0);
    int w, hh;
    const uint8_t *px = levr_pixels(r, &w, &hh);
    Layout L;
    levr_make_layout(r, &f, &L);
    double a[4];
    levr_chart_area(r, &L, a);
    assert_true(a[2] > 50);
    int row = (int)floor(a[1] + 0.5 * a[3]);
    int left = -1, right = -1;
    for (int x = (int)a[0] - 3; x < (int)(a[0] + a[2]) + 3; x++)
        for (int y = row - 2; y <= row + 2; y++)
            if (near_rgb(px + 4 * ((size_t)y * w + x), C_Y, 40)) {
                if (left < 0)
                    left = x;
                right = x;
            }
    print_message("dt %g: trace x %d .. %d, plot %.1f .. %.1f\n", dt, left, right, a[0], a[0] + a[2]);
    assert_true(left >= 0);
    assert_true(left <= a[0] + 2);
    assert_true(right >= a[0] + a[2] - 3);
}

static void test_chart_window(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(640, 480);
    check_chart_window(r, 0.001);
    check_chart_window(r, 0.005);
    levr_destroy(r);
}

/* ---- the chart's ranges ------------------------------------------------------- */

/* A frame after 6 s of history: y(t) and setpoint(t) from the callbacks. */
static void ranges_of(LevrFrame *f, double (*y)(double), double (*sp)(double), double out_l[2],
                      double out_r[2])
{
    LevModel m;
    lev_model_default(&m);
    static LevrHistory h;
    levr_history_init(&h, 5.0);
    LevSample s;
    memset(&s, 0, sizeof s);
    s.quat[0] = 1;
    for (int k = 0; k <= 600; k++) {
        s.t = 0.01 * k;
        s.y = y(s.t);
        s.setpoint = sp ? sp(s.t) : NAN;
        s.v = s.v_cmd = 3;
        s.i_a = 0.2 + 0.1 * sin(s.t);
        levr_history_push_sample(&h, &s);
    }
    levr_frame_fill(&m, &s, f);
    f->chart = m.render.chart;
    levr_history_fill(&h, f);
    levr_chart_ranges(f, out_l, out_r);
}

static double y_hover(double t) { return 0.2 + 0.002 * sin(7 * t); }   /* 198 .. 202 mm */
static double sp_200(double t) { (void)t; return 0.2; }
static double y_step(double t) { return t < 3 ? 0.2 : 0.5; }
static double sp_step(double t) { return t < 3 ? 0.2 : 0.5; }

/* Closed loop at 200 +- 2 mm: the auto range is 190 .. 210 mm (pad 5 mm, four
 * 5 mm steps), so millimetres show; a 200 -> 500 mm step in the window gets a
 * range holding both with 5 mm to spare, four round steps from a multiple of
 * half a step, less than 450 mm (150 .. 550 mm); open loop 0 .. tube length; given
 * ranges are used as they are; radial 0 .. 1.2 x 3.5 mm; current around its
 * values. */
static void test_chart_ranges(void **state)
{
    (void)state;
    static LevrFrame f;
    double l[2], r[2];
    ranges_of(&f, y_hover, sp_200, l, r);
    print_message("hover: %.4f .. %.4f m, %.2f .. %.2f V\n", l[0], l[1], r[0], r[1]);
    assert_true(fabs(l[0] - 0.19) < 1e-9 && fabs(l[1] - 0.21) < 1e-9);
    assert_true(r[0] == 0 && r[1] == f.v_max);
    ranges_of(&f, y_step, sp_step, l, r);
    print_message("step: %.4f .. %.4f m\n", l[0], l[1]);
    assert_true(l[0] <= 0.2 - 0.005 && l[1] >= 0.5 + 0.005 && l[1] - l[0] <= 0.45);
    double step = (l[1] - l[0]) / 4, q = step / pow(10, floor(log10(step)));
    assert_true(fabs(q - 1) < 1e-9 || fabs(q - 2) < 1e-9 || fabs(q - 5) < 1e-9);
    assert_true(fabs(remainder(l[0], step / 2)) < 1e-9);
    ranges_of(&f, y_hover, NULL, l, r);   /* open loop */
    assert_true(l[0] == 0 && l[1] == f.tube_length);
    f.chart.n_left_range = 2;
    f.chart.left_range[0] = 0.15;
    f.chart.left_range[1] = 0.35;
    f.chart.n_right_range = 2;
    f.chart.right_range[0] = 1;
    f.chart.right_range[1] = 5;
    levr_chart_ranges(&f, l, r);
    assert_true(l[0] == 0.15 && l[1] == 0.35 && r[0] == 1 && r[1] == 5);
    f.chart.n_left_range = f.chart.n_right_range = 0;
    f.chart.left = LEV_CHART_RADIAL;
    f.chart.right = LEV_CHART_CURRENT;
    levr_chart_ranges(&f, l, r);
    print_message("radial %.4f .. %.4f m, current %.2f .. %.2f A\n", l[0], l[1], r[0], r[1]);
    assert_true(l[0] == 0 && fabs(l[1] - 1.2 * (f.tube_radius - f.sphere_radius)) < 1e-12);
    assert_true(r[0] <= 0.1 && r[1] >= 0.3 && r[1] <= 0.6);
}

/* ---- the setpoint marker ----------------------------------------------------- */

/* Setpoint 300 mm, sphere just above it, track camera: the green marker's
 * rows centre on the row where the ruler's 300 mm tick projects (the sphere's
 * lowest point at 300 mm would touch it), not one radius (25 mm, ~70 px) up. */
static void test_setpoint_marker(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(480, 360);
    static LevrFrame f;
    fixture_frame(&f, 0.32, 0, "track");
    f.setpoint = 0.30;
    assert_int_equal(levr_draw(r, &f), 0);
    int w, h;
    const uint8_t *px = levr_pixels(r, &w, &h);
    double sx = -(f.tube_radius + RIG_WALL + RIG_SCALE_GAP);
    double tick[3] = {sx, 0.30, 0}, mid[3] = {sx + 0.008, 0.30, 0}, gx, gy, mx, my;
    assert_int_equal(levr_project(r, &f, LEVR_VIEW_CLOSEUP, tick, &gx, &gy), 0);
    assert_int_equal(levr_project(r, &f, LEVR_VIEW_CLOSEUP, mid, &mx, &my), 0);
    double cx, cy;
    int n = count_rgb(px, w, (int)gx - 2, (int)gy - 90, (int)mx + 25, (int)gy + 90, C_SETPT, 40, &cx, &cy);
    print_message("marker: %d px, centre row %.2f; ruler 300 mm at row %.2f\n", n, cy, gy);
    assert_true(n >= 10);
    assert_true(fabs(cy - gy) <= 1.5);
    levr_destroy(r);
}

/* ---- saturation ---------------------------------------------------------------- */

/* The same frame drawn with and without sat_voltage / sat_current: each
 * flag adds a red badge (C_WARN) in the HUD of >= 150 px at 640x480. */
static void test_limit_badges(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(640, 480);
    static LevrFrame f;
    fixture_frame(&f, 0.4, 0, "split");
    f.contacts = 0;
    int n[3];
    for (int k = 0; k < 3; k++) {
        f.sat_voltage = k == 1;
        f.sat_current = k == 2;
        assert_int_equal(levr_draw(r, &f), 0);
        int w, h;
        const uint8_t *px = levr_pixels(r, &w, &h);
        Layout L;
        levr_make_layout(r, &f, &L);
        n[k] = count_rgb(px, w, (int)L.column_x, 0, w, (int)(L.hud[1] + L.hud[3]), C_WARN, 3, NULL, NULL);
    }
    print_message("red HUD px: none %d, V limit %d, I limit %d\n", n[0], n[1], n[2]);
    assert_true(n[1] >= n[0] + 150);
    assert_true(n[2] >= n[0] + 150);
    levr_destroy(r);
}

/* scenes/saturation.yaml at 3 s (12 V commanded, 9 V and 0.4 A limits): the
 * snapshot the recorder writes has both badges lit: >= 300 red px more in the
 * HUD than the same sample drawn with the flags cleared. */
static void test_saturation_scene(void **state)
{
    (void)state;
    char err[1024], png[64];
    const char *sets[] = {"duration=3.01"};
    LevModel m;
    assert_int_equal(levs_scene_load("scenes/saturation.yaml", sets, 1, &m, err, sizeof err), 0);
    double t = 3.0;
    snprintf(png, sizeof png, "/tmp/test_render_hud_%ld.png", (long)getpid());
    Capture c;
    if (record_snapshot(&m, t, png, &c, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(c.have);
    assert_true(c.s.sat_voltage && c.s.sat_current);   /* the scene saturates at 3 s */
    uint8_t *snap = NULL;
    int w = 0, h = 0;
    assert_int_equal(levr_png_read(png, &snap, &w, &h, err, sizeof err), 0);
    unlink(png);

    LevrRenderer *r = levr_create(&m.render, err, sizeof err);
    assert_non_null(r);
    static LevrFrame f;
    levr_frame_fill(&m, &c.s, &f);
    f.sat_voltage = f.sat_current = false;
    assert_int_equal(levr_draw(r, &f), 0);
    const uint8_t *plain = levr_pixels(r, NULL, NULL);
    Layout L;
    levr_make_layout(r, &f, &L);
    int y1 = (int)(L.hud[1] + L.hud[3]);
    int n_snap = count_rgb(snap, w, (int)L.column_x, 0, w, y1, C_WARN, 3, NULL, NULL);
    int n_plain = count_rgb(plain, w, (int)L.column_x, 0, w, y1, C_WARN, 3, NULL, NULL);
    print_message("saturation.yaml at 3 s: red HUD px %d (badges off: %d)\n", n_snap, n_plain);
    assert_true(n_snap >= n_plain + 300);
    free(snap);
    levr_destroy(r);
    lev_model_free(&m);
}

/* ---- wall contact: the side touched -------------------------------------------- */

/* Touching the wall on the camera's right (+x, rotated by the azimuth) and
 * then on its left: the red pixels of the close-up (the glow) and of the top
 * view lie right, then left, of the sphere's centre and of the top view's
 * centre. */
static void test_wall_side(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(640, 480);
    static LevrFrame f;
    double play = 0.0285 - 0.025, az = LEVR_CAMERA_AZIMUTH;
    double glow_x[2], top_x[2], centre_x[2];
    for (int side = 0; side < 2; side++) {
        double sgn = side == 0 ? 1 : -1;
        fixture_frame(&f, 0.3, 0, "split");
        /* the camera's right in world (x, z): (cos az, -sin az) */
        f.sphere_pos[0] = sgn * play * cos(az);
        f.sphere_pos[2] = -sgn * play * sin(az);
        f.contacts = LEV_CONTACT_WALL;
        assert_int_equal(levr_draw(r, &f), 0);
        int w, h;
        const uint8_t *px = levr_pixels(r, &w, &h);
        Layout L;
        levr_make_layout(r, &f, &L);
        double gx, gy, my;
        assert_int_equal(levr_project(r, &f, LEVR_VIEW_CLOSEUP, f.sphere_pos, &gx, &gy), 0);
        centre_x[side] = gx;
        Rgba glow = {1.0f, 0.22f, 0.12f, 1};
        int n = count_rgb(px, w, (int)L.cam[1].vp[0], (int)gy - 40, (int)L.column_x, (int)gy + 40,
                          glow, 90, &glow_x[side], &my);
        assert_true(n >= 5);
        /* the top view: right of the pills, below the HUD rows (its red arc) */
        double tx0 = L.hud[0] - 70, ty1 = L.hud[1] + L.hud[3];
        n = count_rgb(px, w, (int)tx0, (int)(ty1 - 70), (int)L.hud[0], (int)ty1, C_WARN, 30,
                      &top_x[side], &my);
        assert_true(n >= 5);
    }
    print_message("glow x %.1f | %.1f around sphere x %.1f | %.1f; top view red x %.1f | %.1f\n",
                  glow_x[0], glow_x[1], centre_x[0], centre_x[1], top_x[0], top_x[1]);
    assert_true(glow_x[0] > centre_x[0] + 5);
    assert_true(glow_x[1] < centre_x[1] - 5);
    assert_true(top_x[0] > top_x[1] + 10);
    levr_destroy(r);
}

/* ---- text ------------------------------------------------------------------------ */

static void test_no_negative_zero(void **state)
{
    (void)state;
    char b[32];
    levr_fmt_fixed(b, sizeof b, 1, -0.0);
    assert_string_equal(b, "0.0");
    levr_fmt_fixed(b, sizeof b, 1, -0.00001 * 1000);   /* -0.01 mm */
    assert_string_equal(b, "0.0");
    levr_fmt_fixed(b, sizeof b, 3, -0.0004);
    assert_string_equal(b, "0.000");
    levr_fmt_fixed(b, sizeof b, 0, -0.4);
    assert_string_equal(b, "0");
    levr_fmt_fixed(b, sizeof b, 1, -1.25);
    assert_string_equal(b, "-1.2");
    levr_fmt_fixed(b, sizeof b, 1, -10.0);
    assert_string_equal(b, "-10.0");
    /* a sphere 10 um below the grille (contact penetration) draws the HUD of
     * one exactly at 0: "0.0 mm", not "-0.0 mm" */
    LevrRenderer *r = make_renderer(320, 240);
    static LevrFrame f;
    fixture_frame(&f, 0.0, 0, "split");
    assert_int_equal(levr_draw(r, &f), 0);
    size_t n = 320 * 240 * 4;
    uint8_t *zero = malloc(n);
    memcpy(zero, levr_pixels(r, NULL, NULL), n);
    f.y = -0.00001;
    assert_int_equal(levr_draw(r, &f), 0);
    assert_memory_equal(zero, levr_pixels(r, NULL, NULL), n);
    f.y = -0.001;   /* -1.0 mm does print its sign: the images differ */
    assert_int_equal(levr_draw(r, &f), 0);
    assert_true(memcmp(zero, levr_pixels(r, NULL, NULL), n) != 0);
    free(zero);
    levr_destroy(r);
}

static void test_model_label(void **state)
{
    (void)state;
    LevrRenderer *r = make_renderer(640, 480);
    static LevrFrame f;
    fixture_frame(&f, 0.3, 0, "split");
    assert_int_equal(levr_draw(r, &f), 0);
    size_t n = 640 * 480 * 4;
    uint8_t *plain = malloc(n);
    memcpy(plain, levr_pixels(r, NULL, NULL), n);
    snprintf(f.model_label, sizeof f.model_label, "fan: paper, motor: paper");
    assert_int_equal(levr_draw(r, &f), 0);
    const uint8_t *px = levr_pixels(r, NULL, NULL);
    Layout L;
    levr_make_layout(r, &f, &L);
    /* the label's text: pixels differ in the HUD's first line */
    int diff = 0, y0 = (int)L.hud[1], y1 = (int)(L.hud[1] + r->font[0].ascent + 6);
    for (int y = y0; y < y1; y++)
        for (int x = (int)L.column_x; x < 640; x++)
            diff += memcmp(plain + 4 * ((size_t)y * 640 + x), px + 4 * ((size_t)y * 640 + x), 3) != 0;
    print_message("label: %d px changed in the HUD's first line\n", diff);
    assert_true(diff >= 50);
    free(plain);
    levr_destroy(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chart_window),
        cmocka_unit_test(test_chart_ranges),
        cmocka_unit_test(test_setpoint_marker),
        cmocka_unit_test(test_limit_badges),
        cmocka_unit_test(test_saturation_scene),
        cmocka_unit_test(test_wall_side),
        cmocka_unit_test(test_no_negative_zero),
        cmocka_unit_test(test_model_label),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
