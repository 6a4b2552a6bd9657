/* One FMU instance over the simulator (fmu_inst.h). */
#include "fmu/fmu_inst.h"

#include "levitator/scene.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const levf_log_categories[4] = {"logStatusError", "logStatusWarning", "logEvents",
                                            "logCalls"};
const char *const levf_log_descriptions[4] = {
    "errors: a bad parameter, a numerical blow-up, a call out of order",
    "warnings: a step that ends at the stop time",
    "instantiation, initialization, termination, resets",
    "every doStep"};

void levf_logf(LevfInst *in, int status, unsigned cat, const char *fmt, ...)
{
    if (!in->log || !(in->log_on & cat))
        return;
    char msg[1536];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    int k = 0;
    while (k < 3 && !(cat & (1u << k)))
        k++;
    in->log(in->env, in->name, status, levf_log_categories[k], msg);
}

/* log an error; LEVF_ERROR */
static int fail(LevfInst *in, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(LevfInst *in, const char *fmt, ...)
{
    char msg[1536];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    levf_logf(in, LEVF_ERROR, LEVF_LOG_ERROR, "%s", msg);
    return LEVF_ERROR;
}
#define FAIL fail

int levf_refuse(LevfInst *in, const char *what)
{
    return FAIL(in, "%s: not supported by this FMU (levitator, Co-Simulation)", what);
}

int levf_uri_path(const char *uri, char *buf, size_t size)
{
    const char *p;
    if (!strncmp(uri, "file://localhost/", 17))
        p = uri + 16;
    else if (!strncmp(uri, "file:///", 8))
        p = uri + 7;
    else if (!strncmp(uri, "file:/", 6))
        p = uri + 5;
    else
        return -1;
    size_t n = 0;
    for (; *p && n + 1 < size; p++) {
        unsigned x;
        if (p[0] == '%' && p[1] && p[2] && sscanf(p + 1, "%2x", &x) == 1) {
            buf[n++] = (char)x;
            p += 2;
        } else {
            buf[n++] = *p;
        }
    }
    buf[n] = '\0';
    return 0;
}

/* ---- the scene ------------------------------------------------------------ */

/* A YAML single-quoted scalar of s (quotes doubled). */
static char *yaml_quote(const char *key, const char *dir, const char *file)
{
    size_t n = strlen(key) + 2 * (strlen(dir) + strlen(file)) + 8;
    char *o = malloc(n), *w = o;
    if (!o)
        return NULL;
    w += sprintf(w, "%s='", key);
    for (int part = 0; part < 2; part++)
        for (const char *c = part ? file : dir; *c; c++) {
            if (*c == '\'')
                *w++ = '\'';
            *w++ = *c;
        }
    strcpy(w, "'");
    return o;
}

/* resources/levitator-fmu.txt: "scene NAME" and "file KEY NAME" lines
 * (src/cli/cli_fmu.c writes it). */
static int read_manifest(LevfInst *in)
{
    char path[4200];
    snprintf(path, sizeof path, "%slevitator-fmu.txt", in->res);
    FILE *f = fopen(path, "r");
    if (!f)
        return FAIL(in, "%s: cannot open the FMU's manifest (resources/levitator-fmu.txt): is "
                        "the resource location right?", path);
    char line[4200];
    in->scene[0] = '\0';
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        char key[128], name[4096];
        if (!strncmp(line, "scene ", 6)) {
            snprintf(in->scene, sizeof in->scene, "%s%s", in->res, line + 6);
        } else if (sscanf(line, "file %127s %4095[^\n]", key, name) == 2 &&
                   in->n_base_sets < (int)(sizeof in->base_sets / sizeof in->base_sets[0])) {
            char *s = yaml_quote(key, in->res, name);
            if (!s) {
                fclose(f);
                return FAIL(in, "out of memory");
            }
            in->base_sets[in->n_base_sets++] = s;
        }
    }
    fclose(f);
    if (!in->scene[0])
        return FAIL(in, "%s: no \"scene\" line", path);
    return LEVF_OK;
}

