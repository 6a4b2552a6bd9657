/* One job: a model run with its requested outputs (see run_job.h). */
#include "run/run_job.h"

#include "control/control_law.h"
#include "core/core_input.h"
#include "levitator/control.h"
#include "levitator/render.h"
#include "run/run_csv.h"
#include "run/run_events.h"
#include "run/run_expect.h"
#include "util/util_json.h"
#include "util/util_ext.h"
#include "util/util_outfile.h"
#include "util/util_pathid.h"

#include <errno.h>

#include <stdlib.h>

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

volatile int lev_job_stop = 0;
volatile sig_atomic_t lev_job_signal = 0;

static void on_signal(int sig)
{
    lev_job_signal = sig;
    lev_job_stop = 1;
}

void lev_job_catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    /* SA_RESTART: a write blocked on a slow reader (--csv - | slow) goes on
     * after the signal instead of failing with EINTR and losing rows; the
     * run then stops at its next step and commits what it has */
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* a wait for an external controller's answer ends at the signal too */
    levc_set_stop_flag(&lev_job_stop);
}

/* "levitator: MESSAGE" on stderr; the first message is kept in res->error. */
static void say(LevJobResult *res, const char *msg)
{
    fprintf(stderr, "levitator: %s\n", msg);
    if (res->error[0] == '\0')
        snprintf(res->error, sizeof res->error, "%s", msg);
}

static int observe_csv(void *ctx, const LevSample *s, char *err, size_t n)
{
    LevCsvWriter *w = ctx;
    if (lev_csv_observe(w, s) != 0) {
        /* EPIPE (a reader that went away; SIGPIPE is ignored) or EFBIG (ulimit
         * -f; SIGXFSZ is ignored): a runtime failure, the outputs discarded */
        snprintf(err, n, "%s: write failed: %s", strcmp(w->out.path, "-") ? w->out.path : "stdout",
                 strerror(errno));
        return -1;
    }
    return 0;
}

static int observe_events(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err; (void)n;
    return lev_events_observe(ctx, s);
}

/* The closed-loop step metrics, streaming: memory fixed at create by the
 * setpoint schedule, flat however long the run. */
static int observe_metrics(void *ctx, const LevSample *s, char *err, size_t n)
{
    (void)err; (void)n;
    levc_metrics_add(ctx, s->t, s->y, s->sat_voltage || s->sat_current);
    return 0;
}

static int observe_recorder(void *ctx, const LevSample *s, char *err, size_t n)
{
    return levr_recorder_observe(ctx, s, err, n);
}

/* Everything a job writes, and the simulation state it runs (created before
 * any output, to refuse a bad model first), so that one path can commit or
 * discard it all. */
typedef struct JobOutputs {
    LevPlant plant;      /* the 3-D model or a linear one */
    LevCsvWriter csv;
    bool csv_on;
    LevEventLog ev;
    bool ev_on;
    LevrRecorder *rec;
    LevcMetrics *metrics;
    bool first_failed;   /* the controller failed on its first sample (no plant) */
} JobOutputs;

/* The scene's controller, watched for a failure of its first answer: that
 * one comes inside lev_sim_create (the voltage for the step from t = 0), and
 * is a runtime failure of the run like a failure at any later sample (exit 1,
 * the outputs kept), not a bad scene (docs/design.md, "Your own controller"). */
typedef struct FirstWatch {
    LevSimController inner;
    bool *failed;        /* the caller's flag: lev_sim_create frees the watch when it fails */
} FirstWatch;

static int watch_command(void *ctx, const LevModel *m, double t, const double truth[4],
                         double v_prev, double *v_cmd, char *err, size_t err_size)
{
    FirstWatch *w = ctx;
    int rc = w->inner.command(w->inner.ctx, m, t, truth, v_prev, v_cmd, err, err_size);
    if (rc != 0 && w->failed)
        *w->failed = true;
    return rc;
}

static void watch_report(const void *ctx, LevSample *out)
{
    const FirstWatch *w = ctx;
    if (w->inner.report)
        w->inner.report(w->inner.ctx, out);
}

