/* levitator — fitting a scene to measured logs (see fit.h). */
#include "fit/fit.h"

#include "batch/batch_pool.h"
#include "core/core_gsl.h"
#include "levitator/scene.h"
#include "util/util_clock.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_vector.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parameters: theta (what GSL moves) <-> p (the physical value) -------- */

/* MINUIT's transform, p = lo + (hi - lo) (1 + sin theta) / 2, or
 * p = start + scale theta.  A step that overshoots a bound comes back inside
 * (sin is periodic) instead of sinking into the flat tail of a logistic. */
static double to_p(const LevFitParam *q, double th)
{
    if (q->bounded)
        return q->lo + 0.5 * (q->hi - q->lo) * (1.0 + sin(th));
    return q->start + q->scale * th;
}

/* dp/dtheta */
static double dp_dth(const LevFitParam *q, double th)
{
    if (q->bounded)
        return 0.5 * (q->hi - q->lo) * cos(th);
    return q->scale;
}

static double to_th(const LevFitParam *q, double p)
{
    if (q->bounded) {
        double f = 2.0 * (p - q->lo) / (q->hi - q->lo) - 1.0;
        f = f < -1.0 ? -1.0 : f > 1.0 ? 1.0 : f;
        return asin(f);
    }
    return (p - q->start) / q->scale;
}

static LevFitTerms terms_of(const LevFitSpec *s, const double *p)
{
    LevFitTerms t = s->terms;
    for (int i = 0; i < s->n_par; i++) {
        switch (s->par[i].kind) {
        case LEV_FIT_U_OFFSET: t.u_offset = p[i]; break;
        case LEV_FIT_U_GAIN:   t.u_gain = p[i]; break;
        case LEV_FIT_Y_OFFSET: t.y_offset = p[i]; break;
        case LEV_FIT_DELAY:    t.delay = p[i]; break;
        case LEV_FIT_SCENE:    break;
        }
    }
    return t;
}

double lev_fit_measured(const LevFitSpec *s, const double *p, int li, int k)
{
    return s->logs[li]->y[k] + terms_of(s, p).y_offset;
}

/* ---- one simulation ------------------------------------------------------- */

/* The input of the log for the steps of dt: the held samples v_k on
 * [t_k + d, t_{k+1} + d) (v_0 before), averaged over each step [n dt, (n+1) dt),
 * so that a delay that is not a whole number of steps acts continuously. */
static LevPair *step_input(const LevLog *log, double v_max, double u_off, double u_gain, double d,
                           double dt, long steps, int *n_out)
{
    *n_out = 0;
    LevPair *s = malloc(sizeof *s * (size_t)(steps + 1));
    if (!s)
        return NULL;
    int k = 0;   /* the sample in effect at time t: the last with t_k + d <= t */
    for (long n = 0; n <= steps; n++) {
        double a = (double)n * dt, b = a + dt, t = a, acc = 0.0;
        while (t < b) {
            while (k + 1 < log->n && log->t[k + 1] + d <= t)
                k++;
            double next = k + 1 < log->n ? log->t[k + 1] + d : INFINITY;
            if (next <= t)
                next = b;
            double end = next < b ? next : b;
            double v = levs_log_volts(log->u_unit, v_max, log->u[k], log->u_offset + u_off,
                                      log->u_gain * u_gain);
            acc += v * (end - t);
            t = end;
        }
        /* a held value needs one sample where it starts (fewer to search) */
        if (*n_out == 0 || s[*n_out - 1].value != acc / dt)
            s[(*n_out)++] = (LevPair){a, acc / dt};
    }
    return s;
}

