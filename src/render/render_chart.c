/* The strip chart of the HUD column: the last render.chart.window seconds of
 * a left channel (height or radial offset, mm) with the setpoint's history,
 * and a right channel (applied voltage with the command where it differs, or
 * the armature current).  Ranges from render.chart.left_range/right_range,
 * else automatic (docs/design.md, "Rendering pipeline"). */
#include "render/render_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const Rgba C_CMD = {1.00f, 0.56f, 0.22f, 0.55f};   /* commanded voltage: C_V, faded */
static const Rgba C_I   = {0.86f, 0.56f, 1.00f, 1};       /* armature current */

/* Margins of the plot area inside the chart panel (px). */
static void margins(const LevrRenderer *r, double *lm, double *rm, double *tm, double *bm)
{
    const LevrFont *sm = &r->font[0];
    *lm = levr_font_width(sm, "1000") + 10;
    *rm = levr_font_width(sm, "10.0") + 10;
    *tm = sm->ascent + sm->descent + 8;
    *bm = sm->ascent + sm->descent + 6;
}

void levr_chart_area(const LevrRenderer *r, const Layout *L, double area[4])
{
    memset(area, 0, 4 * sizeof *area);
    if (L->chart[2] <= 0)
        return;
    double lm, rm, tm, bm;
    margins(r, &lm, &rm, &tm, &bm);
    double x0 = L->chart[0] + lm, x1 = L->chart[0] + L->chart[2] - rm;
    double y0 = L->chart[1] + tm, y1 = L->chart[1] + L->chart[3] - bm;
    if (x1 - x0 < 20 || y1 - y0 < 10)
        return;
    area[0] = x0;
    area[1] = y0;
    area[2] = x1 - x0;
    area[3] = y1 - y0;
}

/* The "nice" step (1, 2 or 5 x 10^k) nearest above span / n. */
static double nice_step(double span, int n)
{
    double raw = span / n, p = pow(10, floor(log10(raw)));
    double m = raw / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

/* Automatic range of the height in closed loop: around the setpoints and
 * heights of the window, padded by 10 % of their span but at least 5 mm,
 * widened to four nice steps (1, 2, 5 x 10^k) of the grid from a multiple of
 * the step, or else of half a step (so it moves in steps, not every frame),
 * clipped to 0 .. tube length. */
static void auto_height(const LevrFrame *f, double t0, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int k = 0; k < f->n_history; k++) {
        if (f->hist_t[k] < t0 && k + 1 < f->n_history && f->hist_t[k + 1] <= t0)
            continue;
        double v[3] = {f->hist_y[k], f->hist_sp[k], f->has_measured ? f->hist_meas[k] : NAN};
        for (int j = 0; j < 3; j++)
            if (isfinite(v[j])) {
                a = fmin(a, v[j]);
                b = fmax(b, v[j]);
            }
    }
    double v[2] = {f->y, f->setpoint};
    for (int j = 0; j < 2; j++)
        if (isfinite(v[j])) {
            a = fmin(a, v[j]);
            b = fmax(b, v[j]);
        }
    double top = f->tube_length > 0 ? f->tube_length : 1;
    if (!(a <= b)) {
        *lo = 0;
        *hi = top;
        return;
    }
    double pad = fmax(0.1 * (b - a), 0.005);
    a -= pad;
    b += pad;
    /* four grid steps of a nice size from a multiple of half a step: the
     * labels at the bottom, middle and top are round numbers */
    double step = nice_step(b - a, 4), lo_r = a;
    for (int k = 0; k < 4; k++, step = nice_step(step * 1.01 * 4, 4)) {
        lo_r = floor(a / step + 1e-9) * step;               /* a whole step first */
        if (lo_r + 4 * step >= b - 1e-12)
            break;
        lo_r = floor(a / (step / 2) + 1e-9) * (step / 2);   /* then half a step */
        if (lo_r + 4 * step >= b - 1e-12)
            break;
    }
    a = lo_r < 0 ? 0 : lo_r;
    b = a + 4 * step;
    if (b > top)
        b = top;
    if (b - a < 1e-4)
        b = a + 1e-4;
    *lo = a;
    *hi = b;
}

/* Decimals for labels of a range shown in `scale` units per SI unit. */
static int decimals(double lo, double hi, double scale)
{
    double step = (hi - lo) * scale / 4;
    return step >= 1 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
}

/* One trace of val[] (SI units) over [t0, t0 + win] into the plot area,
 * mapped from lo..hi to bottom..top and clamped there.  skip: draw only
 * where skip_if[k] differs from val[k] (NULL: everywhere). */
