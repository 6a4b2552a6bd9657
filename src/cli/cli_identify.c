/* levitator identify [FILE.csv] [--json] [--plot FILE.png] [--spinup FILE.png]
 *                    [--tm S] [--resistance OHM] [--inductance H]
 *
 * Least-squares motor constants from steady-state measurements (default: the
 * paper's Tables 3 and 4 in data/paper_motor.csv). */
#include "cli/cli.h"
#include "util/util_pathid.h"
#include "util/util_csvread.h"
#include "plot/plot.h"
#include "util/util_ext.h"
#include "levitator/analysis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef LEV_DATA_DIR
#define LEV_DATA_DIR "data"
#endif


static int parse_pos(const char *opt, const char *val, double *out)
{
    char *end;
    double x = strtod(val, &end);
    if (*val == '\0' || *end != '\0' || !isfinite(x) || x <= 0.0) {
        fprintf(stderr, "levitator: identify: %s: needs a positive number, got '%s'\n", opt, val);
        return -1;
    }
    *out = x;
    return 0;
}

static void jfit(FILE *f, const char *name, const LevaFit *q, const double *x, const double *y,
                 int n, int last)
{
    fprintf(f, "  \"%s\": {\"slope\": %.17g, \"slope_se\": %.17g", name, q->slope, q->slope_se);
    if (q->has_intercept)
        fprintf(f, ", \"intercept\": %.17g, \"intercept_se\": %.17g", q->intercept,
                q->intercept_se);
    fprintf(f, ", \"rss\": %.17g, \"r2\": ", q->rss);
    if (isfinite(q->r2))
        fprintf(f, "%.17g", q->r2);
    else
        fputs("null", f);
    fputs(", \"residuals\": [", f);
    for (int k = 0; k < n; k++)
        fprintf(f, "%s%.17g", k ? ", " : "", y[k] - (q->slope * x[k] + q->intercept));
    fprintf(f, "]}%s\n", last ? "" : ",");
}

static void text_fit(const char *what, const char *unit, const LevaFit *q, const double *x,
                     const double *y, int n)
{
    if (q->has_intercept)
        printf("  %-28s slope %.6g +- %.2g %s, intercept %.4g +- %.2g, RSS %.4g, R^2 %.5f\n",
               what, q->slope, q->slope_se, unit, q->intercept, q->intercept_se, q->rss, q->r2);
    else
        printf("  %-28s slope %.6g +- %.2g %s, RSS %.4g, R^2 %.5f\n", what, q->slope,
               q->slope_se, unit, q->rss, q->r2);
    printf("  %-28s", "  residuals");
    for (int k = 0; k < n; k++)
        printf(" %+.3g", y[k] - (q->slope * x[k] + q->intercept));
    printf("\n");
}

/* x with `digits` significant digits for a figure: "1.89·10^-6" with PLplot's
 * superscript escapes when the exponent is beyond +-2, else plain. */
static const char *sci(char *buf, size_t n, double x, int digits)
{
    int e = x != 0.0 && isfinite(x) ? (int)floor(log10(fabs(x))) : 0;
    if (e >= -2 && e <= 3)
        snprintf(buf, n, "%.*g", digits, x);
    else
        snprintf(buf, n, "%.*g·10#u%d#d", digits, x / pow(10.0, e), e);
    return buf;
}