static int load_model(const LevFitSpec *s, const double *p, LevModel *m, char *err, size_t err_size)
{
    int n_ov = s->n_fixed + s->n_par;
    char (*buf)[160] = malloc(sizeof *buf * (size_t)(n_ov > 0 ? n_ov : 1));
    const char **ov = malloc(sizeof *ov * (size_t)(n_ov > 0 ? n_ov : 1));
    if (!buf || !ov) {
        free(buf);
        free(ov);
        snprintf(err, err_size, "fit: out of memory");
        return -1;
    }
    int n = 0;
    for (int i = 0; i < s->n_fixed; i++)
        ov[n++] = s->fixed[i];
    for (int i = 0; i < s->n_par; i++)
        if (s->par[i].kind == LEV_FIT_SCENE) {
            snprintf(buf[i], sizeof buf[i], "%s=%.17g", s->par[i].key, p[i]);
            ov[n++] = buf[i];
        }
    int rc = levs_scene_load(s->scene, ov, n, m, err, err_size);
    free(buf);
    free(ov);
    return rc;
}

static bool fits_initial_y(const LevFitSpec *s)
{
    for (int i = 0; i < s->n_par; i++)
        if (!strcmp(s->par[i].key, "initial.y"))
            return true;
    for (int i = 0; i < s->n_fixed; i++)
        if (!strncmp(s->fixed[i], "initial.y=", 10))
            return true;
    return false;
}

/* Run model m (its input replaced by log li's) on plant; yhat at the log's instants. */
static int run_log(const LevFitSpec *s, LevModel *m, const LevFitTerms *tm, int li,
                   LevPlantKind plant, double *yhat, char *err, size_t err_size)
{
    const LevLog *log = s->logs[li];
    const double dt = m->dt;
    m->duration = log->t[log->n - 1];
    long steps = lev_run_steps(m);
    if ((double)steps * dt < m->duration - 1e-9 * dt)
        steps++;
    m->duration = (double)steps * dt;
    int n_in;
    LevPair *in = step_input(log, m->p.v_max, tm->u_offset, tm->u_gain, log->delay + tm->delay, dt,
                             steps, &n_in);
    if (!in) {
        snprintf(err, err_size, "fit: out of memory");
        return -1;
    }
    free(m->input.samples);
    m->input.type = LEV_INPUT_CSV;
    m->input.linear = false;
    m->input.samples = in;
    m->input.n_samples = n_in;
    if (!fits_initial_y(s) && log->y) {
        double y0 = log->y[0] + tm->y_offset, top = lev_travel_top(&m->p);
        m->init.y = y0 < 0.0 ? 0.0 : y0 > top ? top : y0;
    }
    LevPlant pl;
    if (lev_plant_create(m, plant, &pl, err, err_size) != 0)
        return -1;
    /* y at each log instant t_k: the step sample at n dt = t_k, or linear
     * between the samples at n dt < t_k < (n + 1) dt; the plant is sampled
     * only at those steps */
    int k = 0, rc = 0;
    long n = 0, n_y = -1;             /* steps done; the step of y_n (-1: none yet) */
    double y_n = 0.0, y_prev = NAN;   /* m, y at step n_y and at n_y - 1 (NaN: not sampled) */
    LevSample smp;
    while (k < log->n) {
        double tk = log->t[k];
        long nk = (long)floor(tk / dt + 1e-9);          /* nk dt <= t_k */
        double f = tk / dt - (double)nk;
        bool between = f > 1e-9;                         /* nk dt < t_k < (nk + 1) dt */
        long need = between ? nk + 1 : nk;
        if (n >= nk && n_y != n) {                       /* this step's sample, not taken yet */
            pl.sample(m, pl.ctx, &smp);
            y_prev = n_y == n - 1 ? y_n : NAN;
            y_n = smp.y;
            n_y = n;
        }
        while (n < need) {
            if (pl.step(m, pl.ctx, err, err_size) != 0) {
                rc = -1;
                break;
            }
            n++;
            if (n >= nk) {
                pl.sample(m, pl.ctx, &smp);
                y_prev = n_y == n - 1 ? y_n : NAN;
                y_n = smp.y;
                n_y = n;
            }
        }
        if (rc)
            break;
        /* n == need here, or past it when two instants share a step (a log
         * faster than dt: the nearest sample taken) */
        if (between && n == need && isfinite(y_prev))
            yhat[k] = (1.0 - f) * y_prev + f * y_n;
        else
            yhat[k] = y_n;
        k++;
    }
    lev_plant_destroy(&pl);
    return rc;
}

