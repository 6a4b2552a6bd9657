/* levitator run SCENE [--csv FILE] [--events FILE] [--set KEY=VALUE]... [--quiet]
 *
 * Loads and validates everything before any output is opened, so a bad scene
 * or bad option exits 2 with no file created or touched. Outputs are written
 * atomically (outfile.h). SIGINT/SIGTERM stop the run at the current step; the
 * outputs then hold the run up to there and the exit status is 128 + signal. */
#include "cli.h"
#include "csv.h"
#include "events.h"
#include "input.h"
#include "levitator/control.h"
#include "levitator/scene.h"
#include "run.h"

#include <math.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SETS 256

static volatile sig_atomic_t g_signal = 0;
static volatile int g_stop = 0;

static void on_signal(int sig)
{
    g_signal = sig;
    g_stop = 1;
}

typedef struct RunArgs {
    const char *scene;
    const char *csv_path;
    const char *events_path;
    const char *sets[MAX_SETS];
    int n_sets;
    bool quiet;
    int model;              /* 0 nonlinear (3D), 1 linear (correct Jacobian), 2 paper-linear */
} RunArgs;

static const char RUN_USAGE[] =
    "usage: levitator run SCENE [--csv FILE|-] [--events FILE] [--set KEY=VALUE]... [--quiet]\n"
    "                           [--model nonlinear|linear|paper-linear]\n";

/* Returns 0, or LEV_EXIT_USAGE after printing the reason. */
static int parse_args(int argc, char **argv, RunArgs *a)
{
    memset(a, 0, sizeof *a);
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        const char *val = k + 1 < argc ? argv[k + 1] : NULL;
        bool takes = !strcmp(o, "--csv") || !strcmp(o, "--events") || !strcmp(o, "--set") ||
                     !strcmp(o, "--model");
        if (takes && !val) {
            fprintf(stderr, "levitator: run: %s needs a value\n%s", o, RUN_USAGE);
            return LEV_EXIT_USAGE;
        }
        if (!strcmp(o, "--csv")) {
            a->csv_path = val;
            k++;
        } else if (!strcmp(o, "--events")) {
            a->events_path = val;
            k++;
        } else if (!strcmp(o, "--set")) {
            if (a->n_sets == MAX_SETS) {
                fprintf(stderr, "levitator: run: more than %d --set options\n", MAX_SETS);
                return LEV_EXIT_USAGE;
            }
            a->sets[a->n_sets++] = val;
            k++;
        } else if (!strcmp(o, "--model")) {
            if (!strcmp(val, "nonlinear"))
                a->model = 0;
            else if (!strcmp(val, "linear"))
                a->model = 1;
            else if (!strcmp(val, "paper-linear"))
                a->model = 2;
            else {
                fprintf(stderr, "levitator: run: --model: '%s' is not one of nonlinear, linear, "
                                "paper-linear\n", val);
                return LEV_EXIT_USAGE;
            }
            k++;
        } else if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) {
            a->quiet = true;
        } else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            fputs(RUN_USAGE, stdout);
            exit(LEV_EXIT_OK);
        } else if (o[0] == '-' && o[1] != '\0') {
            fprintf(stderr, "levitator: run: unknown option '%s'\n%s", o, RUN_USAGE);
            return LEV_EXIT_USAGE;
        } else if (!a->scene) {
            a->scene = o;
        } else {
            fprintf(stderr, "levitator: run: unexpected argument '%s'\n%s", o, RUN_USAGE);
            return LEV_EXIT_USAGE;
        }
    }
    if (!a->scene) {
        fprintf(stderr, "levitator: run: no scene file given\n%s", RUN_USAGE);
        return LEV_EXIT_USAGE;
    }
    if (a->csv_path && a->events_path && !strcmp(a->csv_path, a->events_path) &&
        strcmp(a->csv_path, "-") != 0) {
        fprintf(stderr, "levitator: run: --csv and --events name the same file '%s'\n",
                a->csv_path);
        return LEV_EXIT_USAGE;
    }
    return 0;
}

static int observe_csv(void *ctx, const LevSample *s, char *err, size_t n)
{
    LevCsvWriter *w = ctx;
    if (lev_csv_observe(w, s) != 0) {
        snprintf(err, n, "%s: write failed", w->out.path);
        return -1;
    }
    return 0;
}

static int observe_events(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err; (void)n;
    return lev_events_observe(ctx, s);
}

/* The closed-loop summary (issue 5), streaming: memory fixed at create by the
 * setpoint schedule, flat however long the run (issue 6). */
static int observe_metrics(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err; (void)n;
    levc_metrics_add(ctx, s->t, s->y, s->sat_voltage || s->sat_current);
    return 0;
}

