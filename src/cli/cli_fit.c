/* levitator fit SCENE.yaml --log LOG.yaml [--log ...] --fit KEY[,KEY...]
 *               [--bounds KEY=LO:HI ...] [--validate LOG.yaml ...] [--starts N]
 *               [--jobs N] [--plant 1d|3d] [--json FILE|-] [--out CALIBRATED.yaml]
 *               [--plot FILE] [--set KEY=VALUE ...] [--seed N]
 *
 * Fits scene keys and log terms to measured logs (src/fit/fit.c), reports
 * fit %, RMSE, values with standard errors and their correlations, for the
 * fitted plant and re-simulated on the 3-D model, and validates on other
 * logs twice (frozen; with log.u_offset and the initial motor state
 * re-estimated).  Exit 0 converged, 1 not converged (outputs written, marked
 * "converged": false), 2 bad input (nothing written).  The calibrated scene
 * is written by cli_fit_scene.c, the reports and the figure by
 * cli_fit_report.c (cli_fit.h). */
#include "cli/cli.h"
#include "cli/cli_fit.h"

#include "levitator/scene.h"
#include "util/util_ext.h"
#include "util/util_clock.h"
#include "util/util_outfile.h"
#include "util/util_pathid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int usage(const char *fmt, const char *a)
{
    return lev_cli_usage_error("fit", fmt, a);
}

static int parse_int(const char *opt, const char *v, int lo, int hi, int *out)
{
    char *end;
    long x = strtol(v, &end, 10);
    if (!*v || *end || x < lo || x > hi) {
        fprintf(stderr, "levitator fit: %s: expected a whole number in [%d, %d], got '%s'\n", opt,
                lo, hi, v);
        return -1;
    }
    *out = (int)x;
    return 0;
}

static LevFitKind kind_of(const char *key)
{
    if (!strcmp(key, "log.u_offset")) return LEV_FIT_U_OFFSET;
    if (!strcmp(key, "log.u_gain"))   return LEV_FIT_U_GAIN;
    if (!strcmp(key, "log.y_offset")) return LEV_FIT_Y_OFFSET;
    if (!strcmp(key, "log.delay"))    return LEV_FIT_DELAY;
    return LEV_FIT_SCENE;
}

static void log_fit(const LevFitSpec *s, const double *p, int li, LevPlantKind plant, LogFit *o)
{
    const LevLog *log = s->logs[li];
    memset(o, 0, sizeof *o);
    o->yhat = calloc((size_t)log->n, sizeof(double));
    o->ymeas = calloc((size_t)log->n, sizeof(double));
    o->fit = o->rmse = NAN;
    if (!o->yhat || !o->ymeas)
        return;
    for (int k = 0; k < log->n; k++)
        o->ymeas[k] = lev_fit_measured(s, p, li, k);
    if (lev_fit_simulate(s, p, li, plant, o->yhat, o->err, sizeof o->err) != 0) {
        for (int k = 0; k < log->n; k++)
            o->yhat[k] = NAN;
        return;
    }
    o->ok = true;
    o->fit = lev_fit_percent(o->ymeas, o->yhat, log->n);
    o->rmse = lev_fit_rmse_mm(o->ymeas, o->yhat, log->n);
}

static void log_fit_free(LogFit *o)
{
    free(o->yhat);
    free(o->ymeas);
}

/* ---- the command --------------------------------------------------------- */

/* Step 1: the options into *o.  -1: go on; else the exit status (--help: 0,
 * a bad option: 2 with the usage message). */
