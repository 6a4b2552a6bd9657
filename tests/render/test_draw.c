/* The strip-chart history ring (draw.h): window trimming, wrap-around of
 * the ring, order oldest-first, thinning of samples closer than the spacing;
 * expectations computed by hand from the rules in draw.h. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/draw.h"

#include <math.h>
#include <string.h>

static LevrHistory h;
static LevrFrame f;

static void test_empty(void **state)
{
    (void)state;
    levr_history_init(&h, 2.0);
    f.n_history = 99;
    levr_history_fill(&h, &f);
    assert_int_equal(f.n_history, 0);
    assert_true(f.history_window == 2.0);
    levr_history_init(&h, -1);   /* no window: the default */
    assert_true(h.window == LEV_HISTORY_WINDOW);
}

/* Window 1 s, samples every 1/64 s (exact in binary) from 0 to 3 s: the
 * chart gets t = 2 .. 3 s (65 samples) and the one sample before, 127/64 s,
 * so the line reaches the left edge; oldest first. */
static void test_window_trimming(void **state)
{
    (void)state;
    levr_history_init(&h, 1.0);
    for (int k = 0; k <= 192; k++)
        levr_history_push(&h, k / 64.0, 0.001 * k, -k);
    levr_history_fill(&h, &f);
    assert_int_equal(f.n_history, 66);
    assert_true(f.history_window == 1.0);
    for (int i = 0; i < 66; i++) {
        int k = 127 + i;
        assert_true(f.hist_t[i] == k / 64.0);
        assert_true(f.hist_y[i] == 0.001 * k);
        assert_true(f.hist_v[i] == -k);
    }
    /* all inside the window: no extra sample */
    levr_history_init(&h, 1.0);
    for (int k = 0; k <= 10; k++)
        levr_history_push(&h, k / 64.0, k, k);
    levr_history_fill(&h, &f);
    assert_int_equal(f.n_history, 11);
    assert_true(f.hist_t[0] == 0 && f.hist_t[10] == 10 / 64.0);
}

/* 3000 samples 1/8 s apart through a ring of LEV_HISTORY_MAX = 1024 slots
 * (head wraps twice): window 100 s holds 801 samples (t = 274.875 .. 374.875)
 * plus one before, in order. */
static void test_wrap_around(void **state)
{
    (void)state;
    assert_int_equal(LEV_HISTORY_MAX, 1024);
    levr_history_init(&h, 100.0);   /* spacing 100 / 1022 s < 1/8 s: every sample kept */
    int n = 3000;
    for (int k = 0; k < n; k++)
        levr_history_push(&h, k / 8.0, k, 2 * k);
    assert_int_equal(h.n, LEV_HISTORY_MAX);
    assert_int_equal(h.head, (n - 1) % LEV_HISTORY_MAX);
    levr_history_fill(&h, &f);
    assert_int_equal(f.n_history, 802);
    for (int i = 0; i < f.n_history; i++) {
        int k = n - 802 + i;   /* 2198 .. 2999 */
        assert_true(f.hist_t[i] == k / 8.0);
        assert_true(f.hist_y[i] == k);
        assert_true(f.hist_v[i] == 2 * k);
    }
}

/* Window 255.5 s: spacing = window / (1024 - 2) = 0.25 s.  Samples every
 * 0.1 s: the newest slot takes each new sample until it lies >= 0.25 s after
 * the slot before it, then it is kept (the chart always ends at the current
 * sample):
 *   0 | 0 .1 | 0 .2 | 0 .3 | 0 .3 .4 | 0 .3 .5 | 0 .3 .6 | 0 .3 .6 .7
 * kept samples 0.3 s = ceil(0.25 / 0.1) steps apart, never closer than 0.25. */
static void test_thinning(void **state)
{
    (void)state;
    levr_history_init(&h, 255.5);
    assert_true(h.spacing == 0.25);
    for (int k = 0; k <= 7; k++)
        levr_history_push(&h, 0.1 * k, k, 10 * k);
    levr_history_fill(&h, &f);
    const int kept[4] = {0, 3, 6, 7};
    assert_int_equal(f.n_history, 4);
    for (int i = 0; i < 4; i++) {
        assert_true(f.hist_t[i] == 0.1 * kept[i]);
        assert_true(f.hist_y[i] == kept[i]);
        assert_true(f.hist_v[i] == 10 * kept[i]);
    }
}

