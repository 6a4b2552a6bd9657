/* Figures with PLplot's cairo devices: PNG, PDF, SVG (see plot.h). */
#include "plot/plot.h"
#include "util/util_outfile.h"
#include "util/util_ext.h"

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
    pllsty(s->style == LEVA_DASH ? 3 : s->style == LEVA_DOT ? 2 : 1);
    plwidth(s->style == LEVA_DOT ? 1.5 : 2.0);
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

/* ---- legend ------------------------------------------------------------------ */

typedef struct Legend {
    int n;
    PLINT opt[16], tcol[16], lcol[16], lsty[16], scol[16], snum[16];
    PLFLT lw[16], ssc[16];
    const char *text[16], *sym[16];
    PLFLT plot_width;       /* room for the line or symbol samples */
    PLFLT scale;            /* text size, of the panel's character height */
    int nrow, ncol;         /* layout, row-major */
} Legend;

/* The legend entries of a panel; with invisible, every colour is the background
 * (for measuring the box before anything else is drawn). */
static void legend_build(const LevaPanel *p, bool invisible, Legend *L)
{
    int k = 0, samples = 0;
    for (int s = 0; s < p->n_series && k < 16; s++) {
        const LevaSeries *q = &p->series[s];
        if (!q->label)
            continue;
        L->opt[k] = q->style == LEVA_NOTE     ? PL_LEGEND_NONE
                    : q->style == LEVA_POINTS ? PL_LEGEND_SYMBOL
                                              : PL_LEGEND_LINE;
        samples += q->style != LEVA_NOTE;
        L->tcol[k] = invisible ? 0 : LEVA_BLACK;
        L->lcol[k] = L->scol[k] = invisible ? 0 : q->color;
        L->lsty[k] = q->style == LEVA_DASH ? 3 : q->style == LEVA_DOT ? 2 : 1;
        L->lw[k] = 2.0;
        L->ssc[k] = 1.0;
        L->snum[k] = 1;
        L->sym[k] = q->glyph ? q->glyph : "•";
        L->text[k] = q->label;
        k++;
    }
    L->n = k;
    L->ncol = p->text_only && p->legend_cols > 1 && k > 0 ? p->legend_cols : 1;
    L->nrow = (k + L->ncol - 1) / L->ncol;
    L->plot_width = samples ? (p->text_only ? 0.05 : 0.08) : 0.0;
    L->scale = p->text_only ? 0.75 : 0.8;
}

static const PLFLT LEG_DX = 0.02, LEG_DY = 0.03;
static const PLFLT TITLE_DISP = 1.0;   /* panel title's baseline above the frame, character heights */   /* offsets from the corner, viewport units */

/* Draw the legend at corner pos; returns its width and height in viewport units. */
static void legend_draw(const LevaPanel *p, const Legend *L, PLINT pos, bool invisible,
                        PLFLT *w, PLFLT *h)
{
    PLINT opt = p->text_only || invisible ? 0 : PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX;
    if (L->ncol > 1)
        opt |= PL_LEGEND_ROW_MAJOR;
    PLFLT offset = L->plot_width > 0.0 ? 0.8 : 0.2, scale = L->scale;
    pllegend(w, h, opt, pos, LEG_DX, LEG_DY, L->plot_width, 0, LEVA_GREY, 1, L->nrow, L->ncol, L->n,
             L->opt, offset, scale, 1.6, 0.0, L->tcol, (const char *const *)L->text, NULL, NULL,
             NULL, NULL, L->lcol, L->lsty, L->lw, L->scol, L->ssc, L->snum,
             (const char *const *)L->sym);
}

/* Box of a legend w x h at corner pos, in viewport units [0, 1]. */
static void legend_box(PLINT pos, PLFLT w, PLFLT h, double box[4])
{
    bool left = pos & PL_POSITION_LEFT, bottom = pos & PL_POSITION_BOTTOM;
    box[0] = left ? LEG_DX : 1.0 - LEG_DX - w;
    box[1] = box[0] + w;
    box[2] = bottom ? LEG_DY : 1.0 - LEG_DY - h;
    box[3] = box[2] + h;
}

static bool in_box(const double box[4], double u, double v)
{
    /* pllegend's reported height runs a little short of the drawn box (by about
     * 0.04 of a small viewport, measured on these figures): pad y more than x */
    const double px = 0.015, py = 0.05;
    return u >= box[0] - px && u <= box[1] + px && v >= box[2] - py && v <= box[3] + py;
}

/* How much of the panel's data the box covers: points inside, and samples every
 * 0.004 viewport units along lines.  (a, b, c, d): the window. */