int lev_fit_simulate(const LevFitSpec *s, const double *p, int li, LevPlantKind plant,
                     double *yhat, char *err, size_t err_size)
{
    LevModel m;
    if (load_model(s, p, &m, err, err_size) != 0)
        return -1;
    LevFitTerms tm = terms_of(s, p);
    int rc = run_log(s, &m, &tm, li, plant, yhat, err, err_size);
    lev_model_free(&m);
    return rc;
}

double lev_fit_percent(const double *y, const double *yhat, int n)
{
    double mean = 0.0;
    for (int k = 0; k < n; k++)
        mean += y[k] / n;
    double e = 0.0, d = 0.0;
    for (int k = 0; k < n; k++) {
        e += (y[k] - yhat[k]) * (y[k] - yhat[k]);
        d += (y[k] - mean) * (y[k] - mean);
    }
    return d > 0.0 ? 100.0 * (1.0 - sqrt(e) / sqrt(d)) : NAN;
}

double lev_fit_rmse_mm(const double *y, const double *yhat, int n)
{
    double e = 0.0;
    for (int k = 0; k < n; k++)
        e += (y[k] - yhat[k]) * (y[k] - yhat[k]);
    return 1e3 * sqrt(e / n);
}

/* ---- residuals ------------------------------------------------------------ */

typedef struct Problem {
    LevFitSpec *s;
    int n_res;
    long evals;
    int jobs;
    /* the Jacobian's columns in the workers */
    const double *th_base;
    double h_col[64];
} Problem;

/* The residual yhat - y over every log at theta (n_res values); a run that
 * fails gives 1 m at each of its rows, a cost the trust region steps away from. */
static void residuals(Problem *pr, const double *th, double *r)
{
    LevFitSpec *s = pr->s;
    double p[64];
    for (int i = 0; i < s->n_par; i++)
        p[i] = to_p(&s->par[i], th[i]);
    char err[1024];
    LevModel m;
    bool loaded = load_model(s, p, &m, err, sizeof err) == 0;
    LevFitTerms tm = terms_of(s, p);
    int off = 0;
    for (int li = 0; li < s->n_logs; li++) {
        const LevLog *log = s->logs[li];
        bool ok = loaded && run_log(s, &m, &tm, li, s->plant, r + off, err, sizeof err) == 0;
        for (int k = 0; k < log->n; k++)
            r[off + k] = ok && isfinite(r[off + k]) ? r[off + k] - (log->y[k] + tm.y_offset) : 1.0;
        off += log->n;
        pr->evals++;
    }
    if (loaded)
        lev_model_free(&m);
}

static double col_step(double th) { return 1e-5 * (fabs(th) > 1.0 ? fabs(th) : 1.0); }

typedef struct ColDone {
    Problem *pr;
    gsl_matrix *J;
    const double *f0;
    int failed;
} ColDone;

static int col_work(void *ctx, long k, char **payload, size_t *len)
{
    Problem *pr = ((ColDone *)ctx)->pr;
    int np = pr->s->n_par;
    double th[64];
    memcpy(th, pr->th_base, sizeof(double) * (size_t)np);
    th[k] += pr->h_col[k];
    double *r = malloc(sizeof *r * (size_t)pr->n_res);
    if (!r)
        return 1;
    residuals(pr, th, r);
    *payload = (char *)r;
    *len = sizeof *r * (size_t)pr->n_res;
    return 0;
}

static void col_done(void *ctx, long k, int exit, const char *payload, size_t len)
{
    ColDone *cd = ctx;
    if (exit != 0 || len != sizeof(double) * (size_t)cd->pr->n_res) {
        cd->failed = 1;
        return;
    }
    const double *r = (const double *)payload;
    for (int i = 0; i < cd->pr->n_res; i++)
        gsl_matrix_set(cd->J, (size_t)i, (size_t)k, (r[i] - cd->f0[i]) / cd->pr->h_col[k]);
}

