/* The HUD picture of an actuator without a current (motor.model lag, pt2),
 * checked on pixels for test_render_lag and test_render_pt2: the HUD is one
 * text row (the font's ascent + descent + 3 px) shorter than the same
 * frame's with a current row; the snapshot the recorder wrote shows this
 * frame's HUD pixel for pixel; a current-limit flag lights nothing, the
 * input's limit lights its badge (at least 150 px of the warning colour).
 * Include after <cmocka.h>. */
#ifndef LEV_TEST_HUD_NO_CURRENT_H
#define LEV_TEST_HUD_NO_CURRENT_H

#include "overlay_pixels.h"
#include "render/render_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* What the checks measured, for the test's own further checks. */
typedef struct {
    Layout L, Ld;       /* layouts of f and of dc */
    int w, h, x0, y1;   /* image size; the HUD column x >= x0, y < y1 (px) */
    int badge[3];       /* warning px: no flag, the input's limit, the current's */
} HudNoCurrent;

/* f: the frame without a current (its limit flags are left cleared), dc:
 * the same values with a current row; png: the run's snapshot of f; name
 * and limit for the printed lines ("lag", "u limit"). */
static inline void hud_no_current_check(LevrRenderer *r, LevrFrame *f, const LevrFrame *dc,
                                        const char *png, const char *name, const char *limit,
                                        HudNoCurrent *out)
{
    char err[512];
    levr_make_layout(r, f, &out->L);
    levr_make_layout(r, dc, &out->Ld);
    const LevrFont *big = &r->font[out->L.hud_font];
    double line = big->ascent + big->descent + 3;
    print_message("HUD height: %s %.1f px, with a current row %.1f px (a row: %.1f px)\n", name,
                  out->L.hud[3], out->Ld.hud[3], line);
    assert_true(fabs(out->Ld.hud[3] - out->L.hud[3] - line) < 1e-9);

    /* the snapshot of the run shows this frame's HUD (same HUD pixels) */
    uint8_t *snap = NULL;
    int w = 0, h = 0;
    assert_int_equal(levr_png_read(png, &snap, &w, &h, err, sizeof err), 0);
    assert_int_equal(levr_draw(r, f), 0);
    const uint8_t *px = levr_pixels(r, NULL, NULL);
    int x0 = (int)out->L.column_x, y1 = (int)(out->L.hud[1] + out->L.hud[3]), diff = 0;
    for (int y = 0; y < y1; y++)
        for (int x = x0; x < w; x++)
            diff += memcmp(snap + 4 * ((size_t)y * w + x), px + 4 * ((size_t)y * w + x), 3) != 0;
    print_message("snapshot vs frame: %d HUD px differ\n", diff);
    assert_int_equal(diff, 0);
    free(snap);

    /* badges: sat_current cannot light anything; sat_voltage lights the limit */
    for (int k = 0; k < 3; k++) {
        f->sat_voltage = k == 1;
        f->sat_current = k == 2;
        assert_int_equal(levr_draw(r, f), 0);
        px = levr_pixels(r, NULL, NULL);
        out->badge[k] = count_rgb(px, w, x0, 0, w, y1, C_WARN, 3, NULL, NULL);
    }
    f->sat_voltage = f->sat_current = false;
    print_message("red HUD px: none %d, %s %d, I limit flag %d\n", out->badge[0], limit,
                  out->badge[1], out->badge[2]);
    assert_true(out->badge[1] >= out->badge[0] + 150);
    assert_int_equal(out->badge[2], out->badge[0]);
    out->w = w;
    out->h = h;
    out->x0 = x0;
    out->y1 = y1;
}

#endif
