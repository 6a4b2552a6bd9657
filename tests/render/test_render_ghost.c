/* render.measured's ghost (the measured ball beside the tube) is whole in
 * the close-up: its right edge projects inside the close-up's viewport, with
 * the rig's picture dimensions written out here (tube radius + 2 mm wall +
 * 4 mm gap + the ball's radius for the centre).  The FloatShield's wide tube
 * put it past the panel's edge before (the fit demo's replay.png). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "render/render_internal.h"
#include "levitator/scene.h"
#include "record_fixture.h"
#include "render_fixture.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static void ghost_in_view(const char *scene, double t)
{
    char err[1024], png[96];
    LevModel m;
    const char *sets[] = {"duration=1.2"};
    assert_int_equal(levs_scene_load(scene, sets, 1, &m, err, sizeof err), 0);
    snprintf(png, sizeof png, "/tmp/test_render_ghost_%ld.png", (long)getpid());
    Capture cap;
    assert_int_equal(record_snapshot(&m, t, png, &cap, err, sizeof err), 0);
    unlink(png);
    assert_true(cap.have);
    LevrRenderer *r = levr_create(&m.render, err, sizeof err);
    assert_non_null(r);
    static LevrFrame f;
    levr_frame_fill(&m, &cap.s, &f);
    f.has_measured = true;
    f.measured_y = f.sphere_pos[1] - f.sphere_radius;   /* the measured ball where the ball is */
    Layout L;
    levr_make_layout(r, &f, &L);
    int k = L.view_id[0] == LEVR_VIEW_CLOSEUP ? 0 : 1;
    assert_int_equal(L.view_id[k], LEVR_VIEW_CLOSEUP);
    double right = f.tube_radius + 0.002 + 0.004 + 2 * f.sphere_radius;   /* m */
    double edge[3] = {right, f.sphere_pos[1], 0}, px, py;
    assert_int_equal(levr_project(r, &f, LEVR_VIEW_CLOSEUP, edge, &px, &py), 0);
    double vp_right = L.cam[k].vp[0] + L.cam[k].vp[2];
    print_message("%s: ghost's right edge at x = %.1f px, close-up ends at %.1f px\n", scene, px,
                  vp_right);
    assert_true(px < vp_right - 1);
    levr_destroy(r);
    lev_model_free(&m);
}

static void test_ghost_floatshield(void **state)
{
    (void)state;
    ghost_in_view("scenes/floatshield_pulse.yaml", 1.2);
}

static void test_ghost_paper_rig(void **state)
{
    (void)state;
    ghost_in_view("scenes/default.yaml", 1.2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ghost_floatshield),
        cmocka_unit_test(test_ghost_paper_rig),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
