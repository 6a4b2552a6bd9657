/* Saving and restoring a state (lev_state_save/load, lev_session_save/load):
 * a run stepped on from a restored state, in the same state object or in a
 * fresh one of the same model, equals the uninterrupted run bit for bit --
 * under a seeded disturbance rubbing the sphere along the wall (spin,
 * friction, the random generator), with the PID and LQR controllers and a
 * noisy, delayed sensor, and through bounces (contacts carried across the
 * save).  Blobs of another scene or garbage are refused and leave the state
 * as it was. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/scene.h"
#include "levitator/session.h"
#include "levitator/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void load(const char *path, const char *const *sets, int n, LevModel *m)
{
    char err[1024];
    if (levs_scene_load(path, sets, n, m, err, sizeof err) != 0)
        fail_msg("%s", err);
}

static void step_n(const LevModel *m, LevState *st, long n)
{
    char err[512];
    for (long k = 0; k < n; k++)
        if (lev_step(m, st, err, sizeof err) != 0)
            fail_msg("%s", err);
}

/* The samples of `n` steps after the current state, into out[0 .. n-1]. */
static void trace(const LevModel *m, LevState *st, long n, LevSample *out)
{
    char err[512];
    for (long k = 0; k < n; k++) {
        if (lev_step(m, st, err, sizeof err) != 0)
            fail_msg("%s", err);
        lev_sample(m, st, &out[k]);
    }
}

static void same_samples(const LevSample *a, const LevSample *b, long n)
{
    for (long k = 0; k < n; k++) {
        if (memcmp(&a[k], &b[k], sizeof a[k]) != 0)
            fail_msg("sample %ld (t = %.6f s) differs: y %.17g vs %.17g, omega %.17g vs %.17g,"
                     " quat[1] %.17g vs %.17g", k, a[k].t, a[k].y, b[k].y, a[k].omega,
                     b[k].omega, a[k].quat[1], b[k].quat[1]);
    }
}

/* Step `before`, save, record `after` steps; restore into the same state and
 * into a fresh one, and record again. */