static void watch_destroy(void *ctx)
{
    FirstWatch *w = ctx;
    if (w->inner.destroy)
        w->inner.destroy(w->inner.ctx);
    free(w);
}

/* lev_plant_create, with *first_failed set when the 3-D model could not be
 * made because its controller failed on the first sample. */
static int plant_create(const LevModel *m, LevPlantKind kind, LevPlant *out, bool *first_failed,
                        char *err, size_t err_size)
{
    *first_failed = false;
    if (kind != LEV_PLANT_NONLINEAR)
        return lev_plant_create(m, kind, out, err, err_size);
    memset(out, 0, sizeof *out);
    LevSimController c;
    if (lev_controller_for(m, &c, err, err_size) != 0)
        return -1;   /* cannot be designed, loaded or started: a bad scene */
    LevState *st;
    if (!c.command) {
        st = lev_sim_create(m, NULL, err, err_size);
    } else {
        FirstWatch *w = malloc(sizeof *w);
        if (!w) {
            if (c.destroy)
                c.destroy(c.ctx);
            snprintf(err, err_size, "out of memory");
            return -1;
        }
        bool failed = false;
        *w = (FirstWatch){c, &failed};
        LevSimController wc = {w, watch_command, watch_report, watch_destroy};
        st = lev_sim_create(m, &wc, err, err_size);   /* frees w when it fails */
        if (st)
            w->failed = NULL;   /* later failures are the run loop's */
        *first_failed = !st && failed;
    }
    if (!st)
        return -1;
    lev_plant_from_state(st, out);
    return 0;
}

static void outputs_discard(JobOutputs *o)
{
    if (o->csv_on)
        lev_csv_abort(&o->csv);
    if (o->ev_on)
        lev_events_abort(&o->ev);
    if (o->rec)
        levr_recorder_destroy(o->rec);   /* removes its unfinished temporaries */
    levc_metrics_destroy(o->metrics);
    lev_plant_destroy(&o->plant);
    memset(o, 0, sizeof *o);
}

/* Commit every output together (docs/design.md, Interface contract): first
 * every one is closed into its temporary file (the video sealed, a playable
 * MP4, also when the run was interrupted with a snapshot still pending), and
 * only when all closed well are they renamed into place.  Returns 0, or -1
 * after reporting the failure, every output discarded: a failed run leaves
 * every existing file as it was. */
static int outputs_commit(JobOutputs *o, bool interrupted, LevJobResult *res)
{
    char err[1024];
    if ((o->rec && levr_recorder_prepare(o->rec, interrupted, err, sizeof err) != 0) ||
        (o->csv_on && lev_outfile_close(&o->csv.out, err, sizeof err) != 0) ||
        (o->ev_on && lev_events_close(&o->ev, err, sizeof err) != 0)) {
        say(res, err);
        LevcMetrics *keep = o->metrics;   /* the caller still prints the metrics */
        o->metrics = NULL;
        LevPlant plant = o->plant;
        o->plant = (LevPlant){0};
        outputs_discard(o);
        o->metrics = keep;
        o->plant = plant;
        return -1;
    }
    int rc = 0;
    if (o->rec && levr_recorder_commit(o->rec, err, sizeof err) != 0) {
        say(res, err);
        rc = -1;
    }
    if (o->csv_on && lev_outfile_rename(&o->csv.out, err, sizeof err) != 0) {
        say(res, err);
        rc = -1;
    }
    o->csv_on = false;
    if (o->ev_on && lev_events_commit(&o->ev, err, sizeof err) != 0) {
        say(res, err);
        rc = -1;
    }
    o->ev_on = false;
    return rc;
}

/* Open the outputs of a valid model.  Returns 0, or an exit status after
 * reporting the reason (nothing is left behind). */
