/* Figures with PLplot's pngcairo device (see plot.h). */
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <plplot.h>

static const unsigned char PALETTE[LEVA_N_COLORS][3] = {
    {255, 255, 255}, /* 0 background */
    {0, 0, 0},       /* black: axes, text */
    {31, 90, 180},   /* blue */
    {205, 40, 40},   /* red */
    {30, 150, 60},   /* green */
    {235, 140, 0},   /* orange */
    {130, 60, 170},  /* purple */
    {120, 120, 120}, /* grey */
    {0, 160, 180},   /* cyan */
};

static void data_range(const LevaPanel *p, double *x0, double *x1, double *y0, double *y1)
{
    double a = INFINITY, b = -INFINITY, c = INFINITY, d = -INFINITY;
    for (int s = 0; s < p->n_series; s++)
        for (int i = 0; i < p->series[s].n; i++) {
            double x = p->series[s].x[i], y = p->series[s].y[i];
            if (p->logx)
                x = x > 0.0 ? log10(x) : NAN;
            if (!isfinite(x) || !isfinite(y))
                continue;
            a = fmin(a, x);
            b = fmax(b, x);
            c = fmin(c, y);
            d = fmax(d, y);
        }
    if (!(a <= b)) {
        a = 0.0;
        b = 1.0;
    }
    if (!(c <= d)) {
        c = 0.0;
        d = 1.0;
    }
    if (b - a <= 0.0) {
        a -= 0.5;
        b += 0.5;
    }
    double pad = 0.05 * (d - c);
    if (pad <= 0.0)
        pad = fabs(d) > 0.0 ? 0.1 * fabs(d) : 0.5;
    *x0 = a;
    *x1 = b;
    *y0 = c - pad;
    *y1 = d + pad;
}

static void draw_series(const LevaPanel *p, const LevaSeries *s, double *bx, double *by)
{
    plcol0(s->color);
    if (s->style == LEVA_POINTS) {
        int k = 0;
        for (int i = 0; i < s->n; i++) {
            double x = p->logx ? log10(s->x[i]) : s->x[i];
            if (isfinite(x) && isfinite(s->y[i])) {
                bx[k] = x;
                by[k] = s->y[i];
                k++;
            }
        }
        if (k > 0)
            plstring(k, bx, by, s->glyph ? s->glyph : "•");
        return;
    }
    pllsty(s->style == LEVA_DASH ? 3 : 1);
    plwidth(2.0);
    int k = 0;
    for (int i = 0; i <= s->n; i++) {
        double x = i < s->n ? (p->logx ? log10(s->x[i]) : s->x[i]) : NAN;
        double y = i < s->n ? s->y[i] : NAN;
        if (isfinite(x) && isfinite(y)) {
            bx[k] = x;
            by[k] = y;
            k++;
        } else {
            if (k > 1)
                plline(k, bx, by);
            k = 0;
        }
    }
    pllsty(1);
    plwidth(1.0);
}

static void draw_legend(const LevaPanel *p)
{
    int n = 0;
    for (int s = 0; s < p->n_series; s++)
        n += p->series[s].label != NULL;
    if (n == 0)
        return;
    PLINT opt[16], tcol[16], lcol[16], lsty[16], scol[16], snum[16];
    PLFLT lw[16], ssc[16];
    const char *text[16], *sym[16];
    int k = 0;
    for (int s = 0; s < p->n_series && k < 16; s++) {
        const LevaSeries *q = &p->series[s];
        if (!q->label)
            continue;
        opt[k] = q->style == LEVA_POINTS ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
        tcol[k] = LEVA_BLACK;
        lcol[k] = scol[k] = q->color;
        lsty[k] = q->style == LEVA_DASH ? 3 : 1;
        lw[k] = 2.0;
        ssc[k] = 1.0;
        snum[k] = 1;
        sym[k] = q->glyph ? q->glyph : "•";
        text[k] = q->label;
        k++;
    }
    PLFLT w, h;
    PLINT pos = (p->legend_bottom ? PL_POSITION_BOTTOM : PL_POSITION_TOP) | PL_POSITION_INSIDE |
                (p->legend_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, 0.02, 0.03, 0.08,
             0, LEVA_GREY, 1, 0, 0, k, opt, 0.8, 0.8, 1.6, 0.0, tcol,
             (const char *const *)text, NULL, NULL, NULL, NULL, lcol, lsty, lw, scol, ssc, snum,
             (const char *const *)sym);
}