/* (Re)load the model with the parameters set so far. */
static int load_model(LevfInst *in)
{
    const char *sets[LEVF_MAX_VARS + 4];
    char buf[LEVF_MAX_VARS][96];
    int n = 0;
    for (int k = 0; k < in->n_base_sets; k++)
        sets[n++] = in->base_sets[k];
    for (int k = 0; k < in->n_vars; k++)
        if (in->par_set[k]) {
            snprintf(buf[k], sizeof buf[k], "%s=%.17g", in->vars[k].name, in->par[k]);
            sets[n++] = buf[k];
        }
    if (in->have_model)
        lev_model_free(&in->m);
    in->have_model = false;
    char err[1024];
    if (levs_scene_load(in->scene, sets, n, &in->m, err, sizeof err) != 0)
        return FAIL(in, "%s", err);
    in->have_model = true;
    return LEVF_OK;
}

static int hold_command(void *ctx, const LevModel *m, double t, const double truth[4],
                        double v_prev, double *v_cmd, char *err, size_t err_size)
{
    (void)m, (void)t, (void)truth, (void)v_prev, (void)err, (void)err_size;
    *v_cmd = *(const double *)ctx;
    return 0;
}

static size_t hold_size(const void *ctx)
{
    (void)ctx;
    return 0;
}
static void hold_save(const void *ctx, void *buf) { (void)ctx, (void)buf; }
static int hold_load(void *ctx, const void *buf, size_t size)
{
    (void)ctx, (void)buf;
    return size == 0 ? 0 : -1;
}
static const LevSimControllerState HOLD_STATE = {hold_size, hold_save, hold_load};

/* The setpoint input as the controller's schedule: one height from t = 0. */
static void apply_setpoint(LevfInst *in)
{
    if (in->closed && in->m.input.n_setpoints > 0) {
        in->m.input.setpoints[0].t = 0.0;
        in->m.input.setpoints[0].value = in->run.u_sp;
        in->m.input.n_setpoints = 1;
        in->m.input.setpoint_ramp = false;
    }
}

/* A fresh state at simulation time 0 from the current model. */
static int make_state(LevfInst *in)
{
    lev_state_destroy(in->st);
    in->st = NULL;
    if (in->dirty || !in->have_model) {
        if (load_model(in) != LEVF_OK)
            return LEVF_ERROR;
        in->dirty = false;
    }
    in->closed = levf_closed_loop(&in->m);
    apply_setpoint(in);
    char err[1024];
    if (in->closed) {
        in->st = lev_state_create(&in->m, err, sizeof err);
    } else {
        const LevSimController c = {&in->run.u_volt, hold_command, NULL, NULL};
        in->st = lev_sim_create(&in->m, &c, err, sizeof err);
        if (in->st)   /* the held voltage is the instance's: nothing of its own to save */
            lev_sim_set_controller_state(in->st, &HOLD_STATE);
    }
    if (!in->st)
        return FAIL(in, "%s", err);
    lev_sim_set_force(in->st, in->run.u_force);
    in->run.v_applied = 0.0;
    in->run.sat_v = in->run.sat_i = false;
    return LEVF_OK;
}

LevfInst *levf_new(const char *name, int fmi, const char *token, const char *res, LevfLogger log,
                   void *env, bool log_on)
{
    LevfInst *in = calloc(1, sizeof *in);
    if (!in)
        return NULL;
    snprintf(in->name, sizeof in->name, "%s", name ? name : "levitator");
    in->fmi = fmi;
    in->log = log;
    in->env = env;
    in->log_on = LEVF_LOG_ERROR | LEVF_LOG_WARNING | (log_on ? LEVF_LOG_ALL : 0u);
    if (!res || !*res) {
        FAIL(in, "no resource location given: the FMU needs its resources/ folder");
        levf_free(in);
        return NULL;
    }
    size_t len = strlen(res);
    snprintf(in->res, sizeof in->res, "%s%s", res, res[len - 1] == '/' ? "" : "/");
    if (read_manifest(in) != LEVF_OK || load_model(in) != LEVF_OK) {
        levf_free(in);
        return NULL;
    }
    in->n_vars = levf_vars(&in->m, fmi, in->vars);
    char guid[64];
    levf_guid(in->vars, in->n_vars, fmi, guid, sizeof guid);
    if (!token || strcmp(token, guid) != 0) {
        FAIL(in, "%s \"%s\" does not match this binary's %s (modelDescription.xml and "
                 "binary from different builds or scenes: pack the FMU again)",
             fmi == 2 ? "GUID" : "instantiationToken", token ? token : "(null)", guid);
        levf_free(in);
        return NULL;
    }
    for (int k = 0; k < in->n_vars; k++)
        in->par[k] = in->vars[k].start;
    in->run.u_sp = in->vars[fmi == 3 ? 2 : 1].start;   /* the setpoint's start: the scene's first */
    in->run.phase = LEVF_INSTANTIATED;
    levf_logf(in, LEVF_OK, LEVF_LOG_EVENTS, "instantiated from %s (FMI %d, %d variables)", in->scene,
              fmi, in->n_vars);
    return in;
}

