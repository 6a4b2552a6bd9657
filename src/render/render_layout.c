/* Layout of a frame: where the 3-D views, the HUD and the strip chart go, the
 * cameras of the views, and the projection levr_project shares with the draw. */
#include "render/render_internal.h"

#include <math.h>
#include <string.h>


/* Camera looking at `target` from azimuth az and elevation el (rad) at the
 * distance that shows `height` m vertically (and `width` m horizontally). */
static void camera_frame(Camera *c, const double *target, double height, double width,
                         double az, double el, double fovy)
{
    double aspect = c->vp[2] / c->vp[3];
    double half = tan(fovy / 2);
    double d = height / 2 / half;
    double dw = width / 2 / (half * aspect);
    if (dw > d)
        d = dw;
    c->fovy = fovy;
    for (int k = 0; k < 3; k++)
        c->target[k] = target[k];
    c->eye[0] = target[0] + d * sin(az) * cos(el);
    c->eye[1] = target[1] + d * sin(el);
    c->eye[2] = target[2] + d * cos(az) * cos(el);
    double view[16], proj[16];
    levr_m4_lookat(view, c->eye, c->target);
    levr_m4_perspective(proj, fovy, aspect, d * 0.05, d * 20);
    levr_m4_mul(c->view_proj, proj, view);
    c->px_per_m = c->vp[3] / (2 * d * half);
}

static void cam_whole(Camera *c, const LevrFrame *f, double x, double y, double w, double h)
{
    c->vp[0] = x; c->vp[1] = y; c->vp[2] = w; c->vp[3] = h;
    c->closeup = 0;
    double top = f->tube_length + 0.012, bottom = RIG_FLOOR_Y;
    double target[3] = {-0.02, 0.5 * (top + bottom), 0};
    camera_frame(c, target, (top - bottom) * 1.10, 0.34, LEVR_CAMERA_AZIMUTH, 0.10, 24 * M_PI / 180);
}

/* The close-up follows the sphere: view_h m shown vertically at least (more
 * when `width` m across needs it), target tx m right of the axis. */
static void cam_closeup(Camera *c, const LevrFrame *f, double x, double y, double w, double h,
                        double view_h, double width, double tx, Camera *canon, int *tube_only)
{
    c->vp[0] = x; c->vp[1] = y; c->vp[2] = w; c->vp[3] = h;
    c->closeup = 1;
    /* render.measured's ghost stands beside the tube: in view, with 4 mm to
     * spare, tx + width / 2 >= its right edge */
    double ghost_right = RIG_GHOST_X(f) + f->sphere_radius + 0.004;
    if (f->has_measured && 2 * (ghost_right - tx) > width)
        width = 2 * (ghost_right - tx);
    double aspect = w / h, shown = view_h;
    if (width / aspect > shown)
        shown = width / aspect;
    double sy = f->sphere_pos[1], ty = sy;
    double lo = RIG_FAN_Y - 0.01 + shown / 2, hi = f->tube_length + 0.03 - shown / 2;
    /* At the ends the camera stops (showing the fan and grille, or the cap).
     * It leaves them over a short stretch of the sphere's travel, s1..s2,
     * catching up to follow it 1:1 from where no end is in sight (s2: the
     * tube_only test below), since views of an end are the costly ones. */
    double s2 = 0.6 * shown + 0.026, s1 = lo + 0.2 * shown;
    double t2 = f->tube_length - 0.6 * shown - 0.026, t1 = hi - 0.2 * shown;
    if (s2 > s1 + 0.01 && s2 > lo && sy < s2)
        ty = sy <= s1 ? lo : lo + (sy - s1) * (s2 - lo) / (s2 - s1);
    if (t2 < t1 - 0.01 && t2 < hi && sy > t2)
        ty = sy >= t1 ? hi : t2 + (sy - t2) * (hi - t2) / (t1 - t2);
    if (ty < lo)
        ty = lo;
    if (ty > hi)
        ty = hi;
    double target[3] = {tx, ty, 0};
    camera_frame(c, target, view_h, width, LEVR_CAMERA_AZIMUTH, 0.12, 30 * M_PI / 180);
    if (canon) {
        /* rows seen, with a margin for perspective (the near and far sides of
         * the tube) and the elevation.  Checked: the steepest ray (elevation
         * + fovy / 2 below the horizontal) first meets the flange (y = 0) at
         * ty < 0.16 m, the topmost ray the cap at ty > L - 0.14 m; this
         * switches at ty ~ 0.19 m and L - 0.19 m.  Nothing else of the rig
         * is seen from there (the close-up has no floor). */
        double lo_vis = ty - 0.6 * shown - 0.02, hi_vis = ty + 0.6 * shown + 0.02;
        *tube_only = lo_vis > 0.005 && hi_vis < f->tube_length - 0.005;
        *canon = *c;
        double t0[3] = {tx, 0, 0};
        camera_frame(canon, t0, view_h, width, LEVR_CAMERA_AZIMUTH, 0.12, 30 * M_PI / 180);
    }
}

double levr_hud_label_width(const LevrRenderer *r, int font)
{
    const LevrFont *big = &r->font[font];
    double a = levr_font_width(big, "setpoint"), b = levr_font_width(big, "command");
    return (a > b ? a : b) + big->px * 0.6;
}

double levr_pill_row_width(const LevrRenderer *r)
{
    const LevrFont *sm = &r->font[0];
    return levr_font_width(sm, "grille") + levr_font_width(sm, "wall") + levr_font_width(sm, "cap") +
           3 * 10 + 2 * 5;
}

/* Width and height (px) of the HUD box: rows of the large font, the two
 * rows of pills and the top view at their right (render_overlay.c; the top
 * view takes the room the rows leave, down to 32 px). */