/* Spin-up 0 -> 9 V of the motor rows (paper Fig. 5), by the exact ZOH. */
static int plot_spinup(const char *path, const char *title, const LevaMotorId *id, char *err,
                       size_t n)
{
    enum { NT = 801 };
    static double t[NT], w_id[NT], w_pp[NT], w_63[2], t_63[2], tl[2];
    LevParams p[2];
    lev_params_paper(&p[0]);
    lev_params_paper(&p[1]);
    p[0].R = id->R;
    p[0].L = id->L;
    p[0].k = id->k;
    p[0].b = id->b;
    p[0].J = id->J;
    const double V = 9.0, T = 1.0, dt = T / (NT - 1);
    for (int v = 0; v < 2; v++) {
        LevaLinSim s;
        const double x0[4] = {0, 0, 0, 0};
        leva_linsim_init(&s, &p[v], LEVA_PAPER, dt, x0, true);
        double *w = v ? w_pp : w_id;
        for (int k = 0; k < NT; k++) {
            double x[4];
            leva_linsim_state(&s, x);
            t[k] = k * dt;
            w[k] = x[1];
            leva_linsim_step(&s, V, p[v].g);
        }
    }
    /* steady state of the identified motor: w = V k / (R b + k^2) */
    double wss = V * id->k / (id->R * id->b + id->k * id->k);
    w_63[0] = w_63[1] = 0.632 * wss;
    t_63[0] = 0.0;
    t_63[1] = T;
    double tmx[2] = {id->t_m, id->t_m}, tmy[2] = {0.0, wss};
    tl[0] = tl[1] = wss;
    char l1[160], l2[160], l3[96];
    char n1[40], n2[40], n3[40];
    snprintf(l1, sizeof l1, "identified: k = %s V s/rad, b = %s N m s, J = %s kg m#u2#d",
             sci(n1, sizeof n1, id->k, 4), sci(n2, sizeof n2, id->b, 3),
             sci(n3, sizeof n3, id->J, 3));
    snprintf(l2, sizeof l2, "paper preset (eq. 25): k = %s V s/rad, b = %s N m s, "
             "J = %s kg m#u2#d", sci(n1, sizeof n1, p[1].k, 4), sci(n2, sizeof n2, p[1].b, 3),
             sci(n3, sizeof n3, p[1].J, 3));
    snprintf(l3, sizeof l3, "t#dm#u = %.3g s: 63.2%% of %.4g rad/s", id->t_m, wss);
    char l4[96];
    snprintf(l4, sizeof l4, "R = %.3g Ω, L = %.3g mH (given), step 0 → %.0f V", id->R,
             1e3 * id->L, V);
    LevaSeries s[] = {
        {t, w_id, NT, l1, LEVA_BLUE, LEVA_LINE, NULL},
        {t, w_pp, NT, l2, LEVA_RED, LEVA_DASH, NULL},
        {t_63, w_63, 2, l3, LEVA_GREY, LEVA_DASH, NULL},
        {tmx, tmy, 2, NULL, LEVA_GREY, LEVA_DASH, NULL},
        {t_63, tl, 2, NULL, LEVA_GREY, LEVA_LINE, NULL},
        {NULL, NULL, 0, l4, LEVA_BLACK, LEVA_NOTE, NULL},
    };
    LevaPanel pan = {.title = "Motor speed after a 0 → 9 V step", .xlabel = "t (s)",
                     .ylabel = "ω (rad/s)", .series = s, .n_series = 6, .legend_bottom = true};
    return leva_plot_panels(path, 1000, 600, 1, 1,
                            title ? title : "DC motor spin-up transient (cf. paper Fig. 5)",
                            &pan, 1, err, n);
}