int leva_plot_panels(const char *path, int width, int height, int cols, int rows,
                     const char *title, const LevaPanel *p, int np, char *err, size_t err_size)
{
    size_t plen = strlen(path);
    char *tmp = malloc(plen + 8);
    if (!tmp) {
        snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }
    snprintf(tmp, plen + 8, "%s.tmp", path);
    FILE *probe = fopen(tmp, "wb");
    if (!probe) {
        snprintf(err, err_size, "%s: cannot write", path);
        free(tmp);
        return -1;
    }
    fclose(probe);
    int maxn = 2;
    for (int i = 0; i < np; i++)
        for (int s = 0; s < p[i].n_series; s++)
            maxn = p[i].series[s].n > maxn ? p[i].series[s].n : maxn;
    double *bx = malloc(sizeof *bx * (size_t)maxn), *by = malloc(sizeof *by * (size_t)maxn);
    if (!bx || !by) {
        free(bx);
        free(by);
        free(tmp);
        remove(path);
        snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }

    plsdev("pngcairo");
    plsfnam(tmp);
    plspage(0.0, 0.0, width, height, 0, 0);
    plscmap0n(LEVA_N_COLORS);
    for (int c = 0; c < LEVA_N_COLORS; c++)
        plscol0(c, PALETTE[c][0], PALETTE[c][1], PALETTE[c][2]);
    plinit();
    pladv(0);
    plschr(0.0, 0.9);
    /* margins in pixels, converted to page fractions */
    const double top = 1.0 - (title ? 58.0 : 10.0) / height, left = 0.0, right = 0.99, bottom = 0.0;
    const double cw = (right - left) / cols, ch = (top - bottom) / rows;
    const double ml = 100.0 / width, mb = 72.0 / height, mt = 34.0 / height;
    for (int i = 0; i < np; i++) {
        int cx = i % cols, cy = i / cols;
        double x0 = left + cx * cw, y1 = top - cy * ch;
        /* room for labels: left and bottom margins inside the cell */
        plvpor(x0 + ml, x0 + cw - 0.01, y1 - ch + mb, y1 - mt);
        double a, b, c, d;
        if (p[i].fixed) {
            a = p[i].logx ? log10(p[i].xmin) : p[i].xmin;
            b = p[i].logx ? log10(p[i].xmax) : p[i].xmax;
            c = p[i].ymin;
            d = p[i].ymax;
        } else
            data_range(&p[i], &a, &b, &c, &d);
        plwind(a, b, c, d);
        plcol0(LEVA_GREY);
        pllsty(2);
        plbox(p[i].logx ? "glh" : "g", 0.0, 0, "g", 0.0, 0);
        pllsty(1);
        plcol0(LEVA_BLACK);
        plbox(p[i].logx ? "bclnst" : "bcnst", 0.0, 0, "bcnstv", 0.0, 0);
        pllab(p[i].xlabel ? p[i].xlabel : "", p[i].ylabel ? p[i].ylabel : "",
              p[i].title ? p[i].title : "");
        /* clip to the window */
        for (int s = 0; s < p[i].n_series; s++)
            draw_series(&p[i], &p[i].series[s], bx, by);
        plcol0(LEVA_BLACK);
        draw_legend(&p[i]);
    }
    if (title) {
        plvpor(0.0, 1.0, 0.0, 1.0);
        plwind(0.0, 1.0, 0.0, 1.0);
        plcol0(LEVA_BLACK);
        plschr(0.0, 1.1);
        plptex(0.5, 1.0 - 24.0 / height, 1.0, 0.0, 0.5, title);
    }
    plend();
    free(bx);
    free(by);
    if (rename(tmp, path) != 0) {
        snprintf(err, err_size, "%s: cannot rename the temporary file", path);
        remove(tmp);
        free(tmp);
        return -1;
    }
    free(tmp);
    return 0;
}