static int outputs_open(const LevModel *m, const LevJobSpec *sp, JobOutputs *o,
                        LevJobResult *res)
{
    char err[1024];
    memset(o, 0, sizeof *o);
    /* What the simulator refuses (a controller that cannot be designed, a motor
     * that cannot be discretized) is a bad scene too: exit 2, nothing written. */
    bool first_failed;
    if (plant_create(m, sp->plant, &o->plant, &first_failed, err, sizeof err) != 0) {
        say(res, err);
        if (!first_failed)
            return LEV_EXIT_USAGE;
        /* the CSV and events are opened (and kept, with no sample) as for a
         * failure later in the run; no video or snapshot has a frame to show */
        o->first_failed = true;
        goto files;
    }
    if (lev_input_is_closed_loop(&m->input)) {
        o->metrics = levc_metrics_create(m, err, sizeof err);
        if (!o->metrics)
            goto runtime;
    }
    if (sp->video_path || sp->frames_dir || sp->n_snaps > 0) {
        LevrRecordOptions ro = {sp->video_path, sp->frames_dir, sp->n_snaps, sp->snap_t,
                               (const char **)sp->snap_path, sp->quiet, sp->gl};
        bool usage = false;
        o->rec = levr_recorder_create(m, &ro, &usage, err, sizeof err);
        if (!o->rec) {
            say(res, err);
            outputs_discard(o);
            return usage ? LEV_EXIT_USAGE : LEV_EXIT_RUNTIME;
        }
    }
    /* a CSV or events file that cannot be created (a missing or read-only
     * folder, a folder named as the file, an empty name) is a bad option, as
     * for the render outputs: exit 2, before the run, nothing written */
files:
    if (sp->csv_path) {
        if (lev_csv_create(&o->csv, m, sp->csv_path, err, sizeof err) != 0)
            goto usage;
        o->csv_on = true;
    }
    if (lev_events_create(&o->ev, m, sp->events_path, err, sizeof err) != 0)
        goto usage;
    o->ev_on = true;
    return 0;
usage:
    say(res, err);
    outputs_discard(o);
    return LEV_EXIT_USAGE;
runtime:
    say(res, err);
    outputs_discard(o);
    return LEV_EXIT_RUNTIME;
}

/* The summary for people, on stderr. */
static void print_summary(const LevModel *m, const LevJobSpec *sp, const LevRunResult *r,
                          const JobOutputs *o)
{
    const LevEventLog *ev = &o->ev;
    fprintf(stderr, "levitator: %s (preset %s): %.3f s simulated in %ld steps of %g ms\n",
            m->source, m->preset, r->t_end, r->steps, m->dt * 1e3);
    fprintf(stderr, "  wall time    %.3f s (%.0f steps/s)\n", r->wall_s,
            r->wall_s > 0 ? (double)r->steps / r->wall_s : 0.0);
    fprintf(stderr, "  height       min %.3f mm, max %.3f mm\n", lev_no_negzero(ev->y_min * 1e3, 3),
            lev_no_negzero(ev->y_max * 1e3, 3));
    fprintf(stderr, "  in contact   ");
    /* the penetration in um (ODE's soft contact: nanometres to micrometres,
     * "0.0000 mm" in every run before), left out when it rounds to zero */
    for (int k = LEV_EV_GRILLE; k <= LEV_EV_CAP; k++) {
        fprintf(stderr, "%s%s %.3f s (%ld", k ? ", " : "", lev_event_kind_name((LevEventKind)k),
                ev->time_in[k], ev->count[k]);
        if (ev->peak_all[k] * 1e6 >= 0.0005)
            fprintf(stderr, ", peak %.3f um", ev->peak_all[k] * 1e6);
        fputc(')', stderr);
    }
    /* a lag actuator's input is u, not a voltage; only the DC motor has a
     * current (and so a current limit) */
    fprintf(stderr, "\n  saturated    %s %.3f s (%ld)",
            m->p.motor_model == LEV_MOTOR_LAG ? "input" : "voltage", ev->time_in[LEV_EV_VOLTAGE],
            ev->count[LEV_EV_VOLTAGE]);
    if (m->p.motor_model == LEV_MOTOR_DC)
        fprintf(stderr, ", current %.3f s (%ld)", ev->time_in[LEV_EV_CURRENT],
                ev->count[LEV_EV_CURRENT]);
    fputc('\n', stderr);
    if (sp->csv_path && strcmp(sp->csv_path, "-") != 0)
        fprintf(stderr, "  csv          %s (%ld rows)\n", sp->csv_path, o->csv.rows);
    if (sp->events_path)
        fprintf(stderr, "  events       %s\n", sp->events_path);
    if (sp->video_path)
        fprintf(stderr, "  video        %s\n", sp->video_path);
    if (sp->frames_dir)
        fprintf(stderr, "  frames       %s/\n", sp->frames_dir);
    for (int k = 0; k < sp->n_snaps; k++)
        fprintf(stderr, "  snapshot     %s (t = %g s)\n", sp->snap_path[k], sp->snap_t[k]);
    if (o->metrics)
        levc_metrics_write(o->metrics, stderr);
}