static int plot_fits(const char *path, const char *title, const LevaMotorId *id, const double *w,
                     const double *e, const double *tau, int n, char *err, size_t esz)
{
    double wmax = 0.0;
    for (int k = 0; k < n; k++)
        wmax = fmax(wmax, w[k]);
    double lx[2] = {0.0, 1.05 * wmax};
    double e0[2], e1[2], t0[2], t1[2];
    for (int k = 0; k < 2; k++) {
        e0[k] = id->kv_origin.slope * lx[k];
        e1[k] = id->kv_affine.slope * lx[k] + id->kv_affine.intercept;
        t0[k] = 1e3 * id->b_origin.slope * lx[k];
        t1[k] = 1e3 * (id->b_affine.slope * lx[k] + id->b_affine.intercept);
    }
    double *tmn = malloc(sizeof *tmn * (size_t)n);
    if (!tmn) {
        snprintf(err, esz, "%s: out of memory", path);
        return -1;
    }
    for (int k = 0; k < n; k++)
        tmn[k] = 1e3 * tau[k];
    /* coefficients with their units; the torque axis is in mN m, so the
     * torque fits are written in uN m s (slope) and mN m (intercept) */
    char a0[120], a1[120], b0[120], b1[120];
    snprintf(a0, sizeof a0, "E#da#u = %.4g mV s/rad·ω (R#u2#d %.3f)", 1e3 * id->kv_origin.slope,
             id->kv_origin.r2);
    snprintf(a1, sizeof a1, "E#da#u = %.4g mV s/rad·ω %s%.3g V (R#u2#d %.3f)",
             1e3 * id->kv_affine.slope, id->kv_affine.intercept < 0 ? "−" : "+",
             fabs(id->kv_affine.intercept), id->kv_affine.r2);
    snprintf(b0, sizeof b0, "τ = %.3g μN m s·ω (R#u2#d %.3f)", 1e6 * id->b_origin.slope,
             id->b_origin.r2);
    snprintf(b1, sizeof b1, "τ = %.3g μN m s·ω %s%.3g mN m (R#u2#d %.2f)",
             1e6 * id->b_affine.slope, id->b_affine.intercept < 0 ? "−" : "+",
             1e3 * fabs(id->b_affine.intercept), id->b_affine.r2);
    LevaSeries s1[] = {
        {w, e, n, "measured (Table 3)", LEVA_RED, LEVA_POINTS, "✱"},
        {lx, e0, 2, a0, LEVA_BLUE, LEVA_LINE, NULL},
        {lx, e1, 2, a1, LEVA_GREEN, LEVA_DASH, NULL},
    };
    LevaSeries s2[] = {
        {w, tmn, n, "measured (Table 4)", LEVA_RED, LEVA_POINTS, "✱"},
        {lx, t0, 2, b0, LEVA_BLUE, LEVA_LINE, NULL},
        {lx, t1, 2, b1, LEVA_GREEN, LEVA_DASH, NULL},
    };
    LevaPanel pan[2] = {
        {.title = "Back-EMF vs speed (cf. paper Fig. 4)", .xlabel = "ω (rad/s)",
         .ylabel = "E#da#u (V)", .series = s1, .n_series = 3, .legend_left = true},
        {.title = "Torque vs speed (cf. paper Fig. 6)", .xlabel = "ω (rad/s)",
         .ylabel = "τ = k#dT#u i#da#u (mN m)", .series = s2, .n_series = 3, .legend_left = true},
    };
    int rc = leva_plot_panels(path, 1500, 640, 2, 1,
                              title ? title : "Motor identification by least squares", pan, 2,
                              err, esz);
    free(tmn);
    return rc;
}

/* --json: the fits, the constants and the eq. 25 coefficients on stdout. */
static void print_json(const char *file, int n, double R, double L, double t_m, int icept,
                       const LevaMotorId *id, const double *ww, const double *ee,
                       const double *tau)
{
    printf("{\n  \"file\": \"");
    for (const char *c = file; *c; c++) {
        if (*c == '"' || *c == '\\')
            putchar('\\');
        putchar(*c);
    }
    printf("\",\n  \"n\": %d,\n  \"resistance\": %.17g,\n  \"inductance\": %.17g,\n"
           "  \"t_m\": %.17g,\n", n, R, L, t_m);
    jfit(stdout, "kv_origin", &id->kv_origin, ww, ee, n, 0);
    jfit(stdout, "kv_affine", &id->kv_affine, ww, ee, n, 0);
    jfit(stdout, "b_origin", &id->b_origin, ww, tau, n, 0);
    jfit(stdout, "b_affine", &id->b_affine, ww, tau, n, 0);
    printf("  \"use_intercept\": %s,\n", icept ? "true" : "false");
    printf("  \"k\": %.17g,\n  \"viscous_friction\": %.17g,\n  \"inertia\": %.17g,\n", id->k,
           id->b, id->J);
    printf("  \"eq25\": {\"inv_L\": %.17g, \"R_over_L\": %.17g, \"k_over_L\": %.17g, "
           "\"k_over_J\": %.17g, \"b_over_J\": %.17g}\n}\n", id->inv_L, id->R_over_L,
           id->k_over_L, id->k_over_J, id->b_over_J);
}

/* The text report: the fits with their R^2, the inertia, the eq. 25
 * coefficients and a scene fragment, on stdout. */
