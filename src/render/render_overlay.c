/* The 2-D overlay: antialiased lines, rectangles and text batched per layer
 * (solid, small font, large font), the height-scale labels, the HUD and the
 * strip chart.  Image px, top-left origin. */
#include "render/render_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>


static const Rgba C_TEXT  = {0.93f, 0.94f, 0.96f, 1};
static const Rgba C_DIM   = {0.62f, 0.66f, 0.72f, 1};
static const Rgba C_TICK  = {1.00f, 0.80f, 0.38f, 1};
static const Rgba C_Y     = {0.30f, 0.80f, 1.00f, 1};
static const Rgba C_V     = {1.00f, 0.56f, 0.22f, 1};
static const Rgba C_SETPT = {0.30f, 0.95f, 0.45f, 1};
static const Rgba C_PANEL = {0.04f, 0.05f, 0.07f, 0.72f};
static const Rgba C_GRID  = {1, 1, 1, 0.10f};
static const Rgba C_WARN  = {1.00f, 0.30f, 0.20f, 1};

static void ui_vert(LevrRenderer *r, int layer, double x, double y, double u, double v, Rgba c)
{
    if (r->n_ui[layer] >= UI_MAX_VERTS)
        return;
    float *p = r->ui[layer] + (size_t)r->n_ui[layer]++ * UI_FLOATS;
    p[0] = (float)x; p[1] = (float)y; p[2] = (float)u; p[3] = (float)v;
    p[4] = c.r; p[5] = c.g; p[6] = c.b; p[7] = c.a;
}

static void ui_quad(LevrRenderer *r, int layer, const double *xy, const double *uv, const Rgba *c)
{
    if (r->n_ui[layer] + 6 > UI_MAX_VERTS)
        return;
    static const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int k = 0; k < 6; k++) {
        int i = order[k];
        ui_vert(r, layer, xy[2 * i], xy[2 * i + 1], uv ? uv[2 * i] : 0, uv ? uv[2 * i + 1] : 0, c[i]);
    }
}

static void ui_rect(LevrRenderer *r, double x, double y, double w, double h, Rgba c)
{
    double xy[8] = {x, y, x + w, y, x + w, y + h, x, y + h};
    Rgba cs[4] = {c, c, c, c};
    ui_quad(r, 0, xy, NULL, cs);
}

void levr_ui_gradient(LevrRenderer *r, double x, double y, double w, double h, Rgba top, Rgba bottom)
{
    double xy[8] = {x, y, x + w, y, x + w, y + h, x, y + h};
    Rgba cs[4] = {top, top, bottom, bottom};
    ui_quad(r, 0, xy, NULL, cs);
}

/* A line of `width` px with analytic antialiasing (ui.frag): the quad is one
 * px wider on each side than the line and carries the distance across it. */
static void ui_line(LevrRenderer *r, double x0, double y0, double x1, double y1, double width, Rgba c)
{
    double dx = x1 - x0, dy = y1 - y0, l = sqrt(dx * dx + dy * dy);
    if (!(l > 1e-9))
        return;
    double hw = width / 2, e = hw + 1;
    double nx = -dy / l * e, ny = dx / l * e;
    /* extend by half a width so consecutive segments join */
    double ex = dx / l * hw, ey = dy / l * hw;
    double xy[8] = {x0 - ex + nx, y0 - ey + ny, x1 + ex + nx, y1 + ey + ny,
                    x1 + ex - nx, y1 + ey - ny, x0 - ex - nx, y0 - ey - ny};
    double uv[8] = {hw + 0.5, e, hw + 0.5, e, hw + 0.5, -e, hw + 0.5, -e};
    Rgba cs[4] = {c, c, c, c};
    ui_quad(r, 0, xy, uv, cs);
}

static void ui_frame(LevrRenderer *r, double x, double y, double w, double h, double t, Rgba c)
{
    ui_rect(r, x, y, w, t, c);
    ui_rect(r, x, y + h - t, w, t, c);
    ui_rect(r, x, y + t, t, h - 2 * t, c);
    ui_rect(r, x + w - t, y + t, t, h - 2 * t, c);
}