static int parse_args(int argc, char **argv, FitArgs *o)
{
    const char *scene = NULL, *json = NULL, *outp = NULL, *plot = NULL;
    const char **logs_p = o->logs_p, **val_p = o->val_p, **sets = o->sets;
    char *keys_arg = NULL;
    const char **bounds = o->bounds;
    int n_logs = 0, n_val = 0, n_sets = 0, n_bounds = 0, starts = 1, jobs = 1, max_iter = 100;
    unsigned long long seed = 1;
    LevPlantKind plant = LEV_PLANT_1D;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            lev_cli_usage(stdout, "fit");
            return LEV_EXIT_OK;
        } else if (a[0] == '-' && a[1] == '-' && !has) {
            return usage("%s: needs a value", a);
        } else if (!strcmp(a, "--log")) {
            if (n_logs == FIT_MAX_LOGS)
                return usage("--log: at most 32 logs%s", "");
            logs_p[n_logs++] = argv[++i];
        } else if (!strcmp(a, "--validate")) {
            if (n_val == FIT_MAX_LOGS)
                return usage("--validate: at most 32 logs%s", "");
            val_p[n_val++] = argv[++i];
        } else if (!strcmp(a, "--fit")) {
            keys_arg = argv[++i];
        } else if (!strcmp(a, "--bounds")) {
            if (n_bounds == FIT_MAX_KEYS)
                return usage("--bounds: at most 32%s", "");
            bounds[n_bounds++] = argv[++i];
        } else if (!strcmp(a, "--set")) {
            if (n_sets == FIT_MAX_SETS)
                return usage("--set: at most 64%s", "");
            sets[n_sets++] = argv[++i];
        } else if (!strcmp(a, "--starts")) {
            if (parse_int(a, argv[++i], 1, 1000, &starts))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(a, "--jobs")) {
            if (parse_int(a, argv[++i], 1, 256, &jobs))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(a, "--max-iter")) {
            if (parse_int(a, argv[++i], 1, 100000, &max_iter))
                return LEV_EXIT_USAGE;
        } else if (!strcmp(a, "--seed")) {
            char *end;
            seed = strtoull(argv[++i], &end, 10);
            if (!*argv[i] || *end)
                return usage("--seed: expected a whole number, got '%s'", argv[i]);
        } else if (!strcmp(a, "--plant")) {
            const char *v = argv[++i];
            if (!strcmp(v, "1d"))
                plant = LEV_PLANT_1D;
            else if (!strcmp(v, "3d"))
                plant = LEV_PLANT_NONLINEAR;
            else
                return usage("--plant: expected 1d or 3d, got '%s'", v);
        } else if (!strcmp(a, "--json")) {
            json = argv[++i];
        } else if (!strcmp(a, "--out")) {
            outp = argv[++i];
        } else if (!strcmp(a, "--plot")) {
            plot = argv[++i];
        } else if (a[0] == '-' && a[1]) {
            return usage("unknown option '%s'", a);
        } else if (!scene) {
            scene = a;
        } else {
            return usage("one scene only (got '%s' too)", a);
        }
    }
    if (!scene)
        return usage("needs a SCENE%s", "");
    if (!n_logs)
        return usage("needs at least one --log LOG.yaml%s", "");
    if (!keys_arg || !*keys_arg)
        return usage("needs --fit KEY[,KEY...]%s", "");

    o->scene = scene; o->json = json; o->outp = outp; o->plot = plot;
    o->keys_arg = keys_arg;
    o->n_logs = n_logs; o->n_val = n_val; o->n_sets = n_sets; o->n_bounds = n_bounds;
    o->starts = starts; o->jobs = jobs; o->max_iter = max_iter;
    o->seed = seed; o->plant = plant;
    return -1;
}

/* Step 2: --fit KEY[,KEY...] into par[0 .. *n_out) and --bounds KEY=LO:HI
 * onto them.  0, or -1 with the message printed (exit 2). */
static int parse_keys(char *keys_arg, const char *const *bounds, int n_bounds, LevFitParam *par,
                      int *n_out)
{
    int n_par = 0;
    /* the keys */
    for (char *k = strtok(keys_arg, ","); k; k = strtok(NULL, ",")) {
        if (n_par == FIT_MAX_KEYS) {
            fprintf(stderr, "levitator fit: --fit: at most %d keys\n", FIT_MAX_KEYS);
            return -1;
        }
        for (int j = 0; j < n_par; j++)
            if (!strcmp(par[j].key, k)) {
                fprintf(stderr, "levitator fit: --fit: %s named twice\n", k);
                return -1;
            }
        snprintf(par[n_par].key, sizeof par[n_par].key, "%s", k);
        par[n_par].kind = kind_of(k);
        if (!strncmp(k, "log.", 4) && par[n_par].kind == LEV_FIT_SCENE) {
            fprintf(stderr, "levitator fit: --fit %s: the log terms are log.u_offset, log.u_gain, "
                    "log.y_offset and log.delay\n", k);
            return -1;
        }
        n_par++;
    }
    for (int b = 0; b < n_bounds; b++) {
        const char *eq = strchr(bounds[b], '='), *colon = eq ? strchr(eq, ':') : NULL;
        char key[96];
        char *e1 = NULL, *e2 = NULL;
        double lo = 0, hi = 0;
        if (eq && colon && (size_t)(eq - bounds[b]) < sizeof key) {
            snprintf(key, sizeof key, "%.*s", (int)(eq - bounds[b]), bounds[b]);
            lo = strtod(eq + 1, &e1);
            hi = strtod(colon + 1, &e2);
        }
        if (!eq || !colon || e1 != colon || *e2 || e2 == colon + 1 || !isfinite(lo) ||
            !isfinite(hi) || !(lo < hi)) {
            fprintf(stderr, "levitator fit: --bounds %s: expected KEY=LO:HI with LO < HI\n",
                    bounds[b]);
            return -1;
        }
        int j = 0;
        while (j < n_par && strcmp(par[j].key, key))
            j++;
        if (j == n_par) {
            fprintf(stderr, "levitator fit: --bounds %s: %s is not in --fit\n", bounds[b], key);
            return -1;
        }
        par[j].bounded = true;
        par[j].lo = lo;
        par[j].hi = hi;
    }
    *n_out = n_par;
    return 0;
}