static void print_text(const char *file, int n, double R, double L, double t_m, int icept,
                       const LevaMotorId *id, const double *ww, const double *ee,
                       const double *tau)
{
    printf("levitator identify: %s (%d rows)\n\n", file, n);
    printf("Speed constant k_v from back-EMF vs speed (paper Table 3, Fig. 4):\n");
    text_fit("E_a = k_v w", "V s/rad", &id->kv_origin, ww, ee, n);
    text_fit("E_a = k_v w + c", "V s/rad", &id->kv_affine, ww, ee, n);
    printf("Viscous friction b from torque k_T i_a vs speed, k_T = k = %.6g "
           "(paper Table 4, Fig. 6, eq. 22 at steady state):\n", id->k);
    text_fit("k_T i_a = b w", "N m s", &id->b_origin, ww, tau, n);
    text_fit("k_T i_a = b w + tau_0", "N m s", &id->b_affine, ww, tau, n);
    printf("  (R^2 is the centred 1 - RSS/TSS for every fit.)\n\n");
    printf("Inertia from the mechanical time constant t_m = %g s, R = %g ohm "
           "(paper eq. 16 solved for J, eq. 24):\n", t_m, R);
    printf("  J = t_m (R b + k^2) / R = %.6g kg m^2\n\n", id->J);
    printf("Model coefficients (paper eq. 25), k and b from the fits %s:\n",
           icept ? "with an intercept (as the paper did: its k_v = 0.0038, B_m = 1.9e-6)"
                 : "through the origin (--intercept for the paper's choice)");
    printf("  di_a/dt   = %.6g v - %.6g i_a - %.6g omega\n", id->inv_L, id->R_over_L,
           id->k_over_L);
    printf("  domega/dt = %.6g i_a - %.6g omega\n\n", id->k_over_J, id->b_over_J);
    printf("Scene fragment:\n");
    printf("motor:\n  resistance: %.6g\n  inductance: %.6g\n  k: %.6g\n  inertia: %.6g\n"
           "  viscous_friction: %.6g\n", R, L, id->k, id->J, id->b);
}

/* The figures (--plot, --spinup) replace neither the data nor each other, by
 * any spelling, and have a figure format.  0, or -1 with the message printed
 * (exit 2). */
static int check_outputs(const char *file, const char *plot, const char *spin)
{
    char err[1024];
    {
        /* the plots must not replace the data or each other, by any spelling */
        LevPathRole outs[2] = {{plot, "--plot"}, {spin, "--spinup"}};
        LevPathRole ins[1] = {{file, "the data"}};
        if (lev_paths_check(outs, 2, ins, 1, err, sizeof err) != 0) {
            fprintf(stderr, "levitator: identify: %s\n", err);
            return -1;
        }
    }
    if ((plot && lev_figure_check("--plot", plot, err, sizeof err) != 0) ||
        (spin && lev_figure_check("--spinup", spin, err, sizeof err) != 0)) {
        fprintf(stderr, "levitator: identify: %s\n", err);
        return -1;
    }
    return 0;
}

/* The rows of t into vv (V), ii (A), ww (rad/s) and ee (V: the back_emf
 * column, else E_a = v - R i), each speed positive and current non-negative.
 * 0, or -1 with "file:line: column: must be ..." printed (exit 2). */
static int read_rows(const char *file, const LevCsvTable *t, const int *ci,
                     const char *const *cols, double R, double *vv, double *ii, double *ww,
                     double *ee)
{
    const int n = t->n_rows;
    for (int r = 0; r < n; r++) {
        const double *row = t->data + (size_t)r * (size_t)t->n_cols;
        vv[r] = row[ci[0]];
        ii[r] = row[ci[1]];
        ww[r] = row[ci[2]];
        ee[r] = ci[3] >= 0 ? row[ci[3]] : vv[r] - R * ii[r];   /* V */
        const char *bad = ww[r] <= 0.0 ? cols[2] : ii[r] < 0.0 ? cols[1] : NULL;
        if (bad) {
            fprintf(stderr, "%s:%d: %s: must be %s, got %g\n", file, t->line[r], bad,
                    bad == cols[2] ? "positive" : "non-negative", bad == cols[2] ? ww[r] : ii[r]);
            return -1;
        }
    }
    return 0;
}