void levf_free(LevfInst *in)
{
    if (!in)
        return;
    lev_state_destroy(in->st);
    if (in->have_model)
        lev_model_free(&in->m);
    for (int k = 0; k < in->n_base_sets; k++)
        free(in->base_sets[k]);
    free(in);
}

int levf_set_debug_logging(LevfInst *in, bool on, size_t n, const char *const cats[])
{
    unsigned bits = 0;
    for (size_t i = 0; i < n; i++) {
        int k = 0;
        while (k < 4 && strcmp(cats[i], levf_log_categories[k]) != 0)
            k++;
        if (k == 4)
            return FAIL(in, "setDebugLogging: unknown log category \"%s\" (logStatusError, "
                            "logStatusWarning, logEvents, logCalls)", cats[i]);
        bits |= 1u << k;
    }
    if (n == 0)
        bits = LEVF_LOG_ALL;
    in->log_on = LEVF_LOG_ERROR | LEVF_LOG_WARNING | (on ? bits : 0u);
    return LEVF_OK;
}

int levf_setup(LevfInst *in, double t0, bool stop_defined, double t_stop)
{
    if (in->run.phase != LEVF_INSTANTIATED)
        return FAIL(in, "setupExperiment: only after instantiation");
    if (!isfinite(t0) || (stop_defined && !(t_stop >= t0)))
        return FAIL(in, "setupExperiment: start time %g s, stop time %g s: the stop time must "
                        "not be before the start", t0, t_stop);
    in->t0 = in->run.t = t0;
    in->stop_defined = stop_defined;
    in->t_stop = t_stop;
    return LEVF_OK;
}

int levf_enter_init(LevfInst *in)
{
    if (in->run.phase != LEVF_INSTANTIATED)
        return FAIL(in, "enterInitializationMode: only after instantiation");
    in->run.phase = LEVF_INIT;
    return LEVF_OK;
}

int levf_exit_init(LevfInst *in)
{
    if (in->run.phase != LEVF_INIT)
        return FAIL(in, "exitInitializationMode: not in initialization mode");
    if (make_state(in) != LEVF_OK) {
        in->run.phase = LEVF_FAILED;
        return LEVF_ERROR;
    }
    in->run.phase = LEVF_STEPPING;
    levf_logf(in, LEVF_OK, LEVF_LOG_EVENTS, "initialized at t = %g s (%s, dt = %g s)", in->t0,
              in->closed ? "the scene's controller, setpoint input" : "voltage input", in->m.dt);
    return LEVF_OK;
}

int levf_terminate(LevfInst *in)
{
    in->run.phase = LEVF_TERMINATED;
    levf_logf(in, LEVF_OK, LEVF_LOG_EVENTS, "terminated at t = %g s", in->run.t);
    return LEVF_OK;
}

