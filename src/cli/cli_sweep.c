/* levitator sweep SWEEP.yaml --out DIR [--jobs N] [--list] [--case K]
 *                            [--shard I/N] [--collect] [--quiet]
 *
 * Runs the cases of a sweep file (batch/batch_sweep.h) into DIR (layout in
 * batch/batch_collect.h), in the local pool (batch/batch_pool.h), or prints
 * one command per case for GNU Parallel (--list), runs one case (--case K) or
 * every N-th case from I (--shard I/N, a Slurm array task), or builds
 * DIR/summary.csv from the finished cases (--collect).  Finished cases (their
 * inputs.txt equal to the case's inputs, their summary.json whole with a
 * verdict other than error: batch/batch_collect.h) are never run again.
 * Exit 0 when every selected case finished and passed, 3 when one failed its
 * expectations, 1 when one could not run (a runtime failure) or --collect
 * misses cases, 2 for a bad sweep file or bad usage, 128 + signal when
 * interrupted (only finished cases are left behind). */
#include "batch/batch_collect.h"
#include "report/report.h"
#include "util/util_json.h"
#include "batch/batch_pool.h"
#include "batch/batch_sweep.h"
#include "cli/cli.h"
#include "levitator/scene.h"
#include "run/run_job.h"
#include "util/util_outfile.h"
#include "util/util_pathid.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct SweepCtx {
    const LevSweep *sw;
    const char *dir;
    long ran, errors, failed, passed;
    long total;
    bool progress;
} SweepCtx;