/* ---- Bode ------------------------------------------------------------------ */

int leva_plot_bode(const char *path, const LevaTransfer *correct, const LevaTransfer *paper,
                   char *err, size_t err_size)
{
    enum { NW = 600 };
    double lo1, hi1, lo2, hi2;
    leva_freq_range(correct, &lo1, &hi1);
    leva_freq_range(paper, &lo2, &hi2);
    double lo = fmin(lo1, lo2), hi = fmax(hi1, hi2);
    static double w[2][NW], mag[2][NW], ph[2][NW];
    leva_bode(correct, lo, hi, NW, w[0], mag[0], ph[0]);
    leva_bode(paper, lo, hi, NW, w[1], mag[1], ph[1]);
    LevaMargins m[2];
    leva_margins(correct, &m[0]);
    leva_margins(paper, &m[1]);
    /* markers at the crossovers */
    double gx[2][1], gy[2][1], px[2][1], py[2][1];
    for (int v = 0; v < 2; v++) {
        gx[v][0] = m[v].gain_crossover;
        gy[v][0] = isfinite(gx[v][0]) ? 0.0 : NAN;
        px[v][0] = m[v].phase_crossover;
        py[v][0] = isfinite(px[v][0]) ? -180.0 : NAN;
    }
    double one_x[2] = {lo, hi}, zero_db[2] = {0.0, 0.0}, m180[2] = {-180.0, -180.0};
    char lab[2][96];
    for (int v = 0; v < 2; v++) {
        const LevaMargins *q = &m[v];
        char gm[40] = "GM none", pm[40] = "PM none";
        if (isfinite(q->gain))
            snprintf(gm, sizeof gm, "GM %.1f dB", 20.0 * log10(q->gain));
        if (isfinite(q->phase_deg))
            snprintf(pm, sizeof pm, "PM %.1f°", q->phase_deg);
        snprintf(lab[v], sizeof lab[v], "%s (%s, %s)", v ? "paper eq. 30" : "correct Jacobian",
                 gm, pm);
    }
    LevaSeries sm[] = {
        {one_x, zero_db, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {w[0], mag[0], NW, lab[0], LEVA_BLUE, LEVA_LINE, NULL},
        {w[1], mag[1], NW, lab[1], LEVA_RED, LEVA_LINE, NULL},
        {gx[0], gy[0], 1, NULL, LEVA_BLUE, LEVA_POINTS, "●"},
        {gx[1], gy[1], 1, NULL, LEVA_RED, LEVA_POINTS, "●"},
    };
    LevaSeries sp[] = {
        {one_x, m180, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {w[0], ph[0], NW, "correct", LEVA_BLUE, LEVA_LINE, NULL},
        {w[1], ph[1], NW, "paper", LEVA_RED, LEVA_LINE, NULL},
        {px[0], py[0], 1, NULL, LEVA_BLUE, LEVA_POINTS, "●"},
        {px[1], py[1], 1, NULL, LEVA_RED, LEVA_POINTS, "●"},
    };
    LevaPanel pan[2] = {
        {"Magnitude", "", "|G(jω)| (dB)", true, false, 0, 0, 0, 0, sm, 5, false, false},
        {"Phase", "ω (rad/s)", "arg G(jω) (deg)", true, false, 0, 0, 0, 0, sp, 5, false, false},
    };
    return leva_plot_panels(path, 1000, 800, 1, 2, "Bode plot of G(s) = Y(s)/V(s) (cf. paper Fig. 12)",
                            pan, 2, err, err_size);
}

/* ---- root locus -------------------------------------------------------------- */

int leva_plot_rlocus(const char *path, const LevaTransfer *tf, const char *name,
                     char *err, size_t err_size)
{
    enum { NK = 1500 };
    const int n = tf->den_deg;
    static double K[NK];
    static LevaComplex cl[NK * 4];
    static double re[NK * 4], im[NK * 4];
    LevaComplex p[4], z[4];
    int np = leva_poles(tf, p), nz = leva_zeros(tf, z);
    if (np < 0 || nz < 0) {
        snprintf(err, err_size, "%s: root finding failed", path);
        return -1;
    }
    /* gains spanning the locus: 1e-4 .. 1e4 times the gain that puts the
     * closed-loop constant term at the size of the open-loop one */
    double k0 = 1.0;
    if (tf->num[tf->num_deg] != 0.0) {
        double ref = tf->den[n - 1] != 0.0 ? tf->den[n - 1] : tf->den[n - 2];
        k0 = fabs(ref / tf->num[tf->num_deg]);
    }
    for (int i = 0; i < NK; i++)
        K[i] = k0 * pow(10.0, -5.0 + 13.0 * i / (NK - 1));
    if (leva_rlocus(tf, K, NK, cl) != 0) {
        snprintf(err, err_size, "%s: root finding failed", path);
        return -1;
    }
    for (int i = 0; i < NK * n; i++) {
        re[i] = cl[i].re;
        im[i] = cl[i].im;
    }
    double pr[4], pi[4], zr[4], zi[4];
    double slow = 0.0, fast = 0.0;
    for (int i = 0; i < np; i++) {
        pr[i] = p[i].re;
        pi[i] = p[i].im;
        double a = hypot(p[i].re, p[i].im);
        fast = fmax(fast, a);
    }
    for (int i = 0; i < np; i++) {
        double a = hypot(p[i].re, p[i].im);
        if (a < 0.1 * fast)
            slow = fmax(slow, a);
    }
    for (int i = 0; i < nz; i++) {
        zr[i] = z[i].re;
        zi[i] = z[i].im;
    }
    if (slow == 0.0)
        slow = 1.0;
    double zx = 4.0 * slow;
    double axis_x[2] = {-1e9, 1e9}, axis_y0[2] = {0.0, 0.0};
    double vx[2] = {0.0, 0.0}, vy[2] = {-1e9, 1e9};
    LevaSeries s[] = {
        {axis_x, axis_y0, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {vx, vy, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {re, im, NK * n, "closed-loop poles, K > 0", LEVA_BLUE, LEVA_POINTS, "•"},
        {pr, pi, np, "open-loop poles", LEVA_RED, LEVA_POINTS, "×"},
        {zr, zi, nz, nz ? "zeros" : NULL, LEVA_GREEN, LEVA_POINTS, "○"},
    };
    double R = 1.3 * fast;
    char t1[96], t2[96];
    snprintf(t1, sizeof t1, "whole locus (%s model)", name);
    snprintf(t2, sizeof t2, "zoom on the slow poles (%s model)", name);
    LevaPanel pan[2] = {
        {t1, "Re s (1/s)", "Im s (1/s)", false, true, -R, 0.3 * R, -0.8 * R, 0.8 * R, s, 5, true, false},
        {t2, "Re s (1/s)", "Im s (1/s)", false, true, -2.0 * zx, zx, -1.5 * zx, 1.5 * zx, s, 5, true, false},
    };
    char title[128];
    snprintf(title, sizeof title, "Root locus of 1 + K G(s), %s model (cf. paper Fig. 11)", name);
    return leva_plot_panels(path, 1200, 600, 2, 1, title, pan, 2, err, err_size);
}