/* The chart spans its whole window at every dt: after 20 s of samples at dt,
 * the oldest sample handed to the chart is at or before t - window (5 s),
 * the samples fit the frame, and none are closer than the spacing.  Before
 * the fix, dt = 1 ms kept samples 4 ms apart and the chart began at
 * t - 4.09 s. */
static void check_window_covered(double dt)
{
    levr_history_init(&h, 5.0);
    long n = lround(20.0 / dt);
    LevSample s;
    memset(&s, 0, sizeof s);
    for (long k = 0; k <= n; k++) {
        s.t = k * dt;
        s.y = 0.2;
        s.setpoint = k * dt < 10 ? 0.2 : 0.5;
        s.v_cmd = 12;
        s.i_a = 0.4;
        s.radial = 0.001;
        levr_history_push_sample(&h, &s);
    }
    levr_history_fill(&h, &f);
    double t_end = n * dt;
    print_message("dt %g: %d samples from t = %.4f (window starts %.4f)\n", dt, f.n_history,
                  f.hist_t[0], t_end - 5.0);
    assert_true(f.n_history <= LEV_HISTORY_MAX);
    assert_true(f.hist_t[0] <= t_end - 5.0 + 1e-9);
    assert_true(f.hist_t[f.n_history - 1] == t_end);
    for (int i = 1; i < f.n_history - 1; i++)
        assert_true(f.hist_t[i] - f.hist_t[i - 1] >= h.spacing - 1e-12);
    /* the other channels ride along */
    assert_true(f.hist_sp[f.n_history - 1] == 0.5 && f.hist_vcmd[0] == 12 && f.hist_i[0] == 0.4 &&
                f.hist_r[0] == 0.001);
}

static void test_window_every_dt(void **state)
{
    (void)state;
    const double dts[] = {1e-5, 1e-4, 1e-3, 2e-3, 3e-3, 4.9e-3, 5e-3, 7e-3, 1e-2};
    for (size_t k = 0; k < sizeof dts / sizeof dts[0]; k++)
        check_window_covered(dts[k]);
}

/* A time step back (a new run in the same ring) starts a new slot instead of
 * overwriting: t = 0, 1, then 0.5 -> three samples, the newest last. */
static void test_time_back(void **state)
{
    (void)state;
    levr_history_init(&h, 5.0);
    levr_history_push(&h, 0, 1, 1);
    levr_history_push(&h, 1, 2, 2);
    levr_history_push(&h, 0.5, 3, 3);
    levr_history_fill(&h, &f);
    assert_int_equal(f.n_history, 3);
    assert_true(f.hist_t[2] == 0.5 && f.hist_y[2] == 3);
}

/* render.measured: the log's heights at the frame's time and at every
 * history time, linear between samples, NaN outside the log; nothing without
 * a log (the renderer then draws no ghost). */
static void test_measured(void **state)
{
    (void)state;
    static LevrFrame f;
    LevModel m;
    lev_model_default(&m);
    memset(&f, 0, sizeof f);
    f.t = 0.0375;
    f.n_history = 3;
    f.hist_t[0] = 0.0;
    f.hist_t[1] = 0.0125;
    f.hist_t[2] = 0.2;
    levr_frame_measured(&m, &f);
    assert_false(f.has_measured);
    assert_true(isnan(f.measured_y));
    LevPair y[3] = {{0.0, 0.010}, {0.025, 0.020}, {0.05, 0.060}};
    m.measured_render = y;
    m.n_measured_render = 3;
    levr_frame_measured(&m, &f);
    assert_true(f.has_measured);
    assert_true(fabs(f.measured_y - 0.040) < 1e-12);     /* halfway from 20 to 60 mm */
    assert_true(fabs(f.hist_meas[0] - 0.010) < 1e-12);
    assert_true(fabs(f.hist_meas[1] - 0.015) < 1e-12);
    assert_true(isnan(f.hist_meas[2]));                  /* after the log's end */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty),
        cmocka_unit_test(test_window_trimming),
        cmocka_unit_test(test_wrap_around),
        cmocka_unit_test(test_thinning),
        cmocka_unit_test(test_time_back),
        cmocka_unit_test(test_window_every_dt),
        cmocka_unit_test(test_measured),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
