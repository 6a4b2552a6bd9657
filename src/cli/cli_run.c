/* levitator run SCENE [--csv FILE] [--events FILE] [--video FILE.mp4|.mkv] [--frames DIR]
 *                     [--snapshot T=FILE.png]... [--set KEY=VALUE]... [--quiet]
 *                     [--gl osmesa|egl|auto]
 *                     [--model nonlinear|linear|paper-linear|paper-deviation]
 *
 * Loads and validates everything before any output is opened, so a bad scene
 * or bad option exits 2 with no file created or touched. Outputs are written
 * atomically (outfile.h). SIGINT/SIGTERM stop the run at the current step; the
 * outputs then hold the run up to there and the exit status is 128 + signal. */
#include "cli/cli.h"
#include "run/run_csv.h"
#include "run/run_events.h"
#include "util/util_ext.h"
#include "core/core_input.h"
#include "levitator/control.h"
#include "levitator/render.h"
#include "levitator/scene.h"
#include "run/run.h"

#include <math.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SETS 256
#define MAX_SNAPSHOTS 256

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
    const char *video_path;
    const char *frames_dir;
    double snap_t[MAX_SNAPSHOTS];               /* s */
    const char *snap_path[MAX_SNAPSHOTS];
    int n_snaps;
    bool quiet;
    const char *gl;         /* --gl osmesa|egl|auto (NULL: auto) */
    int model;              /* LevPlantKind: nonlinear (3D), linear, paper-linear, paper-deviation */
} RunArgs;


/* "T=FILE.png" -> T (s) and FILE. Returns 0 or -1. */
static int parse_snapshot(const char *arg, double *t, const char **path)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg || eq[1] == '\0')
        return -1;
    char num[64];
    size_t n = (size_t)(eq - arg);
    if (n >= sizeof num)
        return -1;
    memcpy(num, arg, n);
    num[n] = '\0';
    char *end;
    *t = strtod(num, &end);
    if (*end != '\0' || !isfinite(*t))
        return -1;
    *path = eq + 1;
    return 0;
}