static long legend_cover(const LevaPanel *p, const double win[4], const double box[4])
{
    long hits = 0;
    const double sx = 1.0 / (win[1] - win[0]), sy = 1.0 / (win[3] - win[2]);
    for (int s = 0; s < p->n_series; s++) {
        const LevaSeries *q = &p->series[s];
        if (q->style == LEVA_NOTE)
            continue;
        double pu = NAN, pv = NAN;
        for (int i = 0; i < q->n; i++) {
            double x = p->logx ? (q->x[i] > 0.0 ? log10(q->x[i]) : NAN) : q->x[i];
            double u = (x - win[0]) * sx, v = (q->y[i] - win[2]) * sy;
            if (!isfinite(u) || !isfinite(v)) {
                pu = pv = NAN;
                continue;
            }
            if (q->style == LEVA_POINTS || !isfinite(pu)) {
                hits += in_box(box, u, v);
            } else {
                /* clip the segment to the viewport before sampling (long axis lines) */
                double u0 = pu, v0 = pv, u1 = u, v1 = v;
                double t0 = 0.0, t1 = 1.0, du = u1 - u0, dv = v1 - v0;
                const double pp[4] = {-du, du, -dv, dv}, qq[4] = {u0, 1.0 - u0, v0, 1.0 - v0};
                bool keep = true;
                for (int e = 0; e < 4 && keep; e++) {
                    if (pp[e] == 0.0) {
                        keep = qq[e] >= 0.0;
                    } else {
                        double r = qq[e] / pp[e];
                        if (pp[e] < 0.0)
                            t0 = fmax(t0, r);
                        else
                            t1 = fmin(t1, r);
                        keep = t0 <= t1;
                    }
                }
                if (keep) {
                    double len = hypot(du, dv) * (t1 - t0);
                    int m = (int)ceil(len / 0.004);
                    for (int j = 1; j <= m; j++) {
                        double t = t0 + (t1 - t0) * j / m;
                        hits += in_box(box, u0 + t * du, v0 + t * dv);
                    }
                }
            }
            pu = u;
            pv = v;
        }
    }
    return hits;
}

/* Measure the legend L in columns ncol by drawing it in the background colour
 * (before anything else is drawn in the viewport). */
static void legend_measure(const LevaPanel *p, Legend *L, int ncol, PLFLT *w, PLFLT *h)
{
    L->ncol = ncol;
    L->nrow = (L->n + ncol - 1) / ncol;
    plwind(0.0, 1.0, 0.0, 1.0);
    legend_draw(p, L, PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE |
                PL_POSITION_VIEWPORT, true, w, h);
}

/* Shrink the legend's text until it fits the viewport's width with its
 * corner offsets (a long fit formula cut at the image edge otherwise); not
 * below 0.55 of the panel's character height. */
static void legend_fit(const LevaPanel *p, Legend *L, int ncol, PLFLT *w, PLFLT *h)
{
    legend_measure(p, L, ncol, w, h);
    while (*w > 1.0 - 2.0 * LEG_DX && L->scale > 0.55) {
        L->scale *= 0.94;
        legend_measure(p, L, ncol, w, h);
    }
}

/* The least covered corner of the four, in the order of preference. */
static PLINT legend_corner(const LevaPanel *p, const PLINT order[4], bool top_only, PLFLT w,
                           PLFLT h, const double win[4], long *hits_out)
{
    PLINT best = order[0];
    long best_hits = -1;
    for (int k = 0; k < 4; k++) {
        if (top_only && !(order[k] & PL_POSITION_TOP))
            continue;
        double box[4];
        legend_box(order[k], w, h, box);
        long hits = legend_cover(p, win, box);
        if (best_hits < 0 || hits < best_hits) {
            best_hits = hits;
            best = order[k];
        }
    }
    *hits_out = best_hits;
    return best;
}

/* Choose the corner for the legend L (invisible colours).  If every corner covers
 * data and the range is free, the y range grows at the top by the legend's height,
 * with the legend in as many columns as fit the width (the least headroom). */
