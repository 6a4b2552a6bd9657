/* levitator fit: what it reports -- the ridge warnings and the text report,
 * the JSON report (--json) and the figure (--plot) of measured and
 * simulated heights. */
#include "cli/cli_fit.h"

#include "levitator/scene.h"
#include "plot/plot.h"
#include "util/util_json.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the figure ---------------------------------------------------------- */

typedef struct FigLog {
    const LevLog *log;
    const char *title;
    LogFit *fitted, *three;
} FigLog;

static int figure(const char *path, const LevFitSpec *s, const FigLog *fl, int n, char *err,
                  size_t err_size)
{
    int cols = n < 4 ? n : 4;
    n = cols;
    LevaPanel *pan = calloc((size_t)n * 3, sizeof *pan);
    LevaSeries *ser = calloc((size_t)n * 7, sizeof *ser);
    double **buf = calloc((size_t)n * 6, sizeof *buf);
    char (*titles)[160] = calloc((size_t)n * 3, sizeof *titles);
    int rc = -1;
    if (!pan || !ser || !buf || !titles) {
        snprintf(err, err_size, "fit: out of memory");
        goto out;
    }
    for (int j = 0; j < n; j++) {
        const LevLog *log = fl[j].log;
        int m = log->n;
        double **b = buf + 6 * j;
        for (int q = 0; q < 6; q++)
            if (!(b[q] = malloc(sizeof(double) * (size_t)m))) {
                snprintf(err, err_size, "fit: out of memory");
                goto out;
            }
        for (int k = 0; k < m; k++) {
            b[0][k] = log->t[k];
            b[1][k] = 1e3 * fl[j].fitted->ymeas[k];
            b[2][k] = 1e3 * fl[j].fitted->yhat[k];
            b[3][k] = fl[j].three ? 1e3 * fl[j].three->yhat[k] : NAN;
            b[4][k] = log->u[k];
            b[5][k] = 1e3 * (fl[j].fitted->yhat[k] - fl[j].fitted->ymeas[k]);
        }
        LevaSeries *sr = ser + 7 * j;
        static char lab_fit[FIT_MAX_LOGS][96], lab_3d[FIT_MAX_LOGS][96];
        snprintf(lab_fit[j], sizeof lab_fit[j], "%s model, fit %.1f %%",
                 s->plant == LEV_PLANT_1D ? "1-D" : "3-D", fl[j].fitted->fit);
        snprintf(lab_3d[j], sizeof lab_3d[j], "3-D model, fit %.1f %%",
                 fl[j].three ? fl[j].three->fit : NAN);
        /* the models first, the measured points over them */
        sr[0] = (LevaSeries){b[0], b[2], m, lab_fit[j], LEVA_BLUE, LEVA_LINE, NULL};
        int ns = 1;
        if (fl[j].three && s->plant != LEV_PLANT_NONLINEAR)
            sr[ns++] = (LevaSeries){b[0], b[3], m, lab_3d[j], LEVA_RED, LEVA_DASH, NULL};
        sr[ns++] = (LevaSeries){b[0], b[1], m, "measured", LEVA_BLACK, LEVA_POINTS, "·"};
        /* room above the data for the key */
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < m; k++)
            for (int q = 1; q <= 3; q++)
                if (isfinite(b[q][k])) {
                    lo = b[q][k] < lo ? b[q][k] : lo;
                    hi = b[q][k] > hi ? b[q][k] : hi;
                }
        if (!(hi > lo)) {
            lo -= 1.0;
            hi += 1.0;
        }
        sr[3] = (LevaSeries){b[0], b[4], m, NULL, LEVA_GREEN, LEVA_LINE, NULL};
        sr[4] = (LevaSeries){b[0], b[5], m, NULL, LEVA_PURPLE, LEVA_LINE, NULL};
        snprintf(titles[3 * j], sizeof titles[0], "%s: height", fl[j].title);
        snprintf(titles[3 * j + 1], sizeof titles[0], "input");
        snprintf(titles[3 * j + 2], sizeof titles[0], "residual, %s model - measured",
                 s->plant == LEV_PLANT_1D ? "1-D" : "3-D");
        static char ulab[FIT_MAX_LOGS][48];
        snprintf(ulab[j], sizeof ulab[j], "u (%s)", levs_log_unit_name(log->u_unit));
        /* rows: height, input, residual; one column per log */
        pan[j] = (LevaPanel){.title = titles[3 * j], .xlabel = "", .ylabel = "y (mm)",
                             .series = sr, .n_series = ns, .fixed = true, .xmin = log->t[0],
                             .xmax = log->t[m - 1], .ymin = lo - 0.05 * (hi - lo),
                             .ymax = hi + 0.8 * (hi - lo)};
        pan[n + j] = (LevaPanel){.title = titles[3 * j + 1], .xlabel = "", .ylabel = ulab[j],
                                 .series = sr + 3, .n_series = 1};
        pan[2 * n + j] = (LevaPanel){.title = titles[3 * j + 2], .xlabel = "t (s)",
                                     .ylabel = "residual (mm)", .series = sr + 4, .n_series = 1};
    }
    /* the cells of the grid, each a little narrower than the page's share
     * so that the last tick label of the right column stays on the page */
    const int W = 750 * cols > 1000 ? 750 * cols : 1000, H = 1150;
    const double top = 1.0 - 62.0 / H, cw = 0.99 / cols;
    const double share[4] = {0.0, 0.46, 0.72, 1.0};   /* rows: height, input, residual */
    for (int i = 0; i < 3 * n; i++) {
        int cx = i % cols, cy = i / cols;
        pan[i].cell[0] = cx * cw;
        pan[i].cell[1] = (cx + 1) * cw - 0.025;
        pan[i].cell[2] = top * (1.0 - share[cy + 1]);
        pan[i].cell[3] = top * (1.0 - share[cy]);
    }
    rc = leva_plot_panels(path, W, H, cols, 3,
                          "levitator fit: measured and simulated height", pan, 3 * n, err, err_size);