static void roundtrip(const char *scene, const char *const *sets, int n_sets, long before,
                      long after, bool want_spin)
{
    LevModel m;
    load(scene, sets, n_sets, &m);
    char err[512];
    LevState *st = lev_state_create(&m, err, sizeof err);
    if (!st)
        fail_msg("%s", err);
    step_n(&m, st, before);
    size_t n = lev_state_size(st);
    assert_true(n > 0);
    void *buf = malloc(n);
    assert_non_null(buf);
    if (lev_state_save(st, buf, n, err, sizeof err) != 0)
        fail_msg("%s", err);
    LevSample *a = calloc((size_t)after, sizeof *a), *b = calloc((size_t)after, sizeof *b),
              *c = calloc((size_t)after, sizeof *c);
    assert_true(a && b && c);
    trace(&m, st, after, a);

    if (lev_state_load(st, buf, n, err, sizeof err) != 0)
        fail_msg("%s", err);
    trace(&m, st, after, b);
    same_samples(a, b, after);

    LevState *fresh = lev_state_create(&m, err, sizeof err);
    assert_non_null(fresh);
    if (lev_state_load(fresh, buf, n, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(lev_step_count(fresh), before);
    trace(&m, fresh, after, c);
    same_samples(a, c, after);

    if (want_spin) {   /* the case exercised what it means to: a spinning sphere */
        double w = 0.0;
        for (long k = 0; k < after; k++)
            w = fmax(w, fabs(a[k].angvel[0]) + fabs(a[k].angvel[1]) + fabs(a[k].angvel[2]));
        assert_true(w > 0.1);
    }
    lev_state_destroy(fresh);
    lev_state_destroy(st);
    free(a);
    free(b);
    free(c);
    free(buf);
    lev_model_free(&m);
}

static void wall_rub_roundtrip(void **s)
{
    (void)s;
    /* 4 s in: the disturbance has pushed it to the wall, where it rolls */
    roundtrip("scenes/wall_contact.yaml", NULL, 0, 4000, 3000, true);
}

static void pid_roundtrip(void **s)
{
    (void)s;
    const char *sets[] = {"sensor.delay=0.003"};
    roundtrip("scenes/pid_disturbance.yaml", sets, 1, 1234, 2000, false);
}

static void lqr_roundtrip(void **s)
{
    (void)s;
    roundtrip("scenes/lqr_setpoints.yaml", NULL, 0, 2501, 2000, false);
}

static void bounce_roundtrip(void **s)
{
    (void)s;
    /* freefall: saved in the middle of the bounces on the grille */
    LevModel m;
    load("scenes/freefall.yaml", NULL, 0, &m);
    long steps = lround(m.duration / m.dt);
    lev_model_free(&m);
    for (long at = steps / 4; at < steps / 2; at += steps / 16 + 1)
        roundtrip("scenes/freefall.yaml", NULL, 0, at, steps / 4, false);
}

static void refuses_foreign_blobs(void **s)
{
    (void)s;
    LevModel m1, m2;
    load("scenes/hover.yaml", NULL, 0, &m1);
    const char *sets[] = {"dt=0.002"};
    load("scenes/hover.yaml", sets, 1, &m2);
    char err[512];
    LevState *a = lev_state_create(&m1, err, sizeof err);
    LevState *b = lev_state_create(&m2, err, sizeof err);
    assert_true(a && b);
    step_n(&m1, a, 10);
    size_t n = lev_state_size(a);
    unsigned char *buf = malloc(n);
    assert_int_equal(lev_state_save(a, buf, n - 1, err, sizeof err), -1);   /* too small */
    assert_int_equal(lev_state_save(a, buf, n, err, sizeof err), 0);
    /* another dt */
    err[0] = '\0';
    assert_int_equal(lev_state_load(b, buf, n, err, sizeof err), -1);
    assert_non_null(strstr(err, "another scene"));
    assert_int_equal(lev_step_count(b), 0);
    /* truncated, garbage */
    assert_int_equal(lev_state_load(a, buf, n - 8, err, sizeof err), -1);
    assert_int_equal(lev_state_load(a, buf, 4, err, sizeof err), -1);
    buf[0] ^= 0xff;
    assert_int_equal(lev_state_load(a, buf, n, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a saved state"));
    assert_int_equal(lev_step_count(a), 10);
    free(buf);
    lev_state_destroy(a);
    lev_state_destroy(b);
    lev_model_free(&m1);
    lev_model_free(&m2);
}

/* The session: the held voltage and the summary's statistics come back too. */
static void session_roundtrip(void **s)
{
    (void)s;
    char err[1024];
    const char *sets[] = {"duration=3", "initial.y=0.1"};
    LevSession *a = lev_session_open("scenes/hover.yaml", sets, 2, err, sizeof err);
    LevSession *b = lev_session_open("scenes/hover.yaml", sets, 2, err, sizeof err);
    assert_true(a && b);
    LevObs o, p;
    memset(&o, 0, sizeof o);   /* the padding after contacts too: compared bytewise below */
    memset(&p, 0, sizeof p);
    for (int k = 0; k < 700; k++)
        assert_int_equal(lev_session_step(a, 3.0 + 0.5 * sin(0.01 * k), &o, err, sizeof err), 0);
    size_t n = lev_session_state_size(a);
    void *buf = malloc(n);
    assert_int_equal(lev_session_save(a, buf, n, err, sizeof err), 0);
    assert_int_equal(lev_session_load(b, buf, n, err, sizeof err), 0);
    assert_true(lev_session_obs(b)->t == o.t && lev_session_obs(b)->y == o.y);
    assert_int_equal(lev_session_steps_left(b), lev_session_steps_left(a));
    for (int k = 700; k < 2000; k++) {
        double v = 3.3 + 0.5 * sin(0.01 * k);
        assert_int_equal(lev_session_step(a, v, &o, err, sizeof err), 0);
        assert_int_equal(lev_session_step(b, v, &p, err, sizeof err), 0);
        assert_memory_equal(&o, &p, sizeof o);
    }
    /* the summaries agree but for the wall time */
    char *ja = lev_session_summary_json(a), *jb = lev_session_summary_json(b);
    char *wa = strstr(ja, "\"wall_time\""), *wb = strstr(jb, "\"wall_time\"");
    assert_true(wa && wb && wa - ja == wb - jb);
    assert_memory_equal(ja, jb, (size_t)(wa - ja));
    lev_session_free(ja);
    lev_session_free(jb);
    free(buf);
    lev_session_close(a);
    lev_session_close(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(wall_rub_roundtrip),   cmocka_unit_test(pid_roundtrip),
        cmocka_unit_test(lqr_roundtrip),        cmocka_unit_test(bounce_roundtrip),
        cmocka_unit_test(refuses_foreign_blobs), cmocka_unit_test(session_roundtrip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