int lev_cli_identify(int argc, char **argv)
{
    const char *file = NULL, *plot = NULL, *spin = NULL, *title = NULL;
    int json = 0, icept = 0;
    double R = 5.8, L = 1e-3, t_m = 0.18;
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        const char *val = k + 1 < argc ? argv[k + 1] : NULL;
        int takes = !strcmp(o, "--plot") || !strcmp(o, "--spinup") || !strcmp(o, "--tm") ||
                    !strcmp(o, "--resistance") || !strcmp(o, "--inductance") ||
                    !strcmp(o, "--title");
        if (takes && !val) {
            fprintf(stderr, "levitator: identify: %s needs a value\n", o);
            lev_cli_usage(stderr, "identify");
            return LEV_EXIT_USAGE;
        }
        if (!strcmp(o, "--json"))
            json = 1;
        else if (!strcmp(o, "--intercept"))
            icept = 1;
        else if (!strcmp(o, "--plot"))
            plot = argv[++k];
        else if (!strcmp(o, "--spinup"))
            spin = argv[++k];
        else if (!strcmp(o, "--title"))
            title = argv[++k];
        else if (!strcmp(o, "--tm")) {
            if (parse_pos(o, argv[++k], &t_m))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(o, "--resistance")) {
            if (parse_pos(o, argv[++k], &R))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(o, "--inductance")) {
            if (parse_pos(o, argv[++k], &L))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            lev_cli_usage(stdout, "identify");
            return LEV_EXIT_OK;
        } else if (o[0] == '-' && o[1] != '\0') {
            fprintf(stderr, "levitator: identify: unknown option '%s'\n", o);
            lev_cli_usage(stderr, "identify");
            return LEV_EXIT_USAGE;
        } else if (!file)
            file = o;
        else {
            fprintf(stderr, "levitator: identify: unexpected argument '%s'\n", o);
            lev_cli_usage(stderr, "identify");
            return LEV_EXIT_USAGE;
        }
    }
    if (!file)
        file = LEV_DATA_DIR "/paper_motor.csv";
    char err[1024];
    if (check_outputs(file, plot, spin) != 0)
        return LEV_EXIT_USAGE;
    LevCsvTable t;
    if (lev_csvread(file, &t, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return LEV_EXIT_USAGE;
    }
    static const char *const cols[4] = {"voltage", "current", "speed", "back_emf"};
    int ci[4];
    for (int c = 0; c < 4; c++)
        if ((ci[c] = lev_csvread_col(&t, cols[c])) < 0 && c < 3) {
            fprintf(stderr, "%s:%d: %s: missing column (the header needs %s,%s,%s and "
                    "optionally %s)\n", file, t.header_line, cols[c], cols[0], cols[1], cols[2],
                    cols[3]);
            lev_csvread_free(&t);
            return LEV_EXIT_USAGE;
        }
    /* no back_emf column: the steady armature equation (di/dt = 0 in
     * L di/dt = v - R i - E_a, paper eq. 16) gives E_a = v - R i, R from
     * --resistance (default 5.8 ohm) */
    if (ci[3] < 0 && !json)
        fprintf(stderr, "identify: %s has no back_emf column: E_a = voltage - R current with "
                        "R = %g ohm\n", file, R);
    const int n = t.n_rows;
    double *buf = malloc(sizeof *buf * (size_t)(5 * (n > 0 ? n : 1)));
    if (!buf) {
        lev_csvread_free(&t);
        fputs("identify: out of memory\n", stderr);
        return LEV_EXIT_RUNTIME;
    }
    double *vv = buf, *ii = buf + n, *ww = buf + 2 * n, *ee = buf + 3 * n, *tau = buf + 4 * n;
    if (read_rows(file, &t, ci, cols, R, vv, ii, ww, ee) != 0) {
        free(buf);
        lev_csvread_free(&t);
        return LEV_EXIT_USAGE;
    }
    LevaMotorId id;
    if (leva_identify_motor(ii, ww, ee, n, R, L, t_m, icept, &id, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s\n", file, err);
        free(buf);
        lev_csvread_free(&t);
        return LEV_EXIT_USAGE;
    }
    for (int r = 0; r < n; r++)
        tau[r] = id.k * ii[r];
    if (json)
        print_json(file, n, R, L, t_m, icept, &id, ww, ee, tau);
    else
        print_text(file, n, R, L, t_m, icept, &id, ww, ee, tau);
    int rc = LEV_EXIT_OK;
    if (plot && plot_fits(plot, title, &id, ww, ee, tau, n, err, sizeof err) != 0) {
        fprintf(stderr, "identify: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
    }
    if (spin && plot_spinup(spin, title, &id, err, sizeof err) != 0) {
        fprintf(stderr, "identify: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
    }
    (void)vv;
    free(buf);
    lev_csvread_free(&t);
    return rc;
}