static PLINT legend_place(const LevaPanel *p, Legend *L, double win[4])
{
    PLINT pref_x = p->legend_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT;
    PLINT pref_y = p->legend_bottom ? PL_POSITION_BOTTOM : PL_POSITION_TOP;
    PLINT other_x = pref_x ^ (PL_POSITION_LEFT | PL_POSITION_RIGHT);
    PLINT other_y = pref_y ^ (PL_POSITION_TOP | PL_POSITION_BOTTOM);
    const PLINT order[4] = {pref_y | pref_x, pref_y | other_x, other_y | pref_x,
                            other_y | other_x};
    const PLINT flags = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT;
    PLFLT w, h;
    legend_fit(p, L, 1, &w, &h);
    long hits;
    PLINT best = legend_corner(p, order, false, w, h, win, &hits);
    if (hits == 0 || p->fixed)
        return best | flags;
    int best_ncol = 1;
    PLFLT best_h = h;
    for (int ncol = 2; ncol <= L->n; ncol++) {
        PLFLT wc, hc;
        legend_measure(p, L, ncol, &wc, &hc);
        if (wc <= 1.0 - 2.0 * LEG_DX && hc < best_h) {
            best_h = hc;
            best_ncol = ncol;
        }
    }
    legend_fit(p, L, best_ncol, &w, &h);
    if (h >= 0.6)
        return best | flags;
    /* room at the top: the data's top at 1 - LEG_DY - h - 0.06 of the height */
    win[3] = win[2] + (win[3] - win[2]) / (1.0 - LEG_DY - h - 0.06);
    return legend_corner(p, order, true, w, h, win, &hits) | flags;
}

/* Equal units per pixel on both axes of the window win (x0, x1, y0, y1) over
 * the viewport vp (page fractions of a width x height px page): the tighter
 * axis widened about its centre. */
static void equal_aspect(double win[4], const double vp[4], int width, int height)
{
        /* units per pixel equal: widen the tighter axis about its centre */
        double ux = (win[1] - win[0]) / ((vp[1] - vp[0]) * width);
        double uy = (win[3] - win[2]) / ((vp[3] - vp[2]) * height);
        int ax = ux > uy ? 2 : 0;
        double u = fmax(ux, uy), npx = ax ? (vp[3] - vp[2]) * height : (vp[1] - vp[0]) * width;
        double mid = 0.5 * (win[ax] + win[ax + 1]);
        win[ax] = mid - 0.5 * u * npx;
        win[ax + 1] = mid + 0.5 * u * npx;
}

/* A data panel in its viewport vp and window win: the grid and the frame
 * (y ticks at least ~32 px apart, ts: the text scale), the axis labels and
 * the title, the series (bx, by: scratch of the longest series' size) and the
 * text labels inside the window. */
static void draw_panel(const LevaPanel *P, const double win[4], const double vp[4], int height,
                       double ts, double *bx, double *by)
{
    /* y ticks at least ~32 px apart: a 1-2-5 step (PLplot's own choice
     * crowds the labels of short panels) */
    double ypx = (vp[3] - vp[2]) * height, raw = (win[3] - win[2]) / fmax(2.0, floor(ypx / (32.0 * ts)));
    double mag = pow(10.0, floor(log10(raw))), nrm = raw / mag;
    double ytick = (nrm <= 1.001 ? 1.0 : nrm <= 2.001 ? 2.0 : nrm <= 5.001 ? 5.0 : 10.0) * mag;
    if (!isfinite(ytick) || !(ytick > 0.0))
        ytick = 0.0;
    /* at least two labelled ticks, so that the axis has a scale (a residual
     * of +-1.5 mm got only "0" with a step of 2): down the 1-2-5 sequence
     * until two fit */
    for (int k = 0; k < 6 && ytick > 0.0 &&
                    floor(win[3] / ytick) - ceil(win[2] / ytick) + 1.0 < 2.0; k++) {
        double m10 = pow(10.0, floor(log10(ytick) + 1e-9)), d = ytick / m10;
        ytick = (d > 4.999 ? 2.0 : d > 1.999 ? 1.0 : 0.5) * m10;
    }
    plcol0(LEVA_GREY);
    pllsty(2);
    plbox(P->logx ? "glh" : "g", 0.0, 0, "g", ytick, 0);
    pllsty(1);
    plcol0(LEVA_BLACK);
    plbox(P->logx ? "bclnst" : "bcnst", 0.0, 0, "bcnstv", ytick, 0);
    pllab(P->xlabel ? P->xlabel : "", P->ylabel ? P->ylabel : "", "");
    if (P->title)   /* left-aligned, close above its own frame */
        plmtex("t", TITLE_DISP, 0.0, 0.0, P->title);
    for (int s = 0; s < P->n_series; s++)
        if (P->series[s].style != LEVA_NOTE)
            draw_series(P, &P->series[s], bx, by);
    plschr(0.0, 0.7);
    for (int k = 0; k < P->n_labels; k++) {
        const LevaLabel *q = &P->labels[k];
        double x = P->logx ? log10(q->x) : q->x;
        if (isfinite(x) && isfinite(q->y) && x >= win[0] && x <= win[1] &&
            q->y >= win[2] && q->y <= win[3]) {
            plcol0(q->color ? q->color : LEVA_BLACK);
            /* a character's width to the right of the point */
            plptex(x + 0.012 * (win[1] - win[0]), q->y, 1.0, 0.0, 0.0, q->text);
        }
    }
    plschr(0.0, 0.9);
}

