/* The sampler's saved state (levc_sampler_state_save/load): a sampler loaded
 * with another one's bytes goes on exactly as the saved one does (sample
 * clock, held command, the noisy, delayed readings in flight, the sensor's
 * random generator), and bytes that are not a sampler's of this sensor --
 * another delay, garbage -- are refused and leave the sampler as it was. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "levitator/control.h"

#define DT 1e-3   /* s, the physics step the sampler is ticked at */

/* A noisy, quantised, delayed height sensor with a noisy tachometer, read
 * every 4 ms by a 10 ms controller: the ring buffer holds readings in flight. */
static void sensor_model(LevModel *m, double delay)
{
    lev_model_default(m);
    m->sensor.period = 4e-3;
    m->sensor.noise_std = 1e-3;
    m->sensor.quantization = 1e-4;
    m->sensor.delay = delay;
    m->sensor.range_min = 0.0;
    m->sensor.range_max = 1.0;
    m->sensor.tachometer = true;
    m->sensor.tach_noise_std = 2.0;
    m->sensor.active = true;
}

static LevcSampler *sampler(const LevModel *m)
{
    char err[512];
    LevcSampler *s = levc_sampler_create(m, 0.01, 5.0, err, sizeof err);
    if (!s)
        fail_msg("%s", err);
    return s;
}

/* The true state at t: [i_a (A), omega (rad/s), y (m), vy (m/s)], a smooth
 * made-up flight (the sampler only reads it). */
static void truth_at(double t, double x[4])
{
    x[0] = 0.5 + 0.1 * sin(3.0 * t);
    x[1] = 300.0 + 10.0 * cos(t);
    x[2] = 0.3 + 0.05 * sin(2.0 * M_PI * t);
    x[3] = 0.05 * 2.0 * M_PI * cos(2.0 * M_PI * t);
}

/* Steps k0 .. k0 + n - 1 of a run: tick at t = k dt with the clamped command
 * applied over the last step; on a sample, hold a made-up law's command (it
 * reads the sample, so a wrong reading changes every later command). */
static void run(const LevModel *m, LevcSampler *s, long k0, long n, LevcTick *ticks, bool *due)
{
    for (long k = 0; k < n; k++) {
        double t = (double)(k0 + k) * DT, x[4];
        truth_at(t, x);
        memset(&ticks[k], 0, sizeof ticks[k]);
        due[k] = levc_sampler_tick(s, m, t, x, levc_sampler_u_sat(s), &ticks[k]);
        if (due[k])
            levc_sampler_hold(s, 5.0 + 40.0 * (ticks[k].setpoint - ticks[k].y) +
                                 0.01 * (ticks[k].w - 300.0) + 0.1 * ticks[k].v_avg);
    }
}

static void same_runs(const LevcTick *a, const bool *da, const LevcTick *b, const bool *db,
                      long n)
{
    for (long k = 0; k < n; k++) {
        if (da[k] != db[k])
            fail_msg("step %ld: a sample due in one run only", k);
        if (!da[k])
            continue;
        if (a[k].t != b[k].t || a[k].y != b[k].y || a[k].w != b[k].w ||
            a[k].setpoint != b[k].setpoint || a[k].v_avg != b[k].v_avg ||
            a[k].first != b[k].first)
            fail_msg("sample at step %ld differs: y %.17g vs %.17g, w %.17g vs %.17g, "
                     "v_avg %.17g vs %.17g", k, a[k].y, b[k].y, a[k].w, b[k].w, a[k].v_avg,
                     b[k].v_avg);
    }
}

enum { BEFORE = 1237, AFTER = 3000 };

/* Saved after BEFORE steps and loaded into a fresh sampler: the two go on
 * alike, sample for sample, and so do the held commands. */
