/* A simulation stepped by its caller (levitator/session.h): the model of a
 * scene, a state, and a controller whose command is the caller's held
 * voltage -- or, when the caller holds NaN, the scene's own input or
 * controller (which sees every step either way, so it can take over at any
 * time).  The caller also gets what a controller would: the scene's sensor
 * (noise, quantization, delay: a sampler ticked every step) and set-point;
 * the run summary gets the set-points' step metrics as the CLI writes them. */
#include "levitator/session.h"

#include "core/core_input.h"
#include "levitator/analysis.h"
#include "levitator/control.h"
#include "levitator/draw.h"
#include "levitator/render.h"
#include "levitator/scene.h"
#include "levitator/sim.h"
#include "run/run.h"
#include "run/run_events.h"
#include "run/run_summary.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct LevSession {
    LevModel m;          /* the scene; seed and initial state changed by lev_session_reset_with */
    uint64_t seed0;      /* the scene's own seed and initial state */
    LevInitial init0;
    LevState *st;
    double hold;        /* V, the caller's voltage for the step that starts now; NaN: the scene's */
    double v_applied;   /* V, what the simulator applied over the last step (0 at t = 0) */
    long steps;         /* lev_run_steps(m) */
    LevObs obs;         /* the last observation (lev_session_step_fast) */
    char err[1024];     /* its failure */
    /* the scene's own input or controller (scene.command NULL: open loop),
     * asked once per step time (t_asked) */
    LevSimController scene;
    double t_asked, v_scene;   /* s, V */
    LevcSampler *sensor;       /* the scene's sensor, read every step */
    LevcMetrics *metrics;      /* step metrics of the set-points (NULL: none) */
    /* the run summary's observers, fed every sample but the current one (whose
     * voltage the next step may still change: it is added at summary time) */
    LevSumStats stats;
    LevEventLog ev;
    bool quiet;         /* no summary statistics (the sessions of a LevVec) */
    double wall0;       /* s, at the last reset */
    /* rendering (lev_session_render): made on first use; the chart's
     * history is kept from then on */
    LevrRenderer *renderer;
    LevrHistory *hist;
    LevrFrame *frame;
};

static int hold_command(void *ctx, const LevModel *m, double t, const double truth[4],
                        double v_prev, double *v_cmd, char *err, size_t err_size)
{
    LevSession *s = ctx;
    /* lev_session_step asks again at the same t (lev_sim_recommand): the
     * sensor and the scene's controller see each step time once */
    if (t != s->t_asked) {
        s->t_asked = t;
        LevcTick k;
        levc_sampler_tick(s->sensor, m, t, truth, v_prev, &k);
        levc_sampler_hold(s->sensor, 0.0);
        if (s->scene.command) {
            if (s->scene.command(s->scene.ctx, m, t, truth, v_prev, &s->v_scene, err,
                                 err_size) != 0)
                return -1;
        } else {
            s->v_scene = lev_input_open_loop(&m->input, t + 1e-6 * m->dt);
        }
    }
    *v_cmd = isnan(s->hold) ? s->v_scene : s->hold;
    return 0;
}

static void hold_report(const void *ctx, LevSample *out)
{
    const LevSession *s = ctx;
    if (s->scene.report)
        s->scene.report(s->scene.ctx, out);   /* u, xhat of the scene's controller */
    LevSample r;
    levc_sampler_report(s->sensor, &r);
    out->y_meas = r.y_meas;
    out->setpoint = levc_setpoint(&s->m, out->t);
    out->u = isnan(s->hold) ? s->v_scene : s->hold;
}

/* The scene's controller and the sensor: owned by the session, not the state. */
static size_t hold_state_size(const void *ctx)
{
    const LevSession *s = ctx;
    size_t n = levc_sampler_state_size(s->sensor);
    if (s->scene.command)
        n += levc_state_size(s->scene.ctx);
    return n;
}

static void hold_state_save(const void *ctx, void *buf)
{
    const LevSession *s = ctx;
    unsigned char *p = buf;
    levc_sampler_state_save(s->sensor, p);
    if (s->scene.command)
        levc_state_save(s->scene.ctx, p + levc_sampler_state_size(s->sensor));
}

