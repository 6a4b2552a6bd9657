/* levitator plot CSV... --out FILE.png|.pdf|.svg [--columns a,b,...]
 *                  [--labels a,b,...] [--title TEXT] [--scene SCENE.yaml]
 *
 * Overlays runs (the CSVs of `levitator run`) against time, one panel per
 * column (default y, v, i_a, omega: the paper's Figs. 9 and 10 and the
 * armature current).  A file with a `setpoint` column (closed loop) gets its
 * setpoint history drawn dashed in the height panel.  `nan` cells (what `run`
 * writes for values that do not exist, such as xhat_* without an observer)
 * are missing values: the line breaks there.  The CSV does not say which
 * motor model made it (its columns are the same for all): --scene names the
 * scene, and for motor.model lag the columns v, v_cmd, u are the input u (in
 * percent when motor.v_max = 100) and omega the air speed a (m/s); lag and
 * pt2 have no armature current (their i_a column holds 0). */
#include "cli/cli.h"
#include "levitator/scene.h"
#include "util/util_pathid.h"
#include "util/util_csvread.h"
#include "plot/plot.h"
#include "util/util_ext.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_RUNS 8
#define MAX_COLS 8

/* Titles and axis labels (with units, PLplot escapes #d..#u for subscripts)
 * of the columns `run` writes; any other column is labelled by its name. */
static const struct {
    const char *name, *title, *ylabel;
} COLUMN_INFO[] = {
    {"v", "Applied voltage", "v (V)"},
    {"v_cmd", "Commanded voltage", "v#dcmd#u (V)"},
    {"i_a", "Armature current", "i#da#u (A)"},
    {"omega", "Fan speed", "ω (rad/s)"},
    {"y", "Sphere height (lowest point above the grille)", "y (m)"},
    {"vy", "Vertical velocity", "v#dy#u (m/s)"},
    {"vx", "Horizontal velocity x", "v#dx#u (m/s)"},
    {"vz", "Horizontal velocity z", "v#dz#u (m/s)"},
    {"x", "Centre x", "x (m)"},
    {"z", "Centre z", "z (m)"},
    {"radial", "Distance from the tube axis", "r (m)"},
    {"spin", "Sphere angular speed", "|ω#ds#u| (rad/s)"},
    {"f_grille", "Grille normal force", "F#dgrille#u (N)"},
    {"f_wall", "Wall normal force", "F#dwall#u (N)"},
    {"f_cap", "Cap normal force", "F#dcap#u (N)"},
    {"grille", "Grille contact", "contact (0/1)"},
    {"wall", "Wall contact", "contact (0/1)"},
    {"cap", "Cap contact", "contact (0/1)"},
    {"setpoint", "Setpoint", "setpoint (m)"},
    {"y_meas", "Measured height", "y#dmeas#u (m)"},
    {"u", "Controller output", "u (V)"},
    {"xhat_i_a", "Observer: armature current", "î#da#u (A)"},
    {"xhat_omega", "Observer: fan speed", "ω̂ (rad/s)"},
    {"xhat_y", "Observer: height", "ŷ (m)"},
    {"xhat_vy", "Observer: vertical velocity", "v̂#dy#u (m/s)"},
};

/* The same columns of a run with motor.model lag (FloatShield): the input
 * u in its unit, the air speed a in the omega column, no current. */
static const struct {
    const char *name, *title, *ylabel;
} LAG_INFO[] = {
    {"v", "Applied input", "u (%s)"},
    {"v_cmd", "Commanded input", "u#dcmd#u (%s)"},
    {"u", "Controller output", "u (%s)"},
    {"i_a", "Armature current (none: motor.model lag)", "i#da#u (A)"},
    {"omega", "Air speed (motor.model lag)", "a (m/s)"},
    {"xhat_omega", "Observer: air speed", "â (m/s)"},
};

/* The PT2 motor (motor.model pt2, the TU Dresden ball in tube): volts and
 * the fan's speed as the DC motor's, but no current. */
static const struct {
    const char *name, *title, *ylabel;
} PT2_INFO[] = {
    {"i_a", "Armature current (none: motor.model pt2)", "i#da#u (A)"},
};

static void column_info_pt2(const char *name, const char **title, const char **ylabel)
{
    for (size_t i = 0; i < sizeof PT2_INFO / sizeof PT2_INFO[0]; i++)
        if (!strcmp(PT2_INFO[i].name, name)) {
            *title = PT2_INFO[i].title;
            *ylabel = PT2_INFO[i].ylabel;
        }
}

/* lag: the titles of LAG_INFO, "%s" in the label the input's unit u_unit
 * (written into buf) */