/* The panel's key at pos, drawn in the rows, columns and scale the
 * invisible pass (legend_build with invisible true, then legend_place)
 * chose for L. */
static void draw_legend(const LevaPanel *P, Legend *L, PLINT pos)
{
    PLFLT lw, lh;
    int nrow = L->nrow, ncol = L->ncol;
    PLFLT scale = L->scale;
    legend_build(P, false, L);
    L->nrow = nrow;
    L->ncol = ncol;
    L->scale = scale;
    legend_draw(P, L, pos, false, &lw, &lh);
}

int leva_plot_panels(const char *path, int width, int height, int cols, int rows,
                     const char *title, const LevaPanel *p, int np, char *err, size_t err_size)
{
    const char *dev = lev_figure_device(path);
    if (!dev) {
        snprintf(err, err_size, "%s: unsupported figure format (use .png, .pdf or .svg)", path);
        return -1;
    }
    LevOutPath out;   /* written atomically (util/util_outfile.h) */
    if (lev_outpath_begin(&out, path, false, err, err_size) != 0)
        return -1;
    int maxn = 2;
    for (int i = 0; i < np; i++)
        for (int s = 0; s < p[i].n_series; s++)
            maxn = p[i].series[s].n > maxn ? p[i].series[s].n : maxn;
    double *bx = malloc(sizeof *bx * (size_t)maxn), *by = malloc(sizeof *by * (size_t)maxn);
    if (!bx || !by) {
        free(bx);
        free(by);
        lev_outpath_abort(&out);
        snprintf(err, err_size, "%s: out of memory", path);
        return -1;
    }

    plsdev(dev);
    plsfnam(lev_outpath_file(&out));
    plspage(0.0, 0.0, width, height, 0, 0);
    plscmap0n(LEVA_N_COLORS);
    for (int c = 0; c < LEVA_N_COLORS; c++)
        plscol0(c, PALETTE[c][0], PALETTE[c][1], PALETTE[c][2]);
    plinit();
    pladv(0);
    plschr(0.0, 0.9);
    /* margins in pixels, converted to page fractions; without a figure title the
     * panel titles still need room at the top */
    const double top = 1.0 - (title ? 62.0 : 12.0) / height, left = 0.0, right = 0.99, bottom = 0.0;
    const double cw = (right - left) / cols, ch = (top - bottom) / rows;
    /* PLplot scales text with the page width: so do the label margins */
    const double ts = width > 1000 ? width / 1000.0 : 1.0;
    const double ml = 124.0 * ts / width;
    /* Vertical margins from the measured character height (plgchr, mm, over
     * the page's height plgspa, mm), in PLplot's units of text displacement
     * (plmtex: character heights from the viewport's edge):
     *   below: tick labels (baseline ~1.5 ch below, descenders to ~2.2 ch),
     *          the x label (pllab: baseline 3.2 ch, to ~3.9 ch);
     *   above: the panel's title, its baseline TITLE_DISP ch above the frame
     *          (to ~TITLE_DISP + 1.1 ch).
     * The gap from the panel above's tick labels to a title is then
     * mb_plain + mt - 2.2 - (TITLE_DISP + 1.1) = 1.6 ch, more than the title's
     * ~1 ch from its own frame: a title reads as its own panel's, never as
     * the x label of the one above. */
    PLFLT chr_def, chr_mm, sx0, sx1, sy0, sy1;
    plgchr(&chr_def, &chr_mm);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    const double chy = sy1 > sy0 ? chr_mm / (sy1 - sy0) : 36.0 / height;   /* page fraction */
    const double mb_plain = 3.4 * chy, mb_xlabel = 4.4 * chy, mt = TITLE_DISP * chy + 1.5 * chy;
    /* right: half the widest x tick label ("10^4", "1400") sticks out past the frame */
    const double chx = sx1 > sx0 ? chr_mm / (sx1 - sx0) : 0.01;
    const double mr = fmax(0.01, 1.5 * chx);
    for (int i = 0; i < np; i++) {
        const LevaPanel *P = &p[i];
        int cx = i % cols, cy = i / cols;
        double c0 = left + cx * cw, c1 = c0 + cw, c2 = top - (cy + 1) * ch, c3 = top - cy * ch;
        if (P->cell[1] > P->cell[0] && P->cell[3] > P->cell[2]) {
            c0 = P->cell[0];
            c1 = P->cell[1];
            c2 = P->cell[2];
            c3 = fmin(P->cell[3], top);
        }
        /* room for labels: left and bottom margins inside the cell */
        double mb = P->xlabel && P->xlabel[0] ? mb_xlabel : mb_plain;
        double vp[4] = {c0 + ml, c1 - mr, c2 + mb, c3 - (P->title ? mt : 0.8 * chy)};
        if (P->text_only)
            vp[0] = c0 + 0.01, vp[2] = c2 + 0.01;
        plvpor(vp[0], vp[1], vp[2], vp[3]);
        double win[4];
        if (P->fixed) {
            win[0] = P->logx ? log10(P->xmin) : P->xmin;
            win[1] = P->logx ? log10(P->xmax) : P->xmax;
            win[2] = P->ymin;
            win[3] = P->ymax;
        } else
            data_range(P, &win[0], &win[1], &win[2], &win[3]);
        if (P->equal_aspect)
            equal_aspect(win, vp, width, height);
        Legend L;
        legend_build(P, true, &L);
        PLINT pos = PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE | PL_POSITION_VIEWPORT;
        if (L.n > 0 && !P->text_only) {
            pos = legend_place(P, &L, win);
        }
        plwind(win[0], win[1], win[2], win[3]);
        if (!P->text_only) {
            draw_panel(P, win, vp, height, ts, bx, by);
        } else if (P->title) {
            plcol0(LEVA_BLACK);
            plmtex("t", 1.0, 0.0, 0.0, P->title);
        }
        plcol0(LEVA_BLACK);
        if (L.n > 0)
            draw_legend(P, &L, pos);
    }
    if (title) {
        plvpor(0.0, 1.0, 0.0, 1.0);
        plwind(0.0, 1.0, 0.0, 1.0);
        plcol0(LEVA_BLACK);
        plschr(0.0, 1.1);
        plptex(0.5, 1.0 - 26.0 / height, 1.0, 0.0, 0.5, title);
    }
    plend();
    free(bx);
    free(by);
    return lev_outpath_commit(&out, err, err_size);
}