/* Forward differences of whole simulations, the columns in parallel over
 * pr->jobs workers (the pool of src/batch) when there are more than one. */
static int jacobian(Problem *pr, const double *th, const double *f0, gsl_matrix *J)
{
    int np = pr->s->n_par;
    for (int j = 0; j < np; j++)
        pr->h_col[j] = col_step(th[j]);
    if (pr->jobs <= 1 || np == 1) {
        double *r = malloc(sizeof *r * (size_t)pr->n_res), t2[64];
        if (!r)
            return GSL_ENOMEM;
        for (int j = 0; j < np; j++) {
            memcpy(t2, th, sizeof(double) * (size_t)np);
            t2[j] += pr->h_col[j];
            residuals(pr, t2, r);
            for (int i = 0; i < pr->n_res; i++)
                gsl_matrix_set(J, (size_t)i, (size_t)j, (r[i] - f0[i]) / pr->h_col[j]);
        }
        free(r);
        return GSL_SUCCESS;
    }
    long cases[64];
    for (int j = 0; j < np; j++)
        cases[j] = j;
    pr->th_base = th;
    ColDone cd = {pr, J, f0, 0};
    LevPoolSpec ps = {cases, np, pr->jobs < np ? pr->jobs : np, true, col_work, col_done, &cd};
    int rc = lev_pool_run(&ps);
    pr->evals += (long)np * pr->s->n_logs;
    return rc == 0 && !cd.failed ? GSL_SUCCESS : GSL_EFAILED;
}

/* GSL asks for J at x right after f at x: keep that f. */
typedef struct Cache {
    Problem *pr;
    double x[64];
    double *f;
    bool have;
} Cache;

static int f_cached(const gsl_vector *x, void *params, gsl_vector *f)
{
    Cache *c = params;
    residuals(c->pr, x->data, f->data);
    memcpy(c->x, x->data, sizeof(double) * x->size);
    memcpy(c->f, f->data, sizeof(double) * f->size);
    c->have = true;
    return GSL_SUCCESS;
}

static int df_cached(const gsl_vector *x, void *params, gsl_matrix *J)
{
    Cache *c = params;
    if (!c->have || memcmp(c->x, x->data, sizeof(double) * x->size) != 0) {
        residuals(c->pr, x->data, c->f);
        memcpy(c->x, x->data, sizeof(double) * x->size);
        c->have = true;
    }
    return jacobian(c->pr, x->data, c->f, J);
}

/* One start from th0: th (the optimum), its cost, iterations, GSL's status. */
typedef struct StartOut {
    double th[64];
    double cost;
    int iterations;
    int status;
    long evals;
} StartOut;

static void one_start(Problem *pr, const double *th0, StartOut *o)
{
    int np = pr->s->n_par, nr = pr->n_res;
    memset(o, 0, sizeof *o);
    Cache c = {pr, {0}, malloc(sizeof(double) * (size_t)nr), false};
    gsl_multifit_nlinear_fdf fdf = {0};
    fdf.f = f_cached;
    fdf.df = df_cached;
    fdf.n = (size_t)nr;
    fdf.p = (size_t)np;
    fdf.params = &c;
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace *w =
        c.f ? gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, (size_t)nr, (size_t)np)
            : NULL;
    long ev0 = pr->evals;
    if (!w) {
        o->status = GSL_ENOMEM;
        o->cost = INFINITY;
        free(c.f);
        return;
    }
    gsl_vector_const_view x0 = gsl_vector_const_view_array(th0, (size_t)np);
    int info = 0;
    gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
    int max_iter = pr->s->max_iter > 0 ? pr->s->max_iter : 100;
    o->status = gsl_multifit_nlinear_driver((size_t)max_iter, 1e-8, 1e-8, 1e-10, NULL, NULL, &info, w);
    gsl_vector *x = gsl_multifit_nlinear_position(w);
    gsl_vector *f = gsl_multifit_nlinear_residual(w);
    memcpy(o->th, x->data, sizeof(double) * (size_t)np);
    double chisq;
    gsl_blas_ddot(f, f, &chisq);
    o->cost = isfinite(chisq) ? chisq : INFINITY;
    o->iterations = (int)gsl_multifit_nlinear_niter(w);
    o->evals = pr->evals - ev0;
    gsl_multifit_nlinear_free(w);
    free(c.f);
}