static void column_info_lag(const char *name, const char *u_unit, char *buf, size_t n,
                            const char **title, const char **ylabel)
{
    for (size_t i = 0; i < sizeof LAG_INFO / sizeof LAG_INFO[0]; i++)
        if (!strcmp(LAG_INFO[i].name, name)) {
            *title = LAG_INFO[i].title;
            if (strstr(LAG_INFO[i].ylabel, "%s")) {
                snprintf(buf, n, LAG_INFO[i].ylabel, u_unit);
                *ylabel = buf;
            } else {
                *ylabel = LAG_INFO[i].ylabel;
            }
            return;
        }
}

static void column_info(const char *name, const char **title, const char **ylabel)
{
    for (size_t i = 0; i < sizeof COLUMN_INFO / sizeof COLUMN_INFO[0]; i++)
        if (!strcmp(COLUMN_INFO[i].name, name)) {
            *title = COLUMN_INFO[i].title;
            *ylabel = COLUMN_INFO[i].ylabel;
            return;
        }
    *title = name;
    *ylabel = name;
}

/* Split s at commas into tok (at most max); returns the count, or -1 when
 * there are more than max or a field is empty. */
static int split(char *s, const char **tok, int max)
{
    int n = 0;
    for (char *p = s;; ) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        if (*p == '\0' || n == max)
            return -1;
        tok[n++] = p;
        if (!c)
            return n;
        p = c + 1;
    }
}


/* The column j of table t as an array (NaN when j < 0), or NULL (no memory). */
static double *column(const LevCsvTable *t, int j)
{
    double *c = malloc(sizeof *c * (size_t)(t->n_rows ? t->n_rows : 1));
    if (c)
        for (int r = 0; r < t->n_rows; r++)
            c[r] = j < 0 ? NAN : t->data[(size_t)r * (size_t)t->n_cols + (size_t)j];
    return c;
}

static bool any_finite(const double *x, int n)
{
    for (int i = 0; i < n; i++)
        if (isfinite(x[i]))
            return true;
    return false;
}

/* One CSV run: read into *t (*loaded once it is, to be freed), its t column,
 * the columns cols[0 .. nc) and the setpoint column copied out (*tc, yc[c],
 * *sp; malloc'ed, NAN where missing).  The exit status: 0, 2 with
 * "file:line: what" (no such file, no t column, no such column), 1 out of
 * memory. */
static int load_run(const char *file, const LevCsvOptions *opt, const char *const *cols, int nc,
                    LevCsvTable *t, bool *loaded, double **tc, double **yc, double **sp)
{
    LevCsvError e;
    if (lev_csvread_opt(file, opt, t, &e) != 0) {
        if (e.sys_errno || e.line == 0)
            fprintf(stderr, "%s: %s%s%s\n", file, e.where, e.where[0] ? ": " : "", e.what);
        else
            fprintf(stderr, "%s:%d: %s%s%s\n", file, e.line, e.where,
                    e.where[0] ? ": " : "", e.what);
        return LEV_EXIT_USAGE;
    }
    *loaded = true;
    int jt = lev_csvread_col(t, "t");
    if (jt < 0) {
        fprintf(stderr, "%s:%d: t: missing column (a run CSV starts t,v,i_a,omega,y,vy)\n",
                file, t->header_line);
        return LEV_EXIT_USAGE;
    }
    for (int c = 0; c < nc; c++) {
        if (lev_csvread_col(t, cols[c]) < 0) {
            fprintf(stderr, "%s:%d: %s: no such column (the header has:", file,
                    t->header_line, cols[c]);
            for (int j = 0; j < t->n_cols; j++)
                fprintf(stderr, " %s", t->names[j]);
            fputs(")\n", stderr);
            return LEV_EXIT_USAGE;
        }
    }
    *tc = column(t, jt);
    *sp = column(t, lev_csvread_col(t, "setpoint"));
    for (int c = 0; c < nc; c++)
        yc[c] = column(t, lev_csvread_col(t, cols[c]));
    bool ok = *tc && *sp;
    for (int c = 0; c < nc; c++)
        ok = ok && yc[c];
    if (!ok) {
        fprintf(stderr, "levitator: plot: out of memory\n");
        return LEV_EXIT_RUNTIME;
    }
    return LEV_EXIT_OK;
}

/* The figure: one panel per column (the runs, the setpoints with the
 * heights), the key in a strip above them, written to out (.png, .pdf or
 * .svg).  0, or 1 with the message printed. */
