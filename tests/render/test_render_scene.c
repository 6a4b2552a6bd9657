/* The picture shows the physics: scenes are simulated to time T through the
 * recorder (as `levitator run SCENE --snapshot T=FILE.png` does), and the
 * sphere's pixels in the PNG sit where the simulated sample at T projects
 * through both cameras of the split view (levr_project), at three heights:
 * on the grille, rising through the tube, pinned against the cap. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "levitator/render.h"
#include "levitator/scene.h"
#include "run/run.h"
#include "sphere_check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct Capture {
    LevrRecorder *rec;
    double t_snap, half_dt;   /* s */
    int have;
    LevSample s;              /* the sample the snapshot was taken of */
} Capture;

static int observe(void *ctx, const LevSample *s, char *err, size_t n)
{
    Capture *c = ctx;
    /* the recorder's rule: the first sample with t >= T - dt / 2 */
    if (!c->have && s->t >= c->t_snap - c->half_dt) {
        c->s = *s;
        c->have = 1;
    }
    return levr_recorder_observe(c->rec, s, err, n);
}

static void check_scene(const char *scene, double t, double y_lo, double y_hi)
{
    char err[1024], dur[64], png[64];
    snprintf(dur, sizeof dur, "duration=%g", t + 0.01);
    const char *sets[] = {dur};
    LevModel m;
    assert_int_equal(levs_scene_load(scene, sets, 1, &m, err, sizeof err), 0);
    snprintf(png, sizeof png, "/tmp/test_render_scene_%ld.png", (long)getpid());
    const char *paths[] = {png};
    LevrRecordOptions o = {.n_snapshots = 1, .snapshot_t = &t, .snapshot_path = paths, .quiet = true};
    bool usage = false;
    Capture c = {.t_snap = t, .half_dt = 0.5 * m.dt};
    c.rec = levr_recorder_create(&m, &o, &usage, err, sizeof err);
    if (!c.rec)
        fail_msg("%s", err);
    LevObserver obs = {&c, observe};
    LevRunResult res;
    if (lev_run(&m, &obs, 1, NULL, &res, err, sizeof err) != 0 ||
        levr_recorder_finish(c.rec, err, sizeof err) != 0)
        fail_msg("%s", err);
    levr_recorder_destroy(c.rec);
    assert_true(c.have);
    print_message("%s at t = %.3f s: y = %.4f m\n", scene, c.s.t, c.s.y);
    assert_true(c.s.y >= y_lo && c.s.y <= y_hi);   /* the height meant to be tested */

    uint8_t *px = NULL;
    int w = 0, h = 0;
    assert_int_equal(levr_png_read(png, &px, &w, &h, err, sizeof err), 0);
    unlink(png);
    assert_int_equal(w, m.render.width);
    assert_int_equal(h, m.render.height);
    LevrRenderer *r = levr_create(&m.render, err, sizeof err);   /* for levr_project */
    assert_non_null(r);
    static LevrFrame f;
    levr_frame_fill(&m, &c.s, &f);
    assert_sphere_at(r, &f, LEVR_VIEW_CLOSEUP, px, w, h);
    assert_sphere_at(r, &f, LEVR_VIEW_WHOLE, px, w, h);
    levr_destroy(r);
    free(px);
    lev_model_free(&m);
}

static void test_on_grille(void **state)
{
    (void)state;
    check_scene("scenes/default.yaml", 0.2, -0.001, 0.001);
}

static void test_rising(void **state)
{
    (void)state;
    check_scene("scenes/default.yaml", 1.5, 0.15, 0.40);
}

static void test_pinned_at_cap(void **state)
{
    (void)state;
    check_scene("scenes/top_cap.yaml", 3.0, 0.94, 0.951);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_on_grille),
        cmocka_unit_test(test_rising),
        cmocka_unit_test(test_pinned_at_cap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