int levf_reset(LevfInst *in)
{
    lev_state_destroy(in->st);
    in->st = NULL;
    for (int k = 0; k < in->n_vars; k++) {
        in->par[k] = in->vars[k].start;
        in->par_set[k] = false;
    }
    in->dirty = true;
    in->run.u_volt = in->run.u_force = 0.0;
    in->run.u_sp = in->vars[in->fmi == 3 ? 2 : 1].start;
    in->t0 = in->run.t = 0.0;
    in->stop_defined = false;
    in->run.phase = LEVF_INSTANTIATED;
    levf_logf(in, LEVF_OK, LEVF_LOG_EVENTS, "reset");
    return LEVF_OK;
}

/* ---- values ----------------------------------------------------------------- */

static int var_index(const LevfInst *in, unsigned vr)
{
    for (int k = 0; k < in->n_vars; k++)
        if (in->vars[k].vr == vr)
            return k;
    return -1;
}

/* The outputs need a state: in initialization mode, the one at the start. */
static int need_state(LevfInst *in)
{
    if (in->st && !in->dirty)
        return LEVF_OK;
    if (in->run.phase == LEVF_INSTANTIATED || in->run.phase == LEVF_INIT)
        return make_state(in);
    return FAIL(in, "no simulation state (it failed: reset the FMU)");
}

int levf_get_real(LevfInst *in, const unsigned vr[], size_t n, double out[])
{
    LevSample smp;
    bool sampled = false;
    for (size_t i = 0; i < n; i++) {
        int k = var_index(in, vr[i]);
        if (k < 0 || in->vars[k].boolean)
            return FAIL(in, "getReal: no Real variable has value reference %u", vr[i]);
        const LevfVar *v = &in->vars[k];
        if (v->causality == LEVF_PARAMETER) {
            out[i] = in->par[k];
            continue;
        }
        if (v->vr == LEVF_VR_TIME) {
            out[i] = in->run.t;
            continue;
        }
        if (v->causality == LEVF_INPUT) {
            out[i] = v->vr == LEVF_VR_VOLTAGE ? in->run.u_volt : v->vr == LEVF_VR_SETPOINT ? in->run.u_sp
                                                                                       : in->run.u_force;
            continue;
        }
        if (!sampled) {
            if (need_state(in) != LEVF_OK)
                return LEVF_ERROR;
            lev_sample(&in->m, in->st, &smp);
            sampled = true;
        }
        switch (v->vr - LEVF_VR_OUT) {
        case LEVF_OUT_Y: out[i] = smp.y; break;
        case LEVF_OUT_VY: out[i] = smp.vy; break;
        case LEVF_OUT_X: out[i] = smp.pos[0]; break;
        case LEVF_OUT_Z: out[i] = smp.pos[2]; break;
        case LEVF_OUT_OMEGA: out[i] = smp.omega; break;
        case LEVF_OUT_CURRENT: out[i] = smp.i_a; break;
        case LEVF_OUT_VOLTAGE: out[i] = in->run.v_applied; break;
        case LEVF_OUT_PENETRATION:
            out[i] = fmax(smp.depth[0], fmax(smp.depth[1], smp.depth[2]));
            break;
        default: return FAIL(in, "getReal: value reference %u is not Real", vr[i]);
        }
    }
    return LEVF_OK;
}

int levf_get_bool(LevfInst *in, const unsigned vr[], size_t n, bool out[])
{
    LevSample smp;
    bool sampled = false;
    for (size_t i = 0; i < n; i++) {
        int k = var_index(in, vr[i]);
        if (k < 0 || !in->vars[k].boolean)
            return FAIL(in, "getBoolean: no Boolean variable has value reference %u", vr[i]);
        if (!sampled) {
            if (need_state(in) != LEVF_OK)
                return LEVF_ERROR;
            lev_sample(&in->m, in->st, &smp);
            sampled = true;
        }
        switch (vr[i] - LEVF_VR_OUT) {
        case LEVF_OUT_GRILLE: out[i] = smp.contacts & LEV_CONTACT_GRILLE; break;
        case LEVF_OUT_WALL: out[i] = smp.contacts & LEV_CONTACT_WALL; break;
        case LEVF_OUT_CAP: out[i] = smp.contacts & LEV_CONTACT_CAP; break;
        case LEVF_OUT_SAT_V: out[i] = in->run.sat_v; break;
        case LEVF_OUT_SAT_I: out[i] = in->run.sat_i; break;
        default: return FAIL(in, "getBoolean: value reference %u is not Boolean", vr[i]);
        }
    }
    return LEVF_OK;
}