/* Text with its baseline at y; align 0 left, 1 centre, 2 right.  Returns the width. */
static double ui_text(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *s)
{
    const LevrFont *fo = &r->font[font];
    double w = levr_font_width(fo, s);
    double pen = floor(x - (align == 1 ? w / 2 : align == 2 ? w : 0) + 0.5);
    y = floor(y + 0.5);
    for (; *s; s++) {
        int k = (unsigned char)*s - LEVR_GLYPH_FIRST;
        if (k < 0 || k >= LEVR_GLYPH_COUNT)
            continue;
        const LevrGlyph *g = &fo->g[k];
        if (g->w > 0 && g->h > 0) {
            double x0 = pen + g->bx, y0 = y - g->by;
            double xy[8] = {x0, y0, x0 + g->w, y0, x0 + g->w, y0 + g->h, x0, y0 + g->h};
            double uv[8] = {g->u0, g->v0, g->u1, g->v0, g->u1, g->v1, g->u0, g->v1};
            Rgba cs[4] = {c, c, c, c};
            ui_quad(r, 1 + font, xy, uv, cs);
        }
        pen += g->advance;
    }
    return w;
}

static double ui_textf(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *fmt, ...)
{
    char buf[128];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return ui_text(r, font, x, y, align, c, buf);
}

void levr_ui_flush(LevrRenderer *r)
{
    glViewport(0, 0, r->w, r->h);
    glUseProgram(r->prog_ui);
    glUniform2f(r->uu.screen, (float)r->w, (float)r->h);
    glUniform1i(r->uu.atlas, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(r->ui_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r->ui_vbo);
    for (int layer = 0; layer < 3; layer++) {
        if (r->n_ui[layer] == 0)
            continue;
        glUniform1i(r->uu.textured, layer > 0);
        if (layer > 0)
            glBindTexture(GL_TEXTURE_2D, r->font[layer - 1].tex);
        glBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)((size_t)r->n_ui[layer] * UI_FLOATS * sizeof(float)), r->ui[layer]);
        glDrawArrays(GL_TRIANGLES, 0, r->n_ui[layer]);
        r->n_ui[layer] = 0;
    }
}

/* Labels of the height scale, placed by projecting the tick ends. */
static void overlay_scale(LevrRenderer *r, const Camera *c, const LevrFrame *f)
{
    double ro = f->tube_radius + RIG_WALL, sx = -(ro + RIG_SCALE_GAP);
    double px = 1.0 / c->px_per_m;
    double len = c->closeup ? 0.012 : 0.014 * (px * 80 > 1 ? px * 80 : 1);
    const LevrFont *fo = &r->font[0];
    double vx0 = c->vp[0], vy_top = r->h - (c->vp[1] + c->vp[3]), vy_bot = r->h - c->vp[1];
    int step_cm = c->closeup ? 5 : 10;
    int n = (int)floor(f->tube_length * 100 + 1e-9);
    for (int k = 0; k <= n; k += step_cm) {
        double p[3] = {sx - len - 0.002, 0.01 * k, 0}, gx, gy;
        if (levr_cam_project(c, p, &gx, &gy) != 0)
            continue;
        double y = r->h - gy;
        if (y < vy_top + fo->ascent || y > vy_bot - 2)
            continue;
        if (gx < vx0 + 4)
            continue;
        Rgba col = C_TICK;
        if (c->closeup && k % 10)
            col.a = 0.75f;
        if (c->closeup)
            ui_textf(r, 0, gx - 3, y + fo->ascent * 0.38, 2, col, "%d mm", k * 10);
        else
            ui_textf(r, 0, gx - 3, y + fo->ascent * 0.38, 2, col, k == n ? "%.1f m" : "%.1f", 0.01 * k);
    }
}