/* ---- starts in parallel --------------------------------------------------- */

typedef struct Starts {
    Problem *pr;
    const double *th0;   /* starts x n_par */
    StartOut *out;
} Starts;

static int start_work(void *ctx, long k, char **payload, size_t *len)
{
    Starts *st = ctx;
    StartOut *o = malloc(sizeof *o);
    if (!o)
        return 1;
    st->pr->jobs = 1;   /* one worker per start */
    one_start(st->pr, st->th0 + (size_t)k * (size_t)st->pr->s->n_par, o);
    *payload = (char *)o;
    *len = sizeof *o;
    return 0;
}

static void start_done(void *ctx, long k, int exit, const char *payload, size_t len)
{
    Starts *st = ctx;
    if (exit == 0 && len == sizeof(StartOut))
        memcpy(&st->out[k], payload, sizeof(StartOut));
    else
        st->out[k].cost = INFINITY;
}

/* ---- entry points --------------------------------------------------------- */

int lev_fit_prepare(LevFitSpec *s, char *err, size_t err_size)
{
    LevModel m;
    if (levs_scene_load(s->scene, s->fixed, s->n_fixed, &m, err, err_size) != 0)
        return -1;
    int rc = 0;
    for (int i = 0; i < s->n_par && rc == 0; i++) {
        LevFitParam *q = &s->par[i];
        double v = 0.0;
        switch (q->kind) {
        case LEV_FIT_SCENE:
            if (levs_key_number(&m, q->key, &v) != 0) {
                snprintf(err, err_size, "--fit %s: not a numeric scene key (see `levitator keys`) "
                         "nor log.u_offset, log.u_gain, log.y_offset, log.delay", q->key);
                rc = -1;
            }
            q->scale = fabs(v) > 0.0 ? fabs(v) : 1.0;
            break;
        case LEV_FIT_U_OFFSET: v = s->terms.u_offset; q->scale = 1.0; break;
        case LEV_FIT_U_GAIN:   v = s->terms.u_gain; q->scale = 1.0; break;
        case LEV_FIT_Y_OFFSET: v = s->terms.y_offset; q->scale = 1e-3; break;
        case LEV_FIT_DELAY:    v = s->terms.delay; q->scale = 0.01; break;
        }
        q->start = v;
        if (q->bounded) {
            /* strictly inside: on a bound the transform's slope is 0 and the
             * key could not move (a delay bounded by 0 starts at 1 % of the range) */
            double in = 0.01 * (q->hi - q->lo);
            q->start = v < q->lo + in ? q->lo + in : v > q->hi - in ? q->hi - in : v;
        }
    }
    lev_model_free(&m);
    return rc;
}

void lev_fit_result_free(LevFitResult *res)
{
    free(res->corr);
    memset(res, 0, sizeof *res);
}

/* The ns start points th0[k np + i] (in theta): the given starts first, then
 * uniform draws (seeded by s->seed: reproducible) inside the bounds (5 % off
 * them) or over one scale around the start.  0, or -1 out of memory. */