int levf_set_real(LevfInst *in, const unsigned vr[], size_t n, const double v[])
{
    for (size_t i = 0; i < n; i++) {
        int k = var_index(in, vr[i]);
        if (k < 0 || in->vars[k].boolean ||
            (in->vars[k].causality != LEVF_INPUT && in->vars[k].causality != LEVF_PARAMETER))
            return FAIL(in, "setReal: value reference %u is no Real input or parameter", vr[i]);
        const LevfVar *var = &in->vars[k];
        if (!isfinite(v[i]))
            return FAIL(in, "setReal: %s: %g is not a finite number", var->name, v[i]);
        if (var->causality == LEVF_PARAMETER) {
            if (in->run.phase != LEVF_INSTANTIATED && in->run.phase != LEVF_INIT)
                return FAIL(in, "setReal: %s: a fixed parameter, set only before "
                                "exitInitializationMode", var->name);
            in->par[k] = v[i];
            in->par_set[k] = true;
            in->dirty = true;
            continue;
        }
        if (var->vr == LEVF_VR_VOLTAGE)
            in->run.u_volt = v[i];
        else if (var->vr == LEVF_VR_FORCE) {
            in->run.u_force = v[i];
            if (in->st)
                lev_sim_set_force(in->st, v[i]);
        } else {
            in->run.u_sp = v[i];
            if (in->st && !in->dirty)
                apply_setpoint(in);
        }
    }
    return LEVF_OK;
}

/* ---- stepping --------------------------------------------------------------- */

/* One internal step of h (dt: a full one), the voltage and saturation over it kept. */
static int internal_step(LevfInst *in, double h)
{
    LevSample smp;
    lev_sample(&in->m, in->st, &smp);   /* smp.v: the voltage the step will apply */
    in->run.v_applied = smp.v;
    in->run.sat_v = smp.sat_voltage;
    in->run.sat_i = smp.sat_current;
    int rc = h >= in->m.dt ? lev_step(&in->m, in->st, in->err, sizeof in->err)
                           : lev_step_h(&in->m, in->st, h, in->err, sizeof in->err);
    return rc;
}

int levf_do_step(LevfInst *in, double tc, double h, bool *terminated, double *last)
{
    *terminated = false;
    *last = in->run.t;
    if (in->run.phase != LEVF_STEPPING)
        return FAIL(in, "doStep: %s", in->run.phase == LEVF_TERMINATED ? "the FMU has terminated"
                                    : in->run.phase == LEVF_FAILED   ? "the simulation failed: reset it"
                                                                 : "initialize first");
    const double dt = in->m.dt;
    /* s: the rounding of the importer's time arithmetic (t += h a million
     * times over drifts by ~1e-10 dt): a remainder below it is no step */
    const double tol = 1e-6 * dt;
    if (!(h >= 0.0) || !isfinite(tc) || fabs(tc - in->run.t) > tol)
        return FAIL(in, "doStep: communication point %.17g s, step %g s: the FMU is at %.17g s "
                        "(steps must follow on, h >= 0)", tc, h, in->run.t);
    double end = tc + h;
    bool stop = false;
    if (in->stop_defined && end > in->t_stop + tol) {
        end = in->t_stop;
        stop = true;
    }
    if (!in->closed) {   /* the held voltage for the step that starts now (cf. lev_session_step) */
        if (lev_sim_recommand(&in->m, in->st, in->err, sizeof in->err) != 0)
            goto failed;
    }
    lev_sim_set_force(in->st, in->run.u_force);
    const double target = end - in->t0;   /* s, simulation time */
    while (lev_time(in->st) + dt <= target + tol)
        if (internal_step(in, dt) != 0)
            goto failed;
    double rest = target - lev_time(in->st);
    if (rest > tol && internal_step(in, rest) != 0)
        goto failed;
    in->run.t = end;
    *last = end;
    if (in->log_on & LEVF_LOG_CALLS) {
        LevSample smp;
        lev_sample(&in->m, in->st, &smp);
        levf_logf(in, LEVF_OK, LEVF_LOG_CALLS, "doStep %.9g s + %g s: y = %.9g m", tc, h, smp.y);
    }
    if (stop) {
        *terminated = true;
        in->run.phase = LEVF_TERMINATED;
        levf_logf(in, LEVF_WARNING, LEVF_LOG_WARNING, "doStep: the stop time %g s is reached "
                  "(the step to %g s ends there)", in->t_stop, tc + h);
        return LEVF_DISCARD;
    }
    return LEVF_OK;
failed:
    in->run.phase = LEVF_FAILED;
    *last = in->t0 + lev_time(in->st);
    lev_state_destroy(in->st);
    in->st = NULL;
    return FAIL(in, "doStep at %g s: %s", tc, in->err);
}