static int hold_state_load(void *ctx, const void *buf, size_t size)
{
    LevSession *s = ctx;
    const unsigned char *p = buf;
    size_t ns = levc_sampler_state_size(s->sensor);
    if (size < ns)
        return -1;
    if (s->scene.command && levc_state_load(s->scene.ctx, p + ns, size - ns) != 0)
        return -1;
    return levc_sampler_state_load(s->sensor, p, ns);
}

static void observe(const LevSession *s, LevObs *o)
{
    LevSample smp;
    lev_sample(&s->m, s->st, &smp);
    *o = (LevObs){smp.t, smp.y, smp.vy, smp.omega, smp.i_a, s->v_applied, smp.contacts};
}

static void release(LevSession *s)
{
    lev_state_destroy(s->st);
    s->st = NULL;
    if (s->scene.destroy)
        s->scene.destroy(s->scene.ctx);
    s->scene = (LevSimController){0};
    levc_sampler_destroy(s->sensor);
    s->sensor = NULL;
    levc_metrics_destroy(s->metrics);
    s->metrics = NULL;
}

static bool builtin_scene_controller(const LevModel *m)
{
    return m->input.type == LEV_INPUT_PID || m->input.type == LEV_INPUT_STATE_FEEDBACK;
}

static int fresh_state(LevSession *s, char *err, size_t err_size)
{
    release(s);
    s->hold = 0.0;
    s->v_applied = 0.0;
    s->t_asked = NAN;
    s->v_scene = 0.0;
    lev_sumstats_init(&s->stats, &s->m);
    /* the set-points are the caller's task: traced and scored as the CLI does */
    s->stats.closed_loop = s->m.input.n_setpoints > 0 || s->stats.closed_loop;
    if (lev_events_create(&s->ev, &s->m, NULL, err, err_size) != 0)
        return -1;
    s->wall0 = lev_wall_seconds();
    if (s->hist)
        levr_history_init(s->hist, s->m.render.chart.window > 0 ? s->m.render.chart.window
                                                                : LEV_HISTORY_WINDOW);
    s->sensor = levc_sampler_create(&s->m, s->m.dt, 0.0, err, err_size);
    if (!s->sensor)
        return -1;
    if (s->stats.closed_loop && !s->quiet) {
        s->metrics = levc_metrics_create(&s->m, err, err_size);
        if (!s->metrics)
            return -1;
    }
    /* the scene's controller: only the built-in ones (a plugin or an external
     * process would start for nothing when the caller drives) */
    if (builtin_scene_controller(&s->m) &&
        lev_controller_for(&s->m, &s->scene, err, err_size) != 0) {
        s->scene = (LevSimController){0};
        return -1;
    }
    /* ctx points into the session; no destroy: the session owns what it holds */
    const LevSimController c = {s, hold_command, hold_report, NULL};
    s->st = lev_sim_create(&s->m, &c, err, err_size);
    if (!s->st)
        return -1;
    const LevSimControllerState ops = {hold_state_size, hold_state_save, hold_state_load};
    lev_sim_set_controller_state(s->st, &ops);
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
    s->seed0 = s->m.seed;
    s->init0 = s->m.init;
    s->steps = lev_run_steps(&s->m);
    if (fresh_state(s, err, err_size) != 0) {
        release(s);
        lev_model_free(&s->m);
        free(s);
        return NULL;
    }
    observe(s, &s->obs);
    return s;
}

static int reset_now(LevSession *s, LevObs *out, char *err, size_t err_size)
{
    if (fresh_state(s, err, err_size) != 0) {
        release(s);
        return -1;
    }
    observe(s, &s->obs);
    if (out)
        *out = s->obs;
    return 0;
}

int lev_session_reset(LevSession *s, LevObs *out, char *err, size_t err_size)
{
    s->m.seed = s->seed0;   /* the scene's own again (lev_session_reset_with) */
    s->m.init = s->init0;
    return reset_now(s, out, err, err_size);
}

