/* The 2-D overlay: the height-scale labels, the HUD and the top view, drawn
 * with the primitives of render_ui.c (the strip chart: render_chart.c).
 * Image px, top-left origin. */
#include "render/render_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>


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
            levr_ui_textf(r, 0, gx - 3, y + fo->ascent * 0.38, 2, col, "%d mm", k * 10);
        else
            levr_ui_textf(r, 0, gx - 3, y + fo->ascent * 0.38, 2, col, k == n ? "%.1f m" : "%.1f", 0.01 * k);
    }
}

/* One HUD row: label, then the value formatted with `decimals` and its unit. */
static void hud_row(LevrRenderer *r, int fb, double bx, double colw, double by, const char *label,
                    Rgba col, int decimals, double value, const char *unit)
{
    char num[48], text[64];
    levr_fmt_fixed(num, sizeof num, decimals, value);
    snprintf(text, sizeof text, "%s %s", num, unit);
    levr_ui_text(r, fb, bx, by, 0, C_DIM, label);
    levr_ui_text(r, fb, bx + colw, by, 0, col, text);
}

/* A row of pills (contact or limit badges) from (x, y) top-left; returns its height. */
static double pills(LevrRenderer *r, double x, double y, int n, const char *const *names,
                    const int *on)
{
    const LevrFont *sm = &r->font[0];
    double ph = sm->ascent + sm->descent + 4;
    for (int k = 0; k < n; k++) {
        double tw = levr_font_width(sm, names[k]) + 10;
        Rgba bg = on[k] ? C_WARN : (Rgba){1, 1, 1, 0.08f};
        levr_ui_rect(r, x, y, tw, ph, bg);
        levr_ui_text(r, 0, x + 5, y + 2 + sm->ascent, 0, on[k] ? C_TEXT : C_DIM, names[k]);
        x += tw + 5;
    }
    return ph;
}

/* Top view of the sphere's centre in the tube, seen from above with the
 * camera at the bottom: the circle is where the centre touches the wall
 * (tube radius - sphere radius off the axis), the dot the centre, the red arc
 * the side it touches.  Drawn in a box of `size` px at (x, y) top-left. */
static void top_view(LevrRenderer *r, const LevrFrame *f, double x, double y, double size)
{
    const LevrFont *sm = &r->font[0];
    double play = f->tube_radius - f->sphere_radius;
    double cap = sm->ascent + sm->descent;
    double rad = (size - cap) / 2 - 3, cx = x + size / 2, cy = y + 2 + rad;
    if (!(play > 0) || rad < 6)
        return;
    levr_ui_rect(r, x, y, size, size, (Rgba){1, 1, 1, 0.05f});
    Rgba ring = {1, 1, 1, 0.35f};
    const int N = 48;
    for (int k = 0; k < N; k++) {
        double a0 = 2 * M_PI * k / N, a1 = 2 * M_PI * (k + 1) / N;
        levr_ui_line(r, cx + rad * cos(a0), cy + rad * sin(a0), cx + rad * cos(a1), cy + rad * sin(a1),
                     1.0, ring);
    }
    levr_ui_rect(r, cx - 3, cy - 0.5, 6, 1, ring);   /* the axis */
    levr_ui_rect(r, cx - 0.5, cy - 3, 1, 6, ring);
    /* world (x, z) -> (right, toward the camera): the camera's azimuth */
    double az = LEVR_CAMERA_AZIMUTH, px = f->sphere_pos[0], pz = f->sphere_pos[2];
    double u = px * cos(az) - pz * sin(az), v = px * sin(az) + pz * cos(az);
    double d = sqrt(u * u + v * v), k = rad / play;
    int wall = (f->contacts & LEV_CONTACT_WALL) != 0;
    if (wall && d > 1e-9) {
        double a = atan2(v, u);
        for (int j = -4; j < 4; j++)
            levr_ui_line(r, cx + rad * cos(a + 0.08 * j), cy + rad * sin(a + 0.08 * j),
                         cx + rad * cos(a + 0.08 * (j + 1)), cy + rad * sin(a + 0.08 * (j + 1)), 3.0,
                         C_WARN);
    }
    if (d * k > rad) {   /* never drawn outside the wall */
        u *= rad / (d * k);
        v *= rad / (d * k);
    }
    double dot = 2.5;
    levr_ui_rect(r, cx + u * k - dot, cy + v * k - dot, 2 * dot, 2 * dot, wall ? C_WARN : C_Y);
    char buf[32];
    snprintf(buf, sizeof buf, "%.1f mm", play * 1000);
    levr_ui_text(r, 0, cx, y + size - sm->descent - 1, 1, C_DIM, buf);
}