out:
    for (int q = 0; buf && q < n * 6; q++)
        free(buf[q]);
    free(buf);
    free(pan);
    free(ser);
    free(titles);
    return rc;
}

/* ---- the reports ---------------------------------------------------------- */

static void jlog(FILE *f, const char *path, const LogFit *o, LevPlantKind plant, const char *mode,
                 bool first)
{
    fprintf(f, "%s\n      {\"log\": ", first ? "" : ",");
    lev_json_str(f, path);
    fputs(", \"fit_percent\": ", f);
    lev_json_num(f, o->fit);
    fputs(", \"rmse_mm\": ", f);
    lev_json_num(f, o->rmse);
    fprintf(f, ", \"plant\": \"%s\"", fit_plant_name(plant));
    if (mode)
        fprintf(f, ", \"mode\": \"%s\"", mode);
    fputs("}", f);
}

/* Step 6: the ridges (warnings on stderr) and the text report (stdout, or
 * stderr when the JSON goes to stdout). */
void lev_cli_fit_text_report(const FitArgs *o, const LevFitParam *par, int n_par,
                             const LevFitResult *res, const LevLog *const *lp, const LogFit *lf,
                             double reest[][2], double wall_3d)
{
    const char *json = o->json;
    int n_logs = o->n_logs, n_all = o->n_logs + o->n_val, starts = o->starts;
    LevPlantKind plant = o->plant;
    /* ridges */
    for (int a = 0; a < n_par; a++)
        for (int b = a + 1; b < n_par; b++) {
            double r = res->corr[a * n_par + b];
            if (fabs(r) > FIT_RIDGE)
                fprintf(stderr, "levitator fit: warning: %s and %s are correlated (r = %.4f): a "
                        "ridge, the data cannot tell them apart; fix one of them\n",
                        par[a].key, par[b].key, r);
        }

    /* the text report (stdout, unless the JSON goes there) */
    FILE *tf = json && !strcmp(json, "-") ? stderr : stdout;
    fprintf(tf, "fit: %s after %d iterations, %ld simulations, %.2f s (best of %d start%s: #%d)\n",
            res->converged ? "converged" : "NOT converged", res->iterations, res->evaluations,
            res->wall_s, starts, starts > 1 ? "s" : "", res->best_start);
    if (plant != LEV_PLANT_NONLINEAR)
        fprintf(tf, "  3-D re-simulation of %d log%s: %.2f s\n", n_all, n_all > 1 ? "s" : "", wall_3d);
    fprintf(tf, "  %-24s %14s %12s %14s\n", "key", "value", "stderr", "start");
    for (int j = 0; j < n_par; j++)
        fprintf(tf, "  %-24s %14.7g %12.3g %14.7g\n", par[j].key, par[j].value, par[j].stderr_,
                par[j].start_used);
    if (n_par > 1) {
        fprintf(tf, "  correlation:\n");
        for (int a = 0; a < n_par; a++) {
            fprintf(tf, "    %-22s", par[a].key);
            for (int b = 0; b < n_par; b++)
                fprintf(tf, " %+7.3f", res->corr[a * n_par + b]);
            fputc('\n', tf);
        }
    }
    for (int i = 0; i < n_all; i++) {
        bool val = i >= n_logs;
        fprintf(tf, "  %s %s: fit %.2f %%, RMSE %.3f mm (%s model)", val ? "validation" : "identification",
                lp[i]->path, lf[3 * i].fit, lf[3 * i].rmse, fit_plant_name(plant));
        if (plant != LEV_PLANT_NONLINEAR)
            fprintf(tf, "; 3-D: fit %.2f %%, RMSE %.3f mm", lf[3 * i + 1].fit, lf[3 * i + 1].rmse);
        if (val)
            fprintf(tf, "; re-estimated (u_offset %.4g, initial motor state %.4g): fit %.2f %%, "
                    "RMSE %.3f mm", reest[i - n_logs][0], reest[i - n_logs][1], lf[3 * i + 2].fit,
                    lf[3 * i + 2].rmse);
        fputc('\n', tf);
        if (!lf[3 * i].ok && lf[3 * i].err[0])
            fprintf(tf, "    (%s)\n", lf[3 * i].err);
    }

}