double levr_hud_width(const LevrRenderer *r, int font)
{
    double rows = levr_hud_label_width(r, font) + levr_font_width(&r->font[font], "000.000 s") + 16;
    double below = 8 + levr_pill_row_width(r) + 10 + 32 + 6;
    return rows > below ? rows : below;
}

double levr_hud_height(const LevrRenderer *r, const LevrFrame *f, int font)
{
    const LevrFont *big = &r->font[font], *sm = &r->font[0];
    double line = big->ascent + big->descent + 3;
    int rows = 4 + (isfinite(f->setpoint) ? 1 : 0) + (isfinite(f->v_cmd) ? 1 : 0) +
               (isfinite(f->i_a) && !f->no_current ? 1 : 0);
    double ph = sm->ascent + sm->descent + 4;
    double label = f->model_label[0] ? sm->ascent + sm->descent + 2 : 0;
    return label + rows * line + 2 * ph + 5 + sm->ascent + sm->descent + 12;
}

void levr_make_layout(const LevrRenderer *r, const LevrFrame *f, Layout *L)
{
    memset(L, 0, sizeof *L);
    double W = r->w, H = r->h;
    double pad = floor(H * 0.02);
    L->scene_w = W;
    /* HUD anchored at the top-right corner (hud[0] is its right edge) */
    L->hud[0] = W - pad;
    L->hud[1] = pad;
    L->hud_font = 1;
    if (!strcmp(f->camera, "track") || !strcmp(f->camera, "wide")) {
        L->n_views = 1;
        if (f->camera[0] == 't') {
            L->view_id[0] = LEVR_VIEW_CLOSEUP;
            /* the tube left of centre: the scale on its left, the HUD on the right */
            cam_closeup(&L->cam[0], f, 0, 0, W, H, 0.20, 0.16, 0.035, &L->canon[0], &L->tube_only[0]);
        } else {
            L->view_id[0] = LEVR_VIEW_WHOLE;
            cam_whole(&L->cam[0], f, 0, 0, W, H);
        }
        L->chart[2] = floor(W * 0.40);
        L->chart[3] = floor(H * 0.26);
        L->chart[0] = W - L->chart[2] - pad;
        L->chart[1] = H - L->chart[3] - pad;
    } else {
        /* split: the whole rig | the close-up, full height | HUD over the chart.
         * Nothing 2-D covers the 3-D views but the scale labels. */
        double x0 = floor(W * 0.30), x1 = floor(W * 0.66);
        L->n_views = 2;
        L->view_id[0] = LEVR_VIEW_WHOLE;
        L->view_id[1] = LEVR_VIEW_CLOSEUP;
        cam_whole(&L->cam[0], f, 0, 0, x0, H);
        cam_closeup(&L->cam[1], f, x0, 0, x1 - x0, H, 0.20, 0.125, -0.022, &L->canon[1], &L->tube_only[1]);
        L->column_x = x1;
        L->scene_w = x1;
        L->hud[2] = W - x1 - 2 * pad;
        L->hud_font = levr_hud_width(r, 1) <= L->hud[2] ? 1 : 0;   /* the small font when narrow */
        L->hud[3] = levr_hud_height(r, f, L->hud_font);
        L->chart[0] = x1 + pad;
        L->chart[1] = L->hud[1] + L->hud[3] + pad;
        L->chart[2] = W - x1 - 2 * pad;
        L->chart[3] = H - pad - L->chart[1];
    }
}

/* The moving parts on fixed grids far below a pixel (sphere 1 um, its
 * rotation 1e-6, fan blades 0.1 degree modulo the 72 degree blade
 * symmetry), so that a scene at rest draws the very same picture frame
 * after frame and the views need not be drawn again (FrameKey). */
static double quantize(double x, double step)
{
    return round(x / step) * step;
}

void levr_quantize_frame(const LevrFrame *in, LevrFrame *out)
{
    memcpy(out, in, sizeof *out);
    for (int k = 0; k < 3; k++)
        out->sphere_pos[k] = quantize(in->sphere_pos[k], 1e-6);
    for (int k = 0; k < 4; k++)
        out->sphere_quat[k] = quantize(in->sphere_quat[k], 1e-6);
    double sector = 2 * M_PI / 5, a = fmod(in->fan_angle, sector);
    if (!isfinite(a))
        a = 0;
    if (a < 0)
        a += sector;
    out->fan_angle = fmod(quantize(a, sector / 720), sector);
}

/* World -> image px through a camera (0, or -1 behind the camera). */
int levr_cam_project(const Camera *c, const double *p, double *px, double *py)
{
    const double *m = c->view_proj;
    double cx = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
    double cy = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
    double cw = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
    if (!(cw > 1e-9))
        return -1;
    double gx = c->vp[0] + (cx / cw + 1) * 0.5 * c->vp[2];
    double gy = c->vp[1] + (cy / cw + 1) * 0.5 * c->vp[3];
    *px = gx;
    *py = gy;   /* GL px, bottom-up: the caller flips */
    return 0;
}

int levr_project(const LevrRenderer *r, const LevrFrame *f, int view,
                 const double xyz[3], double *px, double *py)
{
    static _Thread_local LevrFrame q;
    levr_quantize_frame(f, &q);
    Layout L;
    levr_make_layout(r, &q, &L);
    for (int k = 0; k < L.n_views; k++) {
        if (L.view_id[k] != view)
            continue;
        double gx, gy;
        if (levr_cam_project(&L.cam[k], xyz, &gx, &gy) != 0)
            return -1;
        *px = gx;
        *py = r->h - gy;
        return 0;
    }
    return -1;
}