/* The summary JSON to spec's path and text.  0, or -1 after a message. */
static int emit_summary(const LevSummary *sum, const char *path, char **text, LevJobResult *res)
{
    char err[1024];
    if (text) {
        size_t len = 0;
        FILE *f = open_memstream(text, &len);
        if (!f) {
            *text = NULL;
        } else {
            lev_summary_json(f, sum);
            fclose(f);
        }
    }
    if (path && lev_summary_write(path, sum, err, sizeof err) != 0) {
        if (res)
            say(res, err);
        else
            fprintf(stderr, "levitator: %s\n", err);
        return -1;
    }
    return 0;
}

/* A summary of scene (m: the model when there is one, else NULL) for the
 * sweep case c (NULL: not a sweep case), nothing else filled. */
static void summary_start(LevSummary *sum, const char *scene, const LevModel *m,
                          const LevSumCase *c)
{
    memset(sum, 0, sizeof *sum);
    sum->scene = scene;
    sum->m = m;
    if (c)
        sum->c = *c;
}

int lev_job_error_summary(const char *scene, const char *message, int exit,
                          const LevSumCase *sweep_case, const char *path, char **text)
{
    LevSummary sum;
    summary_start(&sum, scene, NULL, sweep_case);
    sum.verdict = lev_verdict_name(LEV_VERDICT_ERROR);
    sum.error = message;
    sum.exit = exit;
    return emit_summary(&sum, path, text, NULL);
}

static void job_expect_stderr(const LevModel *m, const LevExpectSet *ex, const LevJobSpec *sp,
                              LevJobResult *res)
{
    const char *who = sp->who ? sp->who : "", *sep = sp->who ? ": " : "";
    size_t used = 0;
    for (int i = 0; i < ex->n; i++) {
        const LevExpect *x = &ex->e[i];
        if (x->ok)
            continue;
        char v[40], kept[10700] = "";
        lev_fmt_shortest(v, sizeof v, x->value);
        /* a failed snapshot: where its frame and difference were kept */
        if (x->kind == LEV_EX_SNAPSHOT && x->kept_frame[0])
            snprintf(kept, sizeof kept, ", frame %s%s%s", x->kept_frame,
                     x->kept_diff[0] ? ", difference " : "", x->kept_diff);
        if (x->line > 0)
            fprintf(stderr, "levitator: %s%s%s:%d: expectation failed: %s (value %s%s)\n", who, sep,
                    m->source, x->line, x->text, v, kept);
        else
            fprintf(stderr, "levitator: %s%s%s: expectation failed: %s (value %s%s)\n", who, sep,
                    sp->set_origin ? sp->set_origin : "--set expect", x->text, v, kept);
        int w = snprintf(res->failed + used, sizeof res->failed - used, "%s%s (value %s%s)",
                         used ? "; " : "", x->text, v, kept);
        if (w > 0 && used + (size_t)w < sizeof res->failed)
            used += (size_t)w;
    }
}

/* Step 1: the outputs checked before anything runs: none is an input or
 * another output (by any spelling: util/util_pathid.h), the video format, the
 * summary's folder.  0, or the exit status with res->error set. */