static int draw_figure(const char *out, const char *title, int n, const char *const *lab,
                       const LevCsvTable *t, double *const *tc, double *yc[][MAX_COLS],
                       double *const *sp, const char *const *cols, int nc, LevMotorModel motor,
                       const char *u_unit)
{
    char err[1024];
    static const int colors[MAX_RUNS] = {LEVA_BLACK, LEVA_BLUE, LEVA_RED, LEVA_GREEN,
                                         LEVA_ORANGE, LEVA_PURPLE, LEVA_CYAN, LEVA_GREY};
    /* per panel: the runs, then the setpoints of the runs that have one */
    static LevaSeries s[MAX_COLS][2 * MAX_RUNS];
    static LevaSeries key[2 * MAX_RUNS];
    static char sp_label[MAX_RUNS][160];
    int ns[MAX_COLS] = {0}, nk = 0;
    for (int i = 0; i < n; i++)
        key[nk++] = (LevaSeries){NULL, NULL, 0, lab[i], colors[i],
                                 i % 2 ? LEVA_DASH : LEVA_LINE, NULL};
    for (int c = 0; c < nc; c++)
        for (int i = 0; i < n; i++)
            s[c][ns[c]++] = (LevaSeries){tc[i], yc[i][c], t[i].n_rows, NULL, colors[i],
                                         i % 2 ? LEVA_DASH : LEVA_LINE, NULL};
    /* the setpoint history goes with the height (and the measured and
     * estimated heights, which it is compared with) */
    for (int i = 0; i < n; i++) {
        if (!any_finite(sp[i], t[i].n_rows))
            continue;
        bool drawn = false;
        for (int c = 0; c < nc; c++)
            if (!strcmp(cols[c], "y") || !strcmp(cols[c], "y_meas") ||
                !strcmp(cols[c], "xhat_y")) {
                s[c][ns[c]++] = (LevaSeries){tc[i], sp[i], t[i].n_rows, NULL,
                                             n == 1 ? LEVA_GREY : colors[i], LEVA_DOT, NULL};
                drawn = true;
            }
        if (drawn) {
            snprintf(sp_label[i], sizeof sp_label[i], n == 1 ? "setpoint" : "setpoint (%s)",
                     lab[i]);
            key[nk++] = (LevaSeries){NULL, NULL, 0, sp_label[i], n == 1 ? LEVA_GREY : colors[i],
                                     LEVA_DOT, NULL};
        }
    }
    /* the key sits in a strip above the panels, so it never covers a curve;
     * the first panel (the height, by default) gets the most room */
    const double H = 300.0 + 260.0 * nc;
    /* as many key columns as the longest entry allows: about 95 characters
     * fit across the figure, with the line sample and a gap per entry */
    size_t longest = 1;
    for (int k = 0; k < nk; k++)
        longest = strlen(key[k].label) > longest ? strlen(key[k].label) : longest;
    int key_cols = (int)(95 / (longest + 8));
    key_cols = key_cols < 1 ? 1 : key_cols > nk ? nk : key_cols;
    const int key_rows = (nk + key_cols - 1) / key_cols;
    const double top = 1.0 - (title ? 62.0 : 12.0) / H;
    const double key_h = (44.0 + 34.0 * key_rows) / H;   /* the key's rows and a gap above the first panel's title */
    const double body = top - key_h, foot = 24.0 / H;   /* room for the t (s) label */
    const double first = nc == 1 ? body - foot : (body - foot) * 1.5 / (nc + 0.5);
    const double rest = nc == 1 ? 0.0 : (body - foot - first) / (nc - 1);
    LevaPanel pan[MAX_COLS + 1];
    memset(pan, 0, sizeof pan);
    for (int c = 0; c < nc; c++) {
        const char *pt, *yl;
        static char lag_label[MAX_COLS][48];
        column_info(cols[c], &pt, &yl);
        if (motor == LEV_MOTOR_PT2)
            column_info_pt2(cols[c], &pt, &yl);
        if (motor == LEV_MOTOR_LAG)
            column_info_lag(cols[c], u_unit, lag_label[c], sizeof lag_label[c], &pt, &yl);
        double y1 = c == 0 ? body : body - first - (c - 1) * rest;
        double y0 = c == 0 ? body - first : y1 - rest;
        pan[c] = (LevaPanel){.title = pt, .ylabel = yl, .series = s[c], .n_series = ns[c],
                             .xlabel = c == nc - 1 ? "t (s)" : NULL,
                             .cell = {0.0, 0.99, y0, y1}};
    }
    pan[nc] = (LevaPanel){.series = key, .n_series = nk, .text_only = true,
                          .legend_cols = key_cols, .cell = {0.06, 0.99, body, top}};
    if (leva_plot_panels(out, 1000, (int)H, 1, nc, title, pan, nc + 1, err,
                         sizeof err) != 0) {
        fprintf(stderr, "plot: %s\n", err);
        return LEV_EXIT_RUNTIME;
    }
    return LEV_EXIT_OK;
}