static void trace(LevrRenderer *r, const LevrFrame *f, const double *val, const double *skip_if,
                  double t0, double win, const double *a, double lo, double hi, double width,
                  Rgba col)
{
    double px0 = a[0], px1 = a[0] + a[2], py0 = a[1], py1 = a[1] + a[3];
    double lx = 0, ly = 0;
    int have = 0;
    for (int k = 0; k < f->n_history; k++) {
        double v = val[k];
        if (!isfinite(v) || (skip_if && fabs(v - skip_if[k]) < 1e-6)) {
            have = 0;
            continue;
        }
        double u = (v - lo) / (hi - lo);
        u = u < 0 ? 0 : u > 1 ? 1 : u;
        double gx = px0 + (px1 - px0) * (f->hist_t[k] - t0) / win;
        double gy = py1 - (py1 - py0) * u;
        if (gx < px0) {
            /* the last point before the window, clamped to its edge */
            lx = px0;
            ly = gy;
            have = 1;
            continue;
        }
        if (have && (fabs(gx - lx) >= 1.0 || k == f->n_history - 1))
            levr_ui_line(r, lx, ly, gx, gy, width, col);
        if (!have || fabs(gx - lx) >= 1.0) {
            lx = gx;
            ly = gy;
        }
        have = 1;
    }
}

/* The setpoint's history as a dashed staircase (it is held between changes). */
static void setpoint_trace(LevrRenderer *r, const LevrFrame *f, double t0, double win,
                           const double *a, double lo, double hi)
{
    double px0 = a[0], px1 = a[0] + a[2], py0 = a[1], py1 = a[1] + a[3];
    double dash = 0;   /* px along the staircase: 5 on, 4 off */
    int n = f->n_history;
    for (int k = 0; k < n; k++) {
        double v = f->hist_sp[k];
        if (!isfinite(v))
            continue;
        double xa = px0 + (px1 - px0) * (f->hist_t[k] - t0) / win;
        if (k + 1 >= n)
            break;   /* the newest sample: the staircase ends at the current time */
        double xb = px0 + (px1 - px0) * (f->hist_t[k + 1] - t0) / win;
        xa = fmax(xa, px0);
        xb = fmin(xb, px1);
        if (v < lo || v > hi || xb <= xa)
            continue;
        double gy = py1 - (py1 - py0) * (v - lo) / (hi - lo);
        if (k + 1 < n && isfinite(f->hist_sp[k + 1]) && f->hist_sp[k + 1] != v &&
            f->hist_sp[k + 1] >= lo && f->hist_sp[k + 1] <= hi) {   /* the riser */
            double gy2 = py1 - (py1 - py0) * (f->hist_sp[k + 1] - lo) / (hi - lo);
            levr_ui_rect(r, floor(xb) - 0.5, fmin(gy, gy2), 1.2, fabs(gy2 - gy), C_SETPT);
        }
        for (double x = xa; x < xb;) {
            double phase = fmod(dash, 9), run = phase < 5 ? 5 - phase : 9 - phase;
            double e = fmin(x + run, xb);
            if (phase < 5)
                levr_ui_rect(r, x, gy - 0.6, e - x, 1.4, C_SETPT);
            dash += e - x;
            x = e;
        }
    }
}

/* Events as ticks: where a contact (top edge, red, pointing down) or a
 * driver limit (bottom edge, orange, pointing up) begins in the window.  A
 * chart sample holds the events of every step folded into it (hist_ev), so
 * a 2 ms bounce gets its tick at 5 ms spacing. */
static void event_ticks(LevrRenderer *r, const LevrFrame *f, double t0, double win, const double *a)
{
    double px0 = a[0], px1 = a[0] + a[2], py0 = a[1], py1 = a[1] + a[3];
    double len = fmin(8, 0.25 * (py1 - py0));
    for (int k = 1; k < f->n_history; k++) {
        unsigned on = f->hist_ev[k] & ~f->hist_ev[k - 1];   /* begins in this sample */
        if (!on)
            continue;
        double gx = px0 + (px1 - px0) * (f->hist_t[k] - t0) / win;
        if (gx < px0 || gx > px1)
            continue;
        if (on & LEVR_EV_CONTACTS)
            levr_ui_rect(r, floor(gx) - 0.5, py0, 2, len, C_WARN);
        if (on & (LEVR_EV_VLIMIT | LEVR_EV_ILIMIT))
            levr_ui_rect(r, floor(gx) - 0.5, py1 - len, 2, len, C_V);
    }
}