/* ---- the FMU state ----------------------------------------------------------- */

/* What the instance adds to the simulator's saved state (lev_state_save):
 * its LevfRun as it is.  The magic changes with the layout. */
#define SAVED_MAGIC "levfmu2"
typedef struct SavedHead {
    char magic[8];                /* SAVED_MAGIC */
    LevfRun run;
    size_t sim_size;              /* bytes of lev_state_save that follow */
} SavedHead;

int levf_state_get(LevfInst *in, LevfSaved **io)
{
    if (!in->st || in->dirty)
        return FAIL(in, "getFMUState: no simulation state yet (after exitInitializationMode)");
    size_t ns = lev_state_size(in->st), total = sizeof(SavedHead) + ns;
    const bool fresh = *io == NULL;   /* ours to free again on failure */
    LevfSaved *s = *io;
    if (!s || s->size != total) {
        LevfSaved *n = realloc(s, sizeof *s + total);
        if (!n)
            return FAIL(in, "getFMUState: out of memory");
        s = n;
        s->size = total;
        *io = s;
    }
    SavedHead h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, SAVED_MAGIC, 8);
    memcpy(&h.run, &in->run, sizeof h.run);
    h.sim_size = ns;
    memcpy(s->data, &h, sizeof h);
    char err[512];
    if (lev_state_save(in->st, s->data + sizeof h, ns, err, sizeof err) != 0) {
        if (fresh) {
            free(s);
            *io = NULL;
        }
        return FAIL(in, "getFMUState: %s", err);
    }
    return LEVF_OK;
}

int levf_state_set(LevfInst *in, const LevfSaved *s)
{
    SavedHead h;
    if (!s || s->size < sizeof h)
        return FAIL(in, "setFMUState: not a state of this FMU");
    memcpy(&h, s->data, sizeof h);
    if (memcmp(h.magic, SAVED_MAGIC, 8) || h.sim_size != s->size - sizeof h)
        return FAIL(in, "setFMUState: not a state of this FMU");
    if ((!in->st || in->dirty) && make_state(in) != LEVF_OK)
        return LEVF_ERROR;
    char err[512];
    if (lev_state_load(in->st, s->data + sizeof h, h.sim_size, err, sizeof err) != 0)
        return FAIL(in, "setFMUState: %s", err);
    memcpy(&in->run, &h.run, sizeof in->run);
    apply_setpoint(in);
    lev_sim_set_force(in->st, in->run.u_force);
    return LEVF_OK;
}

int levf_state_deserialize(LevfInst *in, const void *bytes, size_t size, LevfSaved **out)
{
    SavedHead h;
    if (size < sizeof h)
        return FAIL(in, "deserializeFMUState: %zu bytes: too short for a state of this FMU", size);
    memcpy(&h, bytes, sizeof h);
    if (memcmp(h.magic, SAVED_MAGIC, 8) || h.sim_size != size - sizeof h)
        return FAIL(in, "deserializeFMUState: not a state of this FMU (another build or FMU)");
    LevfSaved *s = malloc(sizeof *s + size);
    if (!s)
        return FAIL(in, "deserializeFMUState: out of memory");
    s->size = size;
    memcpy(s->data, bytes, size);
    *out = s;
    return LEVF_OK;
}
