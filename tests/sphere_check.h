/* Finding the sphere in a rendered image (GL tests): the connected white
 * region around where its centre projects, checked against levr_project.
 * Include after <cmocka.h>. */
#ifndef LEV_TEST_SPHERE_CHECK_H
#define LEV_TEST_SPHERE_CHECK_H

#include "levitator/render.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* The white (bright, neutral) pixels within `win` px of (cx, cy): centroid,
 * extents (px, pixel edges). */
typedef struct Blob {
    double mx, my;
    double left, right, top, bottom;
} Blob;

static inline int is_white(const uint8_t *p)
{
    int lo = p[0], hi = p[0];
    for (int c = 1; c < 3; c++) {
        lo = p[c] < lo ? p[c] : lo;
        hi = p[c] > hi ? p[c] : hi;
    }
    return lo > 140 && hi - lo < 24;
}

/* The connected region of white pixels that contains (sx, sy), limited to
 * `win` px around it (so HUD text or labels elsewhere never count). */
static inline int white_blob(const uint8_t *px, int w, int h, double cx, double cy, double win, Blob *b)
{
    int x0 = (int)(cx - win), y0 = (int)(cy - win), side = (int)(2 * win) + 1;
    unsigned char *seen = calloc((size_t)side * (size_t)side, 1);
    int *stack = malloc((size_t)side * (size_t)side * sizeof *stack);
    double sx = 0, sy = 0;
    int n = 0, top = 0;
    b->left = b->top = 1e9;
    b->right = b->bottom = -1e9;
    int start = ((int)cy - y0) * side + ((int)cx - x0);
    stack[top++] = start;
    seen[start] = 1;
    while (top > 0) {
        int i = stack[--top], x = x0 + i % side, y = y0 + i / side;
        if (x < 0 || y < 0 || x >= w || y >= h || !is_white(px + 4 * ((size_t)y * (size_t)w + (size_t)x)))
            continue;
        sx += x + 0.5;
        sy += y + 0.5;
        n++;
        b->left = x < b->left ? x : b->left;
        b->right = x + 1 > b->right ? x + 1 : b->right;
        b->top = y < b->top ? y : b->top;
        b->bottom = y + 1 > b->bottom ? y + 1 : b->bottom;
        static const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; k++) {
            int xx = x + dx[k] - x0, yy = y + dy[k] - y0;
            if (xx < 0 || yy < 0 || xx >= side || yy >= side || seen[yy * side + xx])
                continue;
            seen[yy * side + xx] = 1;
            stack[top++] = yy * side + xx;
        }
    }
    free(seen);
    free(stack);
    if (n) {
        b->mx = sx / n;
        b->my = sy / n;
    }
    return n;
}

/* The sphere of frame f (just drawn by r, pixels px) sits where its centre
 * projects through the camera of `view`. */
static inline void assert_sphere_at(LevrRenderer *r, const LevrFrame *f, int view,
                                    const uint8_t *px, int w, int h)
{
    double c[3] = {f->sphere_pos[0], f->sphere_pos[1], f->sphere_pos[2]};
    double top[3] = {c[0], c[1] + f->sphere_radius, c[2]};
    double pcx, pcy, ptx, pty;
    assert_int_equal(levr_project(r, f, view, c, &pcx, &pcy), 0);
    assert_int_equal(levr_project(r, f, view, top, &ptx, &pty), 0);
    double rad = fabs(pcy - pty);   /* px */
    Blob b = {0, 0, 0, 0, 0, 0};
    /* start a third of a radius above the centre: lit, so white */
    int n = white_blob(px, w, h, pcx, pcy - rad / 3, 1.6 * rad + 2, &b);
    /* most of the disc must be white (its lower part is in the shade): pi r^2 */
    double area = M_PI * rad * rad;
    print_message("%s view %d y=%.3f: centre (%.1f, %.1f), r %.1f px, white %d (disc %.0f), "
                  "centroid (%.1f, %.1f), x %.1f..%.1f, top %.1f\n",
                  f->camera, view, f->y, pcx, pcy, rad, n, area, b.mx, b.my, b.left, b.right, b.top);
    assert_true(n > 0.55 * area);
    assert_true(n < 1.2 * area + 10);
    /* The key light comes from above, so the white region is the lit top of
     * the disc: check its horizontal centre and width and its top edge,
     * which lighting does not move. */
    double tol = 1.5 + 0.03 * rad;   /* px */
    assert_true(fabs(b.mx - pcx) < tol);
    assert_true(fabs(0.5 * (b.left + b.right) - pcx) < tol);
    assert_true(fabs(0.5 * (b.right - b.left) - rad) < tol);
    assert_true(fabs(b.top - (pcy - rad)) < tol);
    assert_true(b.my < pcy && b.my > pcy - 0.5 * rad);
}

#endif
