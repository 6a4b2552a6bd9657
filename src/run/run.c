/* The run loop (see run/run.h): one loop, one step count, for every plant. */
#include "run/run.h"

#include "core/core_input.h"
#include "levitator/control.h"

#include <math.h>
#include <string.h>
#include <time.h>

static int notify(const LevObserver *obs, int n_obs, const LevSample *s, char *err, size_t n)
{
    for (int k = 0; k < n_obs; k++)
        if (obs[k].observe(obs[k].ctx, s, err, n) != 0)
            return -1;
    return 0;
}

/* The open-loop sensor (sensor.* in an open-loop scene): the closed loop's
 * sensor model (noise, quantisation, range, delay, period; control_sensor.c)
 * read at every sample instant before the input of the step is applied, the
 * latest reading held in y_meas (CSV column y_measured), so that synthetic
 * logs look like real ones. NULL when the scene has no sensor or is closed
 * loop (its controller reads the sensor). */
typedef struct OpenSensor {
    LevcSampler *s;
    double y;            /* m, the held reading */
} OpenSensor;

static int open_sensor_create(const LevModel *m, OpenSensor *os, char *err, size_t n)
{
    os->s = NULL;
    os->y = NAN;
    if (!m->sensor.active || lev_input_is_closed_loop(&m->input))
        return 0;
    double Ts = m->sensor.period > 0.0 ? m->sensor.period : m->dt;   /* s */
    os->s = levc_sampler_create(m, Ts, 0.0, err, n);
    return os->s ? 0 : -1;
}

static void open_sensor_read(const LevModel *m, OpenSensor *os, LevSample *smp)
{
    if (!os->s)
        return;
    const double truth[4] = {smp->i_a, smp->omega, smp->y, smp->vy};
    LevcTick k;
    if (levc_sampler_tick(os->s, m, smp->t, truth, smp->v, &k))
        os->y = k.y;
    smp->y_meas = os->y;
}

int lev_run_plant(const LevModel *m, LevPlant *p, const LevObserver *obs, int n_obs,
                  volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size)
{
    double t0 = lev_wall_seconds();
    res->interrupted = false;
    res->controller_failed = false;
    long n_steps = lev_run_steps(m);
    OpenSensor os;
    if (open_sensor_create(m, &os, err, err_size) != 0)
        return -1;
    LevSample smp;
    p->sample(m, p->ctx, &smp);
    open_sensor_read(m, &os, &smp);
    int rc = notify(obs, n_obs, &smp, err, err_size);
    for (long k = p->steps_done(p->ctx); rc == 0 && k < n_steps; k++) {
        if (stop_flag && *stop_flag) {
            res->interrupted = true;
            break;
        }
        int sr = p->step(m, p->ctx, err, err_size);
        if (sr != 0 && stop_flag && *stop_flag) {
            /* a signal ended the wait for a controller's answer: this step
             * did not happen, the run stops as interrupted before it */
            if (err && err_size)
                err[0] = '\0';
            res->interrupted = true;
            break;
        }
        if (sr != 0) {
            res->controller_failed = (sr == LEV_STEP_CONTROLLER_FAILED);
            rc = -1;
            break;
        }
        p->sample(m, p->ctx, &smp);
        open_sensor_read(m, &os, &smp);
        rc = notify(obs, n_obs, &smp, err, err_size);
    }
    levc_sampler_destroy(os.s);
    res->steps = p->steps_done(p->ctx);
    res->t_end = (double)res->steps * m->dt;
    res->wall_s = lev_wall_seconds() - t0;
    return rc;
}

/* ---- the 3-D plant ----------------------------------------------------------- */

static int ode_step(const LevModel *m, void *ctx, char *err, size_t n)
{
    return lev_step(m, ctx, err, n);
}
static void ode_sample(const LevModel *m, const void *ctx, LevSample *out)
{
    lev_sample(m, ctx, out);
}
static long ode_steps(const void *ctx) { return lev_step_count(ctx); }
static void ode_destroy(void *ctx) { lev_state_destroy(ctx); }

void lev_plant_from_state(LevState *s, LevPlant *out)
{
    *out = (LevPlant){s, ode_step, ode_sample, ode_steps, ode_destroy};
}

int lev_plant_create(const LevModel *m, LevPlantKind kind, LevPlant *out, char *err,
                     size_t err_size)
{
    memset(out, 0, sizeof *out);
    if (kind == LEV_PLANT_1D)
        return lev_plant_1d(m, out, err, err_size);
    if (kind != LEV_PLANT_NONLINEAR)
        return lev_plant_linear(m, kind == LEV_PLANT_PAPER_LINEAR     ? 1
                                   : kind == LEV_PLANT_PAPER_DEVIATION ? 2
                                                                       : 0,
                                out, err, err_size);
    LevState *s = lev_state_create(m, err, err_size);
    if (!s)
        return -1;
    lev_plant_from_state(s, out);
    return 0;
}

void lev_plant_destroy(LevPlant *p)
{
    if (p && p->destroy)
        p->destroy(p->ctx);
    if (p)
        memset(p, 0, sizeof *p);
}

/* ---- shorthands ----------------------------------------------------------------- */

static int run_kind(const LevModel *m, LevPlantKind kind, const LevObserver *obs, int n_obs,
                    volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size)
{
    memset(res, 0, sizeof *res);
    LevPlant p;
    if (lev_plant_create(m, kind, &p, err, err_size) != 0)
        return -1;
    int rc = lev_run_plant(m, &p, obs, n_obs, stop_flag, res, err, err_size);
    lev_plant_destroy(&p);
    return rc;
}

int lev_run(const LevModel *m, const LevObserver *obs, int n_obs, volatile int *stop_flag,
            LevRunResult *res, char *err, size_t err_size)
{
    return run_kind(m, LEV_PLANT_NONLINEAR, obs, n_obs, stop_flag, res, err, err_size);
}

int lev_run_linear(const LevModel *m, int paper, const LevObserver *obs, int n_obs,
                   volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size)
{
    return run_kind(m, paper ? LEV_PLANT_PAPER_LINEAR : LEV_PLANT_LINEAR, obs, n_obs, stop_flag,
                    res, err, err_size);
}

int lev_run_state(const LevModel *m, LevState *s, const LevObserver *obs, int n_obs,
                  volatile int *stop_flag, LevRunResult *res, char *err, size_t err_size)
{
    /* a borrowed state: a plant without destroy */
    LevPlant p;
    lev_plant_from_state(s, &p);
    p.destroy = NULL;
    return lev_run_plant(m, &p, obs, n_obs, stop_flag, res, err, err_size);
}