int lev_cli_plot(int argc, char **argv)
{
    const char *files[MAX_RUNS], *out = NULL, *labels = NULL, *title = NULL, *columns = NULL;
    const char *scene = NULL;
    int n = 0;
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        int takes = !strcmp(o, "--out") || !strcmp(o, "--labels") || !strcmp(o, "--title") ||
                    !strcmp(o, "--columns") || !strcmp(o, "--scene");
        if (takes && k + 1 >= argc)
            return lev_cli_usage_error("plot", "%s needs a value", o);
        if (!strcmp(o, "--out"))
            out = argv[++k];
        else if (!strcmp(o, "--labels"))
            labels = argv[++k];
        else if (!strcmp(o, "--title"))
            title = argv[++k];
        else if (!strcmp(o, "--columns"))
            columns = argv[++k];
        else if (!strcmp(o, "--scene"))
            scene = argv[++k];
        else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            lev_cli_usage(stdout, "plot");
            return LEV_EXIT_OK;
        } else if (o[0] == '-' && o[1] != '\0')
            return lev_cli_usage_error("plot", "unknown option '%s'", o);
        else if (n == MAX_RUNS)
            return lev_cli_usage_error("plot", "at most %d CSV files", MAX_RUNS);
        else
            files[n++] = o;
    }
    if (n == 0)
        return lev_cli_usage_error("plot", "no CSV file");
    if (!out)
        return lev_cli_usage_error("plot", "no --out FILE (.png, .pdf or .svg)");
    /* --scene: the motor model that made the CSVs names their columns */
    LevMotorModel motor = LEV_MOTOR_DC;   /* without --scene: the plain labels */
    char u_unit[16] = "";
    if (scene) {
        LevModel sm;
        char err[512];
        if (levs_scene_load(scene, NULL, 0, &sm, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return LEV_EXIT_USAGE;
        }
        motor = sm.p.motor_model;
        snprintf(u_unit, sizeof u_unit, "%s", sm.p.v_max == 100.0 ? "%" : "input unit");
        lev_model_free(&sm);
    }

    /* labels: comma-separated, one per file; else the file names */
    {
        /* --out must not replace one of the CSV files, by any spelling */
        LevPathRole outs[1] = {{out, "--out"}}, ins[MAX_RUNS];
        for (int i = 0; i < n; i++)
            ins[i] = (LevPathRole){files[i], "an input CSV"};
        char perr[1024];
        if (lev_paths_check(outs, 1, ins, n, perr, sizeof perr) != 0) {
            fprintf(stderr, "levitator: plot: %s\n", perr);
            return LEV_EXIT_USAGE;
        }
    }
    char err[1024];
    if (lev_figure_check("--out", out, err, sizeof err) != 0)
        return lev_cli_usage_error("plot", "%s", err);
    /* labels: comma-separated, one per file; else the file names */
    char *lab_buf = labels ? strdup(labels) : NULL;
    char *col_buf = strdup(columns ? columns : "y,v,i_a,omega");
    const char *lab[MAX_RUNS], *cols[MAX_COLS];
    int nl = n, nc = col_buf ? split(col_buf, cols, MAX_COLS) : -1;
    if (lab_buf)
        nl = split(lab_buf, lab, MAX_RUNS);
    else
        for (int i = 0; i < n; i++)
            lab[i] = files[i];
    if (nl != n || nc < 1) {
        free(lab_buf);
        free(col_buf);
        if (nl != n)
            return lev_cli_usage_error("plot", "--labels: %s for %d CSV file%s (one label each, no empty one)",
                               nl < 0 ? "an empty or extra label" : nl < n ? "too few labels"
                                                                           : "too many labels", n,
                               n == 1 ? "" : "s");
        return lev_cli_usage_error("plot", "--columns: one to %d column names, comma-separated", MAX_COLS);
    }

    LevCsvTable t[MAX_RUNS];
    double *tc[MAX_RUNS] = {0}, *yc[MAX_RUNS][MAX_COLS] = {{0}}, *sp[MAX_RUNS] = {0};
    const LevCsvOptions opt = {.nan_missing = true};
    int rc = LEV_EXIT_OK, loaded = 0;
    for (int i = 0; i < n && rc == LEV_EXIT_OK; i++) {
        bool ld = false;
        rc = load_run(files[i], &opt, cols, nc, &t[i], &ld, &tc[i], yc[i], &sp[i]);
        loaded += ld;
    }
    if (rc == LEV_EXIT_OK)
        rc = draw_figure(out, title, n, lab, t, tc, yc, sp, cols, nc, motor, u_unit);
    for (int i = 0; i < loaded; i++) {
        free(tc[i]);
        free(sp[i]);
        for (int c = 0; c < nc; c++)
            free(yc[i][c]);
        lev_csvread_free(&t[i]);
    }
    free(lab_buf);
    free(col_buf);
    return rc;
}