int lev_session_reset_with(LevSession *s, int has_seed, uint64_t seed, const double initial[3],
                           LevObs *out, char *err, size_t err_size)
{
    s->m.seed = has_seed ? seed : s->seed0;
    s->m.init = s->init0;
    if (initial) {
        const LevParams *p = &s->m.p;
        double y = initial[0], vy = initial[1], w = initial[2];
        double top = lev_travel_top(p);   /* m, the highest the lowest point can be */
        if (!isnan(y) && !(y >= 0.0 && y <= top)) {
            snprintf(err, err_size, "%s: initial height %g m: must be within [0, %g] m (the tube)",
                     s->m.source, y, top);
            return -1;
        }
        if (!isnan(vy) && !isfinite(vy)) {
            snprintf(err, err_size, "%s: initial speed: must be a finite number", s->m.source);
            return -1;
        }
        if (!isnan(w) && !(isfinite(w) && w >= 0.0)) {
            snprintf(err, err_size, "%s: initial fan speed %g rad/s: must be >= 0", s->m.source, w);
            return -1;
        }
        if (!isnan(y))
            s->m.init.y = y;
        if (!isnan(vy))
            s->m.init.vy = vy;
        if (!isnan(w)) {
            /* the motor at that speed in steady state: k i = b w (dc; pt2 has no current) */
            s->m.init.omega = w;
            s->m.init.i_a = p->motor_model == LEV_MOTOR_PT2 ? 0.0 : p->b * w / p->k;
        }
    }
    return reset_now(s, out, err, err_size);
}

/* One step with the hold already set.  0 or -1 (the state is then gone). */
static int step_once(LevSession *s, char *err, size_t err_size)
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
    if (isnan(s->hold) && !s->scene.command && lev_input_is_closed_loop(&s->m.input)) {
        snprintf(err, err_size, "%s: no voltage given, and this scene's controller (a plugin "
                 "or an external process) does not run in a session: give the voltage",
                 s->m.source);
        return -2;   /* the state is untouched */
    }
    /* the voltage of the step that starts now was chosen when the last one
     * ended, with the old hold: choose again with this one */
    int rc = lev_sim_recommand(&s->m, s->st, err, err_size);
    if (rc == 0 && s->quiet) {
        s->v_applied = lev_held_voltage(s->st);
        rc = lev_step(&s->m, s->st, err, err_size);
    } else if (rc == 0) {
        LevSample smp;
        lev_sample(&s->m, s->st, &smp);   /* smp.v: the voltage this step will apply */
        s->v_applied = smp.v;
        lev_sumstats_observe(&s->stats, &smp, NULL, 0);
        lev_events_observe(&s->ev, &smp);
        if (s->metrics)
            levc_metrics_add(s->metrics, smp.t, smp.y, smp.sat_voltage || smp.sat_current);
        rc = lev_step(&s->m, s->st, err, err_size);
    }
    if (rc == 0 && s->hist) {
        LevSample smp;
        lev_sample(&s->m, s->st, &smp);
        levr_history_push_sample(s->hist, &smp);
    }
    if (rc == 0 && s->metrics && lev_step_count(s->st) >= s->steps) {
        /* the last sample: no step follows to change its voltage */
        LevSample smp;
        lev_sample(&s->m, s->st, &smp);
        levc_metrics_add(s->metrics, smp.t, smp.y, smp.sat_voltage || smp.sat_current);
    }
    if (rc != 0) {
        lev_state_destroy(s->st);
        s->st = NULL;
        return -1;
    }
    return 0;
}

int lev_session_step(LevSession *s, double volts, LevObs *out, char *err, size_t err_size)
{
    s->hold = volts;
    if (step_once(s, err, err_size) != 0)
        return -1;
    if (out)
        observe(s, out);
    return 0;
}

int lev_session_step_fast(LevSession *s, double volts)
{
    return lev_session_step(s, volts, &s->obs, s->err, sizeof s->err);
}

long lev_session_step_n(LevSession *s, double volts, long n)
{
    s->hold = volts;
    long k = 0;
    while (k < n && step_once(s, s->err, sizeof s->err) == 0)
        k++;
    if (s->st)
        observe(s, &s->obs);
    return k;
}

long lev_session_advance(LevSession *s, double volts, long n)
{
    s->hold = volts;
    long k = 0;
    while (k < n && step_once(s, s->err, sizeof s->err) == 0)
        k++;
    return k;
}

int lev_session_share_memory(LevSession *s, const LevSession *from)
{
    return s->st && from->st && s != from ? lev_sim_share_memory(s->st, from->st) : 0;
}

void lev_session_set_quiet(LevSession *s, bool quiet)
{
    s->quiet = quiet;
    if (quiet) {
        levc_metrics_destroy(s->metrics);
        s->metrics = NULL;
    }
}

const LevObs *lev_session_obs(const LevSession *s) { return &s->obs; }
const char *lev_session_error(const LevSession *s) { return s->err; }