static int check_outputs(const LevModel *m, const LevJobSpec *sp, LevJobResult *res)
{
    char err[1024] = "";

    /* an output that is an input or another output, by any spelling: a bad
     * option, exit 2, nothing written (util/util_pathid.h) */
    enum { MAX_ROLES = 8 };
    LevPathRole outs[MAX_ROLES + 1], ins[2];
    int n_out = 0, n_in = 0;
    outs[n_out++] = (LevPathRole){sp->csv_path, "--csv"};
    outs[n_out++] = (LevPathRole){sp->events_path, "--events"};
    outs[n_out++] = (LevPathRole){sp->video_path, "--video"};
    outs[n_out++] = (LevPathRole){sp->frames_dir, "--frames"};
    outs[n_out++] = (LevPathRole){sp->summary_path, "--summary"};
    ins[n_in++] = (LevPathRole){m->source, "the scene"};
    if (m->input.type == LEV_INPUT_CSV)
        ins[n_in++] = (LevPathRole){m->input.file, "input.file"};
    if (m->input.type == LEV_INPUT_LOG)
        ins[n_in++] = (LevPathRole){m->input.log, "input.log"};
    LevPathRole *all = malloc(sizeof *all * (size_t)(n_out + sp->n_snaps));
    if (!all) {
        say(res, "out of memory");
        return LEV_EXIT_RUNTIME;
    }
    memcpy(all, outs, sizeof outs[0] * (size_t)n_out);
    for (int k = 0; k < sp->n_snaps; k++)
        all[n_out + k] = (LevPathRole){sp->snap_path[k], "--snapshot"};
    int clash = lev_paths_check(all, n_out + sp->n_snaps, ins, n_in, err, sizeof err);
    free(all);
    if (clash != 0) {
        say(res, err);
        return LEV_EXIT_USAGE;
    }
    if (sp->video_path && !lev_video_path_ok(sp->video_path)) {
        snprintf(err, sizeof err, "--video: %s: unsupported video format (use .mp4 or .mkv)",
                 sp->video_path);
        say(res, err);
        return LEV_EXIT_USAGE;
    }
    /* the summary is written after the run: its folder checked now, as for
     * every other output (a usage error before the run) */
    if (sp->summary_path && strcmp(sp->summary_path, "-") != 0 &&
        lev_outpath_probe(sp->summary_path, true, err, sizeof err) != 0) {
        say(res, err);
        return LEV_EXIT_USAGE;
    }
    return 0;
}

/* Step 2: the snapshot expectations' frames join the requested snapshots:
 * *snap_t, *snap_path (NULL when there are none; else n_snaps of them, freed by
 * the caller).  0, or -1 with res->error set (exit 1). */
static int merge_snapshots(const LevJobSpec *sp, LevExpectSet *ex, int *n_snaps_out,
                           double **snap_t_out, const char ***snap_path_out, LevJobResult *res)
{
    char err[1024] = "";
    int n_snaps = sp->n_snaps;
    double *snap_t = NULL;
    const char **snap_path = NULL;
    if (ex->n_snapshots > 0) {
        snap_t = calloc((size_t)(n_snaps + ex->n_snapshots), sizeof *snap_t);
        snap_path = calloc((size_t)(n_snaps + ex->n_snapshots), sizeof *snap_path);
        if (!snap_t || !snap_path || lev_expect_snapshot_files(ex, err, sizeof err) != 0) {
            say(res, err[0] ? err : "out of memory");
            free(snap_t);
            free(snap_path);
            return -1;
        }
        for (int k = 0; k < sp->n_snaps; k++) {
            snap_t[k] = sp->snap_t[k];
            snap_path[k] = sp->snap_path[k];
        }
        for (int i = 0; i < ex->n; i++)
            if (ex->e[i].kind == LEV_EX_SNAPSHOT) {
                snap_t[n_snaps] = ex->e[i].snap_t;
                snap_path[n_snaps++] = ex->e[i].shot;
            }
    }
    *n_snaps_out = n_snaps;
    *snap_t_out = snap_t;
    *snap_path_out = snap_path;
    return 0;
}

/* The controller failed on its first sample (out.first_failed): one rule for
 * a failing controller, at its first sample as later: exit 1, the outputs up
 * to the failure (here the CSV and events files with their headers) kept, an
 * "error" summary.  Frees the outputs. */