/* Step 3: the outputs name no input and not each other; --plot is a figure
 * format.  0, or -1 with the message printed (exit 2). */
static int check_outputs(const FitArgs *o, const LevLog *logs)
{
    const char *scene = o->scene, *json = o->json, *outp = o->outp, *plot = o->plot;
    int n_logs = o->n_logs, n_val = o->n_val;
    char err[2048];
    {
        /* outputs must not name an input or each other */
        LevPathRole outs[3] = {{outp, "--out"}, {plot, "--plot"},
                               {json && strcmp(json, "-") ? json : NULL, "--json"}};
        LevPathRole ins[2 * FIT_MAX_LOGS + 1];
        int ni = 0;
        ins[ni++] = (LevPathRole){scene, "the scene"};
        for (int i = 0; i < n_logs + n_val; i++) {
            ins[ni++] = (LevPathRole){logs[i].path, "a log"};
            ins[ni++] = (LevPathRole){logs[i].data, "a log's data"};
        }
        if (lev_paths_check(outs, 3, ins, ni, err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
    }
    if (plot && lev_figure_check("--plot", plot, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: %s\n", err);
        return -1;
    }
    return 0;
}

/* Step 5: per validation log, log.u_offset and the initial motor state
 * re-estimated with the fitted values fixed (reest[v]: the two values, NAN
 * when it failed), simulated into lf[3 i + 2]. */
static void reestimate(const FitArgs *o, const LevFitParam *par, int n_par,
                       const LevLog *const *lp, LogFit *lf, double reest[][2])
{
    const char *scene = o->scene;
    const char *const *sets = o->sets;
    int n_logs = o->n_logs, n_val = o->n_val, n_sets = o->n_sets, jobs = o->jobs;
    unsigned long long seed = o->seed;
    LevPlantKind plant = o->plant;
    char err[2048];
    /* re-estimation per validation log: log.u_offset and the initial motor state */
    for (int v = 0; v < n_val; v++) {
        int i = n_logs + v;
        char fixed_buf[FIT_MAX_KEYS][160];
        const char *fixed[FIT_MAX_SETS + FIT_MAX_KEYS];
        int nf = 0;
        for (int k = 0; k < n_sets; k++)
            fixed[nf++] = sets[k];
        LevFitTerms tm = {0.0, 1.0, 0.0, 0.0};
        for (int j = 0; j < n_par; j++) {
            if (par[j].kind == LEV_FIT_SCENE) {
                snprintf(fixed_buf[j], sizeof fixed_buf[j], "%s=%.17g", par[j].key, par[j].value);
                fixed[nf++] = fixed_buf[j];
            } else if (par[j].kind == LEV_FIT_U_GAIN) {
                tm.u_gain = par[j].value;
            } else if (par[j].kind == LEV_FIT_Y_OFFSET) {
                tm.y_offset = par[j].value;
            } else if (par[j].kind == LEV_FIT_DELAY) {
                tm.delay = par[j].value;
            } else {
                tm.u_offset = par[j].value;
            }
        }
        LevFitParam rp[2] = {{.key = "log.u_offset", .kind = LEV_FIT_U_OFFSET},
                             {.key = "initial.omega", .kind = LEV_FIT_SCENE}};
        LevModel mm;
        if (levs_scene_load(scene, fixed, nf, &mm, err, sizeof err) == 0) {
            if (mm.p.motor_model != LEV_MOTOR_DC && mm.p.motor_model != LEV_MOTOR_PT2)
                snprintf(rp[1].key, sizeof rp[1].key, "initial.airspeed");
            lev_model_free(&mm);
        }
        const LevLog *one[1] = {lp[i]};
        LevFitSpec rs = {.scene = scene, .fixed = fixed, .n_fixed = nf, .par = rp, .n_par = 2,
                         .logs = one, .n_logs = 1, .terms = tm, .plant = plant, .starts = 1,
                         .jobs = jobs, .seed = seed};
        LevFitResult rr;
        reest[v][0] = reest[v][1] = NAN;
        if (lev_fit_prepare(&rs, err, sizeof err) == 0 && lev_fit_run(&rs, &rr, err, sizeof err) == 0) {
            reest[v][0] = rp[0].value;
            reest[v][1] = rp[1].value;
            double pr[2] = {rp[0].value, rp[1].value};
            LevFitSpec r1 = rs;
            log_fit(&r1, pr, 0, plant, &lf[3 * i + 2]);
            lev_fit_result_free(&rr);
        } else {
            fprintf(stderr, "levitator fit: %s: re-estimation failed: %s\n", lp[i]->path, err);
            lf[3 * i + 2].fit = lf[3 * i + 2].rmse = NAN;
        }
    }

}

/* Step 4 (after the options): the --log then the --validate logs into
 * logs[], lp[i] = &logs[i]; each needs y and u.  0, or -1 with the message
 * printed (exit 2). */
static int load_logs(const FitArgs *o, LevLog *logs, const LevLog **lp)
{
    const char *const *logs_p = o->logs_p, *const *val_p = o->val_p;
    int n_logs = o->n_logs, n_val = o->n_val;
    char err[2048];
    for (int i = 0; i < n_logs + n_val; i++) {
        const char *p = i < n_logs ? logs_p[i] : val_p[i - n_logs];
        if (levs_log_load(p, &logs[i], err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
        if (!logs[i].y || !logs[i].u) {
            fprintf(stderr, "levitator fit: %s: columns: a log to fit needs both y and u\n", p);
            return -1;
        }
        lp[i] = &logs[i];
    }
    return 0;
}

/* Every log simulated with the fitted values p on the fitted plant
 * (lf[3 i]) and, for the 1-D plant, on the 3-D model (lf[3 i + 1]).  The wall
 * time of the 3-D runs, s. */
static double resimulate(const LevFitSpec *spec, const double *p, int n_all, LevPlantKind plant,
                         LogFit *lf)
{
    LevFitSpec all = *spec;
    all.n_logs = n_all;
    double wall_3d = 0.0;    /* s, the 3-D re-simulation of every log */
    for (int i = 0; i < n_all; i++) {
        log_fit(&all, p, i, plant, &lf[3 * i]);
        if (plant != LEV_PLANT_NONLINEAR) {
            double t0 = lev_wall_seconds();
            log_fit(&all, p, i, LEV_PLANT_NONLINEAR, &lf[3 * i + 1]);
            wall_3d += lev_wall_seconds() - t0;
        }
    }
    return wall_3d;
}

/* Step 10: the JSON committed, then the calibrated scene renamed into place
 * (each open flag false once it is done).  0, or -1 with the message printed
 * (exit 1). */
static int commit_outputs(LevOutFile *jf, bool *jf_open, LevOutFile *of, bool *of_open)
{
    char err[2048];
    if (*jf_open) {
        *jf_open = false;
        if (lev_outfile_commit(jf, err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
    }
    if (*of_open) {
        *of_open = false;
        if (lev_outfile_rename(of, err, sizeof err) != 0) {
            fprintf(stderr, "levitator fit: %s\n", err);
            return -1;
        }
    }
    return 0;
}

int lev_cli_fit(int argc, char **argv)
{
    FitArgs o;
    int st = parse_args(argc, argv, &o);
    if (st >= 0)
        return st;
    const char *scene = o.scene, *json = o.json, *outp = o.outp, *plot = o.plot;
    const char **sets = o.sets;
    char *keys_arg = o.keys_arg;
    const char **bounds = o.bounds;
    int n_logs = o.n_logs, n_val = o.n_val, n_sets = o.n_sets, n_bounds = o.n_bounds;
    LevPlantKind plant = o.plant;

    char err[2048];
    /* the logs (exit 2 with file:line) */
    LevLog *logs = calloc((size_t)(n_logs + n_val), sizeof *logs);
    const LevLog **lp = calloc((size_t)(n_logs + n_val), sizeof *lp);
    LevFitParam *par = calloc(FIT_MAX_KEYS, sizeof *par);
    int rc = LEV_EXIT_USAGE, n_par = 0;
    LevOutFile jf = {0}, of = {0};
    bool jf_open = false, of_open = false;
    LogFit *lf = NULL;
    LevFitResult res = {0};
    if (!logs || !lp || !par) {
        fprintf(stderr, "levitator fit: out of memory\n");
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (load_logs(&o, logs, lp) != 0)
        goto done;
    if (check_outputs(&o, logs) != 0)
        goto done;
    if (parse_keys(keys_arg, bounds, n_bounds, par, &n_par) != 0)
        goto done;
    LevFitSpec spec = {.scene = scene, .fixed = sets, .n_fixed = n_sets, .par = par,
                       .n_par = n_par, .logs = lp, .n_logs = n_logs,
                       .terms = {0.0, 1.0, 0.0, 0.0}, .plant = plant, .starts = o.starts,
                       .jobs = o.jobs, .seed = o.seed, .max_iter = o.max_iter};
    if (lev_fit_prepare(&spec, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: %s\n", err);
        goto done;
    }
    for (int j = 0; j < n_par; j++)
        if (par[j].bounded && !(par[j].start >= par[j].lo && par[j].start <= par[j].hi)) {
            fprintf(stderr, "levitator fit: --bounds %s: the start %.6g is outside [%.6g, %.6g]\n",
                    par[j].key, par[j].start, par[j].lo, par[j].hi);
            goto done;
        }
    /* open the outputs before the work: a bad folder is exit 2, nothing written */
    if (json && lev_outfile_open(&jf, json, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --json %s\n", err);
        goto done;
    }
    jf_open = json != NULL;
    if (outp && lev_outfile_open(&of, outp, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: --out %s\n", err);
        goto done;
    }
    of_open = outp != NULL;

    if (lev_fit_run(&spec, &res, err, sizeof err) != 0) {
        fprintf(stderr, "levitator fit: %s\n", err);
        goto done;
    }
    double p[FIT_MAX_KEYS];
    for (int j = 0; j < n_par; j++)
        p[j] = par[j].value;

    /* identification logs on the fitted plant and the 3-D model; validation
     * logs frozen (both plants) and re-estimated (u_offset, initial motor state) */
    int n_all = n_logs + n_val;
    lf = calloc((size_t)n_all * 3, sizeof *lf);
    if (!lf) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    double wall_3d = resimulate(&spec, p, n_all, plant, lf); /* s */
    /* re-estimation per validation log: log.u_offset and the initial motor state */
    double reest[FIT_MAX_LOGS][2];
    reestimate(&o, par, n_par, lp, lf, reest);

    lev_cli_fit_text_report(&o, par, n_par, &res, lp, lf, reest, wall_3d);

    /* JSON */
    if (jf_open)
        lev_cli_fit_json_report(jf.fp, &o, par, n_par, &res, lp, lf, wall_3d);

    /* the calibrated scene: written, then loaded back */
    if (of_open && lev_cli_fit_write_calibrated(&spec, &res, &o, &of, &of_open) != 0) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (plot && lev_cli_fit_write_plot(plot, &spec, &o, lp, lf) != 0) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    if (commit_outputs(&jf, &jf_open, &of, &of_open) != 0) {
        rc = LEV_EXIT_RUNTIME;
        goto done;
    }
    rc = res.converged ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
done:
    if (jf_open)
        lev_outfile_abort(&jf);
    if (of_open)
        lev_outfile_abort(&of);
    if (lf) {
        for (int i = 0; i < (n_logs + n_val) * 3; i++)
            log_fit_free(&lf[i]);
        free(lf);
    }
    lev_fit_result_free(&res);
    if (logs)
        for (int i = 0; i < n_logs + n_val; i++)
            levs_log_free(&logs[i]);
    free(logs);
    free(lp);
    free(par);
    return rc;
}