/* ---- Bode ------------------------------------------------------------------ */

/* The frequency range of a Bode plot: from a decade below the slowest
 * non-zero pole or zero of either variant to the decade of the fastest (the
 * electrical pole), where the magnitude is already far below 0 dB. */
static void bode_range(const LevaTransfer *a, const LevaTransfer *b, double *lo, double *hi)
{
    double mn = INFINITY, mx = 0.0;
    const LevaTransfer *tf[2] = {a, b};
    for (int v = 0; v < 2; v++) {
        LevaComplex r[8];
        int n = leva_poles(tf[v], r);
        int m = n >= 0 ? leva_zeros(tf[v], r + n) : -1;
        n = (n > 0 ? n : 0) + (m > 0 ? m : 0);
        for (int i = 0; i < n; i++) {
            double w = hypot(r[i].re, r[i].im);
            if (w > 0.0) {
                mn = fmin(mn, w);
                mx = fmax(mx, w);
            }
        }
    }
    if (!(mx > 0.0))
        mn = mx = 1.0;
    *lo = pow(10.0, floor(log10(mn)) - 1.0);
    *hi = pow(10.0, ceil(log10(mx)));
    if (*hi <= *lo * 10.0)
        *hi = *lo * 1e3;
}

int leva_plot_bode(const char *path, const LevaTransfer *correct, const LevaTransfer *paper,
                   const char *title, char *err, size_t err_size)
{
    enum { NW = 600 };
    /* paper NULL (a model the paper's variant does not describe): the
     * correct curve alone, the paper's series left empty */
    const int np = paper ? NW : 0;
    if (!paper)
        paper = correct;
    double lo, hi;
    bode_range(correct, paper, &lo, &hi);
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
    char lab[2][160];
    for (int v = 0; v < 2; v++) {
        const LevaMargins *q = &m[v];
        char gm[48] = "GM none", pm[48] = "PM none";
        if (isfinite(q->gain))
            snprintf(gm, sizeof gm, "GM %.1f dB at %.3g rad/s", 20.0 * log10(q->gain),
                     q->phase_crossover);
        if (isfinite(q->phase_deg))
            snprintf(pm, sizeof pm, "PM %.1f° at %.3g rad/s", q->phase_deg, q->gain_crossover);
        snprintf(lab[v], sizeof lab[v], "%s: %s, %s",
                 v ? "paper model (eq. 28)" : "correct Jacobian", gm, pm);
    }
    LevaSeries sm[] = {
        {one_x, zero_db, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {w[0], mag[0], NW, NULL, LEVA_BLUE, LEVA_LINE, NULL},
        {w[1], mag[1], np, NULL, LEVA_RED, LEVA_LINE, NULL},
        {gx[0], gy[0], 1, NULL, LEVA_BLUE, LEVA_POINTS, "●"},
        {gx[1], gy[1], np ? 1 : 0, NULL, LEVA_RED, LEVA_POINTS, "●"},
    };
    LevaSeries sp[] = {
        {one_x, m180, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {w[0], ph[0], NW, NULL, LEVA_BLUE, LEVA_LINE, NULL},
        {w[1], ph[1], np, NULL, LEVA_RED, LEVA_LINE, NULL},
        {px[0], py[0], 1, NULL, LEVA_BLUE, LEVA_POINTS, "●"},
        {px[1], py[1], np ? 1 : 0, NULL, LEVA_RED, LEVA_POINTS, "●"},
    };
    /* the key above the panels: it covers no curve */
    LevaSeries key[] = {
        {NULL, NULL, 0, lab[0], LEVA_BLUE, LEVA_LINE, NULL},
        {NULL, NULL, 0, np ? lab[1] : NULL, LEVA_RED, LEVA_LINE, NULL},
        {NULL, NULL, 0, "● at 0 dB: phase margin; ● at −180°: gain margin", LEVA_GREY,
         LEVA_NOTE, NULL},
    };
    const double H = 900.0, top = 1.0 - 62.0 / H, key_b = top - 150.0 / H;
    const double mid = 0.5 * key_b + 12.0 / H;
    LevaPanel pan[3] = {
        {.series = key, .n_series = 3, .text_only = true, .cell = {0.08, 0.99, key_b, top}},
        {.title = "Magnitude", .ylabel = "|G(jω)| (dB)", .logx = true, .series = sm,
         .n_series = 5, .cell = {0.0, 0.99, mid, key_b}},
        {.title = "Phase", .xlabel = "ω (rad/s)", .ylabel = "arg G(jω) (deg)", .logx = true,
         .series = sp, .n_series = 5, .cell = {0.0, 0.99, 0.0, mid}},
    };
    return leva_plot_panels(path, 1000, (int)H, 1, 2,
                            title ? title : "Bode plot of G(s) = Y(s)/V(s) (cf. paper Fig. 12)",
                            pan, 3, err, err_size);
}

/* ---- root locus -------------------------------------------------------------- */

static void fmt_pole(char *buf, size_t n, LevaComplex z)
{
    double re = fabs(z.re) < 1e-12 ? 0.0 : z.re;
    if (z.im == 0.0)
        snprintf(buf, n, "%.4g", re);
    else
        snprintf(buf, n, "%.4g %s %.4gj", re, z.im < 0 ? "−" : "+", fabs(z.im));
}

/* The closed-loop roots of 1 + K G(s) for NK gains K[] spanning the locus
 * (1e-5 .. 1e8 times the gain that puts the closed-loop constant term at the
 * size of the open-loop one): re, im (1/s) and re_k, im_k (1000/s), n per
 * gain.  0, or -1 with "path: root finding failed". */
static int locus_points(const char *path, const LevaTransfer *tf, int NK, double *K,
                        LevaComplex *cl, double *re, double *im, double *re_k, double *im_k,
                        char *err, size_t err_size)
{
    const int n = tf->den_deg;
    /* gains spanning the locus: 1e-5 .. 1e8 times the gain that puts the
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
        re_k[i] = 1e-3 * re[i];     /* the whole plane in units of 1000 1/s */
        im_k[i] = 1e-3 * im[i];
    }
    return 0;
}

/* Gains at whole decades along the branches (upper half plane and real axis,
 * in the main panel's window of size E (1/s) only), as 10^j labels gl[] at
 * (gx, gy), not on an open-loop pole p[] and not crowded.  Their count (at
 * most NL). */
static int decade_labels(const LevaTransfer *tf, const double *K, int NK, const LevaComplex *p,
                         int np, double E, int NL, LevaLabel *gl, char (*gtext)[32], double *gx,
                         double *gy)
{
    const int n = tf->den_deg;
    int ng = 0;
    for (int j = (int)ceil(log10(K[0])); j <= (int)floor(log10(K[NK - 1])) && ng < NL - 4; j++) {
        double Kj = pow(10.0, j);
        LevaComplex r[4];
        if (leva_rlocus(tf, &Kj, 1, r) != 0)
            continue;
        for (int i = 0; i < n && ng < NL; i++) {
            if (r[i].im < 0.0 || r[i].re < -4.0 * E || r[i].re > 2.5 * E || r[i].im > 3.0 * E)
                continue;
            bool at_pole = false;   /* not yet moved off an open-loop pole: no label */
            for (int q = 0; q < np; q++)
                at_pole = at_pole || hypot(r[i].re - p[q].re, r[i].im - p[q].im) < 0.08 * E;
            bool crowded = false;   /* a label already this close: skip (legible text) */
            for (int q = 0; q < ng; q++)
                crowded = crowded || hypot(r[i].re - gx[q], r[i].im - gy[q]) < 0.4 * E;
            if (at_pole || crowded)
                continue;
            gx[ng] = r[i].re;
            gy[ng] = r[i].im;
            snprintf(gtext[ng], sizeof gtext[ng], "10#u%d#d", j);
            /* on the real axis the text goes under the axis, else right of the point */
            bool real = fabs(r[i].im) < 1e-6 * E;
            gl[ng] = (LevaLabel){real ? r[i].re - 0.15 * E : r[i].re,
                                 real ? -0.35 * E : r[i].im, gtext[ng], LEVA_BLACK};
            ng++;
        }
    }
    return ng;
}

/* The notes under the key: the open-loop poles p[] (1/s) and what
 * proportional feedback does (n_origin poles at s = 0; stable up to the gain
 * margin gain when the locus crosses, cross[0] set).  Their count. */
static int rlocus_notes(char (*note)[128], const LevaComplex *p, int np, int n_origin,
                        const char *cross, double gain)
{
    int nn = 0;
    {
        size_t w = (size_t)snprintf(note[nn], sizeof note[nn], "poles (1/s):");
        for (int i = 0; i < np && w < sizeof note[nn]; i++) {
            char b[48];
            fmt_pole(b, sizeof b, p[i]);
            w += (size_t)snprintf(note[nn] + w, sizeof note[nn] - w, "%s %s", i ? "," : "", b);
        }
        nn++;
    }
    if (n_origin >= 2) {
        snprintf(note[nn++], sizeof note[0], "%d poles at s = 0: no K > 0 stabilises", n_origin);
    } else if (cross[0]) {
        snprintf(note[nn++], sizeof note[0], "stable for 0 < K < %.3g V/m", gain);
    }
    snprintf(note[nn++], sizeof note[0], "gain K (V/m) marked at decades 10#un#d");
    return nn;
}

/* The key beside the plot (so it never covers a branch): the labelled series
 * of s[2 .. 7) with no points (their labels taken off s), then the nn notes.
 * The number of key entries (the notes follow them in sn). */
static int key_entries(LevaSeries *s, LevaSeries *sn, char (*note)[128], int nn)
{
    int nk = 0;
    for (int i = 2; i < 7; i++)
        if (s[i].label && s[i].n > 0) {
            sn[nk] = s[i];
            sn[nk].n = 0;
            s[i].label = NULL;
            nk++;
        }
    for (int i = 0; i < nn; i++)
        sn[nk + i] = (LevaSeries){NULL, NULL, 0, note[i], LEVA_BLACK, LEVA_NOTE, NULL};
    return nk;
}

int leva_plot_rlocus(const char *path, const LevaTransfer *tf, const char *name,
                     const char *title_in, char *err, size_t err_size)
{
    enum { NK = 2000 };
    const int n = tf->den_deg;
    static double K[NK];
    static LevaComplex cl[NK * 4];
    static double re[NK * 4], im[NK * 4], re_k[NK * 4], im_k[NK * 4];
    LevaComplex p[4], z[4];
    int np = leva_poles(tf, p), nz = leva_zeros(tf, z);
    if (np < 0 || nz < 0) {
        snprintf(err, err_size, "%s: root finding failed", path);
        return -1;
    }
    if (locus_points(path, tf, NK, K, cl, re, im, re_k, im_k, err, err_size) != 0)
        return -1;
    LevaMargins mg;
    leva_margins(tf, &mg);
    /* slow poles: those under a tenth of the fastest; the main panel spans them
     * and the imaginary-axis crossing */
    double pr[4], pi[4], zr[4], zi[4], pr_k[4], pi_k[4], zr_k[4], zi_k[4];
    double slow = 0.0, fast = 0.0;
    int n_origin = 0, n_fast = 0;
    for (int i = 0; i < np; i++) {
        pr[i] = p[i].re;
        pi[i] = p[i].im;
        pr_k[i] = 1e-3 * pr[i];
        pi_k[i] = 1e-3 * pi[i];
        fast = fmax(fast, hypot(p[i].re, p[i].im));
        n_origin += p[i].re == 0.0 && p[i].im == 0.0;
    }
    for (int i = 0; i < np; i++) {
        double a = hypot(p[i].re, p[i].im);
        if (a < 0.1 * fast)
            slow = fmax(slow, a);
        else
            n_fast++;
    }
    for (int i = 0; i < nz; i++) {
        zr[i] = z[i].re;
        zi[i] = z[i].im;
        zr_k[i] = 1e-3 * zr[i];
        zi_k[i] = 1e-3 * zi[i];
    }
    double E = slow;
    if (isfinite(mg.phase_crossover))
        E = fmax(E, mg.phase_crossover);
    if (!(E > 0.0))
        E = 1.0;
    /* the crossing of the imaginary axis at the gain margin K = gm (1 + gm G(jw) = 0) */
    double cx[2] = {0.0, 0.0}, cy[2] = {NAN, NAN};
    char cross[128] = "";
    if (isfinite(mg.gain) && isfinite(mg.phase_crossover)) {
        cy[0] = mg.phase_crossover;
        cy[1] = -mg.phase_crossover;
        snprintf(cross, sizeof cross, "K = %.3g (GM %.1f dB): s = ±%.3gj", mg.gain,
                 20.0 * log10(mg.gain), mg.phase_crossover);
    }
    /* gains at whole decades along the branches (upper half plane and real
     * axis, in the main panel's window only), as 10^j */
    enum { NL = 64 };
    static LevaLabel gl[NL];
    static char gtext[NL][32];
    static double gx[NL], gy[NL];
    int ng = decade_labels(tf, K, NK, p, np, E, NL, gl, gtext, gx, gy);
    double axis_x[2] = {-1e9, 1e9}, axis_y0[2] = {0.0, 0.0};
    double vx[2] = {0.0, 0.0}, vy[2] = {-1e9, 1e9};
    LevaSeries s[] = {
        {axis_x, axis_y0, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {vx, vy, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {re, im, NK * n, "closed loop, K: 0 → ∞", LEVA_BLUE, LEVA_POINTS, "•"},
        {gx, gy, ng, NULL, LEVA_BLACK, LEVA_POINTS, "○"},
        {pr, pi, np, "open-loop poles", LEVA_RED, LEVA_POINTS, "×"},
        {zr, zi, nz, nz ? "zeros" : NULL, LEVA_GREEN, LEVA_POINTS, "○"},
        {cx, cy, 2, cross[0] ? cross : NULL, LEVA_ORANGE, LEVA_POINTS, "◆"},
    };
    LevaSeries sw[] = {
        {axis_x, axis_y0, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {vx, vy, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {re_k, im_k, NK * n, NULL, LEVA_BLUE, LEVA_POINTS, "•"},
        {pr_k, pi_k, np, NULL, LEVA_RED, LEVA_POINTS, "×"},
        {zr_k, zi_k, nz, NULL, LEVA_GREEN, LEVA_POINTS, "○"},
    };
    /* notes: the poles and what proportional feedback does */
    enum { NN = 7 };
    static char note[NN][128];
    int nn = rlocus_notes(note, p, np, n_origin, cross, mg.gain);
    /* the key goes with the notes, beside the plot, so it never covers a branch */
    LevaSeries sn[NN + 4];
    int nk = key_entries(s, sn, note, nn);
    char t1[96], t2[96];
    snprintf(t1, sizeof t1, "near the origin: slow poles, branches leaving s = 0");
    snprintf(t2, sizeof t2, "whole plane%s", n_fast > 0 ? ": electrical pole" : "");
    const double W = 1300.0, H = 760.0, top = 1.0 - 62.0 / H;
    LevaPanel pan[3] = {
        {.title = t1, .xlabel = "Re s (1/s)", .ylabel = "Im s (1/s)", .fixed = true,
         .xmin = -4.0 * E, .xmax = 2.5 * E, .ymin = -3.0 * E, .ymax = 3.0 * E, .series = s,
         .n_series = 7, .labels = gl, .n_labels = ng, .legend_left = true, .equal_aspect = true, .cell = {0.0, 0.585, 0.0, top}},
        {.title = t2, .xlabel = "Re s (1000/s)", .ylabel = "Im s (1000/s)", .fixed = true,
         .xmin = -1.15e-3 * fast, .xmax = 0.25e-3 * fast, .ymin = -0.5e-3 * fast,
         .ymax = 0.5e-3 * fast,
         .series = sw, .n_series = 5, .equal_aspect = true, .cell = {0.585, 0.99, 0.42, top}},
        {.title = "Key and notes", .series = sn, .n_series = nk + nn, .text_only = true,
         .cell = {0.595, 1.0, 0.0, 0.38}},
    };
    char title[160];
    if (title_in)
        snprintf(title, sizeof title, "%s", title_in);
    else
        snprintf(title, sizeof title, "Root locus of 1 + K G(s), %s (cf. paper Fig. 11)",
                 !strcmp(name, "paper") ? "paper model (eq. 28)" : "correct Jacobian");
    return leva_plot_panels(path, (int)W, (int)H, 1, 1, title, pan, 3, err, err_size);
}