static void first_sample_failed(const LevModel *m, const LevJobSpec *sp, const LevJobSpec *spx,
                                JobOutputs *out, LevJobResult *res)
{
    if (outputs_commit(out, true, res) == 0)
        fprintf(stderr, "levitator: the outputs hold the run up to the failure (none: it "
                        "failed on the first sample)\n");
    outputs_discard(out);
    LevSummary fs;
    summary_start(&fs, m->source, m, sp->sweep_case);
    fs.verdict = lev_verdict_name(LEV_VERDICT_ERROR);
    fs.error = res->error;
    fs.exit = LEV_EXIT_RUNTIME;
    emit_summary(&fs, spx->summary_path, spx->summary_text, NULL);
}

/* The observers of one run into obs[6]: the CSV, the events, the metrics,
 * the recorder (those that are on), the summary statistics and the windowed
 * expectations.  Their count. */
static int add_observers(JobOutputs *o, LevSumStats *stats, LevExpectSet *ex, LevObserver *obs)
{
    int n_obs = 0;
    if (o->csv_on)
        obs[n_obs++] = (LevObserver){&o->csv, observe_csv};
    obs[n_obs++] = (LevObserver){&o->ev, observe_events};
    if (o->metrics)
        obs[n_obs++] = (LevObserver){o->metrics, observe_metrics};
    if (o->rec)
        obs[n_obs++] = (LevObserver){o->rec, observe_recorder};
    obs[n_obs++] = (LevObserver){stats, lev_sumstats_observe};
    if (ex->n_windows > 0)
        obs[n_obs++] = (LevObserver){ex, lev_expect_observe};
    return n_obs;
}

/* After a committed run: the summary's facts, the expectations evaluated
 * (and printed on stderr), the exit status (expectations failed: 3; a signal:
 * 128 + its number), the summary written.  The exit status. */
static int finish_run(const LevModel *m, const LevJobSpec *sp, const LevJobSpec *spx,
                      JobOutputs *out, LevSumStats *stats, LevExpectSet *ex, LevSummary *sum,
                      int rc, LevJobResult *res)
{
    sum->ran = true;
    sum->steps = res->run.steps;
    sum->simulated_time = res->run.t_end;
    sum->wall_time = res->run.wall_s;
    sum->stats = stats;
    sum->ev = &out->ev;
    sum->metrics = out->metrics;
    res->n_failed = lev_expect_evaluate(ex, sum);
    LevSumExpect *se = ex->n ? calloc((size_t)ex->n, sizeof *se) : NULL;
    for (int i = 0; se && i < ex->n; i++)
        se[i] = (LevSumExpect){ex->e[i].text, ex->e[i].ok, ex->e[i].value};
    sum->expect = se;
    sum->n_expect = se ? ex->n : 0;
    job_expect_stderr(m, ex, sp, res);
    if (rc == LEV_EXIT_OK && res->n_failed > 0)
        rc = LEV_EXIT_EXPECT;
    char why[128] = "";
    if (res->run.interrupted) {
        int sig = lev_job_signal ? (int)lev_job_signal : SIGINT;
        fprintf(stderr, "levitator: interrupted by signal %d at t = %.4f s; the outputs hold "
                        "the run up to there\n", sig, res->run.t_end);
        rc = 128 + sig;
        snprintf(why, sizeof why, "interrupted by signal %d at t = %g s", sig, res->run.t_end);
    }
    sum->exit = rc;
    sum->verdict = lev_verdict_name(lev_verdict_of_exit(rc));
    sum->error = rc == LEV_EXIT_OK || rc == LEV_EXIT_EXPECT ? NULL : why[0] ? why : res->error;
    if (emit_summary(sum, spx->summary_path, spx->summary_text, res) != 0 && rc == LEV_EXIT_OK)
        rc = LEV_EXIT_RUNTIME;
    free(se);
    return rc;
}

