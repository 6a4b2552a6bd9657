/* A simulation stepped by its caller (levitator/session.h): the model of a
 * scene, a state, and a controller whose command is the caller's held
 * voltage. */
#include "levitator/session.h"

#include "levitator/scene.h"
#include "levitator/sim.h"
#include "run/run.h"
#include "run/run_events.h"
#include "run/run_summary.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct LevSession {
    LevModel m;
    LevState *st;
    double hold;        /* V, the caller's voltage for the step that starts now */
    double v_applied;   /* V, what the simulator applied over the last step (0 at t = 0) */
    long steps;         /* lev_run_steps(m) */
    LevObs obs;         /* the last observation (lev_session_step_fast) */
    char err[1024];     /* its failure */
    /* the run summary's observers, fed every sample but the current one (whose
     * voltage the next step may still change: it is added at summary time) */
    LevSumStats stats;
    LevEventLog ev;
    double wall0;       /* s, at the last reset */
};

static int hold_command(void *ctx, const LevModel *m, double t, const double truth[4],
                        double v_prev, double *v_cmd, char *err, size_t err_size)
{
    (void)m;
    (void)t;
    (void)truth;
    (void)v_prev;
    (void)err;
    (void)err_size;
    *v_cmd = *(const double *)ctx;
    return 0;
}

static size_t hold_state_size(const void *ctx)
{
    (void)ctx;
    return 0;
}

static void hold_state_save(const void *ctx, void *buf)
{
    (void)ctx;
    (void)buf;
}

static int hold_state_load(void *ctx, const void *buf, size_t size)
{
    (void)ctx;
    (void)buf;
    return size == 0 ? 0 : -1;
}

static void observe(const LevSession *s, LevObs *o)
{
    LevSample smp;
    lev_sample(&s->m, s->st, &smp);
    *o = (LevObs){smp.t, smp.y, smp.vy, smp.omega, smp.i_a, s->v_applied, smp.contacts};
}

static int fresh_state(LevSession *s, char *err, size_t err_size)
{
    lev_state_destroy(s->st);
    s->hold = 0.0;
    s->v_applied = 0.0;
    lev_sumstats_init(&s->stats, &s->m);
    s->stats.closed_loop = false;   /* the caller drives: the scene's setpoints do not apply */
    if (lev_events_create(&s->ev, &s->m, NULL, err, err_size) != 0)
        return -1;
    s->wall0 = lev_wall_seconds();
    /* ctx points into the session; no destroy: the session owns it */
    const LevSimController c = {&s->hold, hold_command, NULL, NULL};
    s->st = lev_sim_create(&s->m, &c, err, err_size);
    if (!s->st)
        return -1;
    /* the held voltage is the session's (saved by lev_session_save): nothing in ctx */
    const LevSimControllerState none = {hold_state_size, hold_state_save, hold_state_load};
    lev_sim_set_controller_state(s->st, &none);
    return 0;
}

LevSession *lev_session_open(const char *scene, const char *const *sets, int n_sets, char *err,
                             size_t err_size)
{
    if (err && err_size)
        err[0] = '\0';
    LevSession *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, err_size, "levitator: out of memory");
        return NULL;
    }
    if (levs_scene_load(scene, sets, n_sets, &s->m, err, err_size) != 0) {
        free(s);
        return NULL;
    }
    s->steps = lev_run_steps(&s->m);
    if (fresh_state(s, err, err_size) != 0) {
        lev_model_free(&s->m);
        free(s);
        return NULL;
    }
    observe(s, &s->obs);
    return s;
}

int lev_session_reset(LevSession *s, LevObs *out, char *err, size_t err_size)
{
    if (fresh_state(s, err, err_size) != 0)
        return -1;
    observe(s, &s->obs);
    if (out)
        *out = s->obs;
    return 0;
}

int lev_session_step(LevSession *s, double volts, LevObs *out, char *err, size_t err_size)
{
    if (!s->st) {
        snprintf(err, err_size, "%s: the simulation failed; reset it first", s->m.source);
        return -1;
    }
    long n = lev_step_count(s->st);
    if (n >= s->steps) {
        snprintf(err, err_size, "%s: step after the end of the run (t = %.6g s, duration %g s)",
                 s->m.source, lev_time(s->st), s->m.duration);
        return -1;
    }
    /* the voltage of the step that starts now was chosen when the last one
     * ended, with the old hold: choose again with this one */
    s->hold = volts;
    int rc = lev_sim_recommand(&s->m, s->st, err, err_size);
    if (rc == 0) {
        LevSample smp;
        lev_sample(&s->m, s->st, &smp);   /* smp.v: the voltage this step will apply */
        s->v_applied = smp.v;
        lev_sumstats_observe(&s->stats, &smp, NULL, 0);
        lev_events_observe(&s->ev, &smp);
        rc = lev_step(&s->m, s->st, err, err_size);
    }
    if (rc != 0) {
        lev_state_destroy(s->st);
        s->st = NULL;
        return -1;
    }
    if (out)
        observe(s, out);
    return 0;
}