double lev_session_dt(const LevSession *s) { return s->m.dt; }
double lev_session_duration(const LevSession *s) { return s->m.duration; }

long lev_session_steps_left(const LevSession *s)
{
    return s->st ? s->steps - lev_step_count(s->st) : 0;
}

int lev_session_status(const LevSession *s)
{
    if (!s->st)
        return LEV_SESSION_FAILED;
    return lev_step_count(s->st) >= s->steps ? LEV_SESSION_ENDED : LEV_SESSION_RUNNING;
}

void lev_session_state(const LevSession *s, double out[LEV_SESSION_STATE_DIM])
{
    if (!s->st) {
        for (int k = 0; k < LEV_SESSION_STATE_DIM; k++)
            out[k] = NAN;
        return;
    }
    LevSample smp;
    lev_sample(&s->m, s->st, &smp);
    const double v[LEV_SESSION_STATE_DIM] = {
        smp.t,      smp.pos[0], smp.y,         smp.pos[2],    smp.vel[0], smp.vel[1],
        smp.vel[2], smp.angvel[0], smp.angvel[1], smp.angvel[2], smp.omega, smp.i_a,
        s->v_applied, smp.y_meas, smp.setpoint, (double)smp.contacts,
        smp.sat_voltage ? 1.0 : 0.0, smp.sat_current ? 1.0 : 0.0};
    memcpy(out, v, sizeof v);
}

int lev_session_facts(const LevSession *s, LevSessionFacts *out)
{
    const LevParams *p = &s->m.p;
    memset(out, 0, sizeof *out);
    out->dt = s->m.dt;
    out->duration = s->m.duration;
    out->v_max = p->v_max;
    out->i_max = p->i_max;
    LevEquilibrium e = lev_equilibrium(p);
    out->hover_voltage = e.v;
    out->hover_omega = e.omega;
    out->hover_current = e.i_a;
    out->tube_length = p->tube_length;
    out->tube_radius = p->tube_radius;
    out->sphere_radius = p->radius;
    out->sphere_mass = p->m;
    out->travel = lev_travel_top(p);
    out->steps = s->steps;
    LevaLinear L;
    leva_linearize(p, LEVA_CORRECT, &L);
    memcpy(out->A, L.A, sizeof out->A);
    memcpy(out->B, L.B, sizeof out->B);
    memcpy(out->C, L.C, sizeof out->C);
    memcpy(out->D, L.D, sizeof out->D);
    return 0;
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
        sum.metrics = s->metrics;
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
    release(s);
    if (s->renderer)
        levr_destroy(s->renderer);
    free(s->hist);
    free(s->frame);
    lev_model_free(&s->m);
    free(s);
}

/* ---- saved state: the session's own fields, then the simulator's blob ---- */
#define SESSION_MAGIC 0x5353564cu   /* "LVSS" */

typedef struct SessionBlob {
    uint32_t magic, version;
    uint64_t size;                  /* bytes of the whole blob */
    uint64_t metrics_size;          /* bytes after this header, before the simulator's */
    uint64_t scene;                 /* fingerprint of the scene (scene_print) */
    uint64_t seed;                  /* the model's seed and initial state (reset_with) */
    LevInitial init;
    double hold, v_applied;         /* V */
    double t_asked, v_scene;        /* s, V */
    LevSumStats stats;              /* plain data */
    LevEventLog ev;                 /* statistics only (no file): plain data */
} SessionBlob;

/* FNV-1a over the numbers that make the scene's model (a saved state loads
 * only into a session of the same scene, wherever its file lies: a best
 * effort, the size and dt checks of lev_state_load come on top). */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t k = 0; k < n; k++)
        h = (h ^ b[k]) * 0x100000001b3ull;
    return h;
}

static uint64_t scene_print(const LevModel *m)
{
    uint64_t h = 0xcbf29ce484222325ull;
    const LevParams *p = &m->p;
    const double v[] = {m->dt, m->duration, p->R, p->L, p->k, p->J, p->b, p->v_max, p->i_max,
                        p->m, p->radius, p->C, p->B, p->tube_length, p->tube_radius, p->g,
                        p->friction, p->restitution, m->dist_force_std, m->dist_interval};
    h = fnv(h, v, sizeof v);
    const int e[] = {(int)p->fan_model, (int)p->motor_model, (int)m->input.type};
    return fnv(h, e, sizeof e);
}