static void overlay_hud(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    int fb = L->hud_font;
    const LevrFont *big = &r->font[fb], *sm = &r->font[0];
    double line = big->ascent + big->descent + 3;
    int rows = 4 + (isfinite(f->setpoint) ? 1 : 0);
    double colw = levr_font_width(big, "setpoint") + big->px * 0.6;
    double w = levr_hud_width(r, fb);
    if (L->hud[2] > w)
        w = L->hud[2];
    double x = L->hud[0] - w, y = L->hud[1];
    double h = rows * line + sm->ascent + sm->descent + 14;
    ui_rect(r, x, y, w, h, C_PANEL);
    double bx = x + 8, by = y + 6 + big->ascent;
    double rpm = f->omega * 60 / (2 * M_PI);
    ui_text(r, fb, bx, by, 0, C_DIM, "time");
    ui_textf(r, fb, bx + colw, by, 0, C_TEXT, "%.3f s", f->t);
    by += line;
    ui_text(r, fb, bx, by, 0, C_DIM, "voltage");
    ui_textf(r, fb, bx + colw, by, 0, (f->v >= f->v_max - 1e-9 || f->v <= 0) ? C_WARN : C_V, "%.3f V", f->v);
    by += line;
    ui_text(r, fb, bx, by, 0, C_DIM, "fan");
    ui_textf(r, fb, bx + colw, by, 0, C_TEXT, "%.0f rpm", rpm);
    by += line;
    ui_text(r, fb, bx, by, 0, C_DIM, "height");
    ui_textf(r, fb, bx + colw, by, 0, C_Y, "%.1f mm", f->y * 1000);
    by += line;
    if (isfinite(f->setpoint)) {
        ui_text(r, fb, bx, by, 0, C_DIM, "setpoint");
        ui_textf(r, fb, bx + colw, by, 0, C_SETPT, "%.1f mm", f->setpoint * 1000);
        by += line;
    }
    /* contact pills */
    static const char *names[3] = {"grille", "wall", "cap"};
    static const unsigned bits[3] = {LEV_CONTACT_GRILLE, LEV_CONTACT_WALL, LEV_CONTACT_CAP};
    double cx = bx, cy = by - big->ascent + 2;
    double ph = sm->ascent + sm->descent + 4;
    for (int k = 0; k < 3; k++) {
        double tw = levr_font_width(sm, names[k]) + 10;
        int on = (f->contacts & bits[k]) != 0;
        Rgba bg = on ? C_WARN : (Rgba){1, 1, 1, 0.08f};
        ui_rect(r, cx, cy, tw, ph, bg);
        ui_text(r, 0, cx + 5, cy + 2 + sm->ascent, 0, on ? C_TEXT : C_DIM, names[k]);
        cx += tw + 5;
    }
}