int lev_job_run(const LevModel *m, const LevJobSpec *sp, LevJobResult *res)
{
    memset(res, 0, sizeof *res);
    if (sp->summary_text)
        *sp->summary_text = NULL;
    volatile int *stop = sp->stop ? sp->stop : &lev_job_stop;
    char err[1024] = "";

    int rc = check_outputs(m, sp, res);
    if (rc != 0)
        return res->exit = rc;

    /* expectations: checked before anything is opened (a bad one is a bad scene) */
    LevExpectSet ex;
    if (lev_expect_parse(m, &ex, err, sizeof err) != 0) {
        say(res, err);
        /* nothing written for a bad scene; the caller may want the verdict */
        if (sp->summary_text)
            lev_job_error_summary(m->source, res->error, LEV_EXIT_USAGE, sp->sweep_case, NULL,
                                  sp->summary_text);
        return res->exit = LEV_EXIT_USAGE;
    }
    res->n_expect = ex.n;
    /* the snapshot expectations' frames join the requested snapshots */
    int n_snaps;
    double *snap_t;
    const char **snap_path;
    if (merge_snapshots(sp, &ex, &n_snaps, &snap_t, &snap_path, res) != 0) {
        lev_expect_free(&ex);
        return res->exit = LEV_EXIT_RUNTIME;
    }
    LevJobSpec spx = *sp;
    if (snap_t) {
        spx.n_snaps = n_snaps;
        spx.snap_t = snap_t;
        spx.snap_path = snap_path;
    }

    JobOutputs out;
    rc = outputs_open(m, &spx, &out, res);
    if (rc == 0 && out.first_failed) {
        first_sample_failed(m, sp, &spx, &out, res);
        free(snap_t);
        free(snap_path);
        lev_expect_free(&ex);
        return res->exit = LEV_EXIT_RUNTIME;
    }
    if (rc != 0) {
        free(snap_t);
        free(snap_path);
        lev_expect_free(&ex);
        if (sp->summary_text)
            lev_job_error_summary(m->source, res->error, rc, sp->sweep_case, NULL,
                                  sp->summary_text);
        return res->exit = rc;
    }
    LevSumStats *stats = malloc(sizeof *stats);
    if (!stats) {
        say(res, "out of memory");
        outputs_discard(&out);
        free(snap_t);
        free(snap_path);
        lev_expect_free(&ex);
        return res->exit = LEV_EXIT_RUNTIME;
    }
    lev_sumstats_init(stats, m);
    LevObserver obs[6];
    int n_obs = add_observers(&out, stats, &ex, obs);

    LevSummary sum;
    summary_start(&sum, m->source, m, sp->sweep_case);

    if (lev_run_plant(m, &out.plant, obs, n_obs, stop, &res->run, err, sizeof err) != 0) {
        say(res, err);
        /* a failing controller (docs/design.md, "Your own controller"): the
         * samples up to the failure are whole and are what the user debugs */
        if (res->run.controller_failed && outputs_commit(&out, true, res) == 0)
            fprintf(stderr, "levitator: the outputs hold the run up to the failure\n");
        outputs_discard(&out);
        rc = LEV_EXIT_RUNTIME;
        sum.verdict = lev_verdict_name(LEV_VERDICT_ERROR);
        sum.error = res->error;
        sum.exit = rc;
        emit_summary(&sum, spx.summary_path, spx.summary_text, NULL);
        goto done;
    }
    if (res->run.interrupted && sp->discard_on_stop) {
        outputs_discard(&out);
        rc = 128 + (lev_job_signal ? (int)lev_job_signal : SIGINT);
        goto done;
    }
    /* an interrupted run still commits: the outputs hold the run up to there */
    rc = outputs_commit(&out, res->run.interrupted, res) == 0 ? LEV_EXIT_OK : LEV_EXIT_RUNTIME;
    if (!sp->quiet && rc == LEV_EXIT_OK)   /* a failed commit discarded the statistics */
        print_summary(m, &spx, &res->run, &out);
    rc = finish_run(m, sp, &spx, &out, stats, &ex, &sum, rc, res);
    outputs_discard(&out);  /* everything committed: this only frees */
done:
    free(stats);
    free(snap_t);
    free(snap_path);
    lev_expect_free(&ex);
    return res->exit = rc;
}
