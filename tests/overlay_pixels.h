/* Counting the pixels of an overlay colour (the palette of
 * render/render_internal.h) in an RGBA image, for the HUD, badge and marker
 * tests. */
#ifndef LEV_TEST_OVERLAY_PIXELS_H
#define LEV_TEST_OVERLAY_PIXELS_H

#include "render/render_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

/* Whether the RGB of pixel p is colour c within +-tol (0..255) per channel. */
static inline int near_rgb(const uint8_t *p, Rgba c, int tol)
{
    int want[3] = {(int)lround(c.r * 255), (int)lround(c.g * 255), (int)lround(c.b * 255)};
    for (int k = 0; k < 3; k++)
        if (abs(p[k] - want[k]) > tol)
            return 0;
    return 1;
}

/* Pixels of colour c (+-tol) in the rect x0 <= x < x1, y0 <= y < y1 of an
 * image w px wide; their centroid (px, pixel centres) in *mx, *my when not
 * NULL (NaN when there are none). */
static inline int count_rgb(const uint8_t *px, int w, int x0, int y0, int x1, int y1, Rgba c,
                            int tol, double *mx, double *my)
{
    int n = 0;
    double sx = 0, sy = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            if (near_rgb(px + 4 * ((size_t)y * w + x), c, tol)) {
                n++;
                sx += x + 0.5;
                sy += y + 0.5;
            }
    if (mx)
        *mx = n ? sx / n : NAN;
    if (my)
        *my = n ? sy / n : NAN;
    return n;
}

#endif