static int draw_starts(const LevFitSpec *s, int ns, int np, double *th0)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng)
        return -1;
    gsl_rng_set(rng, lev_seed32(s->seed, 2));
    for (int k = 0; k < ns; k++)
        for (int i = 0; i < np; i++) {
            const LevFitParam *q = &s->par[i];
            double p = q->start;
            if (k > 0) {
                double u = gsl_rng_uniform(rng);
                p = q->bounded ? q->lo + (q->hi - q->lo) * (0.05 + 0.9 * u)
                               : q->start + q->scale * (u - 0.5);
            }
            th0[(size_t)k * (size_t)np + (size_t)i] = to_th(q, p);
        }
    gsl_rng_free(rng);
    return 0;
}

/* Each start's local fit into out[k]: over the worker pool when there are
 * several starts and jobs, else one after the other.  0, or the pool's
 * status (128 + N interrupted, -1 no workers) with the message in err. */
static int run_starts(Problem *pr, const LevFitSpec *s, int ns, int np, double *th0,
                      StartOut *out, char *err, size_t err_size)
{
    if (ns > 1 && s->jobs > 1) {
        Starts st = {pr, th0, out};
        long *cases = malloc(sizeof *cases * (size_t)ns);
        for (int k = 0; cases && k < ns; k++)
            cases[k] = k;
        LevPoolSpec ps = {cases, ns, s->jobs < ns ? s->jobs : ns, true, start_work, start_done, &st};
        int rc = cases ? lev_pool_run(&ps) : -1;
        free(cases);
        if (rc != 0) {
            snprintf(err, err_size, rc > 0 ? "fit: interrupted" : "fit: cannot start the workers");
            return rc > 0 ? rc : -1;
        }
        for (int k = 0; k < ns; k++)
            pr->evals += out[k].evals;
    } else {
        for (int k = 0; k < ns; k++)
            one_start(pr, th0 + (size_t)k * (size_t)np, &out[k]);
    }
    return 0;
}

/* Standard errors and correlations at the optimum th (theta): J in the
 * physical values, scaled by the residual variance s^2 = cost / (N - p):
 * cov = s^2 (J^T J)^-1; a key pinned at a bound has none (NaN).  0, or -1
 * out of memory. */
static int standard_errors(Problem *pr, LevFitSpec *s, const double *th, LevFitResult *res,
                           char *err, size_t err_size)
{
    int np = s->n_par;
    /* standard errors: J in the physical values at the optimum, scaled by the
     * residual variance s^2 = cost / (N - p):  cov = s^2 (J^T J)^-1 */
    pr->jobs = s->jobs;
    gsl_matrix *J = gsl_matrix_alloc((size_t)pr->n_res, (size_t)np);
    gsl_matrix *cov = gsl_matrix_alloc((size_t)np, (size_t)np);
    double *f0 = malloc(sizeof *f0 * (size_t)pr->n_res);
    res->corr = calloc((size_t)np * (size_t)np, sizeof *res->corr);
    int rc = 0;
    if (!J || !cov || !f0 || !res->corr) {
        snprintf(err, err_size, "fit: out of memory");
        rc = -1;
    } else {
        residuals(pr, th, f0);
        if (jacobian(pr, th, f0, J) != GSL_SUCCESS) {
            for (int i = 0; i < np; i++)
                s->par[i].stderr_ = NAN;
        } else {
            /* a key pinned at a bound (dp/dtheta ~ 0) has no standard error:
             * its column is left out (zero), its stderr NaN */
            bool pinned[64] = {false};
            for (int j = 0; j < np; j++) {
                double d = dp_dth(&s->par[j], th[j]);
                pinned[j] = s->par[j].bounded && fabs(d) < 1e-6 * (s->par[j].hi - s->par[j].lo);
                for (int i = 0; i < pr->n_res; i++)
                    gsl_matrix_set(J, (size_t)i, (size_t)j,
                                   pinned[j] ? 0.0 : gsl_matrix_get(J, (size_t)i, (size_t)j) / d);
            }
            int st = gsl_multifit_nlinear_covar(J, 1e-12, cov);
            double s2 = res->cost / (double)(pr->n_res - np);
            for (int i = 0; i < np; i++)
                s->par[i].stderr_ = st == GSL_SUCCESS && !pinned[i]
                                        ? sqrt(s2 * gsl_matrix_get(cov, (size_t)i, (size_t)i)) : NAN;
            for (int i = 0; i < np; i++)
                for (int j = 0; j < np; j++) {
                    double ci = gsl_matrix_get(cov, (size_t)i, (size_t)i);
                    double cj = gsl_matrix_get(cov, (size_t)j, (size_t)j);
                    res->corr[i * np + j] = st == GSL_SUCCESS && ci > 0.0 && cj > 0.0 && !pinned[i] &&
                                                    !pinned[j]
                                                ? gsl_matrix_get(cov, (size_t)i, (size_t)j) / sqrt(ci * cj)
                                                : NAN;
                }
        }
    }
    gsl_matrix_free(J);
    gsl_matrix_free(cov);
    free(f0);
    return rc;
}