static void overlay_hud(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    int fb = L->hud_font;
    const LevrFont *big = &r->font[fb], *sm = &r->font[0];
    double line = big->ascent + big->descent + 3;
    double colw = levr_hud_label_width(r, fb);
    double w = levr_hud_width(r, fb);
    if (L->hud[2] > w)
        w = L->hud[2];
    double x = L->hud[0] - w, y = L->hud[1];
    double h = levr_hud_height(r, f, fb);
    levr_ui_rect(r, x, y, w, h, C_PANEL);
    double bx = x + 8, by = y + 6 + big->ascent;
    if (f->model_label[0]) {   /* the fan and motor models, when the scene names them */
        levr_ui_text(r, 0, bx, y + 4 + sm->ascent, 0, C_DIM, f->model_label);
        by += sm->ascent + sm->descent + 2;
    }
    /* the input's unit and the actuator's row follow the motor model (an
     * empty name is the DC motor's: a hand-built frame) */
    const char *uu = f->u_symbol[0] ? f->u_unit : "V";
    int air = !strcmp(f->act_unit, "m/s");   /* omega holds the air speed a (m/s) */
    double act = air ? f->omega : f->omega * 60 / (2 * M_PI);
    int sat = f->sat_voltage || (f->sat_current && !f->no_current);
    hud_row(r, fb, bx, colw, by, "time", C_TEXT, 3, f->t, "s");
    by += line;
    hud_row(r, fb, bx, colw, by, "applied", sat ? C_WARN : C_V, 3, f->v, uu);
    by += line;
    if (isfinite(f->v_cmd)) {
        hud_row(r, fb, bx, colw, by, "command", C_DIM, 3, f->v_cmd, uu);
        by += line;
    }
    if (isfinite(f->i_a) && !f->no_current) {
        hud_row(r, fb, bx, colw, by, "current", f->sat_current ? C_WARN : C_TEXT, 3, f->i_a, "A");
        by += line;
    }
    hud_row(r, fb, bx, colw, by, f->act_label[0] ? f->act_label : "fan", C_TEXT, air ? 2 : 0, act,
            f->act_unit[0] ? f->act_unit : "rpm");
    by += line;
    hud_row(r, fb, bx, colw, by, "height", C_Y, 1, f->y * 1000, "mm");
    by += line;
    if (isfinite(f->setpoint)) {
        hud_row(r, fb, bx, colw, by, "setpoint", C_SETPT, 1, f->setpoint * 1000, "mm");
        by += line;
    }
    /* contact pills, then the limit badges, the top view at their right */
    static const char *const contacts[3] = {"grille", "wall", "cap"};
    static const char *const limits[2] = {"V limit", "I limit"};
    /* a motor without current (lag, pt2): the input's range only, named by
     * its symbol ("u limit" for lag, "V limit" for pt2) */
    char u_limit[24];
    snprintf(u_limit, sizeof u_limit, "%s limit", f->u_symbol[0] ? f->u_symbol : "V");
    const char *const u_limits[1] = {u_limit};
    int con[3] = {(f->contacts & LEV_CONTACT_GRILLE) != 0, (f->contacts & LEV_CONTACT_WALL) != 0,
                  (f->contacts & LEV_CONTACT_CAP) != 0};
    int lim[2] = {f->sat_voltage, f->sat_current && !f->no_current};
    double cy = by - big->ascent + 2;
    double ph = pills(r, bx, cy, 3, contacts, con);
    if (f->no_current)
        pills(r, bx, cy + ph + 5, 1, u_limits, lim);
    else
        pills(r, bx, cy + ph + 5, 2, limits, lim);
    /* the top view in the room right of the pills, at most its natural size */
    double tv = 2 * ph + 5 + sm->ascent + sm->descent + 2;
    double room = w - 8 - levr_pill_row_width(r) - 10 - 6;
    if (room < tv)
        tv = room;
    if (tv >= 32)
        top_view(r, f, x + w - tv - 6, cy - 2, tv);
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
            levr_ui_rect(r, ax, top, 1.5, bot - top, c);
            levr_ui_rect(r, ax - 4, top, 5.5, 1.5, c);
            levr_ui_rect(r, ax - 4, bot - 1.5, 5.5, 1.5, c);
        }
        levr_ui_rect(r, cu->vp[0] - 1, 0, 2, r->h, (Rgba){0, 0, 0, 0.6f});
        levr_ui_rect(r, L->column_x - 1, 0, 2, r->h, (Rgba){0, 0, 0, 0.6f});
    }
    overlay_hud(r, L, f);
    levr_overlay_chart(r, L, f);
    levr_ui_flush(r);
}
