/* levitator — figures with PLplot (cairo: PNG, PDF, SVG by extension).  Private to the library.
 *
 * A figure is a grid of panels; each panel has lines or point series, axes
 * with units and a legend.  Files are written to PATH.tmp and renamed, so a
 * failed plot leaves nothing half-written. */
#ifndef LEV_PLOT_H
#define LEV_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#include "levitator/analysis.h"

/* LEVA_NOTE: a text line in the legend only (no data, n = 0, x = y = NULL).
 * LEVA_DOT: a finely dashed line (setpoints, references). */
enum { LEVA_LINE = 0, LEVA_DASH, LEVA_POINTS, LEVA_NOTE, LEVA_DOT };

/* colours (PLplot cmap0 indices after leva_plot_panels sets the palette) */
enum { LEVA_BLACK = 1, LEVA_BLUE, LEVA_RED, LEVA_GREEN, LEVA_ORANGE, LEVA_PURPLE, LEVA_GREY,
       LEVA_CYAN, LEVA_N_COLORS };

typedef struct LevaSeries {
    const double *x, *y;    /* n points; non-finite y break the line */
    int n;
    const char *label;      /* NULL: not in the legend */
    int color;              /* LEVA_BLUE ... */
    int style;              /* LEVA_LINE, LEVA_DASH, LEVA_POINTS, LEVA_NOTE */
    const char *glyph;      /* LEVA_POINTS: UTF-8 glyph, e.g. "×" */
} LevaSeries;

/* A text at a data point (x, y) of a panel, left-aligned just right of it. */
typedef struct LevaLabel {
    double x, y;
    const char *text;
    int color;
} LevaLabel;

typedef struct LevaPanel {
    const char *title, *xlabel, *ylabel;
    bool logx;              /* x in natural units, drawn on a log10 axis */
    bool fixed;             /* use xmin..ymax instead of the data range */
    double xmin, xmax, ymin, ymax;
    const LevaSeries *series;
    int n_series;
    /* The legend goes into the inside corner where it covers the fewest data
     * (line samples and points); if every corner covers some and the range is
     * not fixed, the y range grows at the top to make room.  These two only
     * choose the corner tried first (default top-right): */
    bool legend_left;
    bool legend_bottom;
    bool equal_aspect;      /* same units per pixel on both axes (root locus) */
    bool text_only;         /* no axes: only the legend's lines (notes), top-left */
    int legend_cols;        /* text_only: the entries in this many columns (0: one) */
    double cell[4];         /* page fractions x0, x1, y0, y1 of the panel's cell;
                             * all 0: the grid position */
    const LevaLabel *labels; /* texts at data points (gain values on a root locus) */
    int n_labels;
} LevaPanel;

/* Draw np panels in a cols x rows grid (row-major, or each panel's cell) into a
 * width x height figure (pixels for PNG, points for PDF and SVG) in the format
 * of path's extension (lev_figure_device, util/util_ext.h).
 * Returns 0, or -1 with err filled. */
int leva_plot_panels(const char *path, int width, int height, int cols, int rows,
                     const char *title, const LevaPanel *p, int np, char *err, size_t err_size);

/* Bode magnitude (dB) and phase (deg) of v -> y, correct and paper variants overlaid
 * (paper Fig. 12), from a decade below the slowest non-zero pole or zero to the
 * decade of the fastest; paper NULL: the correct one alone (models the paper
 * does not describe).  title NULL: the default title. */
int leva_plot_bode(const char *path, const LevaTransfer *correct, const LevaTransfer *paper,
                   const char *title, char *err, size_t err_size);

/* Root locus of 1 + K G (paper Fig. 11): a large panel on the slow poles and the
 * branches leaving the origin (equal scales), a small one with the whole plane
 * (the fast electrical pole) and the zoom region boxed, and notes: the poles, the
 * imaginary-axis crossing (gain margin) or that no K > 0 stabilises.  Gains
 * are marked along the branches at whole decades.  title NULL: the default. */
int leva_plot_rlocus(const char *path, const LevaTransfer *tf, const char *name,
                     const char *title, char *err, size_t err_size);

#endif