static int mkdir_p(const char *path)
{
    char b[4200];
    snprintf(b, sizeof b, "%s", path);
    for (char *p = b + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(b, 0777) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(b, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

/* In a worker: case k of the sweep into DIR/cases/k. */
static int sweep_work(void *vctx, long k, char **payload, size_t *len)
{
    SweepCtx *c = vctx;
    const LevSweep *sw = c->sw;
    *payload = NULL;
    *len = 0;
    char cdir[4200], sum_path[4300], csv[4300], ev[4300], snap[4300], video[4300];
    char rel[64], perr[4400];
    lev_sweep_case_dir(c->dir, k, cdir, sizeof cdir);
    snprintf(rel, sizeof rel, "cases/%ld", k);
    /* a real folder (no link followed), stale links and a killed run's
     * temporaries removed; a stale summary first, so that a run killed from
     * here on never leaves it beside the new inputs */
    static const char *const names[] = {"summary.json", "inputs.txt", "run.csv", "events.csv",
                                        "snapshot.png", "video.mp4", "detail.js"};
    if (lev_outdir_prepare(c->dir, rel, names, 7, true, perr, sizeof perr) != 0) {
        fprintf(stderr, "levitator: sweep: case %ld: %s\n", k, perr);
        return LEV_EXIT_RUNTIME;
    }
    char *inputs = lev_sweep_case_inputs(sw, k);
    snprintf(sum_path, sizeof sum_path, "%s/summary.json", cdir);
    unlink(sum_path);
    if (!inputs || lev_sweep_write_case_inputs(c->dir, k, inputs, perr, sizeof perr) != 0) {
        fprintf(stderr, "levitator: sweep: case %ld: %s\n", k,
                inputs ? perr : "cannot read the scene or out of memory");
        free(inputs);
        return LEV_EXIT_RUNTIME;
    }
    free(inputs);
    snprintf(sum_path, sizeof sum_path, "%s/summary.json", cdir);
    snprintf(csv, sizeof csv, "%s/run.csv", cdir);
    snprintf(ev, sizeof ev, "%s/events.csv", cdir);
    snprintf(snap, sizeof snap, "%s/snapshot.png", cdir);
    snprintf(video, sizeof video, "%s/video.mp4", cdir);

    int nov = lev_sweep_n_overrides(sw);
    char **ov = calloc((size_t)nov + 1, sizeof *ov);
    int n = ov ? lev_sweep_overrides(sw, k, ov) : -1;
    if (n < 0) {
        free(ov);
        return LEV_EXIT_RUNTIME;
    }
    const char *key[2 * LEV_SWEEP_MAX_KEYS], *txt[2 * LEV_SWEEP_MAX_KEYS];
    char buf[40 * LEV_SWEEP_MAX_KEYS];
    unsigned long long seed;
    int np = lev_sweep_params(sw, k, key, txt, buf, sizeof buf, &seed);
    LevSumCase sc = {
        .is_case = true, .index = k, .n_params = np, .param_key = key, .param_text = txt,
        .has_seed = true, .seed = seed,
        .csv = sw->out_csv ? "run.csv" : NULL, .events = sw->out_events ? "events.csv" : NULL,
        .snapshot = sw->out_snapshot ? "snapshot.png" : NULL,
        .video = sw->out_video ? "video.mp4" : NULL,
    };
    LevModel m;
    char err[1024];
    int rc;
    if (levs_scene_load(sw->scene, (const char *const *)ov, n, &m, err, sizeof err) != 0) {
        /* checked at load for each value alone; a combination can still fail */
        fprintf(stderr, "levitator: sweep: case %ld: %s\n", k, err);
        rc = LEV_EXIT_USAGE;
        lev_job_error_summary(sw->scene, err, rc, &sc, sum_path, NULL);
    } else {
        if (!sw->has_seeds)
            sc.seed = m.seed;
        const char *snap_paths[1] = {snap};
        char who[64], set_origin[4200] = "";
        snprintf(who, sizeof who, "sweep: case %ld", k);
        for (int i = 0; i < sw->n_set; i++)   /* expectations given by the sweep's set: */
            if (!strncmp(sw->set[i], "expect=", 7))
                snprintf(set_origin, sizeof set_origin, "%s:%d: set.expect", sw->path,
                         sw->set_line[i]);
        double snap_t[1] = {sw->snapshot_t};
        LevJobSpec spec = {
            .plant = LEV_PLANT_NONLINEAR,
            .csv_path = sw->out_csv ? csv : NULL,
            .events_path = sw->out_events ? ev : NULL,
            .video_path = sw->out_video ? video : NULL,
            .n_snaps = sw->out_snapshot ? 1 : 0, .snap_t = snap_t, .snap_path = snap_paths,
            .quiet = true, .summary_path = sum_path, .sweep_case = &sc, .discard_on_stop = true,
            .who = who, .set_origin = set_origin[0] ? set_origin : NULL,
        };
        LevJobResult res;
        rc = lev_job_run(&m, &spec, &res);
        if (rc == LEV_EXIT_USAGE)   /* refused before running: nothing written, the verdict kept */
            lev_job_error_summary(sw->scene, res.error, rc, &sc, sum_path, NULL);
        lev_model_free(&m);
    }
    if (rc >= 128) {   /* interrupted: nothing of this case is left (the folder if empty) */
        char in_path[4300];
        snprintf(in_path, sizeof in_path, "%s/inputs.txt", cdir);
        unlink(in_path);
        rmdir(cdir);
    }
    lev_sweep_free_overrides(ov, n);
    free(ov);
    return rc;
}

static void sweep_done(void *vctx, long k, int exit, const char *payload, size_t len)
{
    SweepCtx *c = vctx;
    if (exit >= 128)
        return;   /* interrupted: not finished */
    c->ran++;
    if (exit == LEV_EXIT_OK)
        c->passed++;
    else if (exit == LEV_EXIT_EXPECT) {
        c->failed++;   /* named by the worker, each check with where it came from */
    } else {
        c->errors++;
        if (exit < 0)
            fprintf(stderr, "levitator: sweep: case %ld: %.*s\n", k, (int)len, payload ? payload : "");
    }
    if (c->progress)
        fprintf(stderr, "\r\033[K[%ld/%ld] case %ld", c->ran, c->total, k);
}

/* DIR/summary.csv and DIR/report.html from the finished cases (the report
 * also after a partial collect: the missing cases are listed in it).
 * Returns rc, or LEV_EXIT_RUNTIME when a case is missing or a file fails. */
static int collect_and_report(const LevSweep *sw, const char *dir, bool quiet, int rc)
{
    char err[1024];
    long missing = 0;
    if (lev_sweep_collect(sw, dir, &missing, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return LEV_EXIT_RUNTIME;
    }
    if (missing > 0)
        rc = LEV_EXIT_RUNTIME;
    else if (!quiet)
        fprintf(stderr, "levitator: sweep: %s/summary.csv: %ld cases\n", dir, sw->n_cases);
    if (levrep_from_dir(dir, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: sweep: %s/report.html: %s\n", dir, err);
        return LEV_EXIT_RUNTIME;
    }
    return rc;
}


/* A word for sh: quoted unless it is plainly safe. */
static void shell_word(FILE *f, const char *s)
{
    if (*s && strspn(s, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
              strlen(s)) {
        fputs(s, f);
        return;
    }
    fputc('\'', f);
    for (; *s; s++)
        if (*s == '\'')
            fputs("'\\''", f);
        else
            fputc(*s, f);
    fputc('\'', f);
}

/* No output may be an input: DIR's files (sweep.json, summary.csv,
 * report.html, cases/...) against the sweep file and the scene (--list writes
 * none of them; the cases folder still may not hold an input).  0, or -1
 * with the message printed (exit 2). */
static int check_outputs(const char *file, const char *dir, const LevSweep *sw, bool list)
{
    char perr[8800];
    char o_meta[4200], o_csv[4200], o_html[4200], o_cases[4200];
    snprintf(o_meta, sizeof o_meta, "%s/sweep.json", dir);
    snprintf(o_csv, sizeof o_csv, "%s/summary.csv", dir);
    snprintf(o_html, sizeof o_html, "%s/report.html", dir);
    snprintf(o_cases, sizeof o_cases, "%s/cases", dir);
    LevPathRole outs[] = {{o_meta, "DIR/sweep.json"}, {o_csv, "DIR/summary.csv"},
                          {o_html, "DIR/report.html"}, {o_cases, "DIR/cases"}};
    LevPathRole ins[] = {{file, "the sweep file"}, {sw->scene, "the sweep's scene"}};
    const char *clash = NULL;
    for (int i = 0; i < 2 && !clash; i++)
        if (lev_path_within(ins[i].path, o_cases))
            clash = ins[i].what;
    if (clash || lev_paths_check(outs, list ? 0 : 4, ins, 2, perr, sizeof perr) != 0) {
        if (clash)
            snprintf(perr, sizeof perr, "%s/cases: %s lies inside the folder of the cases; an "
                     "output never replaces an input", dir, clash);
        fprintf(stderr, "levitator: sweep: %s\n", perr);
        return -1;
    }
    return 0;
}

/* --list: one "levitator sweep FILE --case K --out DIR" command a line, the
 * words shell-quoted (argv[-1]: the program as it was invoked).  The exit
 * status (2: a word holds a newline). */
static int list_cases(char **argv, const char *file, const char *dir, const LevSweep *sw)
{
    /* one command a line: a newline in a word would split one */
    const char *prog = argv[-1] ? argv[-1] : "levitator";
    const char *words[3] = {prog, file, dir};
    for (int i = 0; i < 3; i++)
        if (strpbrk(words[i], "\n\r")) {
            fprintf(stderr, "levitator: sweep: --list: '%s' holds a newline; one command a "
                    "line cannot carry it (rename it)\n", words[i]);
            return LEV_EXIT_USAGE;
        }
    for (long k = 0; k < sw->n_cases; k++) {
        /* main passes argv + 1: argv[-1] is the program as it was invoked */
        shell_word(stdout, argv[-1] ? argv[-1] : "levitator");
        fputs(" sweep ", stdout);
        shell_word(stdout, file);
        printf(" --case %ld --out ", k);
        shell_word(stdout, dir);
        fputc('\n', stdout);
    }
    return fflush(stdout) == 0 ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
}

/* The cases to run: the selection (--case, --shard), less the finished ones,
 * on jobs workers; then, when the whole sweep ran here, its table and report.
 * The exit status (1 an error, 3 a case failed its expectations, 128 + N a
 * signal). */
static int run_cases(const LevSweep *sw, const char *dir, int jobs, long one, long shard_i,
                     long shard_n, bool quiet)
{
    int rc = LEV_EXIT_OK;
    char perr[8800], err[2048];
    /* the cases to run: the selection, less the finished ones */
    char cases_dir[4200];
    snprintf(cases_dir, sizeof cases_dir, "%s/cases", dir);
    static const char *const top[] = {"sweep.json", "summary.csv", "report.html"};
    perr[0] = '\0';
    errno = 0;
    if (mkdir_p(dir) != 0 || lev_outdir_prepare(dir, NULL, top, 3, false, perr, sizeof perr) != 0 ||
        lev_outdir_prepare(dir, "cases", NULL, 0, false, perr, sizeof perr) != 0) {
        fprintf(stderr, "levitator: sweep: %s\n", errno && !perr[0] ? strerror(errno) : perr);
        return LEV_EXIT_RUNTIME;
    }
    if (lev_sweep_write_meta(sw, dir, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return LEV_EXIT_RUNTIME;
    }
    long *todo = calloc((size_t)sw->n_cases, sizeof *todo);
    long n = 0, selected = 0, failed_before = 0;
    for (long k = 0; todo && k < sw->n_cases; k++) {
        if (one >= 0 && k != one)
            continue;
        if (shard_n > 0 && k % shard_n != shard_i)
            continue;
        selected++;
        char *inputs = lev_sweep_case_inputs(sw, k);
        bool was_failed;
        if (!lev_sweep_case_finished(dir, k, inputs, &was_failed, NULL, 0))
            todo[n++] = k;
        else
            failed_before += was_failed;
        free(inputs);
    }
    if (!todo) {
        return LEV_EXIT_RUNTIME;
    }
    SweepCtx c = {sw, dir, 0, 0, 0, 0, n, !quiet && isatty(2)};
    double t0 = lev_wall_seconds();
    LevPoolSpec ps = {todo, n, jobs, false, sweep_work, sweep_done, &c};
    fflush(stdout);
    int prc = lev_pool_run(&ps);
    double wall = lev_wall_seconds() - t0;
    if (c.progress)
        fputs("\r\033[K", stderr);
    if (prc < 0) {
        perror("levitator: sweep: cannot start the workers");
        rc = LEV_EXIT_RUNTIME;
    } else if (prc > 0) {
        fprintf(stderr, "levitator: sweep: interrupted by signal %d: %ld of %ld cases finished "
                        "in this run; run the same command again to resume\n",
                prc - 128, c.ran, n);
        rc = prc;
    } else {
        if (!quiet)
            fprintf(stderr, "levitator: sweep: %ld case%s run (%ld passed, %ld failed, %ld errors), "
                            "%ld finished before, in %.3f s on %d job%s\n",
                    c.ran, c.ran == 1 ? "" : "s", c.passed, c.failed, c.errors, selected - n, wall,
                    jobs < n ? jobs : (int)(n > 0 ? n : 1), (jobs < n ? jobs : n) > 1 ? "s" : "");
        if (c.errors > 0)
            rc = LEV_EXIT_RUNTIME;
        else if (c.failed > 0 || failed_before > 0)
            rc = LEV_EXIT_EXPECT;   /* cases failed their expectations: as run and test */
        if (failed_before > 0 && !quiet)
            fprintf(stderr, "levitator: sweep: %ld case%s finished before failed %s expectations\n",
                    failed_before, failed_before == 1 ? "" : "s", failed_before == 1 ? "its" : "their");
        /* the whole sweep ran here: its table */
        if (one < 0 && shard_n == 0)
            rc = collect_and_report(sw, dir, true, rc);
    }
    free(todo);
    return rc;
}

int lev_cli_sweep(int argc, char **argv)
{
    const char *file = NULL, *dir = NULL;
    int jobs = lev_pool_cpus();
    bool list = false, collect = false, quiet = false;
    long one = -1, shard_i = -1, shard_n = 0;
    for (int k = 1; k < argc; k++) {
        const char *o = argv[k];
        bool takes = !strcmp(o, "--out") || !strcmp(o, "--jobs") || !strcmp(o, "-j") ||
                     !strcmp(o, "--case") || !strcmp(o, "--shard");
        if (takes && k + 1 >= argc)
            return lev_cli_usage_error("sweep", "%s needs a value", o);
        char *end;
        if (!strcmp(o, "--out")) {
            dir = argv[++k];
        } else if (!strcmp(o, "--jobs") || !strcmp(o, "-j")) {
            long j = strtol(argv[++k], &end, 10);
            if (*end || end == argv[k] || j < 1 || j > 1024)
                return lev_cli_usage_error("sweep", "--jobs: '%s' is not a number of workers in 1..1024", argv[k]);
            jobs = (int)j;
        } else if (!strcmp(o, "--case")) {
            one = strtol(argv[++k], &end, 10);
            if (*end || end == argv[k] || one < 0)
                return lev_cli_usage_error("sweep", "--case: '%s' is not a case number", argv[k]);
        } else if (!strcmp(o, "--shard")) {
            const char *s = argv[++k];
            shard_i = strtol(s, &end, 10);
            if (end == s || *end != '/' || shard_i < 0)
                return lev_cli_usage_error("sweep", "--shard: '%s' is not I/N with 0 <= I < N", s);
            const char *q = end + 1;
            shard_n = strtol(q, &end, 10);
            if (end == q || *end || shard_n < 1 || shard_i >= shard_n)
                return lev_cli_usage_error("sweep", "--shard: '%s' is not I/N with 0 <= I < N", s);
        } else if (!strcmp(o, "--list")) {
            list = true;
        } else if (!strcmp(o, "--collect")) {
            collect = true;
        } else if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) {
            quiet = true;
        } else if (!strcmp(o, "--help") || !strcmp(o, "-h")) {
            lev_cli_usage(stdout, "sweep");
            return LEV_EXIT_OK;
        } else if (o[0] == '-' && o[1]) {
            return lev_cli_usage_error("sweep", "unknown option '%s'", o);
        } else if (!file) {
            file = o;
        } else {
            return lev_cli_usage_error("sweep", "unexpected argument '%s'", o);
        }
    }
    if (!file)
        return lev_cli_usage_error("sweep", "%s", "no sweep file given");
    if (!dir)
        return lev_cli_usage_error("sweep", "%s", "--out DIR is required");
    char perr[8800];
    if (lev_path_nonempty(dir, "--out", perr, sizeof perr) != 0 ||
        lev_path_nonempty(file, "the sweep file", perr, sizeof perr) != 0)
        return lev_cli_usage_error("sweep", "%s", perr);
    if ((list + collect + (one >= 0) + (shard_n > 0)) > 1)
        return lev_cli_usage_error("sweep", "%s", "--list, --collect, --case and --shard exclude each other");

    char err[2048];
    LevSweep sw;
    if (lev_sweep_load(file, &sw, err, sizeof err) != 0) {
        fprintf(stderr, "levitator: %s\n", err);
        return LEV_EXIT_USAGE;
    }
    int rc = LEV_EXIT_OK;
    /* no output may be an input */
    if (check_outputs(file, dir, &sw, list) != 0) {
        lev_sweep_free(&sw);
        return LEV_EXIT_USAGE;
    }
    if (one >= sw.n_cases) {
        fprintf(stderr, "levitator: sweep: --case %ld: the sweep has cases 0..%ld\n", one,
                sw.n_cases - 1);
        lev_sweep_free(&sw);
        return LEV_EXIT_USAGE;
    }
    if (list) {
        rc = list_cases(argv, file, dir, &sw);
        lev_sweep_free(&sw);
        return rc;
    }
    if (lev_outdir_own(dir, perr, sizeof perr) != 0) {
        fprintf(stderr, "levitator: sweep: %s\n", perr);
        lev_sweep_free(&sw);
        return LEV_EXIT_USAGE;
    }
    if (collect) {
        rc = collect_and_report(&sw, dir, quiet, rc);
        lev_sweep_free(&sw);
        return rc;
    }

    rc = run_cases(&sw, dir, jobs, one, shard_i, shard_n, quiet);
    lev_sweep_free(&sw);
    return rc;
}