static void test_roundtrip_goes_on_alike(void **state)
{
    (void)state;
    LevModel m;
    sensor_model(&m, 0.013);
    LevcSampler *a = sampler(&m), *b = sampler(&m);
    LevcTick *ta = calloc(AFTER, sizeof *ta), *tb = calloc(AFTER, sizeof *tb);
    bool *da = calloc(AFTER, sizeof *da), *db = calloc(AFTER, sizeof *db);
    assert_true(ta && tb && da && db);
    run(&m, a, 0, BEFORE, ta, da);
    size_t n = levc_sampler_state_size(a);
    assert_int_equal(n, levc_sampler_state_size(b));
    unsigned char *buf = malloc(n);
    assert_non_null(buf);
    levc_sampler_state_save(a, buf);
    assert_int_equal(levc_sampler_state_load(b, buf, n), 0);
    assert_true(levc_sampler_u(b) == levc_sampler_u(a));
    run(&m, a, BEFORE, AFTER, ta, da);
    run(&m, b, BEFORE, AFTER, tb, db);
    same_runs(ta, da, tb, db, AFTER);
    assert_true(levc_sampler_u(b) == levc_sampler_u(a));
    /* the fresh sampler would not have gone on alike (the test can tell) */
    LevcSampler *c = sampler(&m);
    LevcTick *tc = calloc(AFTER, sizeof *tc);
    bool *dc = calloc(AFTER, sizeof *dc);
    assert_true(tc && dc);
    run(&m, c, BEFORE + AFTER, AFTER, tc, dc);
    run(&m, b, BEFORE + AFTER, AFTER, tb, db);
    bool differs = false;
    for (long k = 0; k < AFTER && !differs; k++)
        differs = dc[k] && db[k] && tc[k].y != tb[k].y;
    assert_true(differs);
    free(tc);
    free(dc);
    levc_sampler_destroy(c);
    free(buf);
    free(ta);
    free(tb);
    free(da);
    free(db);
    levc_sampler_destroy(a);
    levc_sampler_destroy(b);
}

/* Refused: a sampler with another sensor delay (another ring buffer), bytes
 * of the right size that are not a saved sampler, a short buffer.  The
 * sampler refusing them goes on as its untouched twin does. */
static void test_foreign_bytes_refused(void **state)
{
    (void)state;
    LevModel m, other;
    sensor_model(&m, 0.013);
    sensor_model(&other, 0.101);
    LevcSampler *s = sampler(&m), *twin = sampler(&m), *o = sampler(&other);
    LevcTick *ts = calloc(AFTER, sizeof *ts), *tt = calloc(AFTER, sizeof *tt);
    bool *ds = calloc(AFTER, sizeof *ds), *dt = calloc(AFTER, sizeof *dt);
    assert_true(ts && tt && ds && dt);
    run(&m, s, 0, BEFORE, ts, ds);
    run(&m, twin, 0, BEFORE, tt, dt);
    run(&other, o, 0, BEFORE, ts, ds);

    size_t no = levc_sampler_state_size(o), n = levc_sampler_state_size(s);
    assert_true(no != n);
    unsigned char *bo = malloc(no), *junk = malloc(n);
    assert_true(bo && junk);
    levc_sampler_state_save(o, bo);
    assert_int_equal(levc_sampler_state_load(s, bo, no), -1);
    memset(junk, 0xff, n);   /* counters and ring-buffer indices of -1 */
    assert_int_equal(levc_sampler_state_load(s, junk, n), -1);
    levc_sampler_state_save(s, junk);
    assert_int_equal(levc_sampler_state_load(s, junk, n - 1), -1);

    run(&m, s, BEFORE, AFTER, ts, ds);
    run(&m, twin, BEFORE, AFTER, tt, dt);
    same_runs(ts, ds, tt, dt, AFTER);
    free(bo);
    free(junk);
    free(ts);
    free(tt);
    free(ds);
    free(dt);
    levc_sampler_destroy(s);
    levc_sampler_destroy(twin);
    levc_sampler_destroy(o);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roundtrip_goes_on_alike),
        cmocka_unit_test(test_foreign_bytes_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