/* Returns 0, or LEV_EXIT_USAGE after printing the reason. */
static int parse_args(int argc, char **argv, RunArgs *a)
{
    memset(a, 0, sizeof *a);
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        const char *val = k + 1 < argc ? argv[k + 1] : NULL;
        bool takes = !strcmp(o, "--csv") || !strcmp(o, "--events") || !strcmp(o, "--set") ||
                     !strcmp(o, "--model") || !strcmp(o, "--video") || !strcmp(o, "--frames") ||
                     !strcmp(o, "--snapshot") || !strcmp(o, "--gl");
        if (takes && !val) {
            fprintf(stderr, "levitator: run: %s needs a value\n", o);
            lev_cli_usage(stderr, "run");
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
        } else if (!strcmp(o, "--video")) {
            a->video_path = val;
            k++;
        } else if (!strcmp(o, "--frames")) {
            a->frames_dir = val;
            k++;
        } else if (!strcmp(o, "--snapshot")) {
            if (a->n_snaps == MAX_SNAPSHOTS) {
                fprintf(stderr, "levitator: run: more than %d --snapshot options\n", MAX_SNAPSHOTS);
                return LEV_EXIT_USAGE;
            }
            if (parse_snapshot(val, &a->snap_t[a->n_snaps], &a->snap_path[a->n_snaps]) != 0) {
                fprintf(stderr, "levitator: run: --snapshot '%s': expected T=FILE.png with T in "
                                "seconds\n", val);
                return LEV_EXIT_USAGE;
            }
            a->n_snaps++;
            k++;
        } else if (!strcmp(o, "--model")) {
            if (!strcmp(val, "nonlinear"))
                a->model = 0;
            else if (!strcmp(val, "linear"))
                a->model = 1;
            else if (!strcmp(val, "paper-linear"))
                a->model = 2;
            else if (!strcmp(val, "paper-deviation"))
                a->model = 3;
            else {
                fprintf(stderr, "levitator: run: --model: '%s' is not one of nonlinear, linear, "
                                "paper-linear, paper-deviation\n", val);
                return LEV_EXIT_USAGE;
            }
            k++;
        } else if (!strcmp(o, "--gl")) {
            if (!lev_gl_backend_valid(val)) {
                fprintf(stderr, "levitator: run: --gl: '%s' is not one of osmesa, egl, auto\n", val);
                return LEV_EXIT_USAGE;
            }
            a->gl = val;
            k++;
        } else if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) {
            a->quiet = true;
        } else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            lev_cli_usage(stdout, "run");
            exit(LEV_EXIT_OK);
        } else if (o[0] == '-' && o[1] != '\0') {
            fprintf(stderr, "levitator: run: unknown option '%s'\n", o);
            lev_cli_usage(stderr, "run");
            return LEV_EXIT_USAGE;
        } else if (!a->scene) {
            a->scene = o;
        } else {
            fprintf(stderr, "levitator: run: unexpected argument '%s'\n", o);
            lev_cli_usage(stderr, "run");
            return LEV_EXIT_USAGE;
        }
    }
    if (!a->scene) {
        fprintf(stderr, "levitator: run: no scene file given\n");
        lev_cli_usage(stderr, "run");
        return LEV_EXIT_USAGE;
    }
    if (a->video_path && !lev_video_path_ok(a->video_path)) {
        fprintf(stderr, "levitator: run: --video: %s: unsupported video format (use .mp4 or .mkv)\n",
                a->video_path);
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
    fprintf(stderr, "  height       min %.3f mm, max %.3f mm\n", lev_no_negzero(ev->y_min * 1e3, 3),
            lev_no_negzero(ev->y_max * 1e3, 3));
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

static int observe_recorder(void *ctx, const LevSample *s, char *err, size_t n)
{
    return levr_recorder_observe(ctx, s, err, n);
}

/* Everything a run writes, and the simulation state it runs (created before
 * any output, to refuse a bad model first), so that one path can commit or
 * discard it all. */
typedef struct RunOutputs {
    LevPlant plant;      /* the 3-D model or a linear one */
    LevCsvWriter csv;
    bool csv_on;
    LevEventLog ev;
    bool ev_on;
    LevrRecorder *rec;
    LevcMetrics *metrics;
} RunOutputs;

static void outputs_discard(RunOutputs *o)
{
    if (o->csv_on)
        lev_csv_abort(&o->csv);
    if (o->ev_on)
        lev_events_abort(&o->ev);
    levr_recorder_destroy(o->rec);   /* removes its unfinished temporaries */
    levc_metrics_destroy(o->metrics);
    lev_plant_destroy(&o->plant);
    memset(o, 0, sizeof *o);
}

/* Commit every output; returns 0, or -1 after printing each failure. */
static int outputs_commit(RunOutputs *o)
{
    char err[1024];
    int rc = 0;
    if (o->rec && levr_recorder_finish(o->rec, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        rc = -1;
    }
    if (o->csv_on && lev_csv_finish(&o->csv, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        rc = -1;
    }
    o->csv_on = false;
    if (o->ev_on && lev_events_finish(&o->ev, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        rc = -1;
    }
    o->ev_on = false;
    return rc;
}

/* Open the outputs of a valid model. Returns 0, or an exit status after
 * printing the reason (nothing is left behind). */
static int outputs_open(const LevModel *m, const RunArgs *a, RunOutputs *o)
{
    char err[1024];
    memset(o, 0, sizeof *o);
    /* What the simulator refuses (a controller that cannot be designed, a motor
     * that cannot be discretized) is a bad scene too: exit 2, nothing written. */
    if (lev_plant_create(m, (LevPlantKind)a->model, &o->plant, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return LEV_EXIT_USAGE;
    }
    if (lev_input_is_closed_loop(&m->input)) {
        o->metrics = levc_metrics_create(m, err, sizeof err);
        if (!o->metrics)
            goto runtime;
    }
    if (a->video_path || a->frames_dir || a->n_snaps > 0) {
        LevrRecordOptions ro = {a->video_path, a->frames_dir, a->n_snaps, a->snap_t,
                               a->snap_path, a->quiet, a->gl};
        bool usage = false;
        o->rec = levr_recorder_create(m, &ro, &usage, err, sizeof err);
        if (!o->rec) {
            fprintf(stderr, "levitator: %s\n", err);
            outputs_discard(o);
            return usage ? LEV_EXIT_USAGE : LEV_EXIT_RUNTIME;
        }
    }
    if (a->csv_path) {
        if (lev_csv_create(&o->csv, m, a->csv_path, err, sizeof err) != 0)
            goto runtime;
        o->csv_on = true;
    }
    if (lev_events_create(&o->ev, m, a->events_path, err, sizeof err) != 0)
        goto runtime;
    o->ev_on = true;
    return 0;
runtime:
    fprintf(stderr, "levitator: %s\n", err);
    outputs_discard(o);
    return LEV_EXIT_RUNTIME;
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
    /* outputs: opened only now that the scene is valid */
    RunOutputs out;
    rc = outputs_open(&m, &a, &out);
    if (rc != 0) {
        lev_model_free(&m);
        return rc;
    }
    LevObserver obs[4];
    int n_obs = 0;
    if (out.csv_on)
        obs[n_obs++] = (LevObserver){&out.csv, observe_csv};
    obs[n_obs++] = (LevObserver){&out.ev, observe_events};
    if (out.metrics)
        obs[n_obs++] = (LevObserver){out.metrics, observe_metrics};
    if (out.rec)
        obs[n_obs++] = (LevObserver){out.rec, observe_recorder};

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    LevRunResult res;
    int run_rc = lev_run_plant(&m, &out.plant, obs, n_obs, &g_stop, &res, err, sizeof err);
    if (run_rc != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        outputs_discard(&out);
        lev_model_free(&m);
        return LEV_EXIT_RUNTIME;
    }
    /* an interrupted run still commits: the outputs hold the run up to there */
    rc = outputs_commit(&out) == 0 ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
    if (!a.quiet) {
        print_summary(&m, &a, &res, &out.ev, &out.csv);
        if (a.video_path)
            fprintf(stderr, "  video        %s\n", a.video_path);
        if (a.frames_dir)
            fprintf(stderr, "  frames       %s/\n", a.frames_dir);
        for (int k = 0; k < a.n_snaps; k++)
            fprintf(stderr, "  snapshot     %s (t = %g s)\n", a.snap_path[k], a.snap_t[k]);
        if (out.metrics)
            levc_metrics_write(out.metrics, stderr);
    }
    outputs_discard(&out);  /* everything committed: this only frees */
    if (res.interrupted) {
        fprintf(stderr, "levitator: interrupted by signal %d at t = %.4f s; the outputs hold "
                        "the run up to there\n", (int)g_signal, res.t_end);
        rc = 128 + (int)g_signal;
    }
    lev_model_free(&m);
    return rc;
}