static void overlay_chart(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    if (L->chart[2] <= 0)
        return;
    const LevrFont *sm = &r->font[0];
    double x = L->chart[0], y = L->chart[1], w = L->chart[2], h = L->chart[3];
    ui_rect(r, x, y, w, h, C_PANEL);
    ui_frame(r, x, y, w, h, 1, C_GRID);
    double lm = levr_font_width(sm, "1000") + 10, rm = levr_font_width(sm, "10.0") + 10;
    double tm = sm->ascent + sm->descent + 8, bm = sm->ascent + sm->descent + 6;
    double px0 = x + lm, px1 = x + w - rm, py0 = y + tm, py1 = y + h - bm;
    if (px1 - px0 < 20 || py1 - py0 < 10)
        return;
    double win = f->history_window > 0 ? f->history_window : LEV_HISTORY_WINDOW;
    double t0 = f->t - win > 0 ? f->t - win : 0, t1 = t0 + win;
    double ymax = f->tube_length > 0 ? f->tube_length : 1, vmax = f->v_max > 0 ? f->v_max : 1;
    /* grid: quarters vertically, one line per second */
    for (int k = 0; k <= 4; k++) {
        double gy = py1 - (py1 - py0) * k / 4;
        ui_rect(r, px0, floor(gy), px1 - px0, 1, C_GRID);
    }
    for (double s = ceil(t0); s <= t1 + 1e-9; s += 1) {
        double gx = px0 + (px1 - px0) * (s - t0) / win;
        ui_rect(r, floor(gx), py0, 1, py1 - py0, C_GRID);
        if (gx > px0 + 8 && gx < px1 - 8)
            ui_textf(r, 0, gx, py1 + sm->ascent + 3, 1, C_DIM, "%.0f", s);
    }
    ui_text(r, 0, px1, py1 + sm->ascent + 3, 2, C_DIM, "s");
    ui_textf(r, 0, px0 - 4, py0 + sm->ascent * 0.4, 2, C_Y, "%.0f", ymax * 1000);
    ui_text(r, 0, px0 - 4, py1 + sm->ascent * 0.4, 2, C_Y, "0");
    ui_textf(r, 0, px1 + 4, py0 + sm->ascent * 0.4, 0, C_V, "%.1f", vmax);
    ui_text(r, 0, px1 + 4, py1 + sm->ascent * 0.4, 0, C_V, "0");
    double ty = y + 4 + sm->ascent;
    double tx = px0 + ui_text(r, 0, px0, ty, 0, C_Y, "height (mm)") + 14;
    if (tx + levr_font_width(sm, "voltage (V)") < px1 + rm)
        tx += ui_text(r, 0, tx, ty, 0, C_V, "voltage (V)") + 14;
    else
        tx = px1 + rm;
    char last[32];
    snprintf(last, sizeof last, "last %.0f s", win);
    if (tx + levr_font_width(sm, last) < px1)
        ui_text(r, 0, px1, ty, 2, C_DIM, last);
    if (isfinite(f->setpoint) && f->setpoint >= 0 && f->setpoint <= ymax) {
        double sy = py1 - (py1 - py0) * f->setpoint / ymax;
        for (double dx = px0; dx < px1; dx += 8)
            ui_rect(r, dx, sy - 0.5, 4 < px1 - dx ? 4 : px1 - dx, 1.2, C_SETPT);
    }
    /* the two traces, clipped to the window */
    for (int pass = 0; pass < 2; pass++) {
        const double *val = pass == 0 ? f->hist_v : f->hist_y;
        double full = pass == 0 ? vmax : ymax;
        Rgba col = pass == 0 ? C_V : C_Y;
        double lx = 0, ly = 0;
        int have = 0;
        for (int k = 0; k < f->n_history; k++) {
            double tt = f->hist_t[k];
            double vv = val[k] / full;
            if (vv < 0) vv = 0;
            if (vv > 1) vv = 1;
            double gx = px0 + (px1 - px0) * (tt - t0) / win;
            double gy = py1 - (py1 - py0) * vv;
            if (gx < px0) {
                /* keep the last point before the window, clamped to its edge */
                lx = px0;
                ly = gy;
                have = 1;
                continue;
            }
            if (have && (fabs(gx - lx) >= 1.0 || k == f->n_history - 1))
                ui_line(r, lx, ly, gx, gy, 2.0, col);
            if (!have || fabs(gx - lx) >= 1.0) {
                lx = gx;
                ly = gy;
            }
            have = 1;
        }
    }
}

void levr_overlay(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    glEnable(GL_BLEND);
    for (int k = 0; k < L->n_views; k++)
        overlay_scale(r, &L->cam[k], f);
    if (L->n_views == 2) {
        /* the close-up's window on the whole tube, and the panel dividers */
        const Camera *cu = &L->cam[1], *wh = &L->cam[0];
        double half = 0.5 / cu->px_per_m * cu->vp[3];
        double ro = f->tube_radius + RIG_WALL;
        double a[3] = {ro + 0.012, cu->target[1] + half, 0}, b[3] = {ro + 0.012, cu->target[1] - half, 0};
        double ax, ay, bx, by;
        if (levr_cam_project(wh, a, &ax, &ay) == 0 && levr_cam_project(wh, b, &bx, &by) == 0) {
            double top = r->h - ay, bot = r->h - by;
            Rgba c = {0.45f, 0.75f, 1.0f, 0.7f};   /* not neutral: tests look for white */
            ui_rect(r, ax, top, 1.5, bot - top, c);
            ui_rect(r, ax - 4, top, 5.5, 1.5, c);
            ui_rect(r, ax - 4, bot - 1.5, 5.5, 1.5, c);
        }
        ui_rect(r, cu->vp[0] - 1, 0, 2, r->h, (Rgba){0, 0, 0, 0.6f});
        ui_rect(r, L->column_x - 1, 0, 2, r->h, (Rgba){0, 0, 0, 0.6f});
    }
    overlay_hud(r, L, f);
    overlay_chart(r, L, f);
    levr_ui_flush(r);
}