static size_t metrics_size(const LevSession *s)
{
    return s->metrics ? levc_metrics_state_size(s->metrics) : 0;
}

size_t lev_session_state_size(const LevSession *s)
{
    return s->st ? sizeof(SessionBlob) + metrics_size(s) + lev_state_size(s->st) : 0;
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
    b->version = 2;
    b->size = need;
    b->metrics_size = metrics_size(s);
    b->scene = scene_print(&s->m);
    b->seed = s->m.seed;
    b->init = s->m.init;
    b->hold = s->hold;
    b->v_applied = s->v_applied;
    b->t_asked = s->t_asked;
    b->v_scene = s->v_scene;
    b->stats = s->stats;
    b->ev = s->ev;
    b->ev.rows = NULL;
    unsigned char *p = buf;
    memcpy(p, b, sizeof *b);
    size_t off = sizeof *b;
    if (b->metrics_size)
        levc_metrics_state_save(s->metrics, p + off);
    off += b->metrics_size;
    free(b);
    return lev_state_save(s->st, p + off, size - off, err, err_size);
}

int lev_session_load(LevSession *s, const void *buf, size_t size, char *err, size_t err_size)
{
    SessionBlob *b = malloc(sizeof *b);
    if (!b) {
        snprintf(err, err_size, "levitator: out of memory");
        return -1;
    }
    int rc = -1;
    const unsigned char *p = buf;
    if (size < sizeof *b) {
        snprintf(err, err_size, "%s: not a saved session state (%zu bytes)", s->m.source, size);
        goto out;
    }
    memcpy(b, buf, sizeof *b);
    if (b->magic != SESSION_MAGIC || b->version != 2 || b->size != size ||
        b->metrics_size > size - sizeof *b) {
        snprintf(err, err_size, "%s: not a saved session state of this version of levitator",
                 s->m.source);
        goto out;
    }
    /* a failed session has no state to load into: make a fresh one first */
    if (!s->st && fresh_state(s, err, err_size) != 0) {
        release(s);
        goto out;
    }
    if (b->scene != scene_print(&s->m) || b->metrics_size != metrics_size(s)) {
        snprintf(err, err_size, "%s: the saved state belongs to another scene", s->m.source);
        goto out;
    }
    size_t off = sizeof *b + b->metrics_size;
    /* the simulator's part first: it checks the most, and leaves the state as
     * it was when it refuses */
    if (lev_state_load(s->st, p + off, size - off, err, err_size) != 0)
        goto out;
    if (b->metrics_size)
        levc_metrics_state_load(s->metrics, p + sizeof *b, b->metrics_size);
    s->m.seed = b->seed;
    s->m.init = b->init;
    s->hold = b->hold;
    s->v_applied = b->v_applied;
    s->t_asked = b->t_asked;
    s->v_scene = b->v_scene;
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

int lev_session_render(LevSession *s, const uint8_t **rgba, int *w, int *h)
{
    if (!s->st) {
        snprintf(s->err, sizeof s->err, "%s: the simulation failed; reset it first", s->m.source);
        return -1;
    }
    if (!s->renderer) {
        s->hist = calloc(1, sizeof *s->hist);
        s->frame = calloc(1, sizeof *s->frame);
        if (!s->hist || !s->frame) {
            snprintf(s->err, sizeof s->err, "levitator: out of memory");
            return -1;
        }
        s->renderer = levr_create_gl(&s->m.render, NULL, s->err, sizeof s->err);
        if (!s->renderer)
            return -1;
        levr_history_init(s->hist, s->m.render.chart.window > 0 ? s->m.render.chart.window
                                                                : LEV_HISTORY_WINDOW);
    }
    LevSample smp;
    lev_sample(&s->m, s->st, &smp);
    if (s->hist->n == 0 || s->hist->t[s->hist->head] != smp.t)
        levr_history_push_sample(s->hist, &smp);
    levr_frame_fill(&s->m, &smp, s->frame);
    levr_history_fill(s->hist, s->frame);
    if (levr_draw(s->renderer, s->frame) != 0) {
        snprintf(s->err, sizeof s->err, "%s", levr_last_error(s->renderer));
        return -1;
    }
    *rgba = levr_pixels(s->renderer, w, h);
    return 0;
}