void levr_chart_ranges(const LevrFrame *f, double left[2], double rng[2])
{
    const LevChartSpec *cs = &f->chart;
    double win = f->history_window > 0 ? f->history_window : LEV_HISTORY_WINDOW;
    double t0 = f->t - win > 0 ? f->t - win : 0;
    int radial = cs->left == LEV_CHART_RADIAL;
    double play = f->tube_radius - f->sphere_radius;
    double llo, lhi;
    if (cs->n_left_range == 2) {
        llo = cs->left_range[0];
        lhi = cs->left_range[1];
    } else if (radial) {
        llo = 0;
        lhi = play > 0 ? 1.2 * play : 0.005;
    } else if (isfinite(f->setpoint) || f->has_measured) {
        auto_height(f, t0, &llo, &lhi);
    } else {
        llo = 0;
        lhi = f->tube_length > 0 ? f->tube_length : 1;
    }
    int right = cs->right;
    double rlo = 0, rhi = f->v_max > 0 ? f->v_max : 1;
    if (cs->n_right_range == 2) {
        rlo = cs->right_range[0];
        rhi = cs->right_range[1];
    } else if (right == LEV_CHART_CURRENT) {
        double m = 0, mn = 0;
        for (int k = 0; k < f->n_history; k++)
            if (isfinite(f->hist_i[k])) {
                m = fmax(m, f->hist_i[k]);
                mn = fmin(mn, f->hist_i[k]);
            }
        if (f->i_max > 0)
            m = fmax(m, f->i_max);
        double step = nice_step(fmax(m - mn, 1e-3) * 1.1, 4);
        rhi = ceil(m * 1.1 / step - 1e-9) * step;
        rlo = floor(mn * 1.1 / step + 1e-9) * step;
        if (rhi <= rlo)
            rhi = rlo + step;
    }

    left[0] = llo;
    left[1] = lhi;
    rng[0] = rlo;
    rng[1] = rhi;
}

