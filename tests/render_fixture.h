/* Hand-built frames for the GL tests, and the renderer they are drawn with:
 * no physics involved.  Include after <cmocka.h>. */
#ifndef LEV_TEST_RENDER_FIXTURE_H
#define LEV_TEST_RENDER_FIXTURE_H

#include "levitator/render.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The paper preset's geometry, the sphere's lowest point at height y (m),
 * centred unless x != 0, with a plausible HUD and a short history. */
static inline void fixture_frame(LevrFrame *f, double y, double x, const char *camera)
{
    LevModel m;
    lev_model_default(&m);
    LevSample s;
    memset(&s, 0, sizeof s);
    s.t = 2.5;
    s.v = 3.2075;
    s.v_cmd = 3.2075;
    s.i_a = 0.0525;
    s.omega = 487.96;
    s.y = y;
    s.pos[0] = x;
    s.pos[1] = y + m.p.radius;
    s.quat[0] = 1;
    s.fan_angle = 0.7;
    s.setpoint = NAN;
    levr_frame_fill(&m, &s, f);
    snprintf(f->camera, sizeof f->camera, "%s", camera);
    static LevrHistory h;
    levr_history_init(&h, 5.0);
    for (int k = 0; k <= 250; k++) {
        double t = 0.01 * k;
        levr_history_push(&h, t, y * t / 2.5, 3.0 + 0.5 * sin(3 * t));
    }
    levr_history_fill(&h, f);
}

/* A renderer of w x h px (split camera, 4x MSAA, 30 fps); a failure fails
 * the test with levr_create's message.  The caller destroys it. */
static inline LevrRenderer *make_renderer(int w, int h)
{
    LevRenderSpec spec = {.width = w, .height = h, .fps = 30, .msaa = 4, .camera = "split"};
    char err[256] = "";
    LevrRenderer *r = levr_create(&spec, err, sizeof err);
    if (!r)
        print_error("levr_create: %s\n", err);
    assert_non_null(r);
    return r;
}

#endif