static void print_summary(const LevModel *m, const RunArgs *a, const LevRunResult *r,
                          const LevEventLog *ev, const LevCsvWriter *csv)
{
    fprintf(stderr, "levitator: %s (preset %s): %.3f s simulated in %ld steps of %g ms\n",
            m->source, m->preset, r->t_end, r->steps, m->dt * 1e3);
    fprintf(stderr, "  wall time    %.3f s (%.0f steps/s)\n", r->wall_s,
            r->wall_s > 0 ? (double)r->steps / r->wall_s : 0.0);
    fprintf(stderr, "  height       min %.3f mm, max %.3f mm\n", ev->y_min * 1e3,
            ev->y_max * 1e3);
    fprintf(stderr, "  in contact   ");
    for (int k = LEV_EV_GRILLE; k <= LEV_EV_CAP; k++)
        fprintf(stderr, "%s%s %.3f s (%ld, peak %.4f mm)", k ? ", " : "",
                lev_event_kind_name((LevEventKind)k), ev->time_in[k], ev->count[k],
                ev->peak_all[k] * 1e3);
    fprintf(stderr, "\n  saturated    voltage %.3f s (%ld), current %.3f s (%ld)\n",
            ev->time_in[LEV_EV_VOLTAGE], ev->count[LEV_EV_VOLTAGE], ev->time_in[LEV_EV_CURRENT],
            ev->count[LEV_EV_CURRENT]);
    if (a->csv_path && strcmp(a->csv_path, "-") != 0)
        fprintf(stderr, "  csv          %s (%ld rows)\n", a->csv_path, csv->rows);
    if (a->events_path)
        fprintf(stderr, "  events       %s\n", a->events_path);
}

int lev_cli_run(int argc, char **argv)
{
    RunArgs a;
    int rc = parse_args(argc, argv, &a);
    if (rc != 0)
        return rc;

    char err[1024] = "";
    LevModel m;
    if (levs_scene_load(a.scene, a.sets, a.n_sets, &m, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return LEV_EXIT_USAGE;
    }
    /* a controller that cannot be designed is a bad scene too (exit 2) */
    LevcMetrics *metrics = NULL;
    if (lev_input_is_closed_loop(&m.input)) {
        LevController *probe = levc_create(&m, err, sizeof err);
        if (!probe) {
            fprintf(stderr, "levitator: %s\n", err);
            lev_model_free(&m);
            return LEV_EXIT_USAGE;
        }
        levc_destroy(probe);
        metrics = levc_metrics_create(&m, err, sizeof err);
        if (!metrics) {
            fprintf(stderr, "levitator: %s\n", err);
            lev_model_free(&m);
            return LEV_EXIT_RUNTIME;
        }
    }

    /* outputs: opened only now that the scene is valid */
    LevCsvWriter csv;
    LevEventLog ev;
    bool csv_on = false;
    memset(&csv, 0, sizeof csv);
    rc = LEV_EXIT_RUNTIME;
    if (a.csv_path) {
        if (lev_csv_begin(&csv, &m, a.csv_path, err, sizeof err) != 0)
            goto fail_open;
        csv_on = true;
    }
    if (lev_events_begin(&ev, &m, a.events_path, err, sizeof err) != 0) {
        if (csv_on)
            lev_csv_abort(&csv);
        goto fail_open;
    }

    LevObserver obs[3];
    int n_obs = 0;
    if (csv_on)
        obs[n_obs++] = (LevObserver){&csv, observe_csv};
    obs[n_obs++] = (LevObserver){&ev, observe_events};
    if (metrics)
        obs[n_obs++] = (LevObserver){metrics, observe_metrics};

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    LevRunResult res;
    int run_rc = a.model == 0 ? lev_run(&m, obs, n_obs, &g_stop, &res, err, sizeof err)
                              : lev_run_linear(&m, a.model == 2, obs, n_obs, &g_stop, &res, err,
                                               sizeof err);
    if (run_rc != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        if (csv_on)
            lev_csv_abort(&csv);
        lev_events_abort(&ev);
        levc_metrics_destroy(metrics);
        lev_model_free(&m);
        return LEV_EXIT_RUNTIME;
    }
    rc = LEV_EXIT_OK;
    if (csv_on && lev_csv_end(&csv, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
    }
    if (lev_events_end(&ev, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        rc = LEV_EXIT_RUNTIME;
    }
    if (!a.quiet) {
        print_summary(&m, &a, &res, &ev, &csv);
        if (metrics)
            levc_metrics_write(metrics, stderr);
    }
    levc_metrics_destroy(metrics);
    if (res.interrupted) {
        fprintf(stderr, "levitator: interrupted by signal %d at t = %.4f s; the outputs hold "
                        "the run up to there\n", (int)g_signal, res.t_end);
        rc = 128 + (int)g_signal;
    }
    lev_model_free(&m);
    return rc;

fail_open:
    fprintf(stderr, "levitator: %s\n", err);
    levc_metrics_destroy(metrics);
    lev_model_free(&m);
    return rc;
}