void levr_overlay_chart(LevrRenderer *r, const Layout *L, const LevrFrame *f)
{
    if (L->chart[2] <= 0)
        return;
    const LevrFont *sm = &r->font[0];
    double x = L->chart[0], y = L->chart[1], w = L->chart[2], h = L->chart[3];
    levr_ui_rect(r, x, y, w, h, C_PANEL);
    levr_ui_frame(r, x, y, w, h, 1, C_GRID);
    double a[4];
    levr_chart_area(r, L, a);
    if (a[2] <= 0)
        return;
    double px0 = a[0], px1 = a[0] + a[2], py0 = a[1], py1 = a[1] + a[3];
    double rm = x + w - px1;
    const LevChartSpec *cs = &f->chart;
    double win = f->history_window > 0 ? f->history_window : LEV_HISTORY_WINDOW;
    double t0 = f->t - win > 0 ? f->t - win : 0, t1 = t0 + win;

    int radial = cs->left == LEV_CHART_RADIAL, right = cs->right;
    /* a current chart of a motor without current (lag, pt2): its title says n/a,
     * no axis labels and no trace */
    int right_na = right == LEV_CHART_CURRENT && f->no_current;
    double play = f->tube_radius - f->sphere_radius;
    const double *rval = right == LEV_CHART_CURRENT ? f->hist_i : f->hist_v;
    double lr[2], rr[2];
    levr_chart_ranges(f, lr, rr);
    double llo = lr[0], lhi = lr[1], rlo = rr[0], rhi = rr[1];

    /* grid: quarters vertically; a line per second (2 s past 6 s, a nice
     * quarter of the window past 20 s) */
    for (int k = 0; k <= 4; k++) {
        double gy = py1 - (py1 - py0) * k / 4;
        levr_ui_rect(r, px0, floor(gy), px1 - px0, 1, C_GRID);
    }
    double tstep = win > 20 ? nice_step(win, 4) : win > 6 ? 2 : win > 2 ? 1 : nice_step(win, 4);
    double s_w = levr_font_width(sm, "s");
    for (double s = ceil(t0 / tstep - 1e-9) * tstep; s <= t1 + 1e-9; s += tstep) {
        double gx = px0 + (px1 - px0) * (s - t0) / win;
        levr_ui_rect(r, floor(gx), py0, 1, py1 - py0, C_GRID);
        if (gx > px0 + 8 && gx < px1 - s_w - 10)
            levr_ui_textf(r, 0, gx, py1 + sm->ascent + 3, 1, C_DIM, tstep < 1 ? "%.1f" : "%.0f", s);
    }
    levr_ui_text(r, 0, px1, py1 + sm->ascent + 3, 2, C_DIM, "s");

    /* axis labels: left in mm at the top, middle and bottom; right at the ends */
    char buf[32];
    int dl = decimals(llo, lhi, 1000);
    for (int k = 0; k <= 4; k += 2) {
        double v = llo + (lhi - llo) * k / 4;
        levr_fmt_fixed(buf, sizeof buf, dl, v * 1000);
        levr_ui_text(r, 0, px0 - 4, py1 - (py1 - py0) * k / 4 + sm->ascent * 0.4, 2, C_Y, buf);
    }
    if (right != LEV_CHART_NONE && !right_na) {
        Rgba rc = right == LEV_CHART_CURRENT ? C_I : C_V;
        int dr = decimals(rlo, rhi, 1);
        levr_fmt_fixed(buf, sizeof buf, dr, rhi);
        levr_ui_text(r, 0, px1 + 4, py0 + sm->ascent * 0.4, 0, rc, buf);
        levr_fmt_fixed(buf, sizeof buf, dr, rlo);
        levr_ui_text(r, 0, px1 + 4, py1 + sm->ascent * 0.4, 0, rc, buf);
    }

    /* titles: left channel at the left, right channel at the right, the
     * setpoint and the window between them when there is room */
    double ty = y + 4 + sm->ascent;
    const char *lt = radial ? "off axis (mm)" : "height (mm)";
    /* the right channel's title follows the motor model (core_frame.c):
     * the lag actuator's input u in its unit; no current for lag and pt2 */
    char vt[32] = "voltage (V)";
    if (f->u_symbol[0] && strcmp(f->u_symbol, "V"))
        snprintf(vt, sizeof vt, f->u_unit[0] ? "input %s (%s)" : "input %s", f->u_symbol, f->u_unit);
    const char *rt = right == LEV_CHART_CURRENT ? (f->no_current ? "current (n/a)" : "current (A)")
                   : right == LEV_CHART_VOLTAGE ? vt : "";
    double tx = x + 6 + levr_ui_text(r, 0, x + 6, ty, 0, C_Y, lt) + 10;
    double rx = x + w - 6 - levr_font_width(sm, rt);
    if (rt[0] && rx > tx)
        levr_ui_text(r, 0, rx, ty, 0, right == LEV_CHART_CURRENT ? C_I : C_V, rt);
    else
        rx = x + w - 6;
    rx -= 10;
    if (!radial && isfinite(f->setpoint) && tx + levr_font_width(sm, "setpoint") < rx)
        tx += levr_ui_text(r, 0, tx, ty, 0, C_SETPT, "setpoint") + 10;
    if (!radial && f->has_measured) {   /* in the title line, else inside the plot's top left */
        if (tx + levr_font_width(sm, "measured") < rx)
            tx += levr_ui_text(r, 0, tx, ty, 0, C_MEAS, "measured") + 10;
        else
            levr_ui_text(r, 0, px0 + 4, py0 + sm->ascent + 3, 0, C_MEAS, "measured");
    }
    int has_cmd = 0;   /* saturation changed the command somewhere in view */
    for (int k = 0; k < f->n_history && right == LEV_CHART_VOLTAGE; k++)
        if (isfinite(f->hist_vcmd[k]) && fabs(f->hist_vcmd[k] - f->hist_v[k]) >= 1e-6)
            has_cmd = 1;
    if (has_cmd && tx + levr_font_width(sm, "command") < rx)
        tx += levr_ui_text(r, 0, tx, ty, 0, (Rgba){C_V.r, C_V.g, C_V.b, 0.75f}, "command") + 10;
    snprintf(buf, sizeof buf, "last %.0f s", win);
    if (tx + levr_font_width(sm, buf) < rx)
        levr_ui_text(r, 0, tx, ty, 0, C_DIM, buf);
    (void)rm;

    /* the wall, on the radial chart: where the centre stops */
    if (radial && play > llo && play < lhi) {
        double gy = py1 - (py1 - py0) * (play - llo) / (lhi - llo);
        for (double dx = px0; dx < px1; dx += 6)
            levr_ui_rect(r, dx, gy - 0.5, fmin(3, px1 - dx), 1.2, C_WARN);
    }
    if (!radial)
        setpoint_trace(r, f, t0, win, a, llo, lhi);
    /* traces: the right channel under the left one */
    if (right == LEV_CHART_VOLTAGE)   /* the command where saturation changed it */
        trace(r, f, f->hist_vcmd, f->hist_v, t0, win, a, rlo, rhi, 1.2, C_CMD);
    if (right != LEV_CHART_NONE && !right_na)
        trace(r, f, rval, NULL, t0, win, a, rlo, rhi, 2.0, right == LEV_CHART_CURRENT ? C_I : C_V);
    trace(r, f, radial ? f->hist_r : f->hist_y, NULL, t0, win, a, llo, lhi, 2.0, C_Y);
    /* render.measured: the log's height, thinner and on top of the model's, so
     * that it shows where the two agree too */
    if (!radial && f->has_measured)
        trace(r, f, f->hist_meas, NULL, t0, win, a, llo, lhi, 1.2, C_MEAS);
    event_ticks(r, f, t0, win, a);
}
