/* The 2-D primitives of the overlay: antialiased lines, rectangles and text
 * batched per layer (solid, small font, large font), then drawn at once
 * (levr_ui_flush).  Image px, top-left origin.  Used by render_overlay.c
 * (scale labels, HUD), render_chart.c (the strip chart) and render.c; calls
 * neither. */
#include "render/render_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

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

void levr_ui_rect(LevrRenderer *r, double x, double y, double w, double h, Rgba c)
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
void levr_ui_line(LevrRenderer *r, double x0, double y0, double x1, double y1, double width, Rgba c)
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

void levr_ui_frame(LevrRenderer *r, double x, double y, double w, double h, double t, Rgba c)
{
    levr_ui_rect(r, x, y, w, t, c);
    levr_ui_rect(r, x, y + h - t, w, t, c);
    levr_ui_rect(r, x, y + t, t, h - 2 * t, c);
    levr_ui_rect(r, x + w - t, y + t, t, h - 2 * t, c);
}

/* Text with its baseline at y; align 0 left, 1 centre, 2 right.  Returns the width. */
double levr_ui_text(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *s)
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

double levr_ui_textf(LevrRenderer *r, int font, double x, double y, int align, Rgba c, const char *fmt, ...)
{
    char buf[128];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return levr_ui_text(r, font, x, y, align, c, buf);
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
