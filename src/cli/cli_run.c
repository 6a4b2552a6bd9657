/* levitator run SCENE [--csv FILE] [--events FILE] [--video FILE.mp4] [--frames DIR]
 *                     [--snapshot T=FILE.png]... [--set KEY=VALUE]... [--quiet]
 *                     [--gl osmesa|egl|auto]
 *                     [--model nonlinear|linear|paper-linear|paper-deviation]
 *
 * Loads and validates everything before any output is opened, so a bad scene
 * or bad option exits 2 with no file created or touched. Outputs are written
 * atomically (util/util_outfile.h); the run itself is one job (run/run_job.h).
 * SIGINT/SIGTERM stop the run at the current step; the
 * outputs then hold the run up to there and the exit status is 128 + signal. */
#include "cli/cli.h"
#include "levitator/render.h"
#include "levitator/scene.h"
#include "run/run_job.h"
#include "util/util_ext.h"

#include <math.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SETS 256
#define MAX_SNAPSHOTS 256

typedef struct RunArgs {
    const char *scene;
    const char *csv_path;
    const char *events_path;
    const char *summary_path;   /* --summary FILE.json|- */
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
                     !strcmp(o, "--summary") ||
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
        } else if (!strcmp(o, "--summary")) {
            a->summary_path = val;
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
    /* outputs that name one file by any spelling, or an input: lev_job_run
     * (util/util_pathid.h), which `test` and the sweep share */
    /* two outputs on one file: the later would replace the earlier */
    const char *named[3] = {a->csv_path, a->events_path, a->summary_path};
    const char *opt[3] = {"--csv", "--events", "--summary"};
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (named[i] && named[j] && !strcmp(named[i], named[j]) && (i > 0 || j > 1)) {
                fprintf(stderr, "levitator: run: %s and %s name the same %s\n", opt[i], opt[j],
                        strcmp(named[i], "-") ? named[i] : "stdout (-)");
                return LEV_EXIT_USAGE;
            }
    return 0;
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
    LevJobSpec spec = {
        .plant = (LevPlantKind)a.model, .csv_path = a.csv_path, .events_path = a.events_path,
        .video_path = a.video_path, .frames_dir = a.frames_dir, .n_snaps = a.n_snaps,
        .snap_t = a.snap_t, .snap_path = a.snap_path, .gl = a.gl, .quiet = a.quiet,
        .summary_path = a.summary_path,
    };
    lev_job_catch_signals();
    LevJobResult res;
    rc = lev_job_run(&m, &spec, &res);
    lev_model_free(&m);
    return rc;
}