int lev_fit_run(LevFitSpec *s, LevFitResult *res, char *err, size_t err_size)
{
    memset(res, 0, sizeof *res);
    lev_gsl_quiet();
    double t0 = lev_wall_seconds();
    int np = s->n_par;
    if (np < 1 || np > 64) {
        snprintf(err, err_size, "--fit: 1 to 64 keys (got %d)", np);
        return -1;
    }
    Problem pr = {.s = s, .jobs = s->jobs};
    for (int li = 0; li < s->n_logs; li++) {
        if (!s->logs[li]->y || !s->logs[li]->u) {
            snprintf(err, err_size, "%s: columns: a log to fit needs both y and u", s->logs[li]->path);
            return -1;
        }
        pr.n_res += s->logs[li]->n;
    }
    if (pr.n_res <= np) {
        snprintf(err, err_size, "fit: %d rows for %d parameters: too few", pr.n_res, np);
        return -1;
    }
    /* the values at the start must make a valid scene */
    {
        double p0[64];
        for (int i = 0; i < np; i++)
            p0[i] = s->par[i].start;
        LevModel m;
        if (load_model(s, p0, &m, err, err_size) != 0)
            return -1;
        lev_model_free(&m);
    }
    int ns = s->starts > 0 ? s->starts : 1;
    double *th0 = malloc(sizeof(double) * (size_t)ns * (size_t)np);
    StartOut *out = calloc((size_t)ns, sizeof *out);
    if (!th0 || !out || draw_starts(s, ns, np, th0) != 0) {
        free(th0);
        free(out);
        snprintf(err, err_size, "fit: out of memory");
        return -1;
    }

    int rs = run_starts(&pr, s, ns, np, th0, out, err, err_size);
    if (rs != 0) {
        free(th0);
        free(out);
        return rs;
    }
    if (getenv("LEV_FIT_DEBUG"))
        for (int k = 0; k < ns; k++) {
            fprintf(stderr, "fit: start %d: cost %.6g, status %d, %d iterations:", k, out[k].cost,
                    out[k].status, out[k].iterations);
            for (int i = 0; i < np; i++)
                fprintf(stderr, " %.6g", to_p(&s->par[i], out[k].th[i]));
            fputc('\n', stderr);
        }
    int best = 0;
    for (int k = 1; k < ns; k++)
        if (out[k].cost < out[best].cost)
            best = k;
    res->best_start = best;
    res->cost = out[best].cost;
    res->iterations = out[best].iterations;
    res->converged = out[best].status == GSL_SUCCESS && isfinite(out[best].cost);
    res->n_res = pr.n_res;
    for (int i = 0; i < np; i++) {
        s->par[i].value = to_p(&s->par[i], out[best].th[i]);
        s->par[i].start_used = to_p(&s->par[i], th0[(size_t)best * (size_t)np + (size_t)i]);
    }

    /* standard errors */
    int rc = standard_errors(&pr, s, out[best].th, res, err, err_size);
    res->evaluations = pr.evals;
    free(th0);
    free(out);
    res->wall_s = lev_wall_seconds() - t0;
    return rc;
}