int lev_session_step_fast(LevSession *s, double volts)
{
    return lev_session_step(s, volts, &s->obs, s->err, sizeof s->err);
}

const LevObs *lev_session_obs(const LevSession *s) { return &s->obs; }
const char *lev_session_error(const LevSession *s) { return s->err; }

double lev_session_dt(const LevSession *s) { return s->m.dt; }
double lev_session_duration(const LevSession *s) { return s->m.duration; }

long lev_session_steps_left(const LevSession *s)
{
    return s->st ? s->steps - lev_step_count(s->st) : 0;
}

char *lev_session_summary_json(const LevSession *s)
{
    LevSummary sum;
    memset(&sum, 0, sizeof sum);
    sum.scene = s->m.source;
    sum.m = &s->m;
    LevSumStats *stats = malloc(sizeof *stats);
    if (!stats)
        return NULL;
    LevEventLog ev = s->ev;           /* statistics only (no file): a plain copy */
    *stats = s->stats;
    if (s->st) {
        LevSample smp;
        lev_sample(&s->m, s->st, &smp);
        lev_sumstats_observe(stats, &smp, NULL, 0);
        lev_events_observe(&ev, &smp);
        lev_events_finish(&ev, NULL, 0);
        sum.verdict = "pass";
        sum.ran = true;
        sum.steps = lev_step_count(s->st);
        sum.simulated_time = lev_time(s->st);
        sum.wall_time = lev_wall_seconds() - s->wall0;
        sum.stats = stats;
        sum.ev = &ev;
    } else {
        sum.verdict = "error";
        sum.error = s->err[0] ? s->err : "the simulation failed";
        sum.exit = 1;
    }
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (f) {
        lev_summary_json(f, &sum);
        fclose(f);
    }
    free(stats);
    return text;
}

void lev_session_free(void *p) { free(p); }

void lev_session_close(LevSession *s)
{
    if (!s)
        return;
    lev_state_destroy(s->st);
    lev_model_free(&s->m);
    free(s);
}

/* ---- saved state: the session's own fields, then the simulator's blob ---- */
#define SESSION_MAGIC 0x5353564cu   /* "LVSS" */

typedef struct SessionBlob {
    uint32_t magic, version;
    uint64_t size;                  /* bytes of the whole blob */
    double hold, v_applied;         /* V */
    LevSumStats stats;              /* plain data */
    LevEventLog ev;                 /* statistics only (no file): plain data */
} SessionBlob;

size_t lev_session_state_size(const LevSession *s)
{
    return s->st ? sizeof(SessionBlob) + lev_state_size(s->st) : 0;
}

int lev_session_save(const LevSession *s, void *buf, size_t size, char *err, size_t err_size)
{
    if (!s->st) {
        snprintf(err, err_size, "%s: the simulation failed; reset it before saving its state",
                 s->m.source);
        return -1;
    }
    size_t need = lev_session_state_size(s);
    if (size < need) {
        snprintf(err, err_size, "%s: state buffer of %zu bytes, %zu needed", s->m.source, size,
                 need);
        return -1;
    }
    SessionBlob *b = calloc(1, sizeof *b);   /* the trace makes it large for the stack */
    if (!b) {
        snprintf(err, err_size, "levitator: out of memory");
        return -1;
    }
    b->magic = SESSION_MAGIC;
    b->version = 1;
    b->size = need;
    b->hold = s->hold;
    b->v_applied = s->v_applied;
    b->stats = s->stats;
    b->ev = s->ev;
    b->ev.rows = NULL;
    memcpy(buf, b, sizeof *b);
    free(b);
    return lev_state_save(s->st, (unsigned char *)buf + sizeof *b, size - sizeof *b, err,
                          err_size);
}

int lev_session_load(LevSession *s, const void *buf, size_t size, char *err, size_t err_size)
{
    SessionBlob *b = malloc(sizeof *b);
    if (!b) {
        snprintf(err, err_size, "levitator: out of memory");
        return -1;
    }
    int rc = -1;
    if (size < sizeof *b) {
        snprintf(err, err_size, "%s: not a saved session state (%zu bytes)", s->m.source, size);
        goto out;
    }
    memcpy(b, buf, sizeof *b);
    if (b->magic != SESSION_MAGIC || b->version != 1 || b->size != size) {
        snprintf(err, err_size, "%s: not a saved session state of this version of levitator",
                 s->m.source);
        goto out;
    }
    /* a failed session has no state to load into: make a fresh one first */
    if (!s->st && fresh_state(s, err, err_size) != 0)
        goto out;
    if (lev_state_load(s->st, (const unsigned char *)buf + sizeof *b, size - sizeof *b, err,
                       err_size) != 0)
        goto out;
    s->hold = b->hold;
    s->v_applied = b->v_applied;
    s->stats = b->stats;
    s->ev = b->ev;
    s->ev.rows = NULL;
    s->ev.writing = false;
    observe(s, &s->obs);
    rc = 0;
out:
    free(b);
    return rc;
}
