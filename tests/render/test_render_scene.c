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
#include "record_fixture.h"
#include "sphere_check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void check_scene(const char *scene, double t, double y_lo, double y_hi)
{
    char err[1024], dur[64], png[64];
    snprintf(dur, sizeof dur, "duration=%g", t + 0.01);
    const char *sets[] = {dur};
    LevModel m;
    assert_int_equal(levs_scene_load(scene, sets, 1, &m, err, sizeof err), 0);
    snprintf(png, sizeof png, "/tmp/test_render_scene_%ld.png", (long)getpid());
    Capture c;
    if (record_snapshot(&m, t, png, &c, err, sizeof err) != 0)
        fail_msg("%s", err);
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