/* Step 7: the JSON report into f. */
void lev_cli_fit_json_report(FILE *f, const FitArgs *o, const LevFitParam *par, int n_par,
                             const LevFitResult *res, const LevLog *const *lp, const LogFit *lf,
                             double wall_3d)
{
    int n_logs = o->n_logs, n_all = o->n_logs + o->n_val;
    LevPlantKind plant = o->plant;
    fputs("{\n  \"params\": {", f);
    for (int j = 0; j < n_par; j++) {
        fprintf(f, "%s\n    ", j ? "," : "");
        lev_json_str(f, par[j].key);
        fputs(": {\"value\": ", f);
        lev_json_num(f, par[j].value);
        fputs(", \"stderr\": ", f);
        lev_json_num(f, par[j].stderr_);
        fputs(", \"start\": ", f);
        lev_json_num(f, par[j].start_used);
        fputs(", \"bounds\": ", f);
        if (par[j].bounded) {
            double bb[2] = {par[j].lo, par[j].hi};
            lev_json_num_list(f, bb, 2);
        } else {
            fputs("null", f);
        }
        fputs("}", f);
    }
    fputs("\n  },\n  \"fit\": {\n    \"identification\": [", f);
    bool first = true;
    for (int i = 0; i < n_logs; i++) {
        jlog(f, lp[i]->path, &lf[3 * i], plant, NULL, first);
        first = false;
        if (plant != LEV_PLANT_NONLINEAR)
            jlog(f, lp[i]->path, &lf[3 * i + 1], LEV_PLANT_NONLINEAR, NULL, false);
    }
    fputs("\n    ],\n    \"validation\": [", f);
    first = true;
    for (int i = n_logs; i < n_all; i++) {
        jlog(f, lp[i]->path, &lf[3 * i], plant, "frozen", first);
        first = false;
        if (plant != LEV_PLANT_NONLINEAR)
            jlog(f, lp[i]->path, &lf[3 * i + 1], LEV_PLANT_NONLINEAR, "frozen", false);
        jlog(f, lp[i]->path, &lf[3 * i + 2], plant, "reestimated", false);
    }
    fputs("\n    ]\n  },\n  \"correlation\": [", f);
    for (int a = 0; a < n_par; a++) {
        fputs(a ? ",\n    " : "\n    ", f);
        lev_json_num_list(f, res->corr + a * n_par, n_par);
    }
    fputs("\n  ],\n  \"ridges\": [", f);
    first = true;
    for (int a = 0; a < n_par; a++)
        for (int b = a + 1; b < n_par; b++)
            if (fabs(res->corr[a * n_par + b]) > FIT_RIDGE) {
                fputs(first ? "" : ", ", f);
                fputs("[", f);
                lev_json_str(f, par[a].key);
                fputs(", ", f);
                lev_json_str(f, par[b].key);
                fputs(", ", f);
                lev_json_num(f, res->corr[a * n_par + b]);
                fputs("]", f);
                first = false;
            }
    fprintf(f, "],\n  \"converged\": %s,\n  \"iterations\": %d,\n  \"evaluations\": %ld,\n"
            "  \"wall_time\": ", res->converged ? "true" : "false", res->iterations,
            res->evaluations);
    lev_json_num(f, res->wall_s);
    fputs(",\n  \"wall_time_3d\": ", f);
    lev_json_num(f, wall_3d);
    fputs("\n}\n", f);
}

/* Step 9: the figure (--plot) of at most four logs: measured, fitted, 3-D.
 * 0, or -1 with the message printed (exit 1). */
int lev_cli_fit_write_plot(const char *plot, const LevFitSpec *spec, const FitArgs *o,
                           const LevLog *const *lp, LogFit *lf)
{
    int n_logs = o->n_logs, n_all = o->n_logs + o->n_val;
    LevPlantKind plant = o->plant;
    char err[2048];
    FigLog fl[FIT_MAX_LOGS];
    static char ttl[FIT_MAX_LOGS][128];
    int nfl = 0;
    for (int i = 0; i < n_all && nfl < 4; i++) {
        const char *b = strrchr(lp[i]->path, '/');
        snprintf(ttl[nfl], sizeof ttl[nfl], "%s %.100s", i < n_logs ? "fit" : "validation",
                 b ? b + 1 : lp[i]->path);
        fl[nfl] = (FigLog){lp[i], ttl[nfl], &lf[3 * i],
                           plant != LEV_PLANT_NONLINEAR ? &lf[3 * i + 1] : NULL};
        nfl++;
    }
    if (figure(plot, spec, fl, nfl, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --plot: %s\n", err);
        return -1;
    }
    return 0;
}
